"""Fault injection: every bad input and fault ends in a clear error, and no run is lost.

Run: ``python -m benchmarks.faults [--out DIR]`` writes the table of cases and outcomes
(``docs/faults_generated.md`` by default); ``tests/test_faults.py`` runs the same cases as
tests. Each case drives the real command line in a subprocess (``python -m granular_tdgl.cli``)
where the command line is the entry point, or the library where the library is, and judges:
the exit code, no "Traceback" on stderr, that the message names the key, parameter or file,
and that nothing on disk was changed or lost (checksums before and after).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

SMALL = """
name = "small"
[model]
kind = "coefficients"
sigma = 1.0
d = 1.0
beta = -1.0
eps = 1.0
[equation]
kind = "layering"
order = "cubic"
[domain]
unit = "zeta"
length = [8.0]
points = [64]
[initial]
kind = "plane_wave"
amplitude = 0.01
mode = 1
[time]
end = 4.0
interval = 1.0
[stop]
validity = 0.0
"""
"""A generic 1D scene that runs in a fraction of a second (4 frames)."""

SLOW = SMALL.replace("end = 4.0\ninterval = 1.0", "end = 200.0\ninterval = 0.25").replace(
    'name = "small"', 'name = "slow"'
)
"""The same model with 800 frames: a run that lasts several seconds."""

STABLE = """
name = "stable"
[model]
nu0 = 0.3
[equation]
kind = "layering"
[domain]
length = [4.0]
points = [64]
[time]
end = 100.0
interval = 50.0
"""
"""A granular 1D scene where the layering mode is stable (no q_c)."""


@dataclass(frozen=True)
class Outcome:
    """How a case ended."""

    passed: bool
    detail: str


@dataclass(frozen=True)
class Case:
    """One fault: its class, a name, and the function that provokes and judges it."""

    kind: str
    name: str
    run: Callable[[Path], Outcome]


def cli(*args: str, cwd: Path, timeout: float = 180.0) -> subprocess.CompletedProcess:
    """The real command line in a subprocess (no progress bar, CI-like environment)."""
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    env.pop("GRANULAR_TDGL_DEBUG", None)
    return subprocess.run(
        [sys.executable, "-m", "granular_tdgl.cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
        check=False,
    )


def digest(directory: Path) -> dict[str, str]:
    """sha256 of every file below ``directory`` (the lock file excluded)."""
    return {
        str(p.relative_to(directory)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(directory.rglob("*"))
        if p.is_file() and p.name != ".granular-tdgl.lock"
    }


def scene(tmp: Path, text: str = SMALL, name: str = "scene.toml") -> Path:
    """Write a scene file into ``tmp``."""
    path = tmp / name
    path.write_text(textwrap.dedent(text))
    return path


def start_run(path: Path, out: Path, tmp: Path) -> subprocess.Popen:
    """Start ``granular-tdgl run`` in the background; return once its run file exists."""
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    args = [sys.executable, "-m", "granular_tdgl.cli", "run", str(path), "--out", str(out),
            "--no-progress", "--no-plots"]  # fmt: skip
    proc = subprocess.Popen(
        args, cwd=tmp, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 60
    while not (out / "run.h5").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    return proc


def refused(proc: subprocess.CompletedProcess, *needles: str, code: int = 2) -> tuple[bool, str]:
    """Exit ``code``, no traceback, and every needle in stderr."""
    err = proc.stderr
    ok = proc.returncode == code and "Traceback" not in err and all(n in err for n in needles)
    last = err.strip().splitlines()[-1] if err.strip() else "(no message)"
    return ok, f"exit {proc.returncode}: {last[:160]}"


def judged(ok: bool, detail: str) -> Outcome:
    return Outcome(ok, detail)


# --- silently wrong, now right ---------------------------------------------------------------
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


# --- concurrency and lost output ---------------------------------------------------------------
def overwrite_while_running(tmp: Path) -> Outcome:
    """--overwrite during a run: refused at once naming the process; the first run completes
    and its file equals that of an undisturbed run."""
    path = scene(tmp, SLOW)
    out = tmp / "o"
    first = start_run(path, out, tmp)
    try:
        time.sleep(0.5)
        second = cli("run", str(path), "--out", str(out), "--overwrite", "--no-progress", cwd=tmp)
        ok2, d2 = refused(second, "in use by another granular-tdgl process", "pid")
        running = first.poll() is None
        first.wait(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
    reference = cli(
        "run", str(path), "--out", str(tmp / "ref"), "--no-progress", "--no-plots", cwd=tmp
    )
    import pde

    def frames(p: Path) -> np.ndarray:
        s = pde.FileStorage(p, write_mode="readonly")
        data = np.array(s.data[: len(s)])
        s.close()
        return data

    same = np.array_equal(frames(out / "run.h5"), frames(tmp / "ref" / "run.h5"))
    ok = ok2 and running and first.returncode == 0 and reference.returncode == 0 and same
    return judged(
        ok, f"second: {d2}; first still running then: {running}; frames identical: {same}"
    )


def kill9_then_resume(tmp: Path) -> Outcome:
    """kill -9 mid-run, then --resume: the final state equals the uninterrupted run's, bitwise."""
    path = scene(tmp, SLOW)
    out = tmp / "o"
    proc = start_run(path, out, tmp)
    time.sleep(1.0)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    resumed = cli(
        "run", str(path), "--out", str(out), "--resume", "--no-progress", "--no-plots", cwd=tmp
    )
    reference = cli(
        "run", str(path), "--out", str(tmp / "ref"), "--no-progress", "--no-plots", cwd=tmp
    )
    import pde

    def last(p: Path) -> np.ndarray:
        s = pde.FileStorage(p, write_mode="readonly")
        data = np.array(s.data[len(s) - 1])
        s.close()
        return data

    same = resumed.returncode == reference.returncode == 0 and np.array_equal(
        last(out / "run.h5"), last(tmp / "ref" / "run.h5")
    )
    return judged(same, f"resume exit {resumed.returncode}; bit-identical final state: {same}")


