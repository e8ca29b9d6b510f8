"""The spectral solver as a py-pde solver (name "spectral") and a plain entry point :func:`solve`.

``eq.solve(state, t_range=T, solver="spectral", tolerance=1e-8)`` works like py-pde's own
solvers: py-pde's controller drives the stepper between tracker interrupts, so trackers and
storage behave as usual. The stepper advances the Fourier-space system of the equation with a
registered scheme (``scheme``, :mod:`tdgl.core.stepping`; by default "auto": ETDRK4 or
Lawson8, chosen per problem before the first step, :mod:`tdgl.core.stepping.choice`, and
said in ``info["scheme_choice"]``) under the one step-size controller, and updates
``state.data`` in place. What the run did is counted in :attr:`SpectralSolver.statistics`
(typed) and copied into ``solver.info`` (py-pde's dictionary, with what was skipped);
``info["dt_next"]`` is the step the controller would try next, so a run cut into segments
continues with it (pass it as ``dt`` together with ``adaptive=True``) and takes the steps of
one call over the span. Constant d1, d2 (sampled over the span) are folded into the constant
operator once.

The old spellings work with a notice (:func:`foundation.renames.renamed`): the solver name
"etdrk4" (:class:`ETDRK4Name`, the same solver) and the keyword ``method=``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from pde import ScalarField
from pde.solvers.base import SolverBase

from foundation.renames import renamed

from . import operators, transforms
from .errors import AmplitudeStop, BlowUpError, IllPosedError
from .spectral import SpectralProblem, constant_hybrid_coefficients, real_coefficients
from .stepping import AUTO, DEFAULT, Controller, StepControl, StepStatistics
from .stepping import scheme as scheme_class
from .stepping.causes import BlowUpCause
from .stepping.choice import choose
from .timespan import check_t_range
from .wellposedness import HybridPlan, plan_hybrid

ARITHMETIC = ("auto", "complex")
"""Values of the ``arithmetic`` option."""


class SpectralSolver(SolverBase):
    """Pseudo-spectral solver of the TDGL equations: a registered scheme on the Fourier system.

    See :mod:`tdgl.core.stepping` (the schemes and the controller) and
    :mod:`tdgl.core.spectral` (the system). Only periodic TDGL equations
    (:class:`~tdgl.LayeringTDGL`, :class:`~tdgl.HybridTDGL`) are supported.
    """

    name = "spectral"
    dt_default = 1e-3

    def __init__(
        self,
        pde: Any,
        *,
        backend: Any = "auto",
        adaptive: bool | None = None,
        tolerance: float = 1e-6,
        symbols: str = "spectral",
        amplitude_bound: float = 1e6,
        stop_amplitude: float = math.inf,
        dt_min: float = 1e-12,
        dt_max: float = math.inf,
        hybrid_tol: float | None = None,
        hybrid_cutoff: float | None = None,
        allow_illposed: bool = False,
        max_steps: int = 1_000_000,
        arithmetic: str = "auto",
        scheme: str = DEFAULT,
        method: str | None = None,
        fft_workers: int = 1,
        t_span: Any = None,
    ):
        """
        Args:
            pde: the TDGL equation.
            backend: ignored (the solver uses its FFTs and its own numba kernels); accepted
                for py-pde.
            adaptive: error-controlled steps; ``None`` means adaptive unless ``dt`` is given.
            tolerance: local error tolerance of the adaptive control.
            symbols: "spectral" (exact Fourier derivatives) or "stencil" (the Fourier symbols
                of py-pde's second-order stencils: the semi-discrete system py-pde advances).
            amplitude_bound: max|A| at which the run stops with :class:`~tdgl.BlowUpError`.
            stop_amplitude: max|A| at which the run ends with :class:`~tdgl.AmplitudeStop`
                (an outcome the caller asked for, such as the run's validity bound).
            dt_min: relative step size below which the step is said to collapse.
            dt_max: the largest step.
            hybrid_tol: bound for dropping the ξ-terms (default 0.1·tolerance), see
                :func:`tdgl.core.wellposedness.hybrid_drop_time`.
            hybrid_cutoff: drop the ξ-terms from this time on instead (``inf``: never).
            allow_illposed: warn instead of raising :class:`~tdgl.IllPosedError`.
            max_steps: the most steps of one run; more raise :class:`~tdgl.BlowUpError`
                (a run whose step size is far too small for its span ends, not hangs).
            arithmetic: "auto" steps in real arithmetic (real FFTs, an exactly real result)
                when every coefficient and the state are real, else complex; "complex"
                always uses complex FFTs. ``info["arithmetic"]`` says which ran.
            scheme: "auto" (the default: ETDRK4 or Lawson8, chosen from the operator's
                stiffness, the tolerance and the grid before the first step,
                :mod:`tdgl.core.stepping.choice`; ``info["scheme_choice"]`` says which and
                why, ``info["scheme"]`` is the name that ran) or a name of
                :data:`tdgl.core.stepping.SCHEMES`: "etdrk4" (Cox–Matthews), "etd35"
                (Whalen–Brio–Moloney, fifth order), "dop853" (explicit, adaptive only: an
                independent integrator of the same system) or "lawson8" (DOP853 with the
                integrating factor: the fastest where L is mildly stiff); docs/benchmarks.md
                says where each is faster. ``info["method"]`` says which ran.
            method: the old spelling of ``scheme`` (a notice; it wins when given).
            fft_workers: threads of the FFTs (1: single-threaded, like py-pde's numba
                solvers; 2 on a two-core machine: docs/benchmarks.md).
            t_span: the span of the run (passed automatically by ``eq.solve``); without
                it, the well-posedness check is done per segment and the automatic drop
                rule is off.
        """
        super().__init__(pde, backend=backend)
        if method is not None:
            renamed("method=", "scheme=")
            scheme = method
        for attribute in ("sigma", "d", "beta", "quintic", "check_state"):
            if not hasattr(pde, attribute):
                msg = f"pde must be a TDGL equation (LayeringTDGL, HybridTDGL), got {pde!r}"
                raise TypeError(msg)
        for name, value in (
            ("tolerance", tolerance),
            ("amplitude_bound", amplitude_bound),
            ("stop_amplitude", stop_amplitude),
            ("max_steps", max_steps),
        ):
            if not (isinstance(value, int | float) and value > 0):
                msg = f"{name} must be a positive number, got {value!r}"
                raise ValueError(msg)
        if arithmetic not in ARITHMETIC:
            msg = f"arithmetic must be one of {ARITHMETIC}, got {arithmetic!r}"
            raise ValueError(msg)
        self.scheme = None if scheme == AUTO else scheme_class(scheme)
        """the scheme class (None for "auto" until the first step chooses it)"""
        self.arithmetic = arithmetic
        self.scheme_name = scheme
        self.fft_workers = transforms.check_workers(fft_workers)
        self.adaptive = adaptive
        self.symbols = operators.check_symbol_kind(symbols)
        self.control = StepControl(
            tolerance=tolerance,
            amplitude_bound=amplitude_bound,
            stop_amplitude=stop_amplitude,
            dt_min=dt_min,
            dt_max=dt_max,
            allow_illposed=allow_illposed,
            max_steps=int(max_steps),
        )
        self.hybrid_tol = 0.1 * tolerance if hybrid_tol is None else hybrid_tol
        self.hybrid_cutoff = hybrid_cutoff
        self.t_span = check_t_range(t_span) if t_span is not None else None
        self.statistics = StepStatistics()
        """what the steps of the last stepper did (typed; copied into ``info``)"""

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
        self.statistics = StepStatistics()
        self.info.update(
            dt=float(dt),
            dt_adaptive=adaptive,
            stochastic=False,
            backend=f"{transforms.backend_name()} FFTs + numba kernels",
            symbols=self.symbols,
            method="auto (chosen at the first step)"
            if self.scheme is None
            else self.scheme.description,
            tolerance=self.control.tolerance,
            **self.statistics.as_info(),
        )
        if self.scheme is not None and self.scheme.adaptive_only and not adaptive:
            msg = f"scheme {self.scheme_name!r} is adaptive only: got a fixed step dt = {dt!r}"
            raise ValueError(msg)
        if eq.quintic == 0:
            self.info["skipped"].append("quintic term (εγ = 0)")
        if eq.d.real < 0:
            msg = f"{type(eq).__name__} is ill posed: Re d < 0 (anti-diffusion along ζ)"
            raise IllPosedError(
                msg, intervals=[(-math.inf, math.inf, "Re d < 0")], t_safe=math.inf
            )
        runner = _Runner(self, state)
        return runner.step


class _Runner:
    """The state of one stepping function: controllers, the hybrid plan, the next step size."""

    def __init__(self, solver: SpectralSolver, state: ScalarField):
        self.solver = solver
        self.grid = state.grid
        self.dt = solver.info["dt"]
        self.controllers: dict[tuple[bool, bool], tuple[Controller, BlowUpCause]] = {}
        self.real_coefficients: bool | None = None
        self.plan: HybridPlan | None = None

    def _plan(self, t_start: float, t_end: float) -> HybridPlan:
        """The well-posedness plan of the run (decided once, reported in info)."""
        if self.plan is not None:
            return self.plan
        solver, eq = self.solver, self.solver.pde
        cutoff = solver.hybrid_cutoff
        if cutoff is None and solver.t_span is None:
            cutoff = math.inf
        plan = plan_hybrid(
            eq,
            self.grid.shape,
            self.grid.discretization,
            solver.symbols,
            plan_span(solver, t_start, t_end),
            hybrid_tol=solver.hybrid_tol,
            hybrid_cutoff=cutoff,
            illposed="allow" if solver.control.allow_illposed else "refuse",
        )
        info = solver.info
        if not eq.has_hybrid_terms:
            if self.grid.dim == 2:
                info["skipped"].append("ξ-terms (no d1, d2 given)")
        else:
            info["hybrid_drop_time"] = plan.drop_time
            info["wellposedness"] = plan.wellposedness.describe() or "well posed"
            if math.isfinite(plan.drop_time):
                rule = (
                    plan.rule
                    if solver.t_span is not None or solver.hybrid_cutoff
                    else ("run span unknown: automatic drop rule off")
                )
                info["skipped"].append(f"ξ-terms from τ = {plan.drop_time:.6g} on ({rule})")
        self.plan = plan
        return plan

    def _real_coefficients(self, plan: HybridPlan, t_start: float, t_end: float) -> bool:
        """Whether real arithmetic is allowed: option "auto" and real coefficients (once)."""
        solver = self.solver
        if self.real_coefficients is None:
            self.real_coefficients = solver.arithmetic == "auto" and real_coefficients(
                solver.pde, plan_span(solver, t_start, t_end), plan.drop_time
            )
        return self.real_coefficients

    def _controller(
        self, plan: HybridPlan, reduced: bool, real: bool, u: np.ndarray, t_start: float,
        t_end: float,
    ) -> tuple[Controller, BlowUpCause]:  # fmt: skip
        """The controller of a (reduced or full, real or complex) state, of the ``scheme``."""
        solver = self.solver
        shape = self.grid.shape[-1:] if reduced else self.grid.shape
        spacing = self.grid.discretization[-1:] if reduced else self.grid.discretization
        problem = SpectralProblem(
            solver.pde, shape, spacing, solver.symbols, real=real, workers=solver.fft_workers
        )
        drop = -math.inf if reduced else plan.drop_time
        if not reduced and problem.has_hybrid_terms and drop == math.inf:
            constants = constant_hybrid_coefficients(solver.pde, plan_span(solver, t_start, t_end))
            if constants is not None:
                problem.fold_constant_hybrid(*constants)
                solver.info["constant_hybrid_terms"] = True
                solver.info["skipped"].append(
                    "time dependence of d1, d2 (constant over the span: stepped as a "
                    "constant operator)"
                )
        if reduced and solver.pde.has_hybrid_terms:
            solver.info["skipped"].append(
                "ξ-direction: state has no ξ-variation, advanced as 1D (d1, d2 do not act)"
            )
        stats = solver.statistics
        cause = BlowUpCause(solver.pde, problem, drop)
        scheme = solver.scheme
        if scheme is None:
            choice = choose(
                problem, solver.pde, u, t_start, drop, solver.control.tolerance,
                real_coefficients(solver.pde, plan_span(solver, t_start, t_end), drop),
                solver.control.adaptive,
            )  # fmt: skip
            scheme = scheme_class(choice.scheme)
            solver.info["scheme_choice"] = f"auto: {choice.reason}"
            solver.info["method"] = scheme.description
        stepper = scheme(problem, solver.control, stats, drop)
        return Controller(stepper, solver.control, stats, cause), cause

    def step(self, state: ScalarField, t_start: float, t_end: float) -> float:
        """Advance ``state`` (in place) from t_start to t_end and return the time reached."""
        solver, data = self.solver, state.data
        plan = self._plan(t_start, t_end)
        reduced = data.ndim == 2 and bool(np.all(data == data[:1]))
        real = self._real_coefficients(plan, t_start, t_end) and not np.any(data.imag)
        key = (reduced, real)
        u = data[0] if reduced else data
        if key not in self.controllers:
            self.controllers[key] = self._controller(plan, reduced, real, u, t_start, t_end)
        controller, cause = self.controllers[key]
        solver.info["method"] = controller.scheme.description
        solver.info["scheme"] = controller.scheme.name
        solver.info["arithmetic"] = (
            "real (real coefficients and state: real-to-complex FFTs, Im A = 0 exactly)"
            if real
            else "complex"
        )
        if real:
            u = np.ascontiguousarray(u.real)
        cause.started(t_start)
        problem = controller.scheme.problem
        transforms = problem.transforms
        try:
            controller.start(u, t_start, self.dt)
            controller.advance(t_end)
            u, t, self.dt = controller.y, controller.t, controller.dt_next
        except (BlowUpError, AmplitudeStop) as err:
            if getattr(err, "before", None) is not None:
                t_before, before = err.before
                err.before = (t_before, state.copy(label="last state within the bound"))
                err.before[1].data[...] = before
            data[...] = err.state
            err.state = state.copy(label="last valid state")
            err.statistics = solver.statistics
            solver.info["stop_reason"] = str(err)
            raise
        finally:
            solver.statistics.transforms += problem.transforms - transforms
            solver.info.update(solver.statistics.as_info())
        data[...] = u
        solver.info["dt"] = min(self.dt, t_end - t_start) if solver.control.adaptive else self.dt
        solver.info["dt_next"] = self.dt
        return t


class ETDRK4Name(SpectralSolver):
    """The spectral solver under its old py-pde name "etdrk4" (a notice, then the same)."""

    name = "etdrk4"

    def __init__(self, pde: Any, **options: Any):
        renamed('solver="etdrk4"', 'solver="spectral"')
        super().__init__(pde, **options)


def plan_span(solver: SpectralSolver, t_start: float, t_end: float) -> tuple[float, float]:
    """The span of the run: the one passed by ``eq.solve``, else this segment."""
    return solver.t_span or (t_start, t_end)


def solve(
    eq: Any,
    state: ScalarField,
    t_range: Any,
    *,
    dt: float | None = None,
    tolerance: float = 1e-6,
    tracker: Any = None,
    ret_info: bool = False,
    **options: Any,
) -> Any:
    """Solve a TDGL equation with the spectral solver (plain entry point for scripts).

    Args:
        eq: the equation (:class:`~tdgl.LayeringTDGL` or :class:`~tdgl.HybridTDGL`).
        state: the initial complex field (not modified).
        t_range: ``t_end`` or ``(t_start, t_end)``.
        dt: fixed step (adaptive stepping if None, unless ``adaptive`` is given).
        tolerance: local error tolerance of the adaptive control.
        tracker: py-pde trackers (none by default).
        ret_info: also return the diagnostics dictionary.
        **options: further :class:`SpectralSolver` options (scheme, symbols, ...).

    Returns:
        The final field, and with ``ret_info`` also the diagnostics.
    """
    return eq.solve(
        state.copy(),
        t_range,
        dt=dt,
        tracker=tracker,
        solver=SpectralSolver,
        ret_info=ret_info,
        tolerance=tolerance,
        **options,
    )
