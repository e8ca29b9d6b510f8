"""Work-precision benchmarks of the TDGL solvers (issue 6).

Run: ``python -m benchmarks.work_precision [--quick] [--scenes abc] [--no-docs]``.

Scenes
    (a) 1D layering, cubic-quintic, saturating generic real coefficients, complex noise,
        2048 points (stiff: the stencils' |λ|max ≈ 1700), T = 200 (200 growth times).
    (b) 2D hybrid with the granular d̄1(τ), d̄2(τ) (e = 0.99, ν0 = 0.4, ε = 0.01), 256×256,
        from the first well-posed time t_safe (the run from τ = 0 raises IllPosedError: d̄1 < 0
        on τ ∈ [0.35, t_safe]) to τ = 150, through the d̄1, d̄2 transient and far beyond it,
        short of the finite-time blow-up (β̄, γ̄ > 0; |A| grows from 0.8 to about 1.3).
    (c) 2D, generic saturating coefficients with constant anisotropic d1, d2, 256×256, from
        small noise to a saturated pattern of domains and phase defects, T = 20.
    (d) 2D, complex coefficients, constant anisotropic d1, d2, mildly stiff (grid spacing 1/2:
        the stencils' |λ|max ≈ 30, DOP853's stable step ≈ 0.2), 256×256, T = 20 (issue 21: the
        independent harness's mildly stiff 2D complex problem).

Comparisons
    (1) time integrators alone, on the semi-discrete system of py-pde's stencils: each of our
        schemes (ETDRK4, ETD(3,5)) with ``symbols="stencil"`` against py-pde's solvers, error
        against a tight reference of that system;
    (2) the continuous problem: error against a spectral reference on a finer grid, each
        solver on a range of grids (the frontier over grid size and tolerance). Dedalus 3, where
        it is installed, is run here on (a) and (c) (IMEX RK443, fixed steps, dealias 3/2).

The references are computed by a *different* method: a Lawson (integrating-factor) classical
RK4 with fixed steps h and h/2, Richardson-extrapolated; |u_h − u_h/2| gives its error bound.

Timing: wall time, median of repeats, of a warm stepper (py-pde's compilation done once per
stepper and reported separately; a stepper is reused for all repeats, and the scipy solver's
stepper for all tolerances; Dedalus's build and its factorisation for each step size likewise).
All numbers of one run are measured side by side, so ratios are meaningful even on a shared
machine; absolute times are not.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import itertools
import json
import logging
import math
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pde
from scipy import fft

import tdgl
from tdgl.core import transforms
from tdgl.core.solver import SpectralSolver
from tdgl.core.spectral import SpectralProblem
from tdgl.core.stepping import DEFAULT
from tdgl.core.transforms import Transforms

from .report import ROOT, machine, output_dir

warnings.filterwarnings("ignore", category=DeprecationWarning)
warnings.filterwarnings("ignore", category=UserWarning)


# scenes -----------------------------------------------------------------------------------------
@dataclasses.dataclass
class Scene:
    """One benchmark problem."""

    key: str
    title: str
    eq: Any
    length: tuple[float, ...]
    n: int
    t_range: tuple[float, float]
    initial: Any  # function(grid) -> complex data
    grids: tuple[int, ...]  # grid sizes of comparison (2)
    ref_n: int  # grid of the continuous reference

    def grid(self, n: int | None = None) -> pde.CartesianGrid:
        n = self.n if n is None else n
        return pde.CartesianGrid(
            [[0, L] for L in self.length], [n] * len(self.length), periodic=True
        )

    def state(self, n: int | None = None) -> pde.ScalarField:
        grid = self.grid(n)
        return pde.ScalarField(grid, self.initial(grid), dtype=complex)


def smooth_noise(grid: pde.CartesianGrid, amplitude: float, kmax_modes: int, seed: int):
    """A band-limited random complex field (modes |m| ≤ kmax_modes), grid independent.

    The samples on ``grid`` of one function: it is scaled by its max-norm on a fixed grid of
    8(2·kmax_modes + 1) points per axis, not on ``grid``, so that the initial states of
    comparison (2) on every grid and the reference's are the same initial condition (scaled by
    each grid's own max, they differed by up to 3e-2 on the coarse grids and 1e-4 on (c)'s
    256², which set the error floors of comparison (2)).
    """
    rng = np.random.default_rng(seed)
    dim = grid.dim
    m = np.arange(-kmax_modes, kmax_modes + 1)
    coeff = rng.standard_normal((m.size,) * dim) + 1j * rng.standard_normal((m.size,) * dim)
    x = [grid.cell_coords[..., i] for i in range(dim)] if dim > 1 else [grid.axes_coords[0]]
    bounds = grid.axes_bounds
    fine = 8 * m.size
    x_fine = np.meshgrid(
        *[lo + (np.arange(fine) + 0.5) * (hi - lo) / fine for lo, hi in bounds], indexing="ij"
    )
    scale = np.abs(_fourier_sum(coeff, m, x_fine, bounds)).max()
    return amplitude * _fourier_sum(coeff, m, x, bounds) / scale


def _fourier_sum(coeff: np.ndarray, m: np.ndarray, x: list[np.ndarray], bounds) -> np.ndarray:
    """Σ coeff[i, j, …] exp(2πi (m_i x_0 / L_0 + m_j x_1 / L_1 + …)) at the points ``x``."""
    L = [hi - lo for lo, hi in bounds]
    data = np.zeros(x[0].shape, dtype=complex)
    for idx in np.ndindex(coeff.shape):
        phase = sum(2 * np.pi * m[i] * x[d] / L[d] for d, i in enumerate(idx))
        data += coeff[idx] * np.exp(1j * phase)
    return data


def granular_eq():
    from coefficients import GranularShear

    c = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
    return tdgl.HybridTDGL.from_coefficients(c), c


def granular_t_safe(eq, state, t_end: float) -> float:
    """The first well-posed time of the granular run (from the IllPosedError from τ = 0).

    d̄1 < 0 persists, tiny (|d̄1| ≲ 1e-8), past the first t_safe; how far the check looks
    depends on when the ξ-terms are dropped, hence on the tolerance: the tightest one used
    (1e-10) gives the latest t_safe, valid for every run of the sweep.
    """
    t0 = 0.0
    for _ in range(6):
        try:
            solver = SpectralSolver(eq, tolerance=1e-10, t_span=(t0, t_end))
            solver.make_stepper(state.copy())(state.copy(), t0, t0 + 1e-6)
            return t0
        except tdgl.IllPosedError as err:
            t0 = float(err.t_safe)
    return t0


def make_scenes(quick: bool) -> dict[str, Scene]:
    # real saturating coefficients: relaxational dynamics (fronts, coarsening), so that the
    # final state is well conditioned; a complex (Benjamin-Feir unstable) choice is chaotic
    # over 200 growth times and no reference reaches 1e-6 (first full run: all solvers and the
    # reference's own bound stalled at ~1.5e-5)
    eq_a = tdgl.LayeringTDGL(1.0, 1.0, 1.0, gamma=-1.0, eps=1.0)
    eq_b, _ = granular_eq()

    def const(v):
        return lambda t: np.full(np.shape(t), v)

    eq_c = tdgl.HybridTDGL(1.0 + 0.3j, 1.0, 1.0, gamma=-1.0, eps=1.0, d1=const(0.8), d2=const(0.3))
    # complex, Benjamin-Feir stable (d real): saturation and slow coarsening of phase defects
    eq_d = tdgl.HybridTDGL(
        1.0 + 0.3j, 1.0, -1.0 + 0.6j, gamma=-0.1, eps=1.0, d1=const(0.8), d2=const(0.3)
    )
    scenes = {
        "a": Scene(
            "a",
            "1D layering, cubic-quintic, generic saturating real coefficients",
            eq_a,
            (100.0,),
            256 if quick else 2048,
            (0.0, 50.0 if quick else 200.0),
            lambda g: smooth_noise(g, 0.05, 24, 1),
            (128, 256) if quick else (128, 256, 512, 1024),
            512 if quick else 2048,
        ),
        "b": Scene(
            "b",
            "2D hybrid, granular d1(τ), d2(τ) (e=0.99, ν0=0.4, ε=0.01)",
            eq_b,
            (50.0, 50.0),
            64 if quick else 256,
            (0.0, 150.0),
            lambda g: 0.6 + smooth_noise(g, 0.2, 4, 2),
            (32, 64) if quick else (64, 128, 256),
            96 if quick else 320,
        ),
        "c": Scene(
            "c",
            "2D generic saturating, constant anisotropic d1, d2, pattern",
            eq_c,
            (64.0, 64.0),
            64 if quick else 256,
            (0.0, 10.0 if quick else 20.0),
            lambda g: smooth_noise(g, 0.01, 12, 3),
            (32, 64) if quick else (64, 128, 256),
            96 if quick else 320,
        ),
        "d": Scene(
            "d",
            "2D complex coefficients, constant anisotropic d1, d2, mildly stiff (Δ = 1/2)",
            eq_d,
            (32.0, 32.0) if quick else (128.0, 128.0),
            64 if quick else 256,
            (0.0, 10.0 if quick else 20.0),
            lambda g: smooth_noise(g, 0.1, 24, 5),
            (64,) if quick else (256,),
            96 if quick else 320,
        ),
    }
    sb = scenes["b"]
    t_end = 150.0 if not quick else 40.0
    t_safe = granular_t_safe(eq_b, sb.state(), t_end)
    sb.t_range = (t_safe, t_end)
    return scenes


# reference: Lawson RK4 ---------------------------------------------------------------------------
def _constant_part(f, t_range) -> complex | None:
    """The constant value of a coefficient function over the run, or None if it varies."""
    if f is None:
        return 0j
    tau = np.linspace(*t_range, 17)
    v = tdgl.core.wellposedness.evaluate(f, tau)
    return complex(v[0]) if np.all(v == v[0]) else None


def lawson_rk4(eq, state: pde.ScalarField, t_range, steps: int, symbols: str) -> np.ndarray:
    """Integrating-factor (Lawson) RK4 with fixed steps; time-dependent d1, d2 explicit."""
    shape = state.data.shape
    p = SpectralProblem(eq, shape, state.grid.discretization, symbols)
    lin = p.linear0.copy()
    var1 = var2 = None
    if p.s_xx is not None:
        c1, c2 = _constant_part(eq.d1, t_range), _constant_part(eq.d2, t_range)
        if c1 is not None and c2 is not None:
            lin = lin + c1 * p.s_xx + c2 * p.s_xz
        else:
            var1, var2 = eq.d1, eq.d2
    t0, t1 = t_range
    h = (t1 - t0) / steps
    e, e2 = np.exp(lin * h), np.exp(lin * h / 2)

    def rhs(vh, t):
        n = p.nonlinear_spectral(vh)
        if var1 is not None:
            d1 = tdgl.core.base.coefficient(var1, t)
            d2 = tdgl.core.base.coefficient(var2, t)
            n = n + (d1 * p.s_xx + d2 * p.s_xz) * vh
        return n

    uh = fft.fftn(state.data, axes=p.axes)
    t = t0
    for _ in range(steps):
        k1 = rhs(uh, t)
        k2 = rhs(e2 * (uh + 0.5 * h * k1), t + h / 2)
        k3 = rhs(e2 * uh + 0.5 * h * k2, t + h / 2)
        k4 = rhs(e * uh + h * e2 * k3, t + h)
        uh = e * (uh + h / 6 * k1) + h / 6 * e2 * (2 * k2 + 2 * k3) + h / 6 * k4
        t += h
    return fft.ifftn(uh, axes=p.axes)


def reference(eq, state, t_range, steps, symbols) -> tuple[np.ndarray, float, float]:
    """Richardson-extrapolated Lawson RK4; returns (field, relative error bound, seconds)."""
    start = time.perf_counter()
    coarse = lawson_rk4(eq, state, t_range, steps, symbols)
    fine = lawson_rk4(eq, state, t_range, 2 * steps, symbols)
    ref = fine + (fine - coarse) / 15.0
    bound = float(np.linalg.norm(fine - coarse) / 15.0 / np.linalg.norm(ref))
    return ref, bound, time.perf_counter() - start


def rel_l2(u, ref) -> float:
    return float(np.linalg.norm(u - ref) / np.linalg.norm(ref))


def sample_fourier(ref: np.ndarray, length, n: int) -> np.ndarray:
    """Values at the cell centres of an n-point grid of a field given on a finer periodic
    grid: its trigonometric interpolant (Nyquist mode dropped) evaluated exactly."""
    out = ref
    for axis, L in enumerate(length):
        N = out.shape[axis]
        if N == n:
            continue
        k = 2 * np.pi * np.fft.fftfreq(N, d=L / N)
        x0 = 0.5 * L / N
        c = np.moveaxis(fft.fft(out, axis=axis), axis, -1) * np.exp(-1j * k * x0) / N
        if N % 2 == 0:
            c[..., N // 2] = 0.0
        x = (np.arange(n) + 0.5) * L / n
        vals = c @ np.exp(1j * np.outer(x, k)).T
        out = np.moveaxis(vals, -1, axis)
    return out


# timing helpers ----------------------------------------------------------------------------------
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


def run_etdrk4(
    scene: Scene, state, tol, symbols, repeats, fixed_dt=None, method=DEFAULT, workers=1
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
            method=method,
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


# Dedalus 3 (optional competitor, comparison 2) --------------------------------------------------
DEDALUS_SCENES = ("a", "c")
"""The generic scenes Dedalus is run on (issue 12); not the granular (b)."""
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
        d1, d2 = (_constant_part(f, scene.t_range) for f in (eq.d1, eq.d2))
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
                f"err {_f(err, '{:.2e}')}"
            )
            if err is not None and previous is not None and err > previous / 1.4:
                break
            previous = err
    return points


# the benchmark -----------------------------------------------------------------------------------
def stable_dt(scene: Scene, n: int) -> float:
    """Explicit-Euler stability estimate 2/|λ|max of the stencil system."""
    dx = scene.length[0] / n
    lam = abs(scene.eq.d) * 4 / dx**2
    if len(scene.length) == 2:
        d1 = abs(tdgl.core.base.coefficient(scene.eq.d1, scene.t_range[0]))
        d2 = abs(tdgl.core.base.coefficient(scene.eq.d2, scene.t_range[0]))
        lam += d1 * 4 / dx**2 + d2 / dx**2
    return 2.0 / lam


def bench_scene(
    scene: Scene, quick: bool, log, dedalus_cap: float | None = None
) -> dict[str, Any]:
    points: list[Point] = []
    rep = 1 if quick else 3
    cap = 8.0 if quick else 45.0  # largest estimated wall time of one py-pde run (s)
    state = scene.state()
    T = scene.t_range[1] - scene.t_range[0]

    # references -------------------------------------------------------------------------------
    ref_steps = 400 if quick else 1600
    if len(scene.length) == 1:  # 1D steps are cheap: 16x more (the Lawson reference's
        ref_steps *= 16  # stiff-mode error needs it; 1600 steps left 4e-5 on (a))
    ref1, bound1, tref1 = reference(scene.eq, state, scene.t_range, ref_steps, "stencil")
    log(f"[{scene.key}] stencil reference: bound {bound1:.1e} ({tref1:.1f}s)")
    ref_state = scene.state(scene.ref_n)
    ref2, bound2, tref2 = reference(scene.eq, ref_state, scene.t_range, ref_steps, "spectral")
    ref2_n = sample_fourier(ref2, scene.length, scene.n)
    log(f"[{scene.key}] spectral reference on {scene.ref_n}: bound {bound2:.1e} ({tref2:.1f}s)")
    # the spatial error of the reference: the same on 2/3 of the points
    ref2b, _, _ = reference(
        scene.eq, scene.state(scene.ref_n * 2 // 3), scene.t_range, ref_steps, "spectral"
    )
    spatial = rel_l2(sample_fourier(ref2b, scene.length, scene.n), ref2_n)
    log(
        f"[{scene.key}] spectral reference: grid {scene.ref_n} vs {scene.ref_n * 2 // 3}: "
        f"{spatial:.1e}"
    )

    def both_errors(data):
        return rel_l2(data, ref1), rel_l2(data, ref2_n)

    # comparison (1): our schemes on the stencil system ---------------------------------------
    tols = (1e-4, 1e-6, 1e-8) if quick else (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)
    etd_first = None
    for method, tol in itertools.product(OURS[scene.key], tols):
        if etd_first is None:
            start = time.perf_counter()
            run_etdrk4(scene, state, tol, "stencil", 1)
            etd_first = time.perf_counter() - start
        sec, data, info = run_etdrk4(scene, state, tol, "stencil", rep, method=method)
        e1, e2 = both_errors(data)
        points.append(
            Point(
                scene.key,
                1,
                f"{method} (stencil)",
                f"tol={tol:.0e}",
                scene.n,
                sec,
                0.0,
                e1,
                info.get("steps"),
                f"{info['transforms'] / max(1, info['steps']):.1f} FFTs per step",
            )
        )
        points.append(
            Point(
                scene.key,
                2,
                f"{method} (stencil)",
                f"tol={tol:.0e}",
                scene.n,
                sec,
                0.0,
                e2,
                info.get("steps"),
            )
        )
        log(f"[{scene.key}] {method} stencil tol={tol:.0e}: {sec:.3f}s err {e1:.2e}")

    # comparison (1): py-pde solvers on the same grid ------------------------------------------
    dts = stable_dt(scene, scene.n)
    configs: list[tuple[str, str, dict[str, Any]]] = []
    rk_tols = (1e-5, 1e-7) if quick else (1e-4, 1e-6, 1e-8)
    for tol in rk_tols:
        configs.append(
            ("runge-kutta", f"tol={tol:.0e}", dict(adaptive=True, tolerance=tol, dt=1e-3))
        )
    for f in (0.8,) if quick else (0.8, 0.2):
        configs.append(("euler", f"dt={f * dts:.2g}", dict(adaptive=False, dt=f * dts)))
    for f in (0.4,):
        configs.append(("implicit", f"dt={f * dts:.2g}", dict(dt=f * dts, maxerror=1e-10)))
        configs.append(("crank-nicolson", f"dt={f * dts:.2g}", dict(dt=f * dts, maxerror=1e-10)))
    for name, setting, kwargs in configs:
        try:
            run = PyPDERun(scene, state, name, **kwargs)
            if not kwargs.get("adaptive", False):
                est = probe_cost(run, 0.02)
                if est > cap:
                    points.append(
                        Point(
                            scene.key,
                            1,
                            name,
                            setting,
                            scene.n,
                            None,
                            run.compile_s,
                            None,
                            None,
                            f"skipped: estimated {est:.0f}s > cap {cap:.0f}s",
                        )
                    )
                    log(f"[{scene.key}] {name} {setting}: skipped (est. {est:.0f}s)")
                    continue
            sec, data, steps = run.run(rep if kwargs.get("adaptive") else 1)
            if not np.all(np.isfinite(data)):
                raise FloatingPointError("non-finite result")
            e1, e2 = both_errors(data)
            points.append(
                Point(scene.key, 1, name, setting, scene.n, sec, run.compile_s, e1, steps)
            )
            points.append(
                Point(scene.key, 2, name, setting, scene.n, sec, run.compile_s, e2, steps)
            )
            log(
                f"[{scene.key}] {name} {setting}: {sec:.3f}s (compile {run.compile_s:.1f}s) "
                f"err {e1:.2e}"
            )
        except Exception as err:
            points.append(
                Point(
                    scene.key,
                    1,
                    name,
                    setting,
                    scene.n,
                    None,
                    0.0,
                    None,
                    None,
                    f"failed: {type(err).__name__}: {str(err)[:80]}",
                )
            )
            log(f"[{scene.key}] {name} {setting}: failed {type(err).__name__}: {err}")

    # scipy: one compiled rhs, all tolerances
    try:
        run = PyPDERun(scene, state, "scipy", method="DOP853", rtol=1e-3, atol=1e-6, dt=None)
        for rtol in (1e-5, 1e-8) if quick else (1e-4, 1e-7, 1e-10):
            run.solver.solver_params.update(rtol=rtol, atol=rtol * 1e-2)
            start = time.perf_counter()
            sec, data, steps = run.run(1)
            e1, e2 = both_errors(data)
            points.append(
                Point(
                    scene.key,
                    1,
                    "scipy DOP853",
                    f"rtol={rtol:.0e}",
                    scene.n,
                    sec,
                    run.compile_s,
                    e1,
                    steps,
                    "steps = rhs evaluations",
                )
            )
            points.append(
                Point(
                    scene.key,
                    2,
                    "scipy DOP853",
                    f"rtol={rtol:.0e}",
                    scene.n,
                    sec,
                    run.compile_s,
                    e2,
                    steps,
                )
            )
            log(f"[{scene.key}] scipy rtol={rtol:.0e}: {sec:.3f}s err {e1:.2e}")
            if sec > cap:
                break
    except Exception as err:
        points.append(
            Point(
                scene.key,
                1,
                "scipy DOP853",
                "",
                scene.n,
                None,
                0.0,
                None,
                None,
                f"failed: {type(err).__name__}: {str(err)[:80]}",
            )
        )

    # comparison (2): frontier over grid sizes ----------------------------------------------
    for n in scene.grids:
        st = scene.state(n)
        ref_n = sample_fourier(ref2, scene.length, n)
        for tol in (1e-5, 1e-8) if quick else (1e-4, 1e-6, 1e-8):
            sec, data, info = run_etdrk4(scene, st, tol, "spectral", rep)
            err = rel_l2(data, ref_n)
            points.append(
                Point(
                    scene.key,
                    2,
                    "etdrk4 (spectral, default)",
                    f"tol={tol:.0e}",
                    n,
                    sec,
                    0.0,
                    err,
                    info.get("steps"),
                )
            )
            log(f"[{scene.key}] etdrk4 spectral n={n} tol={tol:.0e}: {sec:.3f}s err {err:.2e}")
        if n == scene.n:
            continue
        for tol in (1e-6,):
            try:
                run = PyPDERun(scene, st, "runge-kutta", adaptive=True, tolerance=tol, dt=1e-3)
                sec, data, steps = run.run(1)
                err = rel_l2(data, ref_n)
                points.append(
                    Point(
                        scene.key,
                        2,
                        "runge-kutta",
                        f"tol={tol:.0e}",
                        n,
                        sec,
                        run.compile_s,
                        err,
                        steps,
                    )
                )
                log(f"[{scene.key}] runge-kutta n={n} tol={tol:.0e}: {sec:.3f}s err {err:.2e}")
            except Exception as err:
                points.append(
                    Point(
                        scene.key,
                        2,
                        "runge-kutta",
                        f"tol={tol:.0e}",
                        n,
                        None,
                        0.0,
                        None,
                        None,
                        f"failed: {type(err).__name__}",
                    )
                )

    points += bench_dedalus(scene, ref2, quick, log, dedalus_cap)

    # each scheme (spectral) on the scene grid: its step against its FFTs
    fft_ratio = {method: fft_time_ratio(scene, state, rep, method) for method in OURS[scene.key]}
    log(f"[{scene.key}] FFT ratio {fft_ratio}")
    return {
        "points": points,
        "ref_bound_stencil": bound1,
        "ref_bound_spectral": bound2,
        "ref_spatial": spatial,
        "ref_seconds": tref1 + tref2,
        "etd_first_call": etd_first,
        "fft": fft_ratio,
        "t_range": scene.t_range,
        "T": T,
    }


def fft_time_ratio(scene: Scene, state, rep: int, method: str = DEFAULT) -> dict[str, float]:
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


# targets -----------------------------------------------------------------------------------------
def time_at(
    points: list[Point], solver_prefix: str, comparison: int, target: float, n: int | None = None
) -> tuple[float | None, str]:
    """Wall time to reach ``target`` error: log-log interpolation between measured points."""
    pts = [
        (p.error, p.seconds)
        for p in points
        if p.comparison == comparison
        and p.solver.startswith(solver_prefix)
        and p.seconds
        and p.error
        and (n is None or p.n == n)
    ]
    if not pts:
        return None, "no data"
    pts.sort()
    ok = [(e, s) for e, s in pts if e <= target]
    if not ok:
        # extrapolate from the two most accurate points
        (e0, s0), (e1, s1) = pts[0], pts[1] if len(pts) > 1 else pts[0]
        if e1 == e0 or len(pts) < 2:
            return None, f"not reached (best {e0:.1e})"
        slope = math.log(s1 / s0) / math.log(e1 / e0)
        if slope >= 0 or slope < -4 or comparison == 2:  # a plateau: not reachable
            return None, f"not reached (best {e0:.1e})"
        return s0 * (target / e0) ** slope, f"extrapolated from {e0:.1e}"
    cheapest = min(s for _, s in ok)
    worse = [(e, s) for e, s in pts if e > target and s < cheapest]
    if worse:
        e_hi, s_hi = min(worse, key=lambda p: p[0])
        e_lo, s_lo = min(((e, s) for e, s in ok if s == cheapest))
        if e_hi > e_lo:
            w = math.log(target / e_lo) / math.log(e_hi / e_lo)
            return math.exp(math.log(s_lo) + w * math.log(s_hi / s_lo)), "interpolated"
    return cheapest, "measured"


def error_at(points: list[Point], solver_prefix: str, seconds: float) -> float | None:
    """The best error a solver reaches within ``seconds`` (comparison 2, any grid)."""
    errs = [
        p.error
        for p in points
        if p.comparison == 2
        and p.solver.startswith(solver_prefix)
        and p.seconds
        and p.error
        and p.seconds <= seconds
    ]
    return min(errs) if errs else None


# cold start --------------------------------------------------------------------------------------
COLD = r"""
import time, sys, warnings
warnings.filterwarnings("ignore")
t0 = time.perf_counter()
sys.path.insert(0, {root!r})
import numpy as np, pde, tdgl
from benchmarks import work_precision as wp
t1 = time.perf_counter()
scene = wp.make_scenes({quick})[{key!r}]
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


