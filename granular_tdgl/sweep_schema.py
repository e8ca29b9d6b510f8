"""Sweep files: a base scene, axes over dotted scene keys, and what each point keeps.

Schema (docs/sweeps.md)::

    kind = "scene"                        # or "particles" (granular_tdgl.sweep_kinds)
    scene = "granular_layering_1d.toml"   # a path relative to this file, or an inline table
    keep = "summary"                      # "summary" | "final" | "all"
    combine = "product"                   # or "zip" (all axes of equal length)
    retries = 2                           # re-runs of a point whose task raised or lost its worker
    max_points = 100000                   # refuse larger sweeps before starting
    plot = "tau_end"                      # the result drawn in sweep.png

    [axes]
    "model.nu0" = { start = 0.34, stop = 0.6, count = 8, spacing = "linear" }
    "initial.seed" = [0, 1, 2, 3]

The number of points is counted from the axis lengths (a grid axis is not built to count it)
and refused beyond ``max_points`` or the memory (:data:`POINT_BYTES` each) before anything
is listed.

Every point is the base scene with the axis values set. An axis naming a key or a value by
an old spelling (``"model.method"``) is translated, with a one-line notice
(:func:`granular_tdgl.scene.current`). Every axis value is checked against
the scene schema here, before any point runs (:func:`granular_tdgl.scene.check_value`: type,
choices, sign rules); a point whose values are each valid but together make an invalid scene
(ν0 = 0.75 for the granular model) is recorded as an "error" row when it runs
(:mod:`granular_tdgl.sweep`). What differs between the kinds of point (how a base is read, its
keys checked, a point run) is asked of the kind (:class:`~granular_tdgl.sweep_kinds.PointKind`).
This module is pure Python (tomllib, hashlib, json) plus numpy.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from foundation.memory import check_memory

from .scene import SceneError
from .sweep_kinds import KINDS, SCENE, PointKind

COMBINES = ("product", "zip")
SPACINGS = ("linear", "log")
MAX_POINTS = 100_000
POINT_BYTES = 512
"""Memory of one point while the sweep's points are listed (430 B measured at 10⁵ points:
its values, seed and index); a larger ``max_points`` is still bounded by the memory."""
_TOP = {"kind", "scene", "keep", "combine", "retries", "max_points", "plot", "axes", "name"}
VOLATILE = ("worker", "wall_time")
"""Columns that depend on where and how fast a point ran, not on the point."""


class SweepError(SceneError):
    """A sweep file value is missing, unknown or out of range; the message names the key."""


@dataclass(frozen=True)
class Point:
    """One run of a sweep.

    Args:
        index: position in the sweep (product order: the last axis varies fastest).
        values: the axis values, by dotted key.
        seed: the point's ``initial.seed`` (the axis value, or derived from the key).
    """

    index: int
    values: dict[str, Any]
    seed: int


@dataclass(frozen=True)
class Sweep:
    """A validated sweep.

    Args:
        name: label of the sweep.
        base: the base scene.
        axes: the values of every axis, by dotted key, in file order.
        keep: "summary" (the table row only), "final" (plus the last frame as ``final.npy``)
            or "all" (the point's ``run.h5`` and plots).
        combine: "product" or "zip".
        retries: how often a point's task is re-run after it raised or lost its worker.
        max_points: the largest number of points accepted.
        plot: the result column drawn in ``sweep.png``.
        kind: the kind of point (:mod:`granular_tdgl.sweep_kinds`): a scene's run, or a
            particle check.
    """

    name: str
    base: Any
    axes: dict[str, list[Any]]
    keep: str = "summary"
    combine: str = "product"
    retries: int = 2
    max_points: int = MAX_POINTS
    plot: str = "tau_end"
    kind: PointKind = SCENE

    @property
    def results(self) -> tuple[str, ...]:
        """tuple[str, ...]: the result columns of a row (the kind's)"""
        return self.kind.results

    @property
    def seed_key(self) -> str:
        """str: the dotted key of a point's seed (the kind's)"""
        return self.kind.seed_key

    @property
    def size(self) -> int:
        """int: the number of points (computed without listing them)"""
        lengths = [len(v) for v in self.axes.values()]
        return math.prod(lengths) if self.combine == "product" else lengths[0]

    @property
    def identity(self) -> str:
        """str: a hash of the base scene, the axes and how they combine"""
        what = [self.base.to_dict(), self.axes, self.combine]
        if self.kind is not SCENE:  # a scene sweep's hash is what it was before kinds
            what.append(self.kind.name)
        text = json.dumps(what, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def points(self) -> list[Point]:
        """Every point, in index order."""
        keys = list(self.axes)
        if self.combine == "zip":
            combos = zip(*self.axes.values(), strict=True)
        else:
            combos = _product([self.axes[k] for k in keys])
        section, key = self.seed_key.split(".")
        base_seed = self.base.to_dict()[section][key]
        points = []
        for index, combo in enumerate(combos):
            values = dict(zip(keys, combo, strict=True))
            seed = values.get(self.seed_key)
            if seed is None:
                seed = derived_seed(base_seed, point_key(values))
            points.append(Point(index, values, int(seed)))
        return points

    def scene_data(self, point: Point) -> dict[str, Any]:
        """The point's scene as plain data (validated where it runs, by the point's task)."""
        data = self.base.to_dict()
        section, key = self.seed_key.split(".")
        data[section][key] = point.seed
        for key, value in point.values.items():
            section, name = key.split(".")
            data[section][name] = copy.deepcopy(value)
        data["name"] = f"{self.name}[{point.index}]"
        return data


def point_key(values: dict[str, Any]) -> str:
    """The canonical text of a point's axis values."""
    return json.dumps(values, sort_keys=True)


def derived_seed(base_seed: int, key: str) -> int:
    """A point's seed from the base scene's seed and the point key (independent of workers)."""
    digest = int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "little")
    return int(np.random.SeedSequence([int(base_seed), digest]).generate_state(1)[0])


def _product(axes: list[list[Any]]) -> list[tuple[Any, ...]]:
    """The Cartesian product, last axis fastest."""
    combos: list[tuple[Any, ...]] = [()]
    for values in axes:
        combos = [(*c, v) for c in combos for v in values]
    return combos


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a TOML sweep file (the base scene path is relative to it)."""
    path = Path(path)
    if not path.is_file():
        msg = f"sweep file {str(path)!r} does not exist"
        raise SweepError(msg)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        msg = f"sweep file {str(path)!r} is not valid TOML: {err}"
        raise SweepError(msg) from None
    data.setdefault("name", path.stem)
    return sweep_from_dict(data, path.parent.resolve())


def sweep_from_dict(data: dict[str, Any], base_dir: Path | None = None) -> Sweep:
    """Build and validate a sweep from plain data (a parsed sweep file).

    Args:
        data: the sweep's tables.
        base_dir: the directory a ``scene`` path is relative to (default: the working one).
    """
    unknown = sorted(set(data) - _TOP)
    if unknown:
        msg = f"unknown sweep key {unknown[0]!r} (keys: {', '.join(sorted(_TOP))})"
        raise SweepError(msg)
    kind = KINDS[_choice("kind", data.get("kind", SCENE.name), tuple(KINDS))]
    base = _base_scene(kind, data.get("scene"), Path.cwd() if base_dir is None else base_dir)
    keep = _choice("keep", data.get("keep", "summary"), kind.keeps)
    combine = _choice("combine", data.get("combine", "product"), COMBINES)
    retries = _integer("retries", data.get("retries", 2), 0)
    max_points = _integer("max_points", data.get("max_points", MAX_POINTS), 1)
    axes = _axes(data.get("axes"), base, kind, combine, max_points)
    plot = data.get("plot", kind.plot)
    if plot not in kind.numeric:  # known before any point runs: refused here, not after the run
        msg = f"plot = {plot!r}: not a numeric result column; one of {', '.join(kind.numeric)}"
        raise SweepError(msg)
    name = str(data.get("name", "sweep"))
    return Sweep(name, base, axes, keep, combine, retries, max_points, plot, kind)


def _base_scene(kind: PointKind, value: Any, base_dir: Path) -> Any:
    """The base scene of the kind: a path relative to the sweep file, or an inline table."""
    if isinstance(value, str):
        path = Path(value)
        return kind.from_file(path if path.is_absolute() else base_dir / path)
    if isinstance(value, dict):
        data = {"base": str(base_dir), **value}
        return kind.from_dict(data)
    msg = f"scene = {value!r}: give a scene file path or an inline [scene] table"
    raise SweepError(msg)


def _choice(key: str, value: Any, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of ``choices``; else a SweepError naming the key."""
    if value not in choices:
        msg = f"{key} = {value!r}: must be one of {', '.join(repr(c) for c in choices)}"
        raise SweepError(msg)
    return value


def _integer(key: str, value: Any, low: int) -> int:
    """``value`` if it is an integer ≥ ``low``; else a SweepError naming the key."""
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        msg = f"{key} = {value!r}: must be an integer >= {low}"
        raise SweepError(msg)
    return value


def _axes(
    table: Any, base: Any, kind: PointKind, combine: str, max_points: int
) -> dict[str, list[Any]]:
    """Every axis as a list of values; keys must be existing dotted scene keys. The number of
    points is counted from the axis lengths and refused beyond ``max_points`` before any
    grid axis is built (a count of 10⁹ would need gigabytes)."""
    if not isinstance(table, dict) or not table:
        msg = '[axes] is missing or empty: give at least one axis, e.g. "model.nu0" = [0.4]'
        raise SweepError(msg)
    scene = base.to_dict()
    spelled = {kind.spell(key, None)[0]: spec for key, spec in table.items()}  # today's spelling
    if len(spelled) < len(table):
        msg = f"[axes] names one key twice, by its old and its new spelling: {', '.join(table)}"
        raise SweepError(msg)
    table = spelled
    lengths: dict[str, int] = {}
    for key, spec in table.items():
        section, _, name = key.partition(".")
        if not isinstance(scene.get(section), dict) or name not in scene[section]:
            sections = ", ".join(k for k, v in scene.items() if isinstance(v, dict))
            msg = (
                f"axis {key!r}: not a {kind.name} key; give 'section.key' with a section "
                f"among {sections} and a key of that section ({kind.docs})"
            )
            raise SweepError(msg)
        lengths[key] = _axis_length(key, spec)
    if combine == "zip" and len(set(lengths.values())) > 1:
        msg = f"combine = 'zip' needs axes of equal length, got {lengths}"
        raise SweepError(msg)
    size = math.prod(lengths.values()) if combine == "product" else next(iter(lengths.values()))
    if size > max_points:
        how = (
            f"product of the axis lengths {' × '.join(str(n) for n in lengths.values())}"
            if combine == "product"
            else f"zipped axes of length {size}"
        )
        msg = (
            f"the sweep has {size} points ({how}), more than max_points = {max_points}; "
            "shrink the axes or raise max_points"
        )
        raise SweepError(msg)
    try:
        check_memory("sweep points", size, POINT_BYTES * size, advice="shrink the axes")
    except ValueError as err:
        raise SweepError(str(err)) from None
    axes = {
        key: [kind.spell(key, value)[1] for value in _axis_values(key, spec)]
        for key, spec in table.items()
    }
    for key, values in axes.items():
        for i, value in enumerate(values):
            try:
                kind.check_value(key, value)
            except SceneError as err:
                msg = f"axis {key!r}, value {i} ({value!r}): {err}"
                raise SweepError(msg) from None
    return axes


def _axis_length(key: str, spec: Any) -> int:
    """The number of values of one axis (its spec checked), without building them."""
    if isinstance(spec, list):
        if not spec:
            msg = f"axis {key!r} is empty: give at least one value"
            raise SweepError(msg)
        return len(spec)
    if not isinstance(spec, dict):
        msg = f"axis {key!r} = {spec!r}: give a list of values or {{start, stop, count}}"
        raise SweepError(msg)
    unknown = sorted(set(spec) - {"start", "stop", "count", "spacing"})
    if unknown:
        msg = f"axis {key!r}: unknown key {unknown[0]!r} (start, stop, count, spacing)"
        raise SweepError(msg)
    missing = [k for k in ("start", "stop", "count") if k not in spec]
    if missing:
        msg = f"axis {key!r}: {missing[0]!r} is missing (start, stop, count are required)"
        raise SweepError(msg)
    count = spec["count"]
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        msg = f"axis {key!r}: count = {count!r} must be an integer >= 1 (0 would be empty)"
        raise SweepError(msg)
    return count


def _axis_values(key: str, spec: Any) -> list[Any]:
    """The values of one axis (its length already checked by :func:`_axis_length`): an
    explicit list, or {start, stop, count, spacing}."""
    if isinstance(spec, list):
        return spec
    start, stop, count = spec["start"], spec["stop"], spec["count"]
    for name, value in (("start", start), ("stop", stop)):
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            msg = f"axis {key!r}: {name} = {value!r} must be a finite number"
            raise SweepError(msg)
    spacing = spec.get("spacing", "linear")
    if spacing not in SPACINGS:
        msg = f"axis {key!r}: spacing = {spacing!r} must be 'linear' or 'log'"
        raise SweepError(msg)
    if spacing == "log":
        if not (start > 0 and stop > 0):
            msg = f"axis {key!r}: log spacing needs start > 0 and stop > 0, got {start}, {stop}"
            raise SweepError(msg)
        return [_tidy(v) for v in np.geomspace(start, stop, count)]
    return [_tidy(v) for v in np.linspace(start, stop, count)]


def _tidy(value: float) -> float:
    """A grid value rounded to 12 significant digits (0.36, not 0.36000000000000004)."""
    return float(f"{value:.12g}")
