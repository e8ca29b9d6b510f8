"""Scenes: everything one TDGL run needs, as frozen dataclasses read from TOML.

A scene file has the tables ``[model]``, ``[equation]``, ``[domain]``, ``[initial]``,
``[time]``, ``[solver]``, ``[stop]`` and ``[output]``; every key is optional except where the
chosen kind needs it (see ``docs/scenes.md`` for the schema and the built-in default,
:func:`default_scene`). Loading validates every value and fails with :class:`SceneError`
naming the key (``domain.points[1]``); unknown keys are errors, not ignored.

This module is pure Python (tomllib, math): checks that need the coefficients (the grid
against the diffusion length) live in :mod:`granular_tdgl.problem`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from coefficients.closure import TRANSPORTS, Closure
from coefficients.hydrodynamics import DISSIPATIONS
from coefficients.radial import RADIAL_DISTRIBUTIONS
from tdgl.analysis.figures import granular_point, model_name

MIN_POINTS_PER_LENGTH = 4
"""The grid must have at least this many points per diffusion length √(|d|/|σ|)."""
MIN_BOX_POINTS_PER_WAVELENGTH = 8
"""The shearing box must have at least this many points per critical wavelength along y (the
DNS resolves the carrier itself, and the 2/3 rule keeps a third of the modes for its
harmonics)."""
QUICK_POINTS = 32
"""Quick mode: at most this many points per axis (lengths shrink with the points)."""
QUICK_INTERVALS = 2
"""Quick mode: the run ends after this many output intervals."""


class SceneError(ValueError):
    """A scene value is missing, unknown or out of range; the message names the key."""


@dataclass(frozen=True)
class Model:
    """The model: granular parameters (eq:theta0, Table 1) or explicit TDGL coefficients.

    Args:
        kind: "granular" (coefficients from :class:`~coefficients.GranularShear`) or
            "coefficients" (the numbers below).
        e: restitution coefficient (granular).
        nu0: mean area fraction ν0 (granular; for "coefficients" only used, if given, to
            reconstruct ν).
        eps: ε, the shear rate; multiplies the quintic term (eq:GL5_red).
        method: route of the granular coefficients: "analytic", "numeric", "integrated"
            (the paper's definitions, docs/errata.md), or "dns" (those the hydrodynamics
            implies, from its numerical reduction: :func:`hydro.tdgl_coefficients`).
        qx: stream-wise wave number of the non-layering mode (default q, docs/errata.md).
        q: layering wave number at which the granular coefficients are evaluated (default
            q_c; needed where the layering mode is stable and there is no q_c); the carrier
            is then e^{i q ζ} and the critical wavelength unit 2π/q.
        sigma, d, beta, gamma: σ_c, d̄, β̄, γ̄ ("coefficients").
        d1, d2: constant d̄1, d̄2 of the hybrid equation ("coefficients").
        q_c, nu_q: carrier wave number and density component of φ^L_qc, to reconstruct ν
            for "coefficients" (with nu0).
        g: the contact value g(ν) of the granular model ("henderson", eq:radial, default;
            "scaled-particle", "torquato", "luding"); ν0 lies below the top of its range.
        transport: its transport functions and dissipation ("paper", Table 1 and eq:chi,
            default; "garzo-dufty"), :class:`coefficients.Closure`.
    """

    kind: str = "granular"
    e: float = 0.99
    nu0: float | None = 0.4
    eps: float = 0.01
    method: str = "analytic"
    qx: float | None = None
    q: float | None = None
    sigma: float = 1.0
    d: float = 1.0
    beta: float = -1.0
    gamma: float = 0.0
    d1: float = 0.0
    d2: float = 0.0
    q_c: float | None = None
    nu_q: float | None = None
    g: str = "henderson"
    transport: str = "paper"

    @property
    def closure(self) -> Closure:
        """The constitutive closure of the granular model."""
        return Closure(self.g, self.transport)


@dataclass(frozen=True)
class Equation:
    """Which TDGL equation, and what to do where the hybrid one is ill posed.

    Args:
        kind: "layering" (1D, eq:red_TDGL3_layer / eq:GL5_red), "hybrid" (2D,
            eq:hybrid_GL3_red / eq:hybrid_GL5_red) or "shearing-box" (no TDGL: the
            hydrodynamics eq:hy1–eq:hy4 themselves in a 2D Lees–Edwards box,
            :class:`hydro.ShearingBoxDNS`, options in :class:`Box`; docs/scenes.md).
        order: "cubic" (γ = 0) or "cubic-quintic".
        illposed: "start-after" (start at the first time t_safe after which the run is well
            posed), "refuse" (stop with the intervals named) or "allow" (integrate through).
    """

    kind: str = "hybrid"
    order: str = "cubic-quintic"
    illposed: str = "start-after"


@dataclass(frozen=True)
class Domain:
    """The periodic domain in the slow variables (ξ, ζ) = ε(x, y) (1D: ζ only).

    Args:
        length: the lengths, one per axis (2D: [L_ξ, L_ζ]).
        points: grid points, one per axis.
        unit: "zeta" (lengths in ζ) or "critical_wavelength" (in units of 2π/q_c, so that
            the carrier e^{i q_c ζ} is periodic when the length is an integer).
    """

    length: tuple[float, ...] = (10.0, 20.0)
    points: tuple[int, ...] = (64, 128)
    unit: str = "critical_wavelength"


@dataclass(frozen=True)
class Initial:
    """The initial amplitude Ā(ξ, ζ, τ_start); lengths are in ``domain.unit``.

    Args:
        kind: "noise" (seeded complex Gaussian noise), "plane_wave" (a e^{i 2π m ζ/L_ζ}),
            "bump" (a exp(−|z − z0|²/(2w²)) + background), "file", or (shearing box only)
            "layer": the x-independent state (ν, u − εy, w, θ) of a ``.npy`` array of shape
            (4, N_y) at ``path`` (a :class:`hydro.LayeringDNS` state) plus the noise.
        amplitude: a, the rms of the noise or the peak of the wave and the bump.
        seed: seed of numpy's default generator (noise).
        correlation: Gaussian correlation lengths of the noise per axis (0: white).
        mode: m, periods of the plane wave along ζ (an integer, so it is periodic).
        center: z0 of the bump per axis (default: the domain centre).
        width: w of the bump.
        background: constant added to the bump.
        path: a ``.npy`` array or an HDF5 file of a previous run (relative to the scene).
        frame: which frame of an HDF5 file (default: the last).
    """

    kind: str = "noise"
    amplitude: float = 1e-3
    seed: int = 1
    correlation: tuple[float, ...] = ()
    mode: int = 1
    center: tuple[float, ...] = ()
    width: float = 1.0
    background: float = 0.0
    path: str = ""
    frame: int = -1


@dataclass(frozen=True)
class Time:
    """The time span in τ = ε²t and the output interval.

    Args:
        start: τ at the initial state (``illposed = "start-after"`` may move it later).
        end: τ at which the run ends (unless stopped earlier, see :class:`Stop`).
        interval: τ between stored frames; every segment is one solver call.
        dt: the first trial step of the run; each later segment starts with the step the
            previous one ended with (stored with its frame, so that a resumed run takes the
            same steps as an uninterrupted one).
    """

    start: float = 0.0
    end: float = 2.0e5
    interval: float = 2.0e3
    dt: float = 1e-3


@dataclass(frozen=True)
class Solver:
    """Options of the solver (:class:`tdgl.core.solver.SpectralSolver`).

    Args:
        tolerance: local error tolerance.
        symbols: "spectral" or "stencil".
        amplitude_bound: max|Ā| at which the run is stopped as a blow-up.
        hybrid_tol: bound for dropping the ξ-terms (default 0.1·tolerance).
        method: the scheme, one of :data:`tdgl.core.stepping.SCHEMES`: "etdrk4" (the
            default), "etd35" (fifth order), "dop853" (explicit eighth order on the same
            Fourier system: a check of a run by an independent integrator) or "lawson8"
            (DOP853 with the integrating factor, for mildly stiff problems).
    """

    tolerance: float = 1e-6
    symbols: str = "spectral"
    amplitude_bound: float = 1e6
    hybrid_tol: float | None = None
    method: str = "etdrk4"


@dataclass(frozen=True)
class Stop:
    """When the run stops before ``time.end`` (docs/scenes.md, "The validity bound").

    Args:
        validity: f of the validity bound, the largest relative perturbation of the base
            state allowed: max(|δν|/ν0, |δu|/√θ0, |δw|/√θ0, |δθ|/θ0) ≤ f with the
            perturbation reconstructed from Ā (eq:neutral, eq:A_bar); 0 switches the check
            off. Needs the granular model (or a carrier).
        max_amplitude: stop at max|Ā| ≥ this instead (any model; 0: off).
    """

    validity: float = 0.1
    max_amplitude: float = 0.0


@dataclass(frozen=True)
class Output:
    """What is written.

    Args:
        directory: the output directory (``run.h5`` and the PNG plots).
        plots: write the PNG plots.
        points_per_wavelength: the reconstructed ν is drawn on a grid refined (by Fourier
            interpolation of Ā) to at least this many points per critical wavelength.
    """

    directory: str = "granular-tdgl-out"
    plots: bool = True
    points_per_wavelength: int = 16


@dataclass(frozen=True)
class Box:
    """Options of the shearing-box DNS (``equation.kind = "shearing-box"``; docs/scenes.md).

    Args:
        method: the Rosenbrock–W method (:data:`hydro.rosenbrock.TABLEAUS`).
        atol: absolute tolerance per mode, in the fields' natural scales (``solver.tolerance``
            is the relative one).
        dissipation: "paper" (D_χ = ε², the paper's convention) or "literal" (1 − e²).
        dealias: the fraction of the largest wave number kept (the 2/3 rule).
    """

    method: str = "ROS34PW2"
    atol: float = 1e-12
    dissipation: str = "paper"
    dealias: float = 2.0 / 3.0


@dataclass(frozen=True)
class Scene:
    """One run: model, equation, domain, initial condition, time, solver, stop, output.

    Args:
        name: a label for summaries and plots.
        base: the directory relative to which ``initial.path`` is read.
    """

    name: str = "default"
    model: Model = field(default_factory=Model)
    equation: Equation = field(default_factory=Equation)
    domain: Domain = field(default_factory=Domain)
    initial: Initial = field(default_factory=Initial)
    time: Time = field(default_factory=Time)
    solver: Solver = field(default_factory=Solver)
    stop: Stop = field(default_factory=Stop)
    output: Output = field(default_factory=Output)
    box: Box = field(default_factory=Box)
    base: str = "."

    @property
    def dim(self) -> int:
        """int: 1 for the layering equation, 2 for the hybrid one and the shearing box"""
        return 1 if self.equation.kind == "layering" else 2

    @property
    def is_box(self) -> bool:
        """bool: the scene runs the shearing-box DNS, not a TDGL equation"""
        return self.equation.kind == "shearing-box"

    def to_dict(self) -> dict[str, Any]:
        """The scene as plain data (lists for tuples); :func:`scene_from_dict` inverts it."""
        return dataclasses.asdict(self)


_SECTIONS: dict[str, type] = {
    "model": Model,
    "equation": Equation,
    "domain": Domain,
    "initial": Initial,
    "time": Time,
    "solver": Solver,
    "stop": Stop,
    "output": Output,
    "box": Box,
}
_CHOICES = {
    "model.kind": ("granular", "coefficients"),
    "model.method": ("analytic", "numeric", "integrated", "dns"),
    "model.g": tuple(RADIAL_DISTRIBUTIONS),
    "model.transport": TRANSPORTS,
    "equation.kind": ("layering", "hybrid", "shearing-box"),
    "equation.order": ("cubic", "cubic-quintic"),
    "equation.illposed": ("start-after", "refuse", "allow"),
    "domain.unit": ("zeta", "critical_wavelength"),
    "initial.kind": ("noise", "plane_wave", "bump", "file", "layer"),
    "solver.symbols": ("spectral", "stencil"),
    "box.dissipation": DISSIPATIONS,
}
TDGL_ONLY = (
    "model.qx", "equation.order", "equation.illposed", "solver.symbols",
    "solver.amplitude_bound", "solver.hybrid_tol", "solver.method",
    "output.points_per_wavelength",
)  # fmt: skip
"""Keys a shearing-box scene does not use: set away from their defaults they are errors."""


def _choices(key: str) -> tuple[str, ...] | None:
    """The values a text key may take (None: any); ``solver.method`` from the registry of
    schemes (imported only then: the solver's import is not paid by every scene)."""
    if key == "solver.method":
        from tdgl.core.stepping import scheme_names

        return scheme_names()
    if key == "box.method":
        from hydro.rosenbrock import TABLEAUS

        return tuple(TABLEAUS)
    return _CHOICES.get(key)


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
    "time.start",
}


def default_scene() -> Scene:
    """The built-in scene: granular hybrid 2D, ν0 = 0.4, e = 0.99, ε = 0.01, seeded noise.

    The noise is correlated along ξ over a quarter of the domain (white along ζ). The run
    starts at τ = 0.80, where its ξ-terms are dropped (d̄1, d̄2 have decayed: docs/scenes.md,
    "The default scene"), so no coupling along ξ ever acts: the undulation of the layers
    (bands of ν along y) along the flow is that of the initial noise, amplified row by row,
    not a structure the dynamics selects. The run goes on to the validity bound
    (:class:`Stop`).
    """
    return Scene(initial=Initial(correlation=(2.5, 0.0)))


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
    """Build and validate a scene from plain data (a parsed TOML file or :meth:`to_dict`).

    Args:
        data: tables keyed by section name, and optionally ``name`` and ``base``.

    Returns:
        The validated scene.
    """
    unknown = sorted(set(data) - {*_SECTIONS, "name", "base"})
    if unknown:
        msg = f"unknown key {unknown[0]!r} (sections: {', '.join(_SECTIONS)})"
        raise SceneError(msg)
    sections = {name: _section(name, cls, data.get(name, {})) for name, cls in _SECTIONS.items()}
    scene = Scene(
        name=_text("name", data.get("name", "scene")),
        base=_text("base", data.get("base", ".")),
        **sections,
    )
    _check_consistency(scene)
    return scene


def check_value(key: str, value: Any) -> Any:
    """One value of a dotted scene key checked against the schema alone: its type, its
    choices and its sign rule (not the rules involving other keys, such as the granular range
    of ν0, which :func:`scene_from_dict` checks on the whole scene).

    Args:
        key: ``section.name``, an existing scene key.
        value: the value, as read from TOML.

    Returns:
        The value as the scene stores it (tuples for lists).

    Raises:
        SceneError: naming the key, the value and what is allowed.
    """
    section, _, name = key.partition(".")
    cls = _SECTIONS.get(section)
    if cls is None or name not in {f.name for f in dataclasses.fields(cls)}:
        msg = f"unknown key {key!r} (sections: {', '.join(_SECTIONS)})"
        raise SceneError(msg)
    return _value(key, value, getattr(cls(), name))


def _section(name: str, cls: type, table: Any) -> Any:
    """One section: unknown keys, types and ranges checked, tuples for lists."""
    if not isinstance(table, dict):
        msg = f"{name} must be a table, got {table!r}"
        raise SceneError(msg)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(table) - set(fields))
    if unknown:
        msg = f"unknown key '{name}.{unknown[0]}' (known: {', '.join(fields)})"
        raise SceneError(msg)
    defaults = cls()
    values = {}
    for key, value in table.items():
        values[key] = _value(f"{name}.{key}", value, getattr(defaults, key))
    return cls(**values)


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


