"""The embedded error estimate of ETDRK4: its order and the order of the step it controls.

On the smooth nonlinear 2D problem with time-dependent complex d1, d2 of the order test, one
step of size h from τ = 0.3 is compared with a reference of 16 fixed substeps: the local error
of a fourth-order step is O(h⁵), the embedded estimate (a third-order solution's local error)
O(h⁴); both are fitted over h = 0.05 ... 0.00625 and compared with theory (order − 0.2).
"""

from __future__ import annotations

import math

import numpy as np

from tdgl.core.spectral import SpectralProblem
from tdgl.core.stepping import StepControl, integrator

from .test_etdrk4 import _order_problem

STEPS = np.array([0.05, 0.025, 0.0125, 0.00625])
T0 = 0.3
SUBSTEPS = 16


def _integrator(eq, grid, adaptive):
    problem = SpectralProblem(eq, grid.shape, grid.discretization, "spectral")
    return integrator("etdrk4", problem, StepControl(adaptive=adaptive), math.inf)


def test_embedded_estimate_and_local_error_orders():
    eq, state = _order_problem()
    stepper = _integrator(eq, state.grid, adaptive=True).scheme
    fine = _integrator(eq, state.grid, adaptive=False)
    u = state.data
    estimates, errors = [], []
    for h in STEPS:
        stepper.start(u, T0)
        trial = stepper.trial(T0, h)
        fine.start(u, T0, h / SUBSTEPS)
        fine.advance(T0 + h)
        reference = fine.y
        estimates.append(trial.error)
        errors.append(np.abs(trial.u - reference).max())
    estimate_order = np.polyfit(np.log(STEPS), np.log(estimates), 1)[0]
    local_order = np.polyfit(np.log(STEPS), np.log(errors), 1)[0]
    assert estimate_order >= 4 - 0.2, estimates
    assert local_order >= 5 - 0.2, errors
    # the estimate bounds the error of the step it accepts
    assert np.all(np.array(estimates) >= np.array(errors)), (estimates, errors)
