"""``granular-tdgl particles``: uniform shear in grains beside every closure's prediction.

One run of :class:`particles.UniformShear` in blocks: each block is appended to
``OUT/blocks.csv`` as it ends; at the end (or at Ctrl-C, from the blocks run so far)
``OUT/base_state.csv`` gets the stationary means with their error bars and
``OUT/closures.csv`` every closure's prediction (each g × each transport, in g's range) with
prediction / grains. The summary says in one line each what the paper's closure predicts and
what the grains give, and names the closure nearest to the grains (the smallest rms of the
logs of T, p and −P_xy ratios). One process writes into OUT at a time (the output lock).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from coefficients.closure import Closure
from foundation.checks import check_range, integer_at_least, real_scalar
from foundation.memory import check_memory
from particles import UniformShear, predict
from particles.base_state import MIN_STATIONARY, Measurement, measure
from particles.engine import lammps_module
from particles.shear import BLOCK_STRAIN

from ..lock import output_lock
from .tables import BlockWriter, comparison, write_base_state, write_closures

PARAMETERS = ("e", "nu0", "particles", "strain", "seed", "stiffness")
"""The arguments of :func:`check` that set the run."""
BYTES_PER_PARTICLE = 4096
"""LAMMPS's memory per disk (atoms, neighbour lists, ghosts), generously."""


@dataclass
class CheckResult:
    """What a particle check did."""

    status: str = "running"
    measurement: Measurement | None = None
    rows: list = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    message: str = ""


def provenance(shear: UniformShear) -> list[str]:
    """How the tables were made."""
    try:
        project = version("granular-tdgl")
    except PackageNotFoundError:
        project = "unknown"
    return [
        f"granular-tdgl {project}: particles.UniformShear (LAMMPS, frictionless Hookean disks, "
        "Lees-Edwards)",
        f"e = {shear.e}, nu0 = {shear.nu0}, particles = {shear.particles}, seed = {shear.seed}, "
        f"stiffness = {shear.stiffness:g} (k_n d^2/T_s), box {shear.lx:.4g} x {shear.ly:.4g} d",
        "units: T/(m gamma_dot^2 d^2), stresses per area in m gamma_dot^2 (d = 1)",
    ]


def check_parameter(name: str, value: Any, label: str) -> Any:
    """One argument of :func:`check` checked (``label`` names it in the one-line error); the
    value, as the run takes it."""
    if name == "e":
        return float(check_range(label, value, 0.0, 1.0, closed_high=True))
    if name == "nu0":
        return float(check_range(label, value, 0.0, 0.72, closed_high=True))
    if name == "particles":
        count = integer_at_least(label, value, 16)
        check_memory(label, count, BYTES_PER_PARTICLE * count)
        return count
    if name == "strain":
        strain = real_scalar(label, value, positive=True)
        least = 2 * MIN_STATIONARY * BLOCK_STRAIN
        if strain < least:
            blocks = f"{2 * MIN_STATIONARY} blocks of {BLOCK_STRAIN:g}"
            msg = f"{label} = {strain:g}: at least {least:g} ({blocks})"
            raise ValueError(msg)
        return strain
    if name == "seed":
        return integer_at_least(label, value, 0)
    if name == "stiffness":
        return float(check_range(label, value, 1e3, math.inf, closed_low=True))
    msg = f"{label}: not a parameter of the particle check ({', '.join(PARAMETERS)})"
    raise ValueError(msg)


def check(
    e: float,
    nu0: float,
    out: Path,
    *,
    particles: int = 2000,
    strain: float = 40.0,
    seed: int = 0,
    stiffness: float = 1e5,
    progress: bool = True,
) -> CheckResult:
    """Run the particle check into ``out`` (module docstring); Ctrl-C keeps what was run."""
    given = {"e": e, "nu0": nu0, "particles": particles, "strain": strain, "seed": seed}
    for name, value in (given | {"stiffness": stiffness}).items():
        check_parameter(name, value, f"--{name}")
    lammps_module()  # a missing [particles] extra is refused before OUT is made
    result = CheckResult()
    with output_lock(out):
        shear = UniformShear(e, nu0, particles=particles, seed=seed, stiffness=stiffness)
        made = provenance(shear)
        writer = BlockWriter(out / "blocks.csv", made)
        result.files.append(writer.path)
        blocks = []
        bar = _bar(strain) if progress else None
        try:
            for block in shear.blocks(strain):
                blocks.append(block)
                writer.write(block)
                if bar is not None:
                    bar.n = round(block.strain, 6)
                    bar.refresh()
            result.status = "complete"
        except KeyboardInterrupt:
            result.status = "interrupted"
        finally:
            writer.close()
            shear.close()
            if bar is not None:
                bar.close()
        try:
            m = measure(blocks, e=e, nu0=nu0, particles=particles, seed=seed)
        except ValueError as err:
            result.message = str(err)
            return result
        result.measurement = m
        result.rows = comparison(m) if m.uniform else []
        write_base_state(out / "base_state.csv", m, made)
        result.files.append(out / "base_state.csv")
        if result.rows:
            write_closures(out / "closures.csv", result.rows, made)
            result.files.append(out / "closures.csv")
    return result


def _bar(strain: float) -> Any:
    from tqdm import tqdm

    return tqdm(total=strain, desc="uniform shear", unit=" strain", file=sys.stderr)


def summary(result: CheckResult) -> str:
    """The summary: the grains, the paper's closure, the nearest closure, the files."""
    lines = [f"status: {result.status}"]
    m = result.measurement
    if m is None:
        lines.append(f"no measurement: {result.message}")
    else:
        t = m.temperature
        lines.append(
            f"grains (e = {m.e}, ν0 = {m.nu0}, N = {m.particles}, strain {m.strain:g}, "
            f"stationary from {m.start_strain:g}): T = {t.mean:.4g} ± {t.error:.2g} m γ̇² d², "
            f"p = {m.pressure.mean:.4g} ± {m.pressure.error:.2g}, −P_xy = "
            f"{m.shear_stress.mean:.4g} ± {m.shear_stress.error:.2g} m γ̇², g(d⁺) = "
            f"{m.g_contact.mean:.4g} ± {m.g_contact.error:.2g}"
        )
        if not m.uniform:
            lines.append(f"not uniform shear, so no closure is compared: {m.verdict}")
        else:
            paper = predict(Closure(), m.e, m.nu0)
            lines.append(
                f"paper's closure (eq:theta0 with 1 − e² read literally, Henderson g): "
                f"T = {paper.temperature:.4g} ({paper.temperature / t.mean:.3g} × the grains'), "
                f"p = {paper.pressure:.4g}, −P_xy = {paper.shear_stress:.4g}"
            )
            best, ratios = min(result.rows, key=lambda r: r[1]["distance"])
            lines.append(
                f"nearest closure: g = {best.g}, transport = {best.transport}: T × "
                f"{ratios['temperature']:.3g}, p × {ratios['pressure']:.3g}, −P_xy × "
                f"{ratios['shear_stress']:.3g} (rms log {ratios['distance']:.3g}; "
                f"{len(result.rows)} closures in closures.csv)"
            )
    lines.append("files: " + ", ".join(str(f) for f in result.files))
    return "\n".join(lines)
