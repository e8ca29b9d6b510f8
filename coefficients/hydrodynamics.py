"""An independent *numerical* linearisation of the granular hydrodynamics.

This module is a check on the paper's printed linear operator 𝓛(t) (Saitoh & Hayakawa 2011,
eq:linearized). It linearises the nonlinear equations at a point of
:mod:`coefficients.field_equations` (eq:hy1, eq:hy2, eq:hy4 with eq:stress, eq:heat, eq:chi
and a :class:`~coefficients.closure.Closure`) about its base temperature (eq:theta0,
:mod:`coefficients.dissipation`). No printed matrix of the paper is used.

Method
------
1. :func:`jacobian_blocks` differentiates F numerically with respect to its 24 arguments
   (4 values, 8 first and 12 = 3×4 second derivatives ∂_xx, ∂_xy, ∂_yy) at the base state of
   uniform shear φ0 = (ν0, εy, 0, θ0), ∇φ0 with only ∂_y u = ε, ∇∇φ0 = 0, by central
   differences with one Richardson extrapolation (error O(h⁴); F is a polynomial of degree
   ≤ 2 in the gradients, so only the ν- and θ-value derivatives carry truncation error).

2. :func:`linearized_operator` assembles, for a perturbation ∝ e^{i k·x},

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
"""

from __future__ import annotations

import numpy as np

from .closure import DEFAULT, Closure
from .dissipation import DISSIPATIONS, Dissipation, base_temperature
from .field_equations import (
    N_ARGS,
    N_FIELDS,
    NU,
    TH,
    U,
    pack_arguments,
    rhs_packed,
    transport_with_derivatives,
    uniform_shear_state,
)

__all__ = ["DISSIPATIONS", "jacobian_blocks", "linearized_operator", "sound_speed_squared"]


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
        dissipation: the prefactor of χ (:func:`~coefficients.dissipation.dissipation_prefactor`).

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
        dissipation: the prefactor of χ (:func:`~coefficients.dissipation.
            dissipation_prefactor`); ``"paper"`` gives the printed 𝓛0 at any (e, ε).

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
        dissipation: the prefactor of χ, which sets θ0
            (:func:`~coefficients.dissipation.dissipation_prefactor`).

    Returns:
        c².
    """
    th0 = float(base_temperature(nu0, e, eps, closure, dissipation))
    p, dp = (float(c) for c in transport_with_derivatives(nu0, e, closure)["p"])
    return th0 * (dp + 2.0 * p * p / nu0**2)
