"""The command line: ``python -m benchmarks.default_run [--quick] [--old-tree DIR]``."""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Any

from .. import default_run
from ..report import machine, output_dir
from .driver import OLD_CHECK_TOL, ROOT, Worker, comparison_index, old_tree, reference, sweep
from .frontier import speedups
from .page import cost_text, fmt, markdown, same_problem


def main() -> None:
    """Parse the options, run the sweep and write the page."""
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.default_run", description=default_run.__doc__.splitlines()[0]
    )
    parser.add_argument("--quick", action="store_true", help="three tolerances, one repeat")
    parser.add_argument("--no-docs", action="store_true", help="write no page")
    parser.add_argument(
        "--out",
        default=None,
        help="where the page goes (default: docs/ for a full run, ./benchmark-out for --quick)",
    )
    parser.add_argument(
        "--old-tree",
        default=None,
        help="a checkout of 7dcda73 (default: a git archive of it in a temporary directory)",
    )
    args = parser.parse_args()
    begin = time.perf_counter()

    def log(msg: str) -> None:
        print(f"{time.perf_counter() - begin:7.1f}s {msg}", flush=True)

    log(f"machine: {machine()}")
    repeats = 1 if args.quick else 5
    tolerances = (
        {"old": [1e-3, 1e-6, 1e-10], "new": [1e-3, 1e-4, 1e-6, 1e-8]}
        if args.quick
        else {
            "old": [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10],
            "new": [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10],
        }
    )
    with tempfile.TemporaryDirectory(prefix="default-run-") as tmp:
        scratch = Path(tmp)
        workers = {
            "old": Worker("old", old_tree(args.old_tree, scratch), scratch),
            "new": Worker("new", ROOT, scratch),
        }
        described = {name: w.ask({"do": "describe"}) for name, w in workers.items()}
        checks: dict[str, Any] = {f"{n}_tdgl": d["tdgl"] for n, d in described.items()}
        checks["old_source"] = (
            "the tree given by --old-tree" if args.old_tree else "a `git archive` export"
        )
        checks["same_problem"] = same_problem(described["old"], described["new"])
        log(f"tdgl: old {checks['old_tdgl']}, new {checks['new_tdgl']}")
        log(f"same problem: {checks['same_problem']}")
        index, _ = comparison_index()
        ref = reference(index, log)
        for name, worker in workers.items():
            report, _ = worker.run(1e-6, index)
            log(
                f"warm-up {name}: {report['steps_to_tc']} steps, {report['seconds_total']:.2f} s, "
                f"{report['stop']}"
            )
        table = sweep(workers, tolerances, repeats, index, ref["state"], log)
        for worker in workers.values():
            worker.close()
    checks["old_tight"] = next(r["error"] for r in table["old"] if r["tolerance"] == OLD_CHECK_TOL)
    ups = speedups(table)
    for u in ups:
        log(
            f"equal error {u['level']} ({u['error']:.2e}): to τ_c "
            f"{fmt(u['seconds_to_tc'][2], '.2f')}× ({cost_text(u['seconds_to_tc'][0], '.3f')} / "
            f"{cost_text(u['seconds_to_tc'][1], '.3f')} s), total "
            f"{fmt(u['seconds_total'][2], '.2f')}×"
        )
    total = time.perf_counter() - begin
    header = {
        "quick": args.quick,
        "total": total,
        "machine": machine(),
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "repeats": repeats,
    }
    if not args.no_docs:
        docs = output_dir(args.out, args.quick)
        out = docs / f"default_run_generated{'_quick' if args.quick else ''}.md"
        out.write_text(markdown(table, ups, ref, checks, header))
        log(f"wrote {out}")
    log(f"total {total:.0f}s")


if __name__ == "__main__":
    main()
