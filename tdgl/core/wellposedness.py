"""Is the hybrid equation well posed over a run? (d1 ≥ 0, PSD diffusion tensor, no poles).

eq:hybrid_GL5_red is parabolic only while the diffusion tensor D(τ) = [[d1, d2/2], [d2/2, d]]
is positive semidefinite; d̄1 can turn negative and d̄1, d̄2 can have poles where the
denominator of eqs. all_d1, all_d2 vanishes (docs/errata.md, item 6). For complex
coefficients the real parts are checked (they govern the growth of short waves).

The rule: d1, d2 are evaluated on a τ grid that is uniform over the span and geometrically
refined towards its start (where the non-layering mode decays). A grid point is bad where
Re d1 < −tol, where det Re D < −tol (tol = :data:`SIGN_TOLERANCE`·max(1, |d|)), or where d1
or d2 is non-finite or exceeds ``pole_bound`` in modulus; contiguous bad points form an
interval, reported between its neighbouring good points. The solver repeats the check at the
quadrature nodes of every step.

The sign of d̄1 is said in one place, :func:`negative_d1` (what is negative, from when to
when, how far, with that tolerance): the run's summary (through :meth:`HybridPlan.describe`)
and ``granular-tdgl coefficients`` print its sentence, and docs/scenes.md ("The default
scene") quotes it. At the default point (e = 0.99, ν0 = 0.4, ε = 0.01, closed forms) d̄1 < −tol
from τ = 0.384 to 1.149, and on short stretches between poles from τ = 0.354; after 1.149 it
is still negative but above −tol (−1.3e-8 at τ = 1 still counts as negative, −2.6e-64 at
τ = 2 does not).

This module is the one owner of the decision *whether, from when and until when* a hybrid run
is integrated with its ξ-terms: :func:`plan_hybrid` returns the verdict, the start (moved past an
ill-posed stretch if asked) and the drop time of the ξ-terms (:func:`hybrid_drop_time`); the
application (:mod:`granular_tdgl.problem`) and the py-pde solver adapter (:mod:`tdgl.core.solver`)
both call it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import IllPosedError

if TYPE_CHECKING:
    from .operators import SymbolKind

POLE_BOUND = 1e8
"""|d1|, |d2| above this (times max(1, |d|)) count as a pole."""
SIGN_TOLERANCE = 1e-12
"""Re d1 < −SIGN_TOLERANCE·max(1, |d|) counts as negative (anti-diffusion along ξ)."""
GRID_POINTS = 2049
"""Points of each of the uniform and the geometric part of the check grid."""
SIGN_POINTS = 20001
"""Uniform points on which :func:`negative_d1` resolves the negative stretches."""


def evaluate(f: Any, tau: np.ndarray) -> np.ndarray:
    """A coefficient function on an array of times, complex (zero for ``None``).

    Vectorised callables are called once; others are called point by point.
    """
    tau = np.asarray(tau, dtype=float)
    if f is None:
        return np.zeros(tau.shape, dtype=complex)
    try:
        with np.errstate(all="ignore"):
            values = np.asarray(f(tau), dtype=complex)
    except (TypeError, ValueError):
        values = None
    if values is None or values.shape != tau.shape:
        with np.errstate(all="ignore"):
            values = np.array([complex(f(float(s))) for s in tau.ravel()]).reshape(tau.shape)
    return values


def check_grid(t_start: float, t_end: float, points: int = GRID_POINTS) -> np.ndarray:
    """Sorted τ grid over [t_start, t_end], uniform plus geometrically refined at the start."""
    span = t_end - t_start
    uniform = np.linspace(t_start, t_end, points)
    geometric = t_start + np.geomspace(span * 1e-8, span, points)
    return np.unique(np.concatenate([uniform, geometric]))


def bad_points(d: complex, d1v: np.ndarray, d2v: np.ndarray) -> dict[str, np.ndarray]:
    """Masks of the points where the equation is ill posed, keyed by the reason."""
    tol = SIGN_TOLERANCE * max(1.0, abs(d))
    bound = POLE_BOUND * max(1.0, abs(d))
    finite = np.isfinite(d1v) & np.isfinite(d2v)
    with np.errstate(all="ignore"):
        pole = ~finite | (np.abs(d1v) > bound) | (np.abs(d2v) > bound)
        a, b = d1v.real, d2v.real
        negative = finite & ~pole & (a < -tol)
        det = a * d.real - 0.25 * b * b
        indefinite = finite & ~pole & ~negative & (det < -tol * max(1.0, abs(d)))
    masks = {
        "pole or non-finite value of d1/d2": pole,
        "d1(τ) < 0 (anti-diffusion along ξ)": negative,
        "diffusion tensor [[d1, d2/2], [d2/2, d]] not positive semidefinite": indefinite,
    }
    if d.real < 0:
        masks["Re d < 0 (anti-diffusion along ζ)"] = np.ones(d1v.shape, dtype=bool)
    return masks


@dataclass(frozen=True)
class WellPosedness:
    """Result of :func:`check_wellposed`.

    Args:
        intervals: ``(tau_start, tau_end, reason)`` of every ill-posed interval.
        t_safe: the first checked time after the last interval (``inf`` if it reaches the end).
        span: the checked time span.
    """

    intervals: tuple[tuple[float, float, str], ...]
    t_safe: float
    span: tuple[float, float]

    @property
    def ok(self) -> bool:
        """bool: whether no ill-posed interval was found"""
        return not self.intervals

    def describe(self) -> str:
        """The intervals as one readable sentence."""
        parts = [f"{reason} for τ ∈ [{a:.6g}, {b:.6g}]" for a, b, reason in self.intervals]
        return "; ".join(parts)


def _runs(bad: np.ndarray) -> list[tuple[int, int]]:
    """(first, stop) index pairs of the runs of True in ``bad``."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(int), [0]])))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))


