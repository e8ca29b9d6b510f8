"""Every figure the commands write, opened from its matplotlib objects and held to the rules.

Each :class:`Case` runs one command (small settings) in-process inside
:func:`tdgl.analysis.figures.collect`, which records every figure the command saves through
:func:`tdgl.analysis.figures.save`. :func:`problems` then checks each figure after drawing it:

* its title names the parameter point and the model (the case's ``title`` fragments);
* every axes has an x label (or shares x with a labelled panel and hides its tick labels) and
  a y label; every colour bar has a label;
* no axis shows an offset or a common factor (``get_offset() == ""``);
* no axes is empty (each plots finite data in data coordinates; a text panel holds text);
* no two pieces of text overlap and none leaves the figure; no text or legend inside an axes
  lies on one of its lines;
* the figure is no strip (width:height within :data:`STRIP`) and no axes is mostly empty
  (the box around its data covers :data:`FILLED` of it or more);
* the stops and caps the case names are in the legends;
* no legend has two entries of the same text or two that look alike (the same colour, line
  style, width and marker), and no text shows a raw equation label (``eq:``).

Every PNG in the output folder must have been saved through ``figures.save`` (else it
escaped these checks). To add a figure: save it with ``figures.save`` and add a :class:`Case`
to :data:`CASES` (or a file to an existing case), e.g. for a hydrodynamic bifurcation diagram::

    Case("bifurcation hydro", _bifurcation("--hydro", ...), ("diagram/diagram.png",),
         ("e = 0.99", "sweep of ν0", "hydrodynamic"), {"diagram/diagram.png": ("onset",)})
"""

from __future__ import annotations

import importlib.util
import itertools
import runpy
import sys
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from matplotlib.figure import Figure

from granular_tdgl import cli as command_line
from tdgl.analysis import figures
from tests.support import ROOT

EXAMPLES = ROOT / "examples"
GRANULAR = ("e = 0.99", "ν0 = 0.4", "ε = 0.01", "paper's coefficients")
"""What the title of a figure at the paper's point must say."""
RUN = ("amplitude.png", "area_fraction.png", "history.png")
GENERIC_RUN = ("amplitude.png", "history.png")


def cli(*args: str) -> None:
    """``granular-tdgl ARGS`` in this process; it must succeed."""
    assert command_line.main(list(args)) == 0


@dataclass(frozen=True)
class Case:
    """A command that writes figures, and what they must show.

    Args:
        name: the test id.
        run: writes the figures into the folder it is given.
        files: the PNGs (relative to the folder) it must write.
        title: fragments every figure's title must contain (point and model).
        marks: per file, fragments that legend entries must contain (stops and caps).
    """

    name: str
    run: Callable[[Path], None]
    files: tuple[str, ...]
    title: tuple[str, ...]
    marks: Mapping[str, tuple[str, ...]] = field(default_factory=dict)


STOPPING_SCENE = """
[model]
nu0 = 0.6
[equation]
kind = "layering"
[domain]
length = [5.0]
points = [32]
[time]
end = 4.0e4
interval = 2.0e3
"""
"""A granular 1D run that stops at the validity bound near τ = 1e4."""

HYDRO_SCENE = """
[model]
route = "hydro-reduction"
[equation]
kind = "layering"
[domain]
length = [5.0]
points = [96]
[time]
end = 4.0e3
interval = 2.0e3
"""
"""A granular 1D run with the coefficients the hydrodynamics implies."""

SWEEP = """
scene = "scene.toml"
[axes]
"model.nu0" = [0.34, 0.5, 0.6]
"stop.validity" = [0.1, 0.0]
"""


def _run_scene(text: str) -> Callable[[Path], None]:
    def run(out: Path) -> None:
        (out / "scene.toml").write_text(text)
        cli("run", str(out / "scene.toml"), "--out", str(out / "run"), "--no-progress")

    return run


def _example_run(name: str) -> Callable[[Path], None]:
    def run(out: Path) -> None:
        scene = str(EXAMPLES / f"{name}.toml")
        cli("run", scene, "--quick", "--out", str(out / "run"), "--no-progress")

    return run


def _sweep(out: Path) -> None:
    (out / "scene.toml").write_text(STOPPING_SCENE.replace("nu0 = 0.6\n", ""))
    (out / "sweep.toml").write_text(SWEEP)
    sweep = ("sweep", str(out / "sweep.toml"), "--out", str(out / "s"))
    cli(*sweep, "--workers", "1", "--no-progress")


