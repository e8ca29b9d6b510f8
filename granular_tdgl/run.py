"""The main job: run a scene with a progress bar, writing HDF5 as it goes, resumable.

Design (docs/scenes.md):

* The run is cut into segments at the output times t_k = t_start + k·interval. Each segment
  is one :func:`tdgl.solve` call from the stored state at t_k, with the ξ-term drop time fixed
  once for the whole run (``hybrid_cutoff``), starting with the step the previous segment
  ended with (the solver's ``dt_next``, stored with each frame; ``time.dt`` for the first),
  so the step sequence of a segment depends only on what its frame stores: a resumed run
  repeats the uninterrupted one exactly, and the step size is not restarted per segment.
* Frames go into ``run.h5`` through :class:`~granular_tdgl.runfile.RunFile` (py-pde's storage
  layout; the file is closed after every frame). SIGINT is deferred while a frame is written,
  so Ctrl-C stops the run between writes; the file then ends with the last complete frame. A
  hard stop during a write at worst leaves a row beyond the frame count, which readers ignore
  and ``--resume`` overwrites.
* The run stops early at the validity bound, where a reconstructed field is ``stop.validity``
  (10 %) off its base value: the solver's ``stop_amplitude`` is set to that amplitude
  (:func:`granular_tdgl.problem.build`), the solver ends with :class:`~tdgl.AmplitudeStop`, and
  the state at which it is exceeded is stored as the last frame.
"""

from __future__ import annotations

import contextlib
import math
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pde

from tdgl.core.errors import AmplitudeStop, BlowUpError
from tdgl.core.solver import solve

from . import resources
from .lock import LOCKFILE, output_lock, prepare_directory
from .problem import VALIDITY_BOUND, Problem, build, lengths
from .progress import compile_status, run_bar, stopped
from .runfile import RunFile, RunFileError
from .scene import Scene, SceneError, differences, flat, parameter_point, scene_from_dict

FILENAME = "run.h5"
PLOTS = ("amplitude.png", "area_fraction.png", "history.png")


class OutputExistsError(ValueError):
    """The output exists and neither overwriting nor resuming was asked for."""


@dataclass
class RunResult:
    """What a run did.

    Args:
        problem: the concrete problem.
        path: the HDF5 file.
        status: "running" (while it runs), then "complete" (time.end reached), "stopped"
            (the stop amplitude or a blow-up ended it; ``stop`` says which), "interrupted"
            (SIGINT; resumable) or "failed" (an error; the file says so).
        stop: the sentence saying why the run ended.
        breakdown: τ, max|Ā| and the relative perturbations where it stopped at its stop
            amplitude (the validity bound, or ``stop.max_amplitude``).
        skipped: what the solver skipped, and why (merged over segments).
        files: every file written.
        startup: seconds before the first step (from ``started``: imports, coefficients,
            set-up, the first frame written).
        stepping: seconds of stepping and writing.
        plotting: seconds spent on the plots.
        steps: accepted solver steps of this invocation.
        blow_up: τ of a blow-up that ended the run (None if none).
        arithmetic: which arithmetic the solver stepped in (real or complex FFTs, and why).
        resumed_at: the τ a resumed run continued from.
    """

    problem: Problem
    path: Path
    status: str = "running"
    stop: str = ""
    breakdown: dict[str, float] | None = None
    skipped: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    startup: float = 0.0
    stepping: float = 0.0
    plotting: float = 0.0
    steps: int = 0
    blow_up: float | None = None
    arithmetic: str = ""
    resumed_at: float | None = None