def intervals_of(
    tau: np.ndarray, masks: dict[str, np.ndarray], refine: Any = None
) -> WellPosedness:
    """Group bad points of a sorted τ grid into intervals bounded by good neighbours.

    Args:
        tau: the sorted times.
        masks: bad-point masks keyed by reason (see :func:`bad_points`).
        refine: optional ``refine(good, bad) -> float`` moving an edge towards the boundary.

    Returns:
        The intervals and the first safe time.
    """
    bad = np.zeros(tau.shape, dtype=bool)
    for mask in masks.values():
        bad |= mask
    intervals = []
    t_safe = float(tau[0])
    for first, stop in _runs(bad):
        a = float(tau[first]) if first == 0 else float(tau[first - 1])
        b = float(tau[-1]) if stop == len(tau) else float(tau[stop])
        if refine is not None and first > 0:
            a = refine(a, float(tau[first]))
        if refine is not None and stop < len(tau):
            b = refine(b, float(tau[stop - 1]))
        reasons = ", ".join(r for r, m in masks.items() if m[first:stop].any())
        intervals.append((a, b, reasons))
        t_safe = b if stop < len(tau) else np.inf
    return WellPosedness(tuple(intervals), t_safe, (float(tau[0]), float(tau[-1])))


def check_wellposed(
    eq: Any, t_range: tuple[float, float], points: int = GRID_POINTS
) -> WellPosedness:
    """Check the diffusion tensor of ``eq`` over ``t_range`` on a fine τ grid.

    Args:
        eq: a TDGL equation (``d``, ``d1``, ``d2`` attributes; missing d1, d2 mean zero).
        t_range: the span (t_start, t_end) of the run.
        points: points of each part of the check grid.

    Returns:
        The ill-posed intervals found.
    """
    tau = check_grid(float(t_range[0]), float(t_range[1]), points)

    def refine(good: float, bad: float) -> float:
        return _refine_edge(eq, good, bad)

    return intervals_of(tau, _masks(eq, tau), refine=refine)


def _masks(eq: Any, tau: np.ndarray) -> dict[str, np.ndarray]:
    """The bad-point masks of ``eq`` on the times ``tau``."""
    d1v = evaluate(getattr(eq, "d1", None), tau)
    d2v = evaluate(getattr(eq, "d2", None), tau)
    return bad_points(complex(eq.d), d1v, d2v)


def _refine_edge(eq: Any, good: float, bad: float, iterations: int = 40) -> float:
    """Bisect between a good and a bad time; return the good end of the final bracket."""

    def is_bad(tau: float) -> bool:
        return any(mask[0] for mask in _masks(eq, np.array([tau])).values())

    return _bisect(is_bad, good, bad, iterations)


