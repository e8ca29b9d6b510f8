"""The Rosenbrock–W methods (hydro.rosenbrock): measured orders against DOP853 references, with W
the Jacobian and with W perturbed (a W-method keeps its order for any W), autonomous and not."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydro.rosenbrock import ROS2, ROS34PW2, step
from tests.support import measured_order

MU = 0.5
A0 = np.array([[-1.0, 2.0], [-3.0, -0.5]])
A1 = np.array([[0.2, -1.0], [1.5, 0.1]])


def van_der_pol(t: float, y: np.ndarray) -> np.ndarray:
    return np.array([y[1], -y[0] + MU * (1.0 - y[0] ** 2) * y[1]])


def van_der_pol_jacobian(t: float, y: np.ndarray) -> np.ndarray:
    return np.array([[0.0, 1.0], [-1.0 - 2.0 * MU * y[0] * y[1], MU * (1.0 - y[0] ** 2)]])


def kelvin_like(t: float, y: np.ndarray) -> np.ndarray:
    """y' = (A0 + t A1) y: time dependent like a Kelvin mode's block."""
    return (A0 + t * A1) @ y


def kelvin_like_jacobian(t: float, y: np.ndarray) -> np.ndarray:
    return A0 + t * A1


def integrate(tableau, rhs, jac, y0, span, n, perturb):
    h, t, y = span / n, 0.0, np.array(y0, float)
    for _ in range(n):
        w = jac(t, y) + perturb
        matrix = np.eye(y.size) - tableau.gamma * h * w
        y, _ = step(tableau, rhs, t, y, h, lambda v, m=matrix: np.linalg.solve(m, v),
                    lambda v, w=w: w @ v)  # fmt: skip
        t += h
    return y


@pytest.mark.parametrize("tableau", [ROS2, ROS34PW2], ids=lambda t: t.name)
@pytest.mark.parametrize(
    ("rhs", "jac"), [(van_der_pol, van_der_pol_jacobian), (kelvin_like, kelvin_like_jacobian)]
)
@pytest.mark.parametrize("perturb", [0.0, 0.4], ids=["W = J", "W = J + 0.4"])
def test_measured_order_is_the_methods(tableau, rhs, jac, perturb):
    y0, span = [2.0, 0.0], 2.0
    ref = solve_ivp(rhs, (0, span), y0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    steps = np.array([40, 80, 160, 320])
    errors = [
        np.abs(integrate(tableau, rhs, jac, y0, span, n, perturb) - ref).max() for n in steps
    ]
    assert measured_order(span / steps, np.array(errors)) == pytest.approx(tableau.order, abs=0.2)


@pytest.mark.parametrize("tableau", [ROS2, ROS34PW2], ids=lambda t: t.name)
def test_error_estimate_is_of_the_embedded_order(tableau):
    y0, h = np.array([2.0, 0.0]), 0.05
    estimates = []
    for hh in (h, h / 2):
        w = van_der_pol_jacobian(0.0, y0)
        matrix = np.eye(2) - tableau.gamma * hh * w
        _, err = step(tableau, van_der_pol, 0.0, y0, hh, lambda v, m=matrix: np.linalg.solve(m, v),
                      lambda v, w=w: w @ v)  # fmt: skip
        estimates.append(np.abs(err).max())
    assert np.log2(estimates[0] / estimates[1]) == pytest.approx(tableau.order, abs=0.3)
