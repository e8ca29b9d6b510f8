"""The kinds of point a sweep can run: what each brings to the one sweep engine.

A sweep file's ``kind`` (default ``"scene"``) chooses a :class:`PointKind`; the engine
(:mod:`granular_tdgl.sweep`), the table (:mod:`granular_tdgl.sweep_table`) and the plot
(:mod:`granular_tdgl.sweep_plot`) ask it, and nothing else, what differs between kinds:

* ``"scene"``: a ``granular-tdgl run`` of a scene (docs/scenes.md) — a TDGL or a
  shearing-box run; the task is :func:`granular_tdgl.sweep_point.run_point`.
* ``"particles"``: a ``granular-tdgl particles`` base-state check of grains in uniform shear
  (docs/particles.md; the optional ``[particles]`` extra); the task is
  :func:`granular_tdgl.grains.point.run_point`.

A base of either kind is plain data by sections (``to_dict()``: ``{"model": {...}, ...}``), so
that axes name dotted keys ``section.key`` and a point's data is the base's with the axis
values set, whatever the kind.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import sweep_point
from .grains import point as particle_point
from .scene import check_value, current, load_scene, parameter_point, scene_from_dict

TEXT = ("status", "stop", "error", "worker", "verdict", "uniform", "converged")
"""Result columns that are not numbers (never plotted)."""


@dataclass(frozen=True)
class PointKind:
    """What one kind of sweep point brings to the sweep engine.

    Args:
        name: the sweep file's ``kind``.
        docs: where its keys are documented (named in the errors).
        results: the result columns of a row (``status``, ``error``, ``worker`` and
            ``wall_time`` among them).
        plot: the result drawn in ``sweep.png`` by default.
        keeps: the values of ``keep`` it honours.
        seed_key: the dotted key of its seed.
        from_file: the base read from a TOML file.
        from_dict: the base from plain data (an inline table, or ``to_dict()``).
        spell: a dotted key and value in today's spelling.
        check_value: one axis value checked (a ``SceneError`` naming the key), before any
            point runs.
        task: the Dask task of a point: (data, keep, directory) → its row.
        point_bytes: the disk one point's ``keep`` needs, from the sweep
            (:class:`~granular_tdgl.sweep_schema.Sweep`).
        title: the parameter point of the base, the swept keys shown by their range.
        require: refuses, in one line, a sweep whose extra is missing (before it starts).
        capped: the ``status`` of a run that reached the end of its span rather than a result
            of its own (drawn as capped in ``sweep.png``; "" for none).
    """

    name: str
    docs: str
    results: tuple[str, ...]
    plot: str
    keeps: tuple[str, ...]
    seed_key: str
    from_file: Callable[[Path], Any]
    from_dict: Callable[[dict[str, Any]], Any]
    spell: Callable[[str, Any], tuple[str, Any]]
    check_value: Callable[[str, Any], Any]
    task: Callable[[dict[str, Any], str, str], dict[str, Any]]
    point_bytes: Callable[[Any], int]
    title: Callable[[Any, dict[str, str]], str]
    require: Callable[[], None]
    capped: str = ""

    @property
    def numeric(self) -> tuple[str, ...]:
        """tuple[str, ...]: the numeric result columns, which ``plot`` may name"""
        return tuple(r for r in self.results if r not in TEXT)


def scene_point_bytes(spec: Any) -> int:
    """Disk a scene's point needs for its ``keep`` (its table row included), from the largest
    grid: 16 bytes per grid point and frame."""
    grids = spec.axes.get("domain.points", [spec.base.domain.points])
    cells = max(math.prod(points) for points in grids)
    frame = 16 * cells
    if spec.keep == "summary":
        return 512
    if spec.keep == "final":
        return frame + 1024
    t = spec.base.time
    frames = math.ceil((t.end - t.start) / t.interval) + 1
    return frames * frame + 500_000  # plus the PNG plots


def _as_given(key: str, value: Any) -> tuple[str, Any]:
    """A particle point's keys have no old spellings."""
    return key, value


def _nothing() -> None:
    """The scene kind needs no extra beyond the sweep's own."""


SCENE = PointKind(
    name="scene",
    docs="docs/scenes.md",
    results=sweep_point.RESULTS,
    plot="tau_end",
    keeps=("summary", "final", "all"),
    seed_key="initial.seed",
    from_file=load_scene,
    from_dict=scene_from_dict,
    spell=current,
    check_value=check_value,
    task=sweep_point.run_point,
    point_bytes=scene_point_bytes,
    title=parameter_point,
    require=_nothing,
    capped="complete",
)
PARTICLES = PointKind(
    name="particles",
    docs="docs/particles.md",
    results=particle_point.RESULTS,
    plot="temperature",
    keeps=("summary", "all"),
    seed_key="initial.seed",
    from_file=particle_point.load,
    from_dict=particle_point.from_dict,
    spell=_as_given,
    check_value=particle_point.check_value,
    task=particle_point.run_point,
    point_bytes=particle_point.point_bytes,
    title=particle_point.title,
    require=particle_point.require,
)
KINDS = {kind.name: kind for kind in (SCENE, PARTICLES)}
"""Every kind of point, by the sweep file's ``kind``."""
