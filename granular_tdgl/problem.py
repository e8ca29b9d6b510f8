"""From a :class:`~granular_tdgl.scene.Scene` to what the solver needs: equation, state, span,
options.

Also the amplitude at which the run ends (docs/scenes.md): the validity bound, where a field
is ``stop.validity`` (10 %) off its base value (from the carrier,
:meth:`~granular_tdgl.reconstruct.Carrier.validity_bound`), or a given ``stop.max_amplitude``;
it is passed to the solver as ``stop_amplitude`` and ends the run as a result
(:class:`~tdgl.AmplitudeStop`), not as a blow-up.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pde

from tdgl.core.errors import IllPosedError
from tdgl.core.hybrid import HybridTDGL
from tdgl.core.layering import LayeringTDGL
from tdgl.core.stepping import scheme_arrays
from tdgl.core.wellposedness import plan_hybrid

from .reconstruct import Carrier, refinement
from .resources import Estimate, estimate, frame_count, output_times
from .scene import MIN_POINTS_PER_LENGTH, Scene, SceneError, TDGLScene, initial_path

VALIDITY_BOUND = "validity bound"
"""The name of the run's stop where a field is ``stop.validity`` off its base value (never
"end of weak nonlinearity": hydro-check's nonlinear departure is another criterion)."""


@dataclass
class Problem:
    """A TDGL scene made concrete.

    Args:
        scene: the scene.
        eq: the TDGL equation.
        state: the initial field (at ``t_start``).
        t_start: the start time (after an ill-posed stretch with "start-after").
        t_end: the end time.
        options: keyword options of :func:`tdgl.solve` for every segment.
        carrier: the reconstruction data, or None (with the reason in ``notes``).
        bound: max|Ā| at which the run stops (``stop_amplitude``), and why.
        notes: sentences for the summary (what was decided and why).
    """

    scene: TDGLScene
    eq: Any
    state: pde.ScalarField
    t_start: float
    t_end: float
    options: dict[str, Any]
    carrier: Carrier | None
    bound: tuple[float, str]
    notes: list[str] = field(default_factory=list)

    def output_times(self) -> list[float]:
        """t_start + k·interval below t_end, then t_end: the frames, and the segment ends."""
        return output_times(self.t_start, self.t_end, self.scene.time.interval)


def build(scene: TDGLScene, guard: Callable[[Estimate], None] | None = None) -> Problem:
    """Coefficients, equation, grid, initial state and solver options of a scene.

    Args:
        scene: a validated scene.
        guard: called with the run's :class:`~granular_tdgl.resources.Estimate` after the
            coefficients and before anything grid-sized is allocated (it raises to refuse).

    Returns:
        The problem; :class:`SceneError` for a grid too coarse or a bad initial file.
    """
    coefficients, carrier, notes = _coefficients(scene)
    eq = _equation(scene, coefficients)
    if guard is not None:
        guard(resource_estimate(scene, carrier))
    grid = _grid(scene, carrier)
    _check_resolution(scene, eq, grid)
    state = initial_state(scene, grid, unit(scene, _q_c(scene, carrier)))
    _check_initial_bound(scene, state)
    options: dict[str, Any] = {
        "tolerance": scene.solver.tolerance,
        "dt": scene.time.dt,
        "adaptive": True,
        "symbols": scene.solver.symbols,
        "scheme": scene.solver.scheme,
    }
    if scene.solver.hybrid_tol is not None:
        options["hybrid_tol"] = scene.solver.hybrid_tol
    options["amplitude_bound"] = scene.solver.amplitude_bound
    bound = _bound(scene, carrier)
    if bound[0] < scene.solver.amplitude_bound:
        options["stop_amplitude"] = bound[0]
    problem = Problem(
        scene, eq, state, scene.time.start, scene.time.end, options, carrier, bound, notes
    )
    if carrier is None:
        notes.append(
            "reconstructed ν(x, y): skipped (needs the granular model, or "
            "model.q_c and model.nu_q)"
        )
    if eq.has_hybrid_terms:
        _settle_wellposedness(problem)
    if scene.model.kind == "granular":  # what the hydrodynamics says here, beside the paper
        m = scene.model
        notes.append(hydro_line(m.e, m.nu0, m.eps, m.g, m.transport, float(carrier.q_c)))
    return problem


