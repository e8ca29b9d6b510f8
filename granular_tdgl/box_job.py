"""The shearing-box job: a :class:`~granular_tdgl.scene.BoxScene` as a
:class:`~granular_tdgl.jobs.job.Job` (driven by :func:`granular_tdgl.jobs.driver.drive`).

No TDGL is solved: the scene's model point, box and initial amplitude go to the
hydrodynamics eq:hy1–eq:hy4 in a Lees–Edwards box (:class:`hydro.ShearingBoxDNS`,
docs/hydro.md, "The 2D question"), and the TDGL's amplitude is measured on it.

* The box is the scene's domain in particle diameters, (L_x, L_y) = (L_ξ, L_ζ)/ε, with
  ``domain.points`` modes. The initial amplitude Ā(ξ, ζ) is the one a TDGL scene of the same
  ``initial`` section starts from, on the same grid (index for index), kept in the band the
  box can carry it in — along ζ |k_ζ| < q_c/2 (the envelope's band about the carrier; wider,
  it would be another wave), along ξ the de-aliased modes — and put on the layering carrier
  (:func:`hydro.box_amplitude.fields_from_amplitude`); with ``initial.kind = "layer"`` it is
  added as a perturbation to a given x-independent state (a :class:`hydro.LayeringDNS` one).
* Frames are written at t_start + k·interval and at t_end, where the box has been sheared by
  whole lengths (the scene checks the interval and the span), so that the laboratory grid is
  the sheared one: into ``run.h5`` (:class:`~granular_tdgl.runfile.RunFile`): ``data`` = the
  projected envelope Ā
  (:func:`hydro.box_amplitude.envelope`; py-pde's layout, so a TDGL scene can start from a
  frame with ``initial.kind = "file"``), ``fields`` = (ν − ν0, u − εy, w, θ − θ0) in the
  laboratory frame, ``spectra`` and ``strain`` (the integrator's state) and ``dt_next`` (its
  next step): a resumed run rebuilds the :class:`hydro.box_integrate.BoxStepper` from the last
  frame and takes exactly the steps of the uninterrupted one.
* It stops, at the first frame beyond it, where a DNS field is ``stop.validity`` off its base
  value (measured on the fields, not reconstructed from Ā: the TDGL's expansion is no longer
  valid there, the DNS goes on when it is 0), where max|Ā| reaches ``stop.max_amplitude``, or
  where the integrator cannot go on (a step collapsed, or ν left (0, pole of g)): ``stopped``,
  with the reason.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pde

from coefficients import GranularShear
from hydro import ShearingBoxDNS
from hydro.blas import one_blas_thread
from hydro.box_amplitude import envelope, fields_from_amplitude, structure
from hydro.box_integrate import BoxStepper
from hydro.shearing_box import FIELDS, STATE_BYTES

from . import resources
from .closure_args import dissipation_line
from .jobs.driver import computed_line, status_line
from .jobs.job import PLOTS, Job, JobResult, deferred_sigint
from .problem import initial_state, lengths
from .runfile import RunFile
from .scene import BoxScene, SceneError, initial_path, parameter_point

RELATIVE = {"nu": "ν/ν0", "u": "u/√θ0", "w": "w/√θ0", "theta": "θ/θ0"}
"""The relative deviation of each field (the validity bound's scales)."""


@dataclass
class BoxProblem:
    """A shearing-box scene made concrete.

    Args:
        scene: the scene.
        box: the discretisation.
        q: the carrier's wave number q_c (ζ units).
        amplitude: the initial envelope Ā on the grid (band-limited).
        initial: the initial primitive deviations.
        grid: the py-pde grid of Ā over (ξ, ζ).
        notes: sentences for the summary.
    """

    scene: BoxScene
    box: ShearingBoxDNS
    q: float
    amplitude: np.ndarray
    initial: dict[str, np.ndarray]
    grid: pde.CartesianGrid
    notes: list[str] = field(default_factory=list)

    @property
    def state(self) -> pde.ScalarField:
        """The initial envelope Ā as a field over (ξ, ζ) (as :attr:`Problem.state`)."""
        return pde.ScalarField(self.grid, self.amplitude, label="A", dtype=complex)

    @property
    def t_start(self) -> float:
        return self.scene.time.start

    @property
    def t_end(self) -> float:
        return self.scene.time.end

    def output_times(self) -> list[float]:
        """t_start + k·interval below t_end, then t_end: whole remaps all (the scene checks that
        the interval and the span are whole multiples of the remap period)."""
        t = self.scene.time
        return resources.output_times(t.start, t.end, t.interval)

    @property
    def bound(self) -> tuple[float, str]:
        """max|Ā| at which the run stops, and why (inf: none)."""
        value = self.scene.stop.max_amplitude
        return (value, "stop.max_amplitude") if value > 0 else (math.inf, "")


@dataclass
class BoxResult(JobResult):
    """What a shearing-box run did: a :class:`~granular_tdgl.jobs.job.JobResult` of a
    :class:`BoxProblem` (``blow_up`` stays None: the hydrodynamics does not blow up, it stops),
    with the rejected steps and the steps that needed the dense column of a layer."""

    problem: BoxProblem
    rejected: int = 0
    dense: int = 0

    def summary_lines(self) -> list[str]:
        return _summary_lines(self)


def build(
    scene: BoxScene,
    guard: Callable[[resources.Estimate], None] | None = None,
    max_memory: float | None = None,
) -> BoxProblem:
    """The box, its initial state and the carrier of a shearing-box scene.

    Args:
        scene: a validated shearing-box scene.
        guard: called with the run's :class:`~granular_tdgl.resources.Estimate` before anything
            grid-sized is allocated (it raises to refuse).
        max_memory: the memory limit in bytes (default half of the memory available).
    """
    m = scene.model
    flow = GranularShear(e=m.e, nu0=m.nu0, eps=m.eps, g=m.g, transport=m.transport)
    q = float(flow.q_c) if m.q is None else float(m.q)
    sizes = lengths(scene, q)
    box_lengths = (sizes[0] / m.eps, sizes[1] / m.eps)
    count = sizes[1] * q / (2.0 * math.pi)
    if abs(count - round(count)) > 1e-9 * count or round(count) < 1:
        msg = (
            f"domain.length[1] = {scene.domain.length[1]!r} (ζ) holds {count:.6g} carrier "
            "wavelengths 2π/q_c; the shearing box needs a whole number"
        )
        raise SceneError(msg)
    if guard is not None:
        guard(resource_estimate(scene))
    box = ShearingBoxDNS(
        flow, box_lengths, tuple(scene.domain.points), dissipation=scene.box.dissipation,
        dealias=scene.box.dealias, max_memory=max_memory,
    )  # fmt: skip
    grid = pde.CartesianGrid([(0.0, s) for s in sizes], list(scene.domain.points), periodic=True)
    unit = sizes[1] / scene.domain.length[1]
    noise_only = dataclasses.replace(scene.initial, kind="noise")  # a layer's perturbation
    shaped = (
        scene if scene.initial.kind != "layer" else dataclasses.replace(scene, initial=noise_only)
    )
    raw = initial_state(shaped, grid, unit).data
    amplitude = _in_band(raw, round(count), scene.box.dealias)
    initial = fields_from_amplitude(box, amplitude, q)
    notes = [
        f"box {box_lengths[0]:.6g} × {box_lengths[1]:.6g} particle diameters "
        f"({scene.domain.length[0]:g} × {scene.domain.length[1]:g} {scene.domain.unit}), "
        f"{box.grid_.points[0]} × {box.grid_.points[1]} modes, 2/3-rule fraction "
        f"{scene.box.dealias:.4g}; carrier q = {q:.4g} ({round(count)} wavelengths across)",
        f"initial Ā ({scene.initial.kind}): rms {np.sqrt(np.mean(np.abs(raw) ** 2)):.4g} on the "
        f"grid, {np.sqrt(np.mean(np.abs(amplitude) ** 2)):.4g} in the band the box carries "
        "(|k_ζ| < q/2, de-aliased k_ξ), on the layering carrier (every mode on the k_x = 0 "
        "layering eigenvector of its k_y)",
    ]
    if scene.initial.kind == "layer":
        initial = _add_layer(scene, box, initial)
        notes.append(
            f"plus the x-independent state of {str(initial_path(scene))!r} (initial.kind = "
            "'layer'); Ā is then its perturbation"
        )
    return BoxProblem(scene, box, q, amplitude, initial, grid, notes)


def resource_estimate(scene: BoxScene) -> resources.Estimate:
    """Memory (the stepper's arrays, the dense column of a layer), disk and frames of a run."""
    nx, ny = scene.domain.points
    n = nx * ny
    t = scene.time
    frames = resources.frame_count(t.start, t.end, t.interval)
    dense = 3 * resources.FLOAT * (4 * ny) ** 2  # its Jacobian, projector product and LU
    parts = {"stepper arrays": STATE_BYTES * n, "dense column (a layer's W)": dense,
             "output times": int(resources.FLOAT * frames)}  # fmt: skip
    frame = (
        resources.COMPLEX * n  # Ā
        + 4 * resources.FLOAT * n  # the laboratory fields
        + 4 * resources.COMPLEX * (nx // 2 + 1) * ny  # the spectra
        + 3 * resources.FLOAT
    )
    return resources.Estimate(
        int(min(sum(parts.values()), 2**62)), int(min(frames * frame, 2**62)),
        int(min(frames, 2**62)), parts, smaller="fewer domain.points",
    )  # fmt: skip


def _in_band(amplitude: np.ndarray, wavelengths: int, dealias: float) -> np.ndarray:
    """Ā kept on |n_ζ| < M/2 (M carrier wavelengths across the box) and the de-aliased n_ξ."""
    nx, ny = amplitude.shape
    index_x = np.fft.fftfreq(nx, 1.0 / nx)
    index_y = np.fft.fftfreq(ny, 1.0 / ny)
    keep = (np.abs(index_x) <= dealias * nx / 2)[:, None] & (np.abs(index_y) < wavelengths / 2)
    return np.fft.ifft2(np.fft.fft2(amplitude) * keep)


def _add_layer(
    scene: BoxScene, box: ShearingBoxDNS, perturbation: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """The x-independent state (ν, u − εy, w, θ) of ``initial.path`` plus the perturbation."""
    path = initial_path(scene)
    ny = box.grid_.points[1]
    try:
        layer = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as err:
        msg = f"initial.path: {str(path)!r} is not a readable .npy array: {err}"
        raise SceneError(msg) from None
    if layer.shape != (4, ny) or layer.dtype.kind not in "if":
        msg = (
            f"initial.path: {str(path)!r} holds {layer.dtype} of shape {layer.shape}; a layer "
            f"is (ν, u − εy, w, θ) of shape (4, {ny}) (domain.points[1]), finite"
        )
        raise SceneError(msg)
    bad = ~np.isfinite(layer)
    if bad.any():
        field_, point = (int(i[0]) for i in np.nonzero(bad))
        msg = (
            f"initial.path: {str(path)!r} holds {int(bad.sum())} non-finite values (the first "
            f"{float(layer[field_, point])}, {FIELDS[field_]} at y index {point}); a layer must "
            "be finite"
        )
        raise SceneError(msg)
    base = {"nu": box.nu0, "u": 0.0, "w": 0.0, "theta": box.theta0}
    return {
        name: perturbation[name] + (row - base[name])[None, :]
        for name, row in zip(FIELDS, layer, strict=True)
    }


class BoxJob(Job):
    """A shearing-box scene as a job: a :class:`hydro.box_integrate.BoxStepper` advanced from
    one output time to the next."""

    def __init__(self, scene: BoxScene) -> None:
        super().__init__(scene)
        self.stepper: BoxStepper | None = None

    @property
    def tau(self) -> float:
        return self.scene.time.start if self.stepper is None else self.stepper.tau

    def build(
        self, path: Path, guard: Callable[[resources.Estimate], None], max_memory: float | None
    ) -> None:
        self.result = BoxResult(build(self.scene, guard, max_memory), path)

    def _options(self) -> dict[str, object]:
        scene = self.scene
        return {"rtol": scene.solver.tolerance, "atol": scene.box.atol, "scheme": scene.box.scheme}

    def create(self, path: Path) -> RunFile:
        problem, scene = self.result.problem, self.scene
        box = problem.box
        nx, ny = box.grid_.points
        extras = {
            "fields": ((4, nx, ny), float),
            "spectra": ((4, nx // 2 + 1, ny), complex),
            "strain": ((), float),
        }
        info = {"scene": scene.to_dict(), "t_start": problem.t_start, "status": "running",
                "stop": "", "kind": "shearing-box"}  # fmt: skip
        self.stepper = BoxStepper(
            box, box.conservative(problem.initial), tau=problem.t_start, h=scene.time.dt,
            **self._options(),
        )  # fmt: skip
        storage = RunFile.create(path, pde.ScalarField(problem.grid, 0j), info, extras)
        _write_frame(problem, storage, self.stepper)
        return storage

    def reopen(self, storage: RunFile) -> float:
        tau, _, h = storage.last()
        spectra, strain = storage.row("spectra"), float(storage.row("strain"))
        self.stepper = BoxStepper(
            self.result.problem.box, spectra, tau=tau, strain=strain, h=h, **self._options()
        )
        return tau

    @contextmanager
    def stepping(self, bar: object) -> Iterator[None]:
        with one_blas_thread():
            yield

    def advance(self, t_next: float, storage: RunFile, shown: Callable[[float], None]) -> str:
        problem, result, stepper = self.result.problem, self.result, self.stepper
        before = stepper.tau
        outcome, why = stepper.advance(t_next, shown)
        if outcome != "tau_end":
            result.status = "stopped"
            result.stop = f"stopped at τ = {stepper.tau:.6g}: {why} (the last frame is τ = "
            result.stop += f"{before:.6g})"
            return why
        _write_frame(problem, storage, stepper)
        reason = _stop_reason(problem, storage, stepper, result)
        if reason:
            result.status, result.stop = "stopped", reason
            return reason.split(":")[0]
        return ""

    def finish(self) -> None:
        result, stats = self.result, self.stepper.stats
        result.steps, result.rejected, result.dense = (
            stats["steps"],
            stats["rejected"],
            stats["dense"],
        )
        if result.dense == 0 and result.steps:
            result.skipped.append(
                "the dense Jacobian of the x-averaged column: the mean state stayed within 1 % "
                "of uniform, where the uniform-state blocks are that Jacobian "
                "(hydro.box_integrate.LAYER)"
            )

    def plots(self, path: Path) -> list[Path]:
        return _plots(self.result.problem, path)


def _write_frame(problem: BoxProblem, storage: RunFile, stepper: BoxStepper) -> None:
    """The frame at the stepper's τ: Ā, the laboratory fields and the stepper's state."""
    tau, spectra, strain, h = stepper.state()
    fields = stepper.primitive()
    amplitude = envelope(problem.box, fields, problem.q)
    with deferred_sigint():
        storage.append(
            amplitude, tau, h, fields=np.stack([fields[n] for n in FIELDS]), spectra=spectra,
            strain=strain,
        )  # fmt: skip


def _relative(problem: BoxProblem, fields: np.ndarray) -> dict[str, float]:
    """max|δf|/scale of every field: ν0 for ν, √θ0 for u and w, θ0 for θ."""
    box = problem.box
    scales = (box.nu0, math.sqrt(box.theta0), math.sqrt(box.theta0), box.theta0)
    return {
        name: float(np.abs(f).max() / s) for name, f, s in zip(FIELDS, fields, scales, strict=True)
    }


def _stop_reason(
    problem: BoxProblem, storage: RunFile, stepper: BoxStepper, result: BoxResult
) -> str:
    """Why the run stops at this frame (``stop.validity``, ``stop.max_amplitude``,
    ``stop.steady``), or ""."""
    stop, tau = problem.scene.stop, stepper.tau
    relative = _relative(problem, storage.row("fields"))
    amplitude = float(np.abs(storage.row("data")).max())
    worst = max(relative, key=relative.get)
    reason = ""
    if stop.validity > 0 and relative[worst] >= stop.validity:
        reason = (
            f"stopped at τ = {tau:.6g}: max|δ{RELATIVE[worst]}| = {relative[worst]:.4g} reached "
            f"stop.validity = {stop.validity:g} (a field {100 * stop.validity:g} % off its base "
            "value: the TDGL's expansion is not valid beyond; 0 lets the DNS go on)"
        )
    elif stop.max_amplitude > 0 and amplitude >= stop.max_amplitude:
        reason = (
            f"stopped at τ = {tau:.6g}: max|Ā| = {amplitude:.4g} reached stop.max_amplitude = "
            f"{stop.max_amplitude:g}"
        )
    if not reason and stop.steady > 0:
        rate, sigma = stepper.relative_rate(), abs(carrier_growth_rate(problem.box, problem.q))
        if rate < stop.steady * sigma:
            reason = (
                f"stopped at τ = {tau:.6g}: a steady state (stop.steady): the relative rate of "
                f"change in the sheared frame, {rate:.3g} per unit τ, is below stop.steady·|σ_c| "
                f"= {stop.steady:g} × {sigma:.4g}"
            )
    if reason:
        result.breakdown = {"tau": tau, "max_amplitude": amplitude, **relative}
    return reason


def carrier_growth_rate(box: ShearingBoxDNS, q: float) -> float:
    """σ_c per unit τ: the largest real part of the k_x = 0 block 𝓛0(0, εq) of the box (its
    own linearisation at the carrier's k_y)."""
    mode = round(box.grid_.lengths[1] * box.eps * q / (2.0 * math.pi))
    return float(np.linalg.eigvals(box.blocks(0.0)[0, mode]).real.max())


def _plots(problem: BoxProblem, path: Path) -> list[Path]:
    """|Ā| and arg Ā, the DNS's δν(x, y) in the laboratory frame, and max|Ā|(τ)."""
    from . import plots
    from .reconstruct import AreaFraction

    storage = RunFile(path)
    times, peaks, data = storage.history()
    fields = storage.row("fields")
    out, scene, box = path.parent, problem.scene, problem.box
    point = parameter_point(scene)
    sizes = tuple(b[1] for b in problem.grid.axes_bounds)
    x, y = box.grid()
    eps = box.eps
    nu = AreaFraction(box.nu0 + fields[0], eps * y[0], eps * x[:, 0], eps)
    bound, reason = problem.bound
    return [
        plots.plot_amplitude(data, sizes, times[-1], point, out / PLOTS[0],
                             what=f"the DNS projected on the layering mode, Ā at τ = "
                             f"{times[-1]:.6g}"),
        plots.plot_area_fraction(nu, box.nu0, times[-1], point, out / PLOTS[1],
                                 what=f"area fraction of the DNS at τ = {times[-1]:.6g}, "
                                 "laboratory frame"),
        plots.plot_history(times, peaks, bound, reason or "none", point, out / PLOTS[2],
                           end=problem.t_end),
    ]  # fmt: skip


def _summary_lines(result: BoxResult) -> list[str]:
    """The summary's head: the box, what was computed, the envelope's structure at the first
    and last frame, the paper's hybrid TDGL and the hydrodynamics in one line each."""
    from .compare.verdict import point_line

    p, scene = result.problem, result.problem.scene
    lines = [
        f"scene {scene.name!r}: granular model, shearing-box DNS of eq:hy1–eq:hy4 "
        f"(Lees–Edwards, sheared Fourier modes, {scene.box.scheme})",
        f"  {dissipation_line(scene.model.e, scene.model.eps, scene.box.dissipation)}",
    ]
    lines += [f"  {note}" for note in p.notes]
    lines.append(
        computed_line(
            result,
            p.t_start,
            f"{result.steps} steps ({result.rejected} rejected; rtol "
            f"{scene.solver.tolerance:g}), frames every Δτ = {scene.time.interval:g} (whole "
            "remaps: the laboratory grid is the sheared one)",
        )
    )
    lines.append(status_line(result))
    storage = RunFile(result.path)
    times, _, _ = storage.history()
    dx = p.box.grid_.lengths[0] / p.box.grid_.points[0]
    k = p.box.eps * p.q
    wavelength = 2.0 * math.pi / k
    first, last = (structure(storage.row("data", i), dx, k) for i in (0, -1))
    for label, tau, s in (("first", times[0], first), ("last", times[-1], last)):
        length = s["length"] / wavelength
        shown = f"{length:.3g} λ" if length < 1e3 * scene.domain.length[0] else "∞ (x-independent)"
        lines.append(
            f"envelope at the {label} frame, τ = {tau:.6g}: rms|Ā| = {s['rms']:.4g}, "
            f"ξ-coherence C = {s['coherence']:.3f}, ℓ_ξ = {shown}, band tilt {s['tilt']:.2f}°"
        )
    lines.append(_paper_line(p))
    if len(times) > 1 and first["rms"] > 0 and last["rms"] > 0:
        before = structure(storage.row("data", -2), dx, k)["rms"]
        rate = math.log(last["rms"] / before) / (times[-1] - times[-2])
        lines.append(
            f"this DNS: rms|Ā| {first['rms']:.3g} → {last['rms']:.3g} over τ ∈ "
            f"[{times[0]:.6g}, {times[-1]:.6g}], growing at {rate:.4g} over the last interval; "
            f"ξ-coherence {first['coherence']:.3f} → {last['coherence']:.3f} (docs/hydro.md, "
            "'The 2D question')"
        )
    flow = p.box.flow
    lines.append(point_line(flow, p.q))
    if result.breakdown is not None:
        b = result.breakdown
        parts = ", ".join(f"max|δ{RELATIVE[n]}| = {b[n]:.3g}" for n in FIELDS)
        lines.append(
            f"at the stop: τ = {b['tau']:.6g}, max|Ā| = {b['max_amplitude']:.4g} ({parts})"
        )
    return lines


def _paper_line(problem: BoxProblem) -> str:
    """What the paper's hybrid TDGL (eq:hybrid_GL5_red, analytic coefficients) says here."""
    from tdgl.core.wellposedness import negative_d1

    c = problem.box.flow.tdgl("analytic", q=problem.q)
    window = negative_d1(c, (problem.t_start, max(problem.t_end, 2.0))).stretches
    where = (
        f"d̄1 < 0 (ill posed along ξ) on {len(window)} stretches in τ ∈ [{window[0][0]:.3g}, "
        f"{window[-1][1]:.3g}]"
        if window
        else "d̄1 ≥ 0 throughout"
    )
    ending = "blow-up" if c.beta > 0 and c.gamma >= 0 else "saturation"
    return (
        f"paper (hybrid TDGL eq:hybrid_GL5_red, Table 2): σ_c = {c.sigma_c:.4g}, {where}, the "
        f"ξ-structure then frozen; β̄ = {c.beta:.4g}, γ̄ = {c.gamma:.4g}: {ending}"
    )
