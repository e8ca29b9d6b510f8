"""The particle check's tables: ``blocks.csv`` (written as the run goes), ``base_state.csv``
and ``closures.csv`` (the interface other scripts read), each headed by how it was made."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable
from pathlib import Path

from coefficients.closure import TRANSPORTS, Closure
from coefficients.radial import RADIAL_DISTRIBUTIONS
from particles import Prediction, predict
from particles.base_state import Measurement
from particles.shear import ShearBlock

BASE_STATE_COLUMNS = (
    "e", "nu0", "particles", "strain", "seed",
    "temperature", "temperature_err", "pressure", "pressure_err",
    "shear_stress", "shear_stress_err", "g_contact", "g_contact_err",
    "uniform", "verdict",
)  # fmt: skip
"""The columns of ``base_state.csv``: a row per run (units m γ̇² d², d = 1)."""
CLOSURE_COLUMNS = (
    "g", "transport", "temperature", "pressure", "shear_stress", "g_contact",
    "temperature_ratio", "pressure_ratio", "shear_stress_ratio", "g_contact_ratio", "distance",
)  # fmt: skip
"""The columns of ``closures.csv``: a row per closure, its prediction in the grains' units and
prediction / grains; ``distance`` is the rms of the logs of the three stress-side ratios."""
BLOCK_COLUMNS = ("strain", "temperature", "p_xx", "p_yy", "p_xy", "g_contact", "max_mode")


def header(lines: Iterable[str]) -> str:
    """Comment lines (``# …``) that say how a table was made."""
    return "".join(f"# {line}\n" for line in lines)


def every_closure() -> list[Closure]:
    """Each g × each transport."""
    return [Closure(g=g, transport=t) for g in RADIAL_DISTRIBUTIONS for t in TRANSPORTS]


def in_range(closure: Closure, nu0: float) -> bool:
    """Whether ν0 lies in the closure's g range (a prediction beyond it is not made)."""
    return nu0 < closure.nu_max


class BlockWriter:
    """``blocks.csv``, a row per block as the run goes (flushed: an interrupt keeps them)."""

    def __init__(self, path: Path, provenance: list[str]) -> None:
        self.path = path
        self._file = path.open("w", newline="")
        self._file.write(header(provenance))
        self._csv = csv.writer(self._file)
        self._csv.writerow(BLOCK_COLUMNS)
        self._file.flush()

    def write(self, b: ShearBlock) -> None:
        modes = float(b.uniformity.density_modes.max())
        self._csv.writerow(
            [f"{v:.10g}" for v in (b.strain, b.temperature, b.p_xx, b.p_yy, b.p_xy)]
            + [f"{b.g_contact:.10g}", f"{modes:.4g}"]
        )
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def write_base_state(path: Path, m: Measurement, provenance: list[str]) -> None:
    """``base_state.csv`` of one run."""
    row = [m.e, m.nu0, m.particles, m.strain, m.seed]
    for est in (m.temperature, m.pressure, m.shear_stress, m.g_contact):
        row += [f"{est.mean:.8g}", f"{est.error:.3g}"]
    row += [str(m.uniform).lower(), m.verdict]
    with path.open("w", newline="") as f:
        f.write(header(provenance))
        writer = csv.writer(f)
        writer.writerow(BASE_STATE_COLUMNS)
        writer.writerow(row)


def comparison(m: Measurement) -> list[tuple[Prediction, dict[str, float]]]:
    """Every closure in range: its prediction and prediction / grains."""
    rows = []
    for closure in every_closure():
        if not in_range(closure, m.nu0):
            continue
        p = predict(closure, m.e, m.nu0)
        ratios = {
            "temperature": p.temperature / m.temperature.mean,
            "pressure": p.pressure / m.pressure.mean,
            "shear_stress": p.shear_stress / m.shear_stress.mean,
            "g_contact": p.g_contact / m.g_contact.mean,
        }
        logs = [math.log(ratios[k]) for k in ("temperature", "pressure", "shear_stress")]
        ratios["distance"] = math.sqrt(sum(x * x for x in logs) / len(logs))
        rows.append((p, ratios))
    return rows


def write_closures(path: Path, rows: list, provenance: list[str]) -> None:
    """``closures.csv``: a row per closure."""
    with path.open("w", newline="") as f:
        f.write(header(provenance))
        writer = csv.writer(f)
        writer.writerow(CLOSURE_COLUMNS)
        for p, r in rows:
            writer.writerow(
                [p.g, p.transport]
                + [f"{v:.6g}" for v in (p.temperature, p.pressure, p.shear_stress, p.g_contact)]
                + [f"{r[k]:.4f}" for k in ("temperature", "pressure", "shear_stress", "g_contact")]
                + [f"{r['distance']:.4f}"]
            )
