r"""DOP853 on the Fourier-space TDGL system: the explicit eighth-order scheme, on the contract.

Design note
-----------
*Method.* ``∂τ Â = L(τ) Â + N̂(A)`` (:mod:`tdgl.core.spectral`, the same semi-discrete system
the exponential schemes advance: same symbols, same FFTs, same real or complex arithmetic) by
the Dormand–Prince 8(5,3) Runge–Kutta pair, 12 right-hand sides per step (two FFTs each, the
13th, at the new state, is the next step's first: first same as last), its tableau read from
scipy's ``DOP853`` class (``A``, ``B``, ``C``, ``E3``, ``E5``). The steps are those of scipy's
``DOP853.step``; the step size is the one controller's (:mod:`tdgl.core.stepping.controller`),
not scipy's: accepted at ``error ≤ 0.5·tolerance·max|A|``, exponent −1/8, growth ≤ 4.

*Error estimate.* Hairer's combination of the fifth- and third-order estimates,
``h·e5²/√(e5² + 0.01·e3²)`` (scipy's), with e5, e3 the RMS over the grid of the two embedded
differences in physical space (Parseval: the RMS of the unnormalised Fourier coefficients over
√M, M grid points): a relative scale like the exponential schemes' max-norm test. Until issue
21 scipy's own controller ran the steps with ``atol = tolerance·max|A|·√M``; the numbers of a
run differ from then by that control, not by the steps.

*Stability.* An explicit method is stable on ``∂τÂ = LÂ`` while every ``hλ`` (λ the entries of
L with Re λ < 0) lies in its stability region. :func:`stability_radius` is the distance from 0
to the boundary of DOP853's region along the rays of the left half-plane (its minimum, 5.96,
on the imaginary axis; 6.39 on the negative real axis), computed from scipy's Butcher tableau;
:func:`stable_step` = that radius over max|λ|. Beyond it DOP853 takes steps at the stability
limit however loose the tolerance: the problem is stiff, and an exponential scheme (exact on L)
is the method.

*References.* E. Hairer, S. P. Nørsett and G. Wanner, Solving Ordinary Differential Equations I
(Springer, 1993), Section II.10 (DOP853); scipy.integrate.DOP853.
"""

from __future__ import annotations

import functools
import math
from typing import Any, NamedTuple

import numpy as np
from scipy.integrate import DOP853 as _TABLEAU

from ..wellposedness import evaluate
from .contract import Scheme, Trial

STAGES = _TABLEAU.n_stages
"""Right-hand sides per DOP853 step (first same as last): two FFTs each."""
FUNCTION_EVALUATIONS = STAGES


@functools.cache
def stability_radius() -> float:
    """The smallest distance from 0 to the boundary of DOP853's stability region along the rays
    of the closed left half-plane (from the stability polynomial of scipy's tableau)."""
    s = STAGES
    a, b = _TABLEAU.A[:s, :s], _TABLEAU.B[:s]
    ones = np.ones(s)

    def amplification(z: complex) -> float:
        return abs(1 + z * b @ np.linalg.solve(np.eye(s) - z * a, ones))

    radii = []
    for angle in np.linspace(0.5 * math.pi, math.pi, 33):
        ray = np.exp(1j * angle)
        r = np.linspace(1e-3, 12.0, 2400)
        inside = np.array([amplification(x * ray) <= 1 + 1e-12 for x in r])
        lo = r[np.argmin(inside) - 1]  # the last point inside before the first exit
        hi = lo + (r[1] - r[0])
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if amplification(mid * ray) <= 1 + 1e-12 else (lo, mid)
        radii.append(lo)
    return float(min(radii))


def stable_step(linear: np.ndarray) -> float:
    """The largest DOP853 step that is stable on ``∂τÂ = LÂ`` (entries of L with Re < 0 only;
    ``inf`` if there are none)."""
    damped = np.abs(linear[np.real(linear) < 0])
    if damped.size == 0:
        return math.inf
    return stability_radius() / float(damped.max())


class Accepted(NamedTuple):
    """A trial's state: Â and the right-hand side at t + h (the next step's first stage)."""

    yh: np.ndarray
    f: np.ndarray


class DOP853(Scheme, name="dop853"):
    """Dormand–Prince 8(5,3) on the Fourier system (module docstring)."""

    description = "DOP853 (Dormand–Prince 8(5,3), explicit eighth order) on the Fourier system"
    estimate_order = 8
    adaptive_only = True
    arrays = STAGES + 9
    """the stages and the new state's right-hand side; A, Â of the state and of a trial, the
    stage argument, the two estimates and FFT temporaries"""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._state: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None
        """(t, A, Â, right-hand side) of the current state"""
        self._stages: np.ndarray | None = None

    @property
    def u(self) -> np.ndarray:
        assert self._state is not None
        return self._state[1]

    def _rhs(self, t: float, yh: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """(L(τ)Â + N̂(A), A, max|A|) of the Fourier coefficients ``yh``."""
        p = self.problem
        v = p.backward(yh)
        out, amplitude = p.nonlinear_and_max(v)
        self.statistics.rhs += 1
        linear = p.linear0
        if p.has_hybrid_terms and t < self.drop_time:
            d1, d2 = evaluate(p.d1, np.array([t]))[0], evaluate(p.d2, np.array([t]))[0]
            linear = linear + d1 * p.s_xx + d2 * p.s_xz
        out += linear * yh
        return out, v, amplitude

    def start(self, u: np.ndarray, t: float) -> None:
        yh = self.problem.forward(u)
        f, _, _ = self._rhs(t, yh)
        self._state = (t, u, yh, f)

    def trial(self, t: float, h: float, estimate: bool = True) -> Trial:
        assert self._state is not None
        _, _, yh, f = self._state
        shape = yh.shape
        if self._stages is None or self._stages.shape[1:] != (yh.size,):
            self._stages = np.empty((STAGES + 1, yh.size), dtype=complex)
        k = self._stages
        k[0] = f.reshape(-1)
        a, c = _TABLEAU.A, _TABLEAU.C
        y = yh.reshape(-1)
        for s in range(1, STAGES):
            dy = np.dot(a[s, :s], k[:s]) * h
            k[s] = self._rhs(t + c[s] * h, (y + dy).reshape(shape))[0].reshape(-1)
        y_new = y + h * np.dot(_TABLEAU.B, k[:STAGES])
        f_new, u_new, amplitude = self._rhs(t + h, y_new.reshape(shape))
        k[STAGES] = f_new.reshape(-1)
        error = np.nan
        if estimate:
            scale = math.sqrt(y.size) * math.sqrt(math.prod(self.problem.shape))
            e5 = np.linalg.norm(np.dot(_TABLEAU.E5, k)) / scale
            e3 = np.linalg.norm(np.dot(_TABLEAU.E3, k)) / scale
            denominator = math.sqrt(e5 * e5 + 0.01 * e3 * e3)
            if denominator > 0:
                error = h * e5 * e5 / denominator
            else:  # 0: an exact step; NaN: non-finite stages (rejected)
                error = 0.0 if denominator == 0 else math.nan
        return Trial(u_new, amplitude, error, Accepted(y_new.reshape(shape), f_new))

    def accept(self, trial: Trial, t: float, h: float, h_nominal: float) -> None:
        self._state = (t + h, trial.u, trial.data.yh, trial.data.f)
