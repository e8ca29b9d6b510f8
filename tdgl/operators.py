"""Second-order periodic stencils of the TDGL operators and their Fourier symbols.

The stencils are the ones py-pde uses on periodic Cartesian grids:

    ∂²u ≈ (u[i+1] − 2u[i] + u[i−1]) / Δ²,
    ∂x∂y u ≈ (u[i+1,j+1] − u[i+1,j−1] − u[i−1,j+1] + u[i−1,j−1]) / (4ΔxΔy),

the latter being ``d_dy(d_dx(u))`` with central differences. Their Fourier symbols,
``−(4/Δ²) sin²(kΔ/2)`` and ``−sin(kxΔx) sin(kyΔy)/(ΔxΔy)``, let the spectral solver advance
exactly the semi-discrete system that py-pde's own solvers advance (``symbols="stencil"``);
the default ``symbols="spectral"`` uses ``−k²`` and ``−kx ky``.
"""

from __future__ import annotations

from typing import Literal

import numba
import numpy as np

SymbolKind = Literal["spectral", "stencil"]


@numba.njit(cache=True)
def tdgl_rhs_1d(u, sigma, d, beta, qgamma, quintic, inv_dz2, out):
    """σA + d∂ζ²A + βA|A|² (+ qγ A|A|⁴) on a periodic 1D grid, written into ``out``."""
    n = u.shape[0]
    for j in range(n):
        a = u[j]
        a2 = a.real * a.real + a.imag * a.imag
        lap = (u[(j + 1) % n] - 2.0 * a + u[j - 1]) * inv_dz2
        val = sigma * a + d * lap + beta * a * a2
        if quintic:
            val += qgamma * a * a2 * a2
        out[j] = val


@numba.njit(cache=True)
def tdgl_rhs_2d(u, sigma, d, c1, c2, beta, qgamma, quintic, inv_dx2, inv_dz2, inv_4dxdz, out):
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
            if quintic:
                val += qgamma * a * a2 * a2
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
    """Fourier symbol of ∂ divided by i: ``k`` (spectral) or ``sin(kΔ)/Δ`` (stencil)."""
    if kind == "spectral":
        return k
    return np.sin(k * spacing) / spacing


def check_symbol_kind(kind: str) -> SymbolKind:
    """Validate the ``symbols`` option of the solver."""
    if kind not in ("spectral", "stencil"):
        msg = f"symbols must be 'spectral' or 'stencil', got {kind!r}"
        raise ValueError(msg)
    return kind  # type: ignore[return-value]