def _check_consistency(scene: Scene) -> None:
    """Rules that involve more than one key."""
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
    if scene.is_box:
        _check_box(scene)
    else:
        here = flat(scene)
        changed = [k for k in here if k.startswith("box.") and here[k] != _defaults()[k]]
        if changed:
            msg = f"{changed[0]} = {here[changed[0]]!r} applies to equation.kind = 'shearing-box'"
            raise SceneError(msg)
        if ini.kind == "layer":
            msg = "initial.kind = 'layer' (a 1D hydrodynamic state) needs a shearing-box scene"
            raise SceneError(msg)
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


@functools.cache
def _defaults() -> dict[str, Any]:
    """The default value of every dotted key."""
    return flat(Scene())


def remap_period(scene: Scene) -> float:
    """τ between the times the shearing box's laboratory and sheared grids coincide: the box is
    sheared by one length L_x in t = L_x/(εL_y), i.e. τ = ε²t = ε L_ξ/L_ζ (any length unit)."""
    length = scene.domain.length
    return scene.model.eps * length[0] / length[1]


def _check_box(scene: Scene) -> None:
    """The rules of a shearing-box scene: granular, an even grid, frames on whole remaps."""
    m, dom, t = scene.model, scene.domain, scene.time
    if m.kind != "granular":
        msg = (
            "equation.kind = 'shearing-box' simulates the granular hydrodynamics: it needs "
            f"model.kind = 'granular', got {m.kind!r}"
        )
        raise SceneError(msg)
    here = flat(scene)
    for key in TDGL_ONLY:
        if here[key] != _defaults()[key]:
            msg = (
                f"{key} = {here[key]!r} applies to the TDGL; equation.kind = 'shearing-box' "
                "does not use it (leave it out)"
            )
            raise SceneError(msg)
    for axis, (n, least) in enumerate(zip(dom.points, (2, 8), strict=True)):
        if n % 2 or n < least:
            msg = f"domain.points[{axis}] = {n} must be even and >= {least} for the shearing box"
            raise SceneError(msg)
    if dom.unit == "critical_wavelength":
        count = dom.length[1]
        if abs(count - round(count)) > 1e-9 * count or round(count) < 1:
            msg = (
                f"domain.length[1] = {count!r} must be a whole number of critical wavelengths "
                "for the shearing box (the carrier must be periodic across the flow)"
            )
            raise SceneError(msg)
        per = dom.points[1] / round(count)
        if per < MIN_BOX_POINTS_PER_WAVELENGTH:
            msg = (
                f"domain.points[1] = {dom.points[1]} gives {per:.3g} points per critical "
                f"wavelength; the shearing box needs at least {MIN_BOX_POINTS_PER_WAVELENGTH}"
            )
            raise SceneError(msg)
    period = remap_period(scene)
    for key, span in (("time.interval", t.interval), ("time.end - time.start", t.end - t.start)):
        ratio = span / period
        if abs(ratio - round(ratio)) > 1e-9 * max(ratio, 1.0) or round(ratio) < 1:
            msg = (
                f"{key} = {span!r} must be a whole multiple of the remap period "
                f"ε L_ξ/L_ζ = {period:.6g} (the box's frames are written where its laboratory "
                f"and sheared grids coincide): e.g. {max(1, round(ratio)) * period:.6g}"
            )
            raise SceneError(msg)


