"""The particle base-state point of a sweep (``kind = "particles"``, docs/sweeps.md): one
``granular-tdgl particles`` run of :func:`granular_tdgl.grains.check.check`, as a Dask task.

A particle scene is plain data by sections, as a scene is (so that a sweep's axes name its
dotted keys)::

    [model]      e = 0.9, nu0 = 0.4         # required
    [initial]    seed = 0
    [particles]  count = 2000, strain = 40.0, stiffness = 1e5

:data:`KEYS` maps each dotted key to the argument of :func:`~granular_tdgl.grains.check.check`
it sets, whose :func:`~granular_tdgl.grains.check.check_parameter` is the one check of its
value. :func:`run_point` runs the check in a temporary directory (``keep = "summary"``) or in
the point's directory (``keep = "all"``: ``blocks.csv``, ``base_state.csv``,
``closures.csv``) and returns the row: the stationary T, p, −P_xy and g(d⁺) with the run's
blocking errors, and whether the state is uniform shear (a flagged state is a row with its
verdict, never compared). A value invalid at the point (``ValueError``) is an "error" row with
the message; any other exception propagates, for Dask's retries.
"""

from __future__ import annotations

import math
import shutil
import tempfile
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..scene import SceneError

KEYS = {
    "model.e": "e",
    "model.nu0": "nu0",
    "initial.seed": "seed",
    "particles.count": "particles",
    "particles.strain": "strain",
    "particles.stiffness": "stiffness",
}
"""Every dotted key of a particle scene → the argument of the check it sets."""
REQUIRED = ("model.e", "model.nu0")
"""The keys a particle scene must give."""
QUANTITIES = ("temperature", "pressure", "shear_stress", "g_contact")
"""The measured quantities: T/(m γ̇² d²), p and −P_xy in m γ̇², g(d⁺)."""
RESULTS = (
    "status",
    "uniform",
    "verdict",
    *(name for q in QUANTITIES for name in (q, f"{q}_err")),
    "converged",
    "start_strain",
    "error",
    "worker",
    "wall_time",
)
"""The result columns of a particle point's row: ``status`` "complete" (measured) or
"error"; ``uniform`` and ``verdict`` (:func:`particles.base_state.measure`); each quantity
with its standard error from the run's blocks; ``converged`` whether every blocking error
reached its plateau (if not, the errors are lower bounds); ``start_strain`` where the
stationary part begins."""
ROW_BYTES = 512
"""Disk of a row of the sweep table."""
BLOCK_BYTES = 120
"""Disk of a row of a kept ``blocks.csv``."""


@dataclass(frozen=True)
class ParticleScene:
    """One particle check's settings (module docstring), with their defaults those of
    ``granular-tdgl particles``."""

    e: float
    nu0: float
    seed: int = 0
    particles: int = 2000
    strain: float = 40.0
    stiffness: float = 1e5
    name: str = "particles"

    def to_dict(self) -> dict[str, Any]:
        """The scene as plain data by sections; :func:`from_dict` inverts it."""
        data: dict[str, Any] = {"name": self.name}
        for key, name in KEYS.items():
            section, field = key.split(".")
            data.setdefault(section, {})[field] = getattr(self, name)
        return data


def check_value(key: str, value: Any) -> Any:
    """One value of a dotted key, checked (a ``SceneError`` naming the key and the range)."""
    if key not in KEYS:
        msg = f"{key}: not a key of a particle scene ({', '.join(KEYS)})"
        raise SceneError(msg)
    from .check import check_parameter

    try:
        return check_parameter(KEYS[key], value, key)
    except (TypeError, ValueError) as err:
        raise SceneError(str(err)) from None


def from_dict(data: dict[str, Any]) -> ParticleScene:
    """A particle scene from plain data (an inline table, a TOML file, ``to_dict()``); every
    value checked, unknown keys refused."""
    values: dict[str, Any] = {}
    for section, table in data.items():
        if section in ("name", "base"):
            continue
        if not isinstance(table, dict):
            msg = f"{section} must be a table of a particle scene ({', '.join(KEYS)})"
            raise SceneError(msg)
        for field, value in table.items():
            key = f"{section}.{field}"
            values[KEYS[key] if key in KEYS else key] = check_value(key, value)
    missing = [key for key in REQUIRED if KEYS[key] not in values]
    if missing:
        msg = f"{missing[0]} is required for a particle scene"
        raise SceneError(msg)
    return ParticleScene(name=str(data.get("name", "particles")), **values)


