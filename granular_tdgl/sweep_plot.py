"""``sweep.png``: a result against the first axis, the other axes as families, seeds as spread.

The conventions are those of :mod:`tdgl.analysis.figures`. Axes and legend entries are named by
what they mean (:data:`KEYS`, :data:`RESULTS`), not by their dotted keys; the title names the
base scene's parameter point with every swept key shown as its range, never as the base value.
Families follow the order of the sweep file, the first being the reference of the differences.
Runs that reached ``time.end`` are drawn as open markers, and for a τ result the cap
``time.end`` itself is drawn. Where the families' curves would lie on top of each other (their
differences below :data:`OVERLAP` of the plotted range), a second panel draws each family's
difference from the first, so that what distinguishes them is visible.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tdgl.analysis import figures

from .sweep_schema import Sweep

KEYS = {
    "model.nu0": ("ν0", "area fraction ν0"),
    "model.e": ("e", "restitution coefficient e"),
    "model.eps": ("ε", "shear rate ε"),
    "model.qx": ("q_x", "stream-wise wave number q_x of the non-layering mode (scaled)"),
    "model.sigma": ("σ", "linear growth rate σ (per unit τ)"),
    "model.d": ("d", "diffusion coefficient d (scaled)"),
    "model.beta": ("β", "cubic coefficient β"),
    "model.gamma": ("γ", "quintic coefficient γ (the term is εγA|A|⁴)"),
    "model.d1": ("d1", "ξ-diffusion coefficient d1 (scaled)"),
    "model.d2": ("d2", "mixed coefficient d2 (scaled)"),
    "model.q_c": ("q_c", "carrier wave number q_c (scaled)"),
    "model.nu_q": ("ν_q", "density component ν_q of the carrier"),
    "initial.amplitude": ("|Ā(0)|", "initial amplitude (rms of the noise; peak of wave, bump)"),
    "initial.seed": ("seed", "noise seed"),
    "initial.mode": ("mode", "plane-wave mode number m"),
    "initial.width": ("width", "bump width (domain.unit)"),
    "initial.background": ("background", "bump background amplitude"),
    "time.end": ("time.end", "time.end: the span's end (τ = ε²t)"),
    "time.interval": ("Δτ", "output interval Δτ"),
    "solver.tolerance": ("tolerance", "solver tolerance (embedded error estimate)"),
    "solver.amplitude_bound": ("amplitude bound", "solver.amplitude_bound (blow-up at max|Ā|)"),
    "stop.validity": ("validity stop f", "validity stop f (fraction of the base scale; 0: off)"),
    "stop.max_amplitude": ("stop at max|Ā|", "stop at max|Ā| (0: off)"),
    "output.points_per_wavelength": ("points/wavelength", "points per 2π/q_c in the plots"),
    "particles.count": ("N", "number of disks N"),
    "particles.strain": ("strain", "total strain γ̇t of a run"),
    "particles.stiffness": ("k_n·d²/T_s", "contact stiffness k_n·d²/T_s"),
}
"""Scene keys: (short name for legends, axis label with meaning and units)."""

RESULTS = {
    "tau_end": "τ at the run's end (scaled time ε²t)",
    "max_amplitude": "max|Ā| at the run's end (scaled amplitude)",
    "mean_amplitude": "mean |Ā| at the run's end (scaled amplitude)",
    "breakdown_tau": "breakdown τ of the weakly nonlinear expansion (ε²t)",
    "breakdown_amplitude": "max|Ā| at the breakdown (scaled amplitude)",
    "blowup_time": "blow-up time τ (scaled time ε²t)",
    "dominant_wavenumber": "dominant wave number |k| along ζ (1/ζ)",
    "xi_coherence": "ξ-coherence mean|⟨Ā⟩_ξ| / mean⟨|Ā|⟩_ξ (1: uniform along ξ)",
    "steps": "accepted solver steps",
    "wall_time": "wall time of a point (s)",
    "temperature": "granular temperature T/(m γ̇² d²)",
    "temperature_err": "standard error of T/(m γ̇² d²)",
    "pressure": "pressure p/(m γ̇²) (d = 1)",
    "pressure_err": "standard error of p/(m γ̇²)",
    "shear_stress": "shear stress −P_xy/(m γ̇²) (d = 1)",
    "shear_stress_err": "standard error of −P_xy/(m γ̇²)",
    "g_contact": "pair correlation at contact g(d⁺)",
    "g_contact_err": "standard error of g(d⁺)",
    "start_strain": "strain γ̇t where the stationary part begins",
}
"""Result columns: axis label with meaning and units."""

TAU_RESULTS = ("tau_end", "breakdown_tau", "blowup_time")
"""Results in units of τ, bounded by ``time.end``."""

OVERLAP = 0.02
"""Families closer than this fraction of the plotted range get a panel of their differences."""

_STYLES = (("o", "-"), ("s", "--"), ("^", ":"), ("D", "-."))


def _short(key: str) -> str:
    return KEYS.get(key, (key, key))[0]


def _swept(values: list[Any]) -> str:
    """An axis's values in a title: ``"0.34–0.6 (swept)"`` or ``"{0.1, 0} (swept)"``."""
    numbers = [v for v in values if isinstance(v, int | float) and not isinstance(v, bool)]
    if len(numbers) == len(values) and len(values) > 3:
        return f"{min(numbers):g}–{max(numbers):g} (swept)"
    return "{" + ", ".join(f"{v:g}" if v in numbers else str(v) for v in values) + "} (swept)"


