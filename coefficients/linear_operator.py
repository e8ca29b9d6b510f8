"""The linearised operator 𝓛(t) = 𝓛0 + t𝓛1 + t²𝓛2 of eq:L–eq:L2, as printed.

All functions broadcast the parameter arrays of a :class:`BaseState` against the wave-number
arrays and return arrays of shape ``(..., 4, 4)`` acting on φ̄ = (ν, u, w, θ).

The printed matrices are implemented exactly. Note that in row 4 the printed c1, c2, c3 carry
ε² where the energy equation has the dissipation prefactor 1 − e²: the matrix is the exact
linearisation only on the hydrodynamic-limit line 1 − e² = ε² (checked against the numerical
Jacobian of :mod:`coefficients.hydrodynamics`, see docs/errata.md).
"""

from __future__ import annotations

import numpy as np

from .base_state import BaseState


def _matrix(rows: list[list[np.ndarray | float]], shape: tuple[int, ...]) -> np.ndarray:
    out = np.empty((*shape, 4, 4))
    for i, row in enumerate(rows):
        for j, entry in enumerate(row):
            out[..., i, j] = entry
    return out


def L0(s: BaseState, kx: np.ndarray | float, ky0: np.ndarray | float) -> np.ndarray:
    """𝓛0(k_x, k_y0) of eq:L0."""
    t, eps, th, nu0 = s.taylor, s.eps, s.theta0, s.nu0
    kx, ky = np.asarray(kx, float), np.asarray(ky0, float)
    k2 = kx**2 + ky**2
    shape = np.broadcast_shapes(s.shape, kx.shape, ky.shape)
    return _matrix(
        [
            [0.0, nu0 * kx, nu0 * ky, 0.0],
            [
                eps * t.deta0 / 2 * ky - t.dp0 * kx,
                -t.xi0 * kx**2 - t.eta0 / 2 * k2,
                -t.xi0 * kx * ky - eps,
                eps * t.eta0 / (4 * th) * ky - t.p0 / th * kx,
            ],
            [
                eps * t.deta0 / 2 * kx - t.dp0 * ky,
                -t.xi0 * kx * ky,
                -t.xi0 * ky**2 - t.eta0 / 2 * k2,
                eps * t.eta0 / (4 * th) * kx - t.p0 / th * ky,
            ],
            [
                eps**2 * s.c1 - 2 * t.lambda0 * k2,
                s.c2 * kx - 2 * eps * t.eta0 * ky,
                s.c2 * ky - 2 * eps * t.eta0 * kx,
                eps**2 * s.c3 - 2 * t.kappa0 * k2,
            ],
        ],
        shape,
    )


def L1(s: BaseState, kx: np.ndarray | float, ky0: np.ndarray | float) -> np.ndarray:
    """𝓛1(k_x, k_y0) of eq:L1 (the term linear in t)."""
    t, eps, th, nu0 = s.taylor, s.eps, s.theta0, s.nu0
    kx, ky = np.asarray(kx, float), np.asarray(ky0, float)
    shape = np.broadcast_shapes(s.shape, kx.shape, ky.shape)
    return _matrix(
        [
            [0.0, 0.0, -eps * nu0 * kx, 0.0],
            [
                -(eps**2) * t.deta0 / 2 * kx,
                eps * t.eta0 * kx * ky,
                eps * t.xi0 * kx**2,
                -(eps**2) * t.eta0 / (4 * th) * kx,
            ],
            [
                eps * t.dp0 * kx,
                eps * t.xi0 * kx**2,
                eps * (2 * t.xi0 + t.eta0) * kx * ky,
                eps * t.p0 / th * kx,
            ],
            [
                4 * eps * t.lambda0 * kx * ky,
                2 * eps**2 * t.eta0 * kx,
                -eps * s.c2 * kx,
                4 * eps * t.kappa0 * kx * ky,
            ],
        ],
        shape,
    )


def L2(s: BaseState, kx: np.ndarray | float, ky0: np.ndarray | float) -> np.ndarray:
    """𝓛2(k_x, k_y0) of eq:L2 (the term quadratic in t)."""
    t, eps = s.taylor, s.eps
    kx, ky = np.asarray(kx, float), np.asarray(ky0, float)
    shape = np.broadcast_shapes(s.shape, kx.shape, ky.shape)
    kx2 = kx**2 + 0.0 * ky
    return _matrix(
        [
            [0.0, 0.0, 0.0, 0.0],
            [0.0, -(eps**2) * t.eta0 / 2 * kx2, 0.0, 0.0],
            [0.0, 0.0, -(eps**2) * (t.xi0 + t.eta0 / 2) * kx2, 0.0],
            [-2 * eps**2 * t.lambda0 * kx2, 0.0, 0.0, -2 * eps**2 * t.kappa0 * kx2],
        ],
        shape,
    )


def L_of_t(
    s: BaseState, kx: np.ndarray | float, ky0: np.ndarray | float, t: np.ndarray | float
) -> np.ndarray:
    """𝓛(t) = 𝓛0 + t𝓛1 + t²𝓛2, eq:L."""
    t = np.asarray(t, float)[..., None, None]
    return L0(s, kx, ky0) + t * L1(s, kx, ky0) + t**2 * L2(s, kx, ky0)
