"""The scene every kind of job shares: its sections, name and folder; plain-data views."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from .sections import Domain, Equation, Initial, Model, Output, Solver, Stop, Time


@dataclass(frozen=True)
class Scene:
    """One run: model, equation, domain, initial condition, time, solver, stop, output.

    The kinds of scene (:class:`~granular_tdgl.scene.tdgl.TDGLScene`,
    :class:`~granular_tdgl.scene.box.BoxScene`) extend some sections and add others.

    Args:
        name: a label for summaries and plots.
        base: the directory relative to which ``initial.path`` is read.
    """

    is_box: ClassVar[bool] = False
    """The scene runs the shearing-box DNS, not a TDGL equation."""
    FOREIGN: ClassVar[str] = "{key} = {value!r} does not apply here"
    """The refusal of a key only another kind of scene uses, set away from its default."""

    name: str = "default"
    model: Model = field(default_factory=Model)
    equation: Equation = field(default_factory=Equation)
    domain: Domain = field(default_factory=Domain)
    initial: Initial = field(default_factory=Initial)
    time: Time = field(default_factory=Time)
    solver: Solver = field(default_factory=Solver)
    stop: Stop = field(default_factory=Stop)
    output: Output = field(default_factory=Output)
    base: str = "."

    @property
    def dim(self) -> int:
        """int: 1 for the layering equation, 2 for the hybrid one and the shearing box"""
        return 1 if self.equation.kind == "layering" else 2

    @classmethod
    def sections(cls) -> dict[str, type]:
        """The section classes of this kind of scene, by section name."""
        return {
            f.name: f.default_factory().__class__
            for f in dataclasses.fields(cls)
            if f.default_factory is not dataclasses.MISSING
        }

    def check(self) -> None:
        """The rules of this kind of scene that involve more than one key (none here)."""

    def to_dict(self) -> dict[str, Any]:
        """The scene as plain data (lists for tuples); ``scene_from_dict`` inverts it."""
        return dataclasses.asdict(self)


def flat(scene: Scene) -> dict[str, Any]:
    """The scene's settings as {dotted key: value} (``"model.nu0": 0.4``, ...)."""
    return {
        f"{section}.{key}": value
        for section, table in scene.to_dict().items()
        if isinstance(table, dict)
        for key, value in table.items()
    }


def initial_path(scene: Scene) -> Path:
    """``initial.path`` resolved against the scene's directory."""
    path = Path(scene.initial.path)
    return path if path.is_absolute() else Path(scene.base) / path
