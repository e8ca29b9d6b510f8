"""Matplotlib figures of the sweeps of :mod:`tdgl.analysis.sweep`.

The conventions shared by every figure (Agg canvas, no pyplot; the title naming the model and
the fixed parameters; tick labels without offset; :func:`~tdgl.analysis.figures.save`) are
those of :mod:`tdgl.analysis.figures`. Steady branches are drawn as |A|² against the swept
parameter: stable solid, unstable dashed, folds marked with a black circle; the background is
coloured by class. A granular sweep gets a panel of the coefficients of
eq:red_TDGL3_layer as they stand in the equation (σ_c, β̄, εγ̄) on a log scale of their
magnitude, dashed where negative; where no finite steady amplitude exists anywhere the branch
panel would hold only A = 0, so it is left out and the classes colour the coefficient panel.
Words (why nothing saturates, where σ_c, β̄, γ̄ are undefined) go in a text panel of their
own above the plots, so that they never cover a curve or an axis label; legends sit outside
the axes on the right.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import figures
from .classification import ClassificationMap
from .report import coefficient_symbols, fixed_parameters, nothing_to_show_message
from .steady import BRANCHES
from .sweep import GRANULAR_CLASSES, SYMBOLS, GenericSweep, GranularSweep, Sweep

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: Background colour of each class.
CLASS_COLOURS = {
    "trivial-stable": "#dde7f3",
    "supercritical": "#d9efd5",
    "subcritical-saturated": "#fbe3c6",
    "subcritical-unbounded": "#f6d3d3",
    "no-critical-wavenumber": "#e4e4e4",
}
_BRANCH_COLOURS = {"trivial": "0.25", "node": "tab:blue", "saddle": "tab:red"}
#: What each swept parameter is, for the x axis (all of them are dimensionless).
AXIS_NAMES = {
    "nu0": "area fraction ν0 (dimensionless)",
    "e": "restitution coefficient e (dimensionless)",
    "eps": "shear rate ε (dimensionless; e held fixed, so θ0(ν0, e) does not change)",
    "sigma": "linear growth rate σ (per unit reduced time τ)",
}
_BRANCH_LABEL = "branches"


def branch_axes(fig: Figure) -> Axes | None:
    """The panel of the steady |A|² branches in a figure of :func:`plot_sweep`.

    Args:
        fig: a figure returned by :func:`plot_sweep`.

    Returns:
        Its branch axes; None where the sweep has no finite steady amplitude (no panel).
    """
    return next((ax for ax in fig.axes if ax.get_label() == _BRANCH_LABEL), None)


def _dilate(mask: np.ndarray) -> np.ndarray:
    """The mask grown by one point each way, so that line pieces join their neighbours."""
    out = mask.copy()
    out[1:] |= mask[:-1]
    out[:-1] |= mask[1:]
    return out


def _class_background(ax: Axes, sweep: Sweep) -> None:
    x = sweep.x
    seen: set[str] = set()
    for label, a, b in sweep.class_intervals():
        i, j = int(np.searchsorted(x, a)), int(np.searchsorted(x, b))
        lo = 0.5 * (x[i - 1] + x[i]) if i > 0 else x[0]
        hi = 0.5 * (x[j] + x[j + 1]) if j + 1 < x.size else x[-1]
        ax.axvspan(
            lo,
            hi,
            color=CLASS_COLOURS.get(label, "0.9"),
            zorder=0,
            lw=0,
            label=None if label in seen else label,
        )
        seen.add(label)


def draw_branches(ax: Axes, sweep: Sweep) -> None:
    """Draw the steady |A|² branches of a sweep on ``ax`` (stable solid, unstable dashed).

    Stability is to homogeneous perturbations (as in :func:`tdgl.analysis.steady.classify`);
    where a homogeneously stable branch is unstable to Fourier modes (d̄ < 0) a magenta
    dotted line is drawn over it.

    Args:
        ax: the axes.
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep` (its ``x`` must be ascending).
    """
    x = sweep.x
    _class_background(ax, sweep)
    for j, name in enumerate(BRANCHES):
        y = sweep.amplitude2[:, j]
        exists = np.isfinite(y)
        if not np.any(exists):
            continue
        stable = sweep.stable[:, j] & exists
        unstable = exists & ~stable
        colour = _BRANCH_COLOURS[name]
        if np.any(stable):
            ys = np.where(_dilate(stable) & exists, y, np.nan)
            ax.plot(x, ys, "-", color=colour, lw=2, label=f"{name}, stable")
        if np.any(unstable):
            yu = np.where(_dilate(unstable) & exists, y, np.nan)
            ax.plot(x, yu, "--", color=colour, lw=1.5, label=f"{name}, unstable")
        modulational = stable & ~sweep.stable_fourier[:, j]
        if np.any(modulational):
            ym = np.where(modulational, y, np.nan)
            ax.plot(
                x, ym, ":", color="m", lw=2.5, label=f"{name}: unstable to ζ-modulation (d̄ < 0)"
            )
    for k, fold in enumerate(sweep.folds):
        label = f"fold at {SYMBOLS[sweep.parameter]} = {fold.x:.4g}" if k == 0 else None
        ax.plot([fold.x], [fold.amplitude2], "o", color="k", ms=7, label=label)
    positive = sweep.amplitude2[np.isfinite(sweep.amplitude2) & (sweep.amplitude2 > 0)]
    if (
        isinstance(sweep, GranularSweep)
        and positive.size
        and positive.max() > 1e3 * positive.min()
    ):
        _symlog_branches(ax, positive)
    ax.set_ylabel("steady |A|² (squared\namplitude, dimensionless)")
    ax.set_xlim(x[0], x[-1])


def _symlog_branches(ax: Axes, positive: np.ndarray) -> None:
    """|A|² over decades with A = 0 in view: symlog, linear below the smallest branch value.

    Ticks sit at 0 and at the decades from the threshold up only: a tick inside the narrow
    linear band would print over the tick at 0.
    """
    from matplotlib.ticker import FixedLocator, NullLocator

    threshold = float(positive.min())
    ax.set_yscale("symlog", linthresh=threshold)
    first, last = np.ceil(np.log10(threshold)), np.ceil(np.log10(positive.max()))
    ax.yaxis.set_major_locator(FixedLocator([0.0, *10.0 ** np.arange(first, last + 1)]))
    ax.yaxis.set_minor_locator(NullLocator())


def branch_legend(ax: Axes) -> None:
    """Put the legend of a branch panel outside the axes, on the right.

    Args:
        ax: the axes.
    """
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)


def _text_panel(ax: Axes, text: str, width: float) -> None:
    """``text`` unbroken in a panel without axes, its font shrunk until the lines fit ``width``."""
    longest = max(len(line) for line in text.splitlines())
    size = min(8.0, 0.95 * width * 72.0 / (0.6 * longest))  # a character is ≲ 0.6 em wide
    ax.set_axis_off()
    ax.text(0.0, 1.0, text, transform=ax.transAxes, ha="left", va="top", fontsize=size)


LOW_PERCENTILE = 5
"""The coefficient panel reaches down to the decade below this percentile of each curve's
magnitudes: the curves are shown whole except where they dive to 0 (at the onset)."""


def _coefficients(sweep: GranularSweep) -> tuple[str, list[tuple[np.ndarray, str, str]]]:
    """The y label and the curves of the coefficient panel.

    Where the layering mode is unstable somewhere: σ_c, β̄ and εγ̄, the coefficients of
    eq:red_TDGL3_layer as they multiply A, A|A|² and A|A|⁴. Where it is stable everywhere
    they are undefined, and r2, r4 of σ(q) = r2q² + r4q⁴ say why (r2 < 0 or r4 ≥ 0).
    """
    if np.any(sweep.unstable):
        beta, gamma, _ = (s.split(" ")[0] for s in coefficient_symbols(sweep))
        return "TDGL coefficient at q_c", [
            (sweep.sigma_c, "σ_c (growth rate at q_c: coefficient of A)", "k"),
            (sweep.beta, f"{beta} (coefficient of A|A|²)", "tab:blue"),
            (sweep.eps * sweep.gamma, f"ε{gamma} (coefficient of A|A|⁴)", "tab:green"),
        ]
    return "coefficient of the dispersion", [
        (sweep.r2, "r2 of σ(q) = r2q² + r4q⁴ (unstable needs r2 > 0)", "k"),
        (sweep.r4, "r4 (a maximum q_c needs r4 < 0)", "tab:purple"),
    ]


def _coefficient_panel(ax: Axes, sweep: GranularSweep) -> None:
    """The coefficients against the swept parameter: |value| on a log scale, dashed where < 0.

    A log scale of the magnitude keeps every curve smooth (no linear band about 0 with its
    kink) and shows coefficients that differ by decades; the sign is the line style.
    """
    ylabel, curves = _coefficients(sweep)
    x = sweep.x
    for values, label, colour in curves:
        for sign, style, suffix in ((1, "-", ""), (-1, "--", ", negative: |value|")):
            part = np.where(
                _dilate(sign * values > 0) & np.isfinite(values), np.abs(values), np.nan
            )
            if np.any(part > 0):
                ax.plot(x, part, style, color=colour, lw=1.5, label=label + suffix)
    ax.set_yscale("log")
    positive = [np.abs(v[np.isfinite(v) & (v != 0)]) for v, _, _ in curves]
    positive = [m for m in positive if m.size]
    if positive:
        top = max(m.max() for m in positive)
        low = min(np.percentile(m, LOW_PERCENTILE) for m in positive)
        ax.set_ylim(10.0 ** np.floor(np.log10(low)), 10.0 ** np.ceil(np.log10(top)))
    ax.set_ylabel(f"{ylabel}\n(magnitude, log scale;\ndashed where negative)")


def plot_sweep(sweep: Sweep, path: str | Path | None = None) -> tuple[Figure, str | None]:
    """The bifurcation diagram of a sweep, saved as PNG if ``path`` is given.

    Granular sweeps get two panels: the steady |A|² branches, and the coefficients σ_c, β̄,
    εγ̄ (:func:`_coefficient_panel`), with the onset σ_c = 0 marked in both; where no finite
    steady amplitude exists the branch panel is left out and the classes colour the
    coefficient panel. Generic sweeps get the branches with the hysteresis interval shaded and
    the jumps drawn as arrows. If no finite steady amplitude exists anywhere,
    :func:`~tdgl.analysis.report.nothing_to_show_message` is written in a text panel at the
    top (then the figure's first axes).

    Args:
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep`.
        path: where to save the PNG (not saved if None).

    Returns:
        ``(figure, message)``: the matplotlib figure and the nothing-to-show message (None
        when there is something to show). :func:`branch_axes` finds its branch panel.
    """
    granular = isinstance(sweep, GranularSweep)
    message = nothing_to_show_message(sweep)
    words = [message] if message is not None else []
    if granular:
        beta, gamma, _ = (s.split(" ")[0] for s in coefficient_symbols(sweep))
        words.append(
            f"σ_c, {beta}, {gamma} are undefined (left blank) where the layering mode is stable."
            if np.any(sweep.unstable)
            else f"No critical wave number anywhere in this sweep: σ_c, {beta}, {gamma} are "
            "undefined; the lower panel shows the dispersion's r2 and r4 instead."
        )
    text = "\n".join(words)
    branches = not granular or sweep.has_finite_amplitude
    heights = [3.2] * (int(branches) + int(granular))
    if text:
        heights.insert(0, 0.15 * (text.count("\n") + 1) + 0.1)
    fig = figures.new_figure(10.0, sum(heights) + 0.9)
    grid = iter(fig.add_gridspec(len(heights), 1, height_ratios=heights))
    if text:
        _text_panel(fig.add_subplot(next(grid)), text, fig.get_figwidth())
    plots = []
    if branches:
        ax = fig.add_subplot(next(grid), label=_BRANCH_LABEL)
        draw_branches(ax, sweep)
        if message is not None and np.nanmax(sweep.amplitude2) == 0:
            ax.set_ylim(-0.05, 1.0)
        plots.append(ax)
    name = SYMBOLS[sweep.parameter]
    if granular:
        coefficients = fig.add_subplot(next(grid), sharex=plots[0] if plots else None)
        if not branches:
            _class_background(coefficients, sweep)
        _coefficient_panel(coefficients, sweep)
        coefficients.set_xlim(sweep.x[0], sweep.x[-1])
        plots.append(coefficients)
        for k, onset in enumerate(sweep.onset()):
            for a in plots:
                label = f"onset σ_c = 0 at {name} = {onset:.5g}" if k == 0 else None
                a.axvline(onset, color="k", ls=":", lw=1, label=label)
        beta, gamma, d = (s.split(" ")[0] for s in coefficient_symbols(sweep))
        equation = f"∂τA = σ_c A + {d}∂ζ²A + {beta}A|A|² + ε{gamma}A|A|⁴"
        what = f"Granular layering TDGL {equation}: steady states and coefficients"
        point = (
            f"sweep of {name} at {fixed_parameters(sweep)}; "
            f"{figures.model_name(sweep.route)}; {figures.made_by()}"
        )
        for a in plots[:-1]:
            a.tick_params(labelbottom=False)
    else:
        _generic_decorations(plots[0], sweep)
        what = "Generic cubic-quintic TDGL ∂τA = σA + d∂ζ²A + βA|A|² + εγA|A|⁴: steady states"
        point = f"sweep of σ at {fixed_parameters(sweep)}; {figures.made_by()}"
    figures.title(fig, what, point)
    for a in plots:
        branch_legend(a)
    plots[-1].set_xlabel(AXIS_NAMES[sweep.parameter])
    if path is not None:
        figures.save(fig, path)
    return fig, message


def _generic_decorations(ax: Axes, sweep: GenericSweep) -> None:
    hysteresis = sweep.hysteresis
    if hysteresis is None:
        return
    lo, hi = hysteresis
    ax.axvspan(lo, hi, color="0.6", alpha=0.25, lw=0, zorder=1, label="hysteresis (bistable)")
    arrow: dict[str, Any] = {"arrowstyle": "->", "color": "0.2", "lw": 1}
    s_zero = -sweep.beta / (sweep.eps * sweep.gamma)
    if sweep.sigma.min() <= 0.0 <= sweep.sigma.max():
        ax.annotate("", (0.0, s_zero), (0.0, 0.0), arrowprops=arrow)
    if sweep.folds:
        fold = sweep.folds[0]
        ax.annotate("", (fold.x, 0.0), (fold.x, fold.amplitude2), arrowprops=arrow)


def plot_classification_map(cmap: ClassificationMap, path: str | Path | None = None) -> Figure:
    """The (e, ν0) plane coloured by class, with σ_c = 0, β̄ = 0 and γ̄ = 0 drawn.

    Args:
        cmap: a :class:`~tdgl.analysis.classification.ClassificationMap`.
        path: where to save the PNG (not saved if None).

    Returns:
        The matplotlib figure.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig = figures.new_figure(10.0, 5.5)
    ax = fig.add_subplot()
    labels = list(GRANULAR_CLASSES)
    index = np.vectorize(labels.index, otypes=[int])(cmap.classes)
    colours = ListedColormap([CLASS_COLOURS[c] for c in labels])
    ax.pcolormesh(
        cmap.nu0, cmap.e, index, cmap=colours, vmin=-0.5, vmax=len(labels) - 0.5, shading="nearest"
    )
    handles: list[Any] = [
        Patch(color=CLASS_COLOURS[c], label=c) for c in labels if np.any(cmap.classes == c)
    ]
    for values, points, style, label in (
        (cmap.r2, cmap.onset_line, "k-", "σ_c = 0 (onset)"),
        (cmap.beta, cmap.beta_zero_line, "b--", "β̄ = 0"),
        (cmap.gamma, cmap.gamma_zero_line, "g-.", "γ̄ = 0"),
    ):
        if points.size and cmap.e.size > 1 and cmap.nu0.size > 1:
            ax.contour(
                cmap.nu0,
                cmap.e,
                np.ma.masked_invalid(values),
                levels=[0.0],
                colors=style[0],
                linestyles=style[1:],
            )
            handles.append(Line2D([], [], color=style[0], ls=style[1:], label=label))
    ax.legend(handles=handles, loc="lower left", fontsize=7)
    ax.set_xlabel(AXIS_NAMES["nu0"])
    ax.set_ylabel(AXIS_NAMES["e"])
    figures.title(
        fig,
        "Classes of the granular layering TDGL in the (ν0, e) plane",
        f"ε = {cmap.eps:g}; {figures.model_name('analytic')}; {figures.made_by()}",
    )
    if path is not None:
        figures.save(fig, path)
    return fig
