"""The φ-functions of exponential integrators, evaluated without cancellation.

φ0(z) = e^z and φ_{k+1}(z) = (φ_k(z) − 1/k!)/z. The recurrence cancels catastrophically for
small |z|, so for |z| < 1 we sum the Taylor series φ3(z) = Σ_j z^j/(j+3)! and run the
recurrence backwards, φ_k = 1/k! + z φ_{k+1}, which is stable there. For |z| ≥ 1 the forward
recurrence loses at most a few digits. Both branches are valid for complex z (no half-circle
contour with a real part taken, which is wrong for a complex linear part).

The element-wise work is one compiled pass (:func:`phi_scalar`, numba, cached on disk). The
ETDRK4 weights (:mod:`tdgl.core.kernels`, fused with the weight combinations) use its branches
apart: :func:`phi_recurrence` per element from a given φ0, and :func:`phi3_taylor_many` for
all the arguments of the Taylor branch at once, which vectorizes (the same operations).
"""

from __future__ import annotations

import math

import numba
import numpy as np

_SMALL = 1.0
"""|z| below which the Taylor branch is used."""
_TERMS = 18
"""Taylor terms of φ3: the remainder is below |z|^18/21! < 1e-19 for |z| < 1."""
_PHI3_COEFFICIENTS = np.array([1.0 / math.factorial(j + 3) for j in range(_TERMS)])


@numba.njit(cache=True, nogil=True)
def is_small(z):  # pragma: no cover - compiled
    """abs(z) < _SMALL (the Taylor branch), decided by |z|² away from the boundary: the same
    answer as abs, a hypot (about 10 ns, as much as the rest of a φ-weight's branch test and
    more than its divisions' share)."""
    r2 = z.real * z.real + z.imag * z.imag
    if r2 < (1.0 - 1e-6) * _SMALL * _SMALL:
        return True
    if r2 > (1.0 + 1e-6) * _SMALL * _SMALL:
        return False
    return abs(z) < _SMALL


@numba.njit(cache=True, nogil=True)
def _phi3_taylor(z):  # pragma: no cover - compiled
    """φ3(z) by its Taylor series (|z| < 1)."""
    p3 = 0j
    for j in range(_TERMS - 1, -1, -1):
        p3 = p3 * z + _PHI3_COEFFICIENTS[j]
    return p3


@numba.njit(cache=True, nogil=True)
def phi3_taylor_many(zr, zi):  # pragma: no cover - compiled
    """φ3 by its Taylor series (|z| < 1) of many arguments, given by real and imaginary parts:
    the same operations as :func:`phi_scalar`'s, with the loop over the arguments innermost
    (vectorized; one Horner chain per argument is bound by its latency). Returns (Re, Im)."""
    m = zr.size
    pr, pi = np.zeros(m), np.zeros(m)
    for j in range(_TERMS - 1, -1, -1):
        c = _PHI3_COEFFICIENTS[j]
        for k in range(m):
            a, b, x, y = pr[k], pi[k], zr[k], zi[k]
            pr[k] = (a * x - b * y) + c
            pi[k] = a * y + b * x
    return pr, pi


@numba.njit(cache=True, nogil=True)
def phi_recurrence(z, phi0):  # pragma: no cover - compiled
    """(φ1, φ2, φ3) of one complex number by the forward recurrence from φ0 = e^z (|z| ≥ 1)."""
    phi1 = (phi0 - 1.0) / z
    phi2 = (phi1 - 1.0) / z
    return phi1, phi2, (phi2 - 0.5) / z


@numba.njit(cache=True, nogil=True)
def phi_large(z):  # pragma: no cover - compiled
    """(φ0, φ1, φ2, φ3) of one complex number by the forward recurrence (|z| ≥ 1)."""
    phi0 = np.exp(z)
    phi1, phi2, phi3 = phi_recurrence(z, phi0)
    return phi0, phi1, phi2, phi3


@numba.njit(cache=True, nogil=True)
def phi_scalar(z):  # pragma: no cover - compiled
    """(φ0, φ1, φ2, φ3) of one complex number: Taylor + backward recurrence for |z| < 1."""
    if is_small(z):
        p3 = _phi3_taylor(z)
        p2 = 0.5 + z * p3
        return np.exp(z), 1.0 + z * p2, p2, p3
    return phi_large(z)


@numba.njit(cache=True, nogil=True)
def _phi_kernel(z, phi0, phi1, phi2, phi3):  # pragma: no cover - compiled
    for i in range(z.size):
        phi0[i], phi1[i], phi2[i], phi3[i] = phi_scalar(z[i])


def phi_functions(
    z: np.ndarray | complex,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """φ0, φ1, φ2, φ3 of a complex array, accurate to round-off for every z.

    Args:
        z: complex (or real) arguments, any shape.

    Returns:
        The four arrays (φ0, φ1, φ2, φ3), complex, of the shape of ``z``.
    """
    z = np.ascontiguousarray(z, dtype=complex)
    out = [np.empty_like(z) for _ in range(4)]
    _phi_kernel(z.reshape(-1), *(o.reshape(-1) for o in out))
    return out[0], out[1], out[2], out[3]