def _readme_snippet(out: Path) -> None:
    """The README's library snippet, run as written (pyplot): its figure is re-saved here."""
    import os

    import matplotlib.pyplot as plt

    plt.switch_backend("agg")  # whatever backend an earlier test (Dask's workers) left
    here = Path.cwd()
    os.chdir(out)
    try:
        names = runpy.run_path(str(EXAMPLES / "readme_snippet.py"), run_name="__main__")
    finally:
        os.chdir(here)
    figures.save(names["fig"], out / "amplitude.png")


def _bifurcation(*args: str) -> Callable[[Path], None]:
    def run(out: Path) -> None:
        (out / "diagram").mkdir()
        cli("bifurcation", *args, "--out", str(out / "diagram") + "/")

    return run


def _example(name: str, draw: Callable[[ModuleType, Path], None]) -> Callable[[Path], None]:
    """Draw an examples/NAME.py figure (its quick data) into the folder."""

    def run(out: Path) -> None:
        spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = module
        spec.loader.exec_module(module)
        draw(module, out)

    return run


def _sweep_example(module: ModuleType, out: Path) -> None:
    """examples/sweep_layering_nu0.py on a table of four points of its sweep."""
    from granular_tdgl import sweep_table
    from granular_tdgl.sweep_point import run_point
    from granular_tdgl.sweep_schema import load_sweep

    spec = load_sweep(EXAMPLES / "sweeps" / "layering_nu0.toml")
    names = sweep_table.columns(spec)
    for point in spec.points():
        if point.values["model.nu0"] == 0.6 and point.values["initial.seed"] < 2:
            results = run_point(spec.scene_data(point), "summary", str(out / "p"))
            sweep_table.append(out / sweep_table.FILENAME, names, [{**point.values, **results}])
    module.main(out, out / "sweep_layering_nu0.png")


PARTICLE_SWEEP = """
kind = "particles"
[scene]
model = { e = 0.9, nu0 = 0.3 }
particles = { count = 64, strain = 16.0 }
[axes]
"model.e" = [0.9, 0.7]
"model.nu0" = [0.1, 0.6]
"initial.seed" = [0, 1]
"""


def _particles_closures(module: ModuleType, out: Path) -> None:
    """examples/particles_closures.py on a small particle sweep run in this process, and the
    sweep's own plot of it."""
    import json

    from granular_tdgl import sweep_table
    from granular_tdgl.sweep_plot import plot_table
    from granular_tdgl.sweep_schema import load_sweep

    path = out / "grains.toml"
    path.write_text(PARTICLE_SWEEP)
    spec, table = load_sweep(path), out / "s" / sweep_table.FILENAME
    table.parent.mkdir()
    (table.parent / "sweep.json").write_text(json.dumps({"identity": spec.identity}))
    for point in spec.points():
        results = spec.kind.task(spec.scene_data(point), "summary", str(out / "p"))
        row = {"index": point.index, **point.values, **results}
        sweep_table.append(table, sweep_table.columns(spec), [row])
    plot_table(sweep_table.finish(table), spec, out / "sweep.png")
    module.main([str(table.parent), "--sweep", str(path), "--out", str(out / "t.md"),
                 "--figures", str(out)])  # fmt: skip


