"""Fused element-wise kernels of the schemes' stages (numba, cached on disk).

Each kernel is one pass over memory; the schemes of :mod:`tdgl.core.stepping` call them on
views of C-contiguous arrays: the stage kernels on 2D views (rows, last axis; a 1D problem is
one row), with φ-weights in one of three layouts (:func:`layout`): one row per row; one row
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

from .phi_functions import is_small, phi3_taylor_many, phi_recurrence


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
def layout(weight_rows, rows, k):  # pragma: no cover - compiled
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
        r, m, mirrored = layout(e2.shape[0], rows, k)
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
        r, m, mirrored = layout(e2.shape[0], rows, k)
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
        r, m, mirrored = layout(q.shape[0], rows, k)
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
        r, m, mirrored = layout(e.shape[0], rows, k)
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
        r, m, mirrored = layout(b4.shape[0], rows, k)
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
        r, m, mirrored = layout(e.shape[0], rows, k)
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
        r, m, mirrored = layout(b4.shape[0], rows, k)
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
