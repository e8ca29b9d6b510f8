r"""The layering instability in grains against the hydrodynamics' linear theory.

A column's density amplitudes n_m (:mod:`particles.column`) grow from the uniform state's
fluctuations. In the linear regime, an unstable mode's power in an ensemble over seeds follows

    ⟨|n_m|²⟩(γ) = A e^{2σ_m γ} + B,

the amplified initial fluctuation plus what the noise keeps feeding in (B < 0 for a growing
mode: the forced part −D/(2σ) of dP/dγ = 2σP + D). :func:`fit_growth` fits it over a strain
window in which every mode is still small (:func:`linear_window`), and gives each σ_m with the
jackknife error over the seeds. :func:`hydro_rates` gives the hydrodynamics' σ(k) per unit
strain under a closure: the largest real part of the eigenvalues of the DNS's own 4×4 block at
k (LAPACK, :func:`hydro.steady.growth_rate`), with the dissipation prefactor 1 − e² read
literally (the grains' e, not the paper's scaling 1 − e² = ε²). The paper's rates are per unit
τ = ε²t, and t is measured in 2d/U = ε/γ̇, so a rate per unit strain is σ_τ·ε (and does not
depend on ε: tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

from coefficients.closure import Closure
from hydro.steady import Setting, growth_rate

EPS = 1e-2
"""The ε of the hydrodynamic evaluation (a rate per unit strain does not depend on it)."""
START = 50.0
"""The strain after which the uniform state's temperature has relaxed (a few hundred
collisions per disk) and growth is fitted."""
LINEAR_LIMIT = 0.04
"""The largest rms |n_m| (over the seeds) of any mode inside the linear window: a density
contrast of about 8 %."""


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
    """[:data:`START`, the first strain at which a mode's rms |n_m| over the seeds exceeds
    :data:`LINEAR_LIMIT`] (``modes``: shape (seeds, samples, M))."""
    rms = np.sqrt(np.mean(np.abs(modes) ** 2, axis=0)).max(axis=1)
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


def _fit(strain: np.ndarray, power: np.ndarray) -> float:
    """σ of A e^{2σγ} + B fitted to ``power`` (least squares, relative to its scale)."""
    scale = float(power.mean())
    y = power / scale
    span = float(strain[-1] - strain[0])
    x = (strain - strain[0]) / span

    def model(x: np.ndarray, a: float, s: float, b: float) -> np.ndarray:
        return a * np.exp(2.0 * s * x) + b

    slope = np.polyfit(x, np.log(np.maximum(y, 1e-12)), 1)[0] / 2.0
    (_, s, _), _ = curve_fit(model, x, y, p0=(1.0, slope, 0.0), maxfev=20000)
    return float(s / span)


def fit_growth(
    strain: np.ndarray,
    modes: np.ndarray,
    height: float,
    window: tuple[float, float] | None = None,
) -> list[Growth]:
    """σ_m of each mode from an ensemble (module docstring).

    Args:
        strain: the sample strains (S,), common to the seeds.
        modes: n_m of each seed, shape (seeds ≥ 2, S, M).
        height: L_y in d.
        window: the strain interval to fit; default :func:`linear_window`.
    """
    modes = np.asarray(modes)
    if modes.ndim != 3 or modes.shape[0] < 2:
        msg = f"modes has shape {modes.shape}: (seeds ≥ 2, samples, modes) is needed"
        raise ValueError(msg)
    window = window or linear_window(strain, modes)
    inside = (strain >= window[0]) & (strain <= window[1])
    power = np.abs(modes[:, inside, :]) ** 2
    x = strain[inside]
    seeds = power.shape[0]
    out = []
    for m in range(power.shape[2]):
        sigma = _fit(x, power[:, :, m].mean(axis=0))
        leave_one = np.array(
            [_fit(x, np.delete(power[:, :, m], i, axis=0).mean(axis=0)) for i in range(seeds)]
        )
        error = float(np.sqrt((seeds - 1) / seeds * np.sum((leave_one - leave_one.mean()) ** 2)))
        out.append(Growth(m + 1, height / (m + 1), sigma, error, window))
    return out
