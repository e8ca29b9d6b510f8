"""What every fault case shares: the scenes it starts from, the command line in a subprocess,
checksums of a directory, and the judge of a refusal (exit code, no traceback, the message)."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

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
    slow: bool = False
    """Over about 5 s (several command-line processes or whole runs): a test of the slow tier."""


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


def run_case(case: Case, tmp: Path) -> Outcome:
    """A case's outcome; an exception inside the case itself is a failure, with its text."""
    try:
        return case.run(tmp)
    except Exception as err:  # the judge must report, not crash
        return Outcome(False, f"the case raised {type(err).__name__}: {err}")
