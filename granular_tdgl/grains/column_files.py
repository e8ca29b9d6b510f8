"""A sheared column's samples on disk, written as the run goes.

``OUT/column.csv`` has a row per sample: the strain, T* and the density's Fourier amplitudes
n_m (real and imaginary parts, :mod:`particles.column`); ``OUT/profiles.csv`` the
area-fraction profile ν(y) of each sample and ``OUT/flow.csv`` its mean-flow departure
u_x − γ̇y. Each is headed by how it was made and flushed after every row, so that an
interrupted run leaves readable files. One process writes into OUT at a time (the output
lock). :func:`read_column` reads them back.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from particles.column import ColumnSample, ShearedColumn

from ..lock import output_lock
from . import check
from .tables import header


def provenance(column: ShearedColumn) -> list[str]:
    """How the files were made: the particle check's lines (:func:`.check.provenance`) and
    what the columns hold."""
    return [
        *check.provenance(column.shear),
        "n_m = mean_j exp(-2 pi i m y_j/L_y); T in m gamma_dot^2 d^2; profile: area fraction "
        f"in {column.layers} layers of y from the bottom",
    ]


def run_column(column: ShearedColumn, strain: float, out: Path) -> int:
    """Run ``column`` to ``strain`` writing ``OUT/column.csv`` and ``OUT/profiles.csv`` as it
    goes; returns the number of samples written (Ctrl-C ends the run with the files kept)."""
    written = 0
    with output_lock(out):
        made = header(provenance(column))
        names = ["strain", "temperature"]
        for m in range(1, column.modes + 1):
            names += [f"n{m}_re", f"n{m}_im"]
        with (
            (out / "column.csv").open("w", newline="") as fc,
            (out / "profiles.csv").open("w", newline="") as fp,
            (out / "flow.csv").open("w", newline="") as fu,
        ):
            files = (fc, fp, fu)
            wc, wp, wu = (csv.writer(f) for f in files)
            layers = ["strain"] + [f"layer{j}" for j in range(column.layers)]
            for f, w, first in zip(files, (wc, wp, wu), (names, layers, layers), strict=True):
                f.write(made)
                w.writerow(first)
            try:
                for sample in column.samples(strain):
                    _write(wc, wp, wu, sample)
                    for f in files:
                        f.flush()
                    written += 1
            except KeyboardInterrupt:
                pass
            finally:
                column.close()
    return written


def _write(wc: csv.writer, wp: csv.writer, wu: csv.writer, s: ColumnSample) -> None:
    row = [f"{s.strain:.10g}", f"{s.temperature:.8g}"]
    for z in s.modes:
        row += [f"{z.real:.8g}", f"{z.imag:.8g}"]
    wc.writerow(row)
    wp.writerow([f"{s.strain:.10g}"] + [f"{v:.5g}" for v in s.profile])
    wu.writerow([f"{s.strain:.10g}"] + [f"{v:.5g}" for v in s.flow])


@dataclass(frozen=True)
class ColumnRecord:
    """A column run read back: ``strain`` (S,), ``temperature`` (S,), ``modes`` (S, M)
    complex, ``profiles`` (S, layers), and the run's header lines."""

    strain: np.ndarray
    temperature: np.ndarray
    modes: np.ndarray
    profiles: np.ndarray
    flow: np.ndarray
    made: list[str]


def read_column(out: Path) -> ColumnRecord:
    """The samples of a column run in ``out`` (a run cut short gives the rows written)."""
    made, table = _table(out / "column.csv")
    _, profiles = _table(out / "profiles.csv")
    _, flow = _table(out / "flow.csv")
    rows = min(table.shape[0], profiles.shape[0], flow.shape[0])
    table, profiles, flow = table[:rows], profiles[:rows], flow[:rows]
    modes = table[:, 2::2] + 1j * table[:, 3::2]
    return ColumnRecord(table[:, 0], table[:, 1], modes, profiles[:, 1:], flow[:, 1:], made)


def _table(path: Path) -> tuple[list[str], np.ndarray]:
    """The header lines and the complete numeric rows of one of the files."""
    lines = path.read_text().splitlines()
    made = [line[2:] for line in lines if line.startswith("# ")]
    body = [line for line in lines if line and not line.startswith("#")][1:]
    width = len(body[0].split(",")) if body else 0
    rows = [[float(v) for v in line.split(",")] for line in body if len(line.split(",")) == width]
    return made, np.array(rows, dtype=float).reshape(len(rows), width)
