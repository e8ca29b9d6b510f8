"""Fused kernels of the Runge–Kutta-type stages: linear combinations of stages (ETD(3,5)'s
and Lawson's), Lawson's stage and error passes, and ETD(3,5)'s φ-weights.

The conventions are those of :mod:`tdgl.core.kernels` (one pass over memory on 2D views,
complex arrays read as interleaved floats so that the loops vectorize, the weights in the
layouts of :func:`tdgl.core.kernels.layout`); compiled once per machine and loaded from
numba's on-disk cache.
"""

from __future__ import annotations

import numba
import numpy as np

from .kernels import layout
from .phi_functions import phi_scalar


@numba.njit(cache=True, nogil=True, inline="always")
def _multiply_add(o, w, x, c, j, first):  # pragma: no cover - compiled
    """o[c] (+)= w[j]·x[c] on complex arrays viewed as interleaved floats (vectorizes)."""
    wr, wi, xr, xi = w[2 * j], w[2 * j + 1], x[2 * c], x[2 * c + 1]
    if first:
        o[2 * c], o[2 * c + 1] = wr * xr - wi * xi, wr * xi + wi * xr
    else:
        o[2 * c] += wr * xr - wi * xi
        o[2 * c + 1] += wr * xi + wi * xr


@numba.njit(cache=True, nogil=True)
def combination_kernel(ws, xs, out):  # pragma: no cover - compiled
    """out = Σ_j ws[j]·xs[j] (element-wise), the weights in the layout of the stage kernels
    (:func:`layout`), the arrays 2D (rows, last axis), ``ws`` and ``xs`` tuples of equal
    length, ``out`` none of the ``xs``: a stage or update of an exponential Runge–Kutta scheme
    with any number of terms (:mod:`tdgl.core.stepping.etd35`), one pass over memory per term
    on a row that stays in cache, in real arithmetic on interleaved floats."""
    rows, cols = out.shape
    m = len(xs)
    weight_rows = ws[0].shape[0]
    of = out.view(np.float64)
    for k in range(rows):
        r, wr, mirrored = layout(weight_rows, rows, k)
        o = of[r]
        for j in range(m):
            w, x = ws[j].view(np.float64)[wr], xs[j].view(np.float64)[r]
            first = j == 0
            _multiply_add(o, w, x, 0, 0, first)
            if mirrored:
                for c in range(1, cols):
                    _multiply_add(o, w, x, c, cols - c, first)
            else:
                for c in range(1, cols):
                    _multiply_add(o, w, x, c, c, first)


@numba.njit(cache=True, nogil=True)
def lawson_stage_kernel(y, k, coefficients, e, out):  # pragma: no cover - compiled
    """out = E·(y + Σ_j coefficients[j]·k[j]) over the first len(coefficients) stages k[j]
    (a Lawson Runge–Kutta stage: the combination in the frame of the step's start, carried to
    the stage's node by E in the layout of :func:`layout`); y, out 2D, k 3D (stage, rows,
    last axis). The real combination runs on the arrays viewed as interleaved floats (numba
    does not vectorize arithmetic on its complex values), E's complex product after it."""
    rows, cols = out.shape
    m = coefficients.size
    yf, kf, of = y.view(np.float64), k.view(np.float64), out.view(np.float64)
    for kk in range(rows):
        r, wr, mirrored = layout(e.shape[0], rows, kk)
        o, w, yr = of[r], e[wr], yf[r]
        for c in range(2 * cols):
            o[c] = yr[c]
        for j in range(m):
            a = coefficients[j]
            if a != 0.0:
                kr = kf[j, r]
                for c in range(2 * cols):
                    o[c] += a * kr[c]
        oc = out[r]
        oc[0] *= w[0]
        if mirrored:
            for c in range(1, cols):
                oc[c] *= w[cols - c]
        else:
            for c in range(1, cols):
                oc[c] *= w[c]


