"""Measurements beside the comparisons: cold start, real against complex arithmetic, FFT
backends and threads, and the coefficient sweeps."""

from __future__ import annotations

import subprocess
import sys
import time
from typing import Any

import numpy as np
import pde

import tdgl
from tdgl.core import transforms
from tdgl.core.solver import SpectralSolver

from ..report import ROOT
from .runs import run_etdrk4
from .scenes import smooth_noise

COLD = r"""
import time, sys, warnings
warnings.filterwarnings("ignore")
t0 = time.perf_counter()
sys.path.insert(0, {root!r})
import numpy as np, pde, tdgl
from benchmarks.work_precision.scenes import make_scenes
t1 = time.perf_counter()
scene = make_scenes({quick})[{key!r}]
state = scene.state()
t2 = time.perf_counter()
if {which!r} == "etdrk4":
    solver = tdgl.SpectralSolver(scene.eq, tolerance=1e-6, t_span=scene.t_range)
    stepper = solver.make_stepper(state)
    t3 = time.perf_counter()
    stepper(state, scene.t_range[0], scene.t_range[0] + 1e-3)
else:
    solver = pde.solvers.base.SolverBase.from_name("runge-kutta", scene.eq, backend="numba",
                                                   adaptive=True, tolerance=1e-6)
    stepper = solver.make_stepper(state, dt=1e-3)
    t3 = time.perf_counter()
    stepper(state, scene.t_range[0], scene.t_range[0] + 1e-3)
t4 = time.perf_counter()
print("COLD", t1 - t0, t2 - t1, t3 - t2, t4 - t3, t4 - t0)
"""


def cold_start(key: str, quick: bool) -> dict[str, dict[str, float]]:
    out = {}
    for which in ("etdrk4", "py-pde runge-kutta"):
        code = COLD.format(
            root=str(ROOT),
            quick=quick,
            key=key,
            which="etdrk4" if which == "etdrk4" else "rk",
        )
        res = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            timeout=600,
            cwd=str(ROOT),
        )
        line = [ln for ln in res.stdout.splitlines() if ln.startswith("COLD")]
        if not line:
            out[which] = {"error": res.stderr[-300:]}
            continue
        v = [float(x) for x in line[0].split()[1:]]
        out[which] = dict(
            zip(("import", "scene set-up", "solver set-up", "first step", "total"), v, strict=True)
        )
    return out


def real_vs_complex(quick: bool, repeats: int = 5) -> dict[str, Any]:
    """Wall time of the real-arithmetic mode against the complex path on one real problem.

    Real Ginzburg–Landau A' = A + ∇²A − A³ in 2D (real, band-limited initial data; kinks and
    domain walls), tolerance 1e-6: the two runs alternate (warm), the median of each is taken.
    """
    n = 128 if quick else 256
    grid = pde.CartesianGrid([[0, 64.0], [0, 64.0]], [n, n], periodic=True)
    state = pde.ScalarField(grid, smooth_noise(grid, 0.5, 8, 4).real.astype(complex))
    eq = tdgl.HybridTDGL(1.0, 1.0, -1.0)
    times: dict[str, list[float]] = {"auto": [], "complex": []}
    infos: dict[str, Any] = {}
    for _ in range(repeats):
        for arithmetic in times:
            solver = SpectralSolver(eq, tolerance=1e-6, arithmetic=arithmetic, t_span=(0, 10.0))
            stepper = solver.make_stepper(state)
            s = state.copy()
            start = time.perf_counter()
            stepper(s, 0.0, 10.0)
            times[arithmetic].append(time.perf_counter() - start)
            infos[arithmetic] = (solver.info, float(np.abs(s.data.imag).max()))
    out = {"n": n}
    for arithmetic, values in times.items():
        info, imag = infos[arithmetic]
        out[arithmetic] = {
            "seconds": float(np.median(values)),
            "steps": info["steps"] + info["steps_rejected"],
            "arithmetic": info["arithmetic"].split(" ")[0],
            "max_imag": imag,
        }
    out["speed-up"] = out["complex"]["seconds"] / out["auto"]["seconds"]
    return out


def backends_and_threads(scenes, keys, quick: bool, rounds: int = 3) -> list[dict[str, Any]]:
    """ETDRK4 on the stencil system at tolerance 1e-6 with each installed FFT backend on one
    thread and the default backend on two, alternated round by round (warm: one run each
    first); the median wall time of the rounds, and the speed-up against scipy on one."""
    configs = [(b, 1) for b in transforms.BACKENDS] + [(transforms.backend_name(), 2)]
    rows = []
    for key in keys:
        scene = scenes[key]
        state = scene.state()
        times: dict[tuple[str, int], list[float]] = {c: [] for c in configs}
        for r in range(rounds + 1):
            for backend, workers in configs:
                previous = transforms.use_backend(backend)
                try:
                    sec, _, _ = run_etdrk4(scene, state, 1e-6, "stencil", 1, workers=workers)
                finally:
                    transforms.use_backend(previous)
                if r:  # the first round warms (plans, wisdom, caches)
                    times[(backend, workers)].append(sec)
        base = float(np.median(times[("scipy", 1)]))
        for (backend, workers), values in times.items():
            seconds = float(np.median(values))
            rows.append(
                dict(
                    scene=key,
                    backend=backend,
                    workers=workers,
                    seconds=seconds,
                    **{"speed-up": base / seconds},
                )
            )
    return rows


def coefficient_speed() -> list[tuple[str, float]]:
    from coefficients import GranularShear

    from ..coefficients_speed import median_time

    nu = np.linspace(0.34, 0.69, 10_000)
    rows = []
    t = median_time(lambda: GranularShear(e=0.99, nu0=nu, eps=0.01).amplitude("analytic"), 5)
    rows.append(("closed forms, 10,000-point ν0 sweep", nu.size / t))
    t = median_time(lambda: GranularShear(e=0.99, nu0=nu, eps=0.01).amplitude("numeric"), 3)
    rows.append(("numeric (LAPACK) route, 10,000-point ν0 sweep", nu.size / t))
    c = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl("analytic")
    tau = np.linspace(0.0, 10.0, 100_000)
    t = median_time(lambda: (c.d1(tau), c.d2(tau)), 5)
    rows.append(("d̄1(τ), d̄2(τ) closed forms, 100,000 τ", tau.size / t))
    return rows
