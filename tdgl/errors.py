"""Failures of a TDGL run, reported as exceptions that carry what a caller needs."""

from __future__ import annotations

from typing import Any


class BlowUpError(RuntimeError):
    """The amplitude exceeded its bound, or the time step collapsed.

    Attributes:
        t: the time reached (of the last valid state).
        state: the last valid field (finite everywhere), or its data array.
        cause: a short sentence naming the term held responsible.
    """

    def __init__(self, message: str, *, t: float, state: Any, cause: str):
        super().__init__(message)
        self.t = t
        self.state = state
        self.cause = cause


class IllPosedError(ValueError):
    """The hybrid equation is ill-posed (anti-diffusion or poles) on part of the run.

    Attributes:
        intervals: list of ``(tau_start, tau_end, reason)`` where the problem is ill-posed.
        t_safe: the first time after which the run is well posed (``inf`` if never).
    """

    def __init__(self, message: str, *, intervals: list[tuple[float, float, str]],
                 t_safe: float):
        super().__init__(message)
        self.intervals = intervals
        self.t_safe = t_safe
