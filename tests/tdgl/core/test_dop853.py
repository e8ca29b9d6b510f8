"""scheme="dop853": scipy's DOP853 on the Fourier system, against exact solutions and ETDRK4."""

from __future__ import annotations

import math
import re

import numpy as np
import pde
import pytest
from scipy.integrate import solve_ivp

import tdgl
from tdgl.core.stepping import scheme_names
from tdgl.core.stepping.dop853 import stability_radius, stable_step


def uniform_1d(a0: complex, n: int = 16, length: float = 10.0) -> pde.ScalarField:
    grid = pde.CartesianGrid([[0, length]], [n], periodic=True)
    return pde.ScalarField(grid, np.full(n, a0, dtype=complex), dtype=complex)


def smooth_2d(n: int = 16) -> pde.ScalarField:
    grid = pde.CartesianGrid([[0, 6.0], [0, 8.0]], [n, n], periodic=True)
    x, z = grid.cell_coords[..., 0], grid.cell_coords[..., 1]
    data = (
        0.3
        + 0.2 * np.cos(2 * np.pi * x / 6) * np.sin(2 * np.pi * z / 8)
        + 0.1j * np.cos(2 * np.pi * z / 8)
    )
    return pde.ScalarField(grid, data, dtype=complex)


def landau(t: float, a0: float, sigma: float, beta: float) -> float:
    """The exact uniform solution of ∂τA = σA + βA|A|² (real coefficients, real A0)."""
    g = math.exp(2 * sigma * t)
    return a0 * math.sqrt(g / (1 - beta * a0**2 * (g - 1) / sigma))


