"""Concurrency, interrupts and damaged output: no run is lost or damaged, and a second writer,
a kill or a Ctrl-C ends cleanly."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from .harness import SLOW, SMALL, Outcome, cli, digest, judged, refused, scene, start_run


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
