r"""The area fraction ν(x, y) reconstructed from the amplitude Ā (eq:neutral, eq:A_bar).

Derivation (docs/scenes.md). The neutral solution is φ̂ = A^L φ^L_qc e^{i q_c ζ} + c.c.
(eq:neutral) with A^L = εA^L_1 + O(ε²) (eq:amp_exp) and Ā = ε^{1/2} A^L_1 (eq:A_bar), so
A^L = ε^{1/2} Ā to leading order; the hybrid solution (eq:neutral2) has the same form with
A(ξ, ζ, τ) once φ^NL has decayed. φ̂ = φ − φ0 (eq:fourier) and the density component of
φ^L_q = (ν_q, i u_q, i w_q, θ_q) is the real ν_q, hence

    ν(x, y) = ν0 + ε^{1/2} (Ā ν_qc e^{i q_c ζ} + c.c.) = ν0 + 2 ε^{1/2} Re(Ā ν_qc e^{i q_c ζ}),

with (ξ, ζ) = ε(x, y) (eq:long_scales_d): e^{i q_c ζ} = e^{i k_c y}, k_c = ε q_c. The field is
evaluated on the TDGL grid refined by Fourier interpolation of Ā (exact for band-limited Ā).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Carrier:
    """The layering mode Ā multiplies: ν − ν0 = 2ε^{1/2} Re(Ā ν_qc e^{i q_c ζ}).

    Args:
        eps: ε.
        q_c: critical wave number in ζ.
        nu0: base area fraction.
        vector: φ^L_qc = (ν_q, u_q, w_q, θ_q), the right eigenvector (eq:varphiq); for a
            generic model only ν_q is known (the others NaN).
        theta0: base temperature θ0 (NaN if unknown).
    """

    eps: float
    q_c: float
    nu0: float
    vector: tuple[float, float, float, float]
    theta0: float = math.nan

    @classmethod
    def from_flow(cls, flow: Any, q_c: float, method: str = "analytic") -> Carrier:
        """The carrier of a :class:`coefficients.GranularShear` point at q_c.

        Args:
            flow: the granular point (scalar parameters).
            q_c: the critical wave number the amplitude refers to.
            method: "analytic" (closed-form eigenvector) or any other route name (LAPACK).
        """
        vectors = flow.eigenvectors(q_c, "analytic" if method == "analytic" else "numeric")
        vector = tuple(float(v) for v in np.real(vectors.right))
        return cls(float(flow.eps), float(q_c), float(flow.nu0), vector, float(flow.theta0))

    @property
    def nu_q(self) -> float:
        """float: the density component ν_qc"""
        return self.vector[0]

    def relative_perturbation(self) -> dict[str, float]:
        """max|δφ_i| / (base scale) per unit max|Ā|: 2ε^{1/2}|φ_i| over ν0, √θ0, √θ0, θ0."""
        scales = (self.nu0, math.sqrt(self.theta0), math.sqrt(self.theta0), self.theta0)
        names = ("density", "velocity u", "velocity w", "temperature")
        factor = 2.0 * math.sqrt(self.eps)
        return {
            n: factor * abs(v) / s
            for n, v, s in zip(names, self.vector, scales, strict=True)
            if math.isfinite(v) and math.isfinite(s)
        }

    def validity_bound(self, fraction: float) -> tuple[float, str]:
        """The validity bound: the max|Ā| at which the first field is ``fraction`` off its base
        value (docs/scenes.md, "The validity bound"), and that field's name.

        Not to be confused with ``hydro-check``'s nonlinear departure (the DNS growth rate
        10 % off σ, docs/hydro.md), which lies at a ~10× larger |Ā| at the default point.
        """
        per_unit = self.relative_perturbation()
        worst = max(per_unit, key=per_unit.get)
        return fraction / per_unit[worst], worst


@dataclass(frozen=True)
class AreaFraction:
    """ν on a grid.

    Args:
        nu: the area fraction, shape of the (refined) grid.
        zeta: the ζ coordinates (cell centres) of the last axis.
        xi: the ξ coordinates of the first axis (2D), else None.
        eps: ε, to convert to x = ξ/ε, y = ζ/ε.
    """

    nu: np.ndarray
    zeta: np.ndarray
    xi: np.ndarray | None
    eps: float


def refinement(n: int, length: float, q_c: float, points_per_wavelength: int) -> int:
    """The smallest integer factor giving ≥ points_per_wavelength points per 2π/q_c."""
    return max(1, math.ceil(points_per_wavelength * q_c * length / (2 * math.pi * n)))


def fourier_refine(data: np.ndarray, factors: tuple[int, ...]) -> np.ndarray:
    """Trigonometric interpolation of periodic ``data`` onto a grid ``factors`` times finer.

    The samples of the refined grid at the original points equal ``data`` (the Nyquist mode
    of an even axis is split symmetrically).
    """
    spectrum = np.fft.fftn(data)
    for axis, factor in enumerate(factors):
        n = data.shape[axis]
        if factor == 1:
            continue
        spectrum = np.moveaxis(spectrum, axis, 0)
        padded = np.zeros((n * factor, *spectrum.shape[1:]), dtype=complex)
        half = (n + 1) // 2
        padded[:half] = spectrum[:half]
        padded[n * factor - (n - half) :] = spectrum[half:]
        if n % 2 == 0:
            padded[n // 2] = 0.5 * spectrum[n // 2]
            padded[n * factor - n // 2] = 0.5 * spectrum[n // 2]
        spectrum = np.moveaxis(padded * factor, 0, axis)
    return np.fft.ifftn(spectrum)


def refined_centres(n: int, length: float, factor: int) -> np.ndarray:
    """The points of a periodic grid of n cells on [0, length] refined ``factor`` times,
    starting at the first cell centre (where :func:`fourier_refine` starts)."""
    return length / n * (0.5 + np.arange(n * factor) / factor)


def area_fraction(
    amplitude: np.ndarray,
    lengths: tuple[float, ...],
    carrier: Carrier,
    factors: tuple[int, ...] | None = None,
) -> AreaFraction:
    """ν = ν0 + 2ε^{1/2} Re(Ā ν_qc e^{i q_c ζ}) on the (refined) grid.

    Args:
        amplitude: Ā on the TDGL grid (last axis ζ).
        lengths: the domain lengths in ζ units.
        carrier: ε, q_c, ν0 and φ^L_qc.
        factors: refinement per axis (default: none).

    Returns:
        The reconstructed area fraction.
    """
    factors = factors or (1,) * amplitude.ndim
    a = fourier_refine(amplitude, factors)
    coords = [
        refined_centres(n, L, f) for n, L, f in zip(amplitude.shape, lengths, factors, strict=True)
    ]
    zeta = coords[-1]
    nu = carrier.nu0 + 2 * math.sqrt(carrier.eps) * np.real(
        a * carrier.nu_q * np.exp(1j * carrier.q_c * zeta)
    )
    return AreaFraction(nu, zeta, coords[0] if amplitude.ndim == 2 else None, carrier.eps)
