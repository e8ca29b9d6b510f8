"""Before any work: will the run fit? Memory and disk estimated from the scene, then refused.

A scene names its grid, its span and output interval, and its reconstruction; from those alone
:func:`estimate` counts what the run will hold at once and write to disk:

* the solver: the complex arrays of the grid's size its scheme holds at once, as the scheme
  states them (``arrays`` of :data:`tdgl.core.stepping.SCHEMES`: state, stages, cached weights;
  ETDRK4 112, ETD(3,5) 258, DOP853 21, Lawson DOP853 213), plus :data:`SOLVER_EXTRA` for
  the adapter's copies;
* the reconstructed ν(x, y) of the plots (the grid refined for ``output.points_per_wavelength``)
  and its image;
* the frames: every ``time.interval`` one complex frame on disk (``run.h5``), and the output
  times in memory.

:func:`check` refuses, with the estimate and the limit, a run that needs more memory than
``max_memory`` (default :func:`foundation.memory.memory_limit`, half of the memory free
now, the limit of every size check: bifurcation sweeps, run sweeps, the hydrodynamic solvers)
or more disk than is free in the output directory, or more frames than :data:`MAX_FRAMES`.
"""

from __future__ import annotations

import math
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from foundation.memory import memory_limit

SOLVER_EXTRA = 4
"""Complex grid-sized arrays of the py-pde adapter beside the scheme's: the state, its copy at
a stop, the error's state and the stored frame."""
MAX_FRAMES = 1_000_000
"""The most frames one run may store."""
COMPLEX = np.dtype(complex).itemsize
FLOAT = np.dtype(float).itemsize


class ResourceError(ValueError):
    """The run would need more memory, disk or frames than allowed."""


@dataclass(frozen=True)
class Estimate:
    """What a run needs.

    Args:
        memory: bytes held at once (the largest of the stepping and the plotting phase).
        disk: bytes written to ``run.h5``.
        frames: the number of stored frames.
        parts: the contributions, in bytes, by name.
        smaller: the scene keys that make the run's memory smaller (the error names them).
    """

    memory: int
    disk: int
    frames: int
    parts: dict[str, int]
    smaller: str = "fewer domain.points or output.points_per_wavelength"


def frame_count(start: float, end: float, interval: float) -> float:
    """Frames of a run: the initial one, one per interval, and the end (a float: may be huge)."""
    return math.ceil((end - start) / interval - 1e-9) + 1.0


def output_times(start: float, end: float, interval: float) -> list[float]:
    """The output times of every job: start + k·interval below end, then end itself (also when
    the interval is longer than the run), so that the last frame is always at ``end``."""
    count = math.ceil((end - start) / interval - 1e-9)
    return [*(start + k * interval for k in range(count)), end]


def estimate(
    points: tuple[int, ...],
    frames: float,
    refined_points: float,
    *,
    plots: bool = True,
    scheme_arrays: int,
) -> Estimate:
    """The memory and disk a run of this size needs.

    Args:
        points: the grid shape.
        frames: the number of stored frames (:func:`frame_count`).
        refined_points: grid points of the reconstructed ν (0 if none is drawn).
        plots: whether the plots are drawn.
        scheme_arrays: the complex grid-sized arrays the scheme holds at once.
    """
    n = math.prod(points)
    solver = (scheme_arrays + SOLVER_EXTRA) * COMPLEX * n
    times = FLOAT * frames
    plotting = (3 * FLOAT + 4) * refined_points + 4 * COMPLEX * n if plots else 0
    parts = {"solver arrays": solver, "output times": times, "plots and ν(x, y)": plotting}
    memory = max(solver, plotting) + times
    disk = frames * (COMPLEX * n + FLOAT)
    return Estimate(int(min(memory, 2**62)), int(min(disk, 2**62)), int(min(frames, 2**62)),
                    {k: int(min(v, 2**62)) for k, v in parts.items()})  # fmt: skip


def check(estimate: Estimate, out: Path, max_memory: float | None = None) -> None:
    """Refuse a run that does not fit, before any work is done.

    Args:
        estimate: what the run needs.
        out: the output directory (its file system's free space is the disk limit).
        max_memory: the memory limit in bytes (default
            :func:`foundation.memory.memory_limit`: half of the available memory).

    Raises:
        ResourceError: naming what does not fit, the estimate and the limit.
    """
    if estimate.frames > MAX_FRAMES:
        msg = (
            f"the run would store {estimate.frames:.3g} frames (time span / time.interval), "
            f"more than the limit {MAX_FRAMES:g}: raise time.interval or shorten the span"
        )
        raise ResourceError(msg)
    limit = memory_limit(max_memory)
    if estimate.memory > limit:
        parts = ", ".join(f"{k} {_gb(v)}" for k, v in estimate.parts.items() if v)
        msg = (
            f"the run would need about {_gb(estimate.memory)} of memory ({parts}), more than "
            f"the limit {_gb(limit)}: use {estimate.smaller}, or raise the limit "
            "(--max-memory GB)"
        )
        raise ResourceError(msg)
    free = _free_disk(out)
    if estimate.disk > free:
        msg = (
            f"the run would write about {_gb(estimate.disk)} to {str(out)!r} "
            f"({estimate.frames} frames), more than the {_gb(free)} free there: raise "
            "time.interval, use fewer domain.points or another --out"
        )
        raise ResourceError(msg)


def _free_disk(out: Path) -> int:
    """Free bytes on the file system that holds (or will hold) ``out``."""
    path = Path(out).absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return shutil.disk_usage(path).free


def _gb(value: float) -> str:
    """Bytes as text in GB (or MB below 1 GB)."""
    return f"{value / 1e9:.3g} GB" if value >= 1e9 else f"{value / 1e6:.3g} MB"
