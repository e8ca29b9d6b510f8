"""The particle point of a sweep (``kind = "particles"``): a sweep of two points × two seeds on
Dask, its resume, each row against a direct run, and its refusals."""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import pytest

from granular_tdgl import cli
from granular_tdgl.grains.point import QUANTITIES
from granular_tdgl.scene import SceneError
from granular_tdgl.sweep import sweep
from granular_tdgl.sweep_schema import SweepError, load_sweep, sweep_from_dict
from particles import UniformShear
from particles.base_state import measure

SWEEP = """
kind = "particles"
[scene]
model = { e = 0.9, nu0 = 0.3 }
particles = { count = 64, strain = 16.0 }
[axes]
"model.nu0" = [0.2, 0.3]
"initial.seed" = [0, 1]
"""


def write(directory: Path, text: str = SWEEP) -> Path:
    path = directory / "grains.toml"
    path.write_text(text)
    return path


def direct(e: float, nu0: float, seed: int) -> dict[str, float]:
    """The same point as a direct UniformShear run measured by measure()."""
    shear = UniformShear(e, nu0, particles=64, seed=seed)
    try:
        blocks = shear.run(16.0)
    finally:
        shear.close()
    m = measure(blocks, e=e, nu0=nu0, particles=64, seed=seed)
    values = {}
    for q in QUANTITIES:
        values[q], values[f"{q}_err"] = getattr(m, q).mean, getattr(m, q).error
    return values


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, pd.DataFrame]:
    directory = tmp_path_factory.mktemp("grains")
    path = write(directory)
    return path, sweep(load_sweep(path), directory / "out", workers=1, progress=False)


@pytest.mark.slow
def test_a_particle_sweep_holds_every_point_and_its_seeds(
    swept: tuple[Path, pd.DataFrame],
) -> None:
    _, table = swept
    assert table["model.nu0"].tolist() == [0.2, 0.2, 0.3, 0.3]
    assert table["initial.seed"].tolist() == [0, 1, 0, 1]
    assert (table["status"] == "complete").all(), table["error"].tolist()
    assert table["uniform"].all()
    assert (table["temperature_err"] > 0).all()
    # the seeds differ: two independent runs of each point
    first, second = table[table["initial.seed"] == 0], table[table["initial.seed"] == 1]
    assert (first["temperature"].to_numpy() != second["temperature"].to_numpy()).all()


@pytest.mark.slow
def test_a_row_equals_a_direct_run_with_its_seed(swept: tuple[Path, pd.DataFrame]) -> None:
    """LAMMPS on one process is deterministic for a fixed seed: the worker's run and a run in
    this process agree to the last digit the table keeps (twice the same direct run too)."""
    _, table = swept
    row = table[(table["model.nu0"] == 0.3) & (table["initial.seed"] == 1)].iloc[0]
    once, twice = direct(0.9, 0.3, 1), direct(0.9, 0.3, 1)
    assert once == twice
    for name, value in once.items():
        assert row[name] == pytest.approx(value, rel=1e-14, abs=0.0), name


@pytest.mark.slow
def test_resume_runs_only_the_missing_points(
    swept: tuple[Path, pd.DataFrame], tmp_path: Path
) -> None:
    path, table = swept
    out = tmp_path / "out"
    done = path.parent / "out"
    out.mkdir()
    for name in ("sweep.json", "sweep.csv"):
        (out / name).write_bytes((done / name).read_bytes())
    kept = table.drop(index=[3])  # as an interruption after three points leaves it
    kept.to_csv(out / "sweep.csv", index=False)
    again = sweep(load_sweep(path), out, workers=1, resume=True, progress=False)
    assert again.attrs["ran"] == 1
    assert again["index"].tolist() == [0, 1, 2, 3]
    stable = [c for c in table.columns if c not in ("worker", "wall_time")]
    pd.testing.assert_frame_equal(again[stable], table[stable])


def test_bad_particle_axes_are_refused_naming_the_key(tmp_path: Path) -> None:
    base = {"kind": "particles", "scene": {"model": {"e": 0.9, "nu0": 0.3}}}
    with pytest.raises(SweepError, match=r"axis 'model\.e', value 1 \(1\.5\): model\.e = 1\.5"):
        sweep_from_dict({**base, "axes": {"model.e": [0.9, 1.5]}})
    with pytest.raises(SweepError, match=r"axis 'model\.eps': not a particles key"):
        sweep_from_dict({**base, "axes": {"model.eps": [0.1]}})
    with pytest.raises(SweepError, match=r"particles\.strain = 4: at least 16"):
        sweep_from_dict({**base, "axes": {"particles.strain": [4.0]}})
    with pytest.raises(SweepError, match="keep = 'final': must be one of 'summary', 'all'"):
        sweep_from_dict({**base, "keep": "final", "axes": {"model.e": [0.9]}})
    with pytest.raises(SceneError, match=r"model\.nu0 is required for a particle scene"):
        sweep_from_dict({**base, "scene": {"model": {"e": 0.9}}, "axes": {"model.e": [0.9]}})


def test_without_lammps_the_sweep_stops_in_one_line_naming_the_extra(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "lammps", None)  # `import lammps` raises ImportError
    out = tmp_path / "out"
    assert cli.main(["sweep", str(write(tmp_path)), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'pip install -e ".[particles]"' in err[0], err
    assert not out.exists()
