"""Faults whose danger is a silently wrong result: each must give the right result or a
clear refusal."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .harness import SMALL, Outcome, cli, judged, refused, scene


def dt_longer_than_span(tmp: Path) -> Outcome:
    """[time] dt = 1e10: the first step is cut to the span and the state evolves as it must.

    The plane wave A = a e^{ikζ} of the scene stays small (β|A|² ≪ σ − dk²), so it grows as
    the linear solution a e^{(σ − dk²)τ}: the run must reach that within 1 %.
    """
    path = scene(tmp, SMALL.replace("[time]\n", "[time]\ndt = 1e10\n"))
    proc = cli("run", str(path), "--out", str(tmp / "o"), "--no-progress", "--no-plots", cwd=tmp)
    import pde

    storage = pde.FileStorage(tmp / "o" / "run.h5", write_mode="readonly")
    last = np.array(storage.data[len(storage) - 1])
    tau = float(storage.times[len(storage) - 1])
    storage.close()
    k = 2 * np.pi / 8.0
    expected = 0.01 * np.exp((1.0 - k**2) * tau)
    measured = float(np.abs(last).max())
    ok = proc.returncode == 0 and "status: complete" in proc.stdout
    ok = ok and abs(measured / expected - 1) < 0.01
    return judged(
        ok,
        f"exit {proc.returncode}, max|A| at τ = {tau:g}: {measured:.4g} (linear: {expected:.4g})",
    )


def library_time_arguments(tmp: Path) -> Outcome:
    """tdgl.solve with a bad t_range or dt: ValueError naming it, never a silent success."""
    import pde

    import tdgl

    eq = tdgl.LayeringTDGL(sigma=1.0, d=1.0, beta=-1.0)
    state = pde.ScalarField(pde.CartesianGrid([[0, 10]], [16], periodic=True), 0.1 + 0j)
    bad = [
        {"t_range": -1},
        {"t_range": (5, 0)},
        {"t_range": (0, 0)},
        {"t_range": np.nan},
        {"t_range": 5, "dt": np.nan},
        {"t_range": 5, "dt": -0.1},
        {"t_range": 5, "dt": 0},
    ]
    failures = []
    for kwargs in bad:
        try:
            tdgl.solve(eq, state, **kwargs)
            failures.append(f"{kwargs}: accepted")
        except ValueError as err:
            key = "dt" if "dt" in kwargs else "t_range"
            if key not in str(err):
                failures.append(f"{kwargs}: {err}")
    final = tdgl.solve(eq, state, t_range=5, dt=1e8, adaptive=True)
    if not float(np.abs(final.data).max()) > 0.5:
        failures.append("dt = 1e8 did not evolve the state")
    return judged(not failures, "; ".join(failures) or f"{len(bad)} refused, dt = 1e8 evolves")


def nonfinite_initial_state(tmp: Path) -> Outcome:
    """A NaN in an initial .npy, and initial.amplitude = 1e308: refused naming the key."""
    data = np.full(64, 0.1 + 0j)
    data[3] = np.nan
    np.save(tmp / "nan.npy", data)
    path = scene(tmp, SMALL.replace('kind = "plane_wave"', 'kind = "file"\npath = "nan.npy"'))
    ok1, d1 = refused(cli("run", str(path), "--out", str(tmp / "o1"), cwd=tmp), "initial.path")
    path2 = scene(tmp, SMALL.replace("amplitude = 0.01", "amplitude = 1e308"), "huge.toml")
    ok2, d2 = refused(
        cli("run", str(path2), "--out", str(tmp / "o2"), cwd=tmp), "initial.amplitude"
    )
    return judged(ok1 and ok2, f"{d1} | {d2}")


def huge_coefficients(tmp: Path) -> Outcome:
    """d = 1e308 (linear rate overflows) and model.eps = 1e308 of a granular model."""
    ok1, d1 = refused(
        cli(
            "run",
            str(scene(tmp, SMALL.replace("\nd = 1.0", "\nd = 1e308"))),
            "--out",
            str(tmp / "o1"),
            cwd=tmp,
        ),
        "d = 1e+308",
    )
    proc = cli("coefficients", "--eps", "1e308", cwd=tmp)
    ok2, d2 = refused(proc, "eps", "[1e-06, 1]")
    return judged(ok1 and ok2, f"{d1} | {d2}")


def sweep_failed_points(tmp: Path) -> Outcome:
    """A sweep whose point fails (initial.mode = 40 on 64 points: valid for the schema, not
    for the grid) exits 2 with the count; without --out its table goes to ./NAME-out in the
    working directory, not beside the sweep file."""
    files, work = tmp / "files", tmp / "work"
    files.mkdir()
    work.mkdir()
    scene(files)
    (files / "modes.toml").write_text('scene = "scene.toml"\n[axes]\n"initial.mode" = [1, 40]\n')
    proc = cli("sweep", str(files / "modes.toml"), "--workers", "1", "--no-progress", cwd=work)
    ok, detail = refused(proc, "1 of 2 points failed")
    table = work / "modes-out" / "sweep.csv"
    beside = sorted(p.name for p in files.iterdir())
    ok &= table.is_file() and beside == ["modes.toml", "scene.toml"]
    return judged(
        ok, f"{detail}; table in ./modes-out: {table.is_file()}; beside the file: {beside}"
    )


def max_memory_values(tmp: Path) -> Outcome:
    """run --max-memory nan / -1: refused naming the flag (NaN switched the guard off)."""
    details, ok = [], True
    for value, needle in (("nan", "must be finite"), ("-1", "must be > 0")):
        proc = cli("run", str(scene(tmp)), "--max-memory", value, "--out", str(tmp / "o"), cwd=tmp)
        case_ok, detail = refused(proc, "--max-memory", needle)
        case_ok &= not (tmp / "o").exists()
        ok &= case_ok
        details.append(f"{value}: {'ok' if case_ok else 'FAIL'} {detail}")
    return judged(ok, "; ".join(details))
