"""The figure of ``granular-tdgl bifurcation --model hydro``
(:mod:`granular_tdgl.compare.diagram`).

Two panels against the continued parameter: the amplitude |Ā| of the box mode (TDGL units,
eq:A_bar) and the extrema ν_max, ν_min of the area fraction. Hydrodynamic branches in black
(one line style per branch), the paper's TDGL and the reduced TDGL in colour; stable solid,
unstable dashed; onsets (○), folds (×), branch points (◇) and Hopf points (△) marked; points
outside the closure's range (ν_max above the top of g's range, 0.7 for eq:radial) drawn with a
grey band underneath; that top and hexagonal close packing ν = 0.9069 as horizontal lines; the
closure named in the title. The box mode m = 1 is drawn thicker than m ≥ 2.
"""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.figure import Figure

from coefficients.radial import NU_HEXAGONAL
from hydro.steady import PARAMETERS
from tdgl.analysis import figures

from .diagram_request import FIXED, Diagram

MODELS = {
    "hydro": ("hydrodynamics", "black"),
    "tdgl-paper": ("paper's TDGL (Table 2)", "tab:red"),
    "tdgl-dns": ("reduced TDGL (hydro β, γ)", "tab:blue"),
}
MARKERS = {"onset": "o", "fold": "x", "branch_point": "D", "hopf": "^"}
UNITS = {
    "nu0": "ν0 (mean area fraction)",
    "e": "e (restitution coefficient)",
    "eps": "ε (dimensionless shear rate, unit U/(2d))",
    "box": "L (box length, particle diameters)",
}


def _runs(rows: list[dict], gap: float = math.inf, key: str = "") -> list[list[dict]]:
    """Consecutive rows of equal stability; each run after the first starts at the last row of
    the one before, so that the line is continuous (its style is that of its last row). Rows
    more than ``gap`` apart in ``key`` (a branch absent at the samples between) start a new,
    unconnected run."""
    runs: list[list[dict]] = []
    for row in rows:
        if runs and key and abs(row[key] - runs[-1][-1][key]) > gap:
            runs.append([row])
        elif runs and runs[-1][-1]["stable"] == row["stable"]:
            runs[-1].append(row)
        else:
            runs.append([*runs[-1][-1:], row] if runs else [row])
    return runs


def draw(diagram: Diagram) -> Figure:
    """The figure (two panels), not saved."""
    req = diagram.request
    p = req.parameter
    fig = figures.new_figure(11.0, 7.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    for model, (label, colour) in MODELS.items():
        rows = diagram.of(model)
        names = sorted({r["branch"] for r in rows}, key=lambda n: (n != "uniform", n))
        for name in names:
            branch = [r for r in rows if r["branch"] == name and not r["event"]]
            if not branch:
                continue
            if model != "hydro":
                branch.sort(key=lambda r: r[p])
            width = 2.0 if name.startswith("m=1") or name == "uniform" else 1.2
            outside = [r for r in branch if r["outside_closure"] == "true" and name != "uniform"]
            if model == "hydro" and outside:
                grey = {"color": "0.8", "lw": 7, "solid_capstyle": "round", "zorder": 0}
                top.plot([r[p] for r in outside], [r["amplitude"] for r in outside], **grey)
                bottom.plot([r[p] for r in outside], [r["nu_max"] for r in outside], **grey)
            top.plot([], [], color=colour, lw=width, label=f"{label}, {name}")
            spacing = (req.bounds[1] - req.bounds[0]) / max(req.samples - 1, 1)
            gap = 1.5 * spacing if model != "hydro" else math.inf
            for run in _runs(branch, gap, p):
                style = "-" if run[-1]["stable"] == "true" else "--"
                x = [r[p] for r in run]
                kwargs = {"color": colour, "ls": style, "lw": width}
                top.plot(x, [r["amplitude"] for r in run], **kwargs)
                if name != "uniform":
                    bottom.plot(x, [r["nu_max"] for r in run], **kwargs)
                    bottom.plot(x, [r["nu_min"] for r in run], alpha=0.6, **kwargs)
        for event, marker in MARKERS.items():
            marked = [r for r in rows if r["event"] == event]
            if marked:
                top.plot([r[p] for r in marked], [r["amplitude"] for r in marked], ls="none",
                         marker=marker, mfc="none", color=colour, ms=8,
                         label=f"{event.replace('_', ' ')} ({label})")  # fmt: skip
    closure = req.setting.closure
    top_of_g = closure.nu_max
    top.plot([], [], color="0.8", lw=7, label=f"ν_max > {top_of_g:.4g}: outside g(ν)'s range")
    top.plot([], [], color="0.3", ls="-", label="stable (layering geometry)")
    top.plot([], [], color="0.3", ls="--", label="unstable")
    lines = {top_of_g: f"ν = {top_of_g:.4g}: top of g(ν)'s range ({closure.g_name})"}
    lines[NU_HEXAGONAL] = "; ".join(filter(None, [lines.get(NU_HEXAGONAL), "hexagonal packing"]))
    for y, text in lines.items():
        bottom.axhline(y, color="0.5", lw=0.8, ls=":")
        bottom.annotate(text, (0.01, y), xycoords=("axes fraction", "data"), va="bottom",
                        fontsize=8, color="0.35")  # fmt: skip
    top.set_ylabel("|Ā|: amplitude of the box mode\n(TDGL units, eq:A_bar)")
    bottom.set_ylabel("area fraction: ν_max (upper),\nν_min (lower curves)")
    bottom.set_xlabel(UNITS[p])
    s = req.setting
    fixed = ", ".join(
        f"{PARAMETERS[n]} = {getattr(s, n):.4g}" for n in FIXED if n not in (p, "box")
    )
    box = f", box L = {s.box:.5g} particle diameters" if p != "box" else ""
    figures.title(
        fig,
        "Steady layered states of the hydrodynamics (eqs. hy1–hy4) beside the TDGL of the same "
        "box mode: paper's coefficients and hydrodynamic (reduced) ones",
        f"{fixed}{box}, sweep of {PARAMETERS[p]}, N = {s.points} grid points; {closure.label}; "
        f"{figures.made_by()}",
    )
    top.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    top.tick_params(labelbottom=False)
    for ax in (top, bottom):
        ax.grid(alpha=0.25)
    return fig


def plot_diagram(diagram: Diagram, path: Path) -> Path:
    """Draw and save the figure to ``path``."""
    return figures.save(draw(diagram), path)
