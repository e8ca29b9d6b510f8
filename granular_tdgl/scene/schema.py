"""Reading a scene: the kind chosen by ``equation.kind``, every value checked, old spellings
translated.

Every key is optional except where the chosen kind needs it (docs/scenes.md). Loading
validates every value and fails with :class:`SceneError` naming the key
(``domain.points[1]``); unknown keys are errors, not ignored. A key only the other kind of
scene uses is accepted at its default (a stored scene lists every key) and refused otherwise,
naming the key (:attr:`Scene.FOREIGN`). Pure Python (tomllib, math): checks that need the
coefficients (the grid against the diffusion length) live in :mod:`granular_tdgl.problem`.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path
from typing import Any

from coefficients.closure import TRANSPORTS
from coefficients.hydrodynamics import DISSIPATIONS
from coefficients.radial import RADIAL_DISTRIBUTIONS
from foundation.renames import renamed

from .base import Scene, initial_path
from .box import BoxScene
from .sections import Model, SceneError
from .tdgl import TDGLScene

KINDS: dict[str, type[Scene]] = {
    "layering": TDGLScene,
    "hybrid": TDGLScene,
    "shearing-box": BoxScene,
}
"""The scene class of every ``equation.kind``."""
SECTIONS = tuple(dict.fromkeys([*TDGLScene.sections(), *BoxScene.sections()]))
"""Every section name, of any kind of scene."""
RENAMED_KEYS = {
    "model.method": "model.route",
    "solver.method": "solver.scheme",
    "box.method": "box.scheme",
}
"""Old spellings of scene keys, and their names now."""
RENAMED_VALUES = {"model.route": {"dns": "hydro-reduction"}}
"""Old spellings of text values, by key."""

_CHOICES = {
    "model.kind": ("granular", "coefficients"),
    "model.route": ("analytic", "numeric", "integrated", "hydro-reduction"),
    "model.g": tuple(RADIAL_DISTRIBUTIONS),
    "model.transport": TRANSPORTS,
    "equation.kind": tuple(KINDS),
    "equation.order": ("cubic", "cubic-quintic"),
    "equation.illposed": ("start-after", "refuse", "allow"),
    "domain.unit": ("zeta", "critical_wavelength"),
    "initial.kind": ("noise", "plane_wave", "bump", "file", "layer"),
    "solver.symbols": ("spectral", "stencil"),
    "box.dissipation": DISSIPATIONS,
}
_POSITIVE = {
    "model.eps",
    "model.q",
    "model.q_c",
    "domain.length",
    "domain.points",
    "initial.width",
    "time.interval",
    "time.dt",
    "solver.tolerance",
    "solver.amplitude_bound",
    "solver.hybrid_tol",
    "output.points_per_wavelength",
    "box.atol",
    "box.dealias",
}
_NON_NEGATIVE = {
    "initial.amplitude",
    "initial.correlation",
    "initial.seed",
    "stop.validity",
    "stop.max_amplitude",
    "stop.steady",
    "time.start",
}


def _choices(key: str) -> tuple[str, ...] | None:
    """The values a text key may take (None: any); the schemes from their registries
    (imported only then: the solver's import is not paid by every scene)."""
    if key == "solver.scheme":
        from tdgl.core.stepping import scheme_names

        return scheme_names()
    if key == "box.scheme":
        from hydro.rosenbrock import TABLEAUS

        return tuple(TABLEAUS)
    return _CHOICES.get(key)


def current(key: str, value: Any) -> tuple[str, Any]:
    """A dotted key and its value in today's spelling; an old one says so once
    (:func:`foundation.renames.renamed`)."""
    if key in RENAMED_KEYS:
        renamed(key, RENAMED_KEYS[key], stacklevel=4)
        key = RENAMED_KEYS[key]
    values = RENAMED_VALUES.get(key, {})
    if isinstance(value, str) and value in values:
        renamed(value, values[value], stacklevel=4)
        value = values[value]
    return key, value


def _current_table(section: str, table: dict[str, Any]) -> dict[str, Any]:
    """A section's table in today's spelling (an old key given beside its new one is refused)."""
    out: dict[str, Any] = {}
    for name, value in table.items():
        key, value = current(f"{section}.{name}", value)
        new = key.partition(".")[2]
        if new != name and new in table:
            msg = f"{section}.{name} and {key} are both given: {section}.{name} is now {key}"
            raise SceneError(msg)
        out[new] = value
    return out


def load_scene(path: str | Path) -> Scene:
    """Read and validate a TOML scene file.

    Args:
        path: the file.

    Returns:
        The scene, with ``base`` set to the file's directory.
    """
    path = Path(path)
    if path.is_dir():
        msg = f"scene file {str(path)!r} is a directory, not a TOML scene file"
        raise SceneError(msg)
    if not path.is_file():
        msg = f"scene file {str(path)!r} does not exist"
        raise SceneError(msg)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as err:
        msg = f"scene file {str(path)!r} is not UTF-8 text (byte {err.start}): not a TOML scene"
        raise SceneError(msg) from None
    except tomllib.TOMLDecodeError as err:
        msg = f"scene file {str(path)!r} is not valid TOML: {err}"
        raise SceneError(msg) from None
    except OSError as err:
        msg = f"scene file {str(path)!r} cannot be read: {err.strerror or err}"
        raise SceneError(msg) from None
    data.setdefault("name", path.stem)
    data.setdefault("base", str(path.parent.resolve()))
    return scene_from_dict(data)


def scene_from_dict(data: dict[str, Any]) -> Scene:
    """Build and validate a scene from plain data (a parsed TOML file or ``to_dict()``).

    Args:
        data: tables keyed by section name, and optionally ``name`` and ``base``.

    Returns:
        The validated scene, of the class its ``equation.kind`` chooses (:data:`KINDS`).
    """
    unknown = sorted(set(data) - {*SECTIONS, "name", "base"})
    if unknown:
        msg = f"unknown key {unknown[0]!r} (sections: {', '.join(SECTIONS)})"
        raise SceneError(msg)
    tables = {}
    for name in SECTIONS:
        table = data.get(name, {})
        if not isinstance(table, dict):
            msg = f"{name} must be a table, got {table!r}"
            raise SceneError(msg)
        tables[name] = _current_table(name, table)
    kind = _value("equation.kind", tables["equation"].get("kind", "hybrid"), "")
    cls = KINDS[kind]
    own, other = cls.sections(), _other_sections(cls)
    sections = {
        name: _section(cls, name, own.get(name), other.get(name), tables[name])
        for name in SECTIONS
    }
    scene = cls(
        name=_text("name", data.get("name", "scene")),
        base=_text("base", data.get("base", ".")),
        **{name: section for name, section in sections.items() if name in own},
    )
    _check_common(scene)
    scene.check()
    _check_initial(scene)
    return scene


def _other_sections(cls: type[Scene]) -> dict[str, type]:
    """The sections of the kinds of scene other than ``cls``, merged."""
    merged: dict[str, type] = {}
    for other in dict.fromkeys(KINDS.values()):
        if other is not cls:
            merged.update(other.sections())
    return merged


def check_value(key: str, value: Any) -> Any:
    """One value of a dotted scene key (of any kind of scene) checked against the schema
    alone: its type, its choices and its sign rule (not the rules involving other keys, such
    as the granular range of ν0, which :func:`scene_from_dict` checks on the whole scene).

    Args:
        key: ``section.name``, an existing scene key, in today's spelling.
        value: the value, as read from TOML.

    Returns:
        The value as the scene stores it (tuples for lists).

    Raises:
        SceneError: naming the key, the value and what is allowed.
    """
    section, _, name = key.partition(".")
    for cls in dict.fromkeys(KINDS.values()):
        table = cls.sections().get(section)
        if table is not None and name in {f.name for f in dataclasses.fields(table)}:
            return _value(key, value, getattr(table(), name))
    msg = f"unknown key {key!r} (sections: {', '.join(SECTIONS)})"
    raise SceneError(msg)


def _section(
    scene: type[Scene], name: str, own: type | None, other: type | None, table: dict[str, Any]
) -> Any:
    """One section of a ``scene``: unknown keys, types and ranges checked, tuples for lists;
    a key only the ``other`` kinds of scene have is checked and must keep its default."""
    mine = {f.name for f in dataclasses.fields(own)} if own is not None else set()
    theirs = {f.name for f in dataclasses.fields(other)} - mine if other is not None else set()
    unknown = sorted(set(table) - mine - theirs)
    if unknown:
        known = [f.name for f in dataclasses.fields(own or other)]
        msg = f"unknown key '{name}.{unknown[0]}' (known: {', '.join(known)})"
        raise SceneError(msg)
    values = {}
    for key, value in table.items():
        if key in mine:
            values[key] = _value(f"{name}.{key}", value, getattr(own(), key))
            continue
        default = getattr(other(), key)
        checked = _value(f"{name}.{key}", value, default)
        if checked != default:
            raise SceneError(scene.FOREIGN.format(key=f"{name}.{key}", value=checked))
    return own(**values) if own is not None else None


def _value(key: str, value: Any, default: Any) -> Any:
    """Check one value against the type of its default and the range rules of ``key``."""
    if value is None and default is None:
        return None
    if isinstance(default, tuple):
        if not isinstance(value, list | tuple):
            msg = f"{key} must be a list, got {value!r}"
            raise SceneError(msg)
        kind = int if key == "domain.points" else float
        return tuple(_scalar(f"{key}[{i}]", v, kind, key) for i, v in enumerate(value))
    if isinstance(default, bool):
        if not isinstance(value, bool):
            msg = f"{key} must be true or false, got {value!r}"
            raise SceneError(msg)
        return value
    if isinstance(default, str):
        value = _text(key, value)
        choices = _choices(key)
        if choices is not None and value not in choices:
            msg = f"{key} = {value!r} is not one of {', '.join(map(repr, choices))}"
            raise SceneError(msg)
        return value
    kind = int if isinstance(default, int) else float
    return _scalar(key, value, kind, key)


def _scalar(key: str, value: Any, kind: type, rule: str) -> float | int:
    """A finite number of the given kind, within the range rule of ``rule``."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        msg = f"{key} must be a number, got {value!r}"
        raise SceneError(msg)
    if kind is int and not isinstance(value, int):
        msg = f"{key} must be an integer, got {value!r}"
        raise SceneError(msg)
    if not math.isfinite(value):
        msg = f"{key} must be finite, got {value!r}"
        raise SceneError(msg)
    if rule in _POSITIVE and not value > 0:
        msg = f"{key} must be > 0, got {value!r}"
        raise SceneError(msg)
    if rule in _NON_NEGATIVE and value < 0:
        msg = f"{key} must be >= 0, got {value!r}"
        raise SceneError(msg)
    return kind(value)


def _text(key: str, value: Any) -> str:
    if not isinstance(value, str):
        msg = f"{key} must be a string, got {value!r}"
        raise SceneError(msg)
    return value


def _check_common(scene: Scene) -> None:
    """Rules of every kind of scene that involve more than one key: the axes, the model."""
    m, dom, ini, t = scene.model, scene.domain, scene.initial, scene.time
    dim = scene.dim
    for key, value in (("domain.length", dom.length), ("domain.points", dom.points)):
        if len(value) != dim:
            msg = (
                f"{key} must have {dim} entr{'ies' if dim == 2 else 'y'} for the "
                f"{scene.equation.kind} equation, got {list(value)}"
            )
            raise SceneError(msg)
    for key, value in (("initial.correlation", ini.correlation), ("initial.center", ini.center)):
        if value and len(value) != dim:
            msg = f"{key} must have {dim} entries (or be left out), got {list(value)}"
            raise SceneError(msg)
    if m.kind == "granular":
        for name in ("e", "nu0", "eps"):
            value, interval = getattr(m, name), m.closure.interval(name)
            if value is None or not interval.contains(value):
                closure = f" with model.g = {m.g!r}" if name == "nu0" else ""
                msg = (
                    f"model.{name} must lie in {interval} for the granular model{closure}, "
                    f"got {value!r}"
                )
                raise SceneError(msg)
    elif (m.g, m.transport) != (Model.g, Model.transport):
        msg = (
            f"model.g = {m.g!r}, model.transport = {m.transport!r} apply to the granular "
            "model; model.kind = 'coefficients' takes its coefficients as given"
        )
        raise SceneError(msg)
    elif m.q is not None:
        msg = (
            f"model.q = {m.q!r} applies to the granular model; model.kind = 'coefficients' "
            "takes the carrier's wave number as model.q_c"
        )
        raise SceneError(msg)
    elif dom.unit == "critical_wavelength" and m.q_c is None:
        msg = (
            "domain.unit = 'critical_wavelength' needs model.q_c for model.kind = "
            "'coefficients' (or use domain.unit = 'zeta')"
        )
        raise SceneError(msg)
    if not t.end > t.start:
        msg = f"time.end must be > time.start = {t.start!r}, got {t.end!r}"
        raise SceneError(msg)


def _check_initial(scene: Scene) -> None:
    """The initial condition against the grid and the file system."""
    ini, dom = scene.initial, scene.domain
    if ini.kind == "plane_wave" and not abs(ini.mode) < dom.points[-1] / 2:
        msg = f"initial.mode = {ini.mode} must be below half of domain.points[-1]"
        raise SceneError(msg)
    if ini.kind in ("file", "layer"):
        if not ini.path:
            msg = f"initial.path is required for initial.kind = {ini.kind!r}"
            raise SceneError(msg)
        if not initial_path(scene).is_file():
            msg = f"initial.path: file {str(initial_path(scene))!r} does not exist"
            raise SceneError(msg)