def test_stability_radius_is_where_scipys_controller_settles_on_a_stiff_mode():
    """On y' = λy, λ = −2000, the step of scipy's own DOP853 hovers at the real-axis bound,
    which is at least the minimum over the rays and within 10 % of it (6.39 vs 5.96)."""
    lam = -2000.0
    solution = solve_ivp(lambda t, y: lam * y, (0, 2.0), [1.0], method="DOP853", rtol=1e-3)
    settled = np.median(np.diff(solution.t)[len(solution.t) // 2 :]) * abs(lam)
    radius = stability_radius()
    assert radius <= settled <= 1.15 * radius
    assert 5.5 < radius < 6.5
    assert stable_step(np.array([1.0, -10.0, -400.0 + 0j])) == pytest.approx(radius / 400.0)
    assert stable_step(np.array([0.5 + 0j])) == math.inf


@pytest.mark.parametrize("tolerance", [1e-6, 1e-9])
def test_uniform_landau_solution_to_the_tolerance(tolerance):
    sigma, beta, a0, t_end = 1.0, -1.0, 0.05, 6.0
    eq = tdgl.LayeringTDGL(sigma, 0.5, beta)
    result, info = tdgl.solve(
        eq, uniform_1d(a0), t_end, tolerance=tolerance, scheme="dop853", ret_info=True
    )
    exact = landau(t_end, a0, sigma, beta)
    assert np.max(np.abs(result.data - exact)) / exact < tolerance  # measured: 1e-3…1e-2·tol
    assert info["solver"]["method"].startswith("DOP853")
    assert info["solver"]["arithmetic"].startswith("real")
    assert np.all(result.data.imag == 0)


def test_agrees_with_etdrk4_on_2d_time_dependent_hybrid_terms():
    """Two different integrators of the same Fourier system (complex coefficients, d1, d2
    varying in τ and well posed: 4 d d1 > d2²)."""
    eq = tdgl.HybridTDGL(
        sigma=0.8 + 0.2j,
        d=1.0,
        beta=-1 + 0.4j,
        gamma=-0.3,
        eps=0.5,
        d1=lambda t: 0.5 + 0.2 * np.sin(t),
        d2=lambda t: 0.3 * np.cos(t),
    )
    state = smooth_2d()
    options = {"tolerance": 1e-10, "hybrid_cutoff": math.inf}
    reference = tdgl.solve(eq, state, (0.0, 2.0), **options)
    result, info = tdgl.solve(eq, state, (0.0, 2.0), scheme="dop853", ret_info=True, **options)
    error = np.max(np.abs(result.data - reference.data)) / np.max(np.abs(reference.data))
    assert error < 1e-8
    assert info["solver"]["steps"] > 0 and info["solver"]["arithmetic"] == "complex"


def test_segments_carry_the_step_and_equal_one_call():
    eq = tdgl.LayeringTDGL(1.0 + 0.2j, 0.3, -1.0 + 0.5j)
    grid = pde.CartesianGrid([[0, 20.0]], [64], periodic=True)
    z = grid.axes_coords[0]
    state = pde.ScalarField(grid, 0.1 + 0.05 * np.cos(2 * np.pi * z / 20), dtype=complex)
    one = tdgl.solve(eq, state, 4.0, tolerance=1e-9, scheme="dop853")
    storage = pde.MemoryStorage()
    _, info = tdgl.solve(
        eq,
        state,
        4.0,
        tolerance=1e-9,
        scheme="dop853",
        tracker=[storage.tracker(0.5)],
        ret_info=True,
    )
    np.testing.assert_allclose(storage.data[-1], one.data, atol=1e-8)
    assert info["solver"]["dt_next"] > 0.05


def test_cubic_blow_up_time():
    sigma, beta, a0 = 1.0, 2.0, 0.1
    t_star = math.log(1 + sigma / (beta * a0**2)) / (2 * sigma)
    eq = tdgl.LayeringTDGL(sigma, 0.1, beta)
    with pytest.raises(tdgl.BlowUpError, match="amplitude_bound") as err:
        tdgl.solve(eq, uniform_1d(a0), 2 * t_star, scheme="dop853", amplitude_bound=1e3)
    assert abs(err.value.t - t_star) < 0.01 * t_star
    assert np.all(np.isfinite(err.value.state.data))


def test_stop_amplitude_ends_with_the_state_beyond_it():
    eq = tdgl.LayeringTDGL(1.0, 0.1, -1.0)
    with pytest.raises(tdgl.AmplitudeStop) as err:
        tdgl.solve(eq, uniform_1d(0.01), 10.0, scheme="dop853", stop_amplitude=0.5)
    exact = landau(err.value.t, 0.01, 1.0, -1.0)
    assert err.value.amplitude >= 0.5
    assert np.max(np.abs(err.value.state.data)) == pytest.approx(exact, rel=1e-5)


def test_bad_scheme_and_fixed_steps_are_refused():
    eq = tdgl.LayeringTDGL(1.0, 0.1, -1.0)
    names = scheme_names()
    assert names[:2] == ("auto", "dop853")
    with pytest.raises(ValueError, match=re.escape(f"scheme must be one of {names}, got 'rk4'")):
        tdgl.solve(eq, uniform_1d(0.1), 1.0, scheme="rk4")
    with pytest.raises(ValueError, match="scheme 'dop853' is adaptive only: got a fixed step"):
        tdgl.solve(eq, uniform_1d(0.1), 1.0, dt=0.1, scheme="dop853")


def test_max_steps_ends_a_run_that_would_not_end():
    eq = tdgl.LayeringTDGL(1.0, 1.0, -1.0)  # 64 points on L = 10: stiff for an explicit method
    grid = pde.CartesianGrid([[0, 10.0]], [64], periodic=True)
    data = 0.1 * np.cos(2 * np.pi * grid.axes_coords[0] / 10) + 0.2
    state = pde.ScalarField(grid, data, dtype=complex)
    with pytest.raises(tdgl.BlowUpError, match="max_steps = 50 steps done by t = "):
        tdgl.solve(eq, state, 100.0, scheme="dop853", max_steps=50)
