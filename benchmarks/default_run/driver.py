"""The driving side: the two workers, the reference state at τ_c and the tolerance sweep."""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from . import WORKER_ENV
from .worker import RESULT, worker_scene

ROOT = Path(__file__).resolve().parents[2]
"""The repository root (the new tree)."""
WORKER = Path(__file__).with_name("worker.py")
"""The worker script, run in either tree."""


OLD_COMMIT = "7dcda73"


REFERENCE_TOL = 1e-12


CHECK_RTOL = 1e-13


OLD_CHECK_TOL = 1e-10


class Worker:
    """A persistent worker process importing ``tdgl`` from one tree."""

    def __init__(self, name: str, tree: Path, scratch: Path):
        self.name = name
        self.tree = tree
        self.scratch = scratch
        env = {**WORKER_ENV, "PYTHONPATH": str(tree), "PYTHONWARNINGS": "ignore"}
        self.process = subprocess.Popen(
            [sys.executable, str(WORKER), str(tree)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            cwd=scratch,
        )
        self.count = 0

    def ask(self, request: dict[str, Any]) -> dict[str, Any]:
        """Send one request and wait for its answer."""
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        for line in self.process.stdout:
            if line.startswith(RESULT):
                return json.loads(line[len(RESULT) :])
        msg = f"worker {self.name} ended without answering {request}"
        raise RuntimeError(msg)

    def run(self, tolerance: float, index: int) -> tuple[dict[str, Any], np.ndarray]:
        """One timed stepping at ``tolerance``; the report and the state at τ_c."""
        self.count += 1
        path = self.scratch / f"{self.name}-{self.count}.npy"
        report = self.ask({"do": "run", "tolerance": tolerance, "index": index, "save": str(path)})
        state = np.load(path)
        path.unlink()
        return report, state

    def close(self) -> None:
        """End the worker (its stdin closes, its loop ends)."""
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait(timeout=60)


def old_tree(given: str | None, scratch: Path) -> Path:
    """The tree of commit 7dcda73: the given one, else a ``git archive`` export into scratch."""
    if given:
        return Path(given).resolve()
    target = scratch / "old-tree"
    target.mkdir()
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", OLD_COMMIT],
        check=True,
        capture_output=True,
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(target)], input=archive, check=True)
    return target


def comparison_index() -> tuple[int, float]:
    """The output index of τ_c and τ_c: the last output time before the default run's stop.

    The stop (the validity bound) is at τ ≈ 7.10e4 at every tolerance measured, so τ_c
    = t_safe + 35·2000 = 70000.8 is an output time that every run reaches.
    """
    from granular_tdgl.problem import build

    problem = build(worker_scene(1e-6))
    index = 35
    return index, problem.output_times()[index]


def reference(index: int, log: Callable[[str], None]) -> dict[str, Any]:
    """The reference state at τ_c and its independent check (DOP853 on a numpy right-hand side)."""
    from granular_tdgl.problem import build
    from tdgl.core.solver import solve

    problem = build(worker_scene(REFERENCE_TOL))
    t_c = problem.output_times()[index]
    options = {k: v for k, v in problem.options.items() if k != "stop_amplitude"}
    begun = time.perf_counter()
    state, info = solve(
        problem.eq, problem.state, (problem.t_start, t_c), ret_info=True, **options
    )
    seconds = time.perf_counter() - begun
    ref = np.asarray(state.data)
    log(
        f"reference: ETDRK4 tolerance {REFERENCE_TOL:g}, one call, "
        f"{info['solver']['steps']} steps, {seconds:.1f} s"
    )
    begun = time.perf_counter()
    check, evaluations = dop853(problem, t_c)
    agreement = relative_error(check, ref)
    log(
        f"check: DOP853 rtol {CHECK_RTOL:g}, {evaluations} evaluations, "
        f"{time.perf_counter() - begun:.1f} s; relative L2 difference {agreement:.2e}"
    )
    return {
        "state": ref,
        "t_c": t_c,
        "t_start": problem.t_start,
        "steps": int(info["solver"]["steps"]),
        "check": agreement,
        "evaluations": evaluations,
        "amplitude": float(np.abs(ref).max()),
    }


