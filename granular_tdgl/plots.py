"""PNG plots of a run: |Ā| and arg Ā, the reconstructed area fraction ν(x, y), max|Ā|(τ).

The conventions (title with the parameter point and model, plain tick labels, labelled colour
bars, marked stops and caps) are those of :mod:`tdgl.analysis.figures`. Axes: ξ = εx and
ζ = εy are the long scales of eq:long_scales_d (scaled lengths), x and y are in particle
diameters, τ = ε²t is the scaled time. 2D panels keep the domain's aspect ratio and the
figure is shaped to it (no empty bands; the two panels of a domain wider than tall one above
the other); the area fraction is drawn as its deviation δν = ν − ν0 (ν itself differs from
ν0 only in the sixth digit early in a run); the phase is drawn only where |Ā| is well above
round-off.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from tdgl.analysis import figures

from .reconstruct import AreaFraction, refined_centres

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PHASE_FLOOR = 1e-6
"""arg Ā is drawn only where |Ā| exceeds this fraction of max|Ā| (elsewhere it is round-off)."""

XI = "ξ = εx (scaled length along the flow)"
ZETA = "ζ = εy (scaled length across the flow)"
X = "x (particle diameters, along the flow)"
Y = "y (particle diameters, across the flow)"
AMPLITUDE = "|Ā| (scaled amplitude, the paper's eq. (50))"
PHASE = "arg Ā (rad)"


IMAGE_BOX = (5.0, 6.5)
"""Largest width and height (inches) of one image panel."""
MARGIN = (3.6, 1.2)
"""Inches first given beside an image panel (labels, colour bar) and below it; the figure is
then trimmed to what they take (:func:`tdgl.analysis.figures.fit_images`)."""


def _image_figure(aspect: float, panels: int) -> tuple[Figure, str, bool]:
    """A figure for ``panels`` images of a domain with height/width ``aspect``: side by side,
    or one above the other when the domain is wider than tall (a row of wide panels would be
    a strip); and whether they are stacked.

    The image box keeps the aspect ratio (so the figure has no empty bands) unless it is more
    extreme than 1:4; then the panels are boxes of their own shape ("auto").
    """
    width, height = IMAGE_BOX
    fixed = 0.25 <= aspect <= 4.0
    if fixed:
        width, height = (
            (width, width * aspect) if width * aspect <= height else (height / aspect, height)
        )
    stacked = panels > 1 and aspect < 1.0
    rows, columns = (panels, 1) if stacked else (1, panels)
    size = (columns * (width + MARGIN[0]), rows * (height + MARGIN[1]))
    return figures.new_figure(*size), "equal" if fixed else "auto", stacked


def plot_amplitude(
    data: np.ndarray,
    lengths: tuple[float, ...],
    tau: float,
    point: str,
    path: Path,
    bound: tuple[float, str] = (np.inf, ""),
    what: str | None = None,
) -> Path:
    """|Ā| and arg Ā of one frame (1D: against ζ; 2D: images over (ξ, ζ), flow along ξ).

    In 1D the stop bound ``(amplitude, reason)`` of the run is drawn on the |Ā| panel;
    ``what`` replaces the title's first line (default: the last frame of a TDGL run).
    """
    magnitude = np.abs(data)
    phase = np.where(magnitude > PHASE_FLOOR * magnitude.max(), np.angle(data), np.nan)
    what = what or f"amplitude Ā of the last frame, τ = {tau:.6g}"
    if data.ndim == 1:
        fig = figures.new_figure(11, 4.2)
        zeta = refined_centres(data.shape[0], lengths[0], 1)
        left, right = fig.subplots(1, 2)
        left.plot(zeta, magnitude, label="|Ā|")
        top = float(magnitude.max())
        figures.mark_level(left, bound[0], f"stop at |Ā| = {bound[0]:.4g}: {bound[1]}", top)
        figures.legend_below(fig, left, columns=1)
        right.plot(zeta, phase)
        for ax, label in ((left, AMPLITUDE), (right, PHASE)):
            ax.set(xlabel=ZETA, ylabel=label)
    else:
        fig, aspect, stacked = _image_figure(lengths[1] / lengths[0], 2)
        extent = (0, lengths[0], 0, lengths[1])
        panels = (
            (magnitude, AMPLITUDE, {"cmap": "viridis"}),
            (phase, PHASE, {"cmap": "twilight", "vmin": -np.pi, "vmax": np.pi}),  # cyclic
        )
        images = fig.subplots(2, 1) if stacked else fig.subplots(1, 2)
        for ax, (values, label, colours) in zip(images, panels, strict=True):
            image = ax.imshow(values.T, origin="lower", extent=extent, aspect=aspect, **colours)
            ax.set(xlabel=XI, ylabel=ZETA)
            figures.colorbar(fig, image, ax, label)
        figures.fit_images(fig, list(images), column=stacked)
    figures.title(fig, what, point)
    return figures.save(fig, path, dpi=100)


def plot_area_fraction(
    field: AreaFraction, nu0: float, tau: float, point: str, path: Path, what: str | None = None
) -> Path:
    """δν(x, y) = ν − ν0 = 2ε^{1/2} Re(Ā ν_qc e^{i q_c ζ}) against x = ξ/ε, y = ζ/ε (or the
    DNS's δν, titled ``what``)."""
    y = field.zeta / field.eps
    delta = field.nu - nu0
    label = f"δν = ν − ν0 (area fraction, ν0 = {nu0:g})"
    what = what or f"reconstructed area fraction at τ = {tau:.6g}"
    if field.xi is None:
        fig = figures.new_figure(9, 4.5)
        ax = fig.subplots()
        ax.plot(y, delta)
        ax.set(xlabel=Y, ylabel=label)
    else:
        x = field.xi / field.eps
        dx, dy = x[1] - x[0], y[1] - y[0]  # cell centres of a regular grid: an image
        extent = (x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2)
        fig, aspect, _ = _image_figure((extent[3] - extent[2]) / (extent[1] - extent[0]), 1)
        ax = fig.subplots()
        top = float(np.abs(delta).max()) or 1.0
        colours = {"cmap": "RdBu_r", "vmin": -top, "vmax": top, "interpolation": "nearest"}
        image = ax.imshow(delta.T, origin="lower", extent=extent, aspect=aspect, **colours)
        ax.set(xlabel=X, ylabel=Y)
        figures.colorbar(fig, image, ax, label)
        figures.fit_images(fig, [ax])
        what += ": layers are bands along the flow, red denser, blue more dilute"
    figures.title(fig, what, point)
    return figures.save(fig, path, dpi=100)


def plot_history(
    times: np.ndarray,
    max_amplitude: np.ndarray,
    bound: float,
    reason: str,
    point: str,
    path: Path,
    end: float = np.inf,
) -> Path:
    """max|Ā| at each stored frame, with the amplitude at which the run stops and τ = ``end``.

    The stop line is drawn unless it lies :data:`~tdgl.analysis.figures.FAR` times above the
    data (then the legend names it), so that a far bound (1e6 for a saturating model) does
    not squash the curve; the cap ``time.end`` is drawn where the run reached it.
    """
    fig = figures.new_figure(7.5, 4.8)
    ax = fig.subplots()
    ax.semilogy(times, max_amplitude, "o-", ms=3, label="max|Ā| of each frame")
    top = float(np.nanmax(max_amplitude))
    figures.mark_level(ax, bound, f"stop at max|Ā| = {bound:.4g}: {reason}", top)
    if np.isfinite(end) and times[-1] >= end:
        figures.mark_time(ax, end, f"time.end = {end:g}: the run's span ends here")
    ax.set(xlabel="τ = ε²t (scaled time)", ylabel="max|Ā| over the domain (scaled amplitude)")
    figures.legend_below(fig, ax, columns=1)
    figures.title(fig, "growth of the amplitude: max|Ā| per stored frame", point)
    return figures.save(fig, path, dpi=100)
