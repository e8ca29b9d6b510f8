"""Timed runs: our spectral solver and py-pde's solvers, the measured points, and the step
time against the FFTs it does."""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np
import pde

import tdgl
from tdgl.core.solver import SpectralSolver
from tdgl.core.transforms import Transforms

from .scenes import Scene


def median_wall(fn, repeats: int, long_run: float = 3.0) -> tuple[float, Any]:
    """Median wall time of ``repeats`` calls (one call only if it takes over ``long_run`` s)."""
    times, result = [], None
    for i in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
        if i == 0 and times[0] > long_run:
            break
    return float(np.median(times)), result


@dataclasses.dataclass
class Point:
    scene: str
    comparison: int
    solver: str
    setting: str
    n: int
    seconds: float | None
    compile_s: float
    error: float | None
    steps: int | None
    note: str = ""


def num(x, fmt="{:.3g}"):
    """``x`` formatted, or "—" where there is none."""
    return "—" if x is None else fmt.format(x)


def run_etdrk4(
    scene: Scene, state, tol, symbols, repeats, fixed_dt=None, method="etdrk4", workers=1
):
    """Solve with the spectral solver and a scheme (the py-pde interface, without trackers);
    ``info`` has its counters (steps, transforms, ...)."""
    info = {}

    def once():
        solver = SpectralSolver(
            scene.eq,
            tolerance=tol,
            symbols=symbols,
            t_span=scene.t_range,
            adaptive=fixed_dt is None,
            scheme=method,
            fft_workers=workers,
        )
        stepper = solver.make_stepper(state, dt=fixed_dt)
        s = state.copy()
        stepper(s, *scene.t_range)
        info.update(solver.info)
        return s.data

    seconds, data = median_wall(once, repeats)
    return seconds, data, info


class PyPDERun:
    """A py-pde solver with a compiled stepper, reused for repeats."""

    def __init__(self, scene: Scene, state, name: str, **kwargs):
        self.scene, self.state, self.name = scene, state, name
        self.dt0 = kwargs.pop("dt")
        self.solver = pde.solvers.base.SolverBase.from_name(
            name, scene.eq, backend="numba", **kwargs
        )
        start = time.perf_counter()
        self.stepper = self.solver.make_stepper(state, dt=self.dt0)
        # force compilation with a tiny first call
        s = state.copy()
        t0 = scene.t_range[0]
        dt_probe = self.dt0 if self.dt0 is not None else 1e-6
        self.stepper(s, t0, t0 + dt_probe)
        self.compile_s = time.perf_counter() - start

    def run(self, repeats: int):
        def once():
            self.solver.info["dt"] = self.dt0
            self.solver.info["steps"] = 0
            s = self.state.copy()
            self.stepper(s, *self.scene.t_range)
            return s.data

        seconds, data = median_wall(once, repeats)
        return seconds, data, self.solver.info.get("steps")


def probe_cost(run: PyPDERun, fraction: float) -> float:
    """Estimated wall time of a full run from a short one (fixed-step solvers)."""
    t0, t1 = run.scene.t_range
    s = run.state.copy()
    span = max(fraction * (t1 - t0), 10 * run.dt0)
    start = time.perf_counter()
    run.stepper(s, t0, t0 + span)
    return (time.perf_counter() - start) * (t1 - t0) / span


def stable_dt(scene: Scene, n: int) -> float:
    """Explicit-Euler stability estimate 2/|λ|max of the stencil system."""
    dx = scene.length[0] / n
    lam = abs(scene.eq.d) * 4 / dx**2
    if len(scene.length) == 2:
        d1 = abs(tdgl.core.base.coefficient(scene.eq.d1, scene.t_range[0]))
        d2 = abs(tdgl.core.base.coefficient(scene.eq.d2, scene.t_range[0]))
        lam += d1 * 4 / dx**2 + d2 / dx**2
    return 2.0 / lam


def fft_time_ratio(scene: Scene, state, rep: int, method: str = "etdrk4") -> dict[str, float]:
    """Time per step of a scheme against the time of the FFTs it does, measured back to back
    (the same backend; the count is the solver's own)."""
    shape = state.data.shape
    _, _, probe = run_etdrk4(scene, state, 1e-6, "spectral", 1, method=method)
    real = probe["arithmetic"].startswith("real")
    a = np.ascontiguousarray(state.data.real if real else state.data)
    pair = Transforms(shape, real)
    count = int(probe["transforms"])

    def ffts(count):
        x = a
        for _ in range(count // 2):
            x = pair.backward(pair.forward(x), overwrite=True)
        return x

    ratios = []
    for _ in range(max(rep, 3)):
        sec, _, info = run_etdrk4(scene, state, 1e-6, "spectral", 1, method=method)
        fsec, _ = median_wall(lambda: ffts(count), 1)
        ratios.append(sec / fsec)
    steps = info["steps"] + info["steps_rejected"]
    return {
        "ratio": float(np.median(ratios)),
        "ffts": count,
        "steps": steps,
        "ffts_per_step": count / max(steps, 1),
        "step_ms": 1e3 * sec / max(steps, 1),
        "fft_ms": 1e3 * fsec / count,
        "arithmetic": "real" if real else "complex",
    }
