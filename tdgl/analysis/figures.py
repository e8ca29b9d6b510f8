"""What every figure the commands write shares, decided once.

* A :class:`matplotlib.figure.Figure` on the Agg canvas (:func:`new_figure`): no pyplot, no
  global backend change, constrained layout (no overlapping text).
* A title (:func:`title`): what is drawn, then the parameter point and the model
  (:func:`granular_point`, :func:`model_name`: the paper's coefficients or the hydrodynamic
  ones) and, for the bifurcation diagrams, what made it (:func:`made_by`: the installed
  version), wrapped to the figure's width.
* Tick labels that show the values themselves, never an offset or a common factor
  (:func:`plain`: plain decimals, or each tick in scientific notation of its own for values
  below 10⁻³ or from 10⁶ on); a figure of :func:`new_figure` applies it whenever it is drawn,
  and :func:`save` to any figure, so a plot cannot forget it.
* Colour bars with a label, as tall as the image they belong to (:func:`colorbar`); a row or
  column of fixed-aspect images without empty bands around it (:func:`fit_images`).
* Stops and caps drawn where they lie and named in the legend (:func:`mark_level`,
  :func:`mark_time`), or named in the legend when they lie far off the data; legends that
  would cover curves go below the axes (:func:`legend_below`).
* Every figure is written by :func:`save`; :func:`collect` records the figures saved while
  it is active (tests/granular_tdgl/test_figures.py inspects with it what each command wrote).

Matplotlib is imported inside the functions, so importing this module costs nothing.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.cm import ScalarMappable
    from matplotlib.colorbar import Colorbar
    from matplotlib.figure import Figure

MODELS = {
    "analytic": "paper's coefficients (closed forms, Table 2)",
    "numeric": "paper's coefficients (LAPACK route)",
    "integrated": "paper's coefficients (integrated route)",
    "hydro-reduction": "hydrodynamic coefficients (hydro.tdgl_coefficients)",
}
"""The model behind a granular figure, by coefficient route (``model.route``)."""

FAR = 10.0
"""A stop or cap more than this factor beyond the data is named in the legend, not drawn
(drawn a few decades off, it leaves the data a strip at the bottom of the axes)."""

LAYOUT_PASSES = 8
"""Most layout passes before a figure is saved (they stop once no axes moves by ½ pixel)."""

FIT_PAD = 0.3
"""Inches left beside each panel (and at the figure's edges) by :func:`fit_images`."""

TITLE_SIZE = 10.0
"""Font size of a figure's title (points)."""

PLAIN_RANGE = (1e-3, 1e6)
"""Axes whose largest |value| in view lies in [low, high) get plain decimals (0.00025,
200000); outside it each tick is written in scientific notation of its own (3.5×10⁻⁶)."""

_collectors: list[list[tuple[Path, Figure]]] = []


def all_axes(fig: Figure) -> list[Axes]:
    """The figure's axes and, after each, its inset axes (the colour bars of :func:`colorbar`)."""
    found: list[Axes] = []

    def visit(ax: Axes) -> None:
        found.append(ax)
        for child in ax.child_axes:
            visit(child)

    for ax in fig.axes:
        visit(ax)
    return found


@cache
def _plain_figure() -> type[Figure]:
    """The figure class whose every drawing applies :func:`plain` to all its axes first."""
    from matplotlib.figure import Figure

    class PlainFigure(Figure):
        """A figure that never shows an offset or a common factor on a linear axis."""

        def draw(self, renderer: Any) -> None:
            for ax in all_axes(self):
                plain(ax)
            super().draw(renderer)

    return PlainFigure


def new_figure(width: float, height: float) -> Figure:
    """An empty figure of ``width`` × ``height`` inches on the Agg canvas, constrained layout.

    Every drawing of it (a save, ``fig.canvas.draw()``) first applies :func:`plain` to each of
    its axes and colour bars, however they were made.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = _plain_figure()(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def model_name(route: str) -> str:
    """The model of a granular figure for a coefficient route (see :data:`MODELS`); a route of
    another name is named as given."""
    return MODELS.get(route, f"coefficients of the route {route!r}")


def version() -> str:
    """The installed version of granular-tdgl (``"unknown"`` if it is not installed)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("granular-tdgl")
    except PackageNotFoundError:
        return "unknown"


def made_by() -> str:
    """``"granular-tdgl 0.1.0"``: what made a figure or table, for its title or header."""
    return f"granular-tdgl {version()}"


def _value(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:g}"


def granular_point(e: float | str, nu0: float | str, eps: float | str) -> str:
    """``"e = 0.99, ν0 = 0.4, ε = 0.01"``; a text value (a swept range, say) is kept as given."""
    return f"e = {_value(e)}, ν0 = {_value(nu0)}, ε = {_value(eps)}"


def title(fig: Figure, what: str, point: str) -> None:
    """The figure's title: what is drawn, then the parameter point and the model.

    Lines are wrapped to the figure's width, and the figure grows by the title's height so
    that its panels keep their size.
    """
    import textwrap

    columns = int(fig.get_figwidth() * 72.0 / (0.6 * TITLE_SIZE))  # a character is ≲ 0.6 em
    glued = f"{what}\n{point}".replace(" = ", "\0=\0")  # no line break around " = "
    lines = [
        wrapped.replace("\0", " ")
        for line in glued.splitlines()
        for wrapped in textwrap.wrap(line, columns, break_on_hyphens=False)
    ]
    fig.set_figheight(fig.get_figheight() + 1.3 * TITLE_SIZE / 72.0 * len(lines))
    fig.suptitle("\n".join(lines), fontsize=TITLE_SIZE)


def scientific(value: float, _position: int | None = None) -> str:
    """One tick in scientific notation, ``"$-1.5\\times10^{-6}$"`` (``"0"`` for zero)."""
    if value == 0:
        return "0"
    exponent = int(np.floor(np.log10(abs(value))))
    mantissa = float(f"{value / 10.0**exponent:.3g}")
    if abs(mantissa) >= 10:  # 9.9996 rounded up
        mantissa, exponent = mantissa / 10, exponent + 1
    return rf"${mantissa:g}\times10^{{{exponent}}}$"


def plain(ax: Axes) -> None:
    """Tick labels with the full values on both axes: no offset, no common factor.

    Only linear axes are changed (log axes carry their decades in every label already):
    within :data:`PLAIN_RANGE` they get plain decimals, outside it :func:`scientific` labels.
    """
    from matplotlib.ticker import FuncFormatter, ScalarFormatter

    for axis in (ax.xaxis, ax.yaxis):
        formatter = axis.get_major_formatter()
        ours = isinstance(formatter, FuncFormatter) and formatter.func is scientific
        if not (ours or isinstance(formatter, ScalarFormatter)):
            continue
        top = max(abs(v) for v in axis.get_view_interval())
        if 0 < top < PLAIN_RANGE[0] or top >= PLAIN_RANGE[1]:
            if not ours:
                axis.set_major_formatter(FuncFormatter(scientific))
            continue
        if ours:
            formatter = ScalarFormatter()
            axis.set_major_formatter(formatter)
        formatter.set_useOffset(False)
        formatter.set_scientific(False)


def colorbar(fig: Figure, mappable: ScalarMappable, ax: Axes, label: str) -> Colorbar:
    """A colour bar right of ``ax``, as tall as its drawn box, with ``label`` (meaning, units).

    The bar is an inset of ``ax``, so it follows the box that a fixed aspect ratio leaves.
    """
    bar = fig.colorbar(mappable, cax=ax.inset_axes((1.04, 0.0, 0.05, 1.0)))
    bar.set_label(label)
    return bar


def legend_below(fig: Figure, ax: Axes, columns: int = 2) -> None:
    """The legend of ``ax`` below the axes, outside them: it covers no curve."""
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=columns, fontsize=7)


