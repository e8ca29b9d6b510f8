r"""``scheme="auto"``: the scheme chosen from what is known before the first step.

The two schemes that win somewhere (docs/benchmarks.md, "The automatic choice") are ETDRK4,
exact on the linear part and free of any stiffness limit, and Lawson8 (DOP853 with the
integrating factor), eighth order but with an error constant that grows with |h L̄|. What
decides between them, measured on the stencil systems of the work-precision scenes and their
variants (``benchmarks/method_choice.py``, ``docs/method_choice_generated.md``):

- the *stiffness ratio* ``S = max|L̂| / ν``: the fastest linear rate of the Fourier operator
  (all modes, ``L = σ + d s_ζζ + d1 s_ξξ + d2 s_ξζ`` at the start) against the rate of the
  dynamics ``ν = |σ| + |β| a² + |εγ| a⁴`` at the start's amplitude ``a = max|A|``. The step
  Lawson8's accuracy allows is ∝ tol^(1/8)/ν, and its error constant grows once that step
  times max|L̂| is large: it is chosen while ``S ≤ STIFF_RATIO·(1e-6/tol)^(1/8)`` (300 at
  1e-6; measured: Lawson8 faster at S = 6–110, even at 440, 8.5× slower at S ≈ 3·10⁴);
- the *tolerance*: above :data:`LOOSE_TOLERANCE` ETDRK4's fewer FFTs per step beat Lawson8's
  order (measured: Lawson8 1.16–1.40× slower at 1e-4, 0.86–0.91× at 1e-5 in 2D);
- *rows that evolve on their own with real coefficients* (1D, or 2D whose ξ-terms do not act:
  relaxational dynamics along ζ, kinks and their coarsening): ETDRK4 at every grid measured
  (Lawson8 1.3–1.9× slower at S = 6 … 1700 in 1D, 1.1–1.2× on the default scene's 64 rows;
  the cause is the dynamics, not the stiffness: the same grids with complex coefficients, or
  with the ξ-terms acting, choose Lawson8 rightly);
- *fixed steps*: ETDRK4 (stable at any step; no tolerance to read).

Real or complex arithmetic halves the cost of both schemes alike and does not enter; the grid
enters through max|L̂| and its dimension. ETD(3,5) and DOP853 are never chosen: ETD(3,5) was
slower than one of the two on every scene, DOP853 is stability limited where L is stiff.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .contract import DEFAULT, SCHEMES

AUTO = DEFAULT
"""The ``scheme`` value that chooses (the default)."""
CANDIDATES = ("etdrk4", "lawson8")
"""The schemes ``auto`` chooses among."""
STIFF_RATIO = 300.0
"""The largest stiffness ratio S = max|L̂|/ν at which Lawson8 is chosen, at tolerance 1e-6."""
LOOSE_TOLERANCE = 3e-5
"""Above this tolerance ETDRK4 is chosen."""


@dataclass(frozen=True)
class Choice:
    """The scheme ``auto`` chose and why."""

    scheme: str
    """the registered name chosen"""
    reason: str
    """one line: the numbers the rule read and the rule that decided"""
    stiffness: float
    """S = max|L̂|/ν (NaN where it was not needed)"""


def nonlinear_rate(sigma: complex, beta: complex, quintic: complex, amplitude: float) -> float:
    """ν = |σ| + |β|a² + |εγ|a⁴: the rate of the dynamics at amplitude a (floored at 1e-300)."""
    a2 = float(amplitude) ** 2
    return max(abs(sigma) + abs(beta) * a2 + abs(quintic) * a2 * a2, 1e-300)


def stiff_ratio_bound(tolerance: float) -> float:
    """The largest S at which Lawson8 is chosen: STIFF_RATIO·(1e-6/tolerance)^(1/8)."""
    return STIFF_RATIO * (1e-6 / tolerance) ** 0.125


def decide(
    linear_max: float,
    rate: float,
    tolerance: float,
    coupled: bool,
    real_coefficients: bool,
    adaptive: bool = True,
) -> Choice:
    """The rule of the module docstring on the numbers it reads.

    Args:
        linear_max: max|L̂| over the modes of the grid.
        rate: ν, :func:`nonlinear_rate`.
        tolerance: the step control's tolerance.
        coupled: the ξ-terms act (2D with d1, d2 not dropped): the rows do not evolve on
            their own.
        real_coefficients: σ, d, β, εγ (and d1, d2) all real.
        adaptive: error-controlled steps.
    """
    if not adaptive:
        return Choice("etdrk4", "fixed steps: ETDRK4 (stable at any step)", math.nan)
    s = linear_max / rate
    numbers = f"S = max|L̂|/ν = {linear_max:.3g}/{rate:.3g} = {s:.3g}"
    if tolerance > LOOSE_TOLERANCE:
        why = f"tolerance {tolerance:g} > {LOOSE_TOLERANCE:g}: fewer FFTs per step win"
        return Choice("etdrk4", f"ETDRK4 ({why}; {numbers})", s)
    if not coupled and real_coefficients:
        why = "rows on their own (no ξ-terms act), real coefficients: relaxational"
        return Choice("etdrk4", f"ETDRK4 ({why}; {numbers})", s)
    bound = stiff_ratio_bound(tolerance)
    if s > bound:
        return Choice("etdrk4", f"ETDRK4 (stiff: {numbers} > {bound:.3g})", s)
    return Choice("lawson8", f"Lawson8 (mildly stiff: {numbers} ≤ {bound:.3g})", s)


def linear_max(problem: Any, t: float) -> float:
    """max|L̂| of ``problem`` (a :class:`~tdgl.core.spectral.SpectralProblem`) at time t,
    with d1, d2 at t where they are not folded into the constant operator."""
    linear = problem.linear0
    if problem.has_hybrid_terms:  # (also where dropped: the bound of the start's rates)
        d1, d2 = (0j if f is None else complex(f(t)) for f in (problem.d1, problem.d2))
        linear = linear + d1 * problem.s_xx + d2 * problem.s_xz
    return float(np.abs(linear).max())


def coupled(problem: Any, t: float, drop_time: float) -> bool:
    """Whether the ξ-terms act on ``problem`` at t: time-dependent d1, d2 not yet dropped, or
    constant ones folded into an operator that varies along ξ."""
    if len(problem.shape) == 1:
        return False
    if problem.has_hybrid_terms:
        return t < drop_time
    linear = problem.linear0
    return not bool(np.all(linear == linear[:1]))


def choose(
    problem: Any,
    eq: Any,
    u: np.ndarray,
    t: float,
    drop_time: float,
    tolerance: float,
    real: bool,
    adaptive: bool,
) -> Choice:
    """The choice for ``problem`` of ``eq`` from the state ``u`` at t, the ξ-terms dropped
    from ``drop_time`` on (:func:`decide`)."""
    rate = nonlinear_rate(eq.sigma, eq.beta, eq.quintic, float(np.abs(u).max()))
    return decide(
        linear_max(problem, t), rate, tolerance, coupled(problem, t, drop_time), real, adaptive
    )


def scheme_arrays(name: str) -> int:
    """The grid-sized arrays the scheme ``name`` holds at once (``auto``: the most of its
    :data:`CANDIDATES`), for the resource estimate."""
    if name == AUTO:
        return max(SCHEMES[n].arrays for n in CANDIDATES)
    return SCHEMES[name].arrays
