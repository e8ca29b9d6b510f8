"""The registered schemes and ``scheme="auto"`` on the same Fourier system.

Every scheme advances the same semi-discrete system (``tdgl.solve(..., scheme=...)``: same
symbols, FFTs and arithmetic), so the comparison isolates the time integrator, and shows
whether the default, "auto" (:mod:`tdgl.core.stepping.choice`), takes the faster of the fixed
schemes. For each scene and grid the script times every scheme at several tolerances (warm
JIT, median of 3, one repeat above 3 s) and
measures the relative L2 error at the final time against a reference by ETDRK4 at tolerance
1e-12, itself checked against DOP853 at 1e-12 (the two must agree far below the errors
measured; the agreement is printed). The time of each method at equal error is interpolated
log-log.

Scenes: (a) 1D real cubic–quintic ``LayeringTDGL(1, 1, 1, γ=−1, ε=1)`` on L = 100, τ ∈ [0, 50],
noise 0.05; (c) 2D ``HybridTDGL(σ=1+0.3i, d=1, β=1, γ=−1, ε=1, d1=0.8, d2=0.3)`` on 64×64,
τ ∈ [0, 10], noise 0.01 (the work-precision scenes, shorter). Then the four work-precision
scenes themselves (:mod:`benchmarks.work_precision.scenes`, full size, py-pde's stencil
system, tolerance 1e-6): "auto", ETDRK4 and Lawson8 interleaved run by run, warm, median of
3, with what "auto" chose.

Run: ``python -m benchmarks.method_choice [--quick] [--out DIR] [--methods etdrk4,lawson8]``;
a full run writes ``docs/method_choice_generated.md``, ``--quick`` (fewer grids) writes into
``./benchmark-out``; ``--methods`` leaves out fixed schemes (etdrk4 and lawson8, the ones
"auto" chooses among, are always timed).
"""

from __future__ import annotations

import argparse
import itertools
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
import pde

import tdgl
from tdgl.core.spectral import SpectralProblem
from tdgl.core.stepping.dop853 import stable_step

from .report import machine, output_dir

TOLERANCES = (1e-4, 1e-6, 1e-8)
REFERENCE_TOLERANCE = 1e-12
D1, D2 = 0.8, 0.3
"""The constant ξ-coefficients of scene (c)."""
METHODS = ("etdrk4", "dop853", "etd35", "lawson8")
"""The fixed schemes compared (the registry's, :mod:`tdgl.core.stepping`); ratios are to the
first."""
FIXED = ("etdrk4", "lawson8")
"""The fixed schemes "auto" chooses among."""
BUDGET = 25.0
"""Seconds: a method whose run at one tolerance took longer is not run at tighter ones."""


def scenes(quick: bool) -> list[tuple[str, Any, pde.ScalarField, float]]:
    """(label, equation, initial state, τ_end) of every scene and grid."""
    rng = np.random.default_rng(12)
    out = []
    for n in (128, 512) if quick else (128, 512, 2048):
        grid = pde.CartesianGrid([[0, 100.0]], [n], periodic=True)
        eq = tdgl.LayeringTDGL(1.0, 1.0, 1.0, gamma=-1.0, eps=1.0)
        state = pde.ScalarField(grid, 0.05 * rng.normal(size=n), dtype=complex)
        out.append((f"(a) 1D, {n} points", eq, state, 50.0))
    for n in (32, 64) if quick else (32, 64, 128, 256):
        grid = pde.CartesianGrid([[0, 64.0], [0, 64.0]], [n, n], periodic=True)
        eq = tdgl.HybridTDGL(
            sigma=1 + 0.3j, d=1, beta=1, gamma=-1, eps=1, d1=lambda t: D1, d2=lambda t: D2
        )
        noise = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
        out.append((f"(c) 2D, {n}²", eq, pde.ScalarField(grid, 0.01 * noise), 10.0))
    return out


def timed(eq: Any, state: pde.ScalarField, t_end: float, method: str, tol: float):
    """(median wall time, final data, accepted steps, the scheme that ran) of a warm run."""
    times, result, info = [], None, None
    for _ in range(3):
        start = time.perf_counter()
        result, info = tdgl.solve(eq, state, t_end, tolerance=tol, scheme=method, ret_info=True)
        times.append(time.perf_counter() - start)
        if times[-1] > 3.0:
            break
    solver = info["solver"]
    return float(np.median(times)), result.data, int(solver["steps"]), solver["scheme"]


def rel_l2(u: np.ndarray, ref: np.ndarray) -> float:
    return float(np.linalg.norm(u - ref) / np.linalg.norm(ref))