def mark_level(ax: Axes, value: float, label: str, data_max: float, **line: Any) -> None:
    """A horizontal stop or cap at ``value`` (dashed, in the legend as ``label``).

    Drawn where it lies unless it is more than :data:`FAR` times ``data_max`` (it would squash
    the data); then the legend names it as off the axis. Nothing for a non-finite value.
    """
    if not np.isfinite(value):
        return
    if value <= FAR * data_max:
        ax.axhline(value, color=line.pop("color", "k"), ls="--", lw=1, label=label, **line)
    else:
        ax.plot([], [], " ", label=f"{label} (off the axis)")


def mark_time(ax: Axes, tau: float, label: str, **line: Any) -> None:
    """A vertical mark where something stopped or was capped at τ = ``tau``."""
    style = {"color": "0.35", "ls": ":", "lw": 1.2, **line}
    ax.axvline(tau, label=label, **style)


def save(fig: Figure, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` as PNG; returns the path.

    Every figure the package writes goes through here, and :func:`collect` sees it. The
    layout is settled first (:func:`_settle`): beside a fixed-aspect image with an inset colour
    bar, constrained layout's first pass puts the labels a few pixels past the figure's edge.
    """
    path = Path(path)
    for ax in all_axes(fig):  # a figure not made by new_figure (pyplot's) gets it here
        plain(ax)
    fig.set_dpi(dpi)  # the passes, the file and the figure afterwards: one pixel size
    _settle(fig)
    fig.savefig(path, dpi=dpi)
    for saved in _collectors:
        saved.append((path, fig))
    return path


def fit_images(fig: Figure, images: list[Axes], column: bool = False) -> None:
    """Trim the figure to a row (or a ``column``) of fixed-aspect panels: no empty band beside,
    above or between them.

    Constrained layout gives each panel a box of the figure's shape; a fixed aspect ratio then
    uses only part of it. The figure is narrowed to the panels with their labels and colour
    bars side by side (:data:`FIT_PAD` apart; for a column: to the widest panel) and lowered by
    the height no panel uses (for a column: by what each leaves); twice, since the layout moves
    with the size. Call it before :func:`title`, which wraps to the final width.
    """
    for _ in range(2):
        _settle(fig)
        renderer = fig.canvas.get_renderer()
        width, height = fig.get_size_inches()
        widths = [ax.get_tightbbox(renderer).width / fig.dpi for ax in images]
        spare = [ax.get_position(original=True).height - ax.get_position().height for ax in images]
        if column:
            needed, spare_height = max(widths) + 2 * FIT_PAD, height * sum(spare)
        else:
            needed, spare_height = sum(widths) + FIT_PAD * (len(images) + 1), height * min(spare)
        fig.set_size_inches(min(width, needed), height - spare_height)


def _settle(fig: Figure) -> None:
    """Lay out a figure with a fixed-aspect axes until no axes moves by more than half a pixel
    (at most :data:`LAYOUT_PASSES` passes); other figures are right at the first pass."""
    if all(ax.get_aspect() == "auto" for ax in fig.axes):
        return
    pixels = float(max(fig.get_size_inches()) * fig.dpi)
    previous = None
    for _ in range(LAYOUT_PASSES):
        fig.draw_without_rendering()
        boxes = np.array([ax.get_position().bounds for ax in all_axes(fig)])
        if previous is not None and np.abs(boxes - previous).max() * pixels < 0.5:
            return
        previous = boxes


@contextmanager
def collect() -> Iterator[list[tuple[Path, Figure]]]:
    """Record ``(path, figure)`` of every figure :func:`save` writes inside the ``with``."""
    saved: list[tuple[Path, Figure]] = []
    _collectors.append(saved)
    try:
        yield saved
    finally:
        _collectors.remove(saved)
