"""The text summary of a bifurcation sweep, and the words a diagram with nothing to show needs.

:func:`summary` lists the classes of :mod:`tdgl.analysis.steady` met along the sweep with
their ranges, the onset σ_c = 0 and the folds; :func:`nothing_to_show_message` says why a
sweep has no finite steady amplitude (the figure of :mod:`tdgl.analysis.plot` shows it too).
"""

from __future__ import annotations

import math

import numpy as np

from .sweep import NO_CRITICAL_WAVENUMBER, PARAMETERS, SYMBOLS, GenericSweep, GranularSweep, Sweep

_DESCRIPTIONS = {
    "trivial-stable": "A = 0 is stable and no finite steady amplitude exists",
    "supercritical": "a stable finite branch grows continuously from A = 0",
    "subcritical-saturated": "a stable finite branch exists beyond a fold (hysteresis)",
    "subcritical-unbounded": "A = 0 is unstable and |A| grows without bound",
    NO_CRITICAL_WAVENUMBER: "the dispersion r2 q² + r4 q⁴ has no maximum (r4 ≥ 0)",
}


def coefficient_symbols(sweep: GranularSweep) -> tuple[str, str, str]:
    """The symbols of β, γ, d of a granular sweep's route: the paper's β̄, γ̄, d̄, or the
    hydrodynamics' β, γ, d (route "hydro-reduction")."""
    if getattr(sweep, "route", "analytic") == "hydro-reduction":
        return "β (hydrodynamic)", "γ (hydrodynamic)", "d (hydrodynamic)"
    return "β̄", "γ̄", "d̄"


def _fmt(value: float) -> str:
    return f"{value:.6g}"


def _range(values: np.ndarray) -> str:
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return "undefined"
    return f"[{_fmt(finite.min())}, {_fmt(finite.max())}]"


def fixed_parameters(sweep: Sweep) -> str:
    """The parameters held fixed along a sweep, as ``"e = 0.99, ε = 0.01"``.

    Args:
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep`.

    Returns:
        One line of text.
    """
    if isinstance(sweep, GenericSweep):
        return f"β = {_fmt(sweep.beta)}, γ = {_fmt(sweep.gamma)}, ε = {_fmt(sweep.eps)}"
    names = [p for p in PARAMETERS if p != sweep.parameter]
    fixed = ", ".join(f"{SYMBOLS[p]} = {_fmt(getattr(sweep, p)[0])}" for p in names)
    return f"{fixed} ({sweep.closure.label})"


def nothing_to_show_message(sweep: Sweep) -> str | None:
    """The words a diagram without any finite steady amplitude must show, or None.

    Args:
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep`.

    Returns:
        None if a nonzero steady |A|² exists somewhere in the sweep; otherwise a message
        naming the classes met and why nothing saturates.
    """
    if sweep.has_finite_amplitude:
        return None
    name = SYMBOLS[sweep.parameter]
    parts = []
    for label, a, b in sweep.class_intervals():
        where = f"{name} ∈ [{_fmt(a)}, {_fmt(b)}]"
        why = _DESCRIPTIONS[label]
        if label == "subcritical-unbounded" and isinstance(sweep, GranularSweep):
            m = (sweep.classes == label) & (sweep.x >= a) & (sweep.x <= b)
            b, g, _ = coefficient_symbols(sweep)
            why += f" ({b} ∈ {_range(sweep.beta[m])}, {g} ∈ {_range(sweep.gamma[m])})"
        parts.append(f"{where}: {label}: {why}")
    head = f"No finite steady amplitude anywhere in this sweep ({fixed_parameters(sweep)}):\n"
    return head + "\n".join(parts)


def summary(sweep: Sweep) -> str:
    """A short text summary: classes and their ranges, onset, folds, nothing-to-show.

    Args:
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep`.

    Returns:
        Several lines of plain text.
    """
    name = SYMBOLS[sweep.parameter]
    x = sweep.x
    lines = [
        f"sweep of {name} over [{_fmt(x.min())}, {_fmt(x.max())}] ({x.size} points) "
        f"at {fixed_parameters(sweep)}",
        "classes:",
    ]
    lines += [
        f"  {label:<24} {name} ∈ [{_fmt(a)}, {_fmt(b)}]" for label, a, b in sweep.class_intervals()
    ]
    if isinstance(sweep, GranularSweep):
        lines += _granular_lines(sweep)
    else:
        lines += _generic_lines(sweep)
    if sweep.folds:
        folds = ", ".join(
            f"{name} = {_fmt(f.x)} (|A|² = {_fmt(f.amplitude2)})" for f in sweep.folds
        )
        lines.append(f"folds in range: {folds}")
    else:
        lines.append("folds in range: none")
    message = nothing_to_show_message(sweep)
    if message is not None:
        lines.append(message)
    return "\n".join(lines)


def _granular_lines(sweep: GranularSweep) -> list[str]:
    name = SYMBOLS[sweep.parameter]
    onset = sweep.onset()
    where = ", ".join(f"{name} = {_fmt(v)}" for v in onset) if onset.size else "none in range"
    lines = [f"onset σ_c = 0 (r2 = 0): {where}"]
    b, g, d = coefficient_symbols(sweep)
    routes = {
        "analytic": "Table 2's closed forms",
        "numeric": "the paper's definitions, LAPACK",
        "hydro-reduction": "the hydrodynamics' own reduction (hydro.tdgl_coefficients)",
    }
    lines.append(f"coefficients: {routes.get(sweep.route, sweep.route)}")
    if np.any(sweep.unstable):
        lines.append(
            f"where unstable: σ_c ∈ {_range(sweep.sigma_c)}, q_c ∈ {_range(sweep.q_c)}, "
            f"{b} ∈ {_range(sweep.beta)}, {g} ∈ {_range(sweep.gamma)}, {d} ∈ {_range(sweep.d)}"
        )
    anti = sweep.unstable & (sweep.d < 0)
    if np.any(anti):
        lines.append(
            f"d̄ < 0 (anti-diffusion: every homogeneous state is unstable to modulations "
            f"along ζ, the TDGL is ill-posed) at {int(anti.sum())} points, "
            f"{name} ∈ {_range(sweep.x[anti])}"
        )
    return lines


def _generic_lines(sweep: GenericSweep) -> list[str]:
    lines = []
    if math.isfinite(sweep.fold_sigma):
        lines.append(
            f"fold σ = β²/(4εγ) = {_fmt(sweep.fold_sigma)} at |A|² = {_fmt(sweep.fold_amplitude2)}"
        )
    if sweep.hysteresis is not None:
        lo, hi = sweep.hysteresis
        lines.append(
            f"hysteresis (A = 0 and the upper branch both stable): σ ∈ ({_fmt(lo)}, {_fmt(hi)})"
        )
    return lines
