"""The non-layering (Kelvin) mode: Appendix ap:nonlayer_perturb and a direct integration.

Both routes start from φ^NL(0) = Σ_j ψ^(j) (eq:psi11–eq:psi14) with k_y0 = 0 and the scaled
wave number q_x (k_x = εq_x):

* :func:`kelvin_mode_analytic` is eq:nonlayering_decay_nu–eq:nonlayering_decay_theta;
* :func:`kelvin_mode_integrated` integrates dφ̄/dt = 𝓛(t)φ̄ (eq:linearized, eq:L) with
  scipy's ``solve_ivp``.

Paper-notes item 8: the two agree in ν and θ but not in u and w (by about 2εt at first and by
O(1) once εt ~ 1); docs/errata.md shows the comparison.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .base_state import BaseState
from .linear_operator import L0, L1, L2


def kelvin_mode_analytic(s: BaseState, t: np.ndarray, qx: np.ndarray) -> np.ndarray:
    """(ν, u, w, θ) of the Kelvin mode at fast time t, Appendix ap:nonlayer_perturb.

    Args:
        s: the base state.
        t: fast time t (τ = ε²t), array.
        qx: scaled stream-wise wave number q_x.

    Returns:
        Array of shape (..., 4) with the components of φ̄^NL_q(t).
    """
    tk, J, eps, th = s.taylor, s.J, s.eps, s.theta0
    et = eps * t
    root = np.sqrt(1.0 + et**2)
    growth = qx**2 * (eps**2 * t + eps**4 * t**3 / 3.0)
    E1, E2, E3 = (np.exp(-r * growth) for r in (s.r_a, s.r_b, s.r_c))
    omega = qx * J / 2.0 * (et * root + np.arcsinh(et))
    cos, sin = np.cos(omega), np.sin(omega)
    return np.stack(
        [
            -tk.p0 / (th * J) * E2 + s.nu0 / J * E3 * cos,
            -et / root * E1 - E3 * sin / root,
            -E1 / root + et / root * E3 * sin,
            tk.dp0 / J * E2 + 2 * tk.p0 / J * E3 * cos,
        ],
        axis=-1,
    )


@dataclass(frozen=True)
class IntegratedKelvinMode:
    """Dense solution of dφ̄/dt = 𝓛(t)φ̄ from φ̄(0) = Σψ^(j), zero after ``t_end``.

    ``t_end`` is where |φ̄| has fallen below ``decay`` times its initial size, so the zero
    continuation is accurate to that level.
    """

    solution: object
    t_end: float
    decay: float

    def __call__(self, t: np.ndarray | float) -> np.ndarray:
        """φ̄^NL(t), shape (..., 4)."""
        t = np.asarray(t, float)
        inside = np.clip(t, 0.0, self.t_end)
        values = np.moveaxis(self.solution.sol(inside.ravel()), 0, -1).reshape(*t.shape, 4)
        return np.where((t <= self.t_end)[..., None], values, 0.0)


def kelvin_mode_integrated(
    s: BaseState, qx: float, *, decay: float = 1e-12, rtol: float = 1e-10
) -> IntegratedKelvinMode:
    """Integrate eq:linearized for the Kelvin mode k(t) = (εq_x, −ε²t q_x) numerically.

    The span is extended (doubling) until |φ̄(t)| < ``decay``·|φ̄(0)|.

    Args:
        s: a scalar base state.
        qx: scaled stream-wise wave number.
        decay: relative size at which the mode counts as decayed.
        rtol: relative tolerance of the DOP853 integration (atol = rtol·decay·|φ̄(0)|).

    Returns:
        The dense solution, callable on t.
    """
    if s.shape != ():
        msg = "the integrated Kelvin mode needs scalar parameters (e, nu0, eps)"
        raise ValueError(msg)
    kx = float(s.eps) * qx
    A0, A1, A2 = (m(s, kx, 0.0) for m in (L0, L1, L2))
    phi0 = kelvin_mode_analytic(s, np.asarray(0.0), np.asarray(qx))
    size0 = float(np.linalg.norm(phi0))

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        return (A0 + t * (A1 + t * A2)) @ y

    # first guess of the span: the slowest closed-form decay exp(-r q_x²(ε²t + ε⁴t³/3)) ~ decay
    r_min = float(min(s.r_a, s.r_b, s.r_c))
    target = -np.log(decay) / (r_min * qx**2)
    roots = np.roots([float(s.eps) ** 4 / 3.0, 0.0, float(s.eps) ** 2, -target])
    t_end = float(max(r.real for r in roots if abs(r.imag) < 1e-9 * abs(r)))
    for _ in range(8):
        sol = solve_ivp(
            rhs,
            (0.0, t_end),
            phi0,
            method="DOP853",
            rtol=rtol,
            atol=rtol * decay * size0,
            dense_output=True,
        )
        if not sol.success:
            msg = f"integration of the Kelvin mode failed: {sol.message}"
            raise RuntimeError(msg)
        if np.linalg.norm(sol.y[:, -1]) < decay * size0:
            return IntegratedKelvinMode(sol, t_end, decay)
        t_end *= 2.0
    msg = f"the integrated Kelvin mode has not decayed to {decay:g} by t = {t_end:g}"
    raise RuntimeError(msg)