@functools.lru_cache(maxsize=64)
def hydro_line(e: float, nu0: float, eps: float, g: str, transport: str, q: float) -> str:
    """The note of what the hydrodynamics says at this granular point
    (:func:`granular_tdgl.compare.verdict.point_line`), kept per process: it costs a
    hydrodynamic reduction (about 60 ms), the same for every point of a sweep over seeds,
    grids or times."""
    from coefficients import GranularShear

    from .compare.verdict import point_line

    flow = GranularShear(e=e, nu0=nu0, eps=eps, g=g, transport=transport)
    return point_line(flow, q)


def resource_estimate(scene: TDGLScene, carrier: Carrier | None) -> Estimate:
    """Memory, disk and frames of the run (:mod:`granular_tdgl.resources`), from the scene
    alone."""
    t, points = scene.time, scene.domain.points
    frames = frame_count(t.start, t.end, t.interval)
    refined = 0.0
    if carrier is not None and scene.output.plots:
        zeta_length = lengths(scene, carrier.q_c)[-1]
        factor = refinement(points[-1], zeta_length, carrier.q_c,
                            scene.output.points_per_wavelength)  # fmt: skip
        refined = float(math.prod(points)) * factor
    arrays = scheme_arrays(scene.solver.scheme)
    return estimate(points, frames, refined, plots=scene.output.plots, scheme_arrays=arrays)


def _coefficients(scene: TDGLScene) -> tuple[Any, Carrier | None, list[str]]:
    """The TDGL coefficients and the carrier of the model."""
    m = scene.model
    if m.kind == "coefficients":
        from coefficients import TDGLCoefficients

        d1, d2 = float(m.d1), float(m.d2)
        c = TDGLCoefficients(
            sigma_c=m.sigma,
            d=m.d,
            beta=m.beta,
            gamma=m.gamma,
            eps=m.eps,
            q_c=math.nan if m.q_c is None else m.q_c,
            d1=lambda tau: np.full(np.shape(tau), d1) if np.ndim(tau) else d1,
            d2=lambda tau: np.full(np.shape(tau), d2) if np.ndim(tau) else d2,
        )
        carrier = None
        if m.q_c is not None and m.nu_q is not None and m.nu0 is not None:
            carrier = Carrier(m.eps, m.q_c, m.nu0, (m.nu_q, math.nan, math.nan, math.nan))
        return c, carrier, []
    from coefficients import GranularShear, NoCriticalWavenumberError

    flow = GranularShear(e=m.e, nu0=m.nu0, eps=m.eps, g=m.g, transport=m.transport)
    try:
        if m.route == "hydro-reduction":
            from hydro import tdgl_coefficients

            c = tdgl_coefficients(flow, q=m.q)
        else:
            c = flow.tdgl(m.route, q=m.q, qx=m.qx)
    except NoCriticalWavenumberError as err:
        msg = f"model: {err.reason}; set model.q to evaluate the coefficients at a chosen q"
        raise SceneError(msg) from None
    carrier = Carrier.from_flow(flow, float(c.q_c), m.route)
    where = "q_c" if m.q is None else "q = model.q"
    notes = [
        f"granular coefficients ({m.route}): σ = σ_c, d = d̄, β = β̄, γ = γ̄ at {where} = "
        f"{c.q_c:.4g}; closure: {flow.closure.label}"
    ]
    if m.route == "hydro-reduction":
        notes.append(
            "hydro-reduction: σ_c, d, β, γ of the hydrodynamics' own reduction "
            "(hydro.tdgl_coefficients, docs/hydro.md); d1 = d2 = 0 (the reduction is of the "
            "layering geometry)"
        )
    return c, carrier, notes


def _equation(scene: TDGLScene, c: Any) -> Any:
    overrides: dict[str, Any] = {"gamma": 0.0} if scene.equation.order == "cubic" else {}
    if scene.equation.kind == "layering":
        return LayeringTDGL.from_coefficients(c, **overrides)
    if scene.model.kind == "coefficients" and scene.model.d1 == 0 and scene.model.d2 == 0:
        overrides.update(d1=None, d2=None)
    return HybridTDGL.from_coefficients(c, **overrides)


def unit(scene: Scene, q_c: float | None) -> float:
    """The length unit of the scene in ζ: 1, or the critical wavelength 2π/q_c."""
    return 1.0 if scene.domain.unit == "zeta" else 2.0 * math.pi / q_c


