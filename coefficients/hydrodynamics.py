"""Nonlinear granular hydrodynamics and an independent *numerical* linearisation.

This module is a check on the paper's printed linear operator 𝓛(t) (Saitoh & Hayakawa 2011,
eq:linearized). It is derived only from the field equations eq:hy1, eq:hy2, eq:hy4, the
constitutive relations eq:stress, eq:heat, eq:chi, the deviatoric strain rate
D'_ij = (∂_j v_i + ∂_i v_j − δ_ij ∇·v)/2, the transport functions and dissipation of a
:class:`~coefficients.closure.Closure` (Table tab:subfunctions, transcribed in
:mod:`coefficients.transport`, by default) and its base temperature (eq:theta0). No printed
matrix of the paper is used.

Method
------
1. :func:`rhs` evaluates, at one point, the right-hand side ∂_t φ = F(φ, ∇φ, ∇∇φ) of the full
   nonlinear equations in the lab frame, φ = (ν, u, w, θ)::

       ∂_t ν = −v·∇ν − ν ∇·v                                   (eq:hy1)
       ∂_t v = −v·∇v − (1/ν) ∇·P                               (eq:hy2 divided by the full ν)
       ∂_t θ = −v·∇θ − (2/ν) [P:∇v + ∇·q + χ]                  (eq:hy4 divided by the full ν/2)

   The divergences ∇·P and ∇·q are not expanded by hand. The constitutive relations
   (:func:`constitutive`) are written once, generically, and evaluated on first-order
   forward-mode dual numbers (value, ∂_x, ∂_y) built from the point values, first and second
   derivatives of the fields; the ∂_x, ∂_y parts of P_ij and q_i then give ∂_j P_ji and ∂_j q_j
   with every product-rule term, including dη*/dν ∇ν, dξ*/dν ∇ν, dp*/dν ∇ν, dκ*/dν ∇ν,
   dλ*/dν ∇ν and the ∇θ^{1/2}, ∇θ^{3/2} terms. The ν-derivatives of the transport functions
   p*, ξ*, η*, κ*, λ* are exact: they are the first Taylor coefficients of the functions
   of :mod:`coefficients.transport` evaluated on a :class:`~foundation.jets.Jet`
   (λ* itself contains d(ν²g)/dν, so it is evaluated on an order-2 jet).

2. :func:`jacobian_blocks` differentiates F numerically with respect to its 24 arguments
   (4 values, 8 first and 12 = 3×4 second derivatives ∂_xx, ∂_xy, ∂_yy) at the base state of
   uniform shear φ0 = (ν0, εy, 0, θ0), ∇φ0 with only ∂_y u = ε, ∇∇φ0 = 0, by central
   differences with one Richardson extrapolation (error O(h⁴); F is a polynomial of degree
   ≤ 2 in the gradients, so only the ν- and θ-value derivatives carry truncation error).

3. :func:`linearized_operator` assembles, for a perturbation ∝ e^{i k·x},

       J(k) = ∂F/∂φ + Σ_j ∂F/∂(∂_j φ) (i k_j) + Σ_{j≤l} ∂F/∂(∂_j∂_l φ) (−k_j k_l),

   removes the explicit advection by the base flow (see below), and converts to the paper's
   real amplitudes φ̄ = (ν_k, u_k, w_k, θ_k), φ̂ = T φ̄, T = diag(1, i, i, 1): 𝓛 = T⁻¹ J T.

Kelvin modes and the advection term
-----------------------------------
About φ0 the linearised equation for φ̂ contains −εy ∂_x φ̂ (advection by the base flow
u0 = εy) and −ŵ ∂_y u0 = −ε ŵ in the u-equation. For φ̂ = φ̂_k(t) e^{i k(t)·x} with the
Kelvin wavevector k(t) = (k_x, k_y0 − ε t k_x) (eq:Kelvin), ∂_t φ̂ = [dφ̂_k/dt − i ε k_x y φ̂_k]
e^{i k·x}, and −εy ∂_x φ̂ = −i ε k_x y φ̂_k e^{i k·x}: the two y-dependent terms cancel, leaving
dφ̂_k/dt = J(k(t)) φ̂_k with J evaluated *without* the −u0 ∂_x term. The base-flow *gradient*
∂_y u0 = ε is kept everywhere (in −ŵ ε, in the viscous heating P:∇v, in the stress). In the
code the Jacobian is evaluated at a point y (default 0, where u0 = 0) and the advective part
−u0·𝟙 of ∂F/∂(∂_x φ) is removed explicitly, so the result is independent of y (Galilean
invariance; tested).

Dissipation convention
----------------------
The paper's θ0 (eq:theta0), 𝓛0 (c1, c2, c3 below eq:L2) and TDGL are written in the
hydrodynamic limit 1 − e² = ε²: the prefactor of χ (eq:chi) is ε² there, while e still enters
Table tab:subfunctions. ``dissipation="paper"`` uses that prefactor and the θ0 of
:func:`coefficients.transport.theta0`; ``dissipation="literal"`` keeps 1 − e² with e and ε
independent (θ0 = 0.0135 at e = 0.99, ε = 0.01, a different model). Both this module and the
direct simulation :mod:`hydro` default to ``"paper"``; the self-checks of the literal model
(tests/coefficients/test_hydrodynamics_selfcheck.py, test_linear_operator.py) ask for
``"literal"`` by name. :func:`dissipation_prefactor` is the single place where the choice is
made.

Division by ν
-------------
eq:hy2 and eq:hy4 are divided by the *full* ν and ν/2 before linearising, as written in
:func:`rhs`. Since the base state is stationary (F(φ0) = 0, eq:theta0), the perturbation of
the prefactor 1/ν multiplies a vanishing base residual, so at linear order this is identical
to dividing by ν0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from foundation.jets import Jet

from .closure import DEFAULT, Closure

__all__ = [
    "DISSIPATIONS",
    "Dissipation",
    "Dual",
    "base_temperature",
    "constitutive",
    "dissipation_prefactor",
    "jacobian_blocks",
    "linearized_operator",
    "pack_arguments",
    "rhs",
    "rhs_packed",
    "sound_speed_squared",
    "transport_with_derivatives",
    "uniform_shear_state",
]

Number = np.ndarray | float

NU, U, W, TH = range(4)
N_FIELDS = 4
N_ARGS = 4 + 2 * 4 + 3 * 4  # values, (∂x, ∂y), (∂xx, ∂xy, ∂yy)

#: Which prefactor the dissipation rate eq:chi carries: "paper" — ε², the hydrodynamic limit
#: 1 − e² = ε² in which the paper's θ0 (eq:theta0), 𝓛0 (c1, c2, c3) and TDGL are written;
#: "literal" — 1 − e² as printed in eq:chi, with e and ε independent.
Dissipation = Literal["paper", "literal"]
DISSIPATIONS: tuple[str, ...] = ("paper", "literal")


def dissipation_prefactor(
    e: np.ndarray | float, eps: np.ndarray | float | None, dissipation: str
) -> np.ndarray | float:
    """The prefactor of eq:chi: ε² for ``"paper"``, 1 − e² for ``"literal"``.

    Args:
        e: restitution coefficient.
        eps: shear rate ε (needed for ``"paper"``).
        dissipation: one of :data:`DISSIPATIONS`.

    Raises:
        ValueError: for an unknown convention, or ``"paper"`` without ε.
    """
    if dissipation == "literal":
        return 1.0 - e * e
    if dissipation == "paper":
        if eps is None:
            msg = "dissipation = 'paper' needs eps (its prefactor is eps**2, 1 - e**2 = eps**2)"
            raise ValueError(msg)
        return eps * eps
    msg = f"dissipation = {dissipation!r} is not one of {DISSIPATIONS}"
    raise ValueError(msg)


# --------------------------------------------------------------------------------------------
# Forward-mode dual numbers in the two spatial directions
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Dual:
    """First-order jet of a field at a point: value v and spatial derivatives (dx, dy).

    Arithmetic follows the product and chain rules, so a constitutive expression evaluated on
    duals yields its value and its exact ∂_x, ∂_y at that point.

    Attributes:
        v: value (array).
        dx: ∂_x of the value.
        dy: ∂_y of the value.
    """

    v: np.ndarray
    dx: np.ndarray
    dy: np.ndarray

    @staticmethod
    def _lift(other: Dual | Number) -> Dual:
        if isinstance(other, Dual):
            return other
        zero = np.zeros_like(np.asarray(other, dtype=float))
        return Dual(np.asarray(other, dtype=float), zero, zero)

    def __add__(self, other: Dual | Number) -> Dual:
        o = Dual._lift(other)
        return Dual(self.v + o.v, self.dx + o.dx, self.dy + o.dy)

    __radd__ = __add__

    def __neg__(self) -> Dual:
        return Dual(-self.v, -self.dx, -self.dy)

    def __sub__(self, other: Dual | Number) -> Dual:
        return self + (-Dual._lift(other))

    def __rsub__(self, other: Dual | Number) -> Dual:
        return Dual._lift(other) - self

    def __mul__(self, other: Dual | Number) -> Dual:
        if not isinstance(other, Dual):
            return Dual(self.v * other, self.dx * other, self.dy * other)
        return Dual(
            self.v * other.v,
            self.dx * other.v + self.v * other.dx,
            self.dy * other.v + self.v * other.dy,
        )

    __rmul__ = __mul__

    def __truediv__(self, other: Dual | Number) -> Dual:
        if not isinstance(other, Dual):
            return Dual(self.v / other, self.dx / other, self.dy / other)
        return self * other.reciprocal()

    def __rtruediv__(self, other: Dual | Number) -> Dual:
        return self.reciprocal() * other

    def reciprocal(self) -> Dual:
        """1/f."""
        return self.apply(1.0 / self.v, -1.0 / self.v**2)

    def __pow__(self, exponent: float) -> Dual:
        """f^a for real a (needs f > 0 for non-integer a)."""
        return self.apply(self.v**exponent, exponent * self.v ** (exponent - 1.0))

    def apply(self, value: np.ndarray, derivative: np.ndarray) -> Dual:
        """Chain rule: the dual of h(f) given h(f.v) and h'(f.v)."""
        return Dual(value, derivative * self.dx, derivative * self.dy)