OFF_AT_ZERO = ("stop.validity", "stop.max_amplitude")
"""Keys whose value 0 switches their stop off."""


def _setting(key: str, value: Any) -> str:
    """``"validity stop f = 0.1"``; ``"... = 0 (off)"`` for a stop switched off."""
    text = f"{value:g}" if isinstance(value, int | float) else str(value)
    return f"{_short(key)} = {text}" + (" (off)" if key in OFF_AT_ZERO and value == 0 else "")


def plot_table(table: Any, sweep: Sweep, path: Path) -> Path | None:
    """Draw ``sweep.plot`` against the first non-seed axis; return the file (None if the
    table has no such numeric column or no finite value to draw)."""
    y = sweep.plot
    axes = [k for k in sweep.axes if k != sweep.seed_key] or list(sweep.axes)
    x, families = axes[0], axes[1:]
    numeric = pd.api.types.is_numeric_dtype
    if y not in table or not numeric(table[y]) or not numeric(table[x]):
        return None
    data = table[np.isfinite(table[y].to_numpy(dtype=float))]
    if data.empty:
        return None
    groups = list(data.groupby(families, sort=False)) if families else [((), data)]
    curves = []
    for label, group in groups:
        stats = group.groupby(x)[y].agg(["mean", "min", "max"]).sort_index()
        capped = (
            group[group["status"] == sweep.kind.capped][x].unique() if "status" in group else []
        )
        name = ", ".join(
            _setting(k, v) for k, v in zip(families, np.atleast_1d(label), strict=True)
        )
        curves.append((name or RESULTS.get(y, y), stats, capped))
    deviations = len(curves) > 1 and _overlap(curves)
    fig = figures.new_figure(8.0, 7.0 if deviations else 4.8)
    panels = fig.subplots(2 if deviations else 1, 1, sharex=True, squeeze=False)[:, 0]
    ax = panels[0]
    spread = sweep.seed_key in sweep.axes and len(sweep.axes[sweep.seed_key]) > 1
    for k, (name, stats, capped) in enumerate(curves):
        marker, line = _STYLES[k % len(_STYLES)]
        (drawn,) = ax.plot(stats.index, stats["mean"], marker + line, ms=4, label=name)
        if spread:
            ax.fill_between(
                stats.index, stats["min"], stats["max"], color=drawn.get_color(), alpha=0.2
            )
        at_end = stats.loc[stats.index.isin(capped)]
        if len(at_end):
            colour = drawn.get_color()
            ax.plot(at_end.index, at_end["mean"], marker, ms=9, mfc="none", color=colour)
    if any(len(c) for _, _, c in curves):
        ax.plot([], [], "o", ms=9, mfc="none", color="0.3", label="reached time.end (capped)")
    if y in TAU_RESULTS and "time.end" not in sweep.axes:
        end = sweep.base.time.end
        figures.mark_level(ax, end, f"time.end = {end:g}: the runs' span", float(data[y].max()))
    values = data[y].to_numpy(dtype=float)
    if np.all(values > 0) and values.max() > 10 * values.min():
        ax.set_yscale("log")
    what = RESULTS.get(y, y)
    ax.set_ylabel(what + ("\n(mean; band: min–max over the seeds)" if spread else ""))
    if deviations:
        _deviation_panel(panels[1], curves, y)
    panels[-1].set_xlabel(KEYS.get(x, (x, x))[1])
    if len(ax.get_legend_handles_labels()[0]) > 1 or families:
        ax.legend(fontsize=7, loc="best")
    swept = {k: _swept(v) for k, v in sweep.axes.items()}
    others = [f"{_short(k)} = {v}" for k, v in swept.items() if not k.startswith("model.")]
    point = sweep.kind.title(sweep.base, swept)
    figures.title(
        fig,
        f"sweep {sweep.name!r}, {len(table)} runs: {what} against {_short(x)}",
        point + (f"; {', '.join(others)}" if others else ""),
    )
    return figures.save(fig, path)


def _overlap(curves: list[tuple[str, pd.DataFrame, Any]]) -> bool:
    """Whether every family lies within :data:`OVERLAP` of the plotted range of the first."""
    means = [stats["mean"] for _, stats, _ in curves]
    everything = pd.concat(means)
    scale = float(everything.max() - everything.min()) or float(abs(everything).max()) or 1.0
    reference = means[0]
    for m in means[1:]:
        common = m.index.intersection(reference.index)
        if len(common) and float(abs(m[common] - reference[common]).max()) > OVERLAP * scale:
            return False
    return True


def _deviation_panel(ax: Any, curves: list[tuple[str, pd.DataFrame, Any]], y: str) -> None:
    """Each family's mean minus the first family's, at the common points."""
    name, reference, _ = curves[0]
    reference = reference["mean"]
    for k, (label, stats, _) in enumerate(curves[1:], start=1):
        marker, line = _STYLES[k % len(_STYLES)]
        common = stats.index.intersection(reference.index)
        difference = stats["mean"][common] - reference[common]
        ax.plot(common, difference, marker + line, ms=4, color=f"C{k}", label=label)
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_ylabel(f"difference of the means\nfrom those at {name}\n(units of the panel above)")
    ax.legend(fontsize=7, loc="best")
