"""Error control in the growth of a pattern from small noise (scene (c) of the
benchmarks).

There N' ∝ |A|² is tiny while N ∝ e^{3σt} varies fast: the embedded estimate δ, which sees the
step's errors only through N', missed the quadrature error of large steps, and the absolute
tolerance (below |A| = 1) let relative errors far above the tolerance through; both errors are
carried unchanged to the saturated state. The independent reference is scipy's DOP853
(rtol 1e-12) on the same spectral right-hand side, written here with numpy's real FFT.
"""

from __future__ import annotations

import math

import numpy as np
import pde
from scipy.integrate import solve_ivp

import tdgl
from tdgl.core.spectral import SpectralProblem
from tdgl.core.stepping import StepControl, integrator

LENGTH, POINTS, T_END = 60.0, 128, 12.0
SIGMA, D, BETA, QUINTIC = 1.0, 1.0, 1.0, -1.0
"""Cubic growth saturated by the quintic term: |A| from 0.01 to ≈ 1.27 by τ ≈ 6, then fronts."""


def _noise():
    grid = pde.CartesianGrid([[0, LENGTH]], [POINTS], periodic=True)
    z = grid.axes_coords[0]
    rng = np.random.default_rng(4)
    a0 = sum(
        rng.normal() * np.cos(2 * np.pi * m * z / LENGTH + rng.uniform(0, 2 * np.pi))
        for m in range(1, 9)
    )
    return grid, 0.01 * a0 / np.abs(a0).max()


def _reference(a0, t_end):
    k = 2 * np.pi * np.fft.rfftfreq(POINTS, LENGTH / POINTS)
    symbol = SIGMA - D * k**2

    def rhs(_t, a):
        return np.fft.irfft(symbol * np.fft.rfft(a), POINTS) + BETA * a**3 + QUINTIC * a**5

    sol = solve_ivp(rhs, (0, t_end), a0, method="DOP853", rtol=1e-12, atol=1e-16)
    assert sol.success
    return sol.y[:, -1]


def _eq():
    return tdgl.LayeringTDGL(SIGMA, D, BETA, gamma=QUINTIC, eps=1.0)


def test_global_error_follows_the_tolerance_through_the_growth_phase():
    grid, a0 = _noise()
    reference = _reference(a0, T_END)
    scale = np.abs(reference).max()
    tolerances = np.array([1e-5, 1e-7, 1e-9])
    errors = []
    for tol in tolerances:
        state = pde.ScalarField(grid, a0.astype(complex))
        result = tdgl.solve(_eq(), state, T_END, tolerance=tol)
        errors.append(np.abs(result.data.real - reference).max() / scale)
    errors = np.array(errors)
    # an error scale of max(1, max|A|) gave errors far above the tolerance at the tight end
    assert np.all(errors < tolerances), errors
    slope = np.polyfit(np.log(tolerances), np.log(errors), 1)[0]
    assert slope > 0.7, (slope, errors)


def test_estimate_bounds_the_error_of_a_large_growth_step():
    """One step h = 0.5 from the small-amplitude state at τ = 1 (the previous step h = 0.5
    known): the estimate with its quadrature term bounds the local error (against DOP853);
    δ alone (no previous step) is far below it there."""
    grid, a0 = _noise()
    h, t0 = 0.5, 1.0
    prev = _reference(a0, t0 - h).astype(complex)
    start = _reference(a0, t0)
    exact = _reference(a0, t0 + h)
    problem = SpectralProblem(_eq(), grid.shape, grid.discretization, "spectral")
    stepper = integrator("etdrk4", problem, StepControl(), math.inf).scheme
    u = start.astype(complex)
    stepper.start(u, t0)
    blind = stepper.trial(t0, h)
    error = np.abs(blind.u - exact).max()
    stepper._history = (t0 - h, problem.nonlinear(prev))
    seen = stepper.trial(t0, h)
    assert np.abs(seen.u - blind.u).max() == 0  # the step itself is unchanged
    assert seen.error >= error > 10 * blind.error, (seen.error, error, blind.error)
