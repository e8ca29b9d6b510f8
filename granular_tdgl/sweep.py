"""Sweeps of runs on dask.distributed: :func:`sweep` runs every point of a sweep file.

Design (docs/sweeps.md):

* The engine is dask.distributed, nothing home-made: a ``LocalCluster`` (processes, one
  thread each) by default, or ``Client(address)`` of a running cluster. The points are
  chunked, about four tasks per worker (:func:`chunk_size`), and ``client.map`` makes one
  task of each chunk (:func:`granular_tdgl.sweep_point.run_points`: the task of the sweep's
  kind of point, :mod:`granular_tdgl.sweep_kinds` — the ``granular-tdgl run`` code path for a
  scene, the ``granular-tdgl particles`` one for grains — point after point) with a
  deterministic key ``tdgl-sweep-<sweep hash>-<first index>-<last index>`` and ``retries``;
  results are taken with ``as_completed`` and each chunk's rows appended to
  ``DIR/sweep.csv`` in one write as they come. A chunk that fails every retry is run again
  point by point.
* A worker lost mid-point: the scheduler re-runs the task elsewhere (up to
  ``distributed.scheduler.allowed-failures``, set to ``retries`` for a local cluster); the
  row is written once, when the task's result arrives. A task that still fails is an
  "error" row with the message.
* Seeds do not depend on the workers (:mod:`granular_tdgl.sweep_schema`); the final table is
  sorted by index, so it is the same whatever the number of workers or the order.
* One writer per ``DIR`` (:func:`granular_tdgl.lock.output_lock`); ``resume`` runs only the points
  missing from the table of the same sweep (``DIR/sweep.json`` holds its hash).
* A sweep that ends before its first row (workers that do not start, an unreachable
  ``--scheduler``, Ctrl-C, any exception) leaves ``DIR`` as it found it; once a row is
  written, the table and ``sweep.json`` stay, for ``--resume``. ``DIR`` holds a sweep when it
  holds a table.
* dask.distributed's own log goes to ``DIR/logs``, not the terminal
  (:mod:`granular_tdgl.sweep_logs`).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .lock import LOCKFILE, OutputLockedError, output_lock
from .sweep_kinds import TEXT
from .sweep_schema import Sweep, SweepError

SPEC = "sweep.json"
POINTS = "points"
LOGS = "logs"  # dask.distributed's log of a local cluster (granular_tdgl.sweep_logs)
EXTRA = "sweep"
CONNECT_TIMEOUT = "10s"  # how long --scheduler tries to reach the scheduler
TASKS_PER_WORKER = 4
"""Tasks per worker a sweep's points are chunked into (:func:`chunk_size`)."""
MAX_CHUNK = 64
"""The most points of one task."""
GUARD = (
    'a script must call sweep() under `if __name__ == "__main__":`, since every local worker '
    "process imports the script (docs/sweeps.md)"
)