def lengths(scene: Scene, q_c: float | None) -> tuple[float, ...]:
    """The domain lengths in ζ units."""
    return tuple(L * unit(scene, q_c) for L in scene.domain.length)


def _q_c(scene: TDGLScene, carrier: Carrier | None) -> float | None:
    return carrier.q_c if carrier is not None else scene.model.q_c


def _grid(scene: TDGLScene, carrier: Carrier | None) -> pde.CartesianGrid:
    bounds = [(0.0, L) for L in lengths(scene, _q_c(scene, carrier))]
    return pde.CartesianGrid(bounds, list(scene.domain.points), periodic=True)


def _check_resolution(scene: TDGLScene, eq: Any, grid: pde.CartesianGrid) -> None:
    """At least MIN_POINTS_PER_LENGTH points per diffusion length √(|d|/|σ|), per axis."""
    if eq.sigma == 0:
        return
    diffusion = [abs(eq.d)]
    if grid.dim == 2:
        diffusion.insert(0, abs(scene.model.d1) if scene.model.kind == "coefficients" else 0.0)
    for axis, (dk, spacing) in enumerate(zip(diffusion, grid.discretization, strict=True)):
        length = math.sqrt(dk / abs(eq.sigma))
        if dk > 0 and spacing > length / MIN_POINTS_PER_LENGTH:
            needed = math.ceil(MIN_POINTS_PER_LENGTH * grid.axes_bounds[axis][1] / length)
            msg = (
                f"domain.points[{axis}] = {scene.domain.points[axis]} is too coarse: the "
                f"spacing {spacing:.4g} exceeds 1/{MIN_POINTS_PER_LENGTH} of the diffusion "
                f"length √(|d|/|σ|) = {length:.4g}; use at least {needed} points"
            )
            raise SceneError(msg)


def initial_state(scene: Scene, grid: pde.CartesianGrid, scale: float) -> pde.ScalarField:
    """The initial field; lengths (correlation, center, width) in the scene's unit."""
    ini = scene.initial
    coords = [grid.cell_coords[..., i] for i in range(grid.dim)]
    if ini.kind == "noise":
        correlation = tuple(scale * c for c in ini.correlation or (0.0,) * grid.dim)
        data = noise(grid, ini.amplitude, ini.seed, correlation)
    elif ini.kind == "plane_wave":
        length = grid.axes_bounds[-1][1]
        data = ini.amplitude * np.exp(2j * np.pi * ini.mode * coords[-1] / length)
    elif ini.kind == "bump":
        center = tuple(scale * c for c in ini.center) or tuple(
            0.5 * b[1] for b in grid.axes_bounds
        )
        r2 = sum((x - c) ** 2 for x, c in zip(coords, center, strict=True))
        data = ini.background + ini.amplitude * np.exp(-r2 / (2 * (scale * ini.width) ** 2))
    else:
        data = _read_initial(scene, grid)
    data = np.asarray(data, dtype=complex)
    if not np.all(np.isfinite(data)):
        msg = (
            f"initial: the initial state ({ini.kind}) has non-finite values: "
            f"initial.amplitude = {ini.amplitude!r} (or initial.background) is too large"
        )
        raise SceneError(msg)
    return pde.ScalarField(grid, data, label="A", dtype=complex)


def _check_initial_bound(scene: TDGLScene, state: pde.ScalarField) -> None:
    """The initial state lies within ``solver.amplitude_bound`` (the blow-up bound)."""
    peak, bound = float(np.abs(state.data).max()), scene.solver.amplitude_bound
    if peak > bound:
        msg = (
            f"initial: max|Ā| = {peak:.4g} of the initial state ({scene.initial.kind}) exceeds "
            f"solver.amplitude_bound = {bound:.4g}: lower initial.amplitude"
        )
        raise SceneError(msg)