PAPER_POINT = ("e = 0.99", "ν0 = 0.4", "ε = 0.01", "paper's")
EXAMPLE_CASES = [
    Case(f"examples/{name}.py", _example(name, draw), (file,), title)
    for name, draw, file, title in (
        ("fig_dispersion", lambda m, out: m.plot(m.dispersion_data(quick=True), out / "d.png"),
         "d.png", PAPER_POINT),
        ("fig_beta_gamma", lambda m, out: m.plot(m.beta_gamma_data(quick=True), out / "b.png"),
         "b.png", ("e = 0.99", "ε = 0.01", "ν0 swept")),
        ("fig_diffusion", lambda m, out: m.plot(m.diffusion_data(quick=True), out / "f.png"),
         "f.png", PAPER_POINT),
        ("fig_egvectors", lambda m, out: m.plot(m.egvectors_data(quick=True), out / "v.png"),
         "v.png", PAPER_POINT),
        ("layering_growth",
         lambda m, out: m.plot(m.growth_run("granular", quick=True), out / "g.png"),
         "g.png", (*GRANULAR, "σ = 9.485e-05")),
        ("layering_growth",
         lambda m, out: m.plot(m.growth_run("generic", quick=True), out / "n.png"),
         "n.png", ("generic model", "σ = 1")),
        ("shear_bands_2d", lambda m, out: m.plot(m.bands_run(quick=True), out / "s.png"),
         "s.png", GRANULAR),
        ("shearing_box_2d", lambda m, out: m.plot(m.compare(quick=True), out / "x.png"),
         "x.png", PAPER_POINT),
        ("generic_cubic_quintic",
         lambda m, out: m.plot(m.generic_runs(quick=True), out / "c.png"),
         "c.png", ("generic model", "β = 1.0", "γ = -1.0")),
        ("bifurcation_diagram", lambda m, out: m.main([str(out / "a.png")]),
         "a.png", ("Generic", "β = 1", "γ = -1")),
        ("diffusion_routes", lambda m, out: m.main(out / "r.png"),
         "r.png", (*PAPER_POINT, "definitions")),
        ("sweep_layering_nu0", _sweep_example,
         "sweep_layering_nu0.png", ("e = 0.99", "ν0 = swept", "paper's coefficients")),
    )
]  # fmt: skip
EXAMPLE_CASES.append(
    Case("examples/particles_closures.py", _example("particles_closures", _particles_closures),
         ("particles_temperature.png", "particles_contact.png", "particles_ratio.png",
          "sweep.png"),
         ("frictionless inelastic disks", "LAMMPS", "N = 64", "strain 16"))
)  # fmt: skip
"""The figures of examples/*.py, from the data functions the scripts use (quick mode)."""

CASES = [
    *(
        Case(f"run {name} --quick", _example_run(name), tuple(f"run/{f}" for f in files), title)
        for name, files, title in (
            ("granular_layering_1d", RUN, GRANULAR),
            ("cubic_quintic_1d", GENERIC_RUN, ("generic model", "σ = 1")),
            ("cubic_quintic_2d", GENERIC_RUN, ("generic model", "σ = 1")),
            ("from_file_1d", GENERIC_RUN, ("generic model",)),
            ("plane_wave_1d", RUN, ("generic model",)),
            ("shearing_box", RUN, (*GRANULAR[:3], "shearing-box DNS")),
        )
    ),
    Case(
        "run default --quick (2D, reaches time.end)",
        _example_run("default"),
        tuple(f"run/{f}" for f in RUN),
        (*GRANULAR, "ξ-terms dropped"),
        {"run/history.png": ("time.end = 4000", "stop at max|Ā| = ")},
    ),
    Case(
        "run stopped at the validity bound",
        _run_scene(STOPPING_SCENE),
        tuple(f"run/{f}" for f in RUN),
        ("e = 0.99", "ν0 = 0.6", "paper's coefficients"),
        {
            "run/history.png": ("stop at max|Ā| = ", "validity bound"),
            "run/amplitude.png": ("stop at |Ā| = ",),
        },
    ),
    Case(
        "run with the hydrodynamic coefficients",
        _run_scene(HYDRO_SCENE),
        tuple(f"run/{f}" for f in RUN),
        ("e = 0.99", "ν0 = 0.4", "ε = 0.01", "hydrodynamic coefficients"),
        {"run/history.png": ("time.end = 4000",)},
    ),
    Case(
        "bifurcation --nu0",
        _bifurcation("--nu0", "0.005:0.695:139", "--e", "0.99", "--eps", "0.01"),
        ("diagram/diagram.png",),
        ("e = 0.99", "ε = 0.01", "sweep of ν0", "paper's coefficients"),
        {"diagram/diagram.png": ("onset σ_c = 0", "εγ̄")},
    ),
    Case(
        "bifurcation --e",
        _bifurcation("--e", "0.3:1:60", "--nu0", "0.3", "--eps", "0.01"),
        ("diagram/diagram.png",),
        ("ν0 = 0.3", "ε = 0.01", "sweep of e", "paper's coefficients"),
    ),
    Case(
        "bifurcation --eps",
        _bifurcation("--eps", "0.001:0.1:40", "--nu0", "0.4", "--e", "0.99"),
        ("diagram/diagram.png",),
        ("ν0 = 0.4", "e = 0.99", "sweep of ε", "paper's coefficients"),
    ),
    Case(
        "bifurcation saturating granular",
        _bifurcation("--nu0", "0.27:0.32:101", "--e", "0.3", "--eps", "0.01"),
        ("diagram/diagram.png",),
        ("e = 0.3", "sweep of ν0", "paper's coefficients"),
    ),
    Case(
        "bifurcation --sigma",
        _bifurcation("--sigma=-0.5:1:60", "--beta", "1", "--gamma", "-1", "--eps", "1"),
        ("diagram/diagram.png",),
        ("Generic", "β = 1", "γ = -1", "ε = 1"),
        {"diagram/diagram.png": ("fold at σ", "hysteresis")},
    ),
    Case(
        "bifurcation --model hydro",
        lambda out: cli(
            "bifurcation",
            "--model",
            "hydro",
            "--nu0",
            "0.35:0.38:5",
            "--box",
            "10732.5",
            "--points",
            "16",
            "--out",
            f"{out / 'hd'}/",
            "--no-progress",
        ),
        ("hd/diagram.png",),
        ("e = 0.99", "ε = 0.01", "sweep of ν0", "box L = 10732", "hydrodynamic", "paper's"),
        {
            "hd/diagram.png": (
                "onset",
                "fold",
                "outside g(ν)'s range",
                "stable",
                "unstable",
                "under-resolved",
                "hexagonal close packing",
            )
        },
    ),
    Case(
        "hydro-check small",
        lambda out: cli("hydro-check", "--points", "16", "--out", str(out / "hc")),
        ("hc/amplitude.png", "hc/growth.png", "hc/profiles.png"),
        (*GRANULAR, "hydrodynamic", "the paper's eqs. (1)–(3)"),
        {
            "hc/amplitude.png": ("DNS ends at τ", "--nu-max", "blow-up at τ", "--tau-end"),
            "hc/growth.png": ("DNS ends at τ",),
            "hc/profiles.png": ("--nu-max = 0.7",),
        },
    ),
    Case(
        "sweep, one worker",
        _sweep,
        ("s/sweep.png",),
        ("e = 0.99", "ν0 = {0.34, 0.5, 0.6} (swept)", "validity stop f", "paper's coefficients"),
        {"s/sweep.png": ("time.end = 40000", "reached time.end", "validity stop f = 0 (off)")},
    ),
    Case(
        "README snippet",
        _readme_snippet,
        ("amplitude.png",),
        ("hand-made TDGL", "σ = d = β = 1", "εγ = −1"),
    ),
]


