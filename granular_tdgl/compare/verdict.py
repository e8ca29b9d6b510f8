"""What the hydrodynamics says at the point a command runs for, in one line beside the paper's.

The paper's TDGL coefficients (Table tab:TDGL_constants) and the ones the hydrodynamics implies
(its numerical reduction to fifth order, :func:`hydro.tdgl_coefficients`, tens of ms) disagree:
β̄ is ~10⁴ times the hydrodynamic β and does not change sign where β does (docs/hydro.md). Every
summary of the granular model states the hydrodynamic verdict beside the paper's with
:func:`point_line` (one parameter point) or :func:`sweep_line` (a sweep over one parameter).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from coefficients import Closure, GranularShear
from hydro import tdgl_coefficients
from tdgl.analysis.steady import steady_states

SAMPLES = 9
"""Points of a sweep at which the reduction is evaluated for :func:`sweep_line`."""
DIAGRAM = "steady bands: granular-tdgl bifurcation --model hydro"


def _saturation(sigma: float, beta: float, quintic: float) -> str:
    """Where the reduced cubic–quintic Landau equation saturates, in words."""
    states = steady_states(sigma, beta, quintic, 1.0)
    node = float(np.asarray(states.amplitude2)[1])
    if math.isfinite(node) and node > 0 and bool(np.asarray(states.stable)[1]):
        return f"its Landau equation saturates at |Ā| = {math.sqrt(node):.3g}"
    return "its Landau equation has no stable finite amplitude"


def point_line(flow: GranularShear, q: float | None = None) -> str:
    """One line: the hydrodynamic σ, β, εγ at this point (and q), sub- or supercritical, and
    how many times β the paper's β̄ is."""
    q = float(flow.q_c) if q is None else float(q)
    reduced = tdgl_coefficients(flow, q=q)
    paper = flow.amplitude("analytic", q)
    quintic = reduced.eps * reduced.gamma
    kind = "subcritical" if reduced.beta > 0 else "supercritical"
    ratio = float(paper.beta) / reduced.beta
    return (
        f"hydrodynamics (its reduction at q = {q:.4g}): σ = {reduced.sigma_c:.4g}, "
        f"β = {reduced.beta:.3e} ({kind}), εγ = {quintic:.3e}, d = {reduced.d:.4g}; "
        f"{_saturation(reduced.sigma_c, reduced.beta, quintic)}; the paper's β̄ = "
        f"{float(paper.beta):.3e} is {ratio:.3g} × β; {DIAGRAM}"
    )


def sweep_line(
    parameter: str, values: np.ndarray, fixed: dict[str, float], closure: Closure | None = None
) -> str:
    """One line for a granular sweep: β̄/β over the sweep and where β changes sign.

    Args:
        parameter: "nu0", "e" or "eps".
        values: the swept values where the layering mode is unstable (q_c exists).
        fixed: the other two parameters.
        closure: the closure of the sweep (default the paper's).
    """
    closure = Closure() if closure is None else closure
    symbol = {"nu0": "ν0", "e": "e", "eps": "ε"}[parameter]
    if values.size == 0:
        return f"hydrodynamics: the layering mode is stable along the whole sweep; {DIAGRAM}"

    def beta(value: float) -> tuple[float, float]:
        point = {**fixed, parameter: value}
        flow = GranularShear(**point, g=closure.g, transport=closure.transport)
        return tdgl_coefficients(flow).beta, float(flow.amplitude("analytic").beta)

    sample = np.unique(values[np.linspace(0, values.size - 1, SAMPLES).round().astype(int)])
    pairs = np.array([beta(v) for v in sample])
    ratio = np.abs(pairs[:, 1] / pairs[:, 0])
    text = (
        f"hydrodynamics (its reduction at {sample.size} points where the layering mode is "
        f"unstable): |β̄/β| from {ratio.min():.3g} to {ratio.max():.3g}"
    )
    changes = np.flatnonzero(np.sign(pairs[:-1, 0]) != np.sign(pairs[1:, 0]))
    if changes.size:
        at = [brentq(lambda v: beta(v)[0], sample[i], sample[i + 1], xtol=1e-5) for i in changes]
        text += ", β changes sign at " + ", ".join(f"{symbol} = {a:.4g}" for a in at)
        text += " (supercritical where β < 0"
        text += ", while β̄ > 0 says subcritical throughout)" if np.all(pairs[:, 1] > 0) else ")"
    else:
        kind = "subcritical" if pairs[0, 0] > 0 else "supercritical"
        text += f", β keeps its sign ({kind})"
    return f"{text}; {DIAGRAM}"
