"""The default ``granular-tdgl run``'s stepping at equal final-state error: old against new.

Run: ``python -m benchmarks.default_run [--quick] [--no-docs] [--out DIR] [--old-tree DIR]``.

Issue 12 asks for the default run's stepping ≥ 5× faster than before it *at the same
final-state error*. "Before" is commit 7dcda73 (the first parent of the merge 97a81be): each
output segment was one solver call restarted from ``time.dt`` = 1e-3, with step-doubling
ETDRK4 and a tolerance absolute below |A| = 1. "Now" is this tree: ``dt_next`` carried across
segments, the embedded estimate, the tolerance relative to max|A|.

What is timed
    The run job's stepping exactly as ``granular-tdgl run`` does it, through each code's own
    ``granular_tdgl.run._segment`` (one solver call per output interval, the stop amplitude, the
    bound located again with capped steps), with the frame storage replaced by an in-memory
    stand-in: no HDF5, no plots, no progress bar, no start-up (build of the problem). Two
    times per run: to τ_c, the last output time before the validity stop (the state compared),
    and the whole stepping to the stop (what the run's "stepping" reports, minus I/O).

The scene
    :func:`granular_tdgl.scene.default_scene` with ``solver.tolerance`` swept.
    ``solver.hybrid_tol`` is fixed at its default-tolerance value 1e-7 for every tolerance: by
    default it is 0.1·tolerance, and it moves the start t_safe (0.55 at 1e-3, 0.80 at 1e-6,
    1.08 at 1e-12), so a tolerance sweep would otherwise compare different problems. Both codes
    build the same problem from it (coefficients, grid, initial noise, t_safe and the ξ-term
    drop time are checked equal, and the spectral symbols and nonlinearity are the same code).

Error
    Relative L2 of the state at τ_c against one reference: this tree's ETDRK4 at tolerance
    1e-12 in one call, checked against scipy's DOP853 (rtol 1e-13) on a right-hand side written
    here with numpy FFTs (and against the old code at a tight tolerance).

Timing: each code runs in its own persistent subprocess (the old one with
``PYTHONPATH=<old tree>``, its ``tdgl.__file__`` checked); the two are asked in turn, one at a
time, tolerance by tolerance, after a discarded warm-up run each; median of the repeats.
"""

from __future__ import annotations

import os
import sys

WORKER_ENV = dict(os.environ)
"""The environment of the timed workers: as given, without the driver's BLAS pinning below."""
if "--worker" not in sys.argv:
    for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")  # the driver's DOP853: threaded BLAS is 20x slower here

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import itertools  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OLD_COMMIT = "7dcda73"
HYBRID_TOL = 1e-7
"""solver.hybrid_tol for every run: the default 0.1·tolerance at the default tolerance 1e-6."""
REFERENCE_TOL = 1e-12
CHECK_RTOL = 1e-13
OLD_CHECK_TOL = 1e-10
RESULT = "RESULT "
"""Prefix of a worker's answer line (anything else on its stdout is ignored)."""


# the worker: runs in either tree --------------------------------------------------------------
class NullStorage:
    """The run file's stand-in: remembers when each frame came and copies the one at τ_c."""

    def __init__(self, keep: float):
        self.keep = keep
        self.times: list[float] = []
        self.stamps: list[tuple[float, float]] = []
        self.kept: np.ndarray | None = None

    def append(self, data: np.ndarray, t: float, dt_next: float | None = None) -> None:
        """Record the frame's time, wall-clock and CPU stamps (and its data at τ_c)."""
        self.stamps.append((time.perf_counter(), time.process_time()))
        self.times.append(float(t))
        if t == self.keep:
            self.kept = np.array(data, copy=True)

    def set_attributes(self, **attributes: Any) -> None:
        """Nothing to store."""


def worker_scene(tolerance: float) -> Any:
    """The default scene at ``tolerance`` with ``hybrid_tol`` fixed (module docstring)."""
    from granular_tdgl.scene import default_scene

    scene = default_scene()
    solver = dataclasses.replace(scene.solver, tolerance=tolerance, hybrid_tol=HYBRID_TOL)
    return dataclasses.replace(scene, solver=solver)