def _power(x: Dual | np.ndarray, exponent: float) -> Dual | np.ndarray:
    return x**exponent


# --------------------------------------------------------------------------------------------
# Transport functions with exact ν-derivatives (Table tab:subfunctions)
# --------------------------------------------------------------------------------------------
def transport_with_derivatives(
    nu: np.ndarray | float, e: float, closure: Closure = DEFAULT
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Values and exact first ν-derivatives of the closure's functions.

    The derivatives are the first Taylor coefficients of Jets (:mod:`foundation.jets`); no
    finite differences are involved.

    Args:
        nu: area fraction ν (array).
        e: restitution coefficient.
        closure: g(ν), transport functions and dissipation (the paper's by default).

    Returns:
        Mapping name → (f(ν), f'(ν)) for every name of :attr:`Closure.names`: ``p``, ``xi``,
        ``eta``, ``kappa``, ``lambda`` and the dissipation's (``nu2g`` = ν²g(ν), the factor of
        χ in eq:chi; ``chi0``, ``chi1`` for Garzó & Dufty's).
    """
    jets = closure.series(Jet.variable(nu, 2), e)
    return {name: (np.asarray(f[0]), np.asarray(f[1])) for name, f in jets.items()}


def _compose(
    nu: Dual | np.ndarray, table: dict[str, tuple[np.ndarray, np.ndarray]]
) -> dict[str, Dual | np.ndarray]:
    """Transport functions of a dual (or plain) ν from tabulated values and derivatives."""
    if isinstance(nu, Dual):
        return {name: nu.apply(f, df) for name, (f, df) in table.items()}
    return {name: f for name, (f, _) in table.items()}


# --------------------------------------------------------------------------------------------
# Constitutive relations eq:stress, eq:heat, eq:chi
# --------------------------------------------------------------------------------------------
def constitutive(
    nu: Dual | np.ndarray,
    theta: Dual | np.ndarray,
    grad_nu: tuple,
    grad_u: tuple,
    grad_w: tuple,
    grad_theta: tuple,
    *,
    e: float,
    closure: Closure = DEFAULT,
    dissipation: Dissipation = "paper",
    eps: float | None = None,
) -> tuple[list[list], list, Dual | np.ndarray]:
    """Pressure tensor, heat flux and dissipation rate, eq:stress, eq:heat, eq:chi.

    Written once, generically: the arguments are plain arrays or :class:`Dual` numbers (then
    the outputs carry their spatial derivatives).

    Args:
        nu: area fraction ν.
        theta: granular temperature θ.
        grad_nu: (∂_x ν, ∂_y ν).
        grad_u: (∂_x u, ∂_y u).
        grad_w: (∂_x w, ∂_y w).
        grad_theta: (∂_x θ, ∂_y θ).
        e: restitution coefficient.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        dissipation: prefactor of χ, ``"literal"`` (1 − e²) or ``"paper"`` (ε²), see
            :func:`dissipation_prefactor`.
        eps: shear rate ε (needed for ``dissipation="paper"``).

    Returns:
        (P, q, χ) with P[i][j] = P_ij (i, j ∈ {x, y}), q[i] = q_i and χ.
    """
    nu_value = nu.v if isinstance(nu, Dual) else nu
    tr = _compose(nu, transport_with_derivatives(nu_value, e, closure))
    grad_v = ((grad_u[0], grad_u[1]), (grad_w[0], grad_w[1]))  # grad_v[i][j] = ∂_j v_i
    div_v = grad_v[0][0] + grad_v[1][1]
    sqrt_theta = _power(theta, 0.5)
    theta_32 = _power(theta, 1.5)

    # D'_ij = (∂_j v_i + ∂_i v_j − δ_ij ∇·v)/2
    d_dev = [
        [0.5 * (grad_v[i][j] + grad_v[j][i] - (div_v if i == j else 0.0)) for j in range(2)]
        for i in range(2)
    ]
    isotropic = tr["p"] * theta - tr["xi"] * sqrt_theta * div_v
    shear = tr["eta"] * sqrt_theta
    pressure = [
        [(isotropic if i == j else 0.0) - shear * d_dev[i][j] for j in range(2)] for i in range(2)
    ]
    heat_flux = [
        -tr["kappa"] * sqrt_theta * grad_theta[i] - tr["lambda"] * theta_32 * grad_nu[i]
        for i in range(2)
    ]
    chi = closure.dissipation(
        tr, theta, sqrt_theta, div_v, dissipation_prefactor(e, eps, dissipation)
    )
    return pressure, heat_flux, chi


# --------------------------------------------------------------------------------------------
# Right-hand side of eq:hy1, eq:hy2, eq:hy4
# --------------------------------------------------------------------------------------------
def rhs(
    phi: np.ndarray,
    grad: np.ndarray,
    hess: np.ndarray,
    *,
    e: float,
    closure: Closure = DEFAULT,
    dissipation: Dissipation = "paper",
    eps: float | None = None,
) -> np.ndarray:
    """Local right-hand side ∂_t φ = F(φ, ∇φ, ∇∇φ) of eq:hy1, eq:hy2, eq:hy4 (lab frame).

    The momentum equation eq:hy2 is divided by the full ν and the energy equation eq:hy4 by
    the full ν/2; the advective terms v·∇ are included. ∇·P and ∇·q are exact (dual numbers,
    see the module docstring).

    Args:
        phi: point values (ν, u, w, θ), shape (4, ...).
        grad: first derivatives, shape (2, 4, ...): grad[j, a] = ∂_j φ_a, j = x, y.
        hess: second derivatives, shape (3, 4, ...): (∂_xx, ∂_xy, ∂_yy) φ_a.
        e: restitution coefficient.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        dissipation: prefactor of χ (:func:`dissipation_prefactor`).
        eps: shear rate ε (needed for ``dissipation="paper"``).

    Returns:
        ∂_t φ, shape (4, ...).
    """
    phi = np.asarray(phi, dtype=float)
    grad = np.asarray(grad, dtype=float)
    hess = np.asarray(hess, dtype=float)
    xx, xy, yy = hess

    def field(a: int) -> Dual:
        return Dual(phi[a], grad[0, a], grad[1, a])

    def gradient(a: int) -> tuple[Dual, Dual]:
        # ∂_x φ_a and ∂_y φ_a as duals: their own gradients are rows of the Hessian
        return Dual(grad[0, a], xx[a], xy[a]), Dual(grad[1, a], xy[a], yy[a])

    pressure, heat_flux, chi = constitutive(
        field(NU),
        field(TH),
        gradient(NU),
        gradient(U),
        gradient(W),
        gradient(TH),
        e=e,
        closure=closure,
        dissipation=dissipation,
        eps=eps,
    )
    div_p = [pressure[0][i].dx + pressure[1][i].dy for i in range(2)]  # ∂_j P_ji
    div_q = heat_flux[0].dx + heat_flux[1].dy
    nu, u, w = phi[NU], phi[U], phi[W]
    grad_v = grad[:, U : W + 1]  # grad_v[j, i] = ∂_j v_i
    p_grad_v = sum(pressure[i][j].v * grad_v[j, i] for i in range(2) for j in range(2))
    advect = u * grad[0] + w * grad[1]  # v·∇φ_a
    div_v = grad[0, U] + grad[1, W]
    return np.stack(
        [
            -advect[NU] - nu * div_v,
            -advect[U] - div_p[0] / nu,
            -advect[W] - div_p[1] / nu,
            -advect[TH] - (p_grad_v + div_q + chi.v) / (0.5 * nu),
        ]
    )


def pack_arguments(phi: np.ndarray, grad: np.ndarray, hess: np.ndarray) -> np.ndarray:
    """Flatten (φ, ∇φ, ∇∇φ) into the 24-vector z = (φ, ∂_xφ, ∂_yφ, ∂_xxφ, ∂_xyφ, ∂_yyφ).

    Args:
        phi: shape (4, ...).
        grad: shape (2, 4, ...).
        hess: shape (3, 4, ...).

    Returns:
        Array of shape (24, ...).
    """
    phi = np.asarray(phi, dtype=float)
    tail = phi.shape[1:]
    return np.concatenate(
        [phi, np.reshape(grad, (8, *tail)), np.reshape(hess, (12, *tail))], axis=0
    )


def rhs_packed(
    z: np.ndarray,
    *,
    e: float,
    closure: Closure = DEFAULT,
    dissipation: Dissipation = "paper",
    eps: float | None = None,
) -> np.ndarray:
    """:func:`rhs` of packed arguments z (shape (24, ...)), see :func:`pack_arguments`."""
    z = np.asarray(z, dtype=float)
    tail = z.shape[1:]
    return rhs(
        z[:4],
        np.reshape(z[4:12], (2, 4, *tail)),
        np.reshape(z[12:], (3, 4, *tail)),
        e=e,
        closure=closure,
        dissipation=dissipation,
        eps=eps,
    )


def base_temperature(
    nu0: np.ndarray | float,
    e: float,
    eps: float,
    closure: Closure = DEFAULT,
    dissipation: Dissipation = "paper",
) -> np.ndarray | float:
    """Mean granular temperature θ0 of eq:theta0 for either dissipation convention.

    ``"literal"`` reads eq:theta0 with e and ε independent; ``"paper"`` is its hydrodynamic
    limit 1 − e² = ε² (:meth:`Closure.theta0`, independent of ε). Below, for the paper's
    closure; another closure balances the same heating against its own χ.

    θ0 = √(π/2) ε² η*(ν0)/((1 − e²) ν0² g(ν0)): the viscous heating −P:∇v = η*θ0^{1/2}ε²/2
    balances the dissipation χ = (1 − e²) ν0² g θ0^{3/2}/√(2π) of eq:chi (the self-check
    test verifies that the base state is stationary with it). It equals the hydrodynamic-limit
    value √(π/2) η*/(ν0² g) when 1 − e² = ε².

    Args:
        nu0: mean area fraction ν0.
        e: restitution coefficient (e < 1).
        eps: shear rate ε.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        dissipation: the prefactor of χ (:func:`dissipation_prefactor`).

    Returns:
        θ0.
    """
    if dissipation == "paper":
        return closure.theta0(nu0, e)
    dissipation_prefactor(e, eps, dissipation)  # validates the name
    return closure.theta0_literal(nu0, e, eps)


def uniform_shear_state(
    *,
    e: float,
    nu0: float,
    eps: float,
    closure: Closure = DEFAULT,
    y: float = 0.0,
    dissipation: Dissipation = "paper",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The uniform shear state φ0 = (ν0, εy, 0, θ0) at height y, with θ0 of eq:theta0.

    Args:
        e: restitution coefficient.
        nu0: mean area fraction.
        eps: dimensionless shear rate ε.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        y: height of the point (u0 = εy there).
        dissipation: the prefactor of χ (:func:`dissipation_prefactor`), which sets θ0.

    Returns:
        (φ0, ∇φ0, ∇∇φ0) with shapes (4,), (2, 4), (3, 4); only ∂_y u0 = ε is non-zero.
    """
    phi = np.array([nu0, eps * y, 0.0, float(base_temperature(nu0, e, eps, closure, dissipation))])
    grad = np.zeros((2, 4))
    grad[1, U] = eps
    return phi, grad, np.zeros((3, 4))


# --------------------------------------------------------------------------------------------
# Numerical Jacobian and the linear operator
# --------------------------------------------------------------------------------------------
def _step_scales(phi0: np.ndarray) -> np.ndarray:
    """Natural scale of each packed argument: ν0 for ν, √θ0 for u, w, θ0 for θ."""
    per_field = np.array([phi0[NU], np.sqrt(phi0[TH]), np.sqrt(phi0[TH]), phi0[TH]])
    return np.tile(per_field, N_ARGS // N_FIELDS)


def jacobian_blocks(
    *,
    e: float,
    nu0: float,
    eps: float,
    closure: Closure = DEFAULT,
    rel_step: float = 1e-3,
    y: float = 0.0,
    remove_advection: bool = True,
    dissipation: Dissipation = "paper",
) -> dict[str, np.ndarray]:
    """Numerical derivatives of F (eq:hy1–eq:hy4) at the uniform shear state.

    Central differences at steps h and 2h (h = rel_step × natural scale of each argument:
    ν0, √θ0, θ0) combined by Richardson extrapolation, D = [4 D(h) − D(2h)]/3.

    Args:
        e: restitution coefficient.
        nu0: mean area fraction ν0.
        eps: shear rate ε.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        rel_step: relative step h.
        y: height of the expansion point (u0 = εy).
        remove_advection: drop the explicit −u0 ∂_x term (cancelled by the Kelvin wavevector,
            eq:Kelvin; see the module docstring).
        dissipation: the prefactor of χ (:func:`dissipation_prefactor`).

    Returns:
        4×4 blocks ``"0"`` = ∂F/∂φ, ``"x"``, ``"y"`` = ∂F/∂(∂_{x,y}φ) and ``"xx"``, ``"xy"``,
        ``"yy"`` = ∂F/∂(∂_{xx,xy,yy}φ); entry [a, b] = ∂F_a/∂(· φ_b).
    """
    phi0, grad0, hess0 = uniform_shear_state(
        e=e, nu0=nu0, eps=eps, closure=closure, y=y, dissipation=dissipation
    )
    z0 = pack_arguments(phi0, grad0, hess0)
    h = rel_step * _step_scales(phi0)
    eye = np.eye(N_ARGS)
    # columns: z0 + s h_m e_m for s in (+1, −1, +2, −2), m = 0..23 (one vectorised call)
    signs = np.array([1.0, -1.0, 2.0, -2.0])
    dz = (signs[:, None, None] * (h[:, None] * eye)[None]).reshape(-1, N_ARGS)
    f = rhs_packed(
        z0[:, None] + dz.T,
        e=e,
        closure=closure,
        dissipation=dissipation,
        eps=eps,
    )
    f = f.reshape(N_FIELDS, 4, N_ARGS)
    d1 = (f[:, 0] - f[:, 1]) / (2.0 * h)
    d2 = (f[:, 2] - f[:, 3]) / (4.0 * h)
    jac = (4.0 * d1 - d2) / 3.0  # [field a, argument m]
    names = ("0", "x", "y", "xx", "xy", "yy")
    blocks = {name: jac[:, 4 * n : 4 * n + 4].copy() for n, name in enumerate(names)}
    if remove_advection:
        blocks["x"] += phi0[U] * np.eye(N_FIELDS)  # the −u0 ∂_x φ part of ∂F/∂(∂_x φ)
    return blocks


def linearized_operator(
    kx: np.ndarray | float,
    ky: np.ndarray | float,
    *,
    e: float,
    nu0: float,
    eps: float,
    closure: Closure = DEFAULT,
    rel_step: float = 1e-3,
    imag_tol: float = 1e-9,
    dissipation: Dissipation = "paper",
) -> np.ndarray:
    """Real 4×4 operator 𝓛 of eq:linearized, dφ̄/dt = 𝓛(k_x, k_y(t)) φ̄, computed numerically.

    The perturbation of the uniform shear state is φ̂ = (ν_k, i u_k, i w_k, θ_k) e^{i k(t)·x}
    with the Kelvin wavevector k(t) = (k_x, k_y0 − ε t k_x) of eq:Kelvin, whose time
    dependence cancels the advection εy ∂_x by the base flow (module docstring); the base
    shear ∂_y u0 = ε is retained. With the blocks of :func:`jacobian_blocks`,
    J = J0 + i(k_x Jx + k_y Jy) − (k_x² Jxx + k_x k_y Jxy + k_y² Jyy) and 𝓛 = T⁻¹ J T,
    T = diag(1, i, i, 1). ``ky`` is the *instantaneous* k_y(t).

    Args:
        kx: streamwise wavenumber (array broadcasting against ky).
        ky: instantaneous transverse wavenumber k_y(t).
        e: restitution coefficient.
        nu0: mean area fraction.
        eps: shear rate ε.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        rel_step: relative finite-difference step.
        imag_tol: tolerance on max|Im 𝓛| relative to max|𝓛| (ValueError above it).
        dissipation: the prefactor of χ (:func:`dissipation_prefactor`); ``"paper"`` gives
            the printed 𝓛0 at any (e, ε).

    Returns:
        Array of shape (..., 4, 4), real.
    """
    kx, ky = np.broadcast_arrays(np.asarray(kx, dtype=float), np.asarray(ky, dtype=float))
    b = jacobian_blocks(
        e=e,
        nu0=nu0,
        eps=eps,
        closure=closure,
        rel_step=rel_step,
        dissipation=dissipation,
    )
    kx_, ky_ = kx[..., None, None], ky[..., None, None]
    jac = (
        b["0"]
        + 1j * (kx_ * b["x"] + ky_ * b["y"])
        - (kx_**2 * b["xx"] + kx_ * ky_ * b["xy"] + ky_**2 * b["yy"])
    )
    t = np.array([1.0, 1j, 1j, 1.0])
    op = jac * t[None, :] / t[:, None]  # (T⁻¹ J T)_ab = J_ab T_b / T_a
    scale = max(float(np.max(np.abs(op))), np.finfo(float).tiny)
    imag = float(np.max(np.abs(op.imag)))
    if imag > imag_tol * scale:
        msg = f"linearised operator is not real: max|Im| = {imag:.3e}, max|L| = {scale:.3e}"
        raise ValueError(msg)
    return op.real


def sound_speed_squared(
    *,
    e: float,
    nu0: float,
    eps: float,
    closure: Closure = DEFAULT,
    dissipation: Dissipation = "paper",
) -> float:
    """Adiabatic sound speed² of the ideal (dissipationless) equations about (ν0, θ0).

    Linearising ∂_t ν = −ν0 ∇·v, ν0 ∂_t v = −∇(p*θ), (ν0/2) ∂_t θ = −p*θ0 ∇·v gives
    ∂_t² ∇·v = c² ∇²∇·v with c² = θ0 [p*'(ν0) + 2 p*(ν0)²/ν0²].

    Args:
        e: restitution coefficient.
        nu0: area fraction.
        eps: shear rate (only through θ0, eq:theta0).
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        dissipation: the prefactor of χ, which sets θ0 (:func:`dissipation_prefactor`).

    Returns:
        c².
    """
    th0 = float(base_temperature(nu0, e, eps, closure, dissipation))
    p, dp = (float(c) for c in transport_with_derivatives(nu0, e, closure)["p"])
    return th0 * (dp + 2.0 * p * p / nu0**2)
