"""Fused element-wise kernels of the schemes' stages (numba, cached on disk).

Each kernel is one pass over memory; the schemes of :mod:`tdgl.core.stepping` call them on
views of C-contiguous arrays: the stage kernels on 2D views (rows, last axis; a 1D problem is
one row), with φ-weights in one of three layouts (:func:`_layout`): one row per row; one row
shared by every row (an operator without ξ-terms is the same in each row: at 256² its weights
are 1/256 of the memory and stay in cache); or, for a point-symmetric operator on a full
spectrum, the rows 0…n//2, which the other rows read mirrored; the other kernels on flat
arrays. Compiled once per machine (a few seconds) and then loaded from numba's on-disk cache.

At 256² the arrays (1 MB each) live in the last-level cache and a pass costs about what its
memory traffic does, if the loop is vectorized: an output array that may alias an input makes
LLVM fall back to scalar code (an in-place kernel therefore takes the array once, not as input
and output), a max-reduction carried in one variable is bound by the latency of its compare
(the reductions keep four partial maxima), and arithmetic on numba's complex values is not
vectorized where the same operations on interleaved floats are (N(A): 0.053 against 0.076 ms
at 256², the same numbers). Measured here, 256², the update with its weights in one shared
row, in the point-symmetric half and in full: 0.22, 0.33 and 0.36 ms.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .phi_functions import is_small, phi3_taylor_many, phi_recurrence, phi_scalar


@numba.njit(cache=True, nogil=True)
def _nonlinear(a, a2, beta, quintic, has_quintic):  # pragma: no cover - compiled
    """βa|a|² (+ εγ a|a|⁴) of one value a with a2 = |a|²."""
    c = beta * a2
    if has_quintic:
        c += quintic * a2 * a2
    return c * a


@numba.njit(cache=True, nogil=True)
def _abs2(a):  # pragma: no cover - compiled
    """|a|² of one complex value."""
    return a.real * a.real + a.imag * a.imag


@numba.njit(cache=True, nogil=True)
def nonlinear_real_kernel(u, beta, quintic, has_quintic):  # pragma: no cover - compiled
    """u = βu|u|² (+ εγ u|u|⁴) in place, for a flat real array (real β, εγ)."""
    for i in range(u.size):
        a = u[i]
        u[i] = _nonlinear(a, a * a, beta, quintic, has_quintic)


@numba.njit(cache=True, nogil=True)
def nonlinear_max_real_kernel(u, beta, quintic, has_quintic, out):  # pragma: no cover
    """out = βu|u|² (+ εγ u|u|⁴) and max|u| returned (NaN if any entry is NaN), flat real
    arrays; two loops, the second over u while it is in cache (LLVM vectorizes neither when
    they are fused)."""
    for i in range(u.size):
        a = u[i]
        out[i] = _nonlinear(a, a * a, beta, quintic, has_quintic)
    return max_abs_kernel(u)


@numba.njit(cache=True, nogil=True, inline="always")
def _nonlinear_pair(v, out, k, br, bi, qr, qi, has_quintic):  # pragma: no cover - compiled
    """out[k] = βa|a|² (+ εγ a|a|⁴) of a = v[k] (v, out complex arrays as interleaved floats),
    in real arithmetic: the same operations as the complex ones, which LLVM does not
    vectorize on numba's complex values."""
    x, y = v[2 * k], v[2 * k + 1]
    a2 = x * x + y * y
    cr, ci = br * a2, bi * a2
    if has_quintic:
        cr += qr * a2 * a2
        ci += qi * a2 * a2
    out[2 * k], out[2 * k + 1] = cr * x - ci * y, cr * y + ci * x


@numba.njit(cache=True, nogil=True)
def nonlinear_kernel(u, beta, quintic, has_quintic):  # pragma: no cover - compiled
    """u = βu|u|² (+ εγ u|u|⁴) in place, for a flat complex array (in real arithmetic: 0.053
    against 0.076 ms at 256², the same numbers)."""
    v = u.view(np.float64)
    b, q = complex(beta), complex(quintic)
    for k in range(u.size):
        _nonlinear_pair(v, v, k, b.real, b.imag, q.real, q.imag, has_quintic)


@numba.njit(cache=True, nogil=True)
def nonlinear_max_kernel(u, beta, quintic, has_quintic, out):  # pragma: no cover - compiled
    """out = βu|u|² (+ εγ u|u|⁴) and max|u| returned (NaN if any entry is NaN), flat complex
    arrays (see :func:`nonlinear_max_real_kernel`)."""
    v, w = u.view(np.float64), out.view(np.float64)
    b, q = complex(beta), complex(quintic)
    for k in range(u.size):
        _nonlinear_pair(v, w, k, b.real, b.imag, q.real, q.imag, has_quintic)
    return max_abs_kernel(u)


