"""Which rows of ``granular-tdgl bifurcation --model hydro`` are not results.

Two checks, per row, written to the table (``unphysical``, ``spectral_tail``, ``resolved``),
drawn in the figure and named in the summary:

* **unphysical**: ν_min < 0 (a negative area fraction) or ν_max above :func:`nu_limit`, the
  densest packing of disks (hexagonal, ν = 0.9069) or the pole of g(ν) if that is lower;
  the paper's and the reduced TDGL reach them at large amplitudes (ν0 ± 2√ε|Ā||ν_q|).
* **under-resolved**: a hydrodynamic state whose Fourier spectrum has not decayed on the grid.
  Its :func:`spectral_tail` is, over the fields (ν, m, n, E) that vary, the largest ratio of
  the last eighth of the modes k = 1 … N/2 − 1 (the Nyquist coefficient is pinned) to the
  largest mode; above :data:`TAIL_MAX` the state, its stability and its events (folds, branch
  and Hopf points) depend on N and are not results. Measured at L = 10732.5, e = 0.99,
  ε = 0.01 along the m = 1 branch up to ν0 = 0.6: N = 32 has tails ≤ 4.3·10⁻⁴ and no Hopf
  point; N = 16 reaches 3·10⁻² and finds a Hopf point; N = 8 reaches 0.3, with three Hopf
  points and ν_max → 1.
"""

from __future__ import annotations

import numpy as np

from coefficients import Closure
from coefficients.radial import NU_HEXAGONAL

TAIL_MAX = 1e-3
"""The largest spectral tail of a resolved state (module docstring)."""
FLOOR = 1e-8
"""A field whose largest mode is below this fraction of the largest of all four is constant
to round-off (the transverse momentum n of a layered state): its tail is not looked at."""


def nu_limit(closure: Closure) -> float:
    """The largest physical area fraction under ``closure``: hexagonal packing, or g's pole
    if that is lower."""
    return min(NU_HEXAGONAL, closure.pole)


def unphysical(nu_min: float, nu_max: float, closure: Closure) -> bool:
    """Whether a state's area fraction leaves [0, :func:`nu_limit`]."""
    return bool(nu_min < 0.0 or nu_max > nu_limit(closure))


def spectral_tail(z: np.ndarray, points: int) -> float:
    """The spectral tail of a flat state (4N) of N = ``points`` (module docstring)."""
    fields = np.asarray(z, dtype=float).reshape(4, points)
    spectrum = np.abs(np.fft.rfft(fields - fields.mean(axis=1, keepdims=True), axis=1))
    modes = spectrum[:, 1 : points // 2]  # the Nyquist coefficient is pinned (hydro.steady)
    top = modes.max(axis=1)
    last = modes[:, -max(1, points // 8) :].max(axis=1)
    varies = top > FLOOR * top.max()  # a field constant to round-off (n, say) has no tail
    ratios = np.divide(last, top, out=np.zeros_like(last), where=varies)
    return float(ratios.max())


def words(closure: Closure) -> str:
    """The two checks in words, for the summary."""
    return (
        f"unphysical: ν_min < 0 or ν_max > {nu_limit(closure):.4g} (close packing of disks, "
        f"or the pole of g); under-resolved: spectral tail > {TAIL_MAX:g} (the last eighth of "
        "the Fourier modes against the largest; raise --points)"
    )