def load(path: Path) -> ParticleScene:
    """A particle scene from a TOML file."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as err:
        msg = f"particle scene {str(path)!r} cannot be read as TOML: {err}"
        raise SceneError(msg) from None
    data.setdefault("name", path.stem)
    return from_dict(data)


def require() -> None:
    """Refuse, in one line naming the extra, a particle sweep without LAMMPS."""
    from particles.engine import lammps_module

    lammps_module()


def run_point(data: dict[str, Any], keep: str, directory: str) -> dict[str, Any]:
    """Run one particle check and return its row (the keys of :data:`RESULTS`).

    Args:
        data: the point's particle scene as plain data.
        keep: "summary" (run in a temporary directory, keep nothing) or "all" (keep the
            check's tables in ``directory``).
        directory: the point's output directory (used for "all").
    """
    from ..sweep_logs import worker_address
    from .check import check

    begun = time.perf_counter()
    row: dict[str, Any] = dict.fromkeys(RESULTS, math.nan)
    row.update(status="error", uniform="", verdict="", converged="", error="")
    row["worker"] = worker_address()
    scratch = Path(tempfile.mkdtemp(prefix="grains-point-")) if keep != "all" else None
    out = scratch if scratch is not None else Path(directory)
    try:
        try:
            scene = from_dict(data)
            result = check(
                scene.e, scene.nu0, out, particles=scene.particles, strain=scene.strain,
                seed=scene.seed, stiffness=scene.stiffness, progress=False,
            )  # fmt: skip
        except ValueError as err:  # SceneError and the check's refusals: a result here
            row["error"] = str(err)
            return row
        m = result.measurement
        if m is None:  # too few stationary blocks
            row["error"] = result.message
            return row
        row.update(status="complete", uniform=m.uniform, verdict=m.verdict)
        estimates = [getattr(m, q) for q in QUANTITIES]
        for q, est in zip(QUANTITIES, estimates, strict=True):
            row[q], row[f"{q}_err"] = est.mean, est.error
        row["converged"] = all(est.converged for est in estimates)
        row["start_strain"] = m.start_strain
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
        row["wall_time"] = time.perf_counter() - begun
    return row


def point_bytes(spec: Any) -> int:
    """Disk one point of the sweep ``spec`` (:class:`~granular_tdgl.sweep_schema.Sweep`)
    needs for its ``keep``: its row, and for "all" the check's tables."""
    if spec.keep == "summary":
        return ROW_BYTES
    from particles.shear import BLOCK_STRAIN

    strains = spec.axes.get("particles.strain", [spec.base.strain])
    return ROW_BYTES + 8192 + BLOCK_BYTES * math.ceil(max(strains) / BLOCK_STRAIN)


def number(value: float) -> str:
    """``1e5`` for 100000.0 (a power of ten above 1000), else as ``%g`` writes it."""
    exponent = math.log10(value) if value > 0 else 0.0
    return f"1e{exponent:.0f}" if value > 1e3 and exponent.is_integer() else f"{value:g}"


def title(scene: ParticleScene, swept: dict[str, str]) -> str:
    """The model and its parameter point in one line; a swept key shown by its range."""

    def show(key: str, value: float) -> str:
        return swept.get(key, number(value))

    return (
        "frictionless inelastic disks in uniform shear (LAMMPS, Hookean contacts, "
        f"k_n·d²/T_s = {show('particles.stiffness', scene.stiffness)}, Lees–Edwards): "
        f"e = {show('model.e', scene.e)}, ν0 = {show('model.nu0', scene.nu0)}, "
        f"N = {show('particles.count', scene.particles)}, strain "
        f"{show('particles.strain', scene.strain)}"
    )
