"""The nonlinear granular hydrodynamics at a point: eq:hy1, eq:hy2, eq:hy4 and their closure.

Derived only from the field equations eq:hy1, eq:hy2, eq:hy4, the constitutive relations
eq:stress, eq:heat, eq:chi, the deviatoric strain rate D'_ij = (∂_j v_i + ∂_i v_j − δ_ij ∇·v)/2
and the transport functions and dissipation of a :class:`~coefficients.closure.Closure`
(Table tab:subfunctions, transcribed in :mod:`coefficients.transport`, by default); no printed
matrix of the paper is used. :func:`rhs` evaluates, at one point, the right-hand side
∂_t φ = F(φ, ∇φ, ∇∇φ) of the full nonlinear equations in the lab frame, φ = (ν, u, w, θ)::

    ∂_t ν = −v·∇ν − ν ∇·v                                   (eq:hy1)
    ∂_t v = −v·∇v − (1/ν) ∇·P                               (eq:hy2 divided by the full ν)
    ∂_t θ = −v·∇θ − (2/ν) [P:∇v + ∇·q + χ]                  (eq:hy4 divided by the full ν/2)

The divergences ∇·P and ∇·q are not expanded by hand. The constitutive relations
(:func:`constitutive`) are written once, generically, and evaluated on first-order
forward-mode dual numbers (value, ∂_x, ∂_y; :class:`~coefficients.dual.Dual`) built from the
point values, first and second derivatives of the fields; the ∂_x, ∂_y parts of P_ij and q_i
then give ∂_j P_ji and ∂_j q_j with every product-rule term, including dη*/dν ∇ν, dξ*/dν ∇ν,
dp*/dν ∇ν, dκ*/dν ∇ν, dλ*/dν ∇ν and the ∇θ^{1/2}, ∇θ^{3/2} terms. The ν-derivatives of the
transport functions p*, ξ*, η*, κ*, λ* are exact: they are the first Taylor coefficients of the
functions of :mod:`coefficients.transport` evaluated on a :class:`~foundation.jets.Jet`
(λ* itself contains d(ν²g)/dν, so it is evaluated on an order-2 jet).

Division by ν
-------------
eq:hy2 and eq:hy4 are divided by the *full* ν and ν/2 before linearising, as written in
:func:`rhs`. Since the base state is stationary (F(φ0) = 0, eq:theta0), the perturbation of
the prefactor 1/ν multiplies a vanishing base residual, so at linear order this is identical
to dividing by ν0.
"""

from __future__ import annotations

import numpy as np

from foundation.jets import Jet

from .closure import DEFAULT, Closure
from .dissipation import Dissipation, base_temperature, dissipation_prefactor
from .dual import Dual

NU, U, W, TH = range(4)
N_FIELDS = 4
N_ARGS = 4 + 2 * 4 + 3 * 4  # values, (∂x, ∂y), (∂xx, ∂xy, ∂yy)


def _power(x: Dual | np.ndarray, exponent: float) -> Dual | np.ndarray:
    return x**exponent


# Transport functions with exact ν-derivatives (Table tab:subfunctions)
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


# Constitutive relations eq:stress, eq:heat, eq:chi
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


# Right-hand side of eq:hy1, eq:hy2, eq:hy4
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
