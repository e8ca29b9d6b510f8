"""``granular-tdgl run``: run a scene (docs/scenes.md) with :mod:`granular_tdgl.run`."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..startup import STARTED, interrupts_raise


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """The ``run`` sub-command's parser."""
    run = subparsers.add_parser(
        "run",
        help="run a scene (default: the built-in granular hybrid scene); writes run.h5 + PNGs",
        description="Run a TDGL scene with a progress bar, writing OUT/run.h5 (readable with "
        "py-pde's FileStorage) frame by frame and PNG plots at the end. One process writes "
        "into OUT at a time; Ctrl-C leaves a readable file and --resume continues it. See "
        "docs/scenes.md.",
    )
    run.add_argument(
        "scene", nargs="?", default=None, help="a TOML scene file (default: the built-in scene)"
    )
    run.add_argument(
        "--out",
        default=None,
        help="output directory (default: the scene's output.directory, ./granular-tdgl-out)",
    )
    run.add_argument(
        "--overwrite",
        "--force",
        action="store_true",
        help="replace an existing run in the output directory",
    )
    run.add_argument(
        "--resume", action="store_true", help="continue the run stored in the output directory"
    )
    run.add_argument(
        "--quick",
        action="store_true",
        help="quick mode: at most 32 points per axis, two output intervals",
    )
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.add_argument("--no-plots", action="store_true", help="do not write the PNG plots")
    run.add_argument(
        "--max-memory",
        type=float,
        default=None,
        metavar="GB",
        help="refuse a run needing more memory than this (default: half of the memory "
        "available now)",
    )
    run.set_defaults(run=main)
    return run


def main(args: argparse.Namespace) -> int:
    """Run the scene and print its summary; 0, or 130 if Ctrl-C stopped it (resumable)."""
    from .. import run as runner
    from .. import scene as scenes
    from ..runfile import RunFile, RunFileError

    interrupts_raise()

    if args.resume and args.scene is None:
        out = Path(args.out or scenes.Output().directory)
        try:
            scene = runner.stored_scene(RunFile.existing(out / runner.FILENAME).path)
        except RunFileError as err:
            msg = f"--resume: {err}"
            raise ValueError(msg) from None
    else:
        scene = scenes.default_scene() if args.scene is None else scenes.load_scene(args.scene)
    if args.quick:
        scene = scenes.quick(scene)
    if args.max_memory is not None:  # NaN would disable the guard, a negative refuse all
        from foundation.checks import real_scalar

        real_scalar("--max-memory (GB)", args.max_memory, positive=True)
    result = runner.run(
        scene,
        out=None if args.out is None else Path(args.out),
        overwrite=args.overwrite,
        resume=args.resume,
        progress=not args.no_progress,
        plots=False if args.no_plots else None,
        started=STARTED,
        max_memory=None if args.max_memory is None else args.max_memory * 1e9,
    )
    print(runner.summary(result))
    if result.status == "interrupted":
        print(f"granular-tdgl run: {result.stop}", file=sys.stderr)
        return 130
    return 0