class MissingExtraError(ValueError):
    """dask.distributed or pandas is not installed."""


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep after its first row; the table holds every point finished before
    it (Ctrl-C before the first row is a plain ``KeyboardInterrupt``, ``DIR`` as it was).

    Attributes:
        finished: points in the table.
        total: points of the sweep.
        path: the table.
    """

    def __init__(self, finished: int, total: int, path: Path):
        super().__init__(f"interrupted with {finished} of {total} points in {path}")
        self.finished, self.total, self.path = finished, total, path


def require_extra() -> None:
    """Fail with a message naming the extra if dask.distributed or pandas is missing."""
    missing = []
    for module in ("distributed", "pandas"):
        try:
            __import__(module)
        except ImportError:
            missing.append(module)
    if missing:
        msg = (
            f"sweeps need {' and '.join(missing)}: install the extra with "
            f'pip install -e ".[{EXTRA}]" (in the checkout)'
        )
        raise MissingExtraError(msg)


def sweep(
    spec: Sweep,
    out: Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool = True,
) -> Any:
    """Run every point of a sweep (or the ones missing with ``resume``); return the table.

    Args:
        spec: the sweep (:func:`granular_tdgl.sweep_schema.load_sweep`).
        out: the sweep directory (``sweep.csv``, ``sweep.png``, ``points/``).
        scheduler: address of a running Dask scheduler (default: a new ``LocalCluster``).
        workers: processes of the local cluster (default: the number of cores).
        resume: run only the points missing from ``DIR/sweep.csv``.
        overwrite: replace an existing sweep in ``DIR``.
        progress: show a progress bar of finished points and failures (stderr).

    Returns:
        The table (pandas DataFrame) sorted by index; ``table.attrs["ran"]`` counts the
        points run by this call.

    Raises:
        SweepInterrupted: Ctrl-C after the first row; the table holds what finished
            (``--resume`` continues). Before the first row: ``KeyboardInterrupt``.
        SweepError: a bad argument, a sweep already in ``DIR``, workers that do not start, an
            unreachable scheduler. Whatever ends the sweep before its first row leaves ``DIR``
            as it found it.
    """
    require_extra()  # before the first module that imports pandas or distributed
    spec.kind.require()  # the kind's own extra (LAMMPS for particle points), in one line
    from . import sweep_table

    if _importing_main_in_a_worker():
        msg = f"sweep() was called by a worker process importing the main script: {GUARD}"
        raise SweepError(msg)
    if scheduler is not None and workers is not None:
        msg = f"--workers {workers} applies to a local cluster, not to --scheduler {scheduler}"
        raise SweepError(msg)
    if workers is not None and workers < 1:
        msg = f"--workers {workers}: must be an integer >= 1"
        raise SweepError(msg)
    out = Path(out)
    created, locked_before = _first_missing(out), (out / LOCKFILE).exists()
    try:
        with output_lock(out):
            return _sweep_locked(spec, out, scheduler, workers, resume, overwrite, progress)
    except OutputLockedError:
        raise  # DIR belongs to the other process
    except BaseException:
        if out.is_dir() and not locked_before and not (out / sweep_table.FILENAME).exists():
            _remove_trace(out, created)  # the lock file and folders this call made
        raise


def _sweep_locked(
    spec: Sweep,
    out: Path,
    scheduler: str | None,
    workers: int | None,
    resume: bool,
    overwrite: bool,
    progress: bool,
) -> Any:
    """:func:`sweep` with ``out`` locked; before the first row, a failure removes what it made."""
    from . import sweep_table

    table = out / sweep_table.FILENAME
    found = {p.name for p in out.iterdir()}
    try:
        _prepare(spec, out, resume, overwrite)
        finished = sweep_table.done(table)
        _check_disk(spec, out, spec.size - len(finished))
        points = spec.points()
        pending = [p for p in points if p.index not in finished]
        (out / SPEC).write_text(json.dumps(_spec_record(spec), indent=2, default=str))
        names = sweep_table.columns(spec)
        ran = 0
        if pending:
            try:
                ran = _run(spec, out, pending, names, scheduler, workers, progress)
            except KeyboardInterrupt:
                if not table.is_file():
                    raise
                count = len(sweep_table.done(table))
                sweep_table.finish(table)
                raise SweepInterrupted(count, len(points), table) from None
    except BaseException:
        if not table.is_file():  # no point finished: leave DIR as it was found
            for path in out.iterdir():
                if path.name in found:
                    continue
                if path.is_dir():
                    shutil.rmtree(path)
                else:
                    path.unlink()
        raise
    result = sweep_table.finish(table)
    result.attrs["ran"] = ran
    from .sweep_plot import plot_table

    plot_table(result, spec, out / "sweep.png")
    return result


def _prepare(spec: Sweep, out: Path, resume: bool, overwrite: bool) -> None:
    """Refuse to mix sweeps in one directory; clear it for ``overwrite``."""
    from . import sweep_table

    table = out / sweep_table.FILENAME
    if resume and overwrite:
        msg = "--resume and --overwrite exclude each other"
        raise SweepError(msg)
    if resume:
        record = out / SPEC
        if not record.is_file():
            msg = f"--resume: there is no sweep to resume in {str(out)!r} ({SPEC} missing)"
            raise SweepError(msg)
        stored = json.loads(record.read_text()).get("identity")
        if stored != spec.identity:
            msg = f"--resume: the sweep differs from the one stored in {str(record)!r}"
            raise SweepError(msg)
        return
    if table.exists():  # a sweep.json alone is a start that never finished a point
        if not overwrite:
            msg = (
                f"{str(out)!r} already holds a sweep ({sweep_table.FILENAME}); pass "
                "--overwrite to replace it or --resume to continue it"
            )
            raise SweepError(msg)
        for name in (sweep_table.FILENAME, SPEC, "sweep.png"):
            (out / name).unlink(missing_ok=True)
        for folder in (POINTS, LOGS):
            shutil.rmtree(out / folder, ignore_errors=True)


def _first_missing(path: Path) -> Path | None:
    """The outermost of ``path`` and its parents that does not exist (None if it exists)."""
    missing = None
    for folder in (path, *path.parents):
        if folder.exists():
            break
        missing = folder
    return missing


def _remove_trace(out: Path, created: Path | None) -> None:
    """Remove the lock file of ``out`` and, if this call made them (``created`` is the
    outermost), ``out`` and its parents while they are empty."""
    (out / LOCKFILE).unlink(missing_ok=True)
    if created is None:
        return
    for folder in (out, *out.parents):
        try:
            folder.rmdir()
        except OSError:  # not empty: someone else's now
            return
        if folder == created:
            return


def _spec_record(spec: Sweep) -> dict[str, Any]:
    """What ``DIR/sweep.json`` records: the hash ``--resume`` compares, and a summary."""
    return {"identity": spec.identity, "name": spec.name, "points": spec.size, "axes": spec.axes}


def _check_disk(spec: Sweep, out: Path, count: int) -> None:
    """Refuse before starting if the points' files would not fit on the disk of ``out``."""
    need = count * spec.kind.point_bytes(spec)
    free = shutil.disk_usage(out).free
    if need > free:
        msg = (
            f"keep = {spec.keep!r} needs about {need / 1e9:.3g} GB for {count} points, "
            f"more than the {free / 1e9:.3g} GB free in {str(out)!r}; choose keep = "
            "'summary' or fewer points"
        )
        raise SweepError(msg)


