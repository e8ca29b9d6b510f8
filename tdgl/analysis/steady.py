"""Homogeneous (ζ-independent) steady states of the TDGL equation, their stability, their class.

Scope: the closed-form states A = const and the class of an equation that follows from them.
Non-uniform periodic steady solutions, found numerically and followed in σ, are
:mod:`tdgl.analysis.continuation`; plane waves are :mod:`tdgl.analysis.planewaves`.

The layering TDGL equation (eq:red_TDGL3_layer; first line of eq:GL5_red) is

    ∂τA = σA + d∂ζ²A + βA|A|² + εγA|A|⁴ .

With s = |A|² and the growth function g(s) = σ + βs + εγs², a homogeneous solution obeys
∂τA = A g(|A|²), hence ds/dτ = 2 s g(s) exactly, while the phase of A is constant. The
homogeneous steady states are A = 0 and the circles |A|² = s with g(s) = 0, s > 0.

Linearising about A = √s (the phase chosen real, by the gauge symmetry A → A e^{iφ}) with a
Fourier perturbation ∝ e^{ikζ}, the real and imaginary parts decouple (real coefficients):

    λ_amp(k) = g(s) + 2 s g'(s) − d k²,      λ_phase(k) = g(s) − d k²

(:func:`homogeneous_eigenvalues`). At A = 0 both equal σ − dk². On a branch g(s) = 0, so
λ_amp = 2 s g'(s) − dk² and λ_phase = −dk²: the phase mode is neutral at k = 0 (symmetry).
The supremum over k ≥ 0 of either is its k = 0 value when d ≥ 0 and +∞ when d < 0, so for
d ≥ 0 stability to homogeneous perturbations implies stability to every Fourier mode; the
code evaluates that supremum rather than assuming it.

The nontrivial branches are the roots of g, labelled by the sign of g' there, which fixes
their stability whatever the signs of the coefficients (Δ = β² − 4εγσ):

- ``"node"``: g'(s) = −√Δ, stable when it exists and Δ > 0;
- ``"saddle"``: g'(s) = +√Δ, always unstable (marginal at the fold Δ = 0).

For γ = 0 the single cubic branch s = −σ/β is the node if β < 0 and the saddle if β > 0.
Node and saddle merge in a saddle-node (fold) on the curve β² = 4εγσ, at
s_fold = −β/(2εγ), where s_fold > 0; in a continuation in σ the fold sits at σ = β²/(4εγ).
The product εγ is called ``quintic``, as in the core equations (``LayeringTDGL.quintic``).
The granular coefficients σ_c, d̄, β̄, γ̄ of Table tab:TDGL_constants are real; complex
coefficients are accepted only with zero imaginary part here (see
:mod:`tdgl.analysis.planewaves` for the complex Ginzburg–Landau case).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foundation.checks import ArrayLike, positive_array, real_array

BRANCHES = ("trivial", "node", "saddle")
CLASSES = ("trivial-stable", "supercritical", "subcritical-saturated", "subcritical-unbounded")


def quadratic_roots(
    sigma: np.ndarray, beta: np.ndarray, quintic: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positive roots of g(s) = σ + βs + εγs², labelled by the slope g' = ∓√Δ there.

    Uses the cancellation-free forms s = 2σ/(∓√Δ − β) or s = −(β ± √Δ)/(2εγ), whichever has
    no cancellation, so the cubic limit γ → 0 is continuous.

    Args:
        sigma: σ (float array).
        beta: β (float array).
        quintic: the product εγ (float array).

    Returns:
        ``(node, saddle, sqrt_disc)``: the root with g' = −√Δ, the root with g' = +√Δ (NaN
        where absent or not strictly positive), and √Δ (NaN where Δ < 0).
    """
    disc = beta**2 - 4.0 * quintic * sigma
    root = np.sqrt(np.where(disc >= 0, disc, np.nan))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        node = np.where(beta <= 0, 2.0 * sigma / (root - beta), -(beta + root) / (2.0 * quintic))
        saddle = np.where(beta >= 0, -2.0 * sigma / (beta + root), (root - beta) / (2.0 * quintic))
    node = np.where(np.isfinite(node) & (node > 0), node, np.nan)
    saddle = np.where(np.isfinite(saddle) & (saddle > 0), saddle, np.nan)
    return node, saddle, root


