"""The shearing-box scene: ``equation.kind = "shearing-box"``, run by
:class:`granular_tdgl.box_job.BoxJob`; its ``[box]`` section and its rules."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from .base import Scene
from .sections import Equation, SceneError

MIN_BOX_POINTS_PER_WAVELENGTH = 8
"""The shearing box must have at least this many points per critical wavelength along y (the
DNS resolves the carrier itself, and the 2/3 rule keeps a third of the modes for its
harmonics)."""


@dataclass(frozen=True)
class Box:
    """Options of the shearing-box DNS (docs/scenes.md).

    Args:
        scheme: the Rosenbrock–W method (:data:`hydro.rosenbrock.TABLEAUS`).
        atol: absolute tolerance per mode, in the fields' natural scales (``solver.tolerance``
            is the relative one).
        dissipation: "paper" (D_χ = ε², the paper's convention) or "literal" (1 − e²).
        dealias: the fraction of the largest wave number kept (the 2/3 rule).
    """

    scheme: str = "ROS34PW2"
    atol: float = 1e-12
    dissipation: str = "paper"
    dealias: float = 2.0 / 3.0


@dataclass(frozen=True)
class BoxScene(Scene):
    """A scene running the hydrodynamics in a Lees–Edwards box (no TDGL is solved)."""

    is_box: ClassVar[bool] = True
    FOREIGN: ClassVar[str] = (
        "{key} = {value!r} applies to the TDGL; equation.kind = 'shearing-box' does not use it "
        "(leave it out)"
    )

    equation: Equation = field(default_factory=lambda: Equation("shearing-box"))
    box: Box = field(default_factory=Box)

    def check(self) -> None:
        """The rules of a shearing-box scene: granular, an even grid, frames on whole remaps."""
        m, dom, t = self.model, self.domain, self.time
        if m.kind != "granular":
            msg = (
                "equation.kind = 'shearing-box' simulates the granular hydrodynamics: it needs "
                f"model.kind = 'granular', got {m.kind!r}"
            )
            raise SceneError(msg)
        for axis, (n, least) in enumerate(zip(dom.points, (2, 8), strict=True)):
            if n % 2 or n < least:
                msg = (
                    f"domain.points[{axis}] = {n} must be even and >= {least} for the shearing box"
                )
                raise SceneError(msg)
        if dom.unit == "critical_wavelength":
            count = dom.length[1]
            if abs(count - round(count)) > 1e-9 * count or round(count) < 1:
                msg = (
                    f"domain.length[1] = {count!r} must be a whole number of critical "
                    "wavelengths for the shearing box (the carrier must be periodic across the "
                    "flow)"
                )
                raise SceneError(msg)
            per = dom.points[1] / round(count)
            if per < MIN_BOX_POINTS_PER_WAVELENGTH:
                msg = (
                    f"domain.points[1] = {dom.points[1]} gives {per:.3g} points per critical "
                    "wavelength; the shearing box needs at least "
                    f"{MIN_BOX_POINTS_PER_WAVELENGTH}"
                )
                raise SceneError(msg)
        period = remap_period(self)
        spans = (("time.interval", t.interval), ("time.end - time.start", t.end - t.start))
        for key, span in spans:
            ratio = span / period
            if abs(ratio - round(ratio)) > 1e-9 * max(ratio, 1.0) or round(ratio) < 1:
                msg = (
                    f"{key} = {span!r} must be a whole multiple of the remap period "
                    f"ε L_ξ/L_ζ = {period:.6g} (the box's frames are written where its "
                    "laboratory and sheared grids coincide): e.g. "
                    f"{max(1, round(ratio)) * period:.6g}"
                )
                raise SceneError(msg)


def remap_period(scene: Scene) -> float:
    """τ between the times the shearing box's laboratory and sheared grids coincide: the box is
    sheared by one length L_x in t = L_x/(εL_y), i.e. τ = ε²t = ε L_ξ/L_ζ (any length unit)."""
    length = scene.domain.length
    return scene.model.eps * length[0] / length[1]
