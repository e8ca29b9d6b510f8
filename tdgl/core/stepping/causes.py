"""What a blow-up is blamed on: an ill-posed stretch of d1, d2 met, else the growing term.

The controller raises :class:`~tdgl.BlowUpError` with the sentence :class:`BlowUpCause` makes
for the time t reached; the wording is this module's alone.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..spectral import SpectralProblem
from ..wellposedness import bad_points, evaluate, intervals_of


class BlowUpCause:
    """The cause of a blow-up of ``eq`` at time t, stepped on ``problem``.

    Args:
        eq: the equation (its coefficients name the growing term).
        problem: the Fourier-space problem (its d1, d2 and diffusion d).
        drop_time: from this time on the ξ-terms are left out (no ill-posedness after it).
    """

    def __init__(self, eq: Any, problem: SpectralProblem, drop_time: float):
        self.eq = eq
        self.problem = problem
        self.drop_time = drop_time if problem.has_hybrid_terms else -math.inf
        self.t_first = math.inf
        """the earliest time a run of this problem started from"""

    def started(self, t: float) -> None:
        """A run starts at t (the ill-posedness check samples only times covered)."""
        self.t_first = min(self.t_first, t)

    def __call__(self, t: float) -> str:
        return self.illposed(t) or blow_up_cause(self.eq)

    def illposed(self, t: float) -> str | None:
        """Name an ill-posed stretch or pole of d1, d2 just before t (None if there is none).

        Only times the run has covered, [max(t_first, t − span), t], are sampled: the
        coefficient functions need not be defined before the start (d̄1(τ) refuses τ < 0).
        """
        p = self.problem
        if not p.has_hybrid_terms or t >= self.drop_time:
            return None
        span = max(1e-3, 1e-3 * abs(t))
        times = np.linspace(max(self.t_first, t - span), t, 41)
        d1v, d2v = evaluate(p.d1, times), evaluate(p.d2, times)
        result = intervals_of(times, bad_points(p.d, d1v, d2v))
        if result.ok:
            return None
        return (
            f"ill-posed d1, d2 near τ = {t:.6g} ({result.describe()}), integrated with "
            "allow_illposed=True"
        )


def blow_up_cause(eq: Any) -> str:
    """Name the term responsible for a blow-up of ``eq`` (real parts of the coefficients)."""
    beta, quintic, sigma = eq.beta.real, eq.quintic.real, eq.sigma.real
    if quintic > 0:
        return f"quintic εγ > 0 (Re εγ = {quintic:.3g}): A|A|⁴ growth, finite-time blow-up"
    if beta > 0 and quintic == 0:
        return (
            f"β > 0 cubic growth (Re β = {beta:.3g}) with no quintic saturation (γ = 0): "
            "finite-time blow-up"
        )
    if beta > 0:
        return (
            f"β > 0 cubic growth (Re β = {beta:.3g}); the quintic term (Re εγ = "
            f"{quintic:.3g}) should saturate it, so the run is under-resolved or unstable"
        )
    if sigma > 0:
        return f"linear growth σ > 0 (Re σ = {sigma:.3g}) with saturating nonlinearity"
    return "no growing term: numerical instability (grid too coarse or tolerance too loose)"
