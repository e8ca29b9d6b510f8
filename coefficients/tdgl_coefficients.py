"""The coefficients of the TDGL equations, as one plain value that any model can supply.

The hybrid equation eq:hybrid_GL5_red reads

    ∂τA = σ_c A + d̄1(τ) ∂ξ²A + d̄2(τ) ∂ξ∂ζA + d̄ ∂ζ²A + β̄ A|A|² + ε γ̄ A|A|⁴,

and the layering equation (eq:red_TDGL3_layer, first line of eq:GL5_red) is the same with
d̄1 = d̄2 = 0. :class:`TDGLCoefficients` holds these numbers and nothing else: no py-pde, no
granular physics, so that the ``tdgl`` package accepts it from any model.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import InitVar, dataclass, field

import numpy as np

from foundation.checks import complex_scalar, real_scalar
from foundation.renames import renamed


def _zero(tau: np.ndarray | float) -> np.ndarray | float:
    """d̄1 = d̄2 = 0 for every τ (a model without the hybrid ξ-terms)."""
    return np.zeros_like(np.asarray(tau, dtype=float)) if np.ndim(tau) else 0.0


@dataclass(frozen=True)
class TDGLCoefficients:
    """Coefficients of ∂τA = σA + d1(τ)∂ξ²A + d2(τ)∂ξ∂ζA + d∂ζ²A + βA|A|² + εγA|A|⁴.

    Args:
        sigma_c: linear growth rate σ_c (eq:dispersion at q_c, divided by ε²).
        d: diffusion constant d̄ along ζ (Table tab:TDGL_constants).
        beta: cubic coefficient β̄ (eq:leading, Table tab:TDGL_constants).
        gamma: quintic coefficient γ̄ (eq:leading5); the quintic term is ``eps * gamma``.
        eps: the small parameter ε multiplying the quintic term (1 for generic models).
        q_c: the wave number the coefficients were evaluated at (NaN if not applicable).
        d1: d̄1(τ), callable and vectorised over τ (eq:all_d1); zero by default.
        d2: d̄2(τ), callable and vectorised over τ (eq:all_d2); zero by default.
        route: which route produced the numbers ("analytic", "numeric", "integrated",
            "hydro-reduction", ...).
        method: the old spelling of ``route`` (a :class:`~foundation.renames.RenamedWarning`).

    Coefficients may be complex (complex Ginzburg–Landau models); the granular ones are real.

    Why beside :class:`~coefficients.flow.AmplitudeCoefficients`: that one holds σ_c, d̄, β̄,
    γ̄ as *arrays* over many parameter points (a sweep, no d̄1, d̄2); this one is the single
    point a TDGL equation is built from, with the τ-dependent d̄1, d̄2.
    """

    sigma_c: complex | float
    d: complex | float
    beta: complex | float
    gamma: complex | float = 0.0
    eps: float = 1.0
    q_c: float = float("nan")
    d1: Callable[[np.ndarray | float], np.ndarray | float] = field(default=_zero, repr=False)
    d2: Callable[[np.ndarray | float], np.ndarray | float] = field(default=_zero, repr=False)
    route: str = "given"
    method: InitVar[str | None] = None

    def __post_init__(self, method: str | None) -> None:
        if method is not None:
            renamed("TDGLCoefficients(method=)", "TDGLCoefficients(route=)")
            object.__setattr__(self, "route", method)
        for name in ("sigma_c", "d", "beta", "gamma"):
            value = getattr(self, name)
            if np.ndim(value) != 0:
                msg = f"TDGLCoefficients.{name} = {value!r} must be one finite number"
                raise ValueError(msg)
            complex_scalar(f"TDGLCoefficients.{name}", value)
        real_scalar("TDGLCoefficients.eps", self.eps, positive=True)
        for name in ("d1", "d2"):
            if not callable(getattr(self, name)):
                msg = (
                    f"TDGLCoefficients.{name} must be a callable of τ, got {getattr(self, name)!r}"
                )
                raise TypeError(msg)