@numba.njit(cache=True, nogil=True, inline="always")
def _layout(weight_rows, rows, k):  # pragma: no cover - compiled
    """(data row, weight row, mirrored) of the k-th row a stage kernel visits.

    The weights have one row shared by every row (``weight_rows`` 1), one row per row, or the
    rows 0…rows//2 of a point-symmetric operator, L̄(−k) = L̄(k): row r > rows//2 then reads
    row rows − r at the mirrored column (cols − c) % cols, and the rows are visited in the
    order 0, 1, rows − 1, 2, rows − 2, … so that the two readers of a weight row follow each
    other (the second reads it from cache).

    Each stage kernel writes this row loop out around its inlined element function: one loop
    taking the element function as an argument compiles, but numba's on-disk cache did not
    hold it (compiled again in every process, tried here), and an index array for the mirrored
    columns would stop the inner loops from vectorizing."""
    if weight_rows == 1:
        return k, 0, False
    if weight_rows == rows or k == 0:
        return k, k, False
    m = (k + 1) // 2
    if k % 2 == 1:
        return m, m, False
    return rows - m, m, True


@numba.njit(cache=True, nogil=True, inline="always")
def _stage_a(e2r, ur, qr, fr, o, o2, c, j):  # pragma: no cover - compiled
    a = e2r[j] * ur[c] + qr[j] * fr[c]
    o[c] = a
    o2[c] = e2r[j] * a


@numba.njit(cache=True, nogil=True)
def stage_a_kernel(e2, uh, q, fu, out, e2a):  # pragma: no cover - compiled
    """out = â = E2·Û + Q·F̂u (the first ETDRK4 stage) and e2a = E2·â (for the third; â
    itself is not needed again)."""
    rows, cols = uh.shape
    for k in range(rows):
        r, m, mirrored = _layout(e2.shape[0], rows, k)
        e2r, qr, ur, fr, o, o2 = e2[m], q[m], uh[r], fu[r], out[r], e2a[r]
        if mirrored:
            _stage_a(e2r, ur, qr, fr, o, o2, 0, 0)
            for c in range(1, cols):
                _stage_a(e2r, ur, qr, fr, o, o2, c, cols - c)
        else:
            for c in range(cols):
                _stage_a(e2r, ur, qr, fr, o, o2, c, c)


@numba.njit(cache=True, nogil=True, inline="always")
def _stage_b(e2r, ur, qr, fr, o, c, j):  # pragma: no cover - compiled
    o[c] = e2r[j] * ur[c] + qr[j] * fr[c]


@numba.njit(cache=True, nogil=True)
def stage_b_kernel(e2, uh, q, fa, out):  # pragma: no cover - compiled
    """out = E2·Û + Q·F̂a (the second ETDRK4 stage; E2·Û formed again, which costs less
    memory traffic than storing it in the first)."""
    rows, cols = uh.shape
    for k in range(rows):
        r, m, mirrored = _layout(e2.shape[0], rows, k)
        e2r, qr, ur, fr, o = e2[m], q[m], uh[r], fa[r], out[r]
        if mirrored:
            _stage_b(e2r, ur, qr, fr, o, 0, 0)
            for c in range(1, cols):
                _stage_b(e2r, ur, qr, fr, o, c, cols - c)
        else:
            for c in range(cols):
                _stage_b(e2r, ur, qr, fr, o, c, c)


@numba.njit(cache=True, nogil=True, inline="always")
def _stage_c(ar, qr, br, fr, o, c, j):  # pragma: no cover - compiled
    o[c] = ar[c] + qr[j] * (2.0 * br[c] - fr[c])


@numba.njit(cache=True, nogil=True)
def stage_c_kernel(e2a, q, fb, fu, out):  # pragma: no cover - compiled
    """out = E2·â + Q·(2F̂b − F̂u) (the third ETDRK4 stage), E2·â given."""
    rows, cols = e2a.shape
    for k in range(rows):
        r, m, mirrored = _layout(q.shape[0], rows, k)
        ar, qr, br, fr, o = e2a[r], q[m], fb[r], fu[r], out[r]
        if mirrored:
            _stage_c(ar, qr, br, fr, o, 0, 0)
            for c in range(1, cols):
                _stage_c(ar, qr, br, fr, o, c, cols - c)
        else:
            for c in range(cols):
                _stage_c(ar, qr, br, fr, o, c, c)


