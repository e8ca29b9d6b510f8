"""The Fourier-space form of a TDGL equation on a periodic grid (what ETDRK4 advances).

In Fourier space eq:red_TDGL3_layer, eq:GL5_red, eq:hybrid_GL3_red and eq:hybrid_GL5_red read
``∂τ Â = L(τ) Â + N̂(A)`` with the diagonal, complex linear part
``L(τ) = σ + d s_ζζ + d1(τ) s_ξξ + d2(τ) s_ξζ`` (``s`` the Fourier symbols of the derivatives,
:mod:`tdgl.core.operators`) and ``N(A) = βA|A|² + εγA|A|⁴`` evaluated pseudo-spectrally (scipy
FFTs of :mod:`tdgl.core.transforms`, no dealiasing).

*Real arithmetic.* When every coefficient is real and the state is real, the exact solution is
real; complex FFTs would put round-off into Im A, which the real Ginzburg–Landau dynamics
amplifies (kinks unwind). With ``real=True`` the problem works on real fields and the half
spectrum of real-to-complex FFTs (``rfftn``/``irfftn``): the result is exactly real, and each
transform costs about half. The symbols are the full-spectrum ones restricted to the first
``n//2 + 1`` wave numbers of the last axis.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import kernels, operators
from .transforms import Transforms
from .wellposedness import check_grid, evaluate


class SpectralProblem:
    """The Fourier-space form of a TDGL equation on a periodic grid.

    Args:
        eq: the equation (attributes sigma, d, beta, quintic, d1, d2).
        shape: the data shape; 1D shapes give the ζ-only problem.
        spacing: the grid spacings, one per axis of ``shape``.
        symbols: "spectral" (exact derivatives) or "stencil" (py-pde's stencils).
        real: step real fields with real FFTs (needs real coefficients, see
            :func:`real_coefficients`).
        workers: threads of the FFTs.
    """

    def __init__(
        self,
        eq: Any,
        shape: tuple[int, ...],
        spacing: tuple[float, ...],
        symbols: operators.SymbolKind,
        real: bool = False,
        workers: int = 1,
    ):
        self.shape = shape
        self.real = real
        self.fft = Transforms(shape, real, workers)
        self.dtype = float if real else complex
        self.axes = tuple(range(len(shape)))
        kz = operators.wavenumbers(shape[-1], spacing[-1])
        s_zz = operators.second_derivative_symbol(kz, spacing[-1], symbols)
        self.beta = eq.beta.real if real else eq.beta
        self.quintic = eq.quintic.real if real else eq.quintic
        self.d = eq.d
        if len(shape) == 1:
            self.linear0 = eq.sigma + eq.d * s_zz
            self.s_xx = self.s_xz = None
            self.d1 = self.d2 = None
        else:
            self.linear0 = np.broadcast_to(eq.sigma + eq.d * s_zz[None, :], shape).copy()
            self.s_xx, self.s_xz = operators.hybrid_symbols(shape, spacing, symbols)
            self.d1, self.d2 = eq.d1, eq.d2
        self._nonlinear = kernels.nonlinear_real_kernel if real else kernels.nonlinear_kernel
        self._nonlinear_max = (
            kernels.nonlinear_max_real_kernel if real else kernels.nonlinear_max_kernel
        )
        if real:
            half = shape[-1] // 2 + 1
            self.linear0 = np.ascontiguousarray(self.linear0[..., :half])
            if self.s_xz is not None:
                self.s_xz = np.ascontiguousarray(self.s_xz[..., :half])

    def forward(self, u: np.ndarray, overwrite: bool = False) -> np.ndarray:
        """Â of the physical field u (real FFT in real mode)."""
        return self.fft.forward(u, overwrite)

    def backward(self, uh: np.ndarray, overwrite: bool = False) -> np.ndarray:
        """The physical field of Â (real in real mode)."""
        return self.fft.backward(uh, overwrite)

    @property
    def transforms(self) -> int:
        """int: FFTs done so far (forward and inverse)"""
        return self.fft.count

    def fold_constant_hybrid(self, d1: complex, d2: complex) -> None:
        """Step constant d1, d2 as part of the constant operator L0 (no per-step work).

        After this, ``L0 = σ + d s_ζζ + d1 s_ξξ + d2 s_ξζ`` and the problem has no
        time-dependent terms (:attr:`has_hybrid_terms` is False).
        """
        self.linear0 = self.linear0 + d1 * self.s_xx + d2 * self.s_xz
        self.d1 = self.d2 = None

    @property
    def has_hybrid_terms(self) -> bool:
        """bool: whether d1, d2 act on this problem at all"""
        return self.s_xx is not None and (self.d1 is not None or self.d2 is not None)

    def nonlinear(self, u: np.ndarray) -> np.ndarray:
        """N̂ = FFT(βA|A|² + εγA|A|⁴) of the physical field ``u`` (no quintic work if εγ = 0)."""
        n = np.array(u, dtype=self.dtype, order="C")
        self._nonlinear(n.reshape(-1), self.beta, self.quintic, self.quintic != 0)
        return self.forward(n, overwrite=True)

    def nonlinear_and_max(
        self, u: np.ndarray, out: np.ndarray | None = None
    ) -> tuple[np.ndarray, float]:
        """(N̂, max|u|) of the physical field ``u``: :meth:`nonlinear` with the max-norm in the
        same kernel (NaN if u has a NaN); ``out``: an array like u for N (complex FFTs then
        return N̂ in it)."""
        n = np.empty_like(u, dtype=self.dtype) if out is None else out
        amplitude = self._nonlinear_max(
            np.ascontiguousarray(u, dtype=self.dtype).reshape(-1),
            self.beta,
            self.quintic,
            self.quintic != 0,
            n.reshape(-1),
        )
        return self.forward(n, overwrite=True), float(amplitude)

    def nonlinear_spectral(self, vh: np.ndarray, overwrite: bool = False) -> np.ndarray:
        """N̂ of the field whose Fourier coefficients are ``vh`` (two FFTs, one fused pass);
        ``overwrite``: ``vh`` may be destroyed (complex FFTs then work in its memory)."""
        v = self.backward(vh, overwrite)
        self._nonlinear(v.reshape(-1), self.beta, self.quintic, self.quintic != 0)
        return self.forward(v, overwrite=True)


def constant_hybrid_coefficients(
    eq: Any, span: tuple[float, float]
) -> tuple[complex, complex] | None:
    """(d1, d2) if both are constant over ``span``, else None.

    The coefficients are sampled once on the well-posedness grid of the span
    (:func:`tdgl.core.wellposedness.check_grid`, uniform and refined towards the start);
    ``None`` counts as the constant 0. A coefficient that takes one finite value at every
    sample is taken as constant.
    """
    times = check_grid(*span)
    values = []
    for f in (eq.d1, eq.d2):
        v = evaluate(f, times)
        if not (np.all(np.isfinite(v)) and np.all(v == v[0])):
            return None
        values.append(complex(v[0]))
    return values[0], values[1]


def real_coefficients(eq: Any, span: tuple[float, float], drop_time: float = math.inf) -> bool:
    """Whether σ, d, β, εγ and d1, d2 are all real (d1, d2 sampled while they act).

    d1, d2 are sampled on the well-posedness grid of ``span`` cut at ``drop_time`` (from which
    the ξ-terms are left out); from a drop time at or before the start they are not sampled.
    """
    if any(complex(c).imag != 0 for c in (eq.sigma, eq.d, eq.beta, eq.quintic)):
        return False
    t_start, t_end = span[0], min(span[1], drop_time)
    if t_end <= t_start:
        return True
    times = check_grid(t_start, t_end)
    return all(
        np.all(evaluate(f, times).imag == 0)
        for f in (getattr(eq, "d1", None), getattr(eq, "d2", None))
    )