def _first_nonzero_sign(*coefficients: np.ndarray) -> np.ndarray:
    """Sign of the first nonzero coefficient, elementwise (0 where all vanish)."""
    shape = np.broadcast_shapes(*(np.shape(c) for c in coefficients))
    sign = np.zeros(shape)
    for c in reversed(coefficients):
        sign = np.where(c != 0, np.sign(c), sign)
    return sign


@dataclass(frozen=True)
class SteadyStates:
    """Homogeneous steady states of eq:red_TDGL3_layer / eq:GL5_red, one slot per branch.

    The last axis of the branch arrays has length 3, in the order of :data:`BRANCHES`:
    ``0`` trivial (A = 0), ``1`` node (g' < 0), ``2`` saddle (g' > 0). Leading axes are the
    broadcast shape of the arguments.

    Attributes:
        amplitude2: |A|² of each branch, shape (..., 3); NaN where the branch does not exist.
        amplitude_eigenvalue: λ_amp(k = 0): σ for the trivial state and 2 s g'(s) = ∓2s√Δ on
            the node and saddle; NaN where absent.
        stable: linearly stable to homogeneous perturbations (λ_amp(0) < 0; the phase mode
            is neutral by symmetry), False where absent.
        stable_fourier: linearly stable to every Fourier mode e^{ikζ}: sup_k λ_amp(k) < 0 and
            sup_k λ_phase(k) ≤ 0 (equals ``stable`` for d ≥ 0; never for d < 0).
        fold_sigma: σ = β²/(4εγ) of the saddle-node where s_fold > 0, else NaN; shape (...).
        fold_amplitude2: s_fold = −β/(2εγ) there, else NaN; shape (...).
    """

    amplitude2: np.ndarray
    amplitude_eigenvalue: np.ndarray
    stable: np.ndarray
    stable_fourier: np.ndarray
    fold_sigma: np.ndarray
    fold_amplitude2: np.ndarray


def steady_states(
    sigma: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike = 0.0,
    eps: ArrayLike = 1.0,
    *,
    d: ArrayLike = 1.0,
) -> SteadyStates:
    """All homogeneous steady states |A|² ≥ 0 with their stability and the fold point.

    Args:
        sigma: linear growth rate σ (σ_c of eq:red_TDGL3_layer).
        beta: cubic coefficient β (β̄).
        gamma: quintic coefficient γ (γ̄ of eq:GL5_red); the quintic term is ε γ A|A|⁴.
        eps: ε > 0 multiplying the quintic term.
        d: diffusion constant d (d̄), used for the Fourier stability only.

    Returns:
        The branches, broadcast over the arguments (see :class:`SteadyStates`).

    Raises:
        ValueError: an argument is not finite or not real, or eps ≤ 0.
    """
    sigma_, beta_, gamma_ = (
        real_array(n, v) for n, v in (("sigma", sigma), ("beta", beta), ("gamma", gamma))
    )
    eps_, d_ = positive_array("eps", eps), real_array("d", d)
    sigma_, beta_, quintic, d_ = np.broadcast_arrays(sigma_, beta_, eps_ * gamma_, d_)
    node, saddle, root = quadratic_roots(sigma_, beta_, quintic)
    amplitude2 = np.stack([np.zeros_like(sigma_), node, saddle], axis=-1)
    with np.errstate(over="ignore"):
        eigenvalue = np.stack([sigma_, -2.0 * node * root, 2.0 * saddle * root], axis=-1)
    stable = np.nan_to_num(eigenvalue, nan=np.inf) < 0
    phase0 = np.where(np.isnan(amplitude2), np.nan, 0.0)
    phase0[..., 0] = sigma_
    d_last = d_[..., None]
    sup_amp = np.where(d_last >= 0, eigenvalue, np.inf)
    sup_phase = np.where(d_last >= 0, phase0, np.inf)
    stable_fourier = (np.nan_to_num(sup_amp, nan=np.inf) < 0) & (
        np.nan_to_num(sup_phase, nan=np.inf) <= 0
    )
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s_fold = -beta_ / (2.0 * quintic)
        fold_sigma = beta_**2 / (4.0 * quintic)
    has_fold = np.isfinite(s_fold) & (s_fold > 0)
    return SteadyStates(
        amplitude2=amplitude2,
        amplitude_eigenvalue=eigenvalue,
        stable=stable,
        stable_fourier=stable_fourier,
        fold_sigma=np.where(has_fold, fold_sigma, np.nan),
        fold_amplitude2=np.where(has_fold, s_fold, np.nan),
    )