def parameter_point(scene: Scene, swept: dict[str, str] | None = None) -> str:
    """The model and its parameters in one line, for figure titles and reports.

    ``swept`` maps a dotted model key (``"model.nu0"``) to the text shown instead of its
    value (the swept range), so that a sweep's title does not name one value of its axis.
    """
    m, swept = scene.model, swept or {}

    def show(key: str, number: float) -> str:
        return swept.get(f"model.{key}", f"{number:.4g}")

    kind = f"{scene.equation.kind} {scene.equation.order} TDGL"
    if scene.is_box:
        kind = "shearing-box DNS of eq:hy1–eq:hy4"
        return (
            f"granular shear flow {granular_point(m.e, m.nu0, m.eps)} ({m.closure.label}): {kind}"
        )
    if m.kind == "granular":
        point = granular_point(show("e", m.e), show("nu0", m.nu0), show("eps", m.eps))
        closure = m.closure.label
        if {"model.g", "model.transport"} & swept.keys():
            g, transport = swept.get("model.g", m.g), swept.get("model.transport", m.transport)
            closure = f"g = {g}, transport = {transport}"
        return f"granular shear flow {point} ({closure}): {kind}, {model_name(m.method)}"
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


def flat(scene: Scene) -> dict[str, Any]:
    """The scene's settings as {dotted key: value} (``"model.nu0": 0.4``, ...)."""
    return {
        f"{section}.{key}": value
        for section, table in scene.to_dict().items()
        if isinstance(table, dict)
        for key, value in table.items()
    }


def _content(scene: Scene) -> dict[str, Any]:
    """The scene as {dotted key: value}, without what does not change the computation."""
    content = flat(scene)
    content.pop("output.directory", None)
    if scene.initial.kind == "file":
        content["initial.path"] = str(initial_path(scene).resolve())
    return content


def initial_path(scene: Scene) -> Path:
    """``initial.path`` resolved against the scene's directory."""
    path = Path(scene.initial.path)
    return path if path.is_absolute() else Path(scene.base) / path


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
