"""Dedalus 3, the optional competitor of comparison (2) on the generic scenes (a) and (c)."""

from __future__ import annotations

import functools
import logging
import os
import time
from typing import Any

import numpy as np

from .reference import constant_part, rel_l2, sample_fourier
from .runs import Point, median_wall, num
from .scenes import Scene

DEDALUS_SCENES = ("a", "c")
"""The generic scenes Dedalus is run on; not the granular (b)."""


DEDALUS_SCHEMES = ("RK443",)
"""Dedalus's IMEX Runge–Kutta schemes to run ("RK222", 2nd order, is about half as costly per
step; add it here to have it measured)."""


DEDALUS_MISSING = "Dedalus not installed: skipped (see docs/benchmarks.md for the install recipe)"


def dedalus_dts(quick: bool) -> tuple[float, ...]:
    """The fixed step sizes Dedalus is run with, largest first (dt = 0.4 is unstable in (c))."""
    return (0.2, 0.1, 0.05, 0.025) if quick else (0.2, 0.1, 0.05, 0.025, 0.0125)


@functools.cache
def import_dedalus() -> Any | None:
    """``dedalus.public``, or None (after printing one line) where it cannot be imported.

    Single-threaded like the other solvers: OMP_NUM_THREADS, which Dedalus asks for, and
    NUMEXPR_MAX_THREADS default to 1 (set them in the shell to cover libraries loaded before).
    Dedalus's INFO log on stdout is turned down to warnings. Any exception counts as "not
    installed" (an import error, or a Dedalus built against a missing MPI or FFTW).
    """
    for var in ("OMP_NUM_THREADS", "NUMEXPR_MAX_THREADS"):
        os.environ.setdefault(var, "1")
    try:
        import dedalus.public as d3
        from dedalus.tools import logging as dedalus_logging
    except Exception as err:
        print(f"{DEDALUS_MISSING} [{type(err).__name__}: {err}]", flush=True)
        return None
    handler = getattr(dedalus_logging, "stdout_handler", None)
    if handler is not None:
        handler.setLevel(logging.WARNING)
    return d3


def dedalus_solver(d3: Any, scene: Scene, n: int, scheme: str) -> tuple[Any, Any]:
    """A Dedalus IVP solver of the scene's PDE on n points per axis, and its field A.

    ∂τA − σA − d∂ζ²A − d1∂ξ²A − d2∂ξ∂ζA = βA|A|² + εγA|A|⁴ (the ξ-terms in 2D only, with the
    scene's constant d1, d2): the linear part implicit, the nonlinear part explicit, as the
    IMEX ``scheme`` splits them. ComplexFourier bases (A is complex, also in the real-coefficient
    scene (a)) with dealias 3/2 on [Δ/2, L + Δ/2): the same periodic domain, whose grid points
    are the cell centres of the scene's py-pde grid, so the scene's initial data is used as is.
    """
    eq = scene.eq
    if len(scene.length) == 1:
        coords = d3.Coordinate("z")
        axes = [coords]
    else:
        coords = d3.CartesianCoordinates("x", "z")
        axes = [coords["x"], coords["z"]]
    dist = d3.Distributor(coords, dtype=np.complex128)
    bases = tuple(
        d3.ComplexFourier(c, size=n, bounds=(0.5 * L / n, L + 0.5 * L / n), dealias=3 / 2)
        for c, L in zip(axes, scene.length, strict=True)
    )
    field = dist.Field(name="A", bases=bases)
    names: dict[str, Any] = {
        "A": field,
        "dz": lambda f: d3.Differentiate(f, axes[-1]),
        "conj": np.conj,
        "sigma": eq.sigma,
        "d": eq.d,
        "beta": eq.beta,
        "q": eq.quintic,
    }
    lhs = "dt(A) - sigma*A - d*dz(dz(A))"
    if len(axes) == 2:
        d1, d2 = (constant_part(f, scene.t_range) for f in (eq.d1, eq.d2))
        if d1 is None or d2 is None:
            raise ValueError("the Dedalus competitor takes constant d1, d2 only")
        names.update(dx=lambda f: d3.Differentiate(f, axes[0]), d1=d1, d2=d2)
        lhs += " - d1*dx(dx(A)) - d2*dx(dz(A))"
    problem = d3.IVP([field], namespace=names)
    problem.add_equation(f"{lhs} = beta*A*(A*conj(A)) + q*A*(A*conj(A))**2")
    return problem.build_solver(getattr(d3, scheme)), field