@contextmanager
def deferred_sigint() -> Iterator[None]:
    """Hold SIGINT back while the block runs; raise KeyboardInterrupt after it if one came."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: pending.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if pending:
        raise KeyboardInterrupt


def stored_scene(path: Path) -> Scene:
    """The scene a run file was written from."""
    return scene_from_dict(RunFile(path).attributes()["scene"])


def run(
    scene: Scene,
    *,
    out: Path | None = None,
    overwrite: bool = False,
    resume: bool = False,
    progress: bool = True,
    plots: bool | None = None,
    started: float | None = None,
    max_memory: float | None = None,
) -> RunResult:
    """Run a scene (or resume it) and write ``run.h5`` and the plots (a shearing-box scene:
    :mod:`granular_tdgl.box_job`, a :class:`~granular_tdgl.box_job.BoxResult`).

    The output directory is locked for the whole run (:mod:`granular_tdgl.lock`): a second
    process on it fails at once and changes nothing.

    Args:
        scene: the scene (with ``resume``, it must compute what the stored one computes).
        out: the output directory (default ``scene.output.directory``).
        overwrite: replace an existing run (its file and plots, as a whole).
        resume: continue the run stored in the output directory.
        progress: show a progress bar (stderr).
        plots: write the PNG plots (default ``scene.output.plots``).
        started: ``time.perf_counter()`` at program start, to count imports in the start-up.
        max_memory: refuse a run needing more bytes of memory (default: half of the memory
            available, :mod:`granular_tdgl.resources`).

    Returns:
        What was done; the state of every frame is in the file.
    """
    started = time.perf_counter() if started is None else started
    out = Path(scene.output.directory if out is None else out)
    created = not out.exists()
    prepare_directory(out)
    try:
        return _run_in(scene, out, overwrite, resume, progress, plots, started, max_memory)
    except BaseException:
        if created and not (out / FILENAME).exists():  # refused before any frame: leave no trace
            (out / LOCKFILE).unlink(missing_ok=True)
            with contextlib.suppress(OSError):
                out.rmdir()
        raise


def _run_in(
    scene: Scene, out: Path, overwrite: bool, resume: bool, progress: bool,
    plots: bool | None, started: float, max_memory: float | None,
) -> RunResult:  # fmt: skip
    """Checks, build and run with the output directory locked."""
    path = out / FILENAME
    with output_lock(out):
        if resume:
            _check_resumable(scene, path)
        elif not overwrite:
            existing = [p for p in (FILENAME, *PLOTS) if (out / p).exists()]
            if existing:
                msg = (
                    f"{str(out)!r} already holds {', '.join(existing)}; pass --overwrite to "
                    "replace it or --resume to continue it"
                )
                raise OutputExistsError(msg)

        def guard(need: resources.Estimate) -> None:
            resources.check(need, out, max_memory)

        if scene.is_box:
            from . import box_job

            problem = box_job.build(scene, guard, max_memory)
        else:
            problem = build(scene, guard)
        if not resume:
            for name in (FILENAME, *PLOTS):
                (out / name).unlink(missing_ok=True)
        if scene.is_box:
            return box_job.run_locked(problem, path, resume, progress, plots, started)
        return _run_locked(problem, path, resume, progress, plots, started)


def _run_locked(
    problem: Problem, path: Path, resume: bool, progress: bool, plots: bool | None,
    started: float,
) -> RunResult:  # fmt: skip
    """The run itself, with the output directory locked."""
    scene = problem.scene
    result = RunResult(problem, path)
    storage, state, t, index, dt = _open_storage(problem, path, resume, result)
    result.startup = time.perf_counter() - started
    times = problem.output_times()
    begun = time.perf_counter()
    bar = run_bar(scene.name, problem.t_start, problem.t_end, t, progress)
    try:
        if result.status == "running":
            with compile_status(bar, scene.name) as compiling:
                for t_next in times[index + 1 :]:
                    state, t, dt = _segment(problem, storage, state, t, t_next, dt, result)
                    bar.update(t - bar.n - problem.t_start)
                    compiling.settle()
                    if result.status != "running":
                        stopped(bar, scene.name, _bar_stop(problem, result, t))
                        break
                else:
                    result.status = "complete"
    except KeyboardInterrupt:
        result.status = "interrupted"
        result.stop = f"interrupted (SIGINT) after τ = {t:.6g}; continue with --resume"
    except BaseException as err:
        result.status = "failed"
        result.stop = f"failed after τ = {t:.6g}: {err}"
        raise
    finally:
        bar.close()
        with deferred_sigint():
            storage.set_attributes(
                status=result.status, stop=result.stop, breakdown=result.breakdown
            )
    result.stepping = time.perf_counter() - begun
    if not result.stop:
        result.stop = f"reached time.end = {problem.t_end:.6g}"
    if (scene.output.plots if plots is None else plots) and result.status != "interrupted":
        begun = time.perf_counter()
        result.files.extend(_plots(problem, path))
        result.plotting = time.perf_counter() - begun
    result.files.insert(0, path)
    return result


def _bar_stop(problem: Problem, result: RunResult, tau: float) -> str:
    """Why the run ended early, for its progress bar."""
    if result.blow_up is not None:
        return f"blow-up at τ = {tau:.4g}"
    return f"stopped at the validity bound max|Ā| = {problem.bound[0]:.4g} (τ = {tau:.4g})"


def _check_resumable(scene: Scene, path: Path) -> None:
    """The stored run is readable and was written from a scene computing the same."""
    try:
        stored = stored_scene(RunFile.existing(path).path)
    except RunFileError as err:
        msg = f"--resume: {err}"
        raise OutputExistsError(msg) from None
    except SceneError as err:
        msg = f"--resume: the scene stored in {str(path)!r} is not valid here ({err})"
        raise OutputExistsError(msg) from None
    changed = differences(stored, scene)
    if changed:
        shown = ", ".join(
            f"{key} (stored {flat(stored).get(key)!r}, now {flat(scene).get(key)!r})"
            for key in changed[:5]
        )
        more = f" and {len(changed) - 5} more" if len(changed) > 5 else ""
        msg = f"--resume: the scene differs from the one stored in {str(path)!r}: {shown}{more}"
        raise OutputExistsError(msg)


def _open_storage(
    problem: Problem, path: Path, resume: bool, result: RunResult
) -> tuple[RunFile, pde.ScalarField, float, int, float]:
    """Start (or reopen) the file; return it, the state, the time, the output index and the
    first trial step (``time.dt`` at the start, the stored next step on resume)."""
    times = problem.output_times()
    if not resume:
        info = {
            "scene": problem.scene.to_dict(),
            "t_start": problem.t_start,
            "status": "running",
            "stop": "",
        }
        with deferred_sigint():
            storage = RunFile.create(path, problem.state, info)
            storage.append(problem.state.data, problem.t_start, problem.scene.time.dt)
        return storage, problem.state.copy(), problem.t_start, 0, problem.scene.time.dt
    storage = RunFile(path)
    attributes = storage.attributes()
    t, data, dt_next = storage.last()
    state = pde.ScalarField(problem.state.grid, data, label="A", dtype=complex)
    result.resumed_at = t
    if attributes.get("status") in ("complete", "stopped"):
        result.status, result.stop = attributes["status"], attributes.get("stop", "")
        result.breakdown = attributes.get("breakdown")
        problem.notes.append("--resume: this run had already finished; nothing was computed")
    index = int(np.argmin(np.abs(np.asarray(times) - t)))
    if times[index] != t and result.status not in ("complete", "stopped"):
        msg = f"--resume: the last stored τ = {t!r} is not an output time of the scene"
        raise OutputExistsError(msg)
    return storage, state, t, index, problem.scene.time.dt if dt_next is None else dt_next


def _segment(
    problem: Problem,
    storage: RunFile,
    state: pde.ScalarField,
    t: float,
    t_next: float,
    dt: float,
    result: RunResult,
) -> tuple[pde.ScalarField, float, float]:
    """One solver call from t to t_next, starting with the step ``dt`` the previous segment
    ended with; store the frame and the next step; note a stop at the bound."""
    options = {**problem.options, "dt": dt}
    dt_next = dt
    try:
        state, info = solve(problem.eq, state, (t, t_next), ret_info=True, **options)
    except (AmplitudeStop, BlowUpError) as err:
        result.steps += err.statistics.steps
        skipped = err.statistics.skipped
        err = _locate_bound(problem, state, t, dt, err, result)
        state, t_next = err.state, float(err.t)
        bound, reason = problem.bound
        amplitude = float(np.abs(state.data).max())
        result.status = "stopped"
        if isinstance(err, AmplitudeStop):
            result.stop = (
                f"stopped at τ = {t_next:.6g}: max|Ā| = {amplitude:.4g} reached the "
                f"bound {bound:.4g} ({reason})"
            )
            result.breakdown = _breakdown(problem, state.data, t_next)
        else:
            result.stop = f"blow-up at τ = {t_next:.6g}: {err}"
            result.blow_up = t_next
    else:
        if not info["controller"].get("successful", True):
            raise KeyboardInterrupt  # py-pde's controller caught Ctrl-C: discard the segment
        steps = int(info["solver"].get("steps", 0))
        if steps == 0:
            msg = f"the solver took no step from τ = {t:.6g} to {t_next:.6g} (internal error)"
            raise RuntimeError(msg)
        result.steps += steps
        result.arithmetic = str(info["solver"].get("arithmetic", result.arithmetic))
        dt_next = float(info["solver"]["dt_next"])
        skipped = info["solver"]["skipped"]
    for item in skipped:
        if item not in result.skipped:
            result.skipped.append(item)
    state = pde.ScalarField(state.grid, state.data, label="A", dtype=complex)
    with deferred_sigint():
        storage.append(state.data, t_next, dt_next)
    return state, t_next, dt_next


def _locate_bound(
    problem: Problem,
    state: pde.ScalarField,
    t: float,
    dt: float,
    err: AmplitudeStop | BlowUpError,
    result: RunResult,
) -> AmplitudeStop | BlowUpError:
    """Where the stop amplitude ended the run: the step that crossed it, again with steps
    ≤ (τ_stop − t)/100.

    The adaptive step that crossed the bound may be long (the granular growth is slow), so
    its end overshoots the bound; repeating that step, from the last state within the bound
    (``err.before``; the segment's start t if unknown), with a capped step puts the reported
    breakdown within about 1% of the segment's span from t to the crossing. Blow-ups are
    returned unchanged. The steps are added to ``result.steps``.
    """
    if not isinstance(err, AmplitudeStop) or not err.t > t:
        return err
    cap = (float(err.t) - t) / 100.0
    start, initial = (t, state) if err.before is None else err.before
    options = {**problem.options, "dt": min(dt, cap), "dt_max": cap}
    try:
        _, info = solve(problem.eq, initial, (float(start), float(err.t)), ret_info=True,
                        **options)  # fmt: skip
    except (AmplitudeStop, BlowUpError) as closer:
        result.steps += closer.statistics.steps
        if isinstance(closer, AmplitudeStop):
            return closer
        raise
    result.steps += int(info["solver"]["steps"])
    return err


def _breakdown(problem: Problem, data: np.ndarray, tau: float) -> dict[str, float]:
    """τ, max|Ā| and the relative perturbation of each field where the run stopped."""
    amplitude = float(np.abs(data).max())
    report = {"tau": tau, "max_amplitude": amplitude}
    if problem.carrier is not None:
        for name, per_unit in problem.carrier.relative_perturbation().items():
            report[name] = per_unit * amplitude
    return report


def _plots(problem: Problem, path: Path) -> list[Path]:
    """The PNG plots of the last frame and the history."""
    from . import plots
    from .reconstruct import area_fraction, refinement

    times, peaks, data = RunFile(path).history()
    out, scene = path.parent, problem.scene
    carrier = problem.carrier
    sizes = lengths(scene, carrier.q_c if carrier else scene.model.q_c)
    point = parameter_point(scene)
    cutoff = problem.options.get("hybrid_cutoff")
    if data.ndim == 2 and cutoff is not None and cutoff <= times[-1]:
        point += f"\nξ-terms dropped from τ = {cutoff:.4g} on: the ξ-structure is the initial one"
    files = [plots.plot_amplitude(data, sizes, times[-1], point, out / PLOTS[0], problem.bound)]
    if carrier is not None:
        factors = [1] * data.ndim
        factors[-1] = refinement(
            data.shape[-1], sizes[-1], carrier.q_c, scene.output.points_per_wavelength
        )
        nu = area_fraction(data, sizes, carrier, tuple(factors))
        files.append(plots.plot_area_fraction(nu, carrier.nu0, times[-1], point, out / PLOTS[1]))
    bound, reason = problem.bound
    files.append(
        plots.plot_history(times, peaks, bound, reason, point, out / PLOTS[2], end=problem.t_end)
    )
    return files


def summary(result: RunResult) -> str:
    """The run's report: what was computed, what was skipped and why, where the files are."""
    if result.problem.scene.is_box:
        from .box_job import summary as box_summary

        return box_summary(result)
    p, scene = result.problem, result.problem.scene
    grid = p.state.grid
    shape = " × ".join(str(n) for n in grid.shape)
    box = " × ".join(f"[0, {b[1]:.5g}]" for b in grid.axes_bounds)
    axes = "(ξ, ζ)" if grid.dim == 2 else "ζ"
    lines = [
        f"scene {scene.name!r}: {scene.model.kind} model, {scene.equation.kind} "
        f"{scene.equation.order} TDGL ({p.eq.equation_label})",
        f"  ∂τA = {p.eq.expression}",
        f"  grid {shape} on {box} in {axes}; initial {scene.initial.kind}",
    ]
    lines += [f"  {note}" for note in p.notes]
    lines.append(
        computed_line(
            result,
            p.t_start,
            f"{result.steps} {scene.solver.method.upper()} steps (tolerance "
            f"{scene.solver.tolerance:g}, embedded error estimate, "
            f"{result.arithmetic or 'complex'} arithmetic), frames every "
            f"Δτ = {scene.time.interval:g}",
        )
    )
    lines.append(f"status: {result.status}: {result.stop}")
    if result.breakdown is not None:
        b = result.breakdown
        parts = ", ".join(
            f"|δ{k}|/base = {v:.3g}" for k, v in b.items() if k not in ("tau", "max_amplitude")
        )
        what = p.bound[1]
        if what.startswith(VALIDITY_BOUND):  # say which criterion: not hydro-check's
            what = (
                f"{VALIDITY_BOUND} (a field {100 * scene.stop.validity:g} % off its base value;"
                " not hydro-check's nonlinear departure, the growth rate 10 % off σ)"
            )
        lines.append(
            f"{what}: τ = {b['tau']:.6g}, max|Ā| = {b['max_amplitude']:.4g}"
            + (f" ({parts})" if parts else "")
        )
    elif result.status == "complete" and math.isfinite(p.bound[0]):
        lines.append(
            f"not stopped within the span (stop at max|Ā| = {p.bound[0]:.4g}: {p.bound[1]})"
        )
    lines += summary_tail(result)
    return "\n".join(lines)


def computed_line(result: RunResult, t_start: float, work: str) -> str:
    """The summary's "computed:" line: where the run started (or resumed) and ``work``, or
    that nothing was computed (a resumed run that had already finished)."""
    if result.steps == 0 and result.resumed_at is not None:
        return "computed: nothing (the stored run had already finished)"
    start = (
        f"resumed at τ = {result.resumed_at:.6g}"
        if result.resumed_at is not None
        else f"from τ = {t_start:.6g}"
    )
    return f"computed: {start}, {work}"


def summary_tail(result: RunResult) -> list[str]:
    """The summary's last lines: what was skipped, the files, the wall time."""
    lines = ["skipped:" + ("" if result.skipped else " nothing")]
    lines += [f"  - {item}" for item in result.skipped]
    lines.append("files:")
    lines += [f"  {f}" for f in result.files]
    lines.append(
        f"wall time: start-up {result.startup:.2f} s, stepping {result.stepping:.2f} s, "
        f"plots {result.plotting:.2f} s"
    )
    return lines
