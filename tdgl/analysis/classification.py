"""The (e, ν0) plane classified at fixed ε, with the lines σ_c = 0, β̄ = 0 and γ̄ = 0.

Every grid point is one point of a bifurcation sweep (:func:`tdgl.analysis.sweep.evaluate`):
the layering TDGL equation's coefficients from :class:`coefficients.GranularShear` and its
class from :func:`tdgl.analysis.steady.classify`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from coefficients.closure import Closure
from foundation.checks import positive_array, real_array

from .roots import zero_lines
from .sweep import evaluate


@dataclass(frozen=True)
class ClassificationMap:
    """Classes on a grid of the (e, ν0) plane at fixed ε; 2-D arrays have shape (m, n).

    Attributes:
        e: restitution coefficients, shape (m,).
        nu0: area fractions, shape (n,).
        eps: the shear rate ε.
        classes: one of :data:`~tdgl.analysis.sweep.GRANULAR_CLASSES` per grid point.
        r2: r2 of the dispersion (σ_c = 0 where r2 = 0: the onset).
        sigma_c: σ_c, NaN where no q_c exists.
        beta: β̄ at q_c, NaN where no q_c exists.
        gamma: γ̄ at q_c, NaN where no q_c exists.
        onset_line: points (e, ν0) on σ_c = 0 (r2 = 0), shape (k, 2).
        beta_zero_line: points (e, ν0) on β̄ = 0 (inside the unstable region), shape (k, 2);
            empty if β̄ does not change sign on the grid.
        gamma_zero_line: points (e, ν0) on γ̄ = 0, likewise.
    """

    e: np.ndarray
    nu0: np.ndarray
    eps: float
    classes: np.ndarray
    r2: np.ndarray
    sigma_c: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    onset_line: np.ndarray
    beta_zero_line: np.ndarray
    gamma_zero_line: np.ndarray


def classification_map(
    e_values: Sequence[float] | np.ndarray,
    nu0_values: Sequence[float] | np.ndarray,
    eps: float = 0.01,
    *,
    g: str | Callable[..., object] = "henderson",
    kappa_form: str = "table",
) -> ClassificationMap:
    """Classify the (e, ν0) plane at fixed ε and locate the lines σ_c = 0, β̄ = 0, γ̄ = 0.

    The lines are found as sign changes between neighbouring grid points, along ν0 at each e
    and along e at each ν0, located by linear interpolation.

    Args:
        e_values: restitution coefficients, 1-D ascending, in (0, 1].
        nu0_values: area fractions, 1-D ascending, in [1e-12, 0.7).
        eps: shear rate ε > 0.
        g: radial distribution function.
        kappa_form: ``"table"`` or ``"appendix"``.

    Returns:
        A :class:`ClassificationMap`.

    Raises:
        ValueError: values out of range or not 1-D.
    """
    e_ = real_array("e", e_values)
    nu = real_array("nu0", nu0_values)
    if e_.ndim != 1 or nu.ndim != 1 or e_.size == 0 or nu.size == 0:
        msg = "e_values and nu0_values must be non-empty 1-D arrays"
        raise ValueError(msg)
    ee, nn = np.meshgrid(e_, nu, indexing="ij")
    eps_ = np.full(ee.size, float(positive_array("eps", eps)))
    sweep = evaluate("nu0", nn.ravel(), ee.ravel(), eps_, Closure(g, kappa_form=kappa_form))
    shape = ee.shape

    def grid(a: np.ndarray) -> np.ndarray:
        return a.reshape(shape)

    return ClassificationMap(
        e=e_,
        nu0=nu,
        eps=float(eps),
        classes=grid(sweep.classes),
        r2=grid(sweep.r2),
        sigma_c=grid(sweep.sigma_c),
        beta=grid(sweep.beta),
        gamma=grid(sweep.gamma),
        onset_line=zero_lines(e_, nu, grid(sweep.r2)),
        beta_zero_line=zero_lines(e_, nu, grid(sweep.beta)),
        gamma_zero_line=zero_lines(e_, nu, grid(sweep.gamma)),
    )
