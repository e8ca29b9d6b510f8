"""The optional Dedalus competitor of benchmarks/work_precision/: skipped with one line where
Dedalus cannot be imported (as in CI), and, where it is installed, the same PDE as the scene's."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import tdgl
from benchmarks.work_precision import dedalus, page, reference, scenes, summary


def const(v: float):
    return lambda t: np.full(np.shape(t), v)


def small_scene(dim: int, n: int, t_end: float) -> scenes.Scene:
    """Scene (a) or (c) of the benchmark on a small grid over a short span."""
    if dim == 1:
        eq = tdgl.LayeringTDGL(1.0, 1.0, 1.0, gamma=-1.0, eps=1.0)
        length, modes = (20.0,), 3
    else:
        eq = tdgl.HybridTDGL(
            1.0 + 0.3j, 1.0, 1.0, gamma=-1.0, eps=1.0, d1=const(0.8), d2=const(0.3)
        )
        length, modes = (20.0, 20.0), 2
    return scenes.Scene(
        "a" if dim == 1 else "c",
        "test",
        eq,
        length,
        n,
        (0.0, t_end),
        lambda g: scenes.smooth_noise(g, 0.2, modes, 7),
        (n,),
        2 * n,
    )


@pytest.fixture
def no_dedalus(monkeypatch):
    """Make ``import dedalus`` fail, as where it is not installed."""
    for name in ("dedalus", "dedalus.public"):  # also where another test imported it
        monkeypatch.setitem(sys.modules, name, None)
    dedalus.import_dedalus.cache_clear()
    yield
    dedalus.import_dedalus.cache_clear()


def test_missing_dedalus_is_one_line_and_not_installed_rows(no_dedalus, capsys) -> None:
    scene = small_scene(1, 16, 0.1)
    ref = np.zeros(scene.ref_n, dtype=complex)
    points = dedalus.bench_dedalus(scene, ref, True, print)
    points += dedalus.bench_dedalus(scene, ref, True, print)
    out = capsys.readouterr().out
    assert out.count(dedalus.DEDALUS_MISSING) == 1
    assert len(out.strip().splitlines()) == 1
    assert [p.note for p in points] == ["not installed", "not installed"]
    rows = summary.dedalus_rows({"a": {"points": points}})
    assert {r["how_ded"] for r in rows} == {"not installed"}
    lines: list[str] = []
    page.dedalus_table(lines.append, rows)
    assert any("not installed" in line for line in lines)


def test_dedalus_is_not_run_on_the_granular_scene(no_dedalus, capsys) -> None:
    scene = small_scene(1, 16, 0.1)
    scene.key = "b"
    assert dedalus.bench_dedalus(scene, np.zeros(32, dtype=complex), True, print) == []
    assert capsys.readouterr().out == ""


@pytest.mark.parametrize("dim", [1, 2])
def test_dedalus_solves_the_scene_pde(dim: int) -> None:
    """Dedalus RK443 from the scene's initial data agrees with the benchmark's own reference
    (Lawson RK4 on twice the points, sampled at Dedalus's grid points): same PDE, signs, d1,
    d2, domain and grid points."""
    pytest.importorskip("dedalus.public")
    d3 = dedalus.import_dedalus()
    n = 32 if dim == 1 else 24
    scene = small_scene(dim, n, 1.0)
    ref, bound, _ = reference.reference(
        scene.eq, scene.state(scene.ref_n), scene.t_range, 400, "spectral"
    )
    assert bound < 1e-9
    run = dedalus.DedalusRun(d3, scene, n, "RK443")
    run.prepare(0.01)
    _, data = run.run(0.01, 100, 1)
    error = reference.rel_l2(data, reference.sample_fourier(ref, scene.length, n))
    assert error < 1e-6
    # the state changed: the agreement is not that of two unchanged initial states
    assert reference.rel_l2(scene.state(n).data, data) > 0.5