def dop853(problem: Any, t_end: float) -> tuple[np.ndarray, int]:
    """The default scene's semi-discrete system by scipy's DOP853, written here independently.

    From t_safe on the ξ-terms are dropped (the drop time equals t_safe), so the system is
    ∂τA = σA + d ∂ζ²A + βA|A|² + εγA|A|⁴ with the spectral ∂ζ² = −k² along axis 1.
    """
    from scipy.integrate import solve_ivp

    eq, state = problem.eq, problem.state
    if problem.options.get("hybrid_cutoff") != problem.t_start:
        msg = "the ξ-terms act after t_safe: the DOP853 check does not cover them"
        raise RuntimeError(msg)
    shape = state.data.shape
    length = state.grid.axes_bounds[1][1] - state.grid.axes_bounds[1][0]
    k = 2.0 * np.pi * np.fft.fftfreq(shape[1], d=length / shape[1])
    linear = complex(eq.sigma) - complex(eq.d) * k**2
    beta, quintic = complex(eq.beta), complex(eq.quintic)
    count = [0]

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        count[0] += 1
        a = y.reshape(shape)
        a2 = a.real**2 + a.imag**2
        out = np.fft.ifft(linear * np.fft.fft(a, axis=1), axis=1) + a * a2 * (beta + quintic * a2)
        return out.reshape(-1)

    y0 = np.asarray(state.data, dtype=complex).reshape(-1)
    solution = solve_ivp(
        rhs,
        (problem.t_start, t_end),
        y0,
        method="DOP853",
        rtol=CHECK_RTOL,
        atol=1e-18,
        t_eval=[t_end],
    )
    return solution.y[:, -1].reshape(shape), count[0]


def relative_error(a: np.ndarray, ref: np.ndarray) -> float:
    """‖a − ref‖₂ / ‖ref‖₂."""
    return float(np.linalg.norm(a - ref) / np.linalg.norm(ref))


def sweep(
    workers: dict[str, Worker],
    tolerances: dict[str, list[float]],
    repeats: int,
    index: int,
    ref: np.ndarray,
    log: Callable[[str], None],
) -> dict[str, list[dict[str, Any]]]:
    """Every (code, tolerance) ``repeats`` times, the codes in turn; medians and the error."""
    runs: dict[tuple[str, float], list[dict[str, Any]]] = {}
    errors: dict[tuple[str, float], float] = {}
    order = sorted({t for ts in tolerances.values() for t in ts}, reverse=True)
    for repeat in range(repeats):
        for tol in order:
            for name, worker in workers.items():
                if tol not in tolerances[name]:
                    continue
                report, state = worker.run(tol, index)
                error = relative_error(state, ref)
                key = (name, tol)
                if key in errors and errors[key] != error:
                    log(f"  {name} {tol:g}: repeat {repeat} differs ({error:.3e})")
                errors[key] = error
                runs.setdefault(key, []).append(report)
                log(
                    f"  [{repeat + 1}/{repeats}] {name:3} tol {tol:7.0e}: "
                    f"{report['steps_to_tc']:5} steps, {report['seconds_to_tc']:6.3f} s to "
                    f"τ_c, {report['seconds_total']:6.3f} s total, error {error:.3e}"
                )
    table: dict[str, list[dict[str, Any]]] = {}
    for (name, tol), reports in runs.items():
        first = reports[0]
        table.setdefault(name, []).append(
            {
                **first,
                "error": errors[(name, tol)],
                **{
                    key: statistics.median(r[key] for r in reports)
                    for key in ("seconds_to_tc", "seconds_total", "cpu_to_tc", "cpu_total")
                },
                "spread_to_tc": (
                    min(r["seconds_to_tc"] for r in reports),
                    max(r["seconds_to_tc"] for r in reports),
                ),
                "repeats": len(reports),
            }
        )
    for rows in table.values():
        rows.sort(key=lambda r: -r["tolerance"])
    return table