def _bisect(is_bad: Any, good: float, bad: float, iterations: int = 40) -> float:
    """The good end of the bracket [good, bad] after ``iterations`` bisections."""
    for _ in range(iterations):
        middle = 0.5 * (good + bad)
        if is_bad(middle):
            bad = middle
        else:
            good = middle
    return float(good)


@dataclass(frozen=True)
class NegativeD1:
    """Where Re d1(τ) < −tolerance on a span (:func:`negative_d1`).

    Args:
        stretches: ``(tau_start, tau_end)`` of every stretch, in order.
        lowest: ``(tau, Re d1)`` of the most negative value met (None if no stretch).
        tolerance: the threshold, :data:`SIGN_TOLERANCE`·max(1, |d|).
        span: the checked span.
    """

    stretches: tuple[tuple[float, float], ...]
    lowest: tuple[float, float] | None
    tolerance: float
    span: tuple[float, float]

    def describe(self) -> str:
        """The one sentence on the sign of d1 (run summary, ``granular-tdgl coefficients``)."""
        tol = f"{self.tolerance:.2g}"
        rule = f"the well-posedness tolerance {SIGN_TOLERANCE:g}·max(1, |d|)"
        if not self.stretches or self.lowest is None:
            return f"d1(τ) ≥ −{tol} ({rule}) for τ ∈ [{self.span[0]:.4g}, {self.span[1]:.4g}]"
        first, last = self.stretches[0], self.stretches[-1]
        text = f"d1(τ) < −{tol} ({rule}) for τ ∈ [{last[0]:.4g}, {last[1]:.4g}]"
        others = len(self.stretches) - 1
        if others:
            plural = "es" if others > 1 else ""
            text += f" and on {others} shorter stretch{plural} from τ = {first[0]:.4g}"
        text += f", down to {self.lowest[1]:.2g} (τ = {self.lowest[0]:.4g})"
        if last[1] < self.span[1]:
            text += f"; d1 ≥ −{tol} after τ = {last[1]:.4g}"
        return text


def negative_d1(eq: Any, t_range: tuple[float, float]) -> NegativeD1:
    """Where Re d1(τ) < −tol over ``t_range``: the one owner of what is said about its sign.

    The check grid (:func:`check_grid`) over the span finds the last negative time, refined by
    bisection; the stretches before it are resolved on :data:`SIGN_POINTS` uniform points
    from the start (with the check grid's points there), so the answer does not depend on how
    far the span reaches beyond them.

    Args:
        eq: a TDGL equation or coefficients (``d`` and ``d1`` attributes).
        t_range: the span (t_start, t_end).

    Returns:
        The stretches, the most negative value and the tolerance.
    """
    t_start, t_end = float(t_range[0]), float(t_range[1])
    tolerance = SIGN_TOLERANCE * max(1.0, abs(complex(eq.d)))
    d1 = getattr(eq, "d1", None)

    def negative(tau: np.ndarray) -> np.ndarray:
        values = evaluate(d1, tau)
        return np.isfinite(values) & (values.real < -tolerance)

    tau = check_grid(t_start, t_end)
    bad = np.flatnonzero(negative(tau))
    if d1 is None or bad.size == 0:
        return NegativeD1((), None, tolerance, (t_start, t_end))
    last = bad[-1]
    end = float(tau[-1])
    if last < len(tau) - 1:
        end = float(tau[last + 1])
        end = _bisect(lambda t: not negative(np.array([t]))[0], float(tau[last]), end)
    fine = np.union1d(np.linspace(t_start, end, SIGN_POINTS), tau[tau <= end])
    mask = negative(fine)
    stretches = tuple((float(fine[first]), float(fine[stop - 1])) for first, stop in _runs(mask))
    values = np.where(mask, evaluate(d1, fine).real, np.inf)
    lowest = int(np.argmin(values))
    return NegativeD1(stretches, (float(fine[lowest]), float(values[lowest])), tolerance,
                      (t_start, t_end))  # fmt: skip


ILLPOSED_POLICIES = ("refuse", "allow", "start-after")
"""What to do with an ill-posed stretch: raise, integrate through it, or start after it."""


