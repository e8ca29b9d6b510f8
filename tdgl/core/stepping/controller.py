r"""The one step-size controller of every scheme (accept, reject, grow; rounding, bounds, stops).

*Acceptance* (:attr:`Controller.error_norm`). A trial step of size h is accepted if its error
estimate ``max|δ| ≤ 0.5·tolerance·max|A|`` (relative: so that blow-up is followed accurately,
and so that the growth of a pattern from small noise, which carries relative errors unchanged
to the saturated state, is resolved; an absolute scale below |A| = 1, max(1, max|A|), in
scene (c) of docs/benchmarks.md, from noise of amplitude 0.01, let relative errors
100·tolerance through in the growth phase), max|A| being the smaller of its values
before and after the step: a trial step that explodes is measured against where it started
and rejected, not accepted because its wrong answer is small relative to its own size. The
fraction 0.5: at the stability edge of large steps (a slow approach to an equilibrium) the
controller holds the estimate near its bound and the error stays there, so the bound is kept
below the tolerance. Non-finite trial steps are rejected, never accepted.

*Step size.* The project's one rule, :func:`foundation.stepper.step_factor` with its
constants: the next step is ``h·min(4, 0.9·err^(−1/p))`` after an accepted step (4 below a
relative error of 1e-6) and ``h·max(0.2, 0.9·err^(−1/p))`` after a rejected one (0.2 if
non-finite), p the scheme's ``estimate_order``; a step clipped to end a segment does not lower
the step carried on; steps are capped by ``dt_max`` and, for schemes with a ``step_grid``,
rounded down to powers of 2^(1/step_grid) so that cached weights are reused.

*The stepper contract* (:class:`foundation.stepper.Stepper`). :meth:`Controller.start` takes
a state and the first step, :meth:`Controller.advance` reaches a target time exactly and
returns :data:`foundation.stepper.REACHED`, or raises: the stops below are exceptions, which
carry the states through py-pde's controller to the caller.

*Stops.* Past ``stop_amplitude`` an accepted step ends the run with
:class:`~tdgl.AmplitudeStop` (the state beyond and the last one within the bound); past
``amplitude_bound``, non-finite values after an accepted step, a step size below
``dt_min·max(1, |t|)`` and more than ``max_steps`` trial steps raise
:class:`~tdgl.BlowUpError` with the last valid state and the cause the caller names
(``describe_cause(t)``). Fixed steps (``adaptive=False``) divide the span into equal steps
of at most ``dt``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from foundation.stepper import REACHED, Outcome, Stepper, step_factor

from ..errors import AmplitudeStop, BlowUpError
from ..kernels import max_abs
from .contract import Scheme, StepControl, StepStatistics, Trial

ACCEPT_FRACTION = 0.5
"""A step is accepted while max|δ| ≤ this fraction of the tolerance (module docstring)."""
SCALE_FLOOR = 1e-300
"""The smallest scale of the tolerance (A = 0 is stepped, its error estimate is 0)."""


class Controller(Stepper):
    """Advances a scheme to one target time after another, adaptive or fixed steps (module
    docstring): the TDGL's :class:`~foundation.stepper.Stepper`, one for every scheme.

    Args:
        scheme: the scheme, on its problem.
        control: the step-size options.
        statistics: where accepted and rejected steps and step sizes are counted.
        describe_cause: the cause of a blow-up at time t, as text.
    """

    error_norm = (
        "max-norm relative: the scheme's embedded estimate ≤ 0.5·tolerance·max|A|, max|A| the "
        "smaller before and after the step"
    )

    def __init__(
        self,
        scheme: Scheme,
        control: StepControl,
        statistics: StepStatistics,
        describe_cause: Callable[[float], str],
    ):
        self.scheme = scheme
        self.name = scheme.name
        self.control = control
        self.statistics = statistics
        self.describe_cause = describe_cause
        self._t = math.nan
        self._dt = math.nan

    @property
    def t(self) -> float:
        return self._t

    @property
    def y(self) -> np.ndarray:
        """A of the current state (physical space)."""
        return self.scheme.u

    @property
    def dt_next(self) -> float:
        """The step the controller would try next (the fixed step of fixed steps): pass it as
        ``dt`` of the next :meth:`start` to continue the step sequence."""
        return self._dt

    def start(self, u: np.ndarray, t: float, dt: float) -> None:
        """Take the physical field ``u`` (not modified) at t as the current state.

        Args:
            u: the field A at t.
            t: the time.
            dt: the fixed step, or the first trial step of the adaptive control.
        """
        self.scheme.start(u, t)
        self._t, self._dt = t, dt

    def advance(self, t_target: float) -> Outcome:
        """Advance the current state to t_target (reached exactly); the stops raise (module
        docstring)."""
        started = time.perf_counter()
        try:
            if self.control.adaptive:
                self._advance_adaptive(t_target)
            else:
                self._advance_fixed(t_target)
        finally:
            self.statistics.wall += time.perf_counter() - started
        return REACHED

    def _advance_fixed(self, t_end: float) -> None:
        scheme, t = self.scheme, self._t
        steps = max(1, math.ceil((t_end - t) / self._dt - 1e-9))
        h = (t_end - t) / steps
        for i in range(steps):
            trial = scheme.trial(t, h, estimate=False)
            self._accept(trial, t, h, h, "fixed step")
            t = t_end if i == steps - 1 else t + h
            self._t = t

    def _advance_adaptive(self, t_end: float) -> None:
        control, scheme, stats = self.control, self.scheme, self.statistics
        order, t = scheme.estimate_order, self._t
        h_opt = self._dt = self._round(min(self._dt, control.dt_max))
        amplitude = max_abs(scheme.u)
        while t < t_end:
            remaining = t_end - t
            h = remaining if remaining <= 1.01 * h_opt else h_opt
            trial = scheme.trial(t, h)
            with np.errstate(all="ignore"):  # scale: the smaller of max|A| before and after
                size = max(SCALE_FLOOR, min(trial.amplitude, amplitude))
                error = trial.error / (ACCEPT_FRACTION * control.tolerance * size)
            accepted = bool(np.isfinite(error) and error <= 1.0)
            if accepted:
                self._accept(trial, t, h, h_opt, "adaptive")
                amplitude = trial.amplitude
                t = t_end if h == remaining else t + h
                self._t = t
            else:
                stats.rejected += 1
                scheme.reject(trial)
            factor = step_factor(error, order, accepted)
            clipped_and_accepted = h < h_opt and t == t_end
            h_opt = self._round(
                min(max(h * factor, h_opt if clipped_and_accepted else 0.0), control.dt_max)
            )
            self._dt = h_opt
            if h_opt < control.dt_min * max(1.0, abs(t)):
                self._blow_up(f"the step size collapsed to {h_opt:.3g} at t = {t:.6g}", t)
            if t < t_end and stats.trial_steps >= control.max_steps:
                self._blow_up(
                    f"max_steps = {control.max_steps} steps done by t = {t:.6g} with step "
                    f"size {h_opt:.3g} (max|A| = {max_abs(scheme.u):.3g}); about "
                    f"{(t_end - t) / h_opt:.3g} more needed to reach {t_end:.6g}: the "
                    "dynamics is too fast for the span (raise max_steps or the tolerance)",
                    t,
                )

    def _round(self, h: float) -> float:
        """h rounded down to the scheme's grid 2^(j/step_grid) (unchanged without one)."""
        grid = self.scheme.step_grid
        if grid is None:
            return h
        j = math.floor(grid * math.log2(h) + 1e-9)
        return 2.0 ** (j / grid)

    def _accept(self, trial: Trial, t: float, h: float, h_nominal: float, mode: str) -> None:
        """Check an accepted step (finite, bounds), count it and make it the current state."""
        scheme = self.scheme
        amplitude = trial.amplitude
        if not np.isfinite(amplitude):
            self._blow_up(f"non-finite values after a {mode} step h = {h:.3g} at t = {t:.6g}", t)
        self.statistics.steps += 1
        u_old, u_new = scheme.u, trial.u
        beyond = check_amplitude(self.control, amplitude, t + h, u_new.copy, (t, u_old.copy))
        if beyond is not None:
            self._blow_up(beyond, t + h, u_new)
        self.statistics.dt.add(h)
        scheme.accept(trial, t, h, h_nominal)

    def _blow_up(self, what: str, t: float, u: np.ndarray | None = None) -> None:
        """Raise BlowUpError with the cause named, the state ``u`` (default: the current)."""
        cause = self.describe_cause(t)
        state = (self.scheme.u if u is None else u).copy()
        raise BlowUpError(f"blow-up: {what}; cause: {cause}", t=t, state=state, cause=cause)


def check_amplitude(
    control: StepControl,
    amplitude: float,
    t_new: float,
    state: Callable[[], np.ndarray],
    before: tuple[float, Callable[[], np.ndarray]],
) -> str | None:
    """The bounds of an accepted step's max|A| (the one owner of their rule and wording).

    Raises :class:`AmplitudeStop` (with ``state()`` and ``before``'s time and state) past
    ``stop_amplitude``; returns the blow-up message past ``amplitude_bound`` (the caller
    raises :class:`BlowUpError` with its cause), else None.
    """
    if amplitude > control.stop_amplitude:
        msg = (
            f"max|A| = {amplitude:.4g} reached stop_amplitude = "
            f"{control.stop_amplitude:.4g} at t = {t_new:.6g}"
        )
        raise AmplitudeStop(
            msg, t=t_new, state=state(), amplitude=amplitude, bound=control.stop_amplitude,
            before=(before[0], before[1]()),
        )  # fmt: skip
    if amplitude > control.amplitude_bound:
        return (
            f"max|A| = {amplitude:.3g} exceeded amplitude_bound = "
            f"{control.amplitude_bound:.3g} at t = {t_new:.6g}"
        )
    return None
