"""Throughput of sweeps on a local Dask cluster with 1 and 2 workers, and per-point overhead.

For a 1D (layering) and a 2D (hybrid) sweep of seeds, this measures:

* ``alone``: the points run one after the other with :func:`granular_tdgl.run.run` in this
  process, kernels already compiled (the run time alone);
* ``start``: starting and closing an empty ``LocalCluster`` of that many workers;
* for 1 and 2 workers (the points chunked, :func:`granular_tdgl.sweep.chunk_size`), and 2
  workers with one point per task (the engine without chunks), side by side: the sweep's
  wall time from the call to the table (cluster start-up included), its throughput in
  points per second with and without ``start``, and the per-point overhead
  ``(workers × (wall − start) − alone) / points`` (scheduling, the worker's imports, the
  kernels loaded from the numba cache, the table);
* ``first``: a fresh worker's first point minus the median point (imports, numba kernels
  loaded from the on-disk cache, coefficients): paid once per worker, not per point;
* ``capacity``: the speed-up the machine itself gives two processes, a pure-Python loop on
  two workers of a local cluster against the same loop alone: 2.0 on two free cores, less
  when the cores are shared (virtual CPUs, other jobs). No sweep can scale beyond it. It is
  probed before and after the sweeps; *of capacity* is the 2-worker throughput without the
  cluster start against ``alone``'s times the mean of the two probes.

Usage: python -m benchmarks.sweep_scaling [--points-1d 128] [--points-2d 8]
Prints a Markdown table (docs/sweeps.md quotes it).
"""

from __future__ import annotations

import argparse
import math
import os
import shutil
import statistics
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from granular_tdgl import run as runner
from granular_tdgl import sweep as sweep_module
from granular_tdgl.scene import scene_from_dict
from granular_tdgl.sweep import sweep
from granular_tdgl.sweep_schema import sweep_from_dict

SCENES = {
    "1D": {
        "model": {"kind": "granular", "e": 0.99, "nu0": 0.5, "eps": 0.01},
        "equation": {"kind": "layering"},
        "domain": {"length": [20.0], "points": [128]},
        "initial": {"amplitude": 1e-3},
        "time": {"end": 1.0e4, "interval": 2.0e3},
        "output": {"plots": False},
    },
    "2D": {
        "model": {"kind": "granular", "e": 0.99, "nu0": 0.5, "eps": 0.01},
        "equation": {"kind": "hybrid"},
        "domain": {"length": [16.0, 32.0], "points": [128, 256]},
        "initial": {"amplitude": 1e-3, "correlation": [1.0, 0.0]},
        "time": {"end": 1.0e4, "interval": 2.0e3},
        "solver": {"tolerance": 1e-9},
        "output": {"plots": False},
    },
}


def alone(scene: dict, seeds: list[int], scratch: Path) -> float:
    """Seconds to run the points one by one in this process (after one warm-up run)."""
    runs = [scene_from_dict({**scene, "initial": {**scene["initial"], "seed": s}}) for s in seeds]
    runner.run(runs[0], out=scratch / "warm", overwrite=True, progress=False)
    begun = time.perf_counter()
    for i, point in enumerate(runs):
        runner.run(point, out=scratch / f"p{i}", overwrite=True, progress=False)
    return time.perf_counter() - begun


def cluster_start(workers: int) -> float:
    """Seconds to start an empty local cluster of ``workers`` processes and close it."""
    from distributed import Client, LocalCluster

    begun = time.perf_counter()
    with (
        LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        client.wait_for_workers(workers)
    return time.perf_counter() - begun


def burn(n: int) -> float:
    """Seconds of a pure-Python loop of n steps."""
    begun, total = time.perf_counter(), 0
    for i in range(n):
        total += i * i
    return time.perf_counter() - begun


def capacity(n: int = 5_000_000) -> float:
    """Speed-up of two processes running :func:`burn` at once over one running it alone."""
    from distributed import Client, LocalCluster

    alone = burn(n)
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        client.wait_for_workers(2)
        client.gather(client.map(burn, [1, 1], pure=False))  # imports on the workers
        begun = time.perf_counter()
        client.gather(client.map(burn, [n, n], pure=False))
        both = time.perf_counter() - begun
    return 2 * alone / both


@contextmanager
def one_point_per_task(on: bool) -> Iterator[None]:
    """Chunks of one point (the engine before chunking) while ``on``."""
    saved = sweep_module.MAX_CHUNK
    sweep_module.MAX_CHUNK = 1 if on else saved
    try:
        yield
    finally:
        sweep_module.MAX_CHUNK = saved


def measure(label: str, count: int, scratch: Path) -> tuple[list[str], float, float]:
    """The table rows of one dimension, the points/s alone and on 2 workers without start."""
    scene, seeds = SCENES[label], list(range(count))
    spec = sweep_from_dict({"scene": scene, "axes": {"initial.seed": seeds}}, scratch)
    base = alone(scene, seeds, scratch)
    rows = [f"| {label} | alone (in process) | {count} | {base:.2f} | – | {count / base:.2f} "
            "| – | – | – |"]  # fmt: skip
    rate = math.nan
    for workers, chunked in ((1, True), (2, False), (2, True)):
        start = cluster_start(workers)
        begun = time.perf_counter()
        with one_point_per_task(not chunked):
            out = scratch / f"{label}-{workers}-{chunked}"
            table = sweep(spec, out, workers=workers, progress=False)
        wall = time.perf_counter() - begun
        times = sorted(table["wall_time"])
        first = statistics.mean(times[-workers:]) - statistics.median(times)
        overhead = (workers * (wall - start) - base) / count
        if chunked:
            rate = count / (wall - start)
        engine = f"{workers} worker{'s' * (workers > 1)}" + ("" if chunked else ", 1 point/task")
        rows.append(
            f"| {label} | {engine} | {count} | {wall:.2f} | "
            f"{start:.2f} | {count / wall:.2f} | {count / (wall - start):.2f} | "
            f"{overhead * 1e3:.0f} | {first:.2f} |"
        )
    return rows, count / base, rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points-1d", type=int, default=128)
    parser.add_argument("--points-2d", type=int, default=8)
    args = parser.parse_args()
    scratch = Path(tempfile.mkdtemp(prefix="tdgl-sweep-bench-"))
    try:
        lines = [
            "| sweep | engine | points | wall s | cluster start s | points/s | "
            "points/s without start | overhead ms/point | first point extra s |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        load = os.getloadavg()[0]
        before = capacity()
        rates = {}
        for label, count in (("1D", args.points_1d), ("2D", args.points_2d)):
            rows, alone_rate, rate = measure(label, count, scratch)
            lines += rows
            rates[label] = (alone_rate, rate)
        after = capacity()
        probe = (before + after) / 2
        print("\n".join(lines))
        print(
            f"\nmachine capacity for two processes: {before:.2f}× before, {after:.2f}× after "
            f"(2.00 on two free cores); load average (1 min) {load:.1f} at the start, "
            f"{os.getloadavg()[0]:.1f} at the end"
        )
        for label, (alone_rate, rate) in rates.items():
            print(
                f"{label}: 2 workers {rate:.1f} points/s without start against "
                f"{alone_rate:.1f} alone: {rate / alone_rate:.2f}×, "
                f"{100 * rate / (alone_rate * probe):.0f} % of the capacity"
            )
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
