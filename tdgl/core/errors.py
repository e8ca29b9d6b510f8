"""Failures of a TDGL run, reported as exceptions that carry what a caller needs."""

from __future__ import annotations

from typing import Any


class BlowUpError(RuntimeError):
    """The amplitude exceeded its bound, or the time step collapsed.

    Attributes:
        t: the time reached (of the last valid state).
        state: the last valid field (finite everywhere), or its data array.
        cause: a short sentence naming the term held responsible.
        statistics: what the run's steps did up to here (a
            :class:`~tdgl.core.stepping.StepStatistics`, set by the solver; None before).
    """

    def __init__(self, message: str, *, t: float, state: Any, cause: str):
        super().__init__(message)
        self.t = t
        self.state = state
        self.cause = cause
        self.statistics: Any = None


class IllPosedError(ValueError):
    """The hybrid equation is ill-posed (anti-diffusion or poles) on part of the run.

    Attributes:
        intervals: list of ``(tau_start, tau_end, reason)`` where the problem is ill-posed.
        t_safe: the first time after which the run is well posed (``inf`` if never).
    """

    def __init__(self, message: str, *, intervals: list[tuple[float, float, str]], t_safe: float):
        super().__init__(message)
        self.intervals = intervals
        self.t_safe = t_safe


class AmplitudeStop(Exception):
    """max|A| reached the run's ``stop_amplitude``: the run ends there, as asked (a result).

    Used for the run's validity bound (a reconstructed field 10 % off its base value,
    docs/scenes.md): the state is finite and the equation fine, but its amplitude is past the
    point where it describes the flow.

    Attributes:
        t: the time of the first state beyond the bound.
        state: that state (a field, or its data array).
        amplitude: its max|A|.
        bound: the stop amplitude.
        before: (t, state) of the last accepted state within the bound, the start of the step
            that crossed it (None if unknown): a caller can locate the crossing from there.
        statistics: what the run's steps did up to here (a
            :class:`~tdgl.core.stepping.StepStatistics`, set by the solver; None before).
    """

    def __init__(
        self,
        message: str,
        *,
        t: float,
        state: Any,
        amplitude: float,
        bound: float,
        before: tuple[float, Any] | None = None,
    ):
        super().__init__(message)
        self.t = t
        self.state = state
        self.amplitude = amplitude
        self.bound = bound
        self.before = before
        self.statistics: Any = None