def record_solvers() -> list[Any]:
    """Every spectral solver made from now on, to read its step counters after the segment."""
    from tdgl.core import solver as module

    cls = getattr(module, "SpectralSolver", None) or module.ETDRK4Solver  # older trees' name
    made: list[Any] = []
    original = cls.__init__

    def init(self: Any, *args: Any, **kwargs: Any) -> None:
        original(self, *args, **kwargs)
        made.append(self)

    cls.__init__ = init  # type: ignore[method-assign]
    return made


def step_run(tolerance: float, index: int, made: list[Any]) -> tuple[dict[str, Any], np.ndarray]:
    """The run job's segment loop on the default scene, timed; the state at output ``index``.

    Follows ``_run_locked`` of the tree's own ``granular_tdgl.run``: ``_segment`` from each output
    time to the next until the run stops; the old ``_segment`` has no ``dt`` argument (it
    restarted every segment from ``time.dt``), the new one carries the step it returns.
    """
    import inspect

    from granular_tdgl import run as run_module
    from granular_tdgl.problem import build

    problem = build(worker_scene(tolerance))
    times = problem.output_times()
    storage = NullStorage(times[index])
    result = run_module.RunResult(problem, Path("unused"))
    carries = "dt" in inspect.signature(run_module._segment).parameters
    state, t, dt = problem.state.copy(), problem.t_start, problem.scene.time.dt
    made.clear()
    begun, begun_cpu = time.perf_counter(), time.process_time()
    for t_next in times[1:]:
        if carries:
            state, t, dt = run_module._segment(problem, storage, state, t, t_next, dt, result)
        else:
            state, t = run_module._segment(problem, storage, state, t, t_next, result)
        if result.status != "running":
            break
    end, end_cpu = time.perf_counter(), time.process_time()
    if storage.kept is None:
        msg = f"tolerance {tolerance:g}: the run stopped at τ = {t:.6g}, before τ_c"
        raise RuntimeError(msg)
    counts = [(int(s.info.get("steps", 0)), int(s.info.get("steps_rejected", 0))) for s in made]
    upto = index  # segments 1..index end at τ_c: the first `index` main solver calls
    report = {
        "tolerance": tolerance,
        "t_c": times[index],
        "seconds_to_tc": storage.stamps[index - 1][0] - begun,
        "seconds_total": end - begun,
        "cpu_to_tc": storage.stamps[index - 1][1] - begun_cpu,
        "cpu_total": end_cpu - begun_cpu,
        "steps_to_tc": sum(a for a, _ in counts[:upto]),
        "trials_to_tc": sum(a + r for a, r in counts[:upto]),
        "steps_total": sum(a for a, _ in counts),
        "steps_stop_segment": sum(a for a, _ in counts[upto : upto + 1]),
        "steps_locate": sum(a for a, _ in counts[upto + 1 :]),
        "trials_total": sum(a + r for a, r in counts),
        "run_steps": result.steps,
        "status": result.status,
        "stop": result.stop,
        "t_end": t,
    }
    return report, storage.kept


def describe_problem() -> dict[str, Any]:
    """What the tree builds from the default scene (for the check that both build the same)."""
    import tdgl
    from granular_tdgl.problem import build

    problem = build(worker_scene(1e-6))
    eq, grid = problem.eq, problem.state.grid
    return {
        "tdgl": tdgl.__file__,
        "coefficients": [repr(complex(c)) for c in (eq.sigma, eq.d, eq.beta, eq.quintic)],
        "d1_at_1": repr(float(eq.d1(1.0))),
        "shape": list(grid.shape),
        "bounds": [[float(a), float(b)] for a, b in grid.axes_bounds],
        "t_start": repr(problem.t_start),
        "options": {
            k: repr(v)
            for k, v in sorted(problem.options.items())
            # the tolerance is swept; method = "etdrk4" is what the old tree (no option) ran
            if k != "tolerance" and not (k == "method" and v == "etdrk4")
        },
        "initial_sha": __import__("hashlib").sha256(problem.state.data.tobytes()).hexdigest(),
        "output_times": len(problem.output_times()),
    }


def worker_main(expected_root: str) -> None:
    """Answer requests on stdin, one JSON line each: describe, or run at a tolerance."""
    import tdgl

    here = Path(tdgl.__file__).resolve()
    if not here.is_relative_to(Path(expected_root).resolve()):
        msg = f"tdgl imported from {here}, not from {expected_root}"
        raise SystemExit(msg)
    made = record_solvers()
    for line in sys.stdin:
        request = json.loads(line)
        if request["do"] == "describe":
            answer: dict[str, Any] = describe_problem()
        else:
            answer, state = step_run(request["tolerance"], request["index"], made)
            np.save(request["save"], state)
        print(RESULT + json.dumps(answer), flush=True)


