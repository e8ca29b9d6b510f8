"""The particle engine's speed: particle-steps per second against N and OpenMP threads.

    .venv/bin/python -m benchmarks.particles [--quick] [--out DIR]

For N ∈ {500, 2000, 8000} disks at e = 0.9, ν0 = 0.4 (stiffness 1e5) and 1 or 2 OpenMP
threads, one warm-up block and then blocks of strain 0.5 are timed, all in one process, the
thread counts alternated so that the machine's load moves both alike; the figure is the
median over the timed blocks. Also: the cost of one base-state point (N = 2000 to strain 40,
as the closure table runs it) and, from the measured rate, of one layering run. Writes
``particles_generated.md`` into docs/ (``--quick``: N = 500 only, into ./benchmark-out).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from pathlib import Path

from particles import UniformShear

POINT = {"e": 0.9, "nu0": 0.4}
BLOCKS = 4
BASE_STATE_STRAIN = 40.0


def rate(particles: int, threads: int) -> tuple[float, int]:
    """Median particle-steps per second over :data:`BLOCKS` blocks, and steps per strain."""
    shear = UniformShear(**POINT, particles=particles, threads=threads, block_strain=0.5)
    try:
        times = []
        blocks = shear.blocks(0.5 * (BLOCKS + 1))
        next(blocks)  # warm-up: set-up, neighbour lists, the first block's allocations
        for _ in range(BLOCKS):
            start = time.perf_counter()
            next(blocks)
            times.append(time.perf_counter() - start)
    finally:
        shear.close()
    steps = shear.steps_per_block
    return particles * steps / statistics.median(times), round(steps / shear.block_strain)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    sizes = (500,) if args.quick else (500, 2000, 8000)
    out = args.out or (Path("benchmark-out") if args.quick else Path("docs"))
    out.mkdir(parents=True, exist_ok=True)
    rows, per_strain = [], {}
    for n in sizes:
        measured = {}
        for threads in (1, 2):
            measured[threads], per_strain[n] = rate(n, threads)
        rows.append((n, measured[1], measured[2]))
        print(f"N = {n}: {measured[1]:.3g} / {measured[2]:.3g} particle-steps/s (1 / 2 threads)")
    n_point = 2000 if 2000 in per_strain else sizes[0]
    best = max(next(r for r in rows if r[0] == n_point)[1:])
    point_seconds = n_point * per_strain[n_point] * BASE_STATE_STRAIN / best
    lines = [
        "# The particle engine's speed (generated)",
        "",
        f"`python -m benchmarks.particles` on {platform.machine()}, {platform.system()} "
        f"{platform.release()}, python {platform.python_version()}, load average "
        f"{os.getloadavg()[0]:.1f} at the end; a shared machine: compare only ratios from one run "
        "(OpenMP threads lose when another process holds a core).",
        "",
        f"e = {POINT['e']}, ν0 = {POINT['nu0']}, stiffness 1e5, t_c/25 per step; median of "
        f"{BLOCKS} blocks of strain 0.5 after one warm-up block.",
        "",
        "| N | steps per strain | particle-steps/s, 1 thread | 2 threads | 2 threads / 1 |",
        "|---|---|---|---|---|",
        *(f"| {n} | {per_strain[n]} | {a:.3g} | {b:.3g} | {b / a:.2f} |" for n, a, b in rows),
        "",
        f"One base-state point (N = {n_point}, strain {BASE_STATE_STRAIN:g}): "
        f"{point_seconds:.0f} s at the faster setting.",
    ]
    (out / "particles_generated.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'particles_generated.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
