r"""The stepper contract: what a time-stepping scheme supplies and what the controller does.

Every scheme advances the Fourier-space system ``∂τ Â = L(τ) Â + N̂(A)`` of one
:class:`~tdgl.core.spectral.SpectralProblem` (the same symbols, transforms and arithmetic for
all of them), and one controller (:class:`~tdgl.core.stepping.controller.Controller`) drives
every scheme: the split of scipy's ``OdeSolver`` (``scipy/integrate/_ivp/base.py``: a solver
documents its rules, a subclass supplies ``_step_impl``), of rkstiff's ``StiffSolverAS`` and its
``_Etd35Diagonal`` coefficients, and of py-pde's error estimate, adaptive stepper and step
adjuster.

*A scheme supplies* (a subclass of :class:`Scheme`, registered by its class keyword
``name``, ``class ETDRK4(Scheme, name="etdrk4")``; :data:`SCHEMES` is the registry, read by the
solver adapter, the scene validator and the resource estimate):

- ``description``: one line for the run's summary (``info["method"]``);
- ``estimate_order`` p: the error estimate of a trial step of size h is O(h^p) (the controller's
  step-size exponent is −1/p);
- ``step_grid``: adaptive steps are rounded down to powers of 2^(1/step_grid) (schemes whose
  weights depend on h cache them per step size), or None;
- ``adaptive_only``: the scheme refuses fixed steps;
- ``arrays``: the most complex grid-sized arrays it holds at once, its weight cache included
  (the resource estimate's solver memory, :mod:`granular_tdgl.resources`);
- :meth:`Scheme.start`: take the physical field A at t as the current state;
- :meth:`Scheme.trial`: one step of size h from the current state, returned as a
  :class:`Trial` (A at t + h, its max|A|, and the max-norm of the embedded error estimate
  unless ``estimate=False``); the current state is not changed;
- :meth:`Scheme.accept` / :meth:`Scheme.reject`: the trial becomes the current state, or is
  dropped (a scheme may recycle the trial's memory).

A trial step never raises for a bad result: non-finite values show as a non-finite error or
amplitude, and the controller rejects or stops. A scheme raises only for its own refusals
(:class:`~tdgl.IllPosedError` for coefficients met during the run).

*The controller guarantees* (:mod:`tdgl.core.stepping.controller`; it is the TDGL's
:class:`foundation.stepper.Stepper`): after ``start(u, t, dt)``, ``advance(t_end)`` brings the
field to ``t_end`` (reached exactly), and ``dt_next`` is the step it would try next (pass it as
``dt`` of the next start to continue the step sequence); accepted steps have a finite
amplitude within ``amplitude_bound`` and ``stop_amplitude``; the run ends with
:class:`~tdgl.AmplitudeStop` past ``stop_amplitude``, with :class:`~tdgl.BlowUpError` past
``amplitude_bound``, on non-finite values of an accepted step, on a collapse of the step size
below ``dt_min`` and after ``max_steps`` steps; what it did is counted in a
:class:`StepStatistics` (typed: no shared dictionary; the contract's
:class:`foundation.stepper.Statistics` and the TDGL's own counters), which the py-pde adapter
copies into ``solver.info`` and the errors carry.

*The registry.* Each scheme is also registered in :data:`foundation.stepper.STEPPERS`, run by
the controller (:mod:`tdgl.core.stepping`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar, NamedTuple

import numpy as np
from pde.tools.math import OnlineStatistics

from foundation.stepper import Statistics

from ..spectral import SpectralProblem


@dataclass(frozen=True)
class StepControl:
    """Options of the step-size control.

    Args:
        tolerance: local error tolerance, relative to max|A|.
        adaptive: embedded error control; else fixed steps of ``dt``.
        dt_min: steps below this (times max(1, |t|)) count as a collapse (blow-up).
        dt_max: the largest step allowed.
        amplitude_bound: max|A| beyond which the run stops with a BlowUpError.
        stop_amplitude: max|A| at which the run ends with an AmplitudeStop (a result).
        allow_illposed: integrate through ill-posed d1, d2 instead of raising.
        max_steps: the most (accepted and rejected) steps of one run; more raise a
            BlowUpError (the step size is too small for the span: the run would not end).
    """

    tolerance: float = 1e-6
    adaptive: bool = True
    dt_min: float = 1e-12
    dt_max: float = math.inf
    amplitude_bound: float = 1e6
    stop_amplitude: float = math.inf
    allow_illposed: bool = False
    max_steps: int = 1_000_000


@dataclass
class StepStatistics(Statistics):
    """What the steps of a run did (counted by the controller and the scheme): the contract's
    counters (``rhs`` counts the evaluations of N̂, each a transform pair, or one forward
    transform of a known field) and the TDGL's own."""

    transforms: int = 0
    """FFTs (forward and inverse)"""
    phi_evaluations: int = 0
    """φ-weight sets computed (exponential schemes)"""
    phi_reused: int = 0
    """φ-weight sets read from the cache"""
    trial_steps_with_xi_terms: int = 0
    """trial steps with time-dependent ξ-terms (d1, d2 acting)"""
    dt: OnlineStatistics = field(default_factory=OnlineStatistics)
    """the accepted step sizes"""
    skipped: list[str] = field(default_factory=list)
    """work the run left out, one sentence each (the quintic term, ξ-terms, …)"""

    def as_info(self) -> dict[str, Any]:
        """The counters as py-pde's ``solver.info`` entries (its dictionary contract; py-pde
        reads the step sizes as an ``OnlineStatistics``)."""
        return {
            "steps": self.steps,
            "steps_rejected": self.rejected,
            "nonlinear_evaluations": self.rhs,
            "transforms": self.transforms,
            "phi_evaluations": self.phi_evaluations,
            "phi_reused": self.phi_reused,
            "trial_steps_with_xi_terms": self.trial_steps_with_xi_terms,
            "dt_statistics": self.dt,
            "skipped": self.skipped,
        }


