"""The one driver of every job (:mod:`.job`): lock, overwrite or resume, guard, loop, Ctrl-C.

* The output directory is locked for the whole run (:mod:`granular_tdgl.lock`): a second
  process on it fails at once and changes nothing. A directory the run created is removed
  again if the run is refused before its first frame.
* Without ``overwrite`` or ``resume`` an existing run file or plot is refused; ``overwrite``
  replaces the run as a whole; ``resume`` continues the stored run, if it was written from a
  scene computing the same (:func:`granular_tdgl.scene.differences`) and its last frame is at
  an output time of the scene (a run that had finished is reported, not recomputed).
* The memory, disk and frame count of the run are checked before anything grid-sized is
  allocated (:mod:`granular_tdgl.resources`).
* Frames are appended with SIGINT deferred, so Ctrl-C stops the run between writes: the file
  then ends with the last complete frame and says ``status = "interrupted"``; the caller
  (the command line) exits with 130.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

import numpy as np

from .. import resources
from ..lock import LOCKFILE, output_lock, prepare_directory
from ..progress import run_bar, stopped
from ..runfile import RunFile, RunFileError
from ..scene import Scene, SceneError, differences, flat, scene_from_dict
from .job import FILENAME, PLOTS, Job, JobResult, deferred_sigint


class OutputExistsError(ValueError):
    """The output exists and neither overwriting nor resuming was asked for (or the stored
    run cannot be resumed)."""


def stored_scene(path: Path) -> Scene:
    """The scene a run file was written from."""
    return scene_from_dict(RunFile(path).attributes()["scene"])


def drive(
    job: Job,
    *,
    out: Path | None = None,
    overwrite: bool = False,
    resume: bool = False,
    progress: bool = True,
    plots: bool | None = None,
    started: float | None = None,
    max_memory: float | None = None,
) -> JobResult:
    """Run a job (or resume it) and write ``run.h5`` and the plots.

    Args:
        job: the job of a validated scene.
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
    out = Path(job.scene.output.directory if out is None else out)
    created = not out.exists()
    prepare_directory(out)
    try:
        with output_lock(out):
            _prepare(job, out, overwrite, resume, max_memory)
            return _loop(job, out / FILENAME, resume, progress, plots, started)
    except BaseException:
        if created and not (out / FILENAME).exists():  # refused before any frame: leave no trace
            (out / LOCKFILE).unlink(missing_ok=True)
            with contextlib.suppress(OSError):
                out.rmdir()
        raise


def _prepare(job: Job, out: Path, overwrite: bool, resume: bool, max_memory: float | None) -> None:
    """The checks of the output, then the job built (under the resource guard)."""
    path = out / FILENAME
    if resume:
        check_resumable(job.scene, path)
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

    job.build(path, guard, max_memory)
    if not resume:
        for name in (FILENAME, *PLOTS):
            (out / name).unlink(missing_ok=True)


def check_resumable(scene: Scene, path: Path) -> None:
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


def _reopen(job: Job, path: Path) -> tuple[RunFile, int]:
    """The stored run reopened: the file and the index of its last frame's output time."""
    result = job.result
    storage = RunFile(path)
    attributes = storage.attributes()
    t = job.reopen(storage)
    result.resumed_at = t
    if attributes.get("status") in ("complete", "stopped"):
        result.status, result.stop = attributes["status"], attributes.get("stop", "")
        result.breakdown = attributes.get("breakdown")
        result.problem.notes.append(
            "--resume: this run had already finished; nothing was computed"
        )
    times = result.problem.output_times()
    index = int(np.argmin(np.abs(np.asarray(times) - t)))
    if times[index] != t and result.status not in ("complete", "stopped"):
        msg = f"--resume: the last stored τ = {t!r} is not an output time of the scene"
        raise OutputExistsError(msg)
    return storage, index


def _loop(
    job: Job, path: Path, resume: bool, progress: bool, plots: bool | None, started: float
) -> JobResult:
    """The run itself, with the output directory locked: frames, status, plots."""
    result, scene = job.result, job.scene
    problem = result.problem
    if resume:
        storage, index = _reopen(job, path)
    else:
        with deferred_sigint():
            storage = job.create(path)
        index = 0
    result.startup = time.perf_counter() - started
    times = problem.output_times()
    begun = time.perf_counter()
    bar = run_bar(scene.name, problem.t_start, problem.t_end, job.tau, progress)

    def shown(tau: float) -> None:
        bar.update(tau - problem.t_start - bar.n)

    try:
        if result.status == "running":
            with job.stepping(bar):
                for t_next in times[index + 1 :]:
                    reason = job.advance(t_next, storage, shown)
                    if reason:
                        stopped(bar, scene.name, reason)
                        break
                else:
                    result.status = "complete"
    except KeyboardInterrupt:
        result.status = "interrupted"
        result.stop = f"interrupted (SIGINT) after τ = {job.tau:.6g}; continue with --resume"
    except BaseException as err:
        result.status = "failed"
        result.stop = f"failed after τ = {job.tau:.6g}: {err}"
        raise
    finally:
        bar.close()
        job.finish()
        with deferred_sigint():
            storage.set_attributes(
                status=result.status, stop=result.stop, breakdown=result.breakdown
            )
    result.stepping = time.perf_counter() - begun
    if not result.stop:
        result.stop = f"reached time.end = {problem.t_end:.6g}"
    if (scene.output.plots if plots is None else plots) and result.status != "interrupted":
        begun = time.perf_counter()
        result.files.extend(job.plots(path))
        result.plotting = time.perf_counter() - begun
    result.files.insert(0, path)
    return result


def summary(result: JobResult) -> str:
    """The run's report: the job's lines, what was skipped and why, the files, the wall time."""
    return "\n".join([*result.summary_lines(), *summary_tail(result)])


def computed_line(result: JobResult, t_start: float, work: str) -> str:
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


def status_line(result: JobResult) -> str:
    """The summary's "status:" line: the status, then why, without saying the status twice
    ("status: stopped at τ = …", not "status: stopped: stopped at τ = …")."""
    if result.stop.startswith(f"{result.status} "):
        return f"status: {result.stop}"
    return f"status: {result.status}: {result.stop}"


def summary_tail(result: JobResult) -> list[str]:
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
