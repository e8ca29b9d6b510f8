"""The stepper contract: the step-size rule, the outcome, the registry of all three families,
and each family's measured order through the contract."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from foundation.stepper import (
    GROW,
    MESSAGES,
    REACHED,
    SAFETY,
    SHRINK,
    STEPPERS,
    Outcome,
    Statistics,
    Status,
    Stepper,
    step_factor,
)

ERRORS = [0.0, 1e-300, 1e-9, 1e-6, 3e-4, 0.01, 0.5, 1.0, 1.5, 7.0, 1e3, 1e9, math.inf, math.nan]


@pytest.mark.parametrize("order", [2, 3, 4, 8])
def test_step_factor_is_the_rule_of_the_tdgl_controller_and_of_the_box(order):
    """Bit for bit the two rules it replaces (the TDGL's, with its threshold 1e-6 for the
    largest growth, and the box's, which grows by 4 at a zero error only)."""
    exponent = -1.0 / order
    for error in ERRORS:
        if error <= 1.0:  # accepted
            tdgl = GROW if error < 1e-6 else min(GROW, SAFETY * error**exponent)
            box = min(4.0, 0.9 * error**exponent) if error > 0 else 4.0
            assert step_factor(error, order, accepted=True) == tdgl == box
        box = max(0.2, 0.9 * error**exponent if 1.0 < error < np.inf else 0.2)
        assert step_factor(error, order, accepted=False) == box
        if error > 1.0 or not np.isfinite(error):  # the TDGL rejects only those
            tdgl = SHRINK if not np.isfinite(error) else max(SHRINK, SAFETY * error**exponent)
            assert step_factor(error, order, accepted=False) == tdgl


class _Decay(Stepper, name="test-decay"):
    """y' = −y by exact steps of at most ``h`` (a stepper of the contract, for the test)."""

    error_norm = "none (exact steps)"

    def __init__(self, h: float, stop_below: float = 0.0):
        self._t, self._y, self.h, self.stop_below = 0.0, 1.0, h, stop_below
        self.statistics = Statistics()

    @property
    def t(self) -> float:
        return self._t

    @property
    def y(self) -> float:
        return self._y

    @property
    def dt_next(self) -> float:
        return self.h

    def advance(self, t_target: float) -> Outcome:
        while self._t < t_target:
            h = min(self.h, t_target - self._t)
            self._t, self._y = self._t + h, self._y * math.exp(-h)
            self.statistics.steps += 1
            self.statistics.rhs += 1
            if self._y < self.stop_below:
                return Outcome(Status.STOPPED, f"y < {self.stop_below}")
        return REACHED


def test_a_stepper_reaches_its_target_exactly_or_says_why_it_stopped():
    stepper = _Decay(0.3)
    outcome = stepper.advance(1.0)
    assert outcome is REACHED and outcome.reached and stepper.t == 1.0
    assert stepper.y == pytest.approx(math.exp(-1.0), rel=1e-15)
    assert stepper.statistics.trial_steps == 4 and stepper.statistics.as_dict()["rhs"] == 4
    status, message = _Decay(0.3, stop_below=0.5).advance(2.0)  # unpacks like (status, why)
    assert status is Status.STOPPED and message == "y < 0.5" and status != "tau_end"
    assert Status.REACHED == "tau_end" and set(MESSAGES) == set(Status)
    assert STEPPERS["test-decay"] is _Decay and _Decay.name == "test-decay"


def test_a_name_is_registered_once():
    with pytest.raises(ValueError, match="stepper name 'test-decay' is registered already"):

        class Again(_Decay, name="test-decay"):
            pass


def test_importing_the_families_lists_every_scheme_of_all_three():
    import hydro
    import tdgl.core.stepping
    from hydro.box_integrate import BoxStepper
    from hydro.radau import RadauStepper
    from hydro.rosenbrock import TABLEAUS

    assert hydro is not None
    tdgl_schemes = set(tdgl.core.stepping.SCHEMES)
    assert tdgl_schemes == {"etdrk4", "etd35", "dop853", "lawson8"}
    assert set(TABLEAUS) == {"ROS2", "ROS34PW2", "ROS34PRw"}
    expected = tdgl_schemes | set(TABLEAUS) | {"radau"}
    assert expected <= set(STEPPERS)
    assert all(STEPPERS[n] is tdgl.core.stepping.Controller for n in tdgl_schemes)
    assert all(STEPPERS[n] is BoxStepper for n in TABLEAUS)
    assert STEPPERS["radau"] is RadauStepper
    for name in expected:
        assert issubclass(STEPPERS[name], Stepper) and STEPPERS[name].error_norm


def _order(steps: np.ndarray, errors: list[float]) -> float:
    return float(np.polyfit(np.log(steps), np.log(errors), 1)[0])


@pytest.mark.parametrize(
    ("name", "order", "steps"),
    [
        ("etdrk4", 4, [0.5, 0.25, 0.125]),
        ("etd35", 5, [0.5, 0.25, 0.125]),
        ("dop853", 8, [1.0, 0.5, 0.25]),
        ("lawson8", 8, [0.5, 0.25, 0.125]),
    ],
)
def test_each_tdgl_scheme_has_its_order_through_the_contract(name, order, steps):
    """Fixed steps of the Controller on A' = σA + βA|A|² against its closed form; measured orders
    4.01, 5.16, 7.55 and 8.38."""
    import tdgl
    from tdgl.core.spectral import SpectralProblem
    from tdgl.core.stepping import StepControl, integrator

    sigma, beta, a0, t_end = 1 + 0.5j, -1 - 0.7j, 0.1 * np.exp(0.3j), 2.0
    a, b = sigma.real, beta.real
    rho = (
        a
        * abs(a0) ** 2
        * np.exp(2 * a * t_end)
        / (a + b * abs(a0) ** 2 * (1 - np.exp(2 * a * t_end)))
    )
    phase = sigma.imag * t_end - beta.imag / (2 * b) * np.log(
        (a + b * abs(a0) ** 2 * (1 - np.exp(2 * a * t_end))) / a
    )
    exact = np.sqrt(rho) * np.exp(1j * phase) * a0 / abs(a0)
    eq = tdgl.LayeringTDGL(sigma, 0.2, beta)
    problem = SpectralProblem(eq, (8,), (2 * np.pi / 8,), "spectral")
    errors = []
    for h in steps:
        stepper = integrator(name, problem, StepControl(adaptive=False), math.inf)
        stepper.start(np.full(8, a0, dtype=complex), 0.0, h)
        assert stepper.advance(t_end).reached and stepper.t == t_end
        errors.append(np.abs(stepper.y - exact).max())
    assert _order(np.array(steps), errors) >= order - 0.5, errors


BOX_SPAN = 1e-4
"""τ span of the box's order test (its fastest rates times the steps ≪ 1)."""


@functools.cache
def _box_final(scheme: str, steps: int) -> np.ndarray:
    """The spectra of a finite-amplitude box after ``steps`` equal steps over BOX_SPAN
    (targets k·h, a tolerance that accepts every step)."""
    from coefficients import GranularShear
    from hydro.box_integrate import BoxStepper
    from hydro.shearing_box import ShearingBoxDNS

    box = ShearingBoxDNS(GranularShear(e=0.99, nu0=0.4, eps=0.01), (40.0, 40.0), (4, 8))
    x, y = box.grid()
    k = 2 * np.pi / 40.0
    initial = {"nu": 0.005 * np.cos(k * y + k * x), "u": 0.01 * np.sin(k * y)}
    stepper = BoxStepper(box, box.conservative(initial), h=BOX_SPAN, rtol=1e10, scheme=scheme)
    for i in range(1, steps + 1):
        assert stepper.advance(i * BOX_SPAN / steps).reached
    assert stepper.statistics.steps == steps and stepper.statistics.rejected == 0
    return stepper.y


@pytest.mark.parametrize(
    ("scheme", "order", "counts"),
    [("ROS2", 2, (8, 16, 32)), ("ROS34PW2", 3, (4, 8, 16))],
)
def test_each_box_method_has_its_order_through_the_contract(scheme, order, counts):
    """Equal steps against ROS34PW2 at 128 steps; measured orders 1.93 and 2.98."""
    reference = _box_final("ROS34PW2", 128)
    errors = [np.abs(_box_final(scheme, n) - reference).max() for n in counts]
    assert _order(BOX_SPAN / np.array(counts), errors) >= order - 0.3, errors


def test_ros34prw_loses_its_order_in_the_box_where_w_is_no_jacobian():
    """At finite amplitude the box's W (the uniform-state blocks) is not ∂F/∂y, and the
    Rosenbrock method ROS34PRw (not a W-method) falls below its order 3: measured 2.49."""
    reference = _box_final("ROS34PW2", 128)
    counts = (4, 8, 16)
    errors = [np.abs(_box_final("ROS34PRw", n) - reference).max() for n in counts]
    assert 2.2 < _order(BOX_SPAN / np.array(counts), errors) < 2.8, errors
