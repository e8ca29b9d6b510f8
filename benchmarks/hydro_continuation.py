"""Continuation of the hydrodynamics' steady layered states: cost, convergence and the table.

    .venv/bin/python -m benchmarks.hydro_continuation [--quick] [--out DIR]

At e = 0.99, ε = 0.01, in the box of one closed-form critical wavelength at ν0 = 0.4
(L = 2π/(εq_c) ≈ 1.07·10⁴ particle diameters):

1. the m = 1 branch from its onset to ν0 = 0.6 (:class:`hydro.branches.LayerBranch`) at
   N = 32, 64, 128: wall time, points, steps, Newton iterations, Jacobians, spectra, and the
   fold against N (its convergence);
2. the table of docs/hydro.md: onset, fold, hysteresis range, and the steady states at
   ν0 = 0.36, 0.4, 0.5, 0.6 (solved there exactly, N = 64; "none" where ν0 lies below the
   fold): |Ā|, ν_max, ν_min, θ_min/θ0, the leading eigenvalue, stability;
3. the diagram (``granular-tdgl bifurcation --model hydro``'s computation and figure) for the
   same box, ν0 ∈ [0.3, 0.6], N = 64, and for a box of two wavelengths (m = 1, 2: coarsening).

Writes ``hydro_continuation_generated.md`` and the figures ``figures/hydro_diagram.png``,
``figures/hydro_diagram_two.png`` into docs/ (``--quick``: N = 32 only, into ./benchmark-out).
BLAS threads are pinned to 1 (see benchmarks/hydro_speed.py).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from benchmarks.report import machine, output_dir  # noqa: E402
from coefficients import GranularShear  # noqa: E402
from continuation import Continuation  # noqa: E402
from granular_tdgl.compare.diagram import compute  # noqa: E402
from granular_tdgl.compare.diagram_plot import plot_diagram  # noqa: E402
from granular_tdgl.compare.diagram_request import Request  # noqa: E402
from hydro import LayeringDNS  # noqa: E402
from hydro.branches import LayerBranch  # noqa: E402
from hydro.steady import Setting, SteadyLayers, summarize  # noqa: E402

E, EPS = 0.99, 0.01
TABLE_NU0 = (0.36, 0.4, 0.5, 0.6)


def box() -> float:
    """One closed-form critical wavelength at ν0 = 0.4."""
    return LayeringDNS(GranularShear(e=E, nu0=0.4, eps=EPS), points=8).grid.length


def timed_branch(points: int) -> tuple[list, LayerBranch, float]:
    """The m = 1 branch from onset to ν0 = 0.6 at ``points``, with its wall time."""
    started = time.perf_counter()
    branch = LayerBranch(Setting(E, 0.4, EPS, box(), points=points), "nu0", (0.3, 0.6))
    found = list(branch)
    return found, branch, time.perf_counter() - started


def state_at(branch: LayerBranch, found: list, nu0: float) -> dict | None:
    """The stable steady state at ν0 (Newton from the nearest stable point), or None."""
    stable = [p for p in found if p.stable and not p.event]
    fold = [p.value for p in found if p.event == "fold"]
    if not stable or (fold and nu0 < min(fold)):
        return None
    near = min(stable, key=lambda p: abs(p.value - nu0))
    problem = SteadyLayers(branch.setting, "nu0", near.z)
    start = np.concatenate([near.z, np.zeros(7)])
    point = next(iter(Continuation(problem, start, nu0, bounds=(0.3, 0.6))))
    z = point.u[: 4 * branch.setting.points]
    s = summarize(problem.dns(nu0), z)
    return {"summary": s, "leading": point.leading_eigenvalue, "stable": point.stable}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 32 only, into ./benchmark-out")
    parser.add_argument("--out", default=None, help="output folder (default docs/)")
    args = parser.parse_args()
    out = output_dir(args.out, args.quick)
    figures = out / "figures"
    figures.mkdir(exist_ok=True)
    sizes = (32,) if args.quick else (32, 64, 128)
    lines = [
        "# Continuation of the hydrodynamics' steady layered states (generated)",
        "",
        f"`python -m benchmarks.hydro_continuation` on {machine()}.",
        "",
        f"e = {E}, ε = {EPS}, box L = {box():.6g} particle diameters (one closed-form critical "
        "wavelength at ν0 = 0.4), the m = 1 branch from its onset to ν0 = 0.6.",
        "",
        "| N | wall s | points | steps | rejected | Newton iterations | Jacobians | spectra "
        "| onset ν0 | fold ν0 | fold \\|Ā\\| |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    results = {}
    for n in sizes:
        found, branch, wall = timed_branch(n)
        results[n] = (found, branch)
        st = branch.stats
        fold = next(p for p in found if p.event == "fold")
        lines.append(
            f"| {n} | {wall:.2f} | {len(found)} | {st.steps} | {st.rejected} | "
            f"{st.newton_iterations} | {st.jacobians} | {st.spectra} | {found[0].value:.9f} "
            f"| {fold.value:.12f} | {fold.summary.amplitude:.6f} |"
        )
        print(lines[-1], flush=True)
    n = 64 if 64 in results else sizes[0]
    found, branch = results[n]
    fold = next(p for p in found if p.event == "fold")
    lines += [
        "",
        f"At N = {n}: onset ν0 = {found[0].value:.6f} (subcritical), fold ν0 = "
        f"{fold.value:.6f} at |Ā| = {fold.summary.amplitude:.4g}: hysteresis for "
        f"{fold.value:.6f} < ν0 < {found[0].value:.6f}.",
        "",
        "| ν0 | \\|Ā\\| | ν_max | ν_min | θ_min/θ0 | leading eigenvalue (τ units) | stable |",
        "|---|---|---|---|---|---|---|",
    ]
    for nu0 in TABLE_NU0:
        state = state_at(branch, found, nu0)
        if state is None:
            lines.append(f"| {nu0} | none: below the fold | | | | | |")
            continue
        s = state["summary"]
        lines.append(
            f"| {nu0} | {s.amplitude:.4g} | {s.nu_max:.4f} | {s.nu_min:.4f} | "
            f"{s.theta_min:.4f} | {state['leading'].real:.4g} | {state['stable']} |"
        )
    for name, length, modes in (
        ("hydro_diagram.png", box(), None),
        ("hydro_diagram_two.png", 2 * box(), (1, 2)),
    ):
        points = n if modes is None else 2 * n
        request = Request("nu0", (0.3, 0.6), Setting(E, 0.45, EPS, length, points=points), modes)
        diagram = compute(request, lambda row: None, progress=False)
        plot_diagram(diagram, figures / name)
        lines += ["", f"`{name}`: box L = {length:.6g}, N = {points}:"]
        for branch_name, message in diagram.messages.items():
            rows = diagram.of("hydro", branch_name)
            folds = [r["nu0"] for r in rows if r["event"] == "fold"]
            at = [r for r in rows if not r["event"] and abs(r["nu0"] - 0.4) < 0.01]
            stable = {r["stable"] for r in at}
            lines.append(
                f"- {branch_name}: onset ν0 = {rows[0]['nu0']:.6f}, folds "
                f"{', '.join(f'{f:.6f}' for f in folds) or 'none'}, near ν0 = 0.4 stable "
                f"{sorted(stable)}; {message}"
            )
    (out / "hydro_continuation_generated.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