def homogeneous_eigenvalues(
    amplitude2: ArrayLike,
    k: ArrayLike,
    sigma: ArrayLike,
    beta: ArrayLike,
    gamma: ArrayLike = 0.0,
    eps: ArrayLike = 1.0,
    *,
    d: ArrayLike = 1.0,
) -> np.ndarray:
    """Eigenvalues of the linearisation about the homogeneous state |A|² = s, mode e^{ikζ}.

    λ_amp = g(s) + 2 s g'(s) − d k² (perturbation along A) and λ_phase = g(s) − d k²
    (perturbation along iA), with g(s) = σ + βs + εγs². Meaningful where s is steady
    (s = 0 or g(s) = 0).

    Args:
        amplitude2: s = |A|² of the state (e.g. ``steady_states(...).amplitude2[..., j]``).
        k: perturbation wavenumber along ζ.
        sigma: σ.
        beta: β.
        gamma: γ.
        eps: ε > 0.
        d: diffusion constant d.

    Returns:
        Array of shape (..., 2): ``[..., 0]`` = λ_amp, ``[..., 1]`` = λ_phase.

    Raises:
        ValueError: an argument is not finite or not real, or eps ≤ 0.
    """
    s = real_array("amplitude2", amplitude2)
    k_, sigma_, beta_, gamma_, d_ = (
        real_array(n, v)
        for n, v in (("k", k), ("sigma", sigma), ("beta", beta), ("gamma", gamma), ("d", d))
    )
    quintic = positive_array("eps", eps) * gamma_
    g = sigma_ + beta_ * s + quintic * s**2
    slope = beta_ + 2.0 * quintic * s
    diffusion = d_ * k_**2
    return np.stack(np.broadcast_arrays(g + 2.0 * s * slope - diffusion, g - diffusion), axis=-1)