KNOWN_FAULTS = {
    "examples/shear_bands_2d.py": {
        "axes 8 is mostly empty": "the ξ-coherence C is drawn on its whole range [0, 1] "
        "(1: bands along the flow), so that the run's C near 0.1 reads as no bands at all",
    },
}
"""Faults a case's figures keep on purpose, by case and a fragment of the fault, with the
reason: reported as a warning, not a failure."""


def _titles(fig: Figure) -> str:
    texts = [fig.get_suptitle(), *(ax.get_title() for ax in fig.axes)]
    return "\n".join(texts).replace("\n", " ")


def _has_data(ax) -> bool:
    """Whether the axes draws finite data in data coordinates (not only spans and lines)."""
    for line in ax.get_lines():
        if line.get_transform() is ax.transData and np.any(
            np.isfinite(np.asarray(line.get_ydata(), dtype=float))
        ):
            return True
    for artist in (*ax.images, *ax.collections):
        array = artist.get_array()
        if array is not None and np.any(np.isfinite(np.ma.filled(array, np.nan))):
            return True
        if array is None and len(artist.get_paths()):
            return True
    return False


def _tick_labels(axis) -> list:
    """The visible, non-empty tick labels of an axis within its view interval."""
    lo, hi = sorted(axis.get_view_interval())
    labels = []
    for tick in (*axis.get_major_ticks(), *axis.get_minor_ticks()):
        if lo <= tick.get_loc() <= hi:
            labels += [t for t in (tick.label1, tick.label2) if t.get_visible() and t.get_text()]
    return labels


def _texts(fig: Figure) -> list:
    """Every visible piece of text of the figure, legends as one box each."""
    texts = [fig._suptitle] if fig._suptitle is not None else []
    texts += [legend for legend in fig.legends]
    for ax in figures.all_axes(fig):
        texts += [t for t in (ax.title, ax.xaxis.label, ax.yaxis.label) if t.get_text()]
        texts += [t for t in ax.texts if t.get_text()]
        texts += _tick_labels(ax.xaxis) + _tick_labels(ax.yaxis)
        if ax.get_legend() is not None:
            texts.append(ax.get_legend())
    return [t for t in texts if t.get_visible()]


