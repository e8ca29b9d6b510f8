"""The ETDRK4 solver as a py-pde solver (name "etdrk4") and a plain entry point :func:`solve`.

``eq.solve(state, t_range=T, solver="etdrk4", tolerance=1e-8)`` works like py-pde's own
solvers: the controller drives the stepper between tracker interrupts, so trackers and
storage behave as usual. The stepper is pure numpy/scipy.fft (nothing is compiled) and
updates ``state.data`` in place. What the run did and skipped is recorded in ``solver.info``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from pde import ScalarField
from pde.solvers.base import SolverBase
from pde.tools.math import OnlineStatistics

from . import operators
from .errors import BlowUpError, IllPosedError
from .etdrk4 import ETDRK4, SpectralProblem, StepControl, blow_up_cause, hybrid_drop_time
from .wellposedness import require_wellposed


class ETDRK4Solver(SolverBase):
    """Pseudo-spectral fourth-order exponential integrator for the TDGL equations.

    See the design note in :mod:`tdgl.etdrk4`. Only periodic TDGL equations
    (:class:`~tdgl.LayeringTDGL`, :class:`~tdgl.HybridTDGL`) are supported.
    """

    name = "etdrk4"
    dt_default = 1e-3

    def __init__(self, pde: Any, *, backend: Any = "auto", adaptive: bool | None = None,
                 tolerance: float = 1e-6, symbols: str = "spectral",
                 amplitude_bound: float = 1e6, dt_min: float = 1e-12,
                 dt_max: float = math.inf, hybrid_tol: float | None = None,
                 hybrid_cutoff: float | None = None, allow_illposed: bool = False,
                 max_steps: int = 1_000_000, t_span: Any = None):
        """
        Args:
            pde: the TDGL equation.
            backend: ignored (the solver uses numpy/scipy.fft); accepted for py-pde.
            adaptive: error-controlled steps; ``None`` means adaptive unless ``dt`` is given.
            tolerance: local error tolerance of the adaptive control.
            symbols: "spectral" (exact Fourier derivatives) or "stencil" (the Fourier symbols
                of py-pde's second-order stencils: the semi-discrete system py-pde advances).
            amplitude_bound: max|A| at which the run stops with :class:`~tdgl.BlowUpError`.
            dt_min: relative step size below which the step is said to collapse.
            dt_max: the largest step.
            hybrid_tol: bound for dropping the ξ-terms (default 0.1·tolerance), see
                :func:`tdgl.etdrk4.hybrid_drop_time`.
            hybrid_cutoff: drop the ξ-terms from this time on instead (``inf``: never).
            allow_illposed: warn instead of raising :class:`~tdgl.IllPosedError`.
            max_steps: the most steps of one run; more raise :class:`~tdgl.BlowUpError`
                (a run whose step size is far too small for its span ends, not hangs).
            t_span: the span of the run (passed automatically by ``eq.solve``); without
                it, the well-posedness check is done per segment and the automatic drop
                rule is off.
        """
        super().__init__(pde, backend=backend)
        for attribute in ("sigma", "d", "beta", "quintic", "check_state"):
            if not hasattr(pde, attribute):
                msg = f"pde must be a TDGL equation (LayeringTDGL, HybridTDGL), got {pde!r}"
                raise TypeError(msg)
        for name, value in (("tolerance", tolerance), ("amplitude_bound", amplitude_bound),
                            ("max_steps", max_steps)):
            if not (isinstance(value, int | float) and value > 0):
                msg = f"{name} must be a positive number, got {value!r}"
                raise ValueError(msg)
        self.adaptive = adaptive
        self.symbols = operators.check_symbol_kind(symbols)
        self.control = StepControl(tolerance=tolerance, amplitude_bound=amplitude_bound,
                                   dt_min=dt_min, dt_max=dt_max, allow_illposed=allow_illposed,
                                   max_steps=int(max_steps))
        self.hybrid_tol = 0.1 * tolerance if hybrid_tol is None else hybrid_tol
        self.hybrid_cutoff = hybrid_cutoff
        self.t_span = _span(t_span) if t_span is not None else None

    def make_stepper(self, state: ScalarField, dt: float | None = None) -> Any:
        """Create the stepping function ``stepper(state, t_start, t_end) -> t``.

        Args:
            state: an example of the state (validated here).
            dt: the fixed step, or the initial trial step when adaptive.

        Returns:
            The stepper, which advances ``state.data`` in place.
        """
        eq = self.pde
        eq.check_state(state)
        adaptive = (dt is None) if self.adaptive is None else self.adaptive
        if dt is None:
            dt = self.dt_default
        self.control = dataclasses.replace(self.control, adaptive=adaptive)
        self.info.update(dt=float(dt), steps=0, dt_adaptive=adaptive, stochastic=False,
                         backend="numpy/scipy.fft (nothing compiled)", symbols=self.symbols,
                         method="ETDRK4 (Cox–Matthews), step-mean integrating factor",
                         tolerance=self.control.tolerance, skipped=[])
        if adaptive:
            self.info["dt_statistics"] = OnlineStatistics()
        if eq.quintic == 0:
            self.info["skipped"].append("quintic term (εγ = 0)")
        if eq.d.real < 0:
            msg = f"{type(eq).__name__} is ill posed: Re d < 0 (anti-diffusion along ζ)"
            raise IllPosedError(msg, intervals=[(-math.inf, math.inf, "Re d < 0")],
                                t_safe=math.inf)
        runner = _Runner(self, state)
        return runner.step


class _Runner:
    """The state of one stepping function: integrators, checks done, the next step size."""

    def __init__(self, solver: ETDRK4Solver, state: ScalarField):
        self.solver = solver
        self.grid = state.grid
        self.dt = solver.info["dt"]
        self.integrators: dict[bool, ETDRK4] = {}
        self.checked_until = -math.inf
        self.drop_time: float | None = None

    def _drop_time(self, problem: SpectralProblem) -> float:
        """When the ξ-terms are dropped (decided once per run, reported in info)."""
        solver = self.solver
        if self.drop_time is None:
            if not problem.has_hybrid_terms:
                self.drop_time = -math.inf
                if problem.s_xx is not None:
                    solver.info["skipped"].append("ξ-terms (no d1, d2 given)")
            elif solver.hybrid_cutoff is not None:
                self.drop_time = float(solver.hybrid_cutoff)
                rule = "hybrid_cutoff"
            elif solver.t_span is not None:
                self.drop_time = hybrid_drop_time(problem, solver.t_span, solver.hybrid_tol)
                rule = f"∫|d1|,|d2| tail ≤ hybrid_tol = {solver.hybrid_tol:.3g}"
            else:
                self.drop_time = math.inf
                rule = "run span unknown: automatic drop rule off"
            if problem.has_hybrid_terms:
                solver.info["hybrid_drop_time"] = self.drop_time
                if math.isfinite(self.drop_time):
                    solver.info["skipped"].append(
                        f"ξ-terms from τ = {self.drop_time:.6g} on ({rule})")
        return self.drop_time

    def _check(self, eq: Any, t_start: float, t_end: float) -> None:
        """Check well-posedness over the part of the run not checked yet."""
        span = self.solver.t_span or (t_start, t_end)
        begin = max(t_start, self.checked_until)
        end = min(max(span[1], t_end), self.drop_time)
        if end > begin:
            result = require_wellposed(eq, (begin, end),
                                       allow_illposed=self.solver.control.allow_illposed,
                                       wellposed_after=self.drop_time)
            self.solver.info["wellposedness"] = result.describe() or "well posed"
        self.checked_until = max(self.checked_until, end)

    def step(self, state: ScalarField, t_start: float, t_end: float) -> float:
        """Advance ``state`` (in place) from t_start to t_end and return the time reached."""
        solver, data = self.solver, state.data
        reduced = data.ndim == 2 and bool(np.all(data == data[:1]))
        if reduced not in self.integrators:
            shape = data.shape[-1:] if reduced else data.shape
            spacing = self.grid.discretization[-1:] if reduced else self.grid.discretization
            problem = SpectralProblem(solver.pde, shape, spacing, solver.symbols)
            drop = -math.inf if reduced else self._drop_time(problem)
            self.integrators[reduced] = ETDRK4(problem, solver.control, solver.info, drop,
                                               lambda: blow_up_cause(solver.pde))
            if reduced and solver.pde.has_hybrid_terms:
                solver.info["skipped"].append(
                    "ξ-direction: state has no ξ-variation, advanced as 1D (d1, d2 do not act)")
        integrator = self.integrators[reduced]
        if integrator.problem.has_hybrid_terms and self.drop_time is not None:
            self._check(solver.pde, t_start, t_end)
        u = data[0] if reduced else data
        try:
            u, t, self.dt = integrator.advance(u, t_start, t_end, self.dt)
        except BlowUpError as err:
            data[...] = err.state
            err.state = state.copy(label="last valid state")
            solver.info["stop_reason"] = str(err)
            raise
        data[...] = u
        solver.info["dt"] = min(self.dt, t_end - t_start) if solver.control.adaptive else self.dt
        return t


def _span(t_range: Any) -> tuple[float, float]:
    """(t_start, t_end) of a py-pde t_range (a number means (0, t_end))."""
    if np.ndim(t_range) == 0:
        return 0.0, float(t_range)
    t_start, t_end = t_range
    return float(t_start), float(t_end)


def solve(eq: Any, state: ScalarField, t_range: Any, *, dt: float | None = None,
          tolerance: float = 1e-6, tracker: Any = None, ret_info: bool = False,
          **options: Any) -> Any:
    """Solve a TDGL equation with the ETDRK4 solver (plain entry point for scripts).

    Args:
        eq: the equation (:class:`~tdgl.LayeringTDGL` or :class:`~tdgl.HybridTDGL`).
        state: the initial complex field (not modified).
        t_range: ``t_end`` or ``(t_start, t_end)``.
        dt: fixed step (adaptive stepping if None, unless ``adaptive`` is given).
        tolerance: local error tolerance of the adaptive control.
        tracker: py-pde trackers (none by default).
        ret_info: also return the diagnostics dictionary.
        **options: further :class:`ETDRK4Solver` options (symbols, amplitude_bound, ...).

    Returns:
        The final field, and with ``ret_info`` also the diagnostics.
    """
    return eq.solve(state.copy(), t_range, dt=dt, tracker=tracker, solver=ETDRK4Solver,
                    ret_info=ret_info, tolerance=tolerance, **options)