def time_at(points: list[tuple[float, float]], error: float) -> float | None:
    """Log-log interpolated time at ``error`` from (error, time) points (None outside)."""
    pts = sorted(points)
    for (e0, t0), (e1, t1) in itertools.pairwise(pts):
        if e0 <= error <= e1 and e0 > 0 and e1 > e0:
            w = np.log(error / e0) / np.log(e1 / e0)
            return float(np.exp(np.log(t0) + w * np.log(t1 / t0)))
    return None


def bench(
    label: str, eq: Any, state: pde.ScalarField, t_end: float, log, methods: tuple[str, ...]
) -> dict[str, Any]:
    """Every method at every tolerance on one scene and grid; the reference by ETDRK4,
    checked by DOP853 (by Lawson8 where DOP853 is not among ``methods``)."""
    for method in (*methods, "auto"):  # compile and warm
        tdgl.solve(eq, state, 0.05 * t_end, tolerance=1e-6, scheme=method)
    ref = tdgl.solve(eq, state, t_end, tolerance=REFERENCE_TOLERANCE, scheme="etdrk4").data
    checker = "dop853" if "dop853" in methods else "lawson8"
    check = tdgl.solve(eq, state, t_end, tolerance=REFERENCE_TOLERANCE, scheme=checker).data
    grid = state.grid
    problem = SpectralProblem(eq, grid.shape, grid.discretization, "spectral")
    if grid.dim == 2:
        problem.fold_constant_hybrid(D1, D2)
    row: dict[str, Any] = {
        "label": label,
        "reference_check": rel_l2(check, ref),
        "checker": checker,
        "stable_step": stable_step(problem.linear0),
        "runs": [],
    }
    log(f"{label}: references agree to {row['reference_check']:.1e} ({checker})")
    for method in (*methods, "auto"):
        for tol in TOLERANCES:
            wall, data, steps, ran = timed(eq, state, t_end, method, tol)
            run = {"method": method, "tol": tol, "s": wall, "steps": steps, "ran": ran}
            run["error"] = rel_l2(data, ref)
            row["runs"].append(run)
            log(f"  {method} tol {tol:.0e}: {wall:.3f} s, {steps} steps, err {run['error']:.2e}")
            if wall > BUDGET:
                break
    return row


def equal_error(row: dict[str, Any]) -> list[tuple[float, list[float | None]]]:
    """(error, the time of each of :data:`METHODS`) at 1e-5 and 1e-7 (None where a method's
    runs do not span the error)."""
    pts = {m: [(r["error"], r["s"]) for r in row["runs"] if r["method"] == m] for m in METHODS}
    return [(e, [time_at(pts[m], e) for m in METHODS]) for e in (1e-5, 1e-7)]


def work_precision_scenes(log) -> list[dict[str, Any]]:
    """ "auto", ETDRK4 and Lawson8 on the work-precision scenes (full size, stencil system,
    tolerance 1e-6), interleaved run by run, warm: (scene, choice, median time and steps of
    each)."""
    from tdgl.core.solver import SpectralSolver

    from .work_precision.scenes import make_scenes

    rows = []
    for key, scene in make_scenes(False).items():
        state = scene.state()
        t0, t1 = scene.t_range
        infos: dict[str, dict[str, Any]] = {}

        def once(method: str, t_end: float, scene=scene, state=state, t0=t0, infos=infos):
            solver = SpectralSolver(scene.eq, tolerance=1e-6, symbols="stencil",
                                    t_span=(t0, t_end), scheme=method)  # fmt: skip
            stepper = solver.make_stepper(state)
            s = state.copy()
            start = time.perf_counter()
            stepper(s, t0, t_end)
            infos[method] = dict(solver.info)
            return time.perf_counter() - start

        for method in ("auto", *FIXED):
            once(method, t0 + 0.02 * (t1 - t0))
        times: dict[str, list[float]] = {m: [] for m in ("auto", *FIXED)}
        for _ in range(3):
            for method in times:
                times[method].append(once(method, t1))
        row = {
            "scene": f"({key}) {scene.title}",
            "choice": infos["auto"]["scheme_choice"],
            "s": {m: float(np.median(v)) for m, v in times.items()},
            "steps": {m: int(infos[m]["steps"]) for m in times},
        }
        log(f"({key}): {row['s']} {row['choice']}")
        rows.append(row)
    return rows