def _run(
    spec: Sweep,
    out: Path,
    pending: list[Any],
    names: list[str],
    scheduler: str | None,
    workers: int | None,
    progress: bool,
) -> int:
    """Run the pending points on a new local cluster or ``scheduler``; return how many ran."""
    import dask
    from distributed import Client, LocalCluster

    from .sweep_logs import WorkerLog, client_log

    if scheduler is not None:
        with client_log(out / LOGS), _connect(scheduler) as client:
            return _submit(spec, out, pending, names, client, progress)
    config = {"distributed.scheduler.allowed-failures": spec.retries}
    with dask.config.set(config), client_log(out / LOGS):
        count = workers or os.cpu_count() or 1
        with _sigint_ignored():  # the workers inherit it: Ctrl-C reaches the client only
            try:
                cluster = LocalCluster(
                    n_workers=count, threads_per_worker=1, processes=True, dashboard_address=None
                )
            except Exception as err:
                msg = f"the local cluster did not start ({type(err).__name__}: {err}); {GUARD}"
                raise SweepError(msg) from err
        with cluster, Client(cluster) as client:
            client.register_plugin(WorkerLog(str((out / LOGS).resolve())))
            return _submit(spec, out, pending, names, client, progress)


def chunk_size(points: int, workers: int) -> int:
    """Points per Dask task: about :data:`TASKS_PER_WORKER` tasks per worker (the round trip
    to the scheduler and the table write paid once per task, the load still balanced), at
    most :data:`MAX_CHUNK`."""
    tasks = TASKS_PER_WORKER * max(1, workers)
    return max(1, min(MAX_CHUNK, math.ceil(points / tasks)))