@numba.njit(cache=True, nogil=True, inline="always")
def _combine(er, w1, w2, w4, ur, f, ga, gb, gc, o, c, j):  # pragma: no cover - compiled
    o[c] = er[j] * ur[c] + w1[j] * f[c] + w2[j] * (ga[c] + gb[c]) + w4[j] * gc[c]


@numba.njit(cache=True, nogil=True)
def combine_kernel(e, uh, b1, fu, b2, fa, fb, b4, fc, out):  # pragma: no cover - compiled
    """out = E·Û + b1·F̂u + b2·(F̂a + F̂b) + b4·F̂c (the ETDRK4 update)."""
    rows, cols = uh.shape
    for k in range(rows):
        r, m, mirrored = _layout(e.shape[0], rows, k)
        er, w1, w2, w4 = e[m], b1[m], b2[m], b4[m]
        ur, f, ga, gb, gc, o = uh[r], fu[r], fa[r], fb[r], fc[r], out[r]
        if mirrored:
            _combine(er, w1, w2, w4, ur, f, ga, gb, gc, o, 0, 0)
            for c in range(1, cols):
                _combine(er, w1, w2, w4, ur, f, ga, gb, gc, o, c, cols - c)
        else:
            for c in range(cols):
                _combine(er, w1, w2, w4, ur, f, ga, gb, gc, o, c, c)


@numba.njit(cache=True, nogil=True, inline="always")
def _estimate(w4, f, g, c, j):  # pragma: no cover - compiled
    g[c] = w4[j] * (f[c] - g[c])


@numba.njit(cache=True, nogil=True)
def estimate_kernel(b4, f_new, fc):  # pragma: no cover - compiled
    """fc = b4·(F̂(u_{n+1}) − F̂c) in place: the embedded third-order solution minus the ETDRK4
    one."""
    rows, cols = fc.shape
    for k in range(rows):
        r, m, mirrored = _layout(b4.shape[0], rows, k)
        w4, f, g = b4[m], f_new[r], fc[r]
        if mirrored:
            _estimate(w4, f, g, 0, 0)
            for c in range(1, cols):
                _estimate(w4, f, g, c, cols - c)
        else:
            for c in range(cols):
                _estimate(w4, f, g, c, c)


@numba.njit(cache=True, nogil=True, inline="always")
def _combine_estimate(
    er, w1, w2, w4, ur, fur, ga, gb, gc, gp, o, c0, c1, c, j
):  # pragma: no cover - compiled
    f = fur[c]
    m = ga[c] + gb[c]
    x = w4[j] * gc[c]
    w = w2[j]
    o[c] = er[j] * ur[c] + w1[j] * f + w * m + x
    gc[c] = w * (c0 * gp[c] + c1 * f - m) - x


@numba.njit(cache=True, nogil=True)
def combine_estimate_kernel(
    e, uh, b1, fu, b2, fa, fb, b4, fc, f_prev, c0, c1, out
):  # pragma: no cover - compiled
    """:func:`combine_kernel` (into ``out``), and into ``fc`` (in place) the part of the error
    estimate without F̂(u_{n+1}): −b4·F̂c + b2·(c0·F̂_{n−1} + c1·F̂_n − (F̂a + F̂b)), with c0,
    c1 = 2·l0, 2·l1 (the quadrature term's weight 4h(φ2 − 2φ3) is 2·b2)."""
    rows, cols = uh.shape
    for k in range(rows):
        r, m, mirrored = _layout(e.shape[0], rows, k)
        er, w1, w2, w4 = e[m], b1[m], b2[m], b4[m]
        ur, fur, ga, gb, gc, gp, o = uh[r], fu[r], fa[r], fb[r], fc[r], f_prev[r], out[r]
        if mirrored:
            _combine_estimate(er, w1, w2, w4, ur, fur, ga, gb, gc, gp, o, c0, c1, 0, 0)
            for c in range(1, cols):
                _combine_estimate(er, w1, w2, w4, ur, fur, ga, gb, gc, gp, o, c0, c1, c, cols - c)
        else:
            for c in range(cols):
                _combine_estimate(er, w1, w2, w4, ur, fur, ga, gb, gc, gp, o, c0, c1, c, c)


@numba.njit(cache=True, nogil=True, inline="always")
def _estimate_final(w4, w2, c2, f, g, c, j):  # pragma: no cover - compiled
    g[c] += (w4[j] + c2 * w2[j]) * f[c]


