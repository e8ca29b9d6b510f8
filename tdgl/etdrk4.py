r"""Fourth-order exponential time differencing (ETDRK4) for the TDGL equations.

Design note
-----------
*Method.* In Fourier space the equations (eq:red_TDGL3_layer, eq:GL5_red,
eq:hybrid_GL3_red, eq:hybrid_GL5_red) read ``∂τ Â = L(τ) Â + N̂(A)`` with the diagonal,
complex linear part ``L(τ) = σ + d s_ζζ + d1(τ) s_ξξ + d2(τ) s_ξζ`` (``s`` the Fourier symbols
of the derivatives, :mod:`tdgl.operators`) and ``N(A) = βA|A|² + εγA|A|⁴`` evaluated
pseudo-spectrally (scipy FFT, no dealiasing). The element-wise work of a stage (nonlinear
term, stage combinations, max-norms, φ-weights) is done by small fused numba kernels, cached
on disk (compiled once per machine, a few seconds; ``FFT_WORKERS`` sets scipy.fft's threads).
A step is the Cox–Matthews
ETDRK4 scheme (stages at 0, h/2, h/2, h; weights φ1 − 3φ2 + 4φ3, 2φ2 − 4φ3, 4φ3 − φ2).

*Time dependence at fourth order.* Over a step [t, t+h] we form the exact integrating
factor ``Λ = ∫ L dt = h(σ + d s_ζζ) + (∫d1) s_ξξ + (∫d2) s_ξζ``, the integrals by 4-point
Gauss–Legendre quadrature (exact to degree 7), and run ETDRK4 with the step-mean operator
``L̄ = Λ/h``; the remainder ``(L(τ) − L̄)Â``, which is O(h) and smooth in τ, is added to the
explicit part at each stage. The scheme therefore treats ``∂τÂ = L̄Â + [N̂ + (L(τ) − L̄)Â]``
with a constant L̄ and a smooth explicit part, for which ETDRK4 has order four; freezing
d1, d2 at mid-step would instead commit an O(h²) error. The measured order is tested
(``tests/test_etdrk4.py``).

*φ-functions* (:mod:`tdgl.phi_functions`): Taylor series of φ3 plus the backward recurrence
for |z| < 1, the direct recurrence otherwise; valid for complex z. While L is constant
(no active ξ-terms) they are cached keyed on h; adaptive step sizes are rounded down to the
grid 2^(j/8) so that the cache hits. With active ξ-terms L̄ changes each step and they are
recomputed (cheap: a few array operations per mode, no contour integrals).

*Error control.* Step doubling: one step of h and two of h/2 share the nonlinear evaluation at
t; the local error of the accepted (two half steps) result is estimated as
``max|A_h/2 − A_h|/15`` and compared with ``tolerance·max(1, max|A|)`` (absolute for
|A| ≲ 1, relative beyond, so that blow-up is followed accurately). The step grows by at most
4, shrinks by at most 5, with safety factor 0.9 and exponent 1/5. Fixed steps are available.

*Skipped work* (reported in ``info["skipped"]``): the quintic term when εγ = 0; the ξ-terms
from a drop time on (:func:`hybrid_drop_time`: the first τ after which
``∫_τ^T (|d1| max|s_ξξ| + |d2| max|s_ξζ|) dτ' ≤ hybrid_tol``, a bound on the relative change
of any Fourier mode caused by dropping them, evaluated on the grid of
:func:`tdgl.wellposedness.check_grid`, or a user-given ``hybrid_cutoff``); a 2D state without
ξ-variation, advanced as a 1D problem (then d1, d2 do not act at all); φ recomputation while
L is constant.

*Failure.* A step whose amplitude exceeds ``amplitude_bound`` or a step size that collapses
below ``dt_min`` raises :class:`~tdgl.BlowUpError` with the last valid state; non-finite trial
steps are rejected, never accepted. Ill-posed d1, d2 met during the run raise
:class:`~tdgl.IllPosedError` (the span is checked before the run, :mod:`tdgl.wellposedness`).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from scipy import fft

from . import operators
from .errors import BlowUpError, IllPosedError
from .phi_functions import phi_scalar
from .wellposedness import bad_points, check_grid, evaluate, intervals_of

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(4)
_CACHE_SIZE = 32
_STEP_GRID = 8
"""Adaptive steps are rounded down to powers of 2^(1/_STEP_GRID)."""
FFT_WORKERS = 1
"""Threads of scipy.fft (1: single-threaded, like py-pde's numba solvers; -1: all cores)."""


def _fftn(x: np.ndarray, axes: tuple[int, ...], overwrite: bool = False) -> np.ndarray:
    return fft.fftn(x, axes=axes, workers=FFT_WORKERS, overwrite_x=overwrite)


def _ifftn(x: np.ndarray, axes: tuple[int, ...], overwrite: bool = False) -> np.ndarray:
    return fft.ifftn(x, axes=axes, workers=FFT_WORKERS, overwrite_x=overwrite)


# fused element-wise kernels (one pass over memory each; cached on disk by numba) ---------------
@numba.njit(cache=True, nogil=True)
def _nonlinear_kernel(u, beta, quintic, has_quintic, out):  # pragma: no cover - compiled
    """out = βu|u|² (+ εγ u|u|⁴) for flat complex arrays (out may be u)."""
    for i in range(u.size):
        a = u[i]
        a2 = a.real * a.real + a.imag * a.imag
        c = beta * a2
        if has_quintic:
            c += quintic * a2 * a2
        out[i] = c * a


@numba.njit(cache=True, nogil=True)
def _stage_a_kernel(e2, uh, q, fu, eu, out):  # pragma: no cover - compiled
    """eu = E2·Û and out = eu + Q·F̂u (the first ETDRK4 stage)."""
    for i in range(uh.size):
        x = e2[i] * uh[i]
        eu[i] = x
        out[i] = x + q[i] * fu[i]


@numba.njit(cache=True, nogil=True)
def _axpy_kernel(x, q, f, out):  # pragma: no cover - compiled
    """out = x + Q·F̂ (the second ETDRK4 stage)."""
    for i in range(x.size):
        out[i] = x[i] + q[i] * f[i]


@numba.njit(cache=True, nogil=True)
def _stage_c_kernel(e2, ah, q, fb, fu, out):  # pragma: no cover - compiled
    """out = E2·â + Q·(2F̂b − F̂u) (the third ETDRK4 stage)."""
    for i in range(ah.size):
        out[i] = e2[i] * ah[i] + q[i] * (2.0 * fb[i] - fu[i])


@numba.njit(cache=True, nogil=True)
def _combine_kernel(e, uh, b1, fu, b2, fa, fb, b4, fc, out):  # pragma: no cover - compiled
    """out = E·Û + b1·F̂u + b2·(F̂a + F̂b) + b4·F̂c (the ETDRK4 update)."""
    for i in range(uh.size):
        out[i] = e[i] * uh[i] + b1[i] * fu[i] + b2[i] * (fa[i] + fb[i]) + b4[i] * fc[i]


@numba.njit(cache=True, nogil=True)
def _max_abs_kernel(x):  # pragma: no cover - compiled
    """max|x| of a flat complex array (NaN if any entry is NaN)."""
    m = 0.0
    for i in range(x.size):
        a = x[i]
        v = a.real * a.real + a.imag * a.imag
        if v > m or v != v:
            m = v
            if v != v:
                return math.nan
    return math.sqrt(m)


@numba.njit(cache=True, nogil=True)
def _max_abs_diff_kernel(x, y):  # pragma: no cover - compiled
    """max|x − y| of flat complex arrays (NaN if any difference is NaN)."""
    m = 0.0
    for i in range(x.size):
        a = x[i] - y[i]
        v = a.real * a.real + a.imag * a.imag
        if v > m or v != v:
            m = v
            if v != v:
                return math.nan
    return math.sqrt(m)


@numba.njit(cache=True, nogil=True)
def _weights_kernel(z, h, e, e2, q, b1, b2, b4):  # pragma: no cover - compiled
    """E = φ0(z), E2 = φ0(z/2), Q = (h/2)φ1(z/2), b1 = h(φ1 − 3φ2 + 4φ3), b2 = h(2φ2 − 4φ3),
    b4 = h(4φ3 − φ2), all of z = hL̄ (Cox–Matthews ETDRK4)."""
    for i in range(z.size):
        p0, p1, p2, p3 = phi_scalar(z[i])
        h0, h1, _, _ = phi_scalar(0.5 * z[i])
        e[i] = p0
        e2[i] = h0
        q[i] = 0.5 * h * h1
        b1[i] = h * (p1 - 3.0 * p2 + 4.0 * p3)
        b2[i] = h * (2.0 * p2 - 4.0 * p3)
        b4[i] = h * (4.0 * p3 - p2)


def max_abs(x: np.ndarray) -> float:
    """max|x| of a complex array (one pass, NaN-propagating)."""
    return float(_max_abs_kernel(x.reshape(-1)))


@dataclass(frozen=True)
class StepControl:
    """Options of the step-size control.

    Args:
        tolerance: local error tolerance (absolute for |A| ≤ 1, relative above).
        adaptive: step doubling with error control; else fixed steps of ``dt``.
        dt_min: steps below this (times max(1, |t|)) count as a collapse (blow-up).
        dt_max: the largest step allowed.
        amplitude_bound: max|A| beyond which the run stops with a BlowUpError.
        allow_illposed: integrate through ill-posed d1, d2 instead of raising.
        max_steps: the most (accepted and rejected) steps of one run; more raise a
            BlowUpError (the step size is too small for the span: the run would not end).
    """

    tolerance: float = 1e-6
    adaptive: bool = True
    dt_min: float = 1e-12
    dt_max: float = math.inf
    amplitude_bound: float = 1e6
    allow_illposed: bool = False
    max_steps: int = 1_000_000


class SpectralProblem:
    """The Fourier-space form of a TDGL equation on a periodic grid.

    Args:
        eq: the equation (attributes sigma, d, beta, quintic, d1, d2).
        shape: the data shape; 1D shapes give the ζ-only problem.
        spacing: the grid spacings, one per axis of ``shape``.
        symbols: "spectral" (exact derivatives) or "stencil" (py-pde's stencils).
    """

    def __init__(self, eq: Any, shape: tuple[int, ...], spacing: tuple[float, ...],
                 symbols: operators.SymbolKind):
        self.shape = shape
        self.axes = tuple(range(len(shape)))
        kz = operators.wavenumbers(shape[-1], spacing[-1])
        s_zz = operators.second_derivative_symbol(kz, spacing[-1], symbols)
        self.beta = eq.beta
        self.quintic = eq.quintic
        self.d = eq.d
        if len(shape) == 1:
            self.linear0 = eq.sigma + eq.d * s_zz
            self.s_xx = self.s_xz = None
            self.d1 = self.d2 = None
        else:
            kx = operators.wavenumbers(shape[0], spacing[0])
            self.linear0 = np.broadcast_to(eq.sigma + eq.d * s_zz[None, :], shape).copy()
            self.s_xx = operators.second_derivative_symbol(kx, spacing[0], symbols)[:, None]
            fx = operators.first_derivative_symbol(kx, spacing[0], symbols)
            fz = operators.first_derivative_symbol(kz, spacing[1], symbols)
            self.s_xz = -fx[:, None] * fz[None, :]
            self.d1, self.d2 = eq.d1, eq.d2

    @property
    def has_hybrid_terms(self) -> bool:
        """bool: whether d1, d2 act on this problem at all"""
        return self.s_xx is not None and (self.d1 is not None or self.d2 is not None)

    def symbol_bounds(self) -> tuple[float, float]:
        """max|s_ξξ| and max|s_ξζ| (zero for the 1D problem)."""
        if self.s_xx is None:
            return 0.0, 0.0
        return float(np.abs(self.s_xx).max()), float(np.abs(self.s_xz).max())

    def nonlinear(self, u: np.ndarray) -> np.ndarray:
        """N̂ = FFT(βA|A|² + εγA|A|⁴) of the physical field ``u`` (no quintic work if εγ = 0)."""
        n = np.empty_like(u, dtype=complex)
        _nonlinear_kernel(np.ascontiguousarray(u, dtype=complex).reshape(-1), self.beta,
                          self.quintic, self.quintic != 0, n.reshape(-1))
        return _fftn(n, self.axes, overwrite=True)

    def nonlinear_spectral(self, vh: np.ndarray) -> np.ndarray:
        """N̂ of the field whose Fourier coefficients are ``vh`` (two FFTs, one fused pass)."""
        v = _ifftn(vh, self.axes)
        flat = v.reshape(-1)
        _nonlinear_kernel(flat, self.beta, self.quintic, self.quintic != 0, flat)
        return _fftn(v, self.axes, overwrite=True)


def hybrid_drop_time(problem: SpectralProblem, t_range: tuple[float, float],
                     hybrid_tol: float) -> float:
    """The first time from which the ξ-terms may be dropped for the rest of the run.

    It is the first τ of the check grid with ``∫_τ^T (|d1| S1 + |d2| S2) ≤ hybrid_tol``
    (S1, S2 the largest moduli of the symbols of ∂ξ², ∂ξ∂ζ): dropping the terms then
    changes no Fourier mode by more than the relative amount ~hybrid_tol.

    Args:
        problem: the 2D spectral problem.
        t_range: the span (t_start, T) of the run.
        hybrid_tol: the allowed bound.

    Returns:
        The drop time (``inf`` if the terms must be kept to the end).
    """
    tau = check_grid(*t_range)
    s1, s2 = problem.symbol_bounds()
    rate = np.abs(evaluate(problem.d1, tau)) * s1 + np.abs(evaluate(problem.d2, tau)) * s2
    if not np.all(np.isfinite(rate)):
        return math.inf
    pieces = 0.5 * (rate[1:] + rate[:-1]) * np.diff(tau)
    tail = np.concatenate([np.cumsum(pieces[::-1])[::-1], [0.0]])
    below = np.flatnonzero(tail <= hybrid_tol)
    first = below[0]
    return float(tau[first]) if first < len(tau) - 1 else math.inf


class ETDRK4:
    """ETDRK4 steps and their adaptive or fixed-step driver for one spectral problem.

    Args:
        problem: the Fourier-space equation.
        control: step-size options.
        info: a dictionary that receives counters (steps, φ evaluations, ...).
        drop_time: from this time on the ξ-terms are left out.
        describe_cause: a function of nothing returning the blow-up cause as text.
    """

    def __init__(self, problem: SpectralProblem, control: StepControl, info: dict[str, Any],
                 drop_time: float, describe_cause: Any):
        self.problem = problem
        self.control = control
        self.info = info
        self.drop_time = drop_time if problem.has_hybrid_terms else -math.inf
        self.describe_cause = describe_cause
        self._cache: OrderedDict[float, tuple[np.ndarray, ...]] = OrderedDict()
        for key in ("steps", "steps_rejected", "phi_evaluations", "phi_reused",
                    "nonlinear_evaluations", "trial_steps_with_xi_terms"):
            info.setdefault(key, 0)

    # coefficients ---------------------------------------------------------------------------
    def _weights(self, z: np.ndarray, h: float) -> tuple[np.ndarray, ...]:
        """E, E2, Q and the weights b1, b2, b4 of Cox–Matthews ETDRK4 for z = hL̄."""
        self.info["phi_evaluations"] += 1
        z = np.ascontiguousarray(z, dtype=complex)
        weights = tuple(np.empty_like(z) for _ in range(6))
        _weights_kernel(z.reshape(-1), h, *(w.reshape(-1) for w in weights))
        return weights

    def _constant_weights(self, h: float) -> tuple[np.ndarray, ...]:
        """The weights for the constant linear part, cached keyed on h."""
        weights = self._cache.get(h)
        if weights is None:
            weights = self._weights(h * self.problem.linear0, h)
            self._cache[h] = weights
            if len(self._cache) > _CACHE_SIZE:
                self._cache.popitem(last=False)
        else:
            self.info["phi_reused"] += 1
            self._cache.move_to_end(h)
        return weights

    def _hybrid_weights(self, t: float, h: float) -> tuple[tuple[np.ndarray, ...], list[Any]]:
        """Weights for the step-mean operator L̄ and the remainders (L(τ) − L̄) at the stages.

        Weights are cached keyed on (h, mean d1, mean d2), so that d1, d2 constant over the
        run cost no φ evaluations after the first step; constant d1, d2 have no remainders.
        """
        p = self.problem
        times = np.concatenate([t + 0.5 * h * (1 + _GL_NODES), [t, t + 0.5 * h, t + h]])
        d1v, d2v = evaluate(p.d1, times), evaluate(p.d2, times)
        self._check_coefficients(times, d1v, d2v)
        if np.all(d1v == d1v[0]) and np.all(d2v == d2v[0]):
            mean1, mean2 = complex(d1v[0]), complex(d2v[0])
            remainders: list[Any] = [None, None, None]
        else:
            w = 0.5 * _GL_WEIGHTS
            mean1, mean2 = complex(np.dot(w, d1v[:4])), complex(np.dot(w, d2v[:4]))
            remainders = [(d1v[4 + i] - mean1) * p.s_xx + (d2v[4 + i] - mean2) * p.s_xz
                          for i in range(3)]
        key = (h, mean1, mean2)
        weights = self._cache.get(key)
        if weights is None:
            z = h * (p.linear0 + mean1 * p.s_xx + mean2 * p.s_xz)
            weights = self._weights(z, h)
            self._cache[key] = weights
            if len(self._cache) > _CACHE_SIZE:
                self._cache.popitem(last=False)
        else:
            self.info["phi_reused"] += 1
            self._cache.move_to_end(key)
        return weights, remainders

    def _check_coefficients(self, times: np.ndarray, d1v: np.ndarray, d2v: np.ndarray) -> None:
        """Refuse to step where the diffusion tensor is ill posed (unless allowed)."""
        if self.control.allow_illposed:
            return
        order = np.argsort(times)
        masks = bad_points(self.problem.d, d1v[order], d2v[order])
        result = intervals_of(times[order], masks)
        if not result.ok:
            msg = (f"ill-posed coefficients met during the run: {result.describe()}; pass "
                   "allow_illposed=True to integrate anyway")
            raise IllPosedError(msg, intervals=list(result.intervals), t_safe=result.t_safe)

    def _illposed_cause(self, t: float) -> str | None:
        return _illposed_cause_text(self.problem, t) if t < self.drop_time else None

    # one step -------------------------------------------------------------------------------
    def step(self, uh: np.ndarray, nu: np.ndarray, t: float, h: float) -> np.ndarray:
        """One ETDRK4 step of size h from (t, Â), given N̂(A) at t.

        Args:
            uh: Fourier coefficients Â at t.
            nu: N̂ of the same state.
            t: the time.
            h: the step.

        Returns:
            Â at t + h.
        """
        p = self.problem
        if t < self.drop_time:
            self.info["trial_steps_with_xi_terms"] += 1
            (e, e2, q, b1, b2, b4), (r0, rh, r1) = self._hybrid_weights(t, h)
        else:
            e, e2, q, b1, b2, b4 = self._constant_weights(h)
            r0 = rh = r1 = None

        def explicit(vh: np.ndarray, n: np.ndarray | None, r: Any) -> np.ndarray:
            if n is None:
                self.info["nonlinear_evaluations"] += 1
                n = p.nonlinear_spectral(vh)
            return n if r is None else n + r * vh

        flat = _flat
        fu = explicit(uh, nu, r0)
        eu, ah, bh = np.empty_like(uh), np.empty_like(uh), np.empty_like(uh)
        _stage_a_kernel(flat(e2), flat(uh), flat(q), flat(fu), flat(eu), flat(ah))
        fa = explicit(ah, None, rh)
        _axpy_kernel(flat(eu), flat(q), flat(fa), flat(bh))
        fb = explicit(bh, None, rh)
        ch = eu  # E2·Û is no longer needed: reuse its memory
        _stage_c_kernel(flat(e2), flat(ah), flat(q), flat(fb), flat(fu), flat(ch))
        fc = explicit(ch, None, r1)
        out = ah
        _combine_kernel(flat(e), flat(uh), flat(b1), flat(fu), flat(b2), flat(fa), flat(fb),
                        flat(b4), flat(fc), flat(out))
        return out

    # drivers --------------------------------------------------------------------------------
    def advance(self, u: np.ndarray, t: float, t_end: float, dt: float) -> tuple[np.ndarray,
                                                                                   float, float]:
        """Advance the physical field ``u`` from t to t_end.

        Args:
            u: the field A at t (physical space, complex).
            t: the start time.
            t_end: the end time, reached exactly.
            dt: the fixed step, or the first trial step of the adaptive control.

        Returns:
            (A at t_end, t_end, the step size to try next).
        """
        p = self.problem
        uh = _fftn(u, p.axes)
        self.info["nonlinear_evaluations"] += 1
        nu = p.nonlinear(u)
        if not self.control.adaptive:
            steps = max(1, math.ceil((t_end - t) / dt - 1e-9))
            h = (t_end - t) / steps
            for i in range(steps):
                uh_new = self.step(uh, nu, t, h)
                u, uh, nu = self._accept(u, uh_new, t, t + h, h, "fixed step")
                t = t_end if i == steps - 1 else t + h
            return u, t, dt
        return self._advance_adaptive(u, uh, nu, t, t_end, dt)

    def _advance_adaptive(self, u: np.ndarray, uh: np.ndarray, nu: np.ndarray, t: float,
                          t_end: float, dt: float) -> tuple[np.ndarray, float, float]:
        """Step-doubling error control (see the module docstring)."""
        p, control = self.problem, self.control
        h_opt = _round_step(min(dt, control.dt_max))
        while t < t_end:
            remaining = t_end - t
            h = remaining if remaining <= 1.01 * h_opt else h_opt
            full = self.step(uh, nu, t, h)
            half = self.step(uh, nu, t, 0.5 * h)
            self.info["nonlinear_evaluations"] += 1
            half = self.step(half, p.nonlinear_spectral(half), t + 0.5 * h, 0.5 * h)
            u_new = _ifftn(half, p.axes)
            np.subtract(half, full, out=full)
            delta = max_abs(_ifftn(full, p.axes, overwrite=True)) / 15.0
            amplitude = max_abs(u_new)
            with np.errstate(all="ignore"):
                error = delta / (control.tolerance * max(1.0, amplitude))
            if np.isfinite(error) and error <= 1.0:
                u, uh, nu = self._accept(u, half, t, t + h, h, "adaptive", u_new, amplitude)
                t = t_end if h == remaining else t + h
                factor = 4.0 if error < 1e-6 else min(4.0, 0.9 * error**-0.2)
            else:
                self.info["steps_rejected"] += 1
                factor = 0.2 if not np.isfinite(error) else max(0.2, 0.9 * error**-0.2)
            clipped_and_accepted = h < h_opt and t == t_end
            h_opt = _round_step(min(max(h * factor, h_opt if clipped_and_accepted else 0.0),
                                    control.dt_max))
            if h_opt < control.dt_min * max(1.0, abs(t)):
                self._blow_up(f"the step size collapsed to {h_opt:.3g} at t = {t:.6g}", t, u)
            if (t < t_end and
                    self.info["steps"] + self.info["steps_rejected"] >= control.max_steps):
                self._blow_up(
                    f"max_steps = {control.max_steps} steps done by t = {t:.6g} with step "
                    f"size {h_opt:.3g} (max|A| = {max_abs(u):.3g}); about "
                    f"{(t_end - t) / h_opt:.3g} more needed to reach {t_end:.6g}: the "
                    "dynamics is too fast for the span (raise max_steps or the tolerance)",
                    t, u)
        return u, t, h_opt

    def _accept(self, u: np.ndarray, uh_new: np.ndarray, t: float, t_new: float, h: float,
                mode: str, u_new: np.ndarray | None = None,
                amplitude: float | None = None) -> tuple[np.ndarray, ...]:
        """Accept a step: check amplitude and finiteness, return (A, Â, N̂) at t_new."""
        p = self.problem
        if u_new is None:
            u_new = _ifftn(uh_new, p.axes)
        if amplitude is None:
            amplitude = max_abs(u_new)
        if not np.isfinite(amplitude):
            self._blow_up(f"non-finite values after a {mode} step h = {h:.3g} at "
                          f"t = {t:.6g}", t, u)
        if amplitude > self.control.amplitude_bound:
            self._blow_up(f"max|A| = {amplitude:.3g} exceeded amplitude_bound = "
                          f"{self.control.amplitude_bound:.3g} at t = {t_new:.6g}", t_new, u_new)
        self.info["steps"] += 1
        stats = self.info.get("dt_statistics")
        if stats is not None:
            stats.add(h)
        self.info["nonlinear_evaluations"] += 1
        return u_new, uh_new, p.nonlinear(u_new)

    def _blow_up(self, what: str, t: float, u: np.ndarray) -> None:
        """Raise BlowUpError with the cause named (ill-posed d1, d2 first, if met)."""
        cause = self._illposed_cause(t) or self.describe_cause()
        raise BlowUpError(f"blow-up: {what}; cause: {cause}", t=t, state=u.copy(), cause=cause)


def _illposed_cause_text(problem: SpectralProblem, t: float) -> str | None:
    """Name an ill-posed stretch or pole of d1, d2 near t (None if there is none)."""
    if not problem.has_hybrid_terms:
        return None
    span = max(1e-3, 1e-3 * abs(t))
    times = np.linspace(t - span, t + span, 41)
    d1v, d2v = evaluate(problem.d1, times), evaluate(problem.d2, times)
    result = intervals_of(times, bad_points(problem.d, d1v, d2v))
    if result.ok:
        return None
    return (f"ill-posed d1, d2 near τ = {t:.6g} ({result.describe()}), integrated with "
            "allow_illposed=True")


def _flat(x: np.ndarray) -> np.ndarray:
    """A flat view of a C-contiguous array (never a copy: the kernels write into it)."""
    if not x.flags.c_contiguous:
        msg = "internal error: ETDRK4 kernels need C-contiguous arrays"
        raise ValueError(msg)
    return x.reshape(-1)


def _round_step(h: float) -> float:
    """Round h down to the grid 2^(j/_STEP_GRID), so that cached φ-functions are reused."""
    j = math.floor(_STEP_GRID * math.log2(h) + 1e-9)
    return 2.0 ** (j / _STEP_GRID)


def blow_up_cause(eq: Any) -> str:
    """Name the term responsible for a blow-up of ``eq`` (real parts of the coefficients)."""
    beta, quintic, sigma = eq.beta.real, eq.quintic.real, eq.sigma.real
    if quintic > 0:
        return f"quintic εγ > 0 (Re εγ = {quintic:.3g}): A|A|⁴ growth, finite-time blow-up"
    if beta > 0 and quintic == 0:
        return (f"β > 0 cubic growth (Re β = {beta:.3g}) with no quintic saturation (γ = 0): "
                "finite-time blow-up")
    if beta > 0:
        return (f"β > 0 cubic growth (Re β = {beta:.3g}); the quintic term (Re εγ = "
                f"{quintic:.3g}) should saturate it, so the run is under-resolved or unstable")
    if sigma > 0:
        return f"linear growth σ > 0 (Re σ = {sigma:.3g}) with saturating nonlinearity"
    return "no growing term: numerical instability (grid too coarse or tolerance too loose)"
