"""The periodic shearing box in sheared Fourier coordinates (Rogallo; Lees–Edwards).

In the frame that moves with the uniform shear u0 = εy, the sheared coordinates are
x' = x − S y, y' = y, with the strain S = ε(t − t_r) accumulated since the last remap t_r. The
deviations from uniform shear are periodic in (x', y') with periods (L_x, L_y), so they are
Fourier series in e^{i(k_x x' + k_y' y)} = e^{i(k_x x + k_y(t) y)}: every grid wavevector
(k_x, k_y') is the Kelvin mode k_y(t) = k_y' − S k_x of eq:Kelvin in the laboratory frame.
The physical derivatives are ∂_x = ∂_x' and ∂_y = ∂_y' − S ∂_x', i.e. the multipliers i k_x and
i k_y(t).

When the box has been sheared by one length, S = L_x/L_y, the sheared lattice is a laboratory
lattice again: k_y(t) = 2π(n_y − n_x)/L_y, so the remap relabels each mode (n_x, n_y) as
(n_x, n_y − n_x) and resets S to 0; nothing is interpolated. De-aliasing (the 2/3 rule) is
applied to the *physical* wavevector (|k_x| and |k_y(t)|), so that modes sheared out of the
band are zero before they could wrap around at a remap, and the ones sheared in start at zero.
The k_x = 0 row is not sheared and never wraps around: it keeps every k_y, so that the
x-average is exactly the 1D layering discretisation (:mod:`hydro.layering_discretisation`,
validated through the dense layer). Masked at 2/3 as well, a dense layer at 8–16 points per
wavelength spiked towards ν = 1, θ → 0 until the step collapsed (docs/hydro.md, "The 2D question").

Layout: real fields on (N_x, N_y) points, "ij" indexing; spectra ``numpy.fft.rfftn`` over
axes (y, x), i.e. the real transform along x: shape (N_x//2 + 1, N_y), k_x ≥ 0 rows. Even N:
the Nyquist mode's first derivative is zero along each axis (as :mod:`hydro.grid`), so that
an x-independent field gets exactly the derivatives of the 1D layering grid.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

DEALIAS = 2.0 / 3.0
"""The de-aliasing fraction of the largest wave number (the 2/3 rule)."""


@dataclass(frozen=True)
class ShearedGrid:
    """(N_x, N_y) points on the box (L_x, L_y), in sheared Fourier coordinates.

    Args:
        lengths: (L_x, L_y) in particle diameters.
        points: (N_x, N_y), each even and ≥ 4 (N_x may be 2 for x-independent data).
        dealias: the fraction of the largest wave number kept (None: no de-aliasing).
    """

    lengths: tuple[float, float]
    points: tuple[int, int]
    dealias: float | None = DEALIAS

    @cached_property
    def kx(self) -> np.ndarray:
        """k_x of the rfft rows (k_x ≥ 0), shape (N_x//2 + 1, 1)."""
        n = self.points[0]
        return (2.0 * np.pi / self.lengths[0] * np.arange(n // 2 + 1))[:, None]

    @cached_property
    def index_x(self) -> np.ndarray:
        """n_x of the rows, shape (N_x//2 + 1, 1)."""
        return np.arange(self.points[0] // 2 + 1)[:, None]

    @cached_property
    def index_y(self) -> np.ndarray:
        """n_y of the columns (numpy's FFT order), shape (1, N_y)."""
        n = self.points[1]
        return np.fft.fftfreq(n, 1.0 / n).astype(int)[None, :]

    @cached_property
    def ky_grid(self) -> np.ndarray:
        """k_y' of the columns, shape (1, N_y)."""
        return 2.0 * np.pi / self.lengths[1] * self.index_y

    @cached_property
    def _nyquist(self) -> tuple[np.ndarray, np.ndarray]:
        """Masks of the Nyquist row (k_x) and column (k_y'), where first derivatives are 0."""
        nx, ny = self.points
        return (self.index_x == nx // 2), (np.abs(self.index_y) == ny // 2)

    def ky(self, strain: float) -> np.ndarray:
        """The physical k_y(t) = k_y' − S k_x of every mode, shape (N_x//2 + 1, N_y)."""
        return self.ky_grid - strain * self.kx

    def derivative_symbols(self, strain: float) -> tuple[np.ndarray, np.ndarray]:
        """i k_x and i k_y(t) per mode (zero on the Nyquist row / column)."""
        row, column = self._nyquist
        dx = np.where(row, 0.0, 1j * self.kx) * np.ones(self.points[1])
        dy = np.where(row | column, 0.0, 1j * self.ky(strain))
        return dx, dy

    def mask(self, strain: float) -> np.ndarray:
        """The modes kept: |k_x|, |k_y(t)| within ``dealias`` of the largest (all if None),
        and the whole k_x = 0 row (module docstring)."""
        shape = (self.points[0] // 2 + 1, self.points[1])
        if self.dealias is None:
            return np.ones(shape, dtype=bool)
        nx, ny = self.points
        physical_y = self.index_y - strain * self.index_x * self.lengths[1] / self.lengths[0]
        keep_x = self.index_x <= self.dealias * (nx // 2)
        keep_y = (np.abs(physical_y) <= self.dealias * (ny // 2)) | (self.index_x == 0)
        return np.broadcast_to(keep_x & keep_y, shape)

    @property
    def remap_strain(self) -> float:
        """The strain S = L_x/L_y at which the sheared lattice is a laboratory one."""
        return self.lengths[0] / self.lengths[1]

    def remap(self, spectrum: np.ndarray, lengths: int = 1) -> np.ndarray:
        """Relabel (n_x, n_y) → (n_x, n_y − j n_x) as the strain drops by j = ``lengths`` box
        lengths, S → S − j L_x/L_y (exact at any S: k_y(t) = k_y' − S k_x is unchanged); last
        two axes the grid's. Modes that would wrap around are zero (they lie outside the
        de-aliased band); the k_x = 0 row is not sheared and is kept whole, its Nyquist
        column included (zeroing it would move an x-independent layer off its steady state
        at every remap)."""
        nx, ny = self.points
        new = self.index_y + lengths * self.index_x  # the old n_y now at index n_y
        inside = (np.abs(new) < ny // 2) | (self.index_x == 0)
        source = np.mod(new, ny)
        rows = np.broadcast_to(np.arange(nx // 2 + 1)[:, None], source.shape)
        out = spectrum[..., rows, source]
        return np.where(inside, out, 0.0)

    def forward(self, fields: np.ndarray) -> np.ndarray:
        """Spectra of real fields (..., N_x, N_y) → (..., N_x//2 + 1, N_y)."""
        return np.fft.rfftn(fields, axes=(-1, -2))

    def inverse(self, spectra: np.ndarray) -> np.ndarray:
        """Real fields of spectra (inverse of :meth:`forward`)."""
        return np.fft.irfftn(spectra, s=self.points[::-1], axes=(-1, -2))

    def coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """The grid points (x, y), each (N_x, N_y), "ij" indexing (at S = 0: laboratory)."""
        x = np.arange(self.points[0]) * (self.lengths[0] / self.points[0])
        y = np.arange(self.points[1]) * (self.lengths[1] / self.points[1])
        return np.meshgrid(x, y, indexing="ij")

    def laboratory(self, spectra: np.ndarray, strain: float) -> np.ndarray:
        """The fields on the laboratory grid at strain S: f(x_i − S y_j, y_j), exactly (a phase
        e^{−i k_x S y_j} per row of y before the inverse transform along x)."""
        _, y = self.coordinates()
        along_y = np.fft.ifft(spectra, axis=-1)  # (..., kx rows, y points)
        shifted = along_y * np.exp(-1j * self.kx * strain * y[0][None, :])
        return np.fft.irfft(shifted, n=self.points[0], axis=-2)