@numba.njit(cache=True, nogil=True)
def lawson_error_kernel(k, e5, e3, e):  # pragma: no cover - compiled
    """(Σ|E·Σ_j e5[j] k[j]|², Σ|E·Σ_j e3[j] k[j]|²): the squared norms of the two embedded
    differences of DOP853 carried by E (layout of :func:`layout`), in one pass over k (the
    real combinations on interleaved floats, as :func:`lawson_stage_kernel`)."""
    stages, rows, cols = k.shape
    kf = k.view(np.float64)
    s5 = s3 = 0.0
    d5 = np.empty(2 * cols)
    d3 = np.empty(2 * cols)
    for kk in range(rows):
        r, wr, mirrored = layout(e.shape[0], rows, kk)
        w = e[wr]
        d5[:] = 0.0
        d3[:] = 0.0
        for j in range(stages):
            a5, a3 = e5[j], e3[j]
            kr = kf[j, r]
            for c in range(2 * cols):
                d5[c] += a5 * kr[c]
                d3[c] += a3 * kr[c]
        for c in range(cols):
            wc = w[0] if c == 0 else (w[cols - c] if mirrored else w[c])
            g = wc.real * wc.real + wc.imag * wc.imag
            s5 += g * (d5[2 * c] * d5[2 * c] + d5[2 * c + 1] * d5[2 * c + 1])
            s3 += g * (d3[2 * c] * d3[2 * c] + d3[2 * c + 1] * d3[2 * c + 1])
    return s5, s3


@numba.njit(cache=True, nogil=True)
def etd35_weights_kernel(z, h, out):  # pragma: no cover - compiled
    """The 30 weights of ETD(3,5) (:mod:`tdgl.core.stepping.etd35`, in the order of its
    ``_SLOTS``) of z = hL̄ (flat), into the flat arrays of the tuple ``out``: one pass,
    φ0…φ3 of z/4, z/2, 3z/4 and z by :func:`~tdgl.core.phi_functions.phi_scalar`."""
    for i in range(z.size):
        zi = z[i]
        e14, p14, q14, _ = phi_scalar(0.25 * zi)
        e12, p12, q12, _ = phi_scalar(0.5 * zi)
        e34, p34, q34, _ = phi_scalar(0.75 * zi)
        e1, p1, q1, r1 = phi_scalar(zi)
        p14, p12, p34, p1 = h * p14, h * p12, h * p34, h * p1
        q14, q12, q34, q1 = 2 * h * q14, 2 * h * q12, 2 * h * q34, 2 * h * q1
        r1 = 6 * h * r1
        a62 = 8 * p1 / 7
        w5 = (-313 * p1 + 883 * q1 - 90 * r1) / 1350
        out[0][i], out[1][i] = e14, p14 / 4
        out[2][i], out[3][i], out[4][i] = e14, (p14 - q14 / 2) / 4, q14 / 8
        out[5][i], out[6][i], out[7][i] = e12, (p12 - q12) / 2, q12 / 2
        out[8][i], out[9][i] = e34, 3 * (p34 - 3 * q34 / 4) / 4
        out[10][i], out[11][i], out[12][i] = -3 * p34 / 8, 3 * p34 / 8, 9 * q34 / 16
        out[13][i], out[14][i], out[15][i] = e1, (-77 * p1 + 59 * q1) / 42, a62
        out[16][i], out[17][i] = (111 * p1 - 87 * q1) / 28, -1.5 * a62
        out[18][i] = (-47 * p1 + 143 * q1) / 84
        out[19][i], out[20][i] = e1, 7 * (257 * p1 - 497 * q1 + 270 * r1) / 2700
        out[21][i] = (1097 * p1 - 467 * q1 - 150 * r1) / 1350
        out[22][i] = 2 * (-49 * p1 + 199 * q1 - 135 * r1) / 225
        out[23][i], out[24][i] = w5, (509 * p1 - 2129 * q1 + 1830 * r1) / 2700
        out[25][i], out[26][i], out[27][i] = -w5, 4 * w5, -6 * w5
        out[28][i], out[29][i] = 4 * w5, -w5
