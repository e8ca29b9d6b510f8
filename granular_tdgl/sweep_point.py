"""One point of a sweep, as a task on a Dask worker: the ``granular-tdgl run`` code path.

:func:`run_point` validates the point's scene, runs it with :func:`granular_tdgl.run.run` (progress
off) and returns the table row. A scene value that is invalid at this point (``SceneError``,
``ValueError`` from the run's checks) is a result: an "error" row with the message. Any other
exception propagates, so that Dask re-runs the task (``retries``) and the engine records it.
The run's modules are imported by the task, on the worker: loading a sweep file does not pay
for them.
:func:`run_points` runs a chunk of points, of any kind, as one task (the scheduler's round
trip is paid once per chunk).
"""

from __future__ import annotations

import math
import shutil
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .run import RunResult

RESULTS = (
    "status",
    "stop",
    "tau_end",
    "max_amplitude",
    "mean_amplitude",
    "breakdown_tau",
    "breakdown_amplitude",
    "blowup_time",
    "dominant_wavenumber",
    "xi_coherence",
    "steps",
    "error",
    "worker",
    "wall_time",
)
"""The result columns of a scene's row, after the index, the axes and the seed."""


def run_point(data: dict[str, Any], keep: str, directory: str) -> dict[str, Any]:
    """Run one point and return its results (the keys of :data:`RESULTS`).

    Args:
        data: the point's scene as plain data (:meth:`Sweep.scene_data`).
        keep: "summary" (run in a temporary directory, keep nothing), "final" (keep the last
            frame as ``DIRECTORY/final.npy``) or "all" (keep ``run.h5`` and the plots).
        directory: the point's output directory (used for "final" and "all").
    """
    from . import run as runner
    from .runfile import RunFile
    from .scene import scene_from_dict
    from .sweep_logs import worker_address

    begun = time.perf_counter()
    row: dict[str, Any] = dict.fromkeys(RESULTS, math.nan)
    row.update(status="error", stop="", error="", worker=worker_address())
    scratch = Path(tempfile.mkdtemp(prefix="tdgl-point-")) if keep != "all" else None
    out = scratch if scratch is not None else Path(directory)
    try:
        try:
            scene = scene_from_dict(data)
            plots = keep == "all"
            result = runner.run(scene, out=out, overwrite=True, progress=False, plots=plots)
        except ValueError as err:  # SceneError and the run's checks: a result of this point
            row["error"] = str(err)
            return row
        times, peaks, last = RunFile(result.path).history()
        row.update(_results(result, times, peaks, last))
        if keep == "final":
            Path(directory).mkdir(parents=True, exist_ok=True)
            np.save(Path(directory) / "final.npy", last)
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
        row["wall_time"] = time.perf_counter() - begun
    return row


def run_points(
    task: Callable[[dict[str, Any], str, str], dict[str, Any]],
    datas: list[dict[str, Any]],
    keep: str,
    directories: list[str],
) -> list[dict[str, Any]]:
    """Run a chunk of points one after the other in this process (one Dask task) and return
    their rows, in order: ``task`` (the kind's task, :attr:`granular_tdgl.sweep_kinds.
    PointKind.task`) of each; what the points share, such as the hydrodynamic note of their
    model, is computed once per process."""
    return [task(d, keep, directory) for d, directory in zip(datas, directories, strict=True)]


def _results(
    result: RunResult, times: np.ndarray, peaks: np.ndarray, last: np.ndarray
) -> dict[str, Any]:
    """The summary fields of a finished run."""
    row: dict[str, Any] = {
        "status": result.status,
        "stop": result.stop,
        "tau_end": float(times[-1]),
        "max_amplitude": float(peaks[-1]),
        "mean_amplitude": float(np.abs(last).mean()),
        "steps": result.steps,
    }
    if result.blow_up is not None:
        row["blowup_time"] = float(result.blow_up)
    if result.breakdown is not None:
        row["breakdown_tau"] = float(result.breakdown["tau"])
        row["breakdown_amplitude"] = float(result.breakdown["max_amplitude"])
    bounds = result.problem.state.grid.axes_bounds
    row["dominant_wavenumber"] = dominant_wavenumber(last, bounds[-1][1] - bounds[-1][0])
    if last.ndim == 2:
        row["xi_coherence"] = xi_coherence(last)
    return row


def dominant_wavenumber(data: np.ndarray, length: float) -> float:
    """|k| of the largest Fourier mode of Ā along ζ (the last axis), in units of 1/ζ."""
    spectrum = np.abs(np.fft.fft(data, axis=-1)) ** 2
    power = spectrum.reshape(-1, data.shape[-1]).sum(axis=0)
    n = data.shape[-1]
    k = 2 * np.pi * np.fft.fftfreq(n, d=length / n)
    return float(abs(k[int(np.argmax(power))]))


def xi_coherence(data: np.ndarray) -> float:
    """mean_ζ |⟨Ā⟩_ξ| / mean_ζ ⟨|Ā|⟩_ξ: 1 for a pattern uniform along ξ (axis 0), → 0 for
    one whose phase varies along ξ."""
    magnitude = np.abs(data).mean(axis=0).mean()
    if magnitude == 0:
        return math.nan
    return float(np.abs(data.mean(axis=0)).mean() / magnitude)