def _labelled(ax, axis: str) -> bool:
    """Whether ``ax`` has its x (or y) label, or hides its tick labels there and shares the
    axis with a panel that has the label (stacked or side-by-side panels)."""
    if getattr(ax, f"get_{axis}label")():
        return True
    hidden = not _tick_labels(getattr(ax, f"{axis}axis"))
    siblings = getattr(ax, f"get_shared_{axis}_axes")().get_siblings(ax)
    return hidden and any(getattr(a, f"get_{axis}label")() for a in siblings if a is not ax)


def _colour_mapped(ax) -> list:
    """The colour-mapped artists of an axes (images, meshes), not plain lines or patches."""
    return [a for a in (*ax.images, *ax.collections) if a.get_array() is not None]


def _has_colour_bar(artist, bars: list) -> bool:
    """Whether a colour bar shows ``artist``'s colours (its own, or one of the same map and
    limits, as for panels that share a bar)."""
    same = [
        bar.mappable is artist
        or (
            bar.mappable.get_cmap().name == artist.get_cmap().name
            and tuple(bar.mappable.get_clim()) == tuple(artist.get_clim())
        )
        for bar in bars
    ]
    return any(same)


def _swatch(handle) -> tuple | None:
    """What a legend entry's handle looks like (None for an invisible one: a text entry)."""
    from matplotlib.colors import to_rgba
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if isinstance(handle, Line2D):
        line = handle.get_linestyle() not in ("None", " ", "", "none")
        marker = handle.get_marker() not in ("None", " ", "", "none", None)
        if not (line or marker):
            return None
        return (
            "line",
            to_rgba(handle.get_color()),
            handle.get_linestyle() if line else "",
            round(float(handle.get_linewidth()), 2) if line else 0.0,
            str(handle.get_marker()) if marker else "",
        )
    if isinstance(handle, Patch):
        return ("patch", to_rgba(handle.get_facecolor()), handle.get_hatch())
    return None


def _legend_twins(legend) -> list[str]:
    """Entries of one legend with the same text, or whose swatches look alike."""
    texts = [t.get_text() for t in legend.get_texts()]
    found = [f"legend entry {t!r} twice" for t in sorted(set(texts)) if texts.count(t) > 1]
    seen: dict[tuple, str] = {}
    for text, handle in zip(texts, legend.legend_handles, strict=False):
        swatch = _swatch(handle)
        if swatch is None:
            continue
        if swatch in seen and seen[swatch] != text:
            found.append(f"legend entries {seen[swatch]!r} and {text!r} look alike")
        seen.setdefault(swatch, text)
    return found


STRIP = 3.0
"""Widest width:height (or height:width) of a figure: beyond it the figure is a strip, mostly
empty on a 16:9 slide or a page."""
FILLED = 0.25
"""Least fraction of an axes' area the box around its data must cover (else the axes is
mostly empty: the data squashed into a corner by a far limit or mark)."""


def _data_box(ax):
    """The display-coordinate box around what the axes draws in data coordinates (lines,
    images, collections; spans and marks in axes coordinates are not data), or None."""
    from matplotlib.transforms import Bbox

    boxes = []
    for line in ax.get_lines():
        points = np.asarray(line.get_xydata(), dtype=float)
        points = points[np.isfinite(points).all(axis=1)] if points.size else points
        if line.get_transform() is ax.transData and len(points):
            boxes.append(Bbox([points.min(axis=0), points.max(axis=0)]))
    for image in ax.images:
        x0, x1, y0, y1 = image.get_extent()
        boxes.append(Bbox([[min(x0, x1), min(y0, y1)], [max(x0, x1), max(y0, y1)]]))
    for collection in ax.collections:
        limits = collection.get_datalim(ax.transData)
        if np.isfinite(limits.get_points()).all() and limits.width >= 0:
            boxes.append(limits)
    if not boxes:
        return None
    return Bbox.union(boxes).transformed(ax.transData)


