"""The TDGL scene: ``equation.kind`` "layering" or "hybrid", run by
:class:`granular_tdgl.run.TDGLJob`; the keys only the TDGL uses."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from .base import Scene
from .sections import Equation, Model, Output, SceneError, Solver

MIN_POINTS_PER_LENGTH = 4
"""The grid must have at least this many points per diffusion length √(|d|/|σ|)."""


@dataclass(frozen=True)
class TDGLModel(Model):
    """The model of a TDGL scene (:class:`~granular_tdgl.scene.sections.Model`), and

    Args:
        qx: stream-wise wave number of the non-layering mode (default q, docs/errata.md).
    """

    qx: float | None = None


@dataclass(frozen=True)
class TDGLEquation(Equation):
    """Which TDGL equation, and what to do where the hybrid one is ill posed.

    Args:
        kind: "layering" or "hybrid" (:class:`~granular_tdgl.scene.sections.Equation`).
        order: "cubic" (γ = 0) or "cubic-quintic".
        illposed: "start-after" (start at the first time t_safe after which the run is well
            posed), "refuse" (stop with the intervals named) or "allow" (integrate through).
    """

    order: str = "cubic-quintic"
    illposed: str = "start-after"


@dataclass(frozen=True)
class TDGLSolver(Solver):
    """Options of the solver (:class:`tdgl.core.solver.SpectralSolver`).

    Args:
        tolerance: local error tolerance.
        symbols: "spectral" or "stencil".
        amplitude_bound: max|Ā| at which the run is stopped as a blow-up.
        hybrid_tol: bound for dropping the ξ-terms (default 0.1·tolerance).
        scheme: "auto" (the default: ETDRK4 or Lawson8, chosen per problem before the first
            step, :mod:`tdgl.core.stepping.choice`) or one of
            :data:`tdgl.core.stepping.SCHEMES`: "etdrk4", "etd35" (fifth order), "dop853"
            (explicit eighth order on the same Fourier system: a check of a run by an
            independent integrator) or "lawson8" (DOP853 with the integrating factor, for
            mildly stiff problems).
    """

    symbols: str = "spectral"
    amplitude_bound: float = 1e6
    hybrid_tol: float | None = None
    scheme: str = "auto"


@dataclass(frozen=True)
class TDGLOutput(Output):
    """What is written (:class:`~granular_tdgl.scene.sections.Output`), and

    Args:
        points_per_wavelength: the reconstructed ν is drawn on a grid refined (by Fourier
            interpolation of Ā) to at least this many points per critical wavelength.
    """

    points_per_wavelength: int = 16


@dataclass(frozen=True)
class TDGLScene(Scene):
    """A scene solving a TDGL equation (``equation.kind`` "layering" or "hybrid")."""

    FOREIGN: ClassVar[str] = "{key} = {value!r} applies to equation.kind = 'shearing-box'"

    model: TDGLModel = field(default_factory=TDGLModel)
    equation: TDGLEquation = field(default_factory=TDGLEquation)
    solver: TDGLSolver = field(default_factory=TDGLSolver)
    output: TDGLOutput = field(default_factory=TDGLOutput)

    def check(self) -> None:
        """A layer (a 1D hydrodynamic state) is no initial amplitude of a TDGL; the steady
        stop is the shearing box's."""
        if self.initial.kind == "layer":
            msg = "initial.kind = 'layer' (a 1D hydrodynamic state) needs a shearing-box scene"
            raise SceneError(msg)
        if self.stop.steady:
            msg = f"stop.steady = {self.stop.steady!r} applies to equation.kind = 'shearing-box'"
            raise SceneError(msg)
