"""The CSV form of a bifurcation sweep: one schema, its writer and its reader.

:data:`GRANULAR_SCHEMA` and :data:`GENERIC_SCHEMA` are the single source of the columns: each
entry names a column and says how to take it from the sweep; :func:`columns` and
:func:`write_csv` use them, and :data:`GRANULAR_COLUMNS`, :data:`GENERIC_COLUMNS` are their
names. The last columns say how the table was made: the coefficient route and the closure
(g, transport) of a granular sweep, and the version of granular-tdgl that wrote it. Cells of
σ_c, q_c, d̄, β̄, γ̄ are empty where the layering mode has no critical wave number, branch
cells are empty where the branch does not exist, booleans are 1/0 and floats are written so
that they read back exactly.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .figures import version
from .sweep import GenericSweep, GranularSweep, Sweep


def _where_exists(amplitude2: np.ndarray, flag: np.ndarray) -> np.ndarray:
    """``flag`` where the branch exists, None (an empty CSV cell) elsewhere."""
    return np.where(np.isnan(amplitude2), None, flag)


Column = tuple[str, Callable[[Sweep], np.ndarray]]

#: The columns of the steady branches (trivial, node, saddle), shared by both kinds of sweep.
_BRANCH_SCHEMA: tuple[Column, ...] = (
    ("trivial_stable", lambda s: s.stable[:, 0]),
    ("amp2_node", lambda s: s.amplitude2[:, 1]),
    ("node_stable", lambda s: _where_exists(s.amplitude2[:, 1], s.stable[:, 1])),
    ("node_stable_fourier", lambda s: _where_exists(s.amplitude2[:, 1], s.stable_fourier[:, 1])),
    ("amp2_saddle", lambda s: s.amplitude2[:, 2]),
)


def _attribute(name: str) -> Column:
    return (name, lambda s: getattr(s, name))


def _constant(name: str) -> Column:
    return (name, lambda s: np.full(s.x.size, getattr(s, name)))


def _every_row(name: str, value: Callable[[Sweep], str]) -> Column:
    return (name, lambda s: np.full(s.x.size, value(s), dtype=object))


#: How the table was made, in every row: the version of granular-tdgl.
_VERSION: Column = _every_row("version", lambda s: version())
#: Columns of a granular sweep, in order: name and how to take it from a GranularSweep.
GRANULAR_SCHEMA: tuple[Column, ...] = (
    *(_attribute(n) for n in ("nu0", "e", "eps", "sigma_c", "q_c", "beta", "gamma")),
    ("class", lambda s: s.classes),
    *(_attribute(n) for n in ("d", "r2", "r4")),
    *_BRANCH_SCHEMA,
    _every_row("route", lambda s: s.route),
    _every_row("g", lambda s: s.closure.g_name),
    _every_row("transport", lambda s: s.closure.transport),
    _VERSION,
)
#: Columns of a generic sweep, in order.
GENERIC_SCHEMA: tuple[Column, ...] = (
    _attribute("sigma"),
    *(_constant(n) for n in ("beta", "gamma", "eps")),
    ("class", lambda s: s.classes),
    *_BRANCH_SCHEMA,
    _VERSION,
)
TEXT_COLUMNS = ("class", "route", "g", "transport", "version")
"""The columns read back as text; every other one is a number."""
#: Names of the columns of a granular sweep's CSV.
GRANULAR_COLUMNS: tuple[str, ...] = tuple(name for name, _ in GRANULAR_SCHEMA)
#: Names of the columns of a generic sweep's CSV.
GENERIC_COLUMNS: tuple[str, ...] = tuple(name for name, _ in GENERIC_SCHEMA)


def columns(sweep: Sweep) -> dict[str, np.ndarray]:
    """The sweep as named 1-D columns, in the order of its schema.

    Args:
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep`.

    Returns:
        Column name → array of shape (n,).
    """
    if isinstance(sweep, GranularSweep):
        schema = GRANULAR_SCHEMA
    elif isinstance(sweep, GenericSweep):
        schema = GENERIC_SCHEMA
    else:
        msg = f"sweep must be a GranularSweep or GenericSweep, got {type(sweep).__name__}"
        raise TypeError(msg)
    return {name: get(sweep) for name, get in schema}


def _cell(value: object) -> str:
    """One CSV cell: NaN and None empty, booleans 1/0, floats round-trip."""
    if value is None:
        return ""
    if isinstance(value, bool | np.bool_):
        return "1" if value else "0"
    if isinstance(value, float | np.floating):
        return "" if math.isnan(value) else repr(float(value))
    return str(value)


def write_csv(sweep: Sweep, path: str | Path) -> Path:
    """Write a sweep as CSV with a header row (:data:`GRANULAR_COLUMNS` or
    :data:`GENERIC_COLUMNS`), one row per point.

    Args:
        sweep: a :class:`~tdgl.analysis.sweep.GranularSweep` or
            :class:`~tdgl.analysis.sweep.GenericSweep`.
        path: the file to write (overwritten).

    Returns:
        The path written.
    """
    path = Path(path)
    table = columns(sweep)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(table)
        for row in zip(*(np.asarray(c, dtype=object) for c in table.values()), strict=True):
            writer.writerow([_cell(v) for v in row])
    return path


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Read a CSV written by :func:`write_csv` back into columns.

    Args:
        path: the CSV file.

    Lines starting with ``#`` are comments and skipped.

    Returns:
        Column name → array: :data:`TEXT_COLUMNS` as str, every other column as float
        (empty → NaN).
    """
    with Path(path).open(newline="") as handle:
        rows = list(csv.reader(line for line in handle if not line.startswith("#")))
    header, body = rows[0], rows[1:]
    out: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in body]
        if name in TEXT_COLUMNS:
            out[name] = np.array(cells, dtype=str)
        else:
            out[name] = np.array([float(c) if c else np.nan for c in cells])
    return out
