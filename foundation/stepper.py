r"""The stepper contract: what every time integrator of the project is and guarantees.

A :class:`Stepper` holds the state of one integration — the time ``t`` and the solution ``y``
— and :meth:`Stepper.advance` carries it to a target time, reached exactly (the last step is
clipped to end on it), or stops early and says why in an :class:`Outcome` (a
:class:`Status` and a one-line message, the table of scipy's ``OdeSolver``:
``scipy/integrate/_ivp/base.py``). What its steps did is counted in a typed
:class:`Statistics` (a family adds its own counters in a subclass). Every stepper names its
error norm (:attr:`Stepper.error_norm`: what "error ≤ 1" means for an accepted step) and the
step it would try next (:attr:`Stepper.dt_next`, what a resumed run continues with).

*The families* (each registers its schemes on import, so ``import tdgl.core.stepping, hydro``
fills :data:`STEPPERS` with all of them; this module imports neither):

- :class:`tdgl.core.stepping.Controller` — the TDGL's pseudo-spectral schemes (etdrk4, etd35,
  dop853, lawson8) on the Fourier system; a stop raises (:class:`~tdgl.BlowUpError`,
  :class:`~tdgl.AmplitudeStop`, carrying the states py-pde's controller hands on);
- :class:`hydro.box_integrate.BoxStepper` — the shearing box's Rosenbrock–W methods (ROS2,
  ROS34PW2), per-mode 4×4 solves; a failure returns an outcome;
- :class:`hydro.radau.RadauStepper` — the 1D layering DNS (:mod:`hydro.integrate`) by scipy's
  Radau IIA, stepped directly (its stops, :class:`hydro.radau.Stop`, return an outcome).

*The registry.* A subclass registers by its class keyword ``name``
(``class RadauStepper(Stepper, name="radau")``); a stepper that runs several schemes chosen
by an argument registers each of their names with :func:`register`.

*One step-size rule.* :func:`step_factor` is the ratio of the next step to the last one for
an embedded pair whose error estimate is O(h^p): ``safety·error^(−1/p)`` within
[:data:`SHRINK`, :data:`GROW`] (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4). The TDGL
controller and the shearing box use it with the same constants; the Radau stepper keeps
scipy's own controller (its factor comes from the Newton iteration as well).

*What stays each family's own.* The error norm (:attr:`Stepper.error_norm`: the TDGL's
max-norm relative to max|A|, the box's weighted RMS over the modes, scipy's weighted RMS per
component); the step floor (the TDGL's ``dt_min``·max(1, |t|), raising; the box's
``STEP_FLOOR``·max(1, |target|), failing; scipy's spacing of floats, failing); how a target is
met (the TDGL and the box clip the last step to end on it, Radau reads it from the dense
output of the step that covers it, as ``solve_ivp`` with ``t_eval``); and the resume state
(the box's ``state()`` restarts exactly the same steps; the TDGL continues from ``dt_next``
and keeps its scheme's history in the process only; Radau's internal state is scipy's).

Standard library only (the bottom floor; the families bring numpy and scipy).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass
from enum import StrEnum
from typing import Any, ClassVar, NamedTuple

SAFETY = 0.9
"""Safety factor of the step-size rule."""
SHRINK, GROW = 0.2, 4.0
"""The smallest and the largest factor by which one step may change the step size."""
TINY_ERROR = 1e-6
"""Errors below this grow the step by :data:`GROW` (``safety·error^(−1/p)`` exceeds it there
for every order p ≤ 9, so this only spares the power of a zero error)."""


def step_factor(
    error: float,
    order: int,
    accepted: bool,
    *,
    safety: float = SAFETY,
    shrink: float = SHRINK,
    grow: float = GROW,
) -> float:
    """The next step over the last one, from the last step's error in its norm (≤ 1: accepted).

    Args:
        error: the error of the last trial step, in units of its tolerance (NaN or ∞ for a
            non-finite trial).
        order: p, the order of the error estimate (the exponent is −1/p).
        accepted: whether the step was accepted.
        safety: the safety factor.
        shrink: the smallest factor (also that of a non-finite error, and of a step rejected
            for a reason other than its error).
        grow: the largest factor (also that of an error below :data:`TINY_ERROR`).

    Returns:
        ``min(grow, safety·error^(−1/p))`` after an accepted step, ``max(shrink,
        safety·error^(−1/p))`` after one rejected for 1 < error < ∞, else ``shrink``.
    """
    if accepted:
        if error < TINY_ERROR:
            return grow
        return min(grow, safety * error ** (-1.0 / order))
    if 1.0 < error < math.inf:
        return max(shrink, safety * error ** (-1.0 / order))
    return shrink


class Status(StrEnum):
    """Why :meth:`Stepper.advance` returned (the values are the project's run statuses)."""

    REACHED = "tau_end"
    """the target time was reached"""
    STOPPED = "stopped"
    """a stopping condition of the run was met (an event); the state is where it was met"""
    FAILED = "failed"
    """the integration could not go on (the step collapsed, a non-physical state, the
    solver's own failure); the state is the last accepted one"""


MESSAGES = {
    Status.REACHED: "reached the target time",
    Status.STOPPED: "a stopping condition was met",
    Status.FAILED: "the integration failed",
}
"""The meaning of each :class:`Status` (like scipy's ``OdeSolver`` message table)."""


class Outcome(NamedTuple):
    """What :meth:`Stepper.advance` returns: unpacks as ``status, message``."""

    status: Status
    message: str
    """one line saying what happened (empty when the target was reached)"""

    @property
    def reached(self) -> bool:
        """bool: the target time was reached."""
        return self.status is Status.REACHED


REACHED = Outcome(Status.REACHED, "")
"""The outcome of an advance that reached its target."""


@dataclass
class Statistics:
    """What the steps of a stepper did (a family adds its own counters in a subclass)."""

    steps: int = 0
    """accepted steps"""
    rejected: int = 0
    """rejected trial steps"""
    rhs: int = 0
    """evaluations of the right-hand side"""
    wall: float = 0.0
    """seconds spent in :meth:`Stepper.advance`"""

    @property
    def trial_steps(self) -> int:
        """int: accepted and rejected steps."""
        return self.steps + self.rejected

    def as_dict(self) -> dict[str, Any]:
        """The counters by name."""
        return asdict(self)


STEPPERS: dict[str, type[Stepper]] = {}
"""Every registered scheme by name, with the :class:`Stepper` class that runs it (filled by
importing the families: ``import tdgl.core.stepping, hydro``)."""


def register(name: str, stepper: type[Stepper]) -> None:
    """Register the scheme ``name``, run by ``stepper``; ValueError if the name is taken."""
    if name in STEPPERS:
        msg = f"stepper name {name!r} is registered already ({STEPPERS[name].__qualname__})"
        raise ValueError(msg)
    STEPPERS[name] = stepper


class Stepper(ABC):
    """A time integrator of the project (the module docstring states the contract).

    A subclass supplies ``error_norm`` and implements ``t``, ``y``, ``dt_next`` and
    :meth:`advance`; it keeps its counters in ``statistics``.
    """

    name: str
    """the scheme (the class keyword of a single-scheme stepper, else set per instance)"""
    error_norm: ClassVar[str]
    """the norm in which an accepted step's error estimate is ≤ 1, in words"""
    statistics: Statistics

    def __init_subclass__(cls, name: str | None = None, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if name is not None:
            register(name, cls)
            cls.name = name

    @property
    @abstractmethod
    def t(self) -> float:
        """The time of the current state."""

    @property
    @abstractmethod
    def y(self) -> Any:
        """The solution at :attr:`t` (the family's representation of its state)."""

    @property
    @abstractmethod
    def dt_next(self) -> float:
        """The step the stepper would try next."""

    @abstractmethod
    def advance(self, t_target: float) -> Outcome:
        """Step until ``t = t_target`` (reached exactly), or stop early with the reason."""
