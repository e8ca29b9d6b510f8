"""Eqs. hy1–hy4 in two dimensions, flux form, in the frame that moves with the uniform shear.

State: the conservative deviations c = (ν, m, n, E) with m = ν(u − εy), n = νw, E = νθ/2, as
functions of the sheared coordinates (:mod:`hydro.sheared_grid`). With the primitive fields
u' = m/ν, w = n/ν, θ = 2E/ν, the laboratory derivatives ∂_x, ∂_y (supplied as callables) and
the velocity gradient of the whole flow (∂_y u = ε + ∂_y u'),

    ∇·v = ∂_x u' + ∂_y w,   D'_xx = −D'_yy = (∂_x u' − ∂_y w)/2,   D'_xy = (ε + ∂_y u' + ∂_x w)/2,
    P_ij = [p*θ − ξ*θ^{1/2}∇·v] δ_ij − η*θ^{1/2} D'_ij                       (eq:stress)
    q_i = −κ*θ^{1/2}∂_iθ − λ*θ^{3/2}∂_iν                                      (eq:heat)
    χ = D_χ/(4√(2π)) ν²g θ^{1/2}[4θ − 3√(π/2) θ^{1/2}∇·v]                    (eq:chi)

(the functions and χ of the flow's closure, :mod:`coefficients.closure`; another closure's
χ = D_χ[χ0*θ^{3/2} − χ1*θ∇·v])

the equations read (eq:hy1; eq:hy2, x and y; eq:hy4 with eq:hy1 folded in)

    ∂_t ν = −∂_x(νu') − ∂_y n,
    ∂_t m = −∂_x(m u' + P_xx) − ∂_y(m w + P_xy) − ε n,
    ∂_t n = −∂_x(n u' + P_xy) − ∂_y(n w + P_yy),
    ∂_t E = −∂_x(E u' + q_x) − ∂_y(E w + q_y) − P:∇v − χ,
    P:∇v = P_xx ∂_x u' + P_xy (ε + ∂_y u' + ∂_x w) + P_yy ∂_y w.

The advection by the base flow εy∂_x is absorbed by the sheared frame; −εn is what is left of
advecting the base momentum (as in :mod:`hydro.equations`). With ∂_x = 0 these are exactly the
equations of :class:`hydro.equations.FluxForm`. Written with ``+ − × ÷ **`` and the derivative
callables only, they evaluate on real arrays (the simulation) and on Taylor jets whose
derivatives are Fourier multipliers (the linearisation per mode, :mod:`hydro.box_discretisation`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from coefficients.closure import Closure
from foundation.jets import Jet

from .equations import primitive, transport

Field = np.ndarray | Jet
Derivative = Callable[[Field], Field]


@dataclass(frozen=True)
class BoxFlux:
    """The 2D right-hand side of eq:hy1–eq:hy4 (module docstring).

    Args:
        e: restitution coefficient (Table tab:subfunctions).
        eps: shear rate ε.
        chi_prefactor: D_χ of eq:chi (ε² or 1 − e², :func:`coefficients.dissipation.
            dissipation_prefactor`).
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
    """

    e: float
    eps: float
    chi_prefactor: float
    closure: Closure

    primitive = staticmethod(primitive)

    def fluxes(
        self, c: list[Field], dx: Derivative, dy: Derivative
    ) -> tuple[list[tuple[Field, Field]], list[Field | None]]:
        """The fluxes (F_x, F_y) and the remaining terms S of each of (ν, m, n, E), so that
        ∂_t c = −∂_x F_x − ∂_y F_y + S (the module docstring; None: S = 0). A spectral code
        takes the divergence in Fourier space
        (:meth:`hydro.box_discretisation.BoxDiscretisation.rhs`), one forward transform per
        flux."""
        nu, m, n, energy = c
        _, u, w, theta = self.primitive(c)
        tr = transport(nu, self.e, self.closure)
        sqrt_theta = theta**0.5
        ux, uy, wx, wy = dx(u), dy(u) + self.eps, dx(w), dy(w)
        div = ux + wy
        shear = uy + wx  # 2 D'_xy
        bulk = tr["p"] * theta - tr["xi"] * sqrt_theta * div
        viscous = tr["eta"] * sqrt_theta
        p_xx = bulk - 0.5 * viscous * (ux - wy)
        p_yy = bulk + 0.5 * viscous * (ux - wy)
        p_xy = -0.5 * viscous * shear
        hot = tr["lambda"] * theta * sqrt_theta
        q_x = -tr["kappa"] * sqrt_theta * dx(theta) - hot * dx(nu)
        q_y = -tr["kappa"] * sqrt_theta * dy(theta) - hot * dy(nu)
        chi = self.closure.dissipation(tr, theta, sqrt_theta, div, self.chi_prefactor)
        work = p_xx * ux + p_xy * shear + p_yy * wy
        fluxes = [
            (m, n),
            (m * u + p_xx, m * w + p_xy),
            (n * u + p_xy, n * w + p_yy),
            (energy * u + q_x, energy * w + q_y),
        ]
        return fluxes, [None, -self.eps * n, None, -work - chi]

    def rhs(self, c: list[Field], dx: Derivative, dy: Derivative) -> list[Field]:
        """∂_t (ν, m, n, E) with the laboratory derivatives ``dx``, ``dy``."""
        fluxes, rest = self.fluxes(c, dx, dy)
        out = [-dx(fx) - dy(fy) for fx, fy in fluxes]
        return [o if r is None else o + r for o, r in zip(out, rest, strict=True)]
