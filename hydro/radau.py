"""scipy's Radau IIA stepped directly, as the project's :class:`~foundation.stepper.Stepper`.

The steps are those of ``scipy.integrate.solve_ivp(method="Radau", t_eval=…, events=…)``:
scipy's :class:`~scipy.integrate.Radau` takes its own steps towards ``t_bound`` (they are not
clipped to the targets), a target is read from the dense output of the step that covers it,
and a stopping condition (:class:`Stop`, a terminal event of ``solve_ivp``) is located by
``brentq`` on the dense output with the tolerances of scipy's ``solve_event_equation``; a
target up to and including the stop is reached before the stop is reported, as ``solve_ivp``
records the outputs up to a terminal event.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.integrate import Radau
from scipy.optimize import brentq

from foundation.stepper import REACHED, Outcome, Statistics, Status, Stepper

EVENT_TOLERANCE = 4 * np.finfo(float).eps
"""xtol and rtol of the root of a stopping condition (scipy's ``solve_event_equation``)."""


class Stop(NamedTuple):
    """A stopping condition: the run stops where ``g(t, y)`` crosses zero in ``direction``."""

    name: str
    """the outcome's message when it is met"""
    g: Callable[[float, np.ndarray], float]
    direction: float
    """> 0: from below, < 0: from above, 0: either way (``solve_ivp``'s event direction)"""


@dataclass
class RadauStatistics(Statistics):
    """The contract's counters (``rhs``: scipy's ``nfev``; ``rejected`` stays 0: scipy's Radau
    retries a rejected step within one ``step()`` and does not report it) and Radau's own."""

    jacobians: int = 0
    """evaluations of the Jacobian (scipy's ``njev``)"""
    factorizations: int = 0
    """LU factorisations (scipy's ``nlu``)"""


class RadauStepper(Stepper, name="radau"):
    """Radau IIA (order 5) on y' = f(t, y) with a given Jacobian (module docstring).

    Args:
        fun: f(t, y).
        jac: ∂f/∂y (t, y).
        t0: the start time.
        y0: the state at t0.
        t_bound: the end of the integration (the last step ends on it).
        rtol, atol: scipy's tolerances (``atol`` a number or one per component).
        stops: the stopping conditions.
    """

    error_norm = "weighted RMS per component, atol + rtol·max(|y|, |y_new|) (scipy's Radau)"

    def __init__(
        self,
        fun: Callable[[float, np.ndarray], np.ndarray],
        jac: Callable[[float, np.ndarray], np.ndarray],
        t0: float,
        y0: np.ndarray,
        t_bound: float,
        *,
        rtol: float,
        atol: float | np.ndarray,
        stops: Sequence[Stop] = (),
    ) -> None:
        self.solver = Radau(fun, t0, y0, t_bound, jac=jac, rtol=rtol, atol=atol)
        self.stops = tuple(stops)
        self.statistics = RadauStatistics()
        self._t0 = t0
        self._t, self._y = self.solver.t, self.solver.y
        self._g = [stop.g(t0, self.solver.y) for stop in self.stops]
        self._stopped: tuple[float, np.ndarray, str] | None = None
        """(t, y, name) of a stopping condition met within the last step"""

    @property
    def t(self) -> float:
        return self._t

    @property
    def y(self) -> np.ndarray:
        return self._y

    @property
    def dt_next(self) -> float:
        """Radau's next step size (scipy's ``h_abs``)."""
        return float(self.solver.h_abs)

    def advance(self, t_target: float, progress: Callable[[float], None] | None = None) -> Outcome:
        """Step until the last step covers ``t_target`` and read the state there, or stop.

        Args:
            t_target: the time to reach (at most ``t_bound``).
            progress: called with the time where each accepted step began (from the second
                step on: never beyond a stop that a step overshoots).

        Returns:
            :data:`~foundation.stepper.REACHED`, ``(STOPPED, the stop's name)`` with the state
            where it was met, or ``(FAILED, scipy's message)`` with the last step's state.
        """
        started = time.perf_counter()
        solver = self.solver
        try:
            while True:
                if self._stopped is not None and self._stopped[0] < t_target:
                    self._t, self._y, name = self._stopped
                    return Outcome(Status.STOPPED, name)
                if t_target <= solver.t:
                    start = solver.t_old is None  # no step yet: the initial state
                    y = solver.y.copy() if start else solver.dense_output()(t_target)
                    self._t, self._y = t_target, y
                    return REACHED
                if solver.status != "running":
                    msg = f"t_target = {t_target!r} lies beyond t_bound = {solver.t_bound!r}"
                    raise ValueError(msg)
                message = solver.step()
                stats = self.statistics
                stats.rhs, stats.jacobians, stats.factorizations = (
                    solver.nfev, solver.njev, solver.nlu
                )  # fmt: skip
                if solver.status == "failed":
                    self._t, self._y = solver.t, solver.y
                    return Outcome(Status.FAILED, str(message))
                stats.steps += 1
                if progress is not None and solver.t_old > self._t0:
                    progress(solver.t_old)
                self._check_stops()
        finally:
            self.statistics.wall += time.perf_counter() - started

    def _check_stops(self) -> None:
        """Locate the first stopping condition met within the step just taken."""
        solver = self.solver
        g_new = [stop.g(solver.t, solver.y) for stop in self.stops]
        met = []
        for stop, before, after in zip(self.stops, self._g, g_new, strict=True):
            up, down = before <= 0 <= after, before >= 0 >= after
            if (
                (up and stop.direction > 0)
                or (down and stop.direction < 0)
                or ((up or down) and stop.direction == 0)
            ):
                met.append(stop)
        self._g = g_new
        if not met:
            return
        sol = solver.dense_output()
        roots = [
            brentq(
                lambda t, g=stop.g: g(t, sol(t)),
                solver.t_old,
                solver.t,
                xtol=EVENT_TOLERANCE,
                rtol=EVENT_TOLERANCE,
            )
            for stop in met
        ]
        first = int(np.argsort(roots)[0])
        self._stopped = (roots[first], sol(roots[first]), met[first].name)
