"""The command line: ``python -m benchmarks.work_precision [--quick] [--scenes abc]``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

from .. import work_precision
from ..report import output_dir
from .comparisons import bench_scene
from .figure import plot
from .page import markdown
from .scenes import make_scenes
from .side_measurements import backends_and_threads, coefficient_speed, cold_start, real_vs_complex
from .summary import summarise


def main() -> None:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.work_precision",
        description=work_precision.__doc__.splitlines()[0],
    )
    parser.add_argument("--quick", action="store_true", help="small grids, few points (CI)")
    parser.add_argument("--scenes", default="abcd")
    parser.add_argument("--no-docs", action="store_true", help="write no tables or figures")
    parser.add_argument(
        "--out",
        default=None,
        help="where the table and figure go (default: docs/ for a full run, ./benchmark-out "
        "for --quick, so that a quick run never overwrites tracked files)",
    )
    parser.add_argument("--json", default=None, help="also dump the results here")
    parser.add_argument(
        "--dedalus-cap",
        type=float,
        default=None,
        help="largest predicted wall time of one Dedalus run, s (default: py-pde's cap, 45 s; "
        "8 s with --quick); in (c), Dedalus's first run below 1e-6 is estimated at dt = 0.0125 "
        "on 256², about 2 min: it needs a cap of about 150",
    )
    args = parser.parse_args()
    begin = time.perf_counter()

    def log(msg):
        print(f"{time.perf_counter() - begin:7.1f}s {msg}", flush=True)

    scenes = make_scenes(args.quick)
    results = {}
    for key in args.scenes:
        results[key] = bench_scene(scenes[key], args.quick, log, args.dedalus_cap)
    summary = summarise(results, scenes)
    for line in summary["lines"]:
        log(line)
    cold = cold_start("c" if "c" in args.scenes else args.scenes[0], args.quick)
    log(f"cold start: {cold}")
    coeff = coefficient_speed()
    log(f"coefficients: {coeff}")
    arithmetic = real_vs_complex(args.quick)
    log(f"real vs complex arithmetic: {arithmetic}")
    backends = backends_and_threads(scenes, [k for k in "ad" if k in args.scenes], args.quick)
    log(f"FFT backends and threads: {backends}")
    total = time.perf_counter() - begin
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(
            json.dumps(
                {
                    k: {**v, "points": [dataclasses.asdict(p) for p in v["points"]]}
                    for k, v in results.items()
                },
                default=str,
                indent=1,
            )
        )
    if not args.no_docs:
        suffix = "_quick" if args.quick else ""
        docs = output_dir(args.out, args.quick)
        fig = docs / "figures" / f"work_precision{suffix}.png"
        fig.parent.mkdir(parents=True, exist_ok=True)
        plot(results, fig)
        text = markdown(
            results, scenes, summary, cold, coeff, arithmetic, backends, total, args.quick, fig
        )
        out = docs / f"benchmarks_work_precision_generated{suffix}.md"
        out.write_text(text)
        log(f"wrote {out} and {fig}")
    log(f"total {total:.0f}s")


if __name__ == "__main__":
    main()
