"""``granular-tdgl sweep``: every point of a sweep file (docs/sweeps.md) on Dask, with
:mod:`granular_tdgl.sweep`; its own one-line errors, 130 on Ctrl-C."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..startup import interrupts_raise
from .extras import missing_extra


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """The ``sweep`` sub-command's parser."""
    sweep = subparsers.add_parser(
        "sweep",
        help="run every point of a sweep file on Dask; writes DIR/sweep.csv + sweep.png",
        description="Run the points of a sweep file (docs/sweeps.md) on a local Dask cluster "
        "or a running one (--scheduler), appending one row per point to DIR/sweep.csv.",
    )
    sweep.add_argument("sweep", help="a TOML sweep file")
    sweep.add_argument(
        "--out",
        default=None,
        help="sweep directory (default: ./NAME-out in the working directory, NAME the sweep "
        "file's name without .toml)",
    )
    sweep.add_argument(
        "--scheduler", default=None, help="address of a running Dask scheduler (tcp://HOST:PORT)"
    )
    sweep.add_argument(
        "--workers", type=int, default=None, help="local cluster processes (default: cores)"
    )
    sweep.add_argument(
        "--resume", action="store_true", help="run only the points missing from the table"
    )
    sweep.add_argument("--overwrite", action="store_true", help="replace an existing sweep")
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    sweep.set_defaults(run=main)
    return sweep


def main(args: argparse.Namespace) -> int:
    """Run the sweep; 0, 2 if it was refused or a point failed, 130 on Ctrl-C (resumable)."""
    from .. import sweep as sweeps
    from ..sweep_schema import load_sweep

    interrupts_raise()

    try:
        spec = load_sweep(args.sweep)
        out = Path(args.out) if args.out is not None else default_out(args.sweep)
        table = sweeps.sweep(
            spec,
            out,
            scheduler=args.scheduler,
            workers=args.workers,
            resume=args.resume,
            overwrite=args.overwrite,
            progress=not args.no_progress,
        )
    except sweeps.SweepInterrupted as stop:
        print(f"granular-tdgl sweep: {stop}; continue with --resume", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("granular-tdgl sweep: interrupted before any point ran", file=sys.stderr)
        return 130
    except (ValueError, OSError) as err:
        print(f"granular-tdgl sweep: error: {err}", file=sys.stderr)
        return 2
    except Exception as err:  # one line, never a traceback (the table holds what finished)
        missing = missing_extra(err)
        if missing:
            print(f"granular-tdgl sweep: error: {missing}", file=sys.stderr)
            return 2
        print(f"granular-tdgl sweep: unexpected {type(err).__name__}: {err}", file=sys.stderr)
        return 2
    errors = int((table["status"] == "error").sum())
    print(
        f"sweep {spec.name!r}: ran {table.attrs['ran']} of {len(table)} points "
        f"({errors} errors); wrote {out / 'sweep.csv'}"
    )
    if errors:
        print(
            f"granular-tdgl sweep: error: {errors} of {len(table)} points failed (status "
            f"'error'; the message is in the error column of {out / 'sweep.csv'})",
            file=sys.stderr,
        )
        return 2
    return 0


def default_out(sweep_file: str) -> Path:
    """The default sweep directory: ./NAME-out in the working directory (like run's
    ./granular-tdgl-out), never beside the sweep file (which may lie in the repository)."""
    return Path(f"{Path(sweep_file).stem}-out")
