"""`GranularShear`: one object from (e, ν0, ε) and a closure to every quantity of Sections 2–4.

Everything is vectorised: e, ν0 and ε may be arrays (broadcast together), and the closed forms
then return arrays. Quantities are computed lazily and cached.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from coefficients.domain import check_parameter, check_wavenumber
from foundation.checks import check_range
from foundation.renames import renamed

from . import amplitude, layering
from .base_state import BaseState
from .closure import Closure
from .layering import Eigenvectors
from .linear_operator import L0, L1, L2
from .nonlayering import kelvin_mode_analytic, kelvin_mode_integrated
from .radial import RadialDistribution
from .taylor import TaylorCoefficients
from .tdgl_coefficients import TDGLCoefficients

Route = Literal["analytic", "numeric"]
TDGLRoute = Literal["analytic", "numeric", "integrated"]


class NoCriticalWavenumberError(ValueError):
    """The closed-form dispersion relation has no interior maximum q_c = √(−r2/(2r4)).

    The message ends with the library's advice (pass ``q=...``); callers with another
    interface give theirs instead (the command line ``--q Q``, a scene ``model.q``).

    Attributes:
        reason: the message without the advice.
    """

    ADVICE = "Coefficients at a chosen q remain available (pass q=...)."

    def __init__(self, reason: str):
        super().__init__(f"{reason}. {self.ADVICE}")
        self.reason = reason

    def __reduce__(self) -> tuple[type, tuple[str]]:
        return type(self), (self.reason,)


@dataclass(frozen=True)
class AmplitudeCoefficients:
    """σ_c, d̄, β̄, γ̄ at wave number q, as arrays over the parameter points.

    The vectorised record of a sweep (:meth:`GranularShear.amplitude`); one
    point as the input of a TDGL equation, with d̄1(τ), d̄2(τ), is
    :class:`~coefficients.tdgl_coefficients.TDGLCoefficients` (:meth:`GranularShear.tdgl`).
    """

    q: np.ndarray
    sigma_c: np.ndarray
    d: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    route: str


class GranularShear:
    """Uniform shear flow of inelastic disks and its weakly nonlinear theory.

    Args:
        e: restitution coefficient, 0 < e ≤ 1. It enters Table 1; θ0 follows the paper's
            hydrodynamic-limit scaling 1 − e² = ε² (eq:theta0), so e = 1 is allowed.
        nu0: mean area fraction, 1e-12 ≤ ν0 < the top of g's range (0.7 for eq:radial,
            :attr:`Closure.nu_max`).
        eps: dimensionless shear rate, 1e-6 ≤ ε ≤ 1 (ε = 2d/L).
        g: radial distribution function at contact: a name from
            :data:`~coefficients.radial.RADIAL_DISTRIBUTIONS` ("henderson", eq:radial, the
            default; "scaled-particle", "torquato", "luding") or a callable written with
            arithmetic operators.
        transport: "paper" (Table tab:subfunctions and eq:chi, default) or "garzo-dufty"
            (Garzó & Dufty 1999 for disks, their cooling rate in place of χ).
        kappa_form: "table" (Table tab:subfunctions, default) or "appendix" (eq:kappa).

    The three make :attr:`closure` (:class:`~coefficients.closure.Closure`), which every
    later stage (and :mod:`hydro`) takes from here.

    Raises:
        ValueError: naming the parameter, its value and the valid range.
    """

    def __init__(
        self,
        e: float | np.ndarray,
        nu0: float | np.ndarray,
        eps: float | np.ndarray,
        *,
        g: str | RadialDistribution = "henderson",
        transport: str = "paper",
        kappa_form: str = "table",
    ) -> None:
        self.e = check_parameter("e", e)
        self.closure = Closure(g, transport, kappa_form)
        self.nu0 = self.closure.check_nu0(nu0)
        self.eps = check_parameter("eps", eps)
        self.g: RadialDistribution = self.closure.g_function
        self.kappa_form = kappa_form
        self.transport = transport
        g0 = np.asarray(self.g(self.nu0), dtype=float)
        if not np.all(np.isfinite(g0) & (g0 > 0)):
            msg = f"g(nu0) = {g0!r} must be finite and positive for nu0 = {self.nu0!r}"
            raise ValueError(msg)

    def __repr__(self) -> str:
        c, extra = self.closure, ""
        if c.g != "henderson":
            extra += f", g={c.g_name!r}"
        if c.transport != "paper":
            extra += f", transport={c.transport!r}"
        if c.kappa_form != "table":
            extra += f", kappa_form={c.kappa_form!r}"
        return f"GranularShear(e={self.e!r}, nu0={self.nu0!r}, eps={self.eps!r}{extra})"

    # --- Section 2 and Appendices A, B -----------------------------------------------------
    @cached_property
    def base(self) -> BaseState:
        """The uniform shear state with θ0 and the Taylor coefficients."""
        return BaseState.build(self.e, self.nu0, self.eps, self.closure)

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the parameters."""
        return self.base.shape

    @property
    def theta0(self) -> np.ndarray:
        """θ0 of eq:theta0."""
        return self.base.theta0

    @property
    def taylor(self) -> TaylorCoefficients:
        """Taylor coefficients of Appendix ap:Taylor (eq:Tg–eq:Tdkappa)."""
        return self.base.taylor

    c1 = property(lambda self: self.base.c1, doc="c1 below eq:L2.")
    c2 = property(lambda self: self.base.c2, doc="c2 below eq:L2.")
    c3 = property(lambda self: self.base.c3, doc="c3 below eq:L2.")
    J = property(lambda self: self.base.J, doc="J of ap:eq:J.")
    r_a = property(lambda self: self.base.r_a, doc="r_a of ap:eq:rarbrc.")
    r_b = property(lambda self: self.base.r_b, doc="r_b of ap:eq:rarbrc.")
    r_c = property(lambda self: self.base.r_c, doc="r_c of ap:eq:rarbrc.")

    # --- Section 3: linear operator --------------------------------------------------------
    def L0(self, kx: float | np.ndarray, ky0: float | np.ndarray) -> np.ndarray:
        """𝓛0(k_x, k_y0) of eq:L0, shape (..., 4, 4)."""
        return L0(self.base, check_range("kx", kx), check_range("ky0", ky0))

    def L1(self, kx: float | np.ndarray, ky0: float | np.ndarray) -> np.ndarray:
        """𝓛1(k_x, k_y0) of eq:L1."""
        return L1(self.base, check_range("kx", kx), check_range("ky0", ky0))

    def L2(self, kx: float | np.ndarray, ky0: float | np.ndarray) -> np.ndarray:
        """𝓛2(k_x, k_y0) of eq:L2."""
        return L2(self.base, check_range("kx", kx), check_range("ky0", ky0))

    # --- Section 3.3: layering mode --------------------------------------------------------
    def _q(self, q: float | np.ndarray) -> np.ndarray:
        """q within the wave-number domain Q_MIN ≤ q < π/ε (:func:`check_wavenumber`)."""
        return check_wavenumber("q", q, self.eps)

    def growth_rate(
        self,
        q: float | np.ndarray,
        route: Literal["analytic", "numeric", "reduced"] = "numeric",
        *,
        method: str | None = None,
    ) -> np.ndarray:
        """σ(q)/ε² of the layering mode.

        Args:
            q: scaled wave number (k_y0 = εq), 1e-6 ≤ q < π/ε
                (:func:`~coefficients.domain.check_wavenumber`); broadcasts with the
                parameters.
            route: "numeric" (largest real LAPACK eigenvalue of 𝓛0(0, εq), eq:eigen_pb),
                "analytic" (r2 q² + r4 q⁴, eq:dispersion) or "reduced" (σ2^(1)(q) of
                eq:sigma2_ap, before the expansion in q).
            method: the old spelling of ``route`` (a :class:`~foundation.renames.RenamedWarning`).
        """
        route = _route(route, method)
        q = self._q(q)
        if route == "numeric":
            return layering.growth_rate_numeric(self.base, q)
        if route == "analytic":
            return self.r2 * q**2 + self.r4 * q**4
        if route == "reduced":
            return layering.sigma2(self.base, q)
        msg = f"route = {route!r} is not one of 'numeric', 'analytic', 'reduced'"
        raise ValueError(msg)

    @cached_property
    def r2(self) -> np.ndarray:
        """r2 of ap:eq:r2."""
        return layering.r2(self.base)

    @cached_property
    def r4(self) -> np.ndarray:
        """r4 of ap:eq:r4."""
        return layering.r4(self.base)

    @property
    def layering_unstable(self) -> np.ndarray:
        """Where the closed-form dispersion has a growing maximum: r2 > 0 and r4 < 0."""
        return (self.r2 > 0) & (self.r4 < 0)

    @property
    def q_c_where_unstable(self) -> np.ndarray:
        """q_c = √(−r2/(2r4)) where :attr:`layering_unstable`, NaN elsewhere (for sweeps)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.layering_unstable, np.sqrt(-self.r2 / (2 * self.r4)), np.nan)

    @property
    def q_c(self) -> np.ndarray:
        """The most unstable wave number q_c = √(−r2/(2r4)) (below eq:dispersion).

        Raises:
            NoCriticalWavenumberError: where the layering mode is stable (r2 ≤ 0) or the
                quartic has no maximum (r4 ≥ 0); the message gives σ_c's sign.
        """
        stable = ~self.layering_unstable
        if np.any(stable):
            i = np.flatnonzero(stable.ravel())[0]
            pick = {
                n: np.broadcast_to(getattr(self, n), self.shape).ravel()[i]
                for n in ("e", "nu0", "eps", "r2", "r4")
            }
            if pick["r2"] <= 0 and pick["r4"] < 0:
                why = "σ(q) < 0 for every q: the layering mode is linearly stable (σ_c < 0)"
            elif pick["r2"] > 0:
                why = "σ(q) grows without bound in q (r4 ≥ 0): no maximum, σ_c > 0 undefined"
            else:
                why = "σ(q) < 0 at small q and > 0 only at large q (r2 ≤ 0, r4 ≥ 0)"
            where = "" if self.shape == () else f" ({stable.sum()} of {stable.size} points)"
            reason = (
                f"no critical wave number at e={pick['e']:g}, nu0={pick['nu0']:g}, "
                f"eps={pick['eps']:g}{where}: r2={pick['r2']:.3e}, r4={pick['r4']:.3e}; {why}"
            )
            raise NoCriticalWavenumberError(reason)
        return np.sqrt(-self.r2 / (2 * self.r4))

    @property
    def sigma_c(self) -> np.ndarray:
        """σ_c = r2 q_c² + r4 q_c⁴ = −r2²/(4 r4) (needs q_c)."""
        q = self.q_c
        return self.r2 * q**2 + self.r4 * q**4

    @cached_property
    def q_c_numeric(self) -> np.ndarray:
        """The maximum of the LAPACK growth rate (NaN where it has no interior maximum)."""
        return layering.q_c_numeric(self.base)

    def eigenvectors(
        self, q: float | np.ndarray, route: Route = "analytic", *, method: str | None = None
    ) -> Eigenvectors:
        """Right and left layering eigenvectors at q: ``route`` "analytic" (eq:varphiq,
        eq:adjointq) or "numeric" (LAPACK); ``method`` is its old spelling."""
        route = _route(route, method)
        q = self._q(q)
        if route == "analytic":
            return layering.eigenvectors_analytic(self.base, q)
        if route == "numeric":
            return layering.eigenvectors_numeric(self.base, q)
        msg = f"route = {route!r} is not one of 'analytic', 'numeric'"
        raise ValueError(msg)

    # --- Section 3.2 and Appendix C: non-layering mode -------------------------------------
    def nonlayering(
        self, t: float | np.ndarray, qx: float | np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(ν, u, w, θ) of the Kelvin-mode solution at fast time t ≥ 0 (Appendix C)."""
        t = check_range("t", t, 0.0, closed_low=True)
        qx = check_range("qx", qx, 0.0)
        phi = kelvin_mode_analytic(self.base, t, qx)
        return tuple(np.moveaxis(phi, -1, 0))

    # --- Section 4: amplitude equations ----------------------------------------------------
    def amplitude(
        self,
        route: Route = "analytic",
        q: float | np.ndarray | None = None,
        *,
        method: str | None = None,
    ) -> AmplitudeCoefficients:
        """σ_c, d̄, β̄, γ̄ at q (default :attr:`q_c`), vectorised over the parameters.

        ``route`` "analytic": r2q² + r4q⁴ and Table tab:TDGL_constants; "numeric": the LAPACK
        growth rate and eqs. all_d, all_beta, all_gamma with LAPACK eigenvectors, β̄ = β/ε,
        γ̄ = γ/ε. ``method`` is the old spelling of ``route``.
        """
        route = _route(route, method)
        q = self.q_c if q is None else self._q(q)
        s = self.base
        if route == "analytic":
            v = layering.eigenvectors_analytic(s, q)
            return AmplitudeCoefficients(
                q,
                self.growth_rate(q, "analytic"),
                amplitude.d_bar_closed(s, v, q),
                amplitude.beta_bar_closed(s, v, q),
                amplitude.gamma_bar_closed(s, v, q),
                route,
            )
        if route == "numeric":
            v = layering.eigenvectors_numeric(s, q)
            return AmplitudeCoefficients(
                q,
                self.growth_rate(q, "numeric"),
                amplitude.d_definition(s, v.right, v.left),
                amplitude.beta_definition(s, v.right, v.left) / s.eps,
                amplitude.gamma_definition(s, v.right, v.left) / s.eps,
                route,
            )
        msg = f"route = {route!r} is not one of 'analytic', 'numeric'"
        raise ValueError(msg)

    def tdgl(
        self,
        route: TDGLRoute = "analytic",
        q: float | None = None,
        qx: float | None = None,
        *,
        method: str | None = None,
    ) -> TDGLCoefficients:
        """The coefficients of eq:hybrid_GL5_red at one parameter point.

        Args:
            route: "analytic" (Table tab:TDGL_constants with the Appendix C Kelvin mode),
                "numeric" (eqs. all_d … all_d2 with LAPACK eigenvectors and the Appendix C
                Kelvin mode) or "integrated" (as "numeric", with the Kelvin mode integrated
                from eq:linearized by solve_ivp, docs/errata.md item 8).
            q: layering wave number (default :attr:`q_c`, for every route).
            qx: stream-wise wave number of the non-layering mode (default q, see
                docs/errata.md: the paper does not state it).
            method: the old spelling of ``route`` (a :class:`~foundation.renames.RenamedWarning`).

        Returns:
            A :class:`TDGLCoefficients` whose d1, d2 are vectorised callables of τ.
        """
        if self.shape != ():
            msg = f"tdgl() needs one parameter point; this flow has shape {self.shape}"
            raise ValueError(msg)
        route = _route(route, method)
        if route not in ("analytic", "numeric", "integrated"):
            msg = f"route = {route!r} is not one of 'analytic', 'numeric', 'integrated'"
            raise ValueError(msg)
        q = float(self.q_c if q is None else self._q(q))
        qx = q if qx is None else float(check_range("qx", qx, 0.0))
        s, eps = self.base, float(self.eps)
        coeffs = self.amplitude("analytic" if route == "analytic" else "numeric", q)
        if route == "analytic":
            vectors = layering.eigenvectors_analytic(s, np.asarray(q))

            def mode(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
                return amplitude.d1_d2_closed(
                    s, vectors, q, kelvin_mode_analytic(s, tau / eps**2, qx)
                )
        else:
            left = layering.eigenvectors_numeric(s, np.asarray(q)).left
            if route == "numeric":

                def phi_nl(t: np.ndarray) -> np.ndarray:
                    return kelvin_mode_analytic(s, t, qx)
            else:
                phi_nl = kelvin_mode_integrated(s, qx)

            def mode(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
                return amplitude.d1_d2_definition(s, left, phi_nl(tau / eps**2))

        return TDGLCoefficients(
            sigma_c=float(coeffs.sigma_c),
            d=float(coeffs.d),
            beta=float(coeffs.beta),
            gamma=float(coeffs.gamma),
            eps=eps,
            q_c=q,
            d1=_component(mode, 0),
            d2=_component(mode, 1),
            route=route,
        )


def _route(route: str, method: str | None) -> str:
    """``route``, or the old keyword ``method`` where it was given (with its notice)."""
    if method is None:
        return route
    renamed("method=", "route=", stacklevel=4)
    return method


def _component(
    mode: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]], index: int
) -> Callable[[np.ndarray | float], np.ndarray | float]:
    """d̄1 or d̄2 as a function of τ ≥ 0, float in → float out."""

    def coefficient(tau: np.ndarray | float) -> np.ndarray | float:
        tau_array = check_range("tau", tau, 0.0, closed_low=True)
        value = mode(tau_array)[index]
        return float(value) if np.ndim(tau) == 0 else value

    coefficient.__doc__ = f"d̄{index + 1}(τ), eq:all_d{index + 1}."
    return coefficient
