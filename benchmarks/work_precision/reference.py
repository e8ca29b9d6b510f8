"""The references: Lawson (integrating-factor) RK4, Richardson-extrapolated, and the
sampling of a fine-grid field on a coarser grid."""

from __future__ import annotations

import time

import numpy as np
import pde
from scipy import fft

import tdgl
from tdgl.core.spectral import SpectralProblem


def constant_part(f, t_range) -> complex | None:
    """The constant value of a coefficient function over the run, or None if it varies."""
    if f is None:
        return 0j
    tau = np.linspace(*t_range, 17)
    v = tdgl.core.wellposedness.evaluate(f, tau)
    return complex(v[0]) if np.all(v == v[0]) else None


def lawson_rk4(eq, state: pde.ScalarField, t_range, steps: int, symbols: str) -> np.ndarray:
    """Integrating-factor (Lawson) RK4 with fixed steps; time-dependent d1, d2 explicit."""
    shape = state.data.shape
    p = SpectralProblem(eq, shape, state.grid.discretization, symbols)
    lin = p.linear0.copy()
    var1 = var2 = None
    if p.s_xx is not None:
        c1, c2 = constant_part(eq.d1, t_range), constant_part(eq.d2, t_range)
        if c1 is not None and c2 is not None:
            lin = lin + c1 * p.s_xx + c2 * p.s_xz
        else:
            var1, var2 = eq.d1, eq.d2
    t0, t1 = t_range
    h = (t1 - t0) / steps
    e, e2 = np.exp(lin * h), np.exp(lin * h / 2)

    def rhs(vh, t):
        n = p.nonlinear_spectral(vh)
        if var1 is not None:
            d1 = tdgl.core.base.coefficient(var1, t)
            d2 = tdgl.core.base.coefficient(var2, t)
            n = n + (d1 * p.s_xx + d2 * p.s_xz) * vh
        return n

    uh = fft.fftn(state.data, axes=p.axes)
    t = t0
    for _ in range(steps):
        k1 = rhs(uh, t)
        k2 = rhs(e2 * (uh + 0.5 * h * k1), t + h / 2)
        k3 = rhs(e2 * uh + 0.5 * h * k2, t + h / 2)
        k4 = rhs(e * uh + h * e2 * k3, t + h)
        uh = e * (uh + h / 6 * k1) + h / 6 * e2 * (2 * k2 + 2 * k3) + h / 6 * k4
        t += h
    return fft.ifftn(uh, axes=p.axes)


def reference(eq, state, t_range, steps, symbols) -> tuple[np.ndarray, float, float]:
    """Richardson-extrapolated Lawson RK4; returns (field, relative error bound, seconds)."""
    start = time.perf_counter()
    coarse = lawson_rk4(eq, state, t_range, steps, symbols)
    fine = lawson_rk4(eq, state, t_range, 2 * steps, symbols)
    ref = fine + (fine - coarse) / 15.0
    bound = float(np.linalg.norm(fine - coarse) / 15.0 / np.linalg.norm(ref))
    return ref, bound, time.perf_counter() - start


def rel_l2(u, ref) -> float:
    return float(np.linalg.norm(u - ref) / np.linalg.norm(ref))


def sample_fourier(ref: np.ndarray, length, n: int) -> np.ndarray:
    """Values at the cell centres of an n-point grid of a field given on a finer periodic
    grid: its trigonometric interpolant (Nyquist mode dropped) evaluated exactly."""
    out = ref
    for axis, L in enumerate(length):
        N = out.shape[axis]
        if N == n:
            continue
        k = 2 * np.pi * np.fft.fftfreq(N, d=L / N)
        x0 = 0.5 * L / N
        c = np.moveaxis(fft.fft(out, axis=axis), axis, -1) * np.exp(-1j * k * x0) / N
        if N % 2 == 0:
            c[..., N // 2] = 0.0
        x = (np.arange(n) + 0.5) * L / n
        vals = c @ np.exp(1j * np.outer(x, k)).T
        out = np.moveaxis(vals, -1, axis)
    return out