def damaged_run_file(tmp: Path) -> Outcome:
    """--resume on truncated, garbage, empty and foreign run.h5: refused, file unchanged."""
    path = scene(tmp)
    good = tmp / "good"
    cli("run", str(path), "--out", str(good), "--no-progress", "--no-plots", cwd=tmp)
    import h5py

    blob = (good / "run.h5").read_bytes()
    variants = {
        "truncated": blob[: len(blob) // 2],
        "garbage": os.urandom(4096),
        "empty": b"",
    }
    details, ok = [], True
    for name, content in [*variants.items(), ("foreign", None)]:
        out = tmp / name
        out.mkdir()
        if content is None:
            with h5py.File(out / "run.h5", "w") as f:
                f["x"] = np.arange(3)
        else:
            (out / "run.h5").write_bytes(content)
        before = digest(out)
        proc = cli("run", str(path), "--out", str(out), "--resume", "--no-progress", cwd=tmp)
        case_ok, detail = refused(proc, "run.h5", "--overwrite")
        case_ok = case_ok and digest(out) == before
        ok &= case_ok
        details.append(f"{name}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok, "; ".join(details))


def overwrite_replaces_whole_run(tmp: Path) -> Outcome:
    """--overwrite with another scene: no stale PNG of the previous run stays behind."""
    out = tmp / "o"
    carrier = SMALL.replace("eps = 1.0", "eps = 0.01\nq_c = 1.0\nnu_q = 0.05\nnu0 = 0.4")
    first = cli(
        "run", str(scene(tmp, carrier, "a.toml")), "--out", str(out), "--no-progress", cwd=tmp
    )
    had = (out / "area_fraction.png").exists()
    second = cli("run", str(scene(tmp, SMALL, "b.toml")), "--out", str(out), "--overwrite",
                 "--no-progress", cwd=tmp)  # fmt: skip
    stale = (out / "area_fraction.png").exists()
    ok = first.returncode == 0 and second.returncode == 0 and had and not stale
    return judged(ok, f"area_fraction.png after the first run: {had}, after --overwrite: {stale}")


def second_writer_refused(tmp: Path) -> Outcome:
    """A second start on a directory being written: refused at once, naming the holder."""
    path = scene(tmp, SLOW)
    out = tmp / "o"
    first = start_run(path, out, tmp)
    try:
        resume = cli("run", str(path), "--out", str(out), "--resume", "--no-progress", cwd=tmp)
        ok, detail = refused(resume, "in use by another granular-tdgl process")
    finally:
        first.kill()
        first.wait(timeout=30)
    return judged(ok, detail)


# --- unclear messages and tracebacks -----------------------------------------------------------
def output_directory_faults(tmp: Path) -> Outcome:
    """--out is a file, or lies under a file: one line naming the directory, in the words of
    one owner (granular_tdgl.lock.prepare_directory) for every command that writes into --out."""
    (tmp / "afile").write_text("x")
    path = scene(tmp)
    sweep_file = tmp / "one.toml"
    sweep_file.write_text('scene = "scene.toml"\n[axes]\n"model.sigma" = [1.0]\n')
    commands = {
        "run": ("run", str(path)),
        "sweep": ("sweep", str(sweep_file)),
        "hydro-check": ("hydro-check",),
        "bifurcation": ("bifurcation", "--nu0", "0.35:0.6:5"),
    }
    details, ok = [], True
    for name, args in commands.items():
        for out, needle in ((tmp / "afile", "is a file"), (tmp / "afile" / "sub", "under a file")):
            target = f"{out}/" if name == "bifurcation" else str(out)
            case_ok, detail = refused(cli(*args, "--out", target, cwd=tmp), needle, str(out))
            ok &= case_ok
            details.append(f"{name} {out.name}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok and (tmp / "afile").read_text() == "x", "; ".join(details))


def sweep_axis_values(tmp: Path) -> Outcome:
    """A sweep axis value the scene schema refuses (a string, a boolean for a number) is
    refused before any point runs, naming the axis and the value; no DIR is made."""
    scene(tmp)
    details, ok = [], True
    for values in ('["0.5"]', "[true]"):
        path = tmp / "bad.toml"
        path.write_text(f'scene = "scene.toml"\n[axes]\n"model.sigma" = {values}\n')
        proc = cli("sweep", str(path), "--out", str(tmp / "o"), cwd=tmp)
        case_ok, detail = refused(proc, "axis 'model.sigma', value 0", "must be a number")
        case_ok &= not (tmp / "o").exists()
        ok &= case_ok
        details.append(f"{values}: {'ok' if case_ok else 'FAIL'} {detail}")
    return judged(ok, "; ".join(details))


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


def bifurcation_out_and_numbers(tmp: Path) -> Outcome:
    """bifurcation --out DIR/ makes DIR; --beta abc says that the flag wants a number."""
    made = cli("bifurcation", "--nu0", "0.35:0.6:5", "--out", f"{tmp / 'new'}/", cwd=tmp)
    ok1 = made.returncode == 0 and (tmp / "new" / "diagram.png").is_file()
    beta = cli("bifurcation", "--sigma=-1:1:5", "--beta", "abc", "--out", "x", cwd=tmp)
    ok2, detail = refused(beta, "--beta 'abc': not a number: give a number, e.g. --beta 0.5")
    return judged(ok1 and ok2, f"--out DIR/ made: {ok1}; {detail}")


def hydro_check_tau_end(tmp: Path) -> Outcome:
    """hydro-check --tau-end 1e30: the outputs are too sparse for the fit; the message names
    --tau-end and an option that helps (not "output more often", which no option does)."""
    proc = cli("hydro-check", "--tau-end", "1e30", "--points", "16", "--out", str(tmp / "o"),
               cwd=tmp)  # fmt: skip
    ok, detail = refused(proc, "--tau-end 1e+30", "choose a shorter --tau-end")
    return judged(ok and "more often" not in proc.stderr, detail)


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


def stable_point_advice(tmp: Path) -> Outcome:
    """Where the layering mode is stable the advice is in the caller's terms: --q Q on the
    command line, model.q in a scene (which takes it), never Python's q=...."""
    coefficients = cli("coefficients", "--nu0", "0.3", cwd=tmp)
    ok1 = coefficients.returncode == 0 and "Pass --q Q" in coefficients.stdout
    ok1 &= "q=..." not in coefficients.stdout

    ran = cli("run", str(scene(tmp, STABLE, "stable.toml")), "--out", str(tmp / "o"), cwd=tmp)
    ok2, detail = refused(ran, "set model.q")
    ok2 &= "q=..." not in ran.stderr
    given = scene(tmp, STABLE.replace("nu0 = 0.3", "nu0 = 0.3\nq = 0.0585"), "given.toml")
    ran = cli("run", str(given), "--out", str(tmp / "q"), "--no-plots", "--no-progress", cwd=tmp)
    ok3 = ran.returncode == 0 and "at q = model.q = 0.0585" in ran.stdout
    return judged(ok1 and ok2 and ok3, f"coefficients: {ok1}; run: {detail}; model.q: {ok3}")


def sizes(tmp: Path) -> Outcome:
    """Grids, frame counts and refinements far too large: refused before any work, and the
    output directory the refused run would have made is not left behind."""
    details, ok = [], True
    for label, edits, needle in [
        ("100000x100000 grid", {"points": "[100000, 100000]", "length": "[1e5, 1e5]"}, "memory"),
        ("time.interval = 1e-300", {"interval": "1e-300"}, "frames"),
        ("time.end = 1e308", {"end": "1e308"}, "frames"),
        ("points_per_wavelength = 1e9", {"ppw": "1000000000"}, "memory"),
    ]:
        text = SMALL
        if "points" in edits:
            text = text.replace('kind = "layering"', 'kind = "hybrid"').replace(
                "length = [8.0]\npoints = [64]",
                f"length = {edits['length']}\npoints = {edits['points']}",
            )
        if "interval" in edits:
            text = text.replace("interval = 1.0", f"interval = {edits['interval']}")
        if "end" in edits:
            text = text.replace("end = 4.0", f"end = {edits['end']}")
        if "ppw" in edits:
            text = text.replace("eps = 1.0", "eps = 0.01\nq_c = 1.0\nnu_q = 0.05\nnu0 = 0.4")
            text += f"[output]\npoints_per_wavelength = {edits['ppw']}\n"
        path = scene(tmp, text, f"{len(details)}.toml")
        begun = time.monotonic()
        out = tmp / f"o{len(details)}"
        proc = cli("run", str(path), "--out", str(out), cwd=tmp)
        seconds = time.monotonic() - begun
        case_ok, detail = refused(proc, needle)
        case_ok = case_ok and not out.exists()  # refused before any work: nothing left behind
        ok &= case_ok
        details.append(
            f"{label}: {'ok' if case_ok else 'FAIL'} ({seconds:.1f} s incl. start-up) {detail}"
        )
    return judged(ok, "; ".join(details))


def hydro_and_sweep_sizes(tmp: Path) -> Outcome:
    """hydro-check grids and sweep axes far too large: refused from the counts in seconds,
    naming the option or key, the estimate and the limit, with no output folder left."""
    from foundation.memory import memory_limit
    from hydro.integrate import run_memory

    sweep = 'name = "big"\n{}[scene]\nname = "x"\n[axes]\n"model.nu0" = {{ start = 0.34, ' \
        "stop = 0.6, count = 1000000000 }}\n"  # fmt: skip
    (tmp / "big.toml").write_text(sweep.format(""))
    (tmp / "bigger.toml").write_text(sweep.format("max_points = 1000000000000\n"))
    cases = [
        ("hydro-check --points 1e9", ["hydro-check", "--points", "1000000000"],
         ["--points = 1000000000", "MiB", "limit"]),
        ("sweep count = 1e9", ["sweep", "big.toml"], ["1000000000 points", "max_points"]),
        ("sweep count = 1e9, max_points = 1e12", ["sweep", "bigger.toml"],
         ["sweep points = 1000000000", "MiB", "limit"]),
    ]  # fmt: skip
    if run_memory(20000, 401) > memory_limit():  # the case, where it cannot fit
        cases.insert(1, ("hydro-check --points 20000", ["hydro-check", "--points", "20000"],
                         ["--points = 20000", "MiB", "limit"]))  # fmt: skip
    details, ok = [], True
    for i, (label, args, needles) in enumerate(cases):
        out = tmp / f"o{i}"
        begun = time.monotonic()
        case_ok, detail = refused(cli(*args, "--out", str(out), cwd=tmp), *needles)
        seconds = time.monotonic() - begun
        case_ok = case_ok and seconds < 30 and not out.exists()
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL'} ({seconds:.1f} s) {detail}")
    return judged(ok, "; ".join(details))


def coefficient_domain(tmp: Path) -> Outcome:
    """Parameters and wave numbers where the theory's numbers are not finite or not resolved
    (tiny ν0, ε, q; εq ≥ π): one line naming the option and the range, never a table of
    inf/nan; hydro-check and coefficients share the wave-number rule."""
    details, ok = [], True
    for args, needles in [
        (["coefficients", "--nu0", "1e-300"], ["nu0 = 1e-300", "[1e-12, 0.7)"]),
        (["coefficients", "--eps", "1e-13"], ["eps = 1e-13", "[1e-06, 1]"]),
        (["coefficients", "--q", "1e9"], ["--q = 1000000000.0", "π/ε = 314.159", "diameters"]),
        (["coefficients", "--q", "1e-300"], ["--q = 1e-300", "[1e-06, π/ε"]),
        (["hydro-check", "--q", "1e9", "--out", str(tmp / "h")], ["--q = 1000000000.0", "π/ε"]),
    ]:
        proc = cli(*args, cwd=tmp)
        case_ok, detail = refused(proc, *needles)
        case_ok = case_ok and "nan" not in proc.stdout and "inf" not in proc.stdout
        ok &= case_ok
        details.append(f"{' '.join(args[:3])}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok and not (tmp / "h").exists(), "; ".join(details))


def closure_options(tmp: Path) -> Outcome:
    """Unknown --g / --transport / model.g, a ν0 beyond the chosen g's range, a κ* form that
    belongs to another transport: one line naming the option, the value and the choices or
    the range of that g; nothing written."""
    details, ok = [], True
    luding = 'name = "l"\n[model]\nkind = "granular"\ng = "luding"\nnu0 = 0.95\n'
    for label, args, needles in [
        ("--g carnahan", ["coefficients", "--g", "carnahan"], ["--g 'carnahan'", "luding"]),
        ("--transport lun", ["coefficients", "--transport", "lun"], ["garzo-dufty"]),
        (
            "--kappa appendix --transport garzo-dufty",
            ["coefficients", "--kappa", "appendix", "--transport", "garzo-dufty"],
            ["--kappa appendix", "--transport paper"],
        ),
        ("--nu0 0.8", ["coefficients", "--nu0", "0.8"], ["nu0 = 0.8", "g = henderson"]),
        (
            "bifurcation --g torquato --nu0 0.3:0.9:5",
            ["bifurcation", "--g", "torquato", "--nu0", "0.3:0.9:5", "--out", str(tmp / "b")],
            ["--nu0", "0.82) for g = torquato"],
        ),
        (
            "hydro-check --g luding --nu0 0.95",
            ["hydro-check", "--g", "luding", "--nu0", "0.95", "--out", str(tmp / "h")],
            ["nu0 = 0.95", "g = luding"],
        ),
        (
            "scene model.g = luding, nu0 = 0.95",
            ["run", str(scene(tmp, luding, "l.toml")), "--out", str(tmp / "o")],
            ["model.nu0", "model.g = 'luding'"],
        ),
    ]:
        case_ok, detail = refused(cli(*args, cwd=tmp), *needles)
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL ' + detail}")
    written = any((tmp / d).exists() for d in ("b", "h", "o"))
    return judged(ok and not written, "; ".join(details))


def scene_values(tmp: Path) -> Outcome:
    """Bad values in a scene: the message names the key."""
    details, ok = [], True
    granular = 'name = "g"\n[model]\nkind = "granular"\nnu0 = 0.4\ne = 0.99\neps = 1e308\n'
    for label, text, needle in [
        ("model.eps = 1e308 (granular)", granular, "model.eps"),
        ("model.q_c = 0", SMALL.replace("eps = 1.0", "eps = 1.0\nq_c = 0.0"), "model.q_c"),
        (
            "initial.seed = -1",
            SMALL.replace('kind = "plane_wave"', 'kind = "noise"\nseed = -1'),
            "initial.seed",
        ),
        ("time.start = -1", SMALL.replace("end = 4.0", "start = -1.0\nend = 4.0"), "time.start"),
    ]:
        path = scene(tmp, text, f"s{len(details)}.toml")
        case_ok, detail = refused(cli("run", str(path), "--out", str(tmp / "o"), cwd=tmp), needle)
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok, "; ".join(details))


def scene_files(tmp: Path) -> Outcome:
    """A scene path that is a directory, a binary scene, an initial .npy of strings or cut."""
    (tmp / "dir.toml").mkdir()
    (tmp / "binary.toml").write_bytes(b"\xff\xfe\x00\x81 not text")
    np.save(tmp / "strings.npy", np.array(["a"] * 64))
    np.save(tmp / "whole.npy", np.zeros(64, dtype=complex))
    (tmp / "cut.npy").write_bytes((tmp / "whole.npy").read_bytes()[:100])
    details, ok = [], True
    checks = [
        ("directory", tmp / "dir.toml", "is a directory"),
        ("binary", tmp / "binary.toml", "not UTF-8"),
    ]
    for name in ("strings", "cut"):
        text = SMALL.replace('kind = "plane_wave"', f'kind = "file"\npath = "{name}.npy"')
        checks.append((f"initial {name}.npy", scene(tmp, text, f"{name}.toml"), f"{name}.npy"))
    for label, path, needle in checks:
        case_ok, detail = refused(cli("run", str(path), "--out", str(tmp / "o"), cwd=tmp), needle)
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok, "; ".join(details))


def coefficients_at_stable_point(tmp: Path) -> Outcome:
    """coefficients --q Q where the layering mode is stable: the table, exit 0."""
    proc = cli(
        "coefficients", "--e", "0.9", "--nu0", "0.2", "--eps", "0.05", "--q", "0.1", cwd=tmp
    )
    ok = proc.returncode == 0 and "beta_bar" in proc.stdout and "Traceback" not in proc.stderr
    return judged(ok, f"exit {proc.returncode}")


def ctrl_c_at_start(tmp: Path) -> Outcome:
    """SIGINT 0.3 s and 0.8 s after the installed ``granular-tdgl`` starts (imports, scene
    checks, the first steps): exit 130, one line, no traceback."""
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    program = Path(sys.executable).with_name("granular-tdgl")
    details, ok = [], True
    for delay in (0.3, 0.8):
        args = [str(program), "run", str(scene(tmp, SLOW)), "--out", str(tmp / f"o{delay}"),
                "--no-progress"]  # fmt: skip
        proc = subprocess.Popen(
            args, cwd=tmp, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        case_ok = proc.returncode == 130 and "Traceback" not in err and "interrupted" in err
        ok &= case_ok
        details.append(f"{delay} s: exit {proc.returncode}: {err.strip()[-100:] or '(silent)'}")
    return judged(ok, "; ".join(details))


def resume_rules(tmp: Path) -> Outcome:
    """--resume: a finished run says so (exit 0); a copy of the scene elsewhere is the same
    scene; a changed key is refused, naming it."""
    path = scene(tmp)
    out = tmp / "o"
    cli("run", str(path), "--out", str(out), "--no-progress", "--no-plots", cwd=tmp)
    finished = cli("run", str(path), "--out", str(out), "--resume", "--no-progress", cwd=tmp)
    ok1 = finished.returncode == 0 and "already finished" in finished.stdout
    (tmp / "copy").mkdir()
    copy = shutil.copy(path, tmp / "copy" / "renamed.toml")
    ok2 = (
        cli("run", str(copy), "--out", str(out), "--resume", "--no-progress", cwd=tmp).returncode
        == 0
    )
    changed = scene(tmp, SMALL.replace("beta = -1.0", "beta = -2.0"), "changed.toml")
    ok3, d3 = refused(
        cli("run", str(changed), "--out", str(out), "--resume", cwd=tmp), "model.beta"
    )
    return judged(ok1 and ok2 and ok3, f"finished: {ok1}; copy accepted: {ok2}; changed: {d3}")


def library_types(tmp: Path) -> Outcome:
    """Strings, booleans and None are not numbers in the library API."""
    from coefficients import GranularShear, TDGLCoefficients

    failures = []
    for kwargs in ({"e": "0.99"}, {"e": True}, {"e": None}):
        try:
            GranularShear(**{"e": 0.99, "nu0": 0.4, "eps": 0.01, **kwargs})
            failures.append(f"{kwargs} accepted")
        except (TypeError, ValueError) as err:
            if "e = " not in str(err) or "nan" in str(err):
                failures.append(f"{kwargs}: {err}")
    try:
        TDGLCoefficients(sigma_c=1.0, d="x", beta=1.0)
        failures.append("d='x' accepted")
    except (TypeError, ValueError) as err:
        if "TDGLCoefficients.d" not in str(err):
            failures.append(f"d='x': {err}")
    return judged(not failures, "; ".join(failures) or "4 refused, each naming the parameter")


CASES = [
    Case("silently wrong", "dt larger than the span", dt_longer_than_span),
    Case("silently wrong", "bad t_range / dt in tdgl.solve", library_time_arguments),
    Case("silently wrong", "NaN / huge initial state", nonfinite_initial_state),
    Case("silently wrong", "d = 1e308, eps = 1e308", huge_coefficients),
    Case("concurrency", "--overwrite while a run is going", overwrite_while_running),
    Case("concurrency", "second writer on a running directory", second_writer_refused),
    Case("lost or damaged output", "kill -9 then --resume", kill9_then_resume),
    Case("lost or damaged output", "truncated/garbage/empty/foreign run.h5", damaged_run_file),
    Case(
        "lost or damaged output",
        "--overwrite replaces the run as a whole",
        overwrite_replaces_whole_run,
    ),
    Case(
        "unclear message",
        "output directory is a file / under a file (run, sweep, hydro-check, bifurcation)",
        output_directory_faults,
    ),
    Case("unclear message", "sizes far too large (memory guard)", sizes),
    Case("unclear message", "hydro-check and sweep sizes far too large", hydro_and_sweep_sizes),
    Case("unclear message", "coefficients outside the domain", coefficient_domain),
    Case("unclear message", "bad scene values", scene_values),
    Case("unclear message", "closure options and their ranges", closure_options),
    Case("unclear message", "scene and initial files", scene_files),
    Case("unclear message", "coefficients --q at a stable point", coefficients_at_stable_point),
    Case("interrupt", "Ctrl-C in the first second", ctrl_c_at_start),
    Case("unclear message", "--resume rules", resume_rules),
    Case("unclear message", "library types", library_types),
    Case("unclear message", "sweep axis values of the wrong type", sweep_axis_values),
    Case("silently wrong", "sweep with a failed point; default --out", sweep_failed_points),
    Case("unclear message", "bifurcation --out DIR/, --beta abc", bifurcation_out_and_numbers),
    Case("unclear message", "hydro-check --tau-end 1e30", hydro_check_tau_end),
    Case("unclear message", "advice at a stable point (--q, model.q)", stable_point_advice),
    Case("silently wrong", "run --max-memory nan / -1", max_memory_values),
]


def run_case(case: Case, tmp: Path) -> Outcome:
    """A case's outcome; an exception inside the case itself is a failure, with its text."""
    try:
        return case.run(tmp)
    except Exception as err:  # the judge must report, not crash
        return Outcome(False, f"the case raised {type(err).__name__}: {err}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs"), help="where the table goes")
    args = parser.parse_args()
    rows, begun = [], time.perf_counter()
    for case in CASES:
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            outcome = run_case(case, Path(tmp))
            seconds = time.perf_counter() - start
        rows.append((case, outcome, seconds))
        print(
            f"{'ok  ' if outcome.passed else 'FAIL'} [{case.kind}] {case.name}: {outcome.detail}"
        )
    passed = sum(o.passed for _, o, _ in rows)
    lines = [
        f"<!-- generated by benchmarks/faults.py in {time.perf_counter() - begun:.0f} s -->",
        f"{passed}/{len(rows)} cases pass.",
        "",
        "| class | case | verdict | outcome | s |",
        "|---|---|---|---|---|",
    ]
    for case, outcome, seconds in rows:
        verdict = "pass" if outcome.passed else "**FAIL**"
        detail = outcome.detail.replace("|", "/")
        lines.append(f"| {case.kind} | {case.name} | {verdict} | {detail} | {seconds:.1f} |")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "faults_generated.md").write_text("\n".join(lines) + "\n")
    print(f"{passed}/{len(rows)} passed; wrote {out / 'faults_generated.md'}")
    sys.exit(0 if passed == len(rows) else 1)


if __name__ == "__main__":
    main()