# real against complex arithmetic -----------------------------------------------------------------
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


# FFT backends and threads -----------------------------------------------------------------------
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


# coefficient sweeps ------------------------------------------------------------------------------
def coefficient_speed() -> list[tuple[str, float]]:
    from coefficients import GranularShear

    from .coefficients_speed import median_time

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


# output ------------------------------------------------------------------------------------------
def plot(results: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(results)
    fig, axes = plt.subplots(2, len(keys), figsize=(4.2 * len(keys), 7.2), squeeze=False)
    markers = {
        "etdrk4": "o",
        "etd35": "h",
        "runge-kutta": "s",
        "euler": "v",
        "implicit": "^",
        "crank-nicolson": "D",
        "scipy": "P",
        "dedalus": "*",
    }
    for col, key in enumerate(keys):
        pts = results[key]["points"]
        for row, comp in enumerate((1, 2)):
            ax = axes[row][col]
            labels = sorted({(p.solver, p.n) for p in pts if p.comparison == comp})
            for solver, n in labels:
                sel = [
                    (p.seconds, p.error)
                    for p in pts
                    if p.comparison == comp
                    and p.solver == solver
                    and p.n == n
                    and p.seconds
                    and p.error
                ]
                if not sel:
                    continue
                sel.sort(key=lambda x: x[1])
                s, e = zip(*sel, strict=True)
                mk = next((m for k, m in markers.items() if solver.startswith(k)), "x")
                ax.loglog(e, s, marker=mk, ms=4, lw=1, label=f"{solver} n={n}")
            ax.axvline(1e-6, color="grey", lw=0.5, ls=":")
            ax.set_xlabel("relative L2 error at final time")
            ax.set_ylabel("wall time [s]")
            ax.set_title(f"({key}) comparison ({comp})", fontsize=9)
            ax.legend(fontsize=5)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small grids, few points (CI)")
    parser.add_argument("--scenes", default="abcd")
    parser.add_argument("--no-docs", action="store_true", help="write no tables or figures")
    parser.add_argument(
        "--out",
        default=None,
        help="where the table and figure go (default: docs/ for a full run, ./benchmark-out "
        "for --quick, so that a quick run never overwrites tracked files)",
    )
    parser.add_argument("--json", default=None, help="also dump the results here")
    parser.add_argument(
        "--dedalus-cap",
        type=float,
        default=None,
        help="largest predicted wall time of one Dedalus run, s (default: py-pde's cap, 45 s; "
        "8 s with --quick); in (c), Dedalus's first run below 1e-6 is estimated at dt = 0.0125 "
        "on 256², about 2 min: it needs a cap of about 150",
    )
    args = parser.parse_args()
    begin = time.perf_counter()

    def log(msg):
        print(f"{time.perf_counter() - begin:7.1f}s {msg}", flush=True)

    scenes = make_scenes(args.quick)
    results = {}
    for key in args.scenes:
        results[key] = bench_scene(scenes[key], args.quick, log, args.dedalus_cap)
    summary = summarise(results, scenes)
    for line in summary["lines"]:
        log(line)
    cold = cold_start("c" if "c" in args.scenes else args.scenes[0], args.quick)
    log(f"cold start: {cold}")
    coeff = coefficient_speed()
    log(f"coefficients: {coeff}")
    arithmetic = real_vs_complex(args.quick)
    log(f"real vs complex arithmetic: {arithmetic}")
    backends = backends_and_threads(scenes, [k for k in "ad" if k in args.scenes], args.quick)
    log(f"FFT backends and threads: {backends}")
    total = time.perf_counter() - begin
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(
            json.dumps(
                {
                    k: {**v, "points": [dataclasses.asdict(p) for p in v["points"]]}
                    for k, v in results.items()
                },
                default=str,
                indent=1,
            )
        )
    if not args.no_docs:
        suffix = "_quick" if args.quick else ""
        docs = output_dir(args.out, args.quick)
        fig = docs / "figures" / f"work_precision{suffix}.png"
        fig.parent.mkdir(parents=True, exist_ok=True)
        plot(results, fig)
        text = markdown(
            results, scenes, summary, cold, coeff, arithmetic, backends, total, args.quick, fig
        )
        out = docs / f"benchmarks_work_precision_generated{suffix}.md"
        out.write_text(text)
        log(f"wrote {out} and {fig}")
    log(f"total {total:.0f}s")


def summarise(results, scenes) -> dict[str, Any]:
    lines, rows = [], []
    for key, res in results.items():
        pts = res["points"]
        t_etd, how_etd = time_at(pts, f"{DEFAULT} (stencil)", 1, 1e-6)
        ours = {m: time_at(pts, f"{m} (stencil)", 1, 1e-6) for m in OURS[key]}
        best, best_name, best_how = None, None, ""
        for name in ("runge-kutta", "euler", "implicit", "crank-nicolson", "scipy"):
            t, how = time_at(pts, name, 1, 1e-6)
            if t is not None and (best is None or t < best):
                best, best_name, best_how = t, name, how
        ratio = best / t_etd if (best and t_etd) else None
        ratios = {m: best / t if (best and t) else None for m, (t, _) in ours.items()}
        # comparison 2: the error each reaches in the wall time of ETDRK4 (default) at 1e-6
        t2, _ = time_at(pts, "etdrk4 (spectral", 2, 1e-6, n=None)
        e_etd = error_at(pts, "etdrk4 (spectral", t2 * 1.05) if t2 else None
        e_rk = error_at(pts, "runge-kutta", t2 * 1.05) if t2 else None
        budget_rk = max(
            (
                p.seconds
                for p in pts
                if p.comparison == 2 and p.solver == "runge-kutta" and p.seconds
            ),
            default=None,
        )
        e_rk_best = error_at(pts, "runge-kutta", budget_rk) if budget_rk else None
        e_etd_rk = error_at(pts, "etdrk4 (spectral", budget_rk) if budget_rk else None
        rows.append(
            dict(
                scene=key,
                t_etd=t_etd,
                how_etd=how_etd,
                best=best_name,
                t_best=best,
                how_best=best_how,
                ratio=ratio,
                t2=t2,
                e_etd=e_etd,
                e_rk=e_rk,
                budget_rk=budget_rk,
                e_rk_best=e_rk_best,
                e_etd_rk=e_etd_rk,
                ours=ours,
                ratios=ratios,
            )
        )
        lines.append(
            f"({key}) at 1e-6: {', '.join(f'{m} {t} ({h})' for m, (t, h) in ours.items())}; "
            f"best py-pde {best_name} {best} ({best_how}); ratios {ratios}"
        )
    dedalus = dedalus_rows(results)
    for r in dedalus:
        lines.append(
            f"({r['scene']}) at {r['target']:.0e}, comparison (2): etdrk4 {_f(r['t_etd'])} "
            f"({r['how_etd']}); dedalus {r['scheme']} {_f(r['t_ded'])} ({r['how_ded']}); "
            f"speed-up {_f(r['ratio'], '{:.1f}×')}"
        )
    return {"lines": lines, "rows": rows, "dedalus": dedalus}


def dedalus_rows(results) -> list[dict[str, Any]]:
    """ETDRK4 (spectral) against each Dedalus scheme: time to 1e-4 and 1e-6, comparison (2)."""
    rows = []
    for key, res in results.items():
        if key not in DEDALUS_SCENES:
            continue
        pts = res["points"]
        missing = any(p.solver == "dedalus" and p.note == "not installed" for p in pts)
        for target in (1e-4, 1e-6):
            t_etd, how_etd = time_at(pts, "etdrk4 (spectral", 2, target)
            for scheme in DEDALUS_SCHEMES:
                name = f"dedalus {scheme}"
                t_ded, how_ded = (
                    (None, "not installed") if missing else time_at(pts, name, 2, target)
                )
                builds = [p.compile_s for p in pts if p.solver == name]
                rows.append(
                    dict(
                        scene=key,
                        target=target,
                        scheme=scheme,
                        t_etd=t_etd,
                        how_etd=how_etd,
                        t_ded=t_ded,
                        how_ded=how_ded,
                        ratio=t_ded / t_etd if (t_ded and t_etd) else None,
                        build=(min(builds), max(builds)) if builds else None,
                    )
                )
    return rows


def _f(x, fmt="{:.3g}"):
    return "—" if x is None else fmt.format(x)


SPEED_TARGETS = {"a": 10.0, "b": 5.0, "c": 1.5, "d": 1.5}
"""Issues 12 and 21: speed-up over py-pde's best built-in at 1e-6, comparison (1), per scene
((a) is the stiff 1D cubic–quintic target, stated for ≥ 2000 points; (d) the mildly stiff 2D
complex one of issue 21)."""
OURS = {
    "a": ("etdrk4", "etd35"),
    "b": ("etdrk4", "etd35"),
    "c": ("etdrk4", "etd35", "lawson8"),
    "d": ("etdrk4", "etd35", "dop853", "lawson8"),
}
"""Our schemes in comparison (1), per scene: the explicit ones only where the problem is mildly
stiff (DOP853 needs 30 s per run at (a)'s 2048 points: benchmarks/method_choice.py)."""
SCHEME_LABELS = {"etdrk4": "ETDRK4", "etd35": "ETD(3,5)", "dop853": "DOP853", "lawson8": "Lawson8"}
FFTS_PER_STEP_TARGET, STEP_FFT_RATIO_TARGET = 10.0, 1.5
"""Issue 12: FFTs per accepted step, and step time over the time of those FFTs (at 256²)."""


def _seconds(t: float | None, how: str) -> str:
    """A time read off the points, with how it was read ("—" alone where there is none)."""
    return f"— ({how})" if t is None else f"{t:.3g} s ({how})"


def dedalus_table(w, rows: list[dict[str, Any]]) -> None:
    """The table "ETDRK4 vs Dedalus 3, continuous problem" (rows of :func:`dedalus_rows`)."""
    w("ETDRK4 vs Dedalus 3, continuous problem (comparison (2), any grid):\n")
    w(
        "| scene | error | ETDRK4 (spectral) time | Dedalus scheme | Dedalus time | speed-up | "
        "Dedalus build + factorisation [s] |"
    )
    w("|---|---|---|---|---|---|---|")
    for r in rows:
        build = "—" if r["build"] is None else f"{r['build'][0]:.2f}–{r['build'][1]:.2f}"
        w(
            f"| ({r['scene']}) | {r['target']:.0e} | {_seconds(r['t_etd'], r['how_etd'])} | "
            f"{r['scheme']} | {_seconds(r['t_ded'], r['how_ded'])} | "
            f"{_f(r['ratio'], '{:.1f}×')} | {build} |"
        )
    w("")


def markdown(
    results, scenes, summary, cold, coeff, arithmetic, backends, total, quick, fig
) -> str:
    out = []
    w = out.append
    w(f"<!-- generated by benchmarks/work_precision.py{' --quick' if quick else ''} -->")
    w(f"Machine: {machine()}. Script wall time {total:.0f} s.\n")
    w("### Scenes\n")
    for key, res in results.items():
        s = scenes[key]
        w(
            f"- ({key}) {s.title}: grid {s.n}^{len(s.length)} on L = {s.length}, "
            f"τ ∈ [{s.t_range[0]:.6g}, {s.t_range[1]:.6g}]; {s.eq.expression}. References: "
            f"stencil system bound {res['ref_bound_stencil']:.1e}; continuous problem on "
            f"{s.ref_n}^{len(s.length)} points, time bound {res['ref_bound_spectral']:.1e}, "
            f"spatial (vs 2/3 of the points) {res['ref_spatial']:.1e}."
        )
    w("")
    w(f"![work-precision](figures/{fig.name})\n")
    w("### Targets (one run, side by side)\n")
    w(
        "| scene | best py-pde built-in | its time at 1e-6 | our scheme | its time at 1e-6, "
        "comparison (1) | speed-up | target |"
    )
    w("|---|---|---|---|---|---|---|")
    for r in summary["rows"]:
        target = SPEED_TARGETS[r["scene"]]
        for method, (t, how) in r["ours"].items():
            ratio = r["ratios"][method]
            verdict = "met" if ratio and ratio >= target else "MISSED"
            w(
                f"| ({r['scene']}) | {r['best']} | {_f(r['t_best'])} s ({r['how_best']}) | "
                f"{SCHEME_LABELS[method]}{' (default)' if method == DEFAULT else ''} | "
                f"{_f(t)} s ({how}) | {_f(ratio, '{:.1f}×')} | ≥{target:g}× {verdict} |"
            )
    w("")
    w("Comparison (2), the continuous problem: the error each reaches in the same wall time.\n")
    w("| scene | wall time | ETDRK4 (spectral) best error | py-pde RK best error (any grid) |")
    w("|---|---|---|---|")
    for r in summary["rows"]:
        w(
            f"| ({r['scene']}) | {_f(r['t2'])} s (ETDRK4 at 1e-6) | {_f(r['e_etd'], '{:.1e}')} |"
            f" {_f(r['e_rk'], '{:.1e}')} |"
        )
        w(
            f"| ({r['scene']}) | {_f(r['budget_rk'])} s (slowest RK run) | "
            f"{_f(r['e_etd_rk'], '{:.1e}')} | {_f(r['e_rk_best'], '{:.1e}')} |"
        )
    w("")
    if summary["dedalus"]:
        dedalus_table(w, summary["dedalus"])
    w(
        "Time per step of each scheme against the FFTs it does (spectral symbols, tolerance "
        f"1e-6, FFTs by {transforms.backend_name()}, timed alone right after each run):\n"
    )
    w(
        f"Targets: ≤ {FFTS_PER_STEP_TARGET:g} FFTs per step, step time ≤ "
        f"{STEP_FFT_RATIO_TARGET:g}× the FFTs' time (at 256²).\n"
    )
    w(
        "| scene | scheme | grid | arithmetic | FFTs per step | ms per step | ms per FFT | "
        "step / FFT time |"
    )
    w("|---|---|---|---|---|---|---|---|")
    for key, res in results.items():
        for method, f in res["fft"].items():
            w(
                f"| ({key}) | {method} | {scenes[key].n} | {f['arithmetic']} | "
                f"{f['ffts_per_step']:.1f} | {f['step_ms']:.3g} | {f['fft_ms']:.3g} | "
                f"{f['ratio']:.2f} |"
            )
    w("")
    if backends:
        w(
            "FFT backends and threads in the solver (ETDRK4, stencil symbols, tolerance 1e-6, "
            "warm, the configurations alternated round by round, median of the rounds):\n"
        )
        w("| scene | backend | FFT threads | wall [s] | speed-up vs scipy, 1 thread |")
        w("|---|---|---|---|---|")
        for row in backends:
            w(
                f"| ({row['scene']}) | {row['backend']} | {row['workers']} | "
                f"{row['seconds']:.3g} | {row['speed-up']:.2f}× |"
            )
        w("")
    w(
        f"Real against complex arithmetic (real Ginzburg–Landau, {arithmetic['n']}², τ = 0…10, "
        "tolerance 1e-6, runs alternated, warm, median):\n"
    )
    w("| arithmetic | wall [s] | steps | max abs(Im A) |")
    w("|---|---|---|---|")
    for key in ("auto", "complex"):
        v = arithmetic[key]
        w(f"| {v['arithmetic']} | {v['seconds']:.3g} | {v['steps']} | {v['max_imag']:.1e} |")
    w(f"\nSpeed-up of the real mode: {arithmetic['speed-up']:.2f}×.")
    w("")
    ckey = "c" if "c" in results else next(iter(results))
    w(f"Cold start (fresh interpreter, scene ({ckey}); seconds):\n")
    w("| job | import | scene set-up | solver set-up / compile | first step | total |")
    w("|---|---|---|---|---|---|")
    for which, v in cold.items():
        if "error" in v:
            w(f"| {which} | failed: {v['error'][:60]} | | | | |")
            continue
        w(
            f"| {which} | {v['import']:.2f} | {v['scene set-up']:.2f} | "
            f"{v['solver set-up']:.2f} | {v['first step']:.2f} | {v['total']:.2f} |"
        )
    w("")
    w("Coefficient sweeps:\n")
    w("| sweep | points per second |")
    w("|---|---|")
    for label, rate in coeff:
        w(f"| {label} | {rate:.3g} |")
    w("")
    w("### All points\n")
    w(
        "| scene | cmp | solver | setting | n | wall [s] | compile [s] | steps | rel. L2 error "
        "| note |"
    )
    w("|---|---|---|---|---|---|---|---|---|---|")
    for res in results.values():
        for p in res["points"]:
            w(
                f"| ({p.scene}) | {p.comparison} | {p.solver} | {p.setting} | {p.n} | "
                f"{_f(p.seconds)} | {_f(p.compile_s, '{:.1f}')} | {_f(p.steps, '{}')} | "
                f"{_f(p.error, '{:.2e}')} | {p.note} |"
            )
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
