"""Taylor coefficients of Appendix ap:Taylor, computed exactly from their definitions.

The definitions eq:Tg–eq:Tdkappa expand, in powers of the density perturbation ν̂ = ν − ν0,

    g(ν) = Σ g_n ν̂ⁿ,            θ0 ν⁻¹ p*(ν) = Σ p_n ν̂ⁿ,     θ0 ν⁻¹ dp*/dν = Σ p'_n ν̂ⁿ,
    θ0^½ ν⁻¹ ξ*(ν) = Σ ξ_n ν̂ⁿ,  θ0^½ ν⁻¹ η*(ν) = Σ η_n ν̂ⁿ,  θ0^½ ν⁻¹ dη*/dν = Σ η'_n ν̂ⁿ,
    θ0^½ ν⁻¹ κ*(ν) = Σ κ_n ν̂ⁿ,  θ0^½ ν⁻¹ dκ*/dν = Σ κ'_n ν̂ⁿ, θ0^{3/2} ν⁻¹ λ*(ν) = Σ λ_n ν̂ⁿ,

where ν⁻¹ is the full 1/ν (the momentum and energy equations are divided by ν). The printed
closed forms (eq:Tg1234, eq:p'_0, …) confirm this reading; they are tested against the values
computed here. The expansions are evaluated on :class:`~foundation.jets.Jet` series of the
functions of a :class:`~coefficients.closure.Closure` (Table 1's or Garzó & Dufty's, with any
g(ν) written with arithmetic operators), and every coefficient is exact to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foundation.jets import Jet

from .closure import Closure

#: Truncation order of the jets: p'_3 needs the fourth derivative of p*, i.e. g up to g_4.
JET_ORDER = 5


@dataclass(frozen=True)
class TaylorCoefficients:
    """The named Taylor coefficients of Appendix ap:Taylor (arrays over parameter points).

    ``dp0 … dp3`` are p'_0 … p'_3 (eq:Tdp), ``deta0`` is η'_0 (eq:Tdeta), ``dxi0`` is ξ'_0
    (eq:Tdxi), ``dkappa0``, ``dkappa1`` are κ'_0, κ'_1 (eq:Tdkappa).
    """

    g0: np.ndarray
    g1: np.ndarray
    g2: np.ndarray
    g3: np.ndarray
    g4: np.ndarray
    p0: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    p3: np.ndarray
    dp0: np.ndarray
    dp1: np.ndarray
    dp2: np.ndarray
    dp3: np.ndarray
    xi0: np.ndarray
    xi1: np.ndarray
    dxi0: np.ndarray
    eta0: np.ndarray
    eta1: np.ndarray
    deta0: np.ndarray
    kappa0: np.ndarray
    kappa1: np.ndarray
    dkappa0: np.ndarray
    dkappa1: np.ndarray
    lambda0: np.ndarray


def taylor_coefficients(
    nu0: np.ndarray,
    e: np.ndarray,
    theta0: np.ndarray,
    closure: Closure,
) -> TaylorCoefficients:
    """Evaluate eq:Tg–eq:Tdkappa at ν0 exactly, by truncated-series arithmetic.

    Args:
        nu0: mean area fraction ν0 (array).
        e: restitution coefficient (array broadcasting with ``nu0``).
        theta0: mean temperature θ0 of eq:theta0.
        closure: g(ν) and the transport functions (:class:`~coefficients.closure.Closure`).

    Returns:
        The named coefficients.
    """
    nu = Jet.variable(nu0, JET_ORDER)
    nu_short = nu.truncate(JET_ORDER - 1)
    sqrt_theta = np.sqrt(theta0)

    def per_nu(f: Jet) -> Jet:
        """f/ν with the full ν, at the order of f."""
        return f / (nu if f.order == JET_ORDER else nu_short)

    jets = closure.series(nu, e)
    gj = closure.g_function(nu)
    p, dp = per_nu(jets["p"]), per_nu(jets["p"].derivative())
    xi, dxi = per_nu(jets["xi"]), per_nu(jets["xi"].derivative())
    eta, deta = per_nu(jets["eta"]), per_nu(jets["eta"].derivative())
    kappa, dkappa = per_nu(jets["kappa"]), per_nu(jets["kappa"].derivative())
    lam = per_nu(jets["lambda"])
    return TaylorCoefficients(
        g0=gj[0],
        g1=gj[1],
        g2=gj[2],
        g3=gj[3],
        g4=gj[4],
        p0=theta0 * p[0],
        p1=theta0 * p[1],
        p2=theta0 * p[2],
        p3=theta0 * p[3],
        dp0=theta0 * dp[0],
        dp1=theta0 * dp[1],
        dp2=theta0 * dp[2],
        dp3=theta0 * dp[3],
        xi0=sqrt_theta * xi[0],
        xi1=sqrt_theta * xi[1],
        dxi0=sqrt_theta * dxi[0],
        eta0=sqrt_theta * eta[0],
        eta1=sqrt_theta * eta[1],
        deta0=sqrt_theta * deta[0],
        kappa0=sqrt_theta * kappa[0],
        kappa1=sqrt_theta * kappa[1],
        dkappa0=sqrt_theta * dkappa[0],
        dkappa1=sqrt_theta * dkappa[1],
        lambda0=theta0 * sqrt_theta * lam[0],
    )
