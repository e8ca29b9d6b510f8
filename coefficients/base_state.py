"""The uniform shear state φ0 = (ν0, εy, 0, θ0) and the numbers every later stage needs."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from foundation.jets import Jet

from .closure import Closure, Number
from .taylor import TaylorCoefficients, taylor_coefficients


@dataclass(frozen=True)
class BaseState:
    """Parameters of the uniform shear state, broadcast to one common shape.

    Args:
        e: restitution coefficient.
        nu0: mean area fraction ν0.
        eps: dimensionless shear rate ε.
        theta0: mean temperature, eq:theta0 (:meth:`Closure.theta0`).
        taylor: the Taylor coefficients of Appendix ap:Taylor.
        closure: g(ν), the transport functions and the dissipation.
    """

    e: np.ndarray
    nu0: np.ndarray
    eps: np.ndarray
    theta0: np.ndarray
    taylor: TaylorCoefficients
    closure: Closure

    @classmethod
    def build(
        cls,
        e: np.ndarray,
        nu0: np.ndarray,
        eps: np.ndarray,
        closure: Closure,
    ) -> BaseState:
        """Broadcast (e, ν0, ε), compute θ0 and the Taylor coefficients of the closure."""
        e, nu0, eps = np.broadcast_arrays(
            np.asarray(e, float), np.asarray(nu0, float), np.asarray(eps, float)
        )
        if e.ndim == 0:  # one point: numpy scalars, far cheaper than 0-d arrays
            e, nu0, eps = e[()], nu0[()], eps[()]
        th = closure.theta0(nu0, e)
        return cls(e, nu0, eps, th, taylor_coefficients(nu0, e, th, closure), closure)

    @property
    def shape(self) -> tuple[int, ...]:
        """The common shape of the parameter arrays."""
        return np.shape(self.nu0)

    @property
    def J(self) -> np.ndarray:
        """J = √(2p0²/θ0 + ν0 p'_0), ap:eq:J (sound speed of the O(ε) problem)."""
        t = self.taylor
        return np.sqrt(2.0 * t.p0**2 / self.theta0 + self.nu0 * t.dp0)

    @cached_property
    def _cooling(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return linear_cooling(self.closure, self)

    @property
    def c1(self) -> np.ndarray:
        """c1 = η1 − √(2/π)(g0 + ν0 g1) θ0^{3/2}, below eq:L2 (the closure's dissipation)."""
        return self.taylor.eta1 - self._cooling[0]

    @property
    def c2(self) -> np.ndarray:
        """c2 = 2p0 − (3/4) ε² ν0 g0 θ0, below eq:L2 (the closure's dissipation)."""
        return 2.0 * self.taylor.p0 - self._cooling[1]

    @property
    def c3(self) -> np.ndarray:
        """c3 = η0/(2θ0) − 3 ν0 g0 θ0^{1/2}/√(2π), below eq:L2 (the closure's dissipation)."""
        return self.taylor.eta0 / (2.0 * self.theta0) - self._cooling[2]

    @property
    def r_a(self) -> np.ndarray:
        """r_a = η0/2, ap:eq:rarbrc (shear-wave damping)."""
        return self.taylor.eta0 / 2.0

    @property
    def r_b(self) -> np.ndarray:
        """r_b = 2ν0 p'_0 κ0/J², ap:eq:rarbrc (entropy-mode damping)."""
        t = self.taylor
        return 2.0 * self.nu0 * t.dp0 * t.kappa0 / self.J**2

    @property
    def r_c(self) -> np.ndarray:
        """r_c = ξ0/2 + η0/4 + 2p0²κ0/(θ0 J²), ap:eq:rarbrc (sound damping)."""
        t = self.taylor
        return t.xi0 / 2.0 + t.eta0 / 4.0 + 2.0 * t.p0**2 * t.kappa0 / (self.theta0 * self.J**2)


def linear_cooling(closure: Closure, s: BaseState) -> tuple[Number, Number, Number]:
    """The dissipation's parts of c1, c2, c3 (eq:L0, below eq:L2) under ``closure``:
    c1 = η1 − a1, c2 = 2p0 − a2, c3 = η0/(2θ0) − a3 (printed for the paper, from jets
    otherwise)."""
    t, th, nu0, eps = s.taylor, s.theta0, s.nu0, s.eps
    if closure.transport == "paper":
        return (
            np.sqrt(2.0 / np.pi) * (t.g0 + nu0 * t.g1) * th**1.5,
            0.75 * eps**2 * nu0 * t.g0 * th,
            3.0 / np.sqrt(2.0 * np.pi) * nu0 * t.g0 * np.sqrt(th),
        )
    return cooling_from_series(closure, s)


def cooling_from_series(closure: Closure, s: BaseState) -> tuple[Number, Number, Number]:
    """(a1, a2, a3) of :func:`linear_cooling` from the jets of χ0*/ν and χ1*/ν at ν0:
    a1 = 2θ0^{3/2}X1, a2 = 2ε²θ0Y0, a3 = 3θ0^{1/2}X0 (valid for every closure; for the
    paper's it reproduces the printed forms, a test)."""
    nu = Jet.variable(s.nu0, 1)
    chi0, chi1 = closure.cooling(nu, s.e)
    x, y = chi0 / nu, chi1 / nu
    th = s.theta0
    return 2.0 * th**1.5 * x[1], 2.0 * s.eps**2 * th * y[0], 3.0 * np.sqrt(th) * x[0]