class DedalusRun:
    """A Dedalus solver built once per (scene, grid, scheme) and rerun from the initial state.

    The build is timed apart (``build_s``), and so is the first step of each new step size,
    in which Dedalus factorises its implicit matrices (``prepare``).
    """

    def __init__(self, d3: Any, scene: Scene, n: int, scheme: str):
        self.scene, self.n = scene, n
        self.initial = scene.state(n).data
        start = time.perf_counter()
        self.solver, self.field = dedalus_solver(d3, scene, n, scheme)
        self.build_s = time.perf_counter() - start

    def reset(self) -> None:
        """Back to the initial state and time (not ``solver.iteration``: Dedalus keys its
        cache of evaluated operators on it, so resetting it would reuse stale values)."""
        self.field.change_scales(1)
        self.field["g"] = self.initial
        self.solver.sim_time = self.scene.t_range[0]

    def prepare(self, dt: float, probe: int = 3) -> tuple[float, float]:
        """Factorise for ``dt`` (one step); (its seconds, seconds per step of ``probe`` more)."""
        self.reset()
        start = time.perf_counter()
        self.solver.step(dt)
        setup = time.perf_counter() - start
        start = time.perf_counter()
        for _ in range(probe):
            self.solver.step(dt)
        return setup, (time.perf_counter() - start) / probe

    def run(self, dt: float, steps: int, repeats: int) -> tuple[float, np.ndarray]:
        """Median wall time of ``steps`` fixed steps from the initial state, and the result."""

        def once():
            self.reset()
            for _ in range(steps):
                self.solver.step(dt)
            self.field.change_scales(1)
            return np.array(self.field["g"])

        return median_wall(once, repeats)


def bench_dedalus(
    scene: Scene, ref2: np.ndarray, quick: bool, log, cap: float | None = None
) -> list[Point]:
    """Comparison (2) points of Dedalus on the scene's grids (empty for other scenes; one
    "not installed" point where Dedalus cannot be imported).

    Per grid, the step sizes of :func:`dedalus_dts` from the largest; a grid stops where the
    error no longer falls (below 1.4× per halving: its spatial error) or where a probe of 3
    steps predicts a run over ``cap`` seconds (default: py-pde's, 8 s with ``quick``, else 45 s).
    """
    if scene.key not in DEDALUS_SCENES:
        return []
    d3 = import_dedalus()
    if d3 is None:
        return [
            Point(scene.key, 2, "dedalus", "", scene.n, None, 0.0, None, None, "not installed")
        ]
    rep = 1 if quick else 3
    cap = cap if cap is not None else 8.0 if quick else 45.0
    T = scene.t_range[1] - scene.t_range[0]
    points = []
    for scheme, n in ((s, n) for s in DEDALUS_SCHEMES for n in scene.grids):
        name = f"dedalus {scheme}"
        run = DedalusRun(d3, scene, n, scheme)
        ref_n = sample_fourier(ref2, scene.length, n)
        previous = None
        for dt0 in dedalus_dts(quick):
            steps = round(T / dt0)
            dt = T / steps
            setup, per_step = run.prepare(dt)
            setting, compile_s = f"dt={dt:g}", run.build_s + setup
            if per_step * steps > cap:
                note = f"skipped: estimated {per_step * steps:.0f}s > cap {cap:.0f}s"
                points.append(
                    Point(scene.key, 2, name, setting, n, None, compile_s, None, steps, note)
                )
                log(f"[{scene.key}] {name} n={n} {setting}: {note}")
                break
            sec, data = run.run(dt, steps, rep)
            err = rel_l2(data, ref_n) if np.all(np.isfinite(data)) else None
            note = "" if err is not None else "unstable: non-finite result"
            points.append(Point(scene.key, 2, name, setting, n, sec, compile_s, err, steps, note))
            log(
                f"[{scene.key}] {name} n={n} {setting}: {sec:.3f}s (build {compile_s:.2f}s) "
                f"err {num(err, '{:.2e}')}"
            )
            if err is not None and previous is not None and err > previous / 1.4:
                break
            previous = err
    return points