@numba.njit(cache=True, nogil=True)
def estimate_final_kernel(b4, b2, c2, f_new, part):  # pragma: no cover - compiled
    """part += (b4 + c2·b2)·F̂(u_{n+1}): the estimate of :func:`combine_estimate_kernel`."""
    rows, cols = part.shape
    for k in range(rows):
        r, m, mirrored = _layout(b4.shape[0], rows, k)
        w4, w2, f, g = b4[m], b2[m], f_new[r], part[r]
        if mirrored:
            _estimate_final(w4, w2, c2, f, g, 0, 0)
            for c in range(1, cols):
                _estimate_final(w4, w2, c2, f, g, c, cols - c)
        else:
            for c in range(cols):
                _estimate_final(w4, w2, c2, f, g, c, c)


@numba.njit(cache=True, nogil=True)
def max_abs_kernel(x):  # pragma: no cover - compiled
    """max|x| of a flat complex array (NaN if any entry is NaN)."""
    m0 = m1 = m2 = m3 = 0.0
    bad = False
    n = x.size
    body = n - n % 4
    for i in range(0, body, 4):
        v0, v1, v2, v3 = _abs2(x[i]), _abs2(x[i + 1]), _abs2(x[i + 2]), _abs2(x[i + 3])
        m0, m1, m2, m3 = max(m0, v0), max(m1, v1), max(m2, v2), max(m3, v3)
        bad |= (v0 != v0) | (v1 != v1) | (v2 != v2) | (v3 != v3)
    for i in range(body, n):
        v = _abs2(x[i])
        m0 = max(m0, v)
        bad |= v != v
    return math.nan if bad else math.sqrt(max(max(m0, m1), max(m2, m3)))


@numba.njit(cache=True, nogil=True)
def _store_weights(i, h, p0, p1, p2, p3, e, b1, b2, b4):  # pragma: no cover - compiled
    """The weights of φ0…φ3 of z = hL̄ at mode i."""
    e[i] = p0
    b1[i] = h * (p1 - 3.0 * p2 + 4.0 * p3)
    b2[i] = h * (2.0 * p2 - 4.0 * p3)
    b4[i] = h * (4.0 * p3 - p2)


@numba.njit(cache=True, nogil=True)
def _small_arguments(z, modes, count, scale):  # pragma: no cover - compiled
    """Real and imaginary parts of scale·z at the first ``count`` of ``modes``."""
    zr, zi = np.empty(count), np.empty(count)
    for k in range(count):
        w = scale * z[modes[k]]
        zr[k], zi[k] = w.real, w.imag
    return zr, zi


@numba.njit(cache=True, nogil=True)
def weights_kernel(z, full_rows, full, h, e, e2, q, b1, b2, b4):  # pragma: no cover
    """E = φ0(z), E2 = φ0(z/2), Q = (h/2)φ1(z/2), b1 = h(φ1 − 3φ2 + 4φ3), b2 = h(2φ2 − 4φ3),
    b4 = h(4φ3 − φ2), all of z = hL̄ (Cox–Matthews ETDRK4); the outputs flat, z as a 2D view
    (rows, columns) of the first rows of ``full_rows`` (all of them, the first rows//2 + 1 of a
    point-symmetric operator, or one row) and the first columns of ``full`` wave numbers (all
    of them, or the half spectrum of real FFTs).

    The numbers of :func:`~tdgl.core.phi_functions.phi_scalar` for z/2 (φ2, φ3 not formed) and
    for z, with E = E2² (one complex exponential per mode instead of two, within a few ulp of
    e^z; the forward recurrence and the Taylor branch take φ0 as given), and with less work: a
    mode copies the weights of an earlier mode with the same z, its mirror −k (the symbols are
    even, L̄(−k) = L̄(k): half the φ-work of a full spectrum) or its column in the first row;
    the arguments of the Taylor branch are collected and summed together
    (:func:`~tdgl.core.phi_functions.phi3_taylor_many`)."""
    rows, cols = z.shape
    zf = z.reshape(-1)
    n = zf.size
    source = np.full(n, -1)  # the earlier mode whose weights a mode copies
    small, small_half, large = np.empty(n, np.int64), np.empty(n, np.int64), np.empty(n, np.int64)
    ns = nh = nl = 0
    for r in range(rows):
        mr = full_rows - r if r > 0 else 0
        for c in range(cols):
            i = r * cols + c
            zi = zf[i]
            if r > 0 and z[0, c] == zi:
                source[i] = c
                continue
            mc = full - c if c > 0 else 0
            j = mr * cols + mc
            if mr < rows and mc < cols and j < i and z[mr, mc] == zi:
                source[i] = j
                continue
            w = 0.5 * zi
            if is_small(w):
                small_half[nh] = i
                nh += 1
            else:
                h0 = np.exp(w)
                e2[i] = h0
                q[i] = 0.5 * h * ((h0 - 1.0) / w)
            if is_small(zi):
                small[ns] = i
                ns += 1
            else:
                large[nl] = i
                nl += 1
    zr, zim = _small_arguments(zf, small_half, nh, 0.5)
    pr, pim = phi3_taylor_many(zr, zim)
    for k in range(nh):
        i = small_half[k]
        w = 0.5 * zf[i]
        e2[i] = np.exp(w)
        q[i] = 0.5 * h * (1.0 + w * (0.5 + w * complex(pr[k], pim[k])))
    for k in range(nl):
        i = large[k]
        p0 = e2[i] * e2[i]
        p1, p2, p3 = phi_recurrence(zf[i], p0)
        _store_weights(i, h, p0, p1, p2, p3, e, b1, b2, b4)
    zr, zim = _small_arguments(zf, small, ns, 1.0)
    pr, pim = phi3_taylor_many(zr, zim)
    for k in range(ns):
        i = small[k]
        zi = zf[i]
        p3 = complex(pr[k], pim[k])
        p2 = 0.5 + zi * p3
        _store_weights(i, h, e2[i] * e2[i], 1.0 + zi * p2, p2, p3, e, b1, b2, b4)
    for i in range(n):  # in order: a source is final when it is copied
        j = source[i]
        if j >= 0:
            e[i], e2[i], q[i], b1[i], b2[i], b4[i] = e[j], e2[j], q[j], b1[j], b2[j], b4[j]


