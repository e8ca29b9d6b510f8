"""The figure of ``granular-tdgl bifurcation --model hydro``
(:mod:`granular_tdgl.compare.diagram`).

Two panels against the continued parameter: the amplitude |Ā| of the box mode (TDGL units of
the paper's amplitude Ā; a symmetric log scale when the curves span more than two decades, so
that the paper's small TDGL amplitudes stay in view beside the hydrodynamics') and the
extrema ν_max, ν_min of the area fraction. The hydrodynamic branches in black, the uniform
state in grey, the paper's TDGL and the reduced TDGL in colour; stable solid, unstable dashed;
the box mode m = 1 thicker than m ≥ 2; onsets (○), folds (×), branch points (◇) and Hopf
points (△) marked. Bands underneath mark the points that are not plain results
(:mod:`granular_tdgl.compare.diagram_checks`): outside the closure's range (grey), unphysical
(red) and under-resolved (amber). The top of g's range and hexagonal close packing are
horizontal lines named in the lower panel's legend. One legend entry per model, style, mark
and band, outside the axes.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from coefficients.radial import NU_HEXAGONAL
from hydro.steady import PARAMETERS
from tdgl.analysis import figures

from . import diagram_checks as checks
from .diagram_request import FIXED, Diagram

MODELS = {
    "hydro": ("hydrodynamics (eqs. hy1–hy4)", "black"),
    "tdgl-paper": ("paper's TDGL (Table 2)", "tab:red"),
    "tdgl-dns": ("reduced TDGL (hydro β, γ)", "tab:blue"),
}
UNIFORM = ("uniform state (hydrodynamics)", "0.55")
MARKERS = {"onset": "o", "fold": "x", "branch_point": "D", "hopf": "^"}
UNITS = {
    "nu0": "ν0 (mean area fraction)",
    "e": "e (restitution coefficient)",
    "eps": "ε (dimensionless shear rate, unit U/(2d))",
    "box": "L (box length, particle diameters)",
}
WIDTHS = (2.0, 1.0)
"""Line widths of the box mode m = 1 (and the uniform state) and of m ≥ 2."""
BANDS = {
    "outside": ("0.8", 12, "outside g(ν)'s range"),
    "unphysical": ("#f4b6b0", 9, "unphysical: ν < 0 or ν above close packing"),
    "coarse": ("#ffd866", 6, "under-resolved (spectral tail > {tail:g}): not a result"),
}
"""Colour, width and legend words of each band underneath the points that are not plain
results; nested, so that a point with several flags shows each."""
DECADES = 100.0
"""Amplitudes spanning more than this factor get a symmetric log scale."""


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


def _flagged(row: dict, band: str) -> bool:
    if band == "outside":
        return row["outside_closure"] == "true"
    if band == "unphysical":
        return row["unphysical"] == "true"
    return row["resolved"] == "false"


def _bands(top, bottom, branch: list[dict], p: str, uniform: bool) -> set[str]:
    """The bands underneath the flagged stretches of one branch; the bands drawn."""
    drawn = set()
    for band, (colour, width, _) in BANDS.items():
        stretch: list[dict] = []
        for row in [*branch, None]:
            if row is not None and _flagged(row, band):
                stretch.append(row)
                continue
            if stretch and not (uniform and band == "outside"):
                style = {"color": colour, "lw": width, "solid_capstyle": "round", "zorder": 0}
                x = [r[p] for r in stretch]
                top.plot(x, [r["amplitude"] for r in stretch], **style)
                if not uniform:
                    bottom.plot(x, [r["nu_max"] for r in stretch], **style)
                    bottom.plot(x, [r["nu_min"] for r in stretch], **style)
                drawn.add(band)
            stretch = []
    return drawn


def _amplitude_scale(top, diagram: Diagram) -> bool:
    """A symmetric log scale when the amplitudes span more than :data:`DECADES`; the axis
    starts a little below 0, so that the uniform state's line is not on the frame."""
    amplitudes = np.array([r["amplitude"] for r in diagram.rows if not r["event"]], dtype=float)
    positive = amplitudes[amplitudes > 1e-9 * max(amplitudes.max(initial=0.0), 1e-300)]
    if not positive.size or positive.max() <= DECADES * positive.min():
        top.set_ylim(bottom=-0.03 * max(positive.max(initial=0.0), 1e-300))
        return False
    threshold = 10.0 ** math.floor(math.log10(positive.min()))
    top.set_yscale("symlog", linthresh=threshold, linscale=0.5)
    top.set_ylim(bottom=-0.3 * threshold)
    return True