@dataclass(frozen=True)
class HybridPlan:
    """The well-posedness decision of one hybrid run (:func:`plan_hybrid`).

    Args:
        t_start: where the run starts (moved past an ill-posed stretch by "start-after").
        drop_time: from this τ on the ξ-terms are left out (``inf``: kept to the end;
            ``-inf``: no ξ-terms act at all).
        rule: how ``drop_time`` was decided, as a phrase for reports.
        wellposedness: the verdict over [t_start, min(t_end, drop_time)].
        allow_illposed: whether the run integrates through the intervals of the verdict.
        skipped_intervals: the ill-posed intervals a "start-after" run starts behind.
    """

    t_start: float
    drop_time: float
    rule: str
    wellposedness: WellPosedness
    allow_illposed: bool = False
    skipped_intervals: tuple[tuple[float, float, str], ...] = ()

    def describe(self, eq: Any, t_range: tuple[float, float]) -> tuple[str, ...]:
        """The plan in words, for a run's summary: the sign of d1 (:func:`negative_d1` over
        the requested ``t_range``), where the run starts, when the ξ-terms act, and what that
        means for the structure along ξ. Empty where no ξ-terms act at all."""
        if self.drop_time == -np.inf:
            return ()
        sign = negative_d1(eq, t_range)
        lines = [f"ξ-terms: {sign.describe()}"]
        moved = " (equation.illposed = 'start-after')" if self.skipped_intervals else ""
        if self.allow_illposed:
            lines.append(
                f"integrated through it anyway (equation.illposed = 'allow'): "
                f"{self.wellposedness.describe()}"
            )
        if self.drop_time <= self.t_start:
            d1 = evaluate(getattr(eq, "d1", None), np.array([self.drop_time]))[0].real
            end = sign.stretches[-1][1] if sign.stretches else -np.inf
            unused = ""
            if end > self.drop_time:
                unused = f": the d1 < 0 after it (to τ = {end:.4g}) never acts"
            lines += [
                f"ξ-terms dropped from τ = {self.drop_time:.6g} on (d1 = {d1:.2g} there; "
                f"{self.rule}: the rest of them changes no Fourier mode by more than that), "
                f"where the run starts{moved}{unused}",
                "so no coupling along ξ acts in this run: every ξ-row evolves on its own, "
                "and the structure along ξ in its pictures is the initial state's, amplified "
                "row by row, not one the dynamics selects (whether that is physical is for a "
                "2D hydrodynamic simulation to say)",
            ]
        elif self.drop_time < float(t_range[1]):
            lines.append(
                f"the run starts at τ = {self.t_start:.6g}{moved}; the ξ-terms act until "
                f"τ = {self.drop_time:.6g} ({self.rule}), then every ξ-row evolves on its own"
            )
        else:
            lines.append(
                f"the run starts at τ = {self.t_start:.6g}{moved}; the ξ-terms act to the end"
            )
        return tuple(lines)


def hybrid_drop_time(
    eq: Any, symbol_bounds: tuple[float, float], t_range: tuple[float, float], hybrid_tol: float
) -> float:
    """The first time from which the ξ-terms may be dropped for the rest of the run.

    It is the first τ of the check grid with ``∫_τ^T (|d1| S1 + |d2| S2) ≤ hybrid_tol``
    (S1, S2 the largest moduli of the symbols of ∂ξ², ∂ξ∂ζ): dropping the terms then
    changes no Fourier mode by more than the relative amount ~hybrid_tol.

    Args:
        eq: the hybrid equation (``d1``, ``d2`` callables or None).
        symbol_bounds: (S1, S2) of the grid (:func:`tdgl.core.operators.hybrid_symbol_bounds`).
        t_range: the span (t_start, T) of the run.
        hybrid_tol: the allowed bound.

    Returns:
        The drop time (``inf`` if the terms must be kept to the end).
    """
    tau = check_grid(*t_range)
    s1, s2 = symbol_bounds
    d1v = evaluate(getattr(eq, "d1", None), tau)
    d2v = evaluate(getattr(eq, "d2", None), tau)
    rate = np.abs(d1v) * s1 + np.abs(d2v) * s2
    if not np.all(np.isfinite(rate)):
        return np.inf
    pieces = 0.5 * (rate[1:] + rate[:-1]) * np.diff(tau)
    tail = np.concatenate([np.cumsum(pieces[::-1])[::-1], [0.0]])
    first = np.flatnonzero(tail <= hybrid_tol)[0]
    return float(tau[first]) if first < len(tau) - 1 else np.inf