def _coverage(ax) -> float:
    """Fraction of the axes' area inside the box around its data (a flat or point-like extent
    counts as filling that direction: a constant curve is not an empty axes)."""
    box = _data_box(ax)
    if box is None:
        return 1.0
    frame = ax.bbox
    fractions = []
    for low, high, frame_low, frame_high in (
        (box.x0, box.x1, frame.x0, frame.x1),
        (box.y0, box.y1, frame.y0, frame.y1),
    ):
        if high - low < 1.0:  # under a pixel: a flat extent
            fractions.append(1.0)
            continue
        inside = min(high, frame_high) - max(low, frame_low)
        fractions.append(max(inside, 0.0) / (frame_high - frame_low))
    return fractions[0] * fractions[1]


def _texts_on_lines(ax, renderer) -> list[str]:
    """Text and legends inside the axes that a drawn line of the axes passes through."""
    from matplotlib.legend import Legend
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox

    found = []
    texts = [t for t in ax.texts if t.get_visible() and t.get_text()]
    legend = ax.get_legend()
    pieces = [*texts, *([legend] if legend is not None and legend.get_visible() else [])]
    lines = [ln for ln in ax.get_lines() if ln.get_visible() and ln.get_linestyle() != "None"]
    for piece in pieces:
        extent = (Text.get_window_extent if isinstance(piece, Text) else Legend.get_window_extent)(
            piece, renderer
        )  # an annotation's text without its arrow, which is meant to reach the line
        box = Bbox.intersection(extent, ax.bbox)
        if box is None or box.width < 1 or box.height < 1:
            continue
        for line in lines:
            path = line.get_transform().transform_path(line.get_path())
            if path.intersects_bbox(box, filled=False):
                label = piece.get_text()[:40] if hasattr(piece, "get_text") else "legend"
                found.append(f"text {label!r} lies on the line {line.get_label()[:40]!r}")
                break
    return found


def problems(fig: Figure, title: tuple[str, ...], marks: tuple[str, ...] = ()) -> list[str]:
    """What is wrong with a drawn figure (empty when it follows the figure rules).

    The figure is inspected as its last drawing left it (for a saved figure: as in its PNG);
    it is not drawn again, since constrained layout moves things a little at each drawing.
    A pyplot figure closed after saving has lost its canvas: it is drawn again on Agg.
    """
    if not hasattr(fig.canvas, "get_renderer"):
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig).draw()
    renderer = fig.canvas.get_renderer()
    found = []
    heading = _titles(fig)
    found += [f"title lacks {part!r}: {heading!r}" for part in title if part not in heading]
    labels = [
        text
        for legend in [*fig.legends, *(ax.get_legend() for ax in figures.all_axes(fig))]
        if legend is not None
        for text in (t.get_text() for t in legend.get_texts())
    ]
    found += [
        f"no legend entry with {m!r}: {labels}" for m in marks if not any(m in t for t in labels)
    ]
    for legend in [*fig.legends, *(ax.get_legend() for ax in figures.all_axes(fig))]:
        if legend is not None:
            found += _legend_twins(legend)
    found += [
        f"raw equation label in {text.get_text()[:60]!r}"
        for text in _texts(fig)
        if hasattr(text, "get_text") and "eq:" in text.get_text()
    ]
    found += [f"raw equation label in legend entry {t!r}" for t in labels if "eq:" in t]
    for k, ax in enumerate(figures.all_axes(fig)):
        name = f"axes {k} ({ax.get_ylabel()[:30]!r})"
        bar = getattr(ax, "_colorbar", None)
        if bar is not None:
            long = ax.yaxis if bar.orientation == "vertical" else ax.xaxis
            if not long.label.get_text():
                found.append(f"colour bar (axes {k}) has no label")
        elif not ax.axison:
            if not [t for t in ax.texts if t.get_text()]:
                found.append(f"{name}: an empty panel without axes")
            continue
        else:
            for axis in ("x", "y"):
                if not _labelled(ax, axis):
                    found.append(f"{name}: no {axis} label")
            if not _has_data(ax):
                found.append(f"{name}: draws no data")
            bars = [a._colorbar for a in figures.all_axes(fig) if hasattr(a, "_colorbar")]
            if any(not _has_colour_bar(a, bars) for a in _colour_mapped(ax)):
                found.append(f"{name}: colours without a colour bar")
        for axis in (ax.xaxis, ax.yaxis):
            offset = axis.get_major_formatter().get_offset()
            if offset or axis.get_offset_text().get_text():
                found.append(f"{name}: offset {offset!r} on the {axis.axis_name} axis")
    width, height = fig.get_size_inches()
    if max(width / height, height / width) > STRIP:
        found.append(f"the figure is a strip: {width:.3g} × {height:.3g} inches")
    for k, ax in enumerate(figures.all_axes(fig)):
        if ax.axison and getattr(ax, "_colorbar", None) is None:
            covered = _coverage(ax)
            if covered < FILLED:
                found.append(f"axes {k} is mostly empty: its data cover {covered:.0%} of it")
            found += [f"axes {k}: {f}" for f in _texts_on_lines(ax, renderer)]
    page = fig.bbox
    boxes = []
    for text in _texts(fig):
        box = text.get_window_extent(renderer).padded(-1.0)
        label = text.get_text()[:40] if hasattr(text, "get_text") else "legend"
        if box.x0 < page.x0 or box.x1 > page.x1 or box.y0 < page.y0 or box.y1 > page.y1:
            found.append(f"text {label!r} leaves the figure: {box} not in {page}")
        boxes.append((label, box))
    for (a, box_a), (b, box_b) in itertools.combinations(boxes, 2):
        if box_a.overlaps(box_b):
            found.append(f"texts overlap: {a!r} and {b!r}")
    return found


