"""The timed side: the run job's stepping on the default scene, answering requests.

Run as a script (``python worker.py TREE``) with ``PYTHONPATH=TREE``, in this tree or the old
one: it imports nothing from ``benchmarks``, only the tree's own ``tdgl`` and
``granular_tdgl``.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

HYBRID_TOL = 1e-7
"""solver.hybrid_tol for every run: the default 0.1·tolerance at the default tolerance 1e-6."""


RESULT = "RESULT "
"""Prefix of a worker's answer line (anything else on its stdout is ignored)."""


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


if __name__ == "__main__":
    worker_main(sys.argv[1])
