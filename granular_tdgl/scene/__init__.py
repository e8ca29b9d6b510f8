"""Scenes: everything one run needs, as frozen dataclasses read from TOML.

A scene file has the tables ``[model]``, ``[equation]``, ``[domain]``, ``[initial]``,
``[time]``, ``[solver]``, ``[stop]`` and ``[output]`` (:mod:`.sections`), and for the
shearing box ``[box]``; ``equation.kind`` chooses the kind of scene: a
:class:`~.tdgl.TDGLScene` ("layering", "hybrid") or a :class:`~.box.BoxScene`
("shearing-box"), each with the keys its job uses (docs/scenes.md). Reading and checking:
:mod:`.schema`; what is read off a scene: :mod:`.views`.
"""

from .base import Scene, flat, initial_path
from .box import MIN_BOX_POINTS_PER_WAVELENGTH, Box, BoxScene, remap_period
from .schema import check_value, current, load_scene, scene_from_dict
from .sections import Domain, Equation, Initial, Model, Output, SceneError, Solver, Stop, Time
from .tdgl import (
    MIN_POINTS_PER_LENGTH,
    TDGLEquation,
    TDGLModel,
    TDGLOutput,
    TDGLScene,
    TDGLSolver,
)
from .views import (
    QUICK_INTERVALS,
    QUICK_POINTS,
    default_scene,
    differences,
    parameter_point,
    quick,
)

__all__ = [
    "MIN_BOX_POINTS_PER_WAVELENGTH", "MIN_POINTS_PER_LENGTH", "QUICK_INTERVALS", "QUICK_POINTS",
    "Box", "BoxScene", "Domain", "Equation", "Initial", "Model", "Output",
    "Scene", "SceneError", "Solver", "Stop", "TDGLEquation", "TDGLModel", "TDGLOutput",
    "TDGLScene", "TDGLSolver", "Time", "check_value", "current", "default_scene",
    "differences", "flat", "initial_path", "load_scene", "parameter_point", "quick",
    "remap_period", "scene_from_dict",
]  # fmt: skip