@pytest.mark.parametrize(
    "case", [*CASES, *EXAMPLE_CASES], ids=[c.name for c in (*CASES, *EXAMPLE_CASES)]
)
def test_every_figure_follows_the_rules(case: Case, tmp_path: Path) -> None:
    with figures.collect() as saved:
        case.run(tmp_path)
    written = {p.resolve() for p, _ in saved}
    on_disk = {p.resolve() for p in tmp_path.rglob("*.png")}
    assert on_disk <= written, f"saved without figures.save: {sorted(on_disk - written)}"
    for name in case.files:
        assert (tmp_path / name).resolve() in written, f"{name} was not written"
    report = {}
    for path, fig in saved:
        name = str(path.resolve().relative_to(tmp_path.resolve()))
        found = problems(fig, case.title, case.marks.get(name, ()))
        for fragment, reason in KNOWN_FAULTS.get(case.name, {}).items():
            kept = [f for f in found if fragment in f]
            if kept:
                warnings.warn(f"{name}: {kept} ({reason})", stacklevel=1)
            found = [f for f in found if f not in kept]
        if found:
            report[name] = found
    assert not report, report


def test_the_check_sees_each_fault() -> None:
    """Negative controls: a figure breaking each rule is reported (so the test can fail)."""
    fig = figures.new_figure(6, 4)
    ax, empty = fig.subplots(1, 2)
    image = ax.imshow(np.arange(4.0).reshape(2, 2) + 1e6)
    fig.colorbar(image, ax=ax)  # no label
    ax.set_ylabel("y")
    ax.ticklabel_format(useOffset=True)
    empty.set(xlabel="x", ylabel="y")
    empty.axhline(1.0)  # a span only: no data
    fig.suptitle("some figure")
    fig.canvas.draw()
    found = "\n".join(problems(fig, ("ν0 = 0.4",), ("time.end",)))
    faults = ("title lacks", "no legend entry", ") has no label", "no x label", "draws no data")
    for fault in faults:
        assert fault in found

    from matplotlib.backends.backend_agg import FigureCanvasAgg

    offset = Figure()  # matplotlib's own figure: offsets on
    FigureCanvasAgg(offset)
    ax = offset.subplots()
    ax.plot([0, 1], [0.400001, 0.400002])
    ax.set(xlabel="x", ylabel="ν", title="ν0 = 0.4")
    offset.canvas.draw()
    found = "\n".join(problems(offset, ("ν0 = 0.4",)))
    assert "offset" in found

    twins = figures.new_figure(6, 4)
    ax = twins.subplots()
    ax.plot([0, 1], [0, 1], color="k", lw=2, label="uniform")
    ax.plot([0, 1], [1, 2], color="k", lw=2, label="m = 1")
    ax.plot([0, 1], [2, 3], color="r", label="node")
    ax.plot([0, 1], [3, 4], color="r", label="node")
    ax.set(xlabel="x", ylabel="|Ā| (eq:A_bar)", title="ν0 = 0.4")
    ax.legend()
    twins.canvas.draw()
    found = "\n".join(problems(twins, ("ν0 = 0.4",)))
    for fault in ("'uniform' and 'm = 1' look alike", "'node' twice", "raw equation label"):
        assert fault in found, found

    crowded = figures.new_figure(2, 2)
    ax = crowded.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set(xlabel="x", ylabel="y", title="ν0 = 0.4 " * 8)
    crowded.canvas.draw()
    assert any("overlap" in p or "leaves" in p for p in problems(crowded, ("ν0 = 0.4",)))