class Trial(NamedTuple):
    """A trial step of a scheme (the current state is unchanged until it is accepted)."""

    u: np.ndarray
    """A at t + h (physical space)"""
    amplitude: float
    """max|A| at t + h (NaN if A has a NaN)"""
    error: float
    """max|δ| of the embedded error estimate (absolute; NaN without an estimate)"""
    data: Any
    """what the scheme needs to make the trial its current state"""


SCHEMES: dict[str, type[Scheme]] = {}
"""The registered schemes by name (filled by importing :mod:`tdgl.core.stepping`)."""
DEFAULT = "auto"
"""The default ``scheme``: chosen per problem before the first step
(:mod:`tdgl.core.stepping.choice`); every other value is a name of :data:`SCHEMES`."""


class Scheme:
    """Base of the time-stepping schemes (see the module docstring for the contract).

    Args:
        problem: the Fourier-space equation.
        control: the step-size options (a scheme reads ``allow_illposed``).
        statistics: where the scheme counts its work.
        drop_time: from this time on the ξ-terms are left out.
    """

    name: ClassVar[str]
    description: ClassVar[str]
    estimate_order: ClassVar[int]
    step_grid: ClassVar[int | None] = None
    adaptive_only: ClassVar[bool] = False
    arrays: ClassVar[int]

    def __init_subclass__(cls, name: str | None = None, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if name is not None:
            if name in SCHEMES:
                msg = f"scheme name {name!r} is registered already ({SCHEMES[name].__name__})"
                raise ValueError(msg)
            cls.name = name
            SCHEMES[name] = cls

    def __init__(
        self,
        problem: SpectralProblem,
        control: StepControl,
        statistics: StepStatistics,
        drop_time: float,
    ):
        self.problem = problem
        self.control = control
        self.statistics = statistics
        self.drop_time = drop_time if problem.has_hybrid_terms else -math.inf

    @property
    def u(self) -> np.ndarray:
        """A of the current state (physical space)."""
        raise NotImplementedError

    def start(self, u: np.ndarray, t: float) -> None:
        """Take the physical field ``u`` at ``t`` as the current state (``u`` is not
        modified, not kept for reuse)."""
        raise NotImplementedError

    def trial(self, t: float, h: float, estimate: bool = True) -> Trial:
        """One step of size h from the current state at t."""
        raise NotImplementedError

    def accept(self, trial: Trial, t: float, h: float, h_nominal: float) -> None:
        """Make ``trial`` (a step h from t) the current state; ``h_nominal`` is the step the
        controller meant to take (h is smaller when clipped to end a segment)."""
        raise NotImplementedError

    def reject(self, trial: Trial) -> None:
        """Drop ``trial`` (its memory may be reused)."""


def scheme_names() -> tuple[str, ...]:
    """The values of ``scheme``: the default ("auto") first, then the registered names
    alphabetical."""
    return (DEFAULT, *sorted(SCHEMES))


def scheme(name: str) -> type[Scheme]:
    """The scheme registered as ``name``; ValueError naming ``scheme`` and the choices."""
    if name not in SCHEMES:
        msg = f"scheme must be one of {scheme_names()}, got {name!r}"
        raise ValueError(msg)
    return SCHEMES[name]
