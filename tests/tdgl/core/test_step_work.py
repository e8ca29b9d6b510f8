"""Work the step need not do: constant d1, d2 as a constant operator; the carried step size."""

from __future__ import annotations

import numpy as np
import pde

import tdgl

from .test_etdrk4 import cubic_exact


def test_constant_hybrid_terms_are_a_constant_operator():
    """A plane wave e^{i(Kξ+Mζ)} with constant d1, d2 against the Landau ODE with
    σ − d1K² − d2KM − dM² (spectral symbols), and no per-step hybrid work."""
    n, kx, kz = 16, 2, 3
    grid = pde.CartesianGrid([[0, 2 * np.pi], [0, 2 * np.pi]], [n, n], periodic=True)
    x, z = grid.cell_coords[..., 0], grid.cell_coords[..., 1]
    sigma, d, beta, d1, d2 = 1.0 + 0.2j, 0.05, -1 + 0.4j, 0.04 + 0.01j, 0.03
    a0, t_end = 0.2 + 0.1j, 2.0
    state = pde.ScalarField(grid, a0 * np.exp(1j * (kx * x + kz * z)), dtype=complex)
    eq = tdgl.HybridTDGL(sigma, d, beta, d1=lambda t: d1, d2=lambda t: d2 + 0 * np.asarray(t))
    result, info = tdgl.solve(eq, state, t_end, tolerance=1e-12, scheme="etdrk4", ret_info=True)
    amplitude = cubic_exact(sigma - d1 * kx**2 - d2 * kx * kz - d * kz**2, beta, a0, t_end)
    np.testing.assert_allclose(result.data, amplitude * np.exp(1j * (kx * x + kz * z)), rtol=1e-9)
    solver_info = info["solver"]
    assert solver_info["constant_hybrid_terms"]
    assert solver_info["trial_steps_with_xi_terms"] == 0
    assert solver_info["phi_evaluations"] < solver_info["steps"]


def test_segments_carrying_dt_next_match_one_call():
    """Segments started from info["dt_next"] take the steps of one call over the span."""
    grid = pde.CartesianGrid([[0, 20]], [64], periodic=True)
    z = grid.axes_coords[0]
    data = 0.3 * np.exp(1j * z / 3) * (1 + 0.2 * np.cos(2 * np.pi * z / 20))
    state = pde.ScalarField(grid, data)
    eq = tdgl.LayeringTDGL(1.0, 1 + 0.5j, -1 + 1j)
    whole, info = tdgl.solve(eq, state, 4.0, tolerance=1e-7, ret_info=True)
    field, dt, steps = state, None, 0
    for t0 in np.arange(0.0, 4.0, 0.5):
        field, seg = tdgl.solve(
            eq, field, (t0, t0 + 0.5), tolerance=1e-7, dt=dt, adaptive=True, ret_info=True
        )
        dt, steps = seg["solver"]["dt_next"], steps + seg["solver"]["steps"]
    scale = np.abs(whole.data).max()
    assert np.abs(field.data - whole.data).max() < 1e-6 * scale
    # one call clips no more than one step per segment end; a restart from 1e-3 costs more
    assert steps <= info["solver"]["steps"] + 8
