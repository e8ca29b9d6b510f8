"""The sweep table ``DIR/sweep.csv``: one row per point, appended as points finish.

Columns: ``index``, one per axis (named by its dotted key), ``seed`` (unless an axis sets
it), then the results of the sweep's kind of point (:attr:`Sweep.results
<granular_tdgl.sweep_schema.Sweep.results>`). The rows of a chunk of points are written and
flushed when the chunk finishes, so an interrupted sweep leaves a complete table of what ran;
at the end the rows are rewritten sorted by index (:func:`finish`), so the file does not
depend on the order of completion.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import pandas as pd

from .sweep_schema import Sweep

FILENAME = "sweep.csv"


def columns(sweep: Sweep) -> list[str]:
    """The table's columns, in order."""
    seed = [] if sweep.seed_key in sweep.axes else ["seed"]
    return ["index", *sweep.axes, *seed, *sweep.results]


def done(path: Path) -> set[int]:
    """The indices of the points already in the table (empty if there is none)."""
    if not path.is_file():
        return set()
    with path.open(newline="") as f:
        return {int(row["index"]) for row in csv.DictReader(f) if row.get("index")}


def append(path: Path, names: list[str], rows: list[dict[str, Any]]) -> None:
    """Append rows (the header first if the file is new) in one write and flush them."""
    new = not path.is_file() or path.stat().st_size == 0
    with path.open("a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        if new:
            writer.writeheader()
        writer.writerows({k: _cell(row.get(k)) for k in names} for row in rows)
        f.flush()


def finish(path: Path) -> pd.DataFrame:
    """Read the table, sort it by index, rewrite it; return it."""
    table = pd.read_csv(path, keep_default_na=False, na_values=["nan", "NaN", ""])
    table = table.sort_values("index", kind="stable").reset_index(drop=True)
    table.to_csv(path, index=False)
    return table


def _cell(value: Any) -> Any:
    """Lists (an axis over ``domain.length``, say) as JSON; numbers and text unchanged."""
    if isinstance(value, list | tuple | dict):
        return json.dumps(value)
    return value
