"""The job contract: what a kind of run provides to the one driver (:mod:`.driver`).

The driver owns everything a run does the same whatever it computes: the output directory and
its lock, ``--overwrite`` and ``--resume`` (with one resume check for every kind), the
resource guard, the progress bar, Ctrl-C, the run file's status attributes, the timing and the
summary's tail. A :class:`Job` owns what it computes. In the order the driver calls it:

1. :meth:`Job.build` makes the scene concrete and sets :attr:`Job.result` (a
   :class:`JobResult` of the job's problem), calling the guard with the run's resource
   estimate before anything grid-sized is allocated.
2. :meth:`Job.create` writes a new run file holding the first frame, or :meth:`Job.reopen`
   restores the job's state from the last frame of a stored one (which the driver has checked
   to be a run of the same scene, ending at an output time unless it had finished).
3. Within :meth:`Job.stepping`, :meth:`Job.advance` is called once per output time still
   ahead: it steps there and appends the frame (inside :func:`deferred_sigint`, so that
   Ctrl-C falls between frames), and says whether the run stops there.
4. :meth:`Job.finish` runs when the stepping ends, however it ends (counters into the result).
5. :meth:`Job.plots` writes the PNG files (not after an interrupt);
   :meth:`JobResult.summary_lines` is the summary's head, the driver adds the tail.
"""

from __future__ import annotations

import signal
import threading
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..resources import Estimate
from ..runfile import RunFile

FILENAME = "run.h5"
"""The run file in the output directory."""
PLOTS = ("amplitude.png", "area_fraction.png", "history.png")
"""The PNG plots of every kind of run."""


@dataclass
class JobResult(ABC):
    """What a run did (the part every kind of job has).

    Args:
        problem: the concrete problem (``scene``, ``t_start``, ``t_end``, ``output_times()``,
            ``state``, ``bound`` and ``notes``, the summary's sentences).
        path: the HDF5 file.
        status: "running" (while it runs), then "complete" (time.end reached), "stopped"
            (the job ended it early; ``stop`` says why), "interrupted" (SIGINT; resumable) or
            "failed" (an error; the file says so).
        stop: the sentence saying why the run ended.
        breakdown: τ, max|Ā| and the relative perturbations where it stopped at its bound.
        skipped: what was skipped, and why.
        files: every file written.
        startup: seconds before the first step (imports, set-up, the first frame written).
        stepping: seconds of stepping and writing.
        plotting: seconds spent on the plots.
        steps: accepted steps of this invocation.
        blow_up: τ of a blow-up that ended the run (None if none).
        resumed_at: the τ a resumed run continued from.
    """

    problem: Any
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
    resumed_at: float | None = None

    @abstractmethod
    def summary_lines(self) -> list[str]:
        """The summary's head: what was computed and how it ended (the driver adds the tail:
        what was skipped, the files, the wall time)."""


class Job(ABC):
    """One kind of run of a scene, driven by :func:`granular_tdgl.jobs.driver.drive`.

    Args:
        scene: the validated scene.
    """

    def __init__(self, scene: Any) -> None:
        self.scene = scene
        self.result: JobResult

    @property
    @abstractmethod
    def tau(self) -> float:
        """The τ the job has reached (for the messages of an interrupt or a failure)."""

    @abstractmethod
    def build(
        self, path: Path, guard: Callable[[Estimate], None], max_memory: float | None
    ) -> None:
        """Make the scene concrete and set :attr:`result` to a fresh result.

        Args:
            path: the run file the result names.
            guard: to be called with the run's estimate before anything grid-sized is
                allocated (it raises to refuse).
            max_memory: the memory limit in bytes (None: half of the memory available).
        """

    @abstractmethod
    def create(self, path: Path) -> RunFile:
        """A new run file at ``path`` holding the first frame (SIGINT is deferred)."""

    @abstractmethod
    def reopen(self, storage: RunFile) -> float:
        """Restore the state from the last frame of ``storage``; its τ."""

    @contextmanager
    def stepping(self, bar: Any) -> Iterator[None]:
        """The context of the stepping (the compile status, the threads); none by default."""
        yield

    @abstractmethod
    def advance(self, t_next: float, storage: RunFile, shown: Callable[[float], None]) -> str:
        """Step to the output time ``t_next`` and append the frame.

        Args:
            t_next: the next output time.
            storage: the run file.
            shown: called with the τ reached, for the progress bar.

        Returns:
            "" to go on; else the short reason for the progress bar, the run having stopped
            (``result.status = "stopped"`` and ``result.stop`` set).
        """

    @abstractmethod
    def finish(self) -> None:
        """Called when the stepping ends, however it ends (counters into the result)."""

    @abstractmethod
    def plots(self, path: Path) -> list[Path]:
        """Write the PNG plots next to the run file ``path``; the files."""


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
