"""Plane waves A = a e^{i(Kζ − Ωτ)} of the 1D TDGL equation and their Eckhaus stability.

For ∂τA = σA + d∂ζ²A + A G(|A|²), G(s) = βs + εγs² (eq:red_TDGL3_layer; first line of
eq:GL5_red), with σ, d, β, γ possibly complex (complex Ginzburg–Landau), a plane wave of
wavenumber K has s = a² > 0 with

    g_r(s) := Re σ + Re β s + ε Re γ s² = Re d K²,        Ω = Im d K² − Im σ − Im G(s).

So existence and amplitude depend on the real parts only; the roots are labelled as in
:mod:`tdgl.analysis.steady`: ``"node"`` (g_r' < 0) and ``"saddle"`` (g_r' > 0).

Linearisation. Writing A = (a + w) e^{i(Kζ−Ωτ)} and w = p e^{iQζ+λτ} + q̄ e^{−iQζ+λ̄τ}
gives, with c = s G'(s) (Bloch matrix, :func:`bloch_matrix`),

    λ (p, q) = [[−d(Q² + 2KQ) + c, c], [c̄, −d̄(Q² − 2KQ) + c̄]] (p, q).

Phase–amplitude form and the Eckhaus/Benjamin–Feir criterion. With A = r e^{iθ},
r = a + ρ, θ = Kζ − Ωτ + ψ/a, the linearised equations are (d = d_r + i d_i, c = c_r + i c_i)

    ρ_τ = 2c_r ρ − 2K(d_r ψ' + d_i ρ') + d_r ρ'' − d_i ψ'',
    ψ_τ = 2c_i ρ + 2K(d_r ρ' − d_i ψ') + d_i ρ'' + d_r ψ''.

For c_r = s g_r'(s) < 0 the amplitude ρ is slaved; expanding the phase branch
λ(Q) = iλ₁Q − D Q² + O(Q³) gives the phase diffusion coefficient

    D = d_r + d_i c_i/c_r + (2 d_r² K²/c_r)(1 + c_i²/c_r²),

and long-wave stability iff c_r < 0 and D > 0 (:class:`PlaneWaves` ``stable``). For real
coefficients this is D = d (1 − 2dK²/(−s g'(s))), i.e. stability iff −s g'(s) > 2 d K², and
it is exact for all Q when d > 0: the eigenvalues are c − dQ² ± √(c² + 4d²K²Q²), and the
larger one is positive iff Q² < 4K² + 2c/d, a band that is non-empty iff 2dK² > −c. With
d K² = g(s) the criterion reads 2g + s g' < 0, i.e. (s² g)' < 0:

    h(s) := 2σ + 3βs + 4εγs² < 0,

so the Eckhaus band of the cubic–quintic equation ends at the root s_E of h on the node
side, K_E² = g(s_E)/d; for the cubic real equation K_E² = σ/(3d) (β < 0). For the complex
cubic equation, with b = d_i/d_r and c = Im β/Re β, D > 0 iff
K² < Re σ (1 + bc)/(d_r (3 + bc + 2c²)) (1 + bc > 0: Benjamin–Feir–Newell). For complex
coefficients the long-wave criterion is necessary only: use :func:`bloch_eigenvalues` for
the full spectrum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foundation.checks import ArrayLike, complex_array, positive_array, real_array

from .steady import quadratic_roots

PLANE_WAVE_BRANCHES = ("node", "saddle")


@dataclass(frozen=True)
class PlaneWaves:
    """Plane waves of one wavenumber K, two slots on the last axis (node, saddle).

    Attributes:
        wavenumber: K, broadcast to the leading shape (...).
        amplitude2: s = a² of each root, shape (..., 2), NaN where absent.
        frequency: Ω, with A = a e^{i(Kζ − Ωτ)} (0 for real coefficients).
        growth_slope: c = s G'(s) (complex), the coupling in :func:`bloch_matrix`; its real
            part s g_r'(s) is half the amplitude-mode eigenvalue at Q = 0.
        phase_diffusion: D, the phase diffusion coefficient of the long-wave expansion.
        stable: long-wave (Eckhaus / Benjamin–Feir) stable: Re c < 0 and D > 0. Exact for
            real coefficients with d > 0.
    """

    wavenumber: np.ndarray
    amplitude2: np.ndarray
    frequency: np.ndarray
    growth_slope: np.ndarray
    phase_diffusion: np.ndarray
    stable: np.ndarray


def plane_waves(
    wavenumber: ArrayLike,
    sigma: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike = 0.0,
    eps: ArrayLike = 1.0,
    d: ArrayLike = 1.0,
) -> PlaneWaves:
    """Plane waves A = a e^{i(Kζ − Ωτ)}: amplitude, frequency and long-wave stability.

    Args:
        wavenumber: K.
        sigma: σ (complex allowed).
        beta: β (complex allowed).
        gamma: γ (complex allowed).
        eps: ε > 0 (real).
        d: diffusion constant d (complex allowed).

    Returns:
        A :class:`PlaneWaves`, broadcast over the arguments.

    Raises:
        ValueError: an argument is not finite, K or ε is not real, or eps ≤ 0.
    """
    k = real_array("wavenumber", wavenumber)
    sigma_, beta_, gamma_, d_ = (
        complex_array(n, v)
        for n, v in (("sigma", sigma), ("beta", beta), ("gamma", gamma), ("d", d))
    )
    eps_ = positive_array("eps", eps)
    k, sigma_, beta_, quintic, d_ = np.broadcast_arrays(k, sigma_, beta_, eps_ * gamma_, d_)
    node, saddle, root = quadratic_roots(sigma_.real - d_.real * k**2, beta_.real, quintic.real)
    s = np.stack([node, saddle], axis=-1)
    slope_r = np.stack([-root, root], axis=-1)
    kk, sig, bet, quint, dd = (x[..., None] for x in (k, sigma_, beta_, quintic, d_))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        c = s * slope_r + 1j * s * (bet.imag + 2.0 * quint.imag * s)
        frequency = dd.imag * kk**2 - sig.imag - (bet.imag * s + quint.imag * s**2)
        ratio = c.imag / c.real
        diffusion = (
            dd.real + dd.imag * ratio + 2.0 * dd.real**2 * kk**2 * (1.0 + ratio**2) / c.real
        )
    return PlaneWaves(
        wavenumber=k,
        amplitude2=s,
        frequency=frequency,
        growth_slope=c,
        phase_diffusion=diffusion,
        stable=(np.nan_to_num(c.real, nan=np.inf) < 0) & (np.nan_to_num(diffusion) > 0),
    )


def bloch_matrix(
    perturbation: ArrayLike,
    wavenumber: ArrayLike,
    sigma: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike = 0.0,
    eps: ArrayLike = 1.0,
    d: ArrayLike = 1.0,
    *,
    branch: int = 0,
) -> np.ndarray:
    """The 2×2 linearisation about a plane wave for perturbation wavenumber Q (module doc).

    Args:
        perturbation: Q (real), broadcast against the other arguments.
        wavenumber: K of the plane wave.
        sigma: σ.
        beta: β.
        gamma: γ.
        eps: ε > 0.
        d: diffusion constant d.
        branch: index into :data:`PLANE_WAVE_BRANCHES` (0 node, 1 saddle).

    Returns:
        Complex array of shape (..., 2, 2), NaN where the plane wave does not exist.

    Raises:
        ValueError: bad arguments, or ``branch`` not 0 or 1.
    """
    if branch not in (0, 1):
        msg = f"branch = {branch!r} must be 0 (node) or 1 (saddle)"
        raise ValueError(msg)
    q = real_array("perturbation", perturbation)
    waves = plane_waves(wavenumber, sigma, beta, gamma, eps, d)
    q, k, c, d_ = np.broadcast_arrays(
        q, waves.wavenumber, waves.growth_slope[..., branch], complex_array("d", d)
    )
    top = np.stack([-d_ * (q**2 + 2.0 * k * q) + c, c], axis=-1)
    bottom = np.stack([np.conj(c), -np.conj(d_) * (q**2 - 2.0 * k * q) + np.conj(c)], axis=-1)
    return np.stack([top, bottom], axis=-2)


def bloch_eigenvalues(
    perturbation: ArrayLike,
    wavenumber: ArrayLike,
    sigma: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike = 0.0,
    eps: ArrayLike = 1.0,
    d: ArrayLike = 1.0,
    *,
    branch: int = 0,
) -> np.ndarray:
    """Eigenvalues λ(Q) of :func:`bloch_matrix`, sorted by decreasing real part.

    Args:
        perturbation: Q.
        wavenumber: K.
        sigma: σ.
        beta: β.
        gamma: γ.
        eps: ε > 0.
        d: diffusion constant d.
        branch: 0 node, 1 saddle.

    Returns:
        Complex array of shape (..., 2); NaN where the plane wave does not exist.
    """
    matrix = bloch_matrix(perturbation, wavenumber, sigma, beta, gamma, eps, d, branch=branch)
    absent = np.isnan(matrix).any(axis=(-2, -1))
    values = np.linalg.eigvals(np.where(absent[..., None, None], 0.0, matrix))
    values = np.take_along_axis(values, np.argsort(-values.real, axis=-1), axis=-1)
    return np.where(absent[..., None], np.nan, values)


@dataclass(frozen=True)
class PlaneWaveBand:
    """Bands in K² of the plane waves on the branch through the stable uniform state.

    Attributes:
        existence_k2: plane waves of this branch exist for 0 ≤ K² < existence_k2.
        eckhaus_k2: they are Eckhaus stable for 0 ≤ K² < eckhaus_k2 (empty if ≤ 0).
    """

    existence_k2: np.ndarray
    eckhaus_k2: np.ndarray


def eckhaus_band(
    sigma: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike = 0.0,
    eps: ArrayLike = 1.0,
    d: ArrayLike = 1.0,
) -> PlaneWaveBand:
    """Closed-form existence and Eckhaus bands (module doc), NaN without a stable uniform state.

    Real coefficients: cubic–quintic, K_E² = g(s_E)/d with s_E the root of
    h(s) = 2σ + 3βs + 4εγs² with h'(s_E) < 0 (K_E² = σ/(3d) for γ = 0), and existence up to
    the maximum of g on the node side. Complex coefficients: cubic only (γ = 0),
    K_E² = Re σ (1 + bc)/(d_r (3 + bc + 2c²)), existence K² < Re σ/d_r.

    Args:
        sigma: σ.
        beta: β.
        gamma: γ (must be 0 when any coefficient is complex).
        eps: ε > 0.
        d: diffusion constant d (real part > 0).

    Returns:
        A :class:`PlaneWaveBand`.

    Raises:
        ValueError: bad arguments, Re d ≤ 0, or complex coefficients with γ ≠ 0 (no closed
            form: use :func:`plane_waves` per K).
    """
    sigma_, beta_, gamma_, d_ = (
        complex_array(n, v)
        for n, v in (("sigma", sigma), ("beta", beta), ("gamma", gamma), ("d", d))
    )
    eps_ = positive_array("eps", eps)
    if np.any(d_.real <= 0):
        msg = f"d = {d!r} must have a positive real part for a plane-wave band"
        raise ValueError(msg)
    complex_ = any(np.any(x.imag != 0) for x in (sigma_, beta_, gamma_, d_))
    if complex_ and np.any(gamma_ != 0):
        msg = f"gamma = {gamma!r}: no closed-form band for complex cubic-quintic coefficients"
        raise ValueError(msg)
    sigma_, beta_, quintic, d_ = np.broadcast_arrays(sigma_, beta_, eps_ * gamma_, d_)
    sr, br, gr, dr = sigma_.real, beta_.real, quintic.real, d_.real
    node, _, root = quadratic_roots(sr, br, gr)
    uniform = np.isfinite(node) & (root > 0)
    if complex_:
        b = d_.imag / dr
        with np.errstate(divide="ignore", invalid="ignore"):
            c = beta_.imag / br
        existence = sr / dr
        eckhaus = sr * (1.0 + b * c) / (dr * (3.0 + b * c + 2.0 * c**2))
    else:
        disc_h = 9.0 * br**2 - 32.0 * gr * sr
        root_h = np.sqrt(np.where(disc_h >= 0, disc_h, np.nan))
        with np.errstate(divide="ignore", invalid="ignore"):
            s_e = np.where(
                br <= 0, 4.0 * sr / (root_h - 3.0 * br), -(3.0 * br + root_h) / (8 * gr)
            )
            s_peak = np.where((gr < 0) & (br > 0), -br / (2.0 * gr), 0.0)
        existence = (sr + br * s_peak + gr * s_peak**2) / dr
        eckhaus = (sr + br * s_e + gr * s_e**2) / dr
    return PlaneWaveBand(
        existence_k2=np.where(uniform, existence, np.nan),
        eckhaus_k2=np.where(uniform, eckhaus, np.nan),
    )