@numba.njit(cache=True, nogil=True)
def remainder_kernel(n, vh, s_xx, s_xz, c1, c2):  # pragma: no cover - compiled
    """n += (c1·s_ξξ + c2·s_ξζ)·v̂ in place, on 2D arrays (s_ξξ of shape (rows, 1)): the
    remainder (L(τ) − L̄)v̂ of the explicit part, c1, c2 the differences of d1, d2 to their
    step means."""
    rows, cols = n.shape
    for r in range(rows):
        sx = s_xx[r, 0]
        for c in range(cols):
            n[r, c] += (c1 * sx + c2 * s_xz[r, c]) * vh[r, c]


def max_abs(x: np.ndarray) -> float:
    """max|x| of a complex array (one pass, NaN-propagating)."""
    return float(max_abs_kernel(x.reshape(-1)))


_NOT_CONTIGUOUS = "internal error: ETDRK4 kernels need C-contiguous arrays"


def rows(x: np.ndarray) -> np.ndarray:
    """A 2D view (rows, last axis) of a C-contiguous array (1D: one row; never a copy)."""
    if not x.flags.c_contiguous:
        raise ValueError(_NOT_CONTIGUOUS)
    return x if x.ndim == 2 else x.reshape(-1, x.shape[-1])


def flat(x: np.ndarray) -> np.ndarray:
    """A flat view of a C-contiguous array (never a copy: the kernels write into it)."""
    if not x.flags.c_contiguous:
        raise ValueError(_NOT_CONTIGUOUS)
    return x.reshape(-1)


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
    (:func:`_layout`), the arrays 2D (rows, last axis), ``ws`` and ``xs`` tuples of equal
    length, ``out`` none of the ``xs``: a stage or update of an exponential Runge–Kutta scheme
    with any number of terms (:mod:`tdgl.core.stepping.etd35`), one pass over memory per term
    on a row that stays in cache, in real arithmetic on interleaved floats."""
    rows, cols = out.shape
    m = len(xs)
    weight_rows = ws[0].shape[0]
    of = out.view(np.float64)
    for k in range(rows):
        r, wr, mirrored = _layout(weight_rows, rows, k)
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
    the stage's node by E in the layout of :func:`_layout`); y, out 2D, k 3D (stage, rows,
    last axis). The real combination runs on the arrays viewed as interleaved floats (numba
    does not vectorize arithmetic on its complex values), E's complex product after it."""
    rows, cols = out.shape
    m = coefficients.size
    yf, kf, of = y.view(np.float64), k.view(np.float64), out.view(np.float64)
    for kk in range(rows):
        r, wr, mirrored = _layout(e.shape[0], rows, kk)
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
    differences of DOP853 carried by E (layout of :func:`_layout`), in one pass over k (the
    real combinations on interleaved floats, as :func:`lawson_stage_kernel`)."""
    stages, rows, cols = k.shape
    kf = k.view(np.float64)
    s5 = s3 = 0.0
    d5 = np.empty(2 * cols)
    d3 = np.empty(2 * cols)
    for kk in range(rows):
        r, wr, mirrored = _layout(e.shape[0], rows, kk)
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