# the driver -----------------------------------------------------------------------------------
class Worker:
    """A persistent worker process importing ``tdgl`` from one tree."""

    def __init__(self, name: str, tree: Path, scratch: Path):
        self.name = name
        self.tree = tree
        self.scratch = scratch
        env = {**WORKER_ENV, "PYTHONPATH": str(tree), "PYTHONWARNINGS": "ignore"}
        self.process = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve()), "--worker", str(tree)],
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


def frontier(rows: list[dict[str, Any]], key: str) -> list[tuple[float, float]]:
    """(error, cost) of the runs no other run beats in both, sorted by error."""
    points = sorted((r["error"], r[key]) for r in rows)
    best: list[tuple[float, float]] = []
    for error, cost in points:
        if not best or cost < best[-1][1]:
            best.append((error, cost))
    return best


def cost_at(rows: list[dict[str, Any]], key: str, error: float) -> tuple[float, bool] | None:
    """The least cost ``key`` at which a code reaches an error ≤ ``error``, and whether that
    is its floor.

    Log-log interpolation between neighbours on the frontier; above the frontier's largest
    error the cheapest run (the floor: looser tolerances measured gave no cheaper run, e.g.
    the old code's steps are set by its per-segment restart, not by the tolerance); below its
    smallest error None.
    """
    points = frontier(rows, key)
    if not points or error < points[0][0]:
        return None
    if error >= points[-1][0]:
        return points[-1][1], True
    for (e0, c0), (e1, c1) in itertools.pairwise(points):
        if e0 <= error <= e1:
            w = math.log(error / e0) / math.log(e1 / e0) if e1 > e0 else 0.0
            return math.exp((1 - w) * math.log(c0) + w * math.log(c1)), False
    return None


