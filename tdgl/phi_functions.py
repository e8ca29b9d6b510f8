"""The φ-functions of exponential integrators, evaluated without cancellation.

φ0(z) = e^z and φ_{k+1}(z) = (φ_k(z) − 1/k!)/z. The recurrence cancels catastrophically for
small |z|, so for |z| < 1 we sum the Taylor series φ3(z) = Σ_j z^j/(j+3)! and run the
recurrence backwards, φ_k = 1/k! + z φ_{k+1}, which is stable there. For |z| ≥ 1 the forward
recurrence loses at most a few digits. Both branches are valid for complex z (no half-circle
contour with a real part taken, which is wrong for a complex linear part).
"""

from __future__ import annotations

import math

import numpy as np

_SMALL = 1.0
"""|z| below which the Taylor branch is used."""
_TERMS = 18
"""Taylor terms of φ3: the remainder is below |z|^18/21! < 1e-19 for |z| < 1."""
_PHI3_COEFFICIENTS = np.array([1.0 / math.factorial(j + 3) for j in range(_TERMS)])


def phi_functions(z: np.ndarray | complex) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                     np.ndarray]:
    """φ0, φ1, φ2, φ3 of a complex array, accurate to round-off for every z.

    Args:
        z: complex (or real) arguments, any shape.

    Returns:
        The four arrays (φ0, φ1, φ2, φ3), complex, of the shape of ``z``.
    """
    z = np.asarray(z, dtype=complex)
    small = np.abs(z) < _SMALL
    with np.errstate(over="ignore", invalid="ignore"):
        phi0 = np.exp(z)
        zl = np.where(small, 1.0, z)
        phi1 = (phi0 - 1.0) / zl
        phi2 = (phi1 - 1.0) / zl
        phi3 = (phi2 - 0.5) / zl
    if np.any(small):
        zs = z[small]
        p3 = np.zeros_like(zs)
        for c in _PHI3_COEFFICIENTS[::-1]:
            p3 = p3 * zs + c
        p2 = 0.5 + zs * p3
        phi3[small] = p3
        phi2[small] = p2
        phi1[small] = 1.0 + zs * p2
    return phi0, phi1, phi2, phi3
