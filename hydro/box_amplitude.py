"""The TDGL's amplitude field and the shearing box's fields, both ways (eq:neutral, eq:A_bar).

The hybrid TDGL's envelope Ā(ξ, ζ) (ξ, ζ = εx, εy, eq:long_scales_d) multiplies the layering
mode: to leading order the primitive deviations are

    (ν − ν0, u − εy, w, θ − θ0) = ε^{1/2} [Ā T φ̄ e^{iky} + c.c.],       k = εq,

with φ̄ the unit right eigenvector of 𝓛0(0, k) (ν-component > 0) and T = diag(1, i, i, 1), as in
:mod:`hydro.layering_discretisation`. In two dimensions the envelope's ξ-structure puts the
density wave on modes (k_x, k_y) with k_x ≠ 0. :func:`fields_from_amplitude` gives each of its
Fourier modes the layering eigenvector of the k_x = 0 block at the same k_y
(:func:`layering_modes`): the field the TDGL itself describes, Ā(ξ, ζ) times the 1D layering
mode, so that the DNS and the TDGL start from the same state. The frozen block 𝓛0(k_x, k_y)
of a mode with k_x ≠ 0 is no substitute: the operator of a sheared mode depends on time
(k_y(t) = k_y0 − εtk_x), and its frozen leading eigenvalue, +9 to +33 per unit τ at the
8λ × 4λ box's modes (or a complex pair), is not a layering rate (σ_c ≈ 10⁻⁴); started on its
eigenvector a mode's density grows ×34 before it decays, against ×3 from the k_x = 0 vector
or a pure density (tests/hydro/test_sheared_modes_linear.py). :func:`envelope` takes the
layering component of every mode with the matching left eigenvector, keeps the carrier's band
k_y ∈ (k/2, 3k/2) (no mean mode, no second harmonic) and removes the carrier. At k_x = 0 both
reduce to φ̄, φ̃ of the 1D DNS (:meth:`hydro.dns.LayeringDNS.amplitude`;
tests/hydro/test_shearing_box.py). The box must hold a whole number M ≥ 1 of carrier
wavelengths, L_y = 2πM/k; Ā varies along ζ only on the modes |j| < M/2 the band keeps.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .box_discretisation import BoxDiscretisation
from .dns import LayeringDNS
from .layering_discretisation import T_FACTORS


def carrier(box: BoxDiscretisation, q: float) -> LayeringDNS:
    """The layering discretisation whose critical mode is the carrier k = εq of the box.

    Raises:
        ValueError: L_y does not hold a whole number of wavelengths 2π/(εq).
    """
    ly, ny = box.grid_.lengths[1], box.grid_.points[1]
    wavelengths = ly * box.eps * q / (2.0 * np.pi)
    count = round(wavelengths)
    if count < 1 or abs(wavelengths - count) > 1e-9 * wavelengths:
        msg = (
            f"q = {q!r}: the box's L_y = {ly:.6g} holds {wavelengths:.6g} wavelengths "
            "2π/(εq); it must hold a whole number"
        )
        raise ValueError(msg)
    return LayeringDNS(box.flow, count, ny, q=q, dissipation=box.dissipation)


def fields_from_amplitude(box: BoxDiscretisation, amplitude: np.ndarray, q: float) -> dict:
    """The primitive deviations of the envelope Ā (complex, on the box's grid, shape
    (N_x, N_y)) on the carrier k = εq: the field the TDGL describes, to linear order.

    The density deviation is ε^{1/2}[Ā T_ν φ̄_ν e^{iky} + c.c.] (module docstring); each of its
    Fourier modes k = (k_x, k_y) carries the layering eigenvector of the k_x = 0 block
    𝓛0(0, k_y) (:func:`layering_modes`), the TDGL's own carrier: Ā times the 1D layering
    mode. The modes k_y = 0 carry nothing (there is no layering mode at k_y = 0)."""
    amplitude = np.asarray(amplitude, dtype=complex)
    if amplitude.shape != tuple(box.grid_.points) or not np.all(np.isfinite(amplitude)):
        msg = f"amplitude must be finite with shape {tuple(box.grid_.points)}"
        raise ValueError(msg)
    scale = _density_scale(carrier(box, q))
    _, y = box.grid()
    wave = np.sqrt(box.eps) * scale * amplitude * np.exp(1j * box.eps * q * y)
    right, _ = layering_modes(box)
    return box.primitive(box.grid_.forward(2.0 * wave.real) * right, 0.0)


def envelope(box: BoxDiscretisation, fields: dict[str, np.ndarray], q: float) -> np.ndarray:
    """Ā(x, y) of laboratory-frame primitive deviations (each (N_x, N_y)) on the carrier
    k = εq, at a time the box has been sheared by whole lengths (then the laboratory grid is
    the sheared one): the layering component of every mode (the left eigenvector of
    :func:`layering_modes`) in the carrier's band k_y ∈ (k/2, 3k/2), the carrier removed —
    the inverse of :func:`fields_from_amplitude` to linear order."""
    layer = carrier(box, q)
    _, left = layering_modes(box)
    density = np.einsum("axy,axy->xy", left, box.conservative(fields))
    index_y = box.grid_.index_y[0]
    band = (index_y > 0.5 * layer.critical_mode) & (index_y < 1.5 * layer.critical_mode)
    nx = box.grid_.points[0]
    full = np.zeros((nx, index_y.size), complex)
    full[: nx // 2 + 1] = density * band
    full[nx // 2 + 1 :] = np.conj(density[1 : (nx + 1) // 2][::-1][:, -index_y]) * band
    _, y = box.grid()
    analytic = np.fft.ifft2(full)
    return analytic * np.exp(-1j * box.eps * q * y) / (np.sqrt(box.eps) * _density_scale(layer))


@lru_cache(maxsize=8)
def layering_modes(box: BoxDiscretisation) -> tuple[np.ndarray, np.ndarray]:
    """The right and left layering eigenvectors of every mode: those of the k_x = 0 block
    𝓛0(0, k_y) (:meth:`BoxDiscretisation.blocks` at zero strain, conservative variables) at
    the mode's k_y, for every k_x (module docstring) — the eigenvalue of largest real part, as
    in :class:`~hydro.dns.LayeringDNS` —, the right one scaled to a unit density component,
    the left one to left·right = 1; zero at k_y = 0. Each of shape (4, N_x//2 + 1, N_y),
    read-only (cached per box)."""
    lam, vectors = np.linalg.eig(box.blocks(0.0)[0])
    branch = np.argmax(lam.real, axis=-1)[..., None, None]
    right = np.take_along_axis(vectors, branch, axis=-1)[..., 0]
    left = np.take_along_axis(np.linalg.inv(vectors), np.swapaxes(branch, -1, -2), axis=-2)
    density = right[..., :1]
    right, left = right / density, left[..., 0, :] * density
    right[0] = left[0] = 0.0
    shape = (4, box.grid_.points[0] // 2 + 1, box.grid_.points[1])
    right = np.broadcast_to(np.moveaxis(right, -1, 0)[:, None, :], shape)
    left = np.broadcast_to(np.moveaxis(left, -1, 0)[:, None, :], shape)
    return right, left


def _density_scale(layer: LayeringDNS) -> complex:
    """T_ν φ̄_ν: the density component of the carrier's unit eigenvector (eq:neutral)."""
    right, _ = layer.eigenvectors
    return T_FACTORS[0] * right[0]


def structure(amplitude: np.ndarray, dx: float, k: float) -> dict[str, float]:
    """Measures of the ξ-structure of an envelope Ā[x, y] (:func:`envelope`; x along the
    flow with spacing ``dx`` in particle diameters, k = εq the carrier):

    * ``rms``: the rms of |Ā|;
    * ``coherence`` C = Σ_y|⟨Ā⟩_x|² / ⟨|Ā|²⟩ — 1 for bands parallel to the flow (Ā independent
      of x), ~1/N_x for independent columns;
    * ``length`` ℓ_ξ = 2π/k_rms, k_rms² the |Â|²-weighted mean of k_x² (∞ for an
      x-independent Ā), in particle diameters;
    * ``tilt``: the band orientation atan(⟨k_x⟩/k) in degrees, ⟨k_x⟩ the |Â|²-weighted mean
      (signed: the shear treats the two tilts differently);
    * ``short``: the share of |Â|² at |k_x| ≥ 2/λ (ξ-wavelengths below πλ, λ = 2π/k), what
      the TDGL's anti-diffusion d̄1 < 0 would make grow.
    """
    a = np.asarray(amplitude)
    power = (np.abs(np.fft.fft(a, axis=0)) ** 2).sum(axis=1)
    kx = 2.0 * np.pi * np.fft.fftfreq(a.shape[0], dx)
    total = power.sum()
    if total == 0.0:
        nan = float("nan")
        return {"rms": 0.0, "coherence": nan, "length": nan, "tilt": nan, "short": nan}
    k_rms = np.sqrt((kx**2 * power).sum() / total)
    wavelength = 2.0 * np.pi / k
    return {
        "rms": float(np.sqrt(np.mean(np.abs(a) ** 2))),
        "coherence": float(np.sum(np.abs(a.mean(axis=0)) ** 2) * a.shape[0] ** 2 / total),
        "length": float(2.0 * np.pi / k_rms) if k_rms > 0 else np.inf,
        "tilt": float(np.degrees(np.arctan((kx * power).sum() / total / k))),
        "short": float(power[np.abs(kx) >= 2.0 / wavelength].sum() / total),
    }
