r"""The layering instability in grains against the hydrodynamics' linear theory.

A column's density amplitudes n_m (:mod:`particles.column`) are, in the linear regime, a
projection of a linear system driven by the grains' own noise. Its slowest eigenmode (the one
the hydrodynamics calls the layering mode) has rate σ_m; the correlation of a seed's amplitude
with itself a strain Δ later,

    ρ_m(Δ) = Σ n_m(γ + Δ) n_m*(γ) / Σ |n_m(γ)|²    (sums over the seeds and the samples),

(the origins γ the same for every lag) is then C e^{σ_m Δ} once Δ is long against the fast
modes' decay (sound and heat), whatever the sign of σ_m and whatever the noise: the noise after
γ is independent of n_m(γ) (the regression of fluctuations, as for the AR(1) process a sampled
Ornstein–Uhlenbeck process is).
:func:`fit_growth` fits ln|ρ_m(Δ)| = ln C + σ_m Δ over a range of lags — the slope, so that the
share C < 1 of the fast modes drops out — inside a window in which every mode is still small
(:func:`linear_window`), and gives σ_m with the jackknife error over the seeds. A stable mode
(σ_m < 0, where ⟨|n_m|²⟩ stays at its noise level) and a growing one are measured alike.
:func:`hydro_rates` gives the hydrodynamics' σ(k) per unit strain under a closure: the largest
real part of the eigenvalues of the DNS's own 4×4 block at k (LAPACK,
:func:`hydro.steady.growth_rate`), with the dissipation prefactor 1 − e² read literally (the
grains' e, not the paper's scaling 1 − e² = ε²). The paper's rates are per unit τ = ε²t, and
t is measured in 2d/U = ε/γ̇, so a rate per unit strain is σ_τ·ε (and does not depend on ε:
tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from coefficients.closure import Closure
from hydro.steady import Setting, growth_rate

EPS = 1e-2
"""The ε of the hydrodynamic evaluation (a rate per unit strain does not depend on it)."""
START = 50.0
"""The strain after which the uniform state's temperature has relaxed (a few hundred
collisions per disk) and growth is fitted."""
LAGS = (25.0, 150.0)
"""The lags Δ (in strain) over which ln|ρ(Δ)| is fitted: past the fast modes' decay (a few
strain units at e = 0.7, ν0 = 0.6), short against 1/|σ| (hundreds)."""
LINEAR_LIMIT = 0.08
"""The largest rms |n_m| (over the seeds) of any mode inside the linear window: a density
contrast 2|n_m| of 16 %, whose harmonics (∝ |n_m|²) stay below the noise N^{−1/2} of a column
of a few thousand disks."""
SMOOTHING = 10
"""Samples of the running mean that decides where the linear window ends."""


def hydro_rate(closure: Closure, e: float, nu0: float, wavelength: float) -> float:
    """σ per unit strain of the x-independent mode of wavelength ``wavelength`` (in d)."""
    setting = Setting(
        e=e,
        nu0=nu0,
        eps=EPS,
        box=float(wavelength),
        mode=1,
        points=16,
        g=closure.g_name,
        transport=closure.transport,
        dissipation="literal",
    )
    return growth_rate(setting) * EPS


def hydro_rates(
    closure: Closure, e: float, nu0: float, wavelengths: Sequence[float]
) -> np.ndarray:
    """:func:`hydro_rate` at each wavelength."""
    return np.array([hydro_rate(closure, e, nu0, w) for w in wavelengths])


def linear_window(strain: np.ndarray, modes: np.ndarray) -> tuple[float, float]:
    """[:data:`START`, the first strain at which a mode's rms |n_m| over the seeds, in a running
    mean over :data:`SMOOTHING` samples (one sample's noise is not growth), exceeds
    :data:`LINEAR_LIMIT`] (``modes``: shape (seeds, samples, M))."""
    power = np.mean(np.abs(modes) ** 2, axis=0)
    width = min(SMOOTHING, power.shape[0])
    kernel = np.ones(width) / width
    running = np.array([np.convolve(p, kernel, mode="same") for p in power.T]).T
    rms = np.sqrt(running).max(axis=1)
    beyond = np.flatnonzero((rms > LINEAR_LIMIT) & (strain > START))
    end = float(strain[beyond[0]]) if beyond.size else float(strain[-1])
    return START, end


@dataclass(frozen=True)
class Growth:
    """The measured growth of one mode.

    Attributes:
        mode: m; wavelength: L_y/m in d.
        sigma: the fitted σ_m per unit strain; error: its jackknife standard error.
        window: the strain interval fitted.
    """

    mode: int
    wavelength: float
    sigma: float
    error: float
    window: tuple[float, float]


def correlation(
    strain: np.ndarray, n: np.ndarray, lags: tuple[float, float] = LAGS
) -> tuple[np.ndarray, np.ndarray]:
    """The lags Δ in ``lags`` (whole samples) and |ρ(Δ)| of one mode (``n``: (seeds, S);
    module docstring)."""
    step = float(strain[1] - strain[0])
    first, last = (max(1, round(lag / step)) for lag in lags)
    if last >= n.shape[1] or last <= first:
        msg = (
            f"lags = {lags}: the window holds {n.shape[1]} samples of strain {step:g}; "
            "at least two lags below its length are needed"
        )
        raise ValueError(msg)
    shifts = np.arange(first, last + 1)
    base = n[:, : n.shape[1] - last]  # the same origins γ for every lag: C is one constant
    power = np.sum(np.abs(base) ** 2)
    rho = [np.abs(np.sum(n[:, j : j + base.shape[1]] * np.conj(base))) / power for j in shifts]
    return shifts * step, np.array(rho)


def _rate(strain: np.ndarray, n: np.ndarray, lags: tuple[float, float]) -> float:
    """The slope of ln|ρ(Δ)| over the lags in ``lags``."""
    delta, rho = correlation(strain, n, lags)
    return float(np.polyfit(delta, np.log(rho), 1)[0])


def fit_growth(
    strain: np.ndarray,
    modes: np.ndarray,
    height: float,
    window: tuple[float, float] | None = None,
    lags: tuple[float, float] = LAGS,
) -> list[Growth]:
    """σ_m of each mode from an ensemble (module docstring).

    Args:
        strain: the sample strains (S,), equally spaced, common to the seeds.
        modes: n_m of each seed, shape (seeds ≥ 2, S, M).
        height: L_y in d.
        window: the strain interval used; default :func:`linear_window`.
        lags: the range of lags Δ (in strain) whose ln|ρ(Δ)| is fitted.
    """
    modes = np.asarray(modes)
    if modes.ndim != 3 or modes.shape[0] < 2:
        msg = f"modes has shape {modes.shape}: (seeds ≥ 2, samples, modes) is needed"
        raise ValueError(msg)
    window = window or linear_window(strain, modes)
    inside = (strain >= window[0]) & (strain <= window[1])
    x, n = strain[inside], modes[:, inside, :]
    seeds = n.shape[0]
    out = []
    for m in range(n.shape[2]):
        sigma = _rate(x, n[:, :, m], lags)
        leave_one = np.array(
            [_rate(x, np.delete(n[:, :, m], i, axis=0), lags) for i in range(seeds)]
        )
        error = float(np.sqrt((seeds - 1) / seeds * np.sum((leave_one - leave_one.mean()) ** 2)))
        out.append(Growth(m + 1, height / (m + 1), sigma, error, window))
    return out