def _submit(
    spec: Sweep,
    out: Path,
    pending: list[Any],
    names: list[str],
    client: Any,
    progress: bool,
) -> int:
    """Submit the points to ``client`` in chunks (:func:`chunk_size`, one task each, by
    ``client.map``), append each chunk's rows as it finishes; a chunk that fails every retry
    is run again point by point, so that one failing point does not take its chunk's rows
    with it; cancel on exit."""
    from distributed import as_completed
    from tqdm import tqdm

    from . import sweep_table
    from .sweep_point import run_points

    table = out / sweep_table.FILENAME
    workers = len(client.scheduler_info().get("workers", {}))
    size = chunk_size(len(pending), workers)
    chunks = [pending[i : i + size] for i in range(0, len(pending), size)]

    def directory(point: Any) -> str:
        return str((out / POINTS / f"{point.index:06d}").resolve())

    by_key: dict[str, list[Any]] = {}
    futures = client.map(
        run_points,
        [spec.kind.task] * len(chunks),
        [[spec.scene_data(p) for p in chunk] for chunk in chunks],
        [spec.keep] * len(chunks),
        [[directory(p) for p in chunk] for chunk in chunks],
        key=[f"tdgl-sweep-{spec.identity}-{c[0].index}-{c[-1].index}" for c in chunks],
        retries=spec.retries,
        pure=True,
    )
    by_key.update({f.key: chunk for f, chunk in zip(futures, chunks, strict=True)})
    try:
        failed = 0
        bar = tqdm(total=len(pending), unit="point", disable=not progress, desc=spec.name)
        with bar:
            done = as_completed(futures)
            for future in done:
                points = by_key[future.key]
                try:
                    results = future.result()
                    results = results if isinstance(results, list) else [results]
                except Exception as err:  # the task failed every retry, or lost its workers
                    if len(points) > 1:  # again point by point: only the failing one fails
                        for point in points:
                            single = client.submit(
                                spec.kind.task, spec.scene_data(point), spec.keep,
                                directory(point),
                                key=f"tdgl-sweep-{spec.identity}-{point.index}",
                                retries=spec.retries, pure=True,
                            )  # fmt: skip
                            by_key[single.key] = [point]
                            futures.append(single)
                            done.add(single)
                        continue
                    results = [{k: "" if k in TEXT else math.nan for k in spec.results}]
                    results[0]["status"] = "error"
                    results[0]["error"] = f"{type(err).__name__}: {err}"
                rows = [
                    {"index": p.index, **p.values, "seed": p.seed, **r}
                    for p, r in zip(points, results, strict=True)
                ]
                sweep_table.append(table, names, rows)
                failed += sum(row["status"] == "error" for row in rows)
                bar.set_postfix(failed=failed)
                bar.update(len(rows))
    finally:
        client.cancel(futures)
    return len(pending)


@contextmanager
def _sigint_ignored() -> Iterator[None]:
    """Ignore SIGINT while the block starts processes (main thread only), then restore it."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _importing_main_in_a_worker() -> bool:
    """Whether this is a process started by multiprocessing's "spawn" (a local worker) while it
    imports the parent's main script as ``__mp_main__``: a script's unguarded top level. That
    module runs under the name ``__mp_main__``; in a parent process the name stands for its
    own ``__main__`` (multiprocessing records it so), which a notebook or a documentation build
    running scripts may have replaced since: not a worker."""
    main = sys.modules.get("__mp_main__")
    importing = getattr(main, "__name__", None) == "__mp_main__"
    return importing and main is not sys.modules.get("__main__")


def _connect(address: str) -> Any:
    """A client of the scheduler at ``address``; a one-line error naming it if unreachable."""
    from distributed import Client

    try:
        return Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as err:
        msg = f"--scheduler {address!r}: cannot connect ({err})"
        raise SweepError(msg) from None