def noise(
    grid: pde.CartesianGrid, amplitude: float, seed: int, correlation: tuple[float, ...]
) -> np.ndarray:
    """Complex Gaussian noise of rms ``amplitude``, Gaussian-filtered per axis.

    Args:
        grid: the periodic grid.
        amplitude: the rms of |A|.
        seed: the seed of numpy's default generator.
        correlation: the Gaussian filter length per axis (0: white noise).
    """
    rng = np.random.default_rng(seed)
    shape = grid.shape
    white = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    spectrum = np.fft.fftn(white)
    for axis, (n, dx, ell) in enumerate(zip(shape, grid.discretization, correlation, strict=True)):
        k = 2 * np.pi * np.fft.fftfreq(n, d=dx)
        filt = np.exp(-0.5 * (k * ell) ** 2)
        spectrum *= filt.reshape([-1 if a == axis else 1 for a in range(len(shape))])
    data = np.fft.ifftn(spectrum)
    return amplitude * data / np.sqrt(np.mean(np.abs(data) ** 2))


def _read_initial(scene: Scene, grid: pde.CartesianGrid) -> np.ndarray:
    path = initial_path(scene)
    if path.suffix == ".npy":
        try:
            data = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError) as err:
            msg = f"initial.path: {str(path)!r} is not a readable .npy array (truncated?): {err}"
            raise SceneError(msg) from None
        if data.dtype.kind not in "iufc":
            msg = f"initial.path: the array in {str(path)!r} holds {data.dtype}, not numbers"
            raise SceneError(msg)
    else:
        try:
            storage = pde.FileStorage(path, write_mode="readonly")
            data = np.asarray(storage.data[scene.initial.frame])
            storage.close()
        except (OSError, KeyError, IndexError, ValueError) as err:
            msg = f"initial.path: cannot read frame {scene.initial.frame} of {str(path)!r}: {err}"
            raise SceneError(msg) from None
    if data.shape != grid.shape:
        msg = (
            f"initial.path: the array in {str(path)!r} has shape {data.shape}, "
            f"domain.points is {list(grid.shape)}"
        )
        raise SceneError(msg)
    if not np.all(np.isfinite(data)):
        msg = f"initial.path: the array in {str(path)!r} has non-finite values"
        raise SceneError(msg)
    return data


def _bound(scene: TDGLScene, carrier: Carrier | None) -> tuple[float, str]:
    """The amplitude at which the run stops: the validity bound (a field ``stop.validity``
    off its base value), or a given bound."""
    bound, reason = scene.solver.amplitude_bound, "solver.amplitude_bound (blow-up)"
    if scene.stop.max_amplitude > 0 and scene.stop.max_amplitude < bound:
        bound, reason = scene.stop.max_amplitude, "stop.max_amplitude"
    if scene.stop.validity > 0 and carrier is not None:
        limit, worst = carrier.validity_bound(scene.stop.validity)
        if limit < bound:
            bound = limit
            reason = (
                f"{VALIDITY_BOUND}: max|δ{worst}| is {scene.stop.validity:g} of its base value"
            )
    return bound, reason


def _settle_wellposedness(problem: Problem) -> None:
    """Fix the start, the ξ-term drop time and ``equation.illposed`` once for the whole run.

    The decision is :func:`tdgl.core.wellposedness.plan_hybrid`'s; the drop time is passed to
    every segment as ``hybrid_cutoff`` so that a resumed run repeats the uninterrupted one.
    """
    scene, eq, options = problem.scene, problem.eq, problem.options
    policy = scene.equation.illposed
    state = problem.state
    try:
        plan = plan_hybrid(
            eq,
            state.data.shape,
            state.grid.discretization,
            options["symbols"],
            (problem.t_start, problem.t_end),
            hybrid_tol=options.get("hybrid_tol", 0.1 * options["tolerance"]),
            illposed="refuse" if policy == "refuse" else policy,
        )
    except IllPosedError as err:  # the advice in scene keys, not the library's t_range=
        where = "; ".join(f"{r} for τ ∈ [{a:.6g}, {b:.6g}]" for a, b, r in err.intervals)
        start = (
            f"set time.start ≥ {err.t_safe:.6g} or equation.illposed = 'start-after', or "
            if math.isfinite(err.t_safe)
            else ""
        )
        msg = (
            f"equation.illposed = {policy!r}: the hybrid equation is ill posed: {where}. To "
            f"proceed, {start}set equation.illposed = 'allow' to integrate through it (short "
            "waves then grow without bound)"
        )
        raise SceneError(msg) from None
    options["hybrid_cutoff"] = plan.drop_time
    if plan.allow_illposed:
        options["allow_illposed"] = True
    problem.notes.extend(plan.describe(eq, (problem.t_start, problem.t_end)))
    problem.t_start = plan.t_start
