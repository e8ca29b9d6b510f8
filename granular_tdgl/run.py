"""The TDGL job, and the entry point of every run: :func:`run` a scene, :func:`summary`.

A TDGL scene is a :class:`TDGLJob` (:mod:`granular_tdgl.jobs.job`), a shearing-box scene a
:class:`~granular_tdgl.box_job.BoxJob`; :func:`granular_tdgl.jobs.driver.drive` runs either
(the lock, ``--overwrite``/``--resume``, the resource guard, Ctrl-C). The TDGL job
(docs/scenes.md):

* The run is cut into segments at the output times t_k = t_start + k·interval. Each segment
  is one :func:`tdgl.solve` call from the stored state at t_k, with the ξ-term drop time fixed
  once for the whole run (``hybrid_cutoff``), starting with the step the previous segment
  ended with (the solver's ``dt_next``, stored with each frame; ``time.dt`` for the first),
  so the step sequence of a segment depends only on what its frame stores: a resumed run
  repeats the uninterrupted one exactly, and the step size is not restarted per segment.
* Frames go into ``run.h5`` through :class:`~granular_tdgl.runfile.RunFile` (py-pde's storage
  layout; the file is closed after every frame), with SIGINT deferred. A hard stop during a
  write at worst leaves a row beyond the frame count, which readers ignore and ``--resume``
  overwrites.
* The run stops early at the validity bound, where a reconstructed field is ``stop.validity``
  (10 %) off its base value: the solver's ``stop_amplitude`` is set to that amplitude
  (:func:`granular_tdgl.problem.build`), the solver ends with :class:`~tdgl.AmplitudeStop`, and
  the state at which it is exceeded is stored as the last frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pde

from tdgl.core.errors import AmplitudeStop, BlowUpError
from tdgl.core.solver import solve

from . import resources
from .closure_args import dissipation_line
from .jobs.driver import (
    OutputExistsError,
    computed_line,
    drive,
    status_line,
    stored_scene,
    summary,
)
from .jobs.job import FILENAME, PLOTS, Job, JobResult, deferred_sigint
from .problem import VALIDITY_BOUND, Problem, build, lengths
from .progress import compile_status
from .runfile import RunFile
from .scene import BoxScene, Scene, parameter_point

__all__ = [
    "FILENAME", "PLOTS", "OutputExistsError", "RunResult", "TDGLJob", "run", "stored_scene",
    "summary",
]  # fmt: skip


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
) -> JobResult:
    """Run a scene (or resume it) and write ``run.h5`` and the plots: its job (a TDGL scene a
    :class:`TDGLJob`, a shearing-box scene a :class:`~granular_tdgl.box_job.BoxJob`) driven by
    :func:`granular_tdgl.jobs.driver.drive`, whose arguments these are.

    Returns:
        What was done (a :class:`RunResult`, or a :class:`~granular_tdgl.box_job.BoxResult`);
        the state of every frame is in the file.
    """
    if isinstance(scene, BoxScene):
        from .box_job import BoxJob

        job: Job = BoxJob(scene)
    else:
        job = TDGLJob(scene)
    return drive(
        job, out=out, overwrite=overwrite, resume=resume, progress=progress, plots=plots,
        started=started, max_memory=max_memory,
    )  # fmt: skip


@dataclass
class RunResult(JobResult):
    """What a TDGL run did: a :class:`~granular_tdgl.jobs.job.JobResult` of a
    :class:`~granular_tdgl.problem.Problem`.

    Args:
        arithmetic: which arithmetic the solver stepped in (real or complex FFTs, and why).
        scheme: the scheme that ran (the name ``solver.scheme = "auto"`` chose).
        scheme_choice: what ``auto`` chose and why (empty for a scheme given by name).

    ``status = "stopped"`` means the stop amplitude or a blow-up ended it (``stop`` says
    which); ``breakdown`` holds τ, max|Ā| and the relative perturbations where it stopped at
    its stop amplitude (the validity bound, or ``stop.max_amplitude``); ``skipped`` is what
    the solver skipped, merged over segments; ``steps`` counts accepted solver steps.
    """

    problem: Problem
    arithmetic: str = ""
    scheme: str = ""
    scheme_choice: str = ""

    def summary_lines(self) -> list[str]:
        return _summary_lines(self)


class TDGLJob(Job):
    """A TDGL scene as a job: one :func:`tdgl.solve` call per output interval."""

    def __init__(self, scene: Scene) -> None:
        super().__init__(scene)
        self.state: pde.ScalarField | None = None
        self.t = scene.time.start
        self.dt = scene.time.dt
        self._compiling: Any = None

    @property
    def tau(self) -> float:
        return self.t

    def build(
        self, path: Path, guard: Callable[[resources.Estimate], None], max_memory: float | None
    ) -> None:
        self.result = RunResult(build(self.scene, guard), path)

    def create(self, path: Path) -> RunFile:
        problem = self.result.problem
        info = {"scene": self.scene.to_dict(), "t_start": problem.t_start, "status": "running",
                "stop": ""}  # fmt: skip
        storage = RunFile.create(path, problem.state, info)
        storage.append(problem.state.data, problem.t_start, self.scene.time.dt)
        self.state, self.t, self.dt = problem.state.copy(), problem.t_start, self.scene.time.dt
        return storage

    def reopen(self, storage: RunFile) -> float:
        t, data, dt_next = storage.last()
        self.state = pde.ScalarField(
            self.result.problem.state.grid, data, label="A", dtype=complex
        )
        self.t = t
        self.dt = self.scene.time.dt if dt_next is None else dt_next
        return t

    @contextmanager
    def stepping(self, bar: Any) -> Iterator[None]:
        with compile_status(bar, self.scene.name) as compiling:
            self._compiling = compiling
            yield

    def advance(self, t_next: float, storage: RunFile, shown: Callable[[float], None]) -> str:
        problem, result = self.result.problem, self.result
        self.state, self.t, self.dt = _segment(
            problem, storage, self.state, self.t, t_next, self.dt, result
        )
        shown(self.t)
        self._compiling.settle()
        if result.status == "running":
            return ""
        if result.blow_up is not None:
            return f"blow-up at τ = {self.t:.4g}"
        return f"stopped at the validity bound max|Ā| = {problem.bound[0]:.4g} (τ = {self.t:.4g})"

    def finish(self) -> None:
        """Nothing: every segment adds its steps and skips to the result as it ends."""

    def plots(self, path: Path) -> list[Path]:
        return _plots(self.result.problem, path)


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
        result.scheme = str(info["solver"].get("scheme", result.scheme))
        result.scheme_choice = str(info["solver"].get("scheme_choice", result.scheme_choice))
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


def _summary_lines(result: RunResult) -> list[str]:
    """The summary's head: the equation, the grid, the notes, what was computed, the stop."""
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
    if scene.model.kind == "granular":
        lines.append(f"  {dissipation_line(scene.model.e, scene.model.eps)}")
    lines += [f"  {note}" for note in p.notes]
    lines.append(
        computed_line(
            result,
            p.t_start,
            f"{result.steps} {(result.scheme or scene.solver.scheme).upper()} steps (tolerance "
            f"{scene.solver.tolerance:g}, embedded error estimate, "
            f"{result.arithmetic or 'complex'} arithmetic), frames every "
            f"Δτ = {scene.time.interval:g}",
        )
    )
    if result.scheme_choice:
        lines.append(f"  scheme {result.scheme_choice}")
    lines.append(status_line(result))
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
    return lines