def test_the_check_sees_strips_empty_axes_and_text_on_lines() -> None:
    """Negative controls: a strip, data squashed into a corner, a note on a curve; and the
    same figures with those faults removed pass."""
    strip = figures.new_figure(12, 3)
    ax = strip.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set(xlabel="x", ylabel="y", title="ν0 = 0.4")
    strip.canvas.draw()
    assert any("is a strip" in p for p in problems(strip, ("ν0 = 0.4",)))

    for far, expected in ((10.0, True), (1.0, False)):
        corner = figures.new_figure(5, 4)
        ax = corner.subplots()
        ax.plot([0, 1], [0, 1])
        ax.axhline(0.5 * far)  # a mark across the axes is no data
        ax.set(xlabel="x", ylabel="y", title="ν0 = 0.4", xlim=(0, far), ylim=(0, far))
        corner.canvas.draw()
        found = [p for p in problems(corner, ("ν0 = 0.4",)) if "mostly empty" in p]
        assert bool(found) == expected, found

    for where, expected in (((0.3, 0.3), True), ((0.05, 0.9), False)):
        noted = figures.new_figure(5, 4)
        ax = noted.subplots()
        ax.plot([0, 1], [0, 1], label="curve")
        ax.text(*where, "a note on the curve", transform=ax.transAxes)
        ax.set(xlabel="x", ylabel="y", title="ν0 = 0.4")
        noted.canvas.draw()
        found = [p for p in problems(noted, ("ν0 = 0.4",)) if "lies on the line" in p]
        assert bool(found) == expected, found


def test_tick_labels_are_plain_decimals_or_each_in_scientific_notation() -> None:
    """0.399996–0.400004 in full (no +0.4 offset); 1e-6-sized values as m×10^k per tick."""
    cases = (((0.399996, 0.400004), "0.3999"), ((-1.2e-6, 1.2e-6), r"\times10^{-6}"))
    for (low, high), expected in cases:
        fig = figures.new_figure(4, 3)
        ax = fig.subplots()
        ax.plot([0, 1], [low, high])
        fig.canvas.draw()
        labels = [t.get_text() for t in _tick_labels(ax.yaxis)]
        assert ax.yaxis.get_major_formatter().get_offset() == ""
        assert any(expected in label for label in labels), labels
    assert figures.scientific(-1.5e-6) == r"$-1.5\times10^{-6}$"
    assert figures.scientific(9.9996e-4) == r"$1\times10^{-3}$"
    assert figures.scientific(0.0) == "0"


def test_overlapping_sweep_families_get_a_panel_of_their_differences(tmp_path: Path) -> None:
    import pandas as pd

    from granular_tdgl.sweep_plot import plot_table
    from granular_tdgl.sweep_schema import sweep_from_dict

    (tmp_path / "scene.toml").write_text(STOPPING_SCENE)
    axes = {"model.nu0": [0.4, 0.5, 0.6], "stop.validity": [0.1, 0.0]}
    spec = sweep_from_dict({"scene": "scene.toml", "axes": axes}, tmp_path)
    rows = []
    for p in spec.points():
        nu0, validity = p.values["model.nu0"], p.values["stop.validity"]
        tau = 1e4 / nu0 + (100.0 if validity == 0 else 0.0)  # blow-up 100 after the breakdown
        rows.append({**p.values, "tau_end": tau, "status": "stopped"})
    with figures.collect() as saved:
        plot_table(pd.DataFrame(rows), spec, tmp_path / "close.png")
    ((_, fig),) = saved
    assert len(fig.axes) == 2
    (line,) = [ln for ln in fig.axes[1].get_lines() if ln.get_label().endswith("(off)")]
    np.testing.assert_allclose(line.get_ydata(), 100.0)
    far = [{**r, "tau_end": r["tau_end"] * (3 if r["stop.validity"] == 0 else 1)} for r in rows]
    with figures.collect() as saved:
        plot_table(pd.DataFrame(far), spec, tmp_path / "far.png")
    assert len(saved[0][1].axes) == 1