def markdown(
    rows: list[dict[str, Any]], scenes_wp: list[dict[str, Any]], total: float, quick: bool,
    load: tuple[float, float],
) -> str:  # fmt: skip
    lines = [
        "# The registered schemes on the same Fourier system (generated)",
        "",
        f"Machine: {machine()}. {'Quick' if quick else 'Full'} run, {total:.0f} s, load "
        f"average (1 min) {load[0]:.1f} at the start, {load[1]:.1f} at the end. Written by "
        "`benchmarks/method_choice.py`; the reading is in docs/benchmarks.md. Schemes timed: "
        + ", ".join(sorted({r["method"] for row in rows for r in row["runs"]}))
        + ".",
        "",
        "| scene | method | tolerance | ran | wall [s] | steps | rel. L2 error |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        for r in row["runs"]:
            lines.append(
                f"| {row['label']} | {r['method']} | {r['tol']:.0e} | "
                f"{r['ran']} | {r['s']:.3g} | {r['steps']} | {r['error']:.2e} |"
            )
    lines += [
        "",
        "At equal error (log-log interpolation; — where a method's runs do not span it):",
        "",
        "| scene | DOP853 stable step | references agree | error | "
        + " | ".join(f"{m} [s]" for m in METHODS)
        + " | "
        + " | ".join(f"{m} / etdrk4 time" for m in METHODS[1:])
        + " |",
        "|---|---|---|---|" + "---|" * (2 * len(METHODS) - 1),
    ]
    for row in rows:
        for error, times in equal_error(row):
            te = times[0]
            ratios = [f"{t / te:.2f}" if te and t else "—" for t in times[1:]]
            lines.append(
                f"| {row['label']} | {row['stable_step']:.3g} | "
                f"{row['reference_check']:.1e} ({row['checker']}) | "
                f"{error:.0e} | {' | '.join(_seconds(t) for t in times)} | "
                f"{' | '.join(ratios)} |"
            )
    lines += [
        "",
        '"auto" at each tolerance: the scheme it ran (bitwise that scheme\'s result), its time, '
        "and the time of the scheme it ran against the faster of ETDRK4 and Lawson8 at the "
        "same tolerance:",
        "",
        "| scene | tolerance | auto ran | auto [s] | etdrk4 [s] | lawson8 [s] | "
        "chosen / best fixed | auto / best fixed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        for tol in TOLERANCES:
            t = {r["method"]: r for r in row["runs"] if r["tol"] == tol}
            if not all(m in t for m in ("auto", *FIXED)):
                continue
            best = min(t[m]["s"] for m in FIXED)
            ran = t["auto"]["ran"]
            lines.append(
                f"| {row['label']} | {tol:.0e} | {ran} | {t['auto']['s']:.3g} | "
                f"{t['etdrk4']['s']:.3g} | {t['lawson8']['s']:.3g} | "
                f"{t[ran]['s'] / best:.2f} | {t['auto']['s'] / best:.2f} |"
            )
    if scenes_wp:
        lines += [
            "",
            "The work-precision scenes (full size, py-pde's stencil system, tolerance 1e-6; "
            "interleaved, warm, median of 3):",
            "",
            "| scene | auto chose | auto [s] | etdrk4 [s] | lawson8 [s] | steps auto / etdrk4 / "
            "lawson8 | auto / best fixed |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in scenes_wp:
            t, n = r["s"], r["steps"]
            best = min(t[m] for m in FIXED)
            lines.append(
                f"| {r['scene']} | {r['choice']} | {t['auto']:.3g} | {t['etdrk4']:.3g} | "
                f"{t['lawson8']:.3g} | {n['auto']} / {n['etdrk4']} / {n['lawson8']} | "
                f"{t['auto'] / best:.2f} |"
            )
    return "\n".join(lines) + "\n"


def _seconds(value: float | None) -> str:
    return "—" if value is None else f"{value:.3g}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer grids (about a minute)")
    parser.add_argument("--out", type=Path, default=None, help="where the table goes")
    parser.add_argument(
        "--methods",
        default=",".join(METHODS),
        help="the fixed schemes to time, comma-separated (etdrk4 and lawson8 always)",
    )
    args = parser.parse_args()
    out = output_dir(args.out, args.quick)
    print(f"machine: {machine()}", flush=True)
    start, load = time.perf_counter(), os.getloadavg()[0]

    def log(text: str) -> None:
        print(text, flush=True)

    wp = [] if args.quick else work_precision_scenes(log)
    chosen = {*args.methods.split(","), *FIXED}
    methods = tuple(m for m in METHODS if m in chosen)
    rows = [bench(*scene, log=log, methods=methods) for scene in scenes(args.quick)]
    path = out / "method_choice_generated.md"
    loads = (load, os.getloadavg()[0])
    path.write_text(markdown(rows, wp, time.perf_counter() - start, args.quick, loads))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
