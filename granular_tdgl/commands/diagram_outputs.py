"""Where ``granular-tdgl bifurcation`` writes (both models): its ``--out`` and ``--force``."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def add_output_options(parser: argparse.ArgumentParser) -> None:
    """``--out`` (required) and ``--force``."""
    parser.add_argument(
        "--out",
        required=True,
        help="where to write: a directory (an existing one, or a path ending in /, made if "
        "missing) gets diagram.png and diagram.csv; anything else is a prefix, PREFIX.png and "
        "PREFIX.csv (its folder made if missing)",
    )
    parser.add_argument(
        "--force", action="store_true", help="overwrite the figure and table if they exist"
    )


def diagram_outputs(args: argparse.Namespace) -> tuple[Path, Path]:
    """The figure and table ``--out`` names: DIR/diagram.{png,csv} for a directory (an existing
    one, or a path ending in /), else PREFIX.png and PREFIX.csv; the folder is made if missing
    (:func:`granular_tdgl.lock.prepare_directory`); refused if they exist without --force."""
    into_directory = args.out.endswith(("/", os.sep)) or Path(args.out).is_dir()
    if into_directory:
        directory = Path(args.out)
        png, csv = directory / "diagram.png", directory / "diagram.csv"
    else:
        prefix = Path(args.out)
        directory = prefix.parent
        png, csv = (prefix.with_name(prefix.name + suffix) for suffix in (".png", ".csv"))
    from ..lock import prepare_directory

    prepare_directory(directory)  # made if missing, like run's --out
    existing = [str(p) for p in (png, csv) if p.exists()]
    if existing and not args.force:
        msg = f"--out {args.out!r}: {', '.join(existing)} exists; pass --force to overwrite"
        raise ValueError(msg)
    return png, csv