def classify(
    sigma: ArrayLike, beta: ArrayLike, gamma: ArrayLike = 0.0, eps: ArrayLike = 1.0
) -> np.ndarray | str:
    """Classify the homogeneous dynamics ds/dτ = 2 s g(s) at each parameter point.

    The rule, in order (Δ = β² − 4εγσ; "node" as in :class:`SteadyStates`):

    1. A stable finite branch exists (a node with Δ > 0):
       ``"supercritical"`` if the first nonzero of (β, γ) is negative — the branch grows
       continuously from A = 0 at σ = 0 (β < 0; or β = 0, γ < 0, a quintic-saturated
       pitchfork). ``"subcritical-saturated"`` if β > 0 (then γ < 0): the branch is reached
       through the fold at σ = β²/(4εγ) < 0. This label covers the hysteresis interval
       β²/(4εγ) < σ < 0, where A = 0 is stable too (bistable, see :func:`bistability`), and
       σ = 0 itself.
    2. No stable finite branch: ``"trivial-stable"`` if A = 0 attracts small perturbations,
       i.e. the first nonzero of (σ, β, γ) is negative (so σ = 0 counts as stable when β < 0,
       or β = 0 and γ < 0), and also in the degenerate case σ = β = γ = 0 (g ≡ 0: nothing
       grows). Otherwise ``"subcritical-unbounded"``: no finite attractor, and the amplitude
       grows without bound from any small perturbation (this includes σ > 0, β < 0, γ > 0
       beyond the fold σ > β²/(4εγ), where the supercritical branch has been annihilated by
       the saddle; and β = γ = 0 < σ, pure exponential growth).

    "trivial-stable" says that A = 0 attracts small perturbations, not that it attracts all:
    with σ < 0 and β > 0, γ ≥ 0 (or β < 0 < γ) large amplitudes above the saddle still blow
    up; :func:`bistability` reports the basin and this escape. At a fold exactly (Δ = 0) the
    marginal branch does not count as stable.

    Args:
        sigma: σ.
        beta: β.
        gamma: γ.
        eps: ε > 0.

    Returns:
        One of :data:`CLASSES` per point: a str for scalar input, else an array of str.

    Raises:
        ValueError: an argument is not finite or not real, or eps ≤ 0.
    """
    states = steady_states(sigma, beta, gamma, eps)
    sigma_, beta_, gamma_ = np.broadcast_arrays(
        real_array("sigma", sigma), real_array("beta", beta), real_array("gamma", gamma)
    )
    has_stable = states.stable[..., 1]
    small_s = _first_nonzero_sign(sigma_, beta_, gamma_)
    labels = np.where(
        has_stable,
        np.where(_first_nonzero_sign(beta_, gamma_) < 0, CLASSES[1], CLASSES[2]),
        np.where(small_s <= 0, CLASSES[0], CLASSES[3]),
    )
    return str(labels) if labels.ndim == 0 else labels


@dataclass(frozen=True)
class Bistability:
    """Basins of the homogeneous dynamics ds/dτ = 2 s g(s), elementwise.

    Attributes:
        bistable: A = 0 attracts small perturbations and a stable finite branch exists (the
            hysteresis interval β²/(4εγ) < σ < 0 for β > 0 > γ).
        basin_amplitude2: |A|² below which homogeneous states decay to A = 0: the smallest
            positive root of g (the saddle) where A = 0 attracts, ∞ if it attracts every
            amplitude, 0 where A = 0 is unstable.
        unbounded: large homogeneous amplitudes grow without bound (finite-time blow-up
            unless β = γ = 0): the first nonzero of (γ, β, σ) is positive.
    """

    bistable: np.ndarray
    basin_amplitude2: np.ndarray
    unbounded: np.ndarray


def bistability(
    sigma: ArrayLike, beta: ArrayLike, gamma: ArrayLike = 0.0, eps: ArrayLike = 1.0
) -> Bistability:
    """Bistability, the basin of A = 0 and escape to infinity, for homogeneous states.

    Exact for homogeneous perturbations, whose dynamics is the 1D flow ds/dτ = 2 s g(s):
    the basins are intervals bounded by the roots of g.

    Args:
        sigma: σ.
        beta: β.
        gamma: γ.
        eps: ε > 0.

    Returns:
        A :class:`Bistability`, broadcast over the arguments.

    Raises:
        ValueError: an argument is not finite or not real, or eps ≤ 0.
    """
    states = steady_states(sigma, beta, gamma, eps)
    sigma_, beta_, gamma_ = np.broadcast_arrays(
        real_array("sigma", sigma), real_array("beta", beta), real_array("gamma", gamma)
    )
    attracts = _first_nonzero_sign(sigma_, beta_, gamma_) < 0
    saddle = states.amplitude2[..., 2]
    basin = np.where(attracts, np.where(np.isnan(saddle), np.inf, saddle), 0.0)
    return Bistability(
        bistable=attracts & states.stable[..., 1],
        basin_amplitude2=basin,
        unbounded=_first_nonzero_sign(gamma_, beta_, sigma_) > 0,
    )
