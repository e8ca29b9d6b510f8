"""The periodic grid in the sheared frame and its pseudo-spectral derivative.

With ∂x = 0 the fields of eq:hy1–eq:hy4 depend on y only. In the frame co-moving with the
uniform shear u0 = εy (Lees–Edwards), the deviations ν − ν0, u − εy, w, θ − θ0 are periodic in
y with period L, so y is discretised by N equispaced points and ∂_y by the exact derivative of
the trigonometric interpolant (the Nyquist mode's derivative is set to zero, so that a real
field has a real derivative).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from foundation.jets import Jet


@dataclass(frozen=True)
class PeriodicGrid:
    """N equispaced points on [0, L).

    Args:
        points: number of grid points N (even, ≥ 8).
        length: period L > 0.
    """

    points: int
    length: float

    @cached_property
    def y(self) -> np.ndarray:
        """Grid points y_j = jL/N."""
        return np.arange(self.points) * (self.length / self.points)

    @cached_property
    def k(self) -> np.ndarray:
        """Wavenumbers of :func:`numpy.fft.rfft`, Nyquist set to 0 (for derivatives)."""
        k = 2.0 * np.pi / self.length * np.arange(self.points // 2 + 1)
        k[-1] = 0.0
        return k

    def mode_wavenumber(self, m: int) -> float:
        """k_m = 2πm/L."""
        return 2.0 * np.pi * m / self.length

    def derivative(self, f: np.ndarray | Jet | float) -> np.ndarray | Jet | float:
        """∂_y along the last axis: arrays (real or complex), Jets (per coefficient), scalars."""
        if isinstance(f, Jet):
            return Jet([self.derivative(c) for c in f.c])
        if np.ndim(f) == 0:
            return 0.0
        if np.iscomplexobj(f):
            return self.derivative(f.real) + 1j * self.derivative(f.imag)
        return np.fft.irfft(1j * self.k * np.fft.rfft(f, axis=-1), n=self.points, axis=-1)

    def mode(self, f: np.ndarray, m: int) -> np.ndarray:
        """Fourier coefficient f_m = (1/N) Σ_j f(y_j) e^{−i k_m y_j} along the last axis."""
        return f @ np.exp(-1j * self.mode_wavenumber(m) * self.y) / self.points

    def wave(self, m: int) -> np.ndarray:
        """e^{i k_m y_j}."""
        return np.exp(1j * self.mode_wavenumber(m) * self.y)
