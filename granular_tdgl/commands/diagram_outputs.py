"""Where ``granular-tdgl bifurcation`` writes (both models): its ``--out`` and ``--force``.

The name alone says where: ``DIR/`` (ending in a separator) means DIR/diagram.png and
DIR/diagram.csv; anything else is a prefix, PREFIX.png and PREFIX.csv, a ``.png`` or ``.csv``
at its end dropped first. What exists on disk never changes that; a prefix naming an existing
directory is refused, with the ``DIR/`` spelling that writes into it.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

SUFFIXES = (".png", ".csv")
"""The endings of the two files; a prefix ending in one of them is taken without it."""


def add_output_options(parser: argparse.ArgumentParser) -> None:
    """``--out`` (required) and ``--force``."""
    parser.add_argument(
        "--out",
        required=True,
        help="where to write, by the name alone: DIR/ (ending in /) writes DIR/diagram.png "
        "and DIR/diagram.csv; any other name is a prefix: --out NAME (or NAME.png, NAME.csv) "
        "writes NAME.png and NAME.csv; the folder is made if missing; a prefix that is an "
        "existing directory is refused (write DIR/)",
    )
    parser.add_argument(
        "--force", action="store_true", help="overwrite the figure and table if they exist"
    )


def output_paths(out: str) -> tuple[Path, Path]:
    """The figure and the table that ``--out`` names (module docstring), by the name alone."""
    if out.endswith(("/", os.sep)):
        directory = Path(out)
        return directory / "diagram.png", directory / "diagram.csv"
    prefix = Path(out)
    if prefix.suffix in SUFFIXES:
        prefix = prefix.with_suffix("")
    png, csv = (prefix.with_name(prefix.name + suffix) for suffix in SUFFIXES)
    return png, csv


def diagram_outputs(args: argparse.Namespace) -> tuple[Path, Path]:
    """The figure and table ``--out`` names (:func:`output_paths`); the folder is made if
    missing (:func:`granular_tdgl.lock.prepare_directory`); refused if they exist without
    --force, or if a prefix is an existing directory."""
    png, csv = output_paths(args.out)
    if not args.out.endswith(("/", os.sep)) and Path(args.out).is_dir():
        msg = (
            f"--out {args.out!r} is a directory: write --out {args.out.rstrip(os.sep)}/ to "
            "write diagram.png and diagram.csv into it, or give a prefix for NAME.png, NAME.csv"
        )
        raise ValueError(msg)
    from ..lock import prepare_directory

    prepare_directory(png.parent)  # made if missing, like run's --out
    existing = [str(p) for p in (png, csv) if p.exists()]
    if existing and not args.force:
        msg = f"--out {args.out!r}: {', '.join(existing)} exists; pass --force to overwrite"
        raise ValueError(msg)
    return png, csv
