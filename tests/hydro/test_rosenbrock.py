"""The Rosenbrock–W methods (hydro.rosenbrock): measured orders against DOP853 references, with W
the Jacobian and with W perturbed (a W-method keeps its order for any W), autonomous and not."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydro.rosenbrock import ROS2, ROS34PRW, ROS34PW2, step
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


def test_ros34prw_is_a_rosenbrock_method_not_a_w_method():
    """Order 3 with W = J (van der Pol); with W = J + 0.4 it does not converge at order 3."""
    y0, span = [2.0, 0.0], 2.0
    ref = solve_ivp(van_der_pol, (0, span), y0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    steps = np.array([40, 80, 160, 320])
    for perturb, expected in ((0.0, 3.0), (0.4, None)):
        errors = np.array([
            np.abs(integrate(ROS34PRW, van_der_pol, van_der_pol_jacobian, y0, span, n, perturb)
                   - ref).max()
            for n in steps
        ])  # fmt: skip
        order = measured_order(span / steps, errors)
        if expected is None:
            assert order < 1.0
        else:
            assert order == pytest.approx(expected, abs=0.1)


def prothero_robinson(tableau, lam: float, n: int) -> float:
    """The error at t = 1 of n steps on y' = −λ(y − φ) + φ', φ = sin t, y(0) = φ(0) (exact
    solution φ), W = ∂F/∂y = −λ and ∂F/∂t = λφ' + φ'' supplied."""
    h, t, y = 1.0 / n, 0.0, np.zeros(1)
    for _ in range(n):

        def rhs(tt: float, yy: np.ndarray) -> np.ndarray:
            return -lam * (yy - np.sin(tt)) + np.cos(tt)

        matrix = 1.0 + tableau.gamma * h * lam
        y, _ = step(tableau, rhs, t, y, h, lambda v, m=matrix: v / m, lambda v: -lam * v,
                    time_derivative=np.array([lam * np.cos(t) - np.sin(t)]))  # fmt: skip
        t += h
    return float(abs(y[0] - np.sin(1.0)))


@pytest.mark.parametrize(
    ("tableau", "stiff_order"),
    [(ROS2, 2), (ROS34PW2, 2), (ROS34PRW, 3)],
    ids=lambda t: getattr(t, "name", t),
)
@pytest.mark.parametrize("lam", [1.0, 1e4, 1e6])
def test_prothero_robinson_order_against_the_exact_solution(tableau, stiff_order, lam):
    """Measured order on the Prothero–Robinson problem: the classical order where λh ≪ 1;
    in the stiff limit λh ≫ 1 the order left by the PR conditions (Rang, JCAM 286, 128,
    2015): ROS34PW2 drops to 2, ROS34PRw (built for them) keeps 3."""
    steps = np.array([20, 40, 80, 160]) if lam == 1.0 else np.array([10, 20, 40, 80])
    errors = np.array([prothero_robinson(tableau, lam, n) for n in steps])
    expected = tableau.order if lam == 1.0 else stiff_order
    assert measured_order(1.0 / steps, errors) == pytest.approx(expected, abs=0.15)


@pytest.mark.parametrize("tableau", [ROS2, ROS34PW2, ROS34PRW], ids=lambda t: t.name)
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