def error_levels(table: dict[str, list[dict[str, Any]]]) -> list[tuple[str, float]]:
    """The errors at which the two are compared: each code's at the default 1e-6, round ones."""
    levels = []
    for name, label in (("old", "old code at its default 1e-6"), ("new", "new code at 1e-6")):
        for r in table[name]:
            if r["tolerance"] == 1e-6:
                levels.append((label, r["error"]))
    for e in (1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        levels.append((f"{e:.0e}", e))
    return levels


def speedups(table: dict[str, list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """Old over new cost (time, trial steps) at each error level both codes reach."""
    out = []
    for label, error in error_levels(table):
        row: dict[str, Any] = {"level": label, "error": error}
        for key in (
            "seconds_to_tc",
            "seconds_total",
            "cpu_to_tc",
            "cpu_total",
            "trials_to_tc",
            "steps_to_tc",
        ):
            old, new = cost_at(table["old"], key, error), cost_at(table["new"], key, error)
            ratio = old[0] / new[0] if old and new else None
            row[key] = (old, new, ratio)
        out.append(row)
    return out


def fmt(value: float | None, spec: str) -> str:
    """A number, or "–" where a code does not reach the error level."""
    return "–" if value is None else format(value, spec)


def cost_text(cost: tuple[float, bool] | None, spec: str) -> str:
    """A cost from :func:`cost_at`: "–" if not reached, "†" marks a floor."""
    return "–" if cost is None else format(cost[0], spec) + ("†" if cost[1] else "")


def markdown(
    table: dict[str, list[dict[str, Any]]],
    ups: list[dict[str, Any]],
    ref: dict[str, Any],
    checks: dict[str, Any],
    header: dict[str, Any],
) -> str:
    """The generated page."""
    lines = [
        f"<!-- generated by benchmarks/default_run.py{' --quick' if header['quick'] else ''}; "
        f"{header['total']:.0f} s -->",
        "# Default `granular-tdgl run`: stepping before issue 12 and now, at equal error",
        "",
        f"Machine: {header['machine']}. Run at {header['date']}.",
        "",
        f"- **Codes**: old = commit {OLD_COMMIT} ({checks['old_source']}: "
        f"`{checks['old_tdgl']}`), new = this tree "
        f"(`{checks['new_tdgl']}`), each in its own warm worker process, asked in turn; "
        f"median of {header['repeats']} repeat(s) after a discarded warm-up run each.",
        "- **Scene**: the built-in default (`granular_tdgl.scene.default_scene`: "
        "granular e = 0.99, "
        "ν0 = 0.4, ε = 0.01, hybrid cubic–quintic, 64 × 128 on 10 × 20 critical wavelengths, "
        "noise 1e-3, Δτ = 2000, validity stop 0.1) with `solver.tolerance` swept and "
        f"`solver.hybrid_tol` = {HYBRID_TOL:g} fixed (its default 0.1·tolerance moves t_safe "
        "with the tolerance). Both trees build the same problem: "
        f"{checks['same_problem']}.",
        "- **Timed**: each tree's own `granular_tdgl.run._segment` loop as the run job does it, "
        "frames kept in memory (no HDF5, plots, progress bar or start-up). *to τ_c*: the "
        f"segments from t_safe = {ref['t_start']:.6g} to τ_c = {ref['t_c']:.7g}, the last "
        "output time before the validity stop; *total*: the whole stepping, with the stop "
        "segment and the re-run that locates the stop (≤ 1/100 of its span per step).",
        f"- **Error**: relative L2 of the state at τ_c (max|Ā| = {ref['amplitude']:.3g}) against "
        f"the new ETDRK4 at tolerance {REFERENCE_TOL:g} in one call ({ref['steps']} steps). "
        f"Independent check: scipy DOP853 (rtol {CHECK_RTOL:g}, {ref['evaluations']} "
        f"evaluations) on the same semi-discrete system written with numpy FFTs differs by "
        f"**{ref['check']:.1e}**; the old code at tolerance {OLD_CHECK_TOL:g} differs by "
        f"{checks['old_tight']:.1e} (its own error: the same system).",
        "- **Steps**: accepted steps to τ_c; *trials*: accepted + rejected (old: each trial is "
        "three ETDRK4 steps, h and 2 × h/2; new: one embedded step); *steps total*: all "
        "accepted steps, in brackets those of the stop segment's call and of the re-run that "
        "locates the stop (steps ≤ 1/100 of its span: at least 100 by construction).",
        "- **Wall and CPU**: wall time (`time.perf_counter`) is the measure; CPU time "
        "(`time.process_time` of the worker, which steps in one thread: scipy.fft workers = 1) "
        "is shown beside it because the machine was shared: a descheduled worker inflates its "
        "wall time, not its CPU time.",
        "",
        "| code | tolerance | steps to τ_c | trials | s to τ_c (min–max) | CPU s to τ_c | "
        "s total | CPU s total | steps total (stop segment + locate) | error at τ_c | stop τ |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in ("old", "new"):
        for r in table[name]:
            lo, hi = r["spread_to_tc"]
            lines.append(
                f"| {name} | {r['tolerance']:.0e} | {r['steps_to_tc']} | {r['trials_to_tc']} | "
                f"{r['seconds_to_tc']:.3f} ({lo:.3f}–{hi:.3f}) | {r['cpu_to_tc']:.3f} | "
                f"{r['seconds_total']:.3f} | {r['cpu_total']:.3f} | {r['steps_total']} "
                f"({r['steps_stop_segment']} + {r['steps_locate']}) | {r['error']:.2e} | "
                f"{r['t_end']:.6g} |"
            )
    lines += [
        "",
        "Speed-up at equal error (old ÷ new, log-log interpolation between measured "
        "tolerances on each code's error–time frontier; – where a code's measured range does "
        "not reach the error):",
        "",
        "| error level | error | old s to τ_c | new s to τ_c | **speed-up to τ_c** | "
        "CPU speed-up to τ_c | old s total | new s total | speed-up total | "
        "CPU speed-up total | trials to τ_c old / new |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for u in ups:
        old1, new1, up1 = u["seconds_to_tc"]
        old2, new2, up2 = u["seconds_total"]
        old3, new3, _ = u["trials_to_tc"]
        up_cpu, up_cpu_total = u["cpu_to_tc"][2], u["cpu_total"][2]
        lines.append(
            f"| {u['level']} | {u['error']:.2e} | {cost_text(old1, '.3f')} | "
            f"{cost_text(new1, '.3f')} | **{fmt(up1, '.1f')}×** | {fmt(up_cpu, '.1f')}× | "
            f"{cost_text(old2, '.3f')} | "
            f"{cost_text(new2, '.3f')} | {fmt(up2, '.1f')}× | {fmt(up_cpu_total, '.1f')}× | "
            f"{cost_text(old3, '.0f')} / "
            f"{cost_text(new3, '.0f')} |"
        )
    lines += [
        "",
        "† the code's cheapest measured run, already more accurate than this level: no "
        "looser tolerance measured made it cheaper (the old code's steps are set by the "
        "restart from `time.dt` = 1e-3 in every segment, not by the tolerance).",
    ]
    lines.append("")
    return "\n".join(lines)


def same_problem(old: dict[str, Any], new: dict[str, Any]) -> str:
    """Whether the two trees' descriptions agree (all but where tdgl came from)."""
    keys = [k for k in new if k != "tdgl"]
    differ = [k for k in keys if old.get(k) != new.get(k)]
    if differ:
        return "**no**: " + ", ".join(f"{k} ({old.get(k)} against {new.get(k)})" for k in differ)
    return "yes (" + ", ".join(keys) + " identical)"


def main() -> None:
    """Parse the options, run the sweep and write the page."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="three tolerances, one repeat")
    parser.add_argument("--no-docs", action="store_true", help="write no page")
    parser.add_argument(
        "--out",
        default=None,
        help="where the page goes (default: docs/ for a full run, ./benchmark-out for --quick)",
    )
    parser.add_argument(
        "--old-tree",
        default=None,
        help="a checkout of 7dcda73 (default: a git archive of it in a temporary directory)",
    )
    parser.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker_main(args.worker)
        return
    # not at the top: a worker runs this file under the old tree's path, where it is absent
    from benchmarks.report import machine, output_dir

    begin = time.perf_counter()

    def log(msg: str) -> None:
        print(f"{time.perf_counter() - begin:7.1f}s {msg}", flush=True)

    log(f"machine: {machine()}")
    repeats = 1 if args.quick else 5
    tolerances = (
        {"old": [1e-3, 1e-6, 1e-10], "new": [1e-3, 1e-4, 1e-6, 1e-8]}
        if args.quick
        else {
            "old": [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10],
            "new": [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10],
        }
    )
    with tempfile.TemporaryDirectory(prefix="default-run-") as tmp:
        scratch = Path(tmp)
        workers = {
            "old": Worker("old", old_tree(args.old_tree, scratch), scratch),
            "new": Worker("new", ROOT, scratch),
        }
        described = {name: w.ask({"do": "describe"}) for name, w in workers.items()}
        checks: dict[str, Any] = {f"{n}_tdgl": d["tdgl"] for n, d in described.items()}
        checks["old_source"] = (
            "the tree given by --old-tree" if args.old_tree else "a `git archive` export"
        )
        checks["same_problem"] = same_problem(described["old"], described["new"])
        log(f"tdgl: old {checks['old_tdgl']}, new {checks['new_tdgl']}")
        log(f"same problem: {checks['same_problem']}")
        index, _ = comparison_index()
        ref = reference(index, log)
        for name, worker in workers.items():
            report, _ = worker.run(1e-6, index)
            log(
                f"warm-up {name}: {report['steps_to_tc']} steps, {report['seconds_total']:.2f} s, "
                f"{report['stop']}"
            )
        table = sweep(workers, tolerances, repeats, index, ref["state"], log)
        for worker in workers.values():
            worker.close()
    checks["old_tight"] = next(r["error"] for r in table["old"] if r["tolerance"] == OLD_CHECK_TOL)
    ups = speedups(table)
    for u in ups:
        log(
            f"equal error {u['level']} ({u['error']:.2e}): to τ_c "
            f"{fmt(u['seconds_to_tc'][2], '.2f')}× ({cost_text(u['seconds_to_tc'][0], '.3f')} / "
            f"{cost_text(u['seconds_to_tc'][1], '.3f')} s), total "
            f"{fmt(u['seconds_total'][2], '.2f')}×"
        )
    total = time.perf_counter() - begin
    header = {
        "quick": args.quick,
        "total": total,
        "machine": machine(),
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "repeats": repeats,
    }
    if not args.no_docs:
        docs = output_dir(args.out, args.quick)
        out = docs / f"default_run_generated{'_quick' if args.quick else ''}.md"
        out.write_text(markdown(table, ups, ref, checks, header))
        log(f"wrote {out}")
    log(f"total {total:.0f}s")


if __name__ == "__main__":
    main()