def draw(diagram: Diagram) -> Figure:
    """The figure (two panels), not saved."""
    req = diagram.request
    p = req.parameter
    fig = figures.new_figure(11.0, 7.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    bands: set[str] = set()
    modes: set[int] = set()
    for model, (label, colour) in MODELS.items():
        rows = diagram.of(model)
        names = sorted({r["branch"] for r in rows}, key=lambda n: (n != "uniform", n))
        for name in names:
            branch = [r for r in rows if r["branch"] == name and not r["event"]]
            if not branch:
                continue
            if model != "hydro":
                branch.sort(key=lambda r: r[p])
            uniform = name == "uniform"
            modes |= set() if uniform else {int(branch[0]["mode"])}
            width = WIDTHS[0] if uniform or name.startswith("m=1") else WIDTHS[1]
            bands |= _bands(top, bottom, branch, p, uniform)
            spacing = (req.bounds[1] - req.bounds[0]) / max(req.samples - 1, 1)
            gap = 1.5 * spacing if model != "hydro" else math.inf
            for run in _runs(branch, gap, p):
                style = "-" if run[-1]["stable"] == "true" else "--"
                x = [r[p] for r in run]
                kwargs = {"color": UNIFORM[1] if uniform else colour, "ls": style, "lw": width}
                top.plot(x, [r["amplitude"] for r in run], **kwargs)
                if not uniform:
                    bottom.plot(x, [r["nu_max"] for r in run], **kwargs)
                    bottom.plot(x, [r["nu_min"] for r in run], alpha=0.6, **kwargs)
        if rows:
            top.plot([], [], color=colour, lw=WIDTHS[0], label=label)
        for event, marker in MARKERS.items():
            marked = [r for r in rows if r["event"] == event]
            if marked:
                top.plot([r[p] for r in marked], [r["amplitude"] for r in marked], ls="none",
                         marker=marker, mfc="none", color=colour, ms=8)  # fmt: skip
    if diagram.of("hydro", "uniform"):
        top.plot([], [], color=UNIFORM[1], lw=WIDTHS[0], label=UNIFORM[0])
    if len(modes) > 1:
        top.plot([], [], color="0.3", lw=WIDTHS[0], label="box mode m = 1 (thick)")
        top.plot([], [], color="0.3", lw=WIDTHS[1], label="box mode m ≥ 2 (thin)")
    top.plot([], [], color="0.3", ls="-", lw=1.5, label="stable (layering geometry)")
    top.plot([], [], color="0.3", ls="--", lw=1.5, label="unstable")
    for event, marker in MARKERS.items():
        if any(r["event"] == event for r in diagram.rows):
            top.plot([], [], ls="none", marker=marker, mfc="none", color="0.3", ms=8,
                     label=event.replace("_", " "))  # fmt: skip
    closure = req.setting.closure
    top_of_g = closure.nu_max
    for band, (colour, width, words) in BANDS.items():
        if band in bands:
            text = words.format(tail=checks.TAIL_MAX)
            if band == "outside":
                text = f"ν_max > {top_of_g:.4g}: {text}"
            top.plot([], [], color=colour, lw=width, label=text)
    lines = {top_of_g: [f"ν = {top_of_g:.4g}: top of g(ν)'s range ({closure.g_name})"]}
    lines.setdefault(NU_HEXAGONAL, []).append(f"ν = {NU_HEXAGONAL:.4g}: hexagonal close packing")
    for (y, texts), style in zip(sorted(lines.items()), (":", "-."), strict=False):
        bottom.axhline(y, color="0.45", lw=1.0, ls=style, label="; ".join(texts))
    symlog = _amplitude_scale(top, diagram)
    scale = "; symmetric log scale" if symlog else ""
    top.set_ylabel(f"|Ā|: amplitude of the box\nmode (TDGL units{scale})")
    bottom.set_ylabel("area fraction: ν_max (upper),\nν_min (lower curves)")
    bottom.set_xlabel(UNITS[p])
    s = req.setting
    fixed = ", ".join(
        f"{PARAMETERS[n]} = {getattr(s, n):.4g}" for n in FIXED if n not in (p, "box")
    )
    box = f", box L = {s.box:.5g} d" if p != "box" else ""
    figures.title(
        fig,
        "Steady layered states of the hydrodynamics beside the TDGL of the same box mode "
        "(paper's and hydrodynamic coefficients)",
        f"{fixed}{box}, sweep of {PARAMETERS[p]}, N = {s.points}; {closure.label}; "
        f"{figures.made_by()}",
    )
    for ax in (top, bottom):
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        ax.grid(alpha=0.25)
    top.tick_params(labelbottom=False)
    return fig


def plot_diagram(diagram: Diagram, path: Path) -> Path:
    """Draw and save the figure to ``path``."""
    return figures.save(draw(diagram), path)