def plan_hybrid(
    eq: Any,
    shape: tuple[int, ...],
    spacing: tuple[float, ...],
    symbols: SymbolKind,
    t_range: tuple[float, float],
    *,
    hybrid_tol: float,
    hybrid_cutoff: float | None = None,
    illposed: str = "refuse",
) -> HybridPlan:
    """Decide the start, the ξ-term drop time and the well-posedness of a hybrid run.

    Args:
        eq: the TDGL equation (``d``, ``d1``, ``d2``).
        shape: the grid shape ((n_ξ, n_ζ); a 1D shape has no ξ-terms).
        spacing: the grid spacings.
        symbols: the Fourier symbols the solver uses ("spectral" or "stencil").
        t_range: the span (t_start, t_end) of the whole run.
        hybrid_tol: the bound of :func:`hybrid_drop_time`.
        hybrid_cutoff: a given drop time instead of the automatic rule.
        illposed: one of :data:`ILLPOSED_POLICIES`; "refuse" raises
            :class:`~tdgl.IllPosedError` (naming ``t_safe``), "allow" warns and integrates,
            "start-after" moves the start past the last ill-posed interval.

    Returns:
        The plan.
    """
    if illposed not in ILLPOSED_POLICIES:
        msg = f"illposed must be one of {ILLPOSED_POLICIES}, got {illposed!r}"
        raise ValueError(msg)
    t_start, t_end = float(t_range[0]), float(t_range[1])
    has_terms = len(shape) > 1 and (
        getattr(eq, "d1", None) is not None or getattr(eq, "d2", None) is not None
    )
    if not has_terms:
        verdict = WellPosedness((), t_start, (t_start, t_end))
        return HybridPlan(t_start, -np.inf, "no ξ-terms act", verdict)
    from .operators import hybrid_symbol_bounds  # numba: only where a plan is made

    bounds = hybrid_symbol_bounds(shape, spacing, symbols)
    skipped: tuple[tuple[float, float, str], ...] = ()
    for _ in range(3):
        if hybrid_cutoff is not None:
            drop, rule = float(hybrid_cutoff), "hybrid_cutoff"
        else:
            drop = hybrid_drop_time(eq, bounds, (t_start, t_end), hybrid_tol)
            rule = f"∫|d1|,|d2| tail ≤ hybrid_tol = {hybrid_tol:.3g}"
        checked = (t_start, min(t_end, drop))
        if drop <= t_start:
            verdict = WellPosedness((), t_start, (t_start, t_start))
            return HybridPlan(t_start, drop, rule, verdict, skipped_intervals=skipped)
        verdict = check_wellposed(eq, checked)
        if verdict.ok:
            return HybridPlan(t_start, drop, rule, verdict, skipped_intervals=skipped)
        if not np.isfinite(verdict.t_safe) and t_end >= drop:
            verdict = replace(verdict, t_safe=drop)
        if illposed == "allow":
            warnings.warn(_illposed_message(eq, verdict), RuntimeWarning, stacklevel=3)
            return HybridPlan(t_start, drop, rule, verdict, True, skipped)
        if illposed == "refuse" or not verdict.t_safe < t_end:
            raise IllPosedError(
                _illposed_message(eq, verdict),
                intervals=list(verdict.intervals),
                t_safe=verdict.t_safe,
            )
        skipped = verdict.intervals
        t_start = verdict.t_safe
    msg = f"{type(eq).__name__}: no well-posed start found after τ = {t_start:.6g}"
    raise IllPosedError(msg, intervals=list(skipped), t_safe=np.inf)


def _illposed_message(eq: Any, result: WellPosedness) -> str:
    """The sentence of an ill-posed run: where, and how to proceed."""
    advice = (
        f"start the run at t ≥ {result.t_safe:.6g} (t_range=({result.t_safe:.6g}, ...)) "
        if np.isfinite(result.t_safe)
        else ""
    )
    return (
        f"{type(eq).__name__} is ill posed: {result.describe()}. To proceed, {advice}"
        "or pass allow_illposed=True to integrate anyway (short waves then grow without "
        "bound)"
    )
