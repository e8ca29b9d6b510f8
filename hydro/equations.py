"""Eqs. hy1–hy4 with ∂x = 0 in flux form, for arrays (real or complex) and Taylor jets.

State: the conservative fields c = (ν, m, n, E) with m = ν(u − εy), n = νw, E = νθ/2, periodic
in the sheared frame. With P, q, χ of eq:stress, eq:heat, eq:chi at ∂x = 0,

    P_xy = −η*θ^{1/2} ∂_y u / 2,        P_yy = p*θ − (ξ* + η*/2) θ^{1/2} ∂_y w,
    q_y  = −κ*θ^{1/2} ∂_y θ − λ*θ^{3/2} ∂_y ν,                         ∂_y u = ε + ∂_y(m/ν),
    χ    = D_χ/(4√(2π)) ν²g θ^{1/2} [4θ − 3√(π/2) θ^{1/2} ∂_y w]       (eq:chi; another
           closure's χ = D_χ[χ0*θ^{3/2} − χ1*θ ∂_y w], coefficients.closure),

the equations read (eq:hy1; eq:hy2, x and y; eq:hy4 with eq:hy1 folded in)

    ∂_t ν = −∂_y n,
    ∂_t m = −∂_y(m w + P_xy) − ε n,
    ∂_t n = −∂_y(n w + P_yy),
    ∂_t E = −∂_y(E w + q_y) − P_xy ∂_y u − P_yy ∂_y w − χ.

The −εn in the m-equation is what is left of the advection of the base momentum νεy. Mean ν
and mean n are conserved exactly by the discretisation (∂_y of a periodic field has zero
mean), and with mean n = 0 so is mean m. D_χ is ε² (``"paper"``, the hydrodynamic limit
1 − e² = ε² of eq:theta0) or 1 − e² (``"literal"``),
:func:`coefficients.dissipation.dissipation_prefactor`.

Every function is written with ``+ − × ÷ **`` and :meth:`PeriodicGrid.derivative`, so it
evaluates on real arrays (the simulation), complex arrays (complex-step Jacobian) and
:class:`~foundation.jets.Jet` series in an amplitude (the weakly nonlinear reduction).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from coefficients.closure import Closure
from foundation.jets import Jet

from .grid import PeriodicGrid

Field = np.ndarray | Jet


def _taylor(nu0: np.ndarray, order: int, e: float, closure: Closure) -> dict[str, Jet]:
    """Taylor coefficients at ν0 (an array) of the closure's functions, up to `order` (λ*'s
    from a jet one order longer)."""
    series = closure.series(Jet.variable(nu0, order + 1), e)
    return {name: f.truncate(order) for name, f in series.items()}


def _compose(series: Jet, delta: Jet) -> Jet:
    """Σ_n series_n δⁿ by Horner's rule (δ has no constant term)."""
    out = Jet([series.c[-1], *([0.0] * delta.order)])
    for coefficient in reversed(series.c[:-1]):
        out = out * delta + coefficient
    return out


def transport(nu: Field, e: float, closure: Closure) -> dict[str, Field]:
    """p*, ξ*, η*, κ*, λ* and the dissipation's functions of the closure (Table
    tab:subfunctions and ν²g for the paper's) at ν (array or amplitude series).

    For a series ν(s) = ν(0) + δ(s), each function is the composition of its exact Taylor
    series at ν(0) (computed by :class:`~foundation.jets.Jet`) with δ, so that λ*'s
    d(ν²g)/dν needs no differentiation with respect to s.
    """
    if isinstance(nu, Jet):
        base = np.asarray(nu.c[0])
        delta = Jet([0.0, *nu.c[1:]])
        table = _taylor(base, nu.order, e, closure)
        return {name: _compose(table[name], delta) for name in closure.names}
    return closure.values(nu, e)


def primitive(c: list[Field]) -> list[Field]:
    """(ν, u − εy, w, θ) from the conservative (ν, m, n, E) (1D and 2D alike)."""
    nu, m, n, energy = c
    inv = 1.0 / nu
    return [nu, m * inv, n * inv, 2.0 * energy * inv]


@dataclass(frozen=True)
class FluxForm:
    """The discretised right-hand side of eq:hy1–eq:hy4 at ∂x = 0 (module docstring).

    Args:
        grid: the periodic grid.
        e: restitution coefficient (Table tab:subfunctions, and D_χ = 1 − e² if literal).
        eps: shear rate ε.
        chi_prefactor: D_χ of eq:chi (ε² or 1 − e²).
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
    """

    grid: PeriodicGrid
    e: float
    eps: float
    chi_prefactor: float
    closure: Closure

    primitive = staticmethod(primitive)

    def fluxes(self, c: list[Field]) -> dict[str, Field]:
        """P_xy, P_yy, q_y, χ and the gradients ∂_y u, ∂_y w at the state c."""
        d = self.grid.derivative
        nu, u, w, theta = self.primitive(c)
        tr = transport(nu, self.e, self.closure)
        du = d(u) + self.eps
        dw = d(w)
        sqrt_theta = theta**0.5
        p_xy = -0.5 * tr["eta"] * sqrt_theta * du
        p_yy = tr["p"] * theta - (tr["xi"] + 0.5 * tr["eta"]) * sqrt_theta * dw
        q_y = -tr["kappa"] * sqrt_theta * d(theta) - tr["lambda"] * theta * sqrt_theta * d(nu)
        chi = self.closure.dissipation(tr, theta, sqrt_theta, dw, self.chi_prefactor)
        return {"p_xy": p_xy, "p_yy": p_yy, "q_y": q_y, "chi": chi, "du": du, "dw": dw, "w": w}

    def rhs(self, c: list[Field]) -> list[Field]:
        """∂_t (ν, m, n, E), module docstring."""
        d = self.grid.derivative
        _, m, n, energy = c
        f = self.fluxes(c)
        w = f["w"]
        return [
            -d(n),
            -d(m * w + f["p_xy"]) - self.eps * n,
            -d(n * w + f["p_yy"]),
            -d(energy * w + f["q_y"]) - f["p_xy"] * f["du"] - f["p_yy"] * f["dw"] - f["chi"],
        ]
