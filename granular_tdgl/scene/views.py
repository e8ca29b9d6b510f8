"""What is read off a scene: its parameter point in words, its differences from another, its
quick version, and the built-in default scene."""

from __future__ import annotations

import dataclasses
from typing import Any

from tdgl.analysis.figures import granular_point, model_name

from .base import Scene, flat, initial_path
from .box import MIN_BOX_POINTS_PER_WAVELENGTH
from .sections import Initial
from .tdgl import TDGLScene

QUICK_POINTS = 32
"""Quick mode: at most this many points per axis (lengths shrink with the points)."""
QUICK_INTERVALS = 2
"""Quick mode: the run ends after this many output intervals."""


def default_scene() -> Scene:
    """The built-in scene: granular hybrid 2D, ν0 = 0.4, e = 0.99, ε = 0.01, seeded noise.

    The noise is correlated along ξ over a quarter of the domain (white along ζ). The run
    starts at τ = 0.80, where its ξ-terms are dropped (d̄1, d̄2 have decayed: docs/scenes.md,
    "The default scene"), so no coupling along ξ ever acts: the undulation of the layers
    (bands of ν along y) along the flow is that of the initial noise, amplified row by row,
    not a structure the dynamics selects. The run goes on to the validity bound
    (:class:`~granular_tdgl.scene.sections.Stop`).
    """
    return TDGLScene(initial=Initial(correlation=(2.5, 0.0)))


def parameter_point(scene: Scene, swept: dict[str, str] | None = None) -> str:
    """The model and its parameters in one line, for figure titles and reports.

    ``swept`` maps a dotted model key (``"model.nu0"``) to the text shown instead of its
    value (the swept range), so that a sweep's title does not name one value of its axis.
    """
    m, swept = scene.model, swept or {}

    def show(key: str, number: float) -> str:
        return swept.get(f"model.{key}", f"{number:.4g}")

    if scene.is_box:
        kind = "shearing-box DNS of the paper's eqs. (1)–(3)"
        return (
            f"granular shear flow {granular_point(m.e, m.nu0, m.eps)} ({m.closure.label}): {kind}"
        )
    kind = f"{scene.equation.kind} {scene.equation.order} TDGL"
    if m.kind == "granular":
        point = granular_point(show("e", m.e), show("nu0", m.nu0), show("eps", m.eps))
        closure = m.closure.label
        if {"model.g", "model.transport"} & swept.keys():
            g, transport = swept.get("model.g", m.g), swept.get("model.transport", m.transport)
            closure = f"g = {g}, transport = {transport}"
        model = model_name(m.route)
        return f"granular shear flow {point} ({closure}): {kind}, {model}"
    quintic = (
        f"γ = {show('gamma', m.gamma)}, ε = {show('eps', m.eps)}"
        if {"model.gamma", "model.eps"} & swept.keys()
        else f"εγ = {m.eps * m.gamma:.4g}"
    )
    terms = f"σ = {show('sigma', m.sigma)}, d = {show('d', m.d)}, β = {show('beta', m.beta)}"
    return f"generic model {terms}, {quintic}: {kind}"


def differences(a: Scene, b: Scene) -> list[str]:
    """The dotted keys whose values differ between what two scenes compute.

    The scene's name, its folder (``base``) and ``output.directory`` do not count: a copy of a
    scene under another name or folder is the same scene; an initial file counts by its
    resolved path.
    """
    flat_a, flat_b = _content(a), _content(b)
    return sorted(k for k in flat_a.keys() | flat_b.keys() if flat_a.get(k) != flat_b.get(k))


def _content(scene: Scene) -> dict[str, Any]:
    """The scene as {dotted key: value}, without what does not change the computation."""
    content = flat(scene)
    content.pop("output.directory", None)
    if scene.initial.kind == "file":
        content["initial.path"] = str(initial_path(scene).resolve())
    return content


def quick(scene: Scene) -> Scene:
    """The scene in quick mode: at most :data:`QUICK_POINTS` points per axis (lengths scaled
    with them, so the grid spacing and its checks are unchanged) and
    :data:`QUICK_INTERVALS` output intervals. A file initial condition keeps its grid. The
    shearing box keeps its lengths (its remap period and carrier) and halves its points, to
    no fewer than 16 along x and :data:`MIN_BOX_POINTS_PER_WAVELENGTH` per wavelength along y."""
    if scene.is_box:
        dom = scene.domain
        per = (
            MIN_BOX_POINTS_PER_WAVELENGTH * round(dom.length[1])
            if dom.unit == "critical_wavelength"
            else dom.points[1]
        )
        nx, ny = dom.points
        points, length = (min(nx, max(16, nx // 2)), min(ny, max(per, ny // 2))), dom.length
    elif scene.initial.kind == "file":
        points, length = scene.domain.points, scene.domain.length
    else:
        points = tuple(min(n, QUICK_POINTS) for n in scene.domain.points)
        length = tuple(
            L * p / n
            for L, p, n in zip(scene.domain.length, points, scene.domain.points, strict=True)
        )
    t = scene.time
    end = min(t.end, t.start + QUICK_INTERVALS * t.interval)
    return dataclasses.replace(
        scene,
        domain=dataclasses.replace(scene.domain, points=points, length=length),
        time=dataclasses.replace(t, end=end),
    )
