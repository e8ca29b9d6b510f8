"""Second-order periodic stencils of the TDGL operators and their Fourier symbols.

The stencils are the ones py-pde uses on periodic Cartesian grids:

    ∂²u ≈ (u[i+1] − 2u[i] + u[i−1]) / Δ²,
    ∂x∂y u ≈ (u[i+1,j+1] − u[i+1,j−1] − u[i−1,j+1] + u[i−1,j−1]) / (4ΔxΔy),

the latter being ``d_dy(d_dx(u))`` with central differences. Their Fourier symbols,
``−(4/Δ²) sin²(kΔ/2)`` and ``−sin(kxΔx) sin(kyΔy)/(ΔxΔy)``, let the spectral solver advance
exactly the semi-discrete system that py-pde's own solvers advance (``symbols="stencil"``);
the default ``symbols="spectral"`` uses ``−k²`` and ``−kx ky`` (with the first-derivative
factors 0 at the Nyquist wave number of an even grid: all symbols are even in the wave vector).
"""

from __future__ import annotations

from typing import Literal

import numba
import numpy as np

SymbolKind = Literal["spectral", "stencil"]


@numba.njit(cache=True)
def tdgl_rhs_1d(u, sigma, d, beta, quintic, has_quintic, inv_dz2, out):
    """σA + d∂ζ²A + βA|A|² (+ εγ A|A|⁴) on a periodic 1D grid, written into ``out``."""
    n = u.shape[0]
    for j in range(n):
        a = u[j]
        a2 = a.real * a.real + a.imag * a.imag
        lap = (u[(j + 1) % n] - 2.0 * a + u[j - 1]) * inv_dz2
        val = sigma * a + d * lap + beta * a * a2
        if has_quintic:
            val += quintic * a * a2 * a2
        out[j] = val


@numba.njit(cache=True)
def tdgl_rhs_2d(u, sigma, d, c1, c2, beta, quintic, has_quintic, inv_dx2, inv_dz2, inv_4dxdz, out):
    """The 2D right-hand side with c1∂ξ²A + c2∂ξ∂ζA added; axis 0 is ξ, axis 1 is ζ."""
    nx, nz = u.shape
    for i in range(nx):
        ip = (i + 1) % nx
        for j in range(nz):
            jp = (j + 1) % nz
            a = u[i, j]
            a2 = a.real * a.real + a.imag * a.imag
            lap_z = (u[i, jp] - 2.0 * a + u[i, j - 1]) * inv_dz2
            lap_x = (u[ip, j] - 2.0 * a + u[i - 1, j]) * inv_dx2
            mixed = (u[ip, jp] - u[ip, j - 1] - u[i - 1, jp] + u[i - 1, j - 1]) * inv_4dxdz
            val = sigma * a + d * lap_z + c1 * lap_x + c2 * mixed + beta * a * a2
            if has_quintic:
                val += quintic * a * a2 * a2
            out[i, j] = val


def second_derivative(u: np.ndarray, axis: int, spacing: float) -> np.ndarray:
    """The periodic three-point second derivative along ``axis`` (numpy version)."""
    return (np.roll(u, -1, axis) - 2.0 * u + np.roll(u, 1, axis)) / spacing**2


def mixed_derivative(u: np.ndarray, dx: float, dz: float) -> np.ndarray:
    """The periodic central-difference ∂x∂z of a 2D array (numpy version)."""
    up = np.roll(u, -1, 0)
    um = np.roll(u, 1, 0)
    diff = np.roll(up, -1, 1) - np.roll(up, 1, 1) - np.roll(um, -1, 1) + np.roll(um, 1, 1)
    return diff / (4.0 * dx * dz)


def wavenumbers(n: int, spacing: float) -> np.ndarray:
    """Angular wave numbers of an FFT of ``n`` points with the given spacing."""
    return 2.0 * np.pi * np.fft.fftfreq(n, d=spacing)


def second_derivative_symbol(k: np.ndarray, spacing: float, kind: SymbolKind) -> np.ndarray:
    """Fourier symbol of ∂²: ``−k²`` (spectral) or ``−(4/Δ²) sin²(kΔ/2)`` (stencil)."""
    if kind == "spectral":
        return -(k**2)
    return -4.0 / spacing**2 * np.sin(0.5 * k * spacing) ** 2


def first_derivative_symbol(k: np.ndarray, spacing: float, kind: SymbolKind) -> np.ndarray:
    """Fourier symbol of ∂ divided by i: ``k`` (spectral) or ``sin(kΔ)/Δ`` (stencil), for the
    FFT wave numbers ``k`` of :func:`wavenumbers`.

    Both are exactly 0 at the Nyquist wave number of an even number of points: that mode is
    its own mirror (k = −N/2 and N/2 alias), an odd derivative of its symmetric interpolant
    vanishes at the grid points, and the central difference of (−1)^j is 0 (the stencil's
    sin(π)/Δ, up to the round-off of π). With any other value the mixed symbol s_ξζ would not
    be even, s_ξζ(−k) ≠ s_ξζ(k), at that row and column.
    """
    symbol = np.array(k, dtype=float) if kind == "spectral" else np.sin(k * spacing) / spacing
    if symbol.size % 2 == 0:
        symbol[symbol.size // 2] = 0.0
    return symbol


def hybrid_symbols(
    shape: tuple[int, int], spacing: tuple[float, float], kind: SymbolKind
) -> tuple[np.ndarray, np.ndarray]:
    """The symbols s_ξξ (shape (n_ξ, 1)) and s_ξζ (shape (n_ξ, n_ζ)) of ∂ξ² and ∂ξ∂ζ."""
    kx = wavenumbers(shape[0], spacing[0])
    kz = wavenumbers(shape[1], spacing[1])
    s_xx = second_derivative_symbol(kx, spacing[0], kind)[:, None]
    fx = first_derivative_symbol(kx, spacing[0], kind)
    fz = first_derivative_symbol(kz, spacing[1], kind)
    return s_xx, -fx[:, None] * fz[None, :]


def hybrid_symbol_bounds(
    shape: tuple[int, ...], spacing: tuple[float, ...], kind: SymbolKind
) -> tuple[float, float]:
    """max|s_ξξ| and max|s_ξζ| of a grid (zero for a 1D grid: no ξ-terms act)."""
    if len(shape) < 2:
        return 0.0, 0.0
    s_xx, s_xz = hybrid_symbols(shape, spacing, kind)  # type: ignore[arg-type]
    return float(np.abs(s_xx).max()), float(np.abs(s_xz).max())


def check_symbol_kind(kind: str) -> SymbolKind:
    """Validate the ``symbols`` option of the solver."""
    if kind not in ("spectral", "stencil"):
        msg = f"symbols must be 'spectral' or 'stencil', got {kind!r}"
        raise ValueError(msg)
    return kind  # type: ignore[return-value]
