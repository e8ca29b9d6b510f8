"""The layering predictions under every closure: which survive a change of g(ν) or transport.

    .venv/bin/python -m benchmarks.closures [--quick] [--out DIR] [--e E ...]

For each closure (g ∈ henderson, scaled-particle, torquato, luding; transport ∈ paper,
garzo-dufty) at ε = 0.01 and e = 0.99, 0.9:

* the long-wave onset: the ν0 where r2 (ap:eq:r2) changes sign, by Brent's method;
* the onset for a fixed box (one closed-form critical wavelength of the paper's closure at
  ν0 = 0.4, L = 2π/(εq_c)): the zero of σ(2π/L) of the DNS's 4×4 block
  (:func:`hydro.branches.onsets`);
* the reduced β and εγ (:func:`hydro.tdgl_coefficients`, fifth order, at the closed-form q_c)
  at ν0 = 0.4 and 0.5, and where β changes sign along ν0 (Brent's method on samples);
* the DNS end state at ν0 = 0.4 (N = 64, run to the steady state without the ν_max stop):
  ν_max, ν_min, θ_min/θ0, and whether it lies inside g's range;
* the branch of one-layer states in the fixed box (:class:`hydro.LayerBranch`, N = 64, ν0
  from 0.2 to 0.6): its onset, fold and hysteresis range, Hopf points, and why it ended if not
  at the bound (at N = 32 the branches of Garzó & Dufty's closure end, unstable, in Hopf points
  and at g's pole, where at N = 64, and at N = 128 for Luding's g at e = 0.99, they stay
  stable: the dense, cold layer needs the resolution).

Writes ``closures_generated.md`` into docs/ (``--quick``: e = 0.99 only, N = 32, into
./benchmark-out). BLAS threads are pinned to 1.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

from benchmarks.report import machine, output_dir  # noqa: E402
from coefficients import RADIAL_DISTRIBUTIONS, TRANSPORTS, Closure, GranularShear  # noqa: E402
from hydro import LayeringDNS, tdgl_coefficients  # noqa: E402
from hydro.branches import LayerBranch, onsets  # noqa: E402
from hydro.steady import Setting  # noqa: E402

EPS = 0.01
NU0_TABLE = (0.4, 0.5)
BETA_SAMPLES = 13
BRANCH_BOUNDS = (0.2, 0.6)


def box(e: float) -> float:
    """One closed-form critical wavelength of the paper's closure at ν0 = 0.4."""
    return LayeringDNS(GranularShear(e=e, nu0=0.4, eps=EPS), points=8).grid.length


def top(closure: Closure) -> float:
    """The largest ν0 sampled: just below the top of g's range (and below 0.69 for a kink)."""
    return closure.nu_max - 0.02


def long_wave_onset(e: float, closure: Closure) -> float:
    """The ν0 where r2 changes sign (the first from below), NaN if none."""

    def r2(nu0: float) -> float:
        return float(GranularShear(e, nu0, EPS, g=closure.g, transport=closure.transport).r2)

    grid = np.linspace(0.05, top(closure), 60)
    values = np.array([r2(v) for v in grid])
    change = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
    return (
        float(brentq(r2, grid[change[0]], grid[change[0] + 1], xtol=1e-12))
        if change.size
        else np.nan
    )


def reduced(e: float, nu0: float, closure: Closure) -> tuple[float, float]:
    """(β, εγ) of the fifth-order reduction at the closed-form q_c; NaN where there is none."""
    flow = GranularShear(e, nu0, EPS, g=closure.g, transport=closure.transport)
    if not bool(flow.layering_unstable):
        return np.nan, np.nan
    try:
        c = tdgl_coefficients(flow)
    except ValueError:
        return np.nan, np.nan
    return c.beta, c.eps * c.gamma


def beta_sign_changes(e: float, closure: Closure, onset: float) -> list[float]:
    """The ν0 where the reduced β changes sign, between the long-wave onset and the top."""
    if not np.isfinite(onset):
        return []
    grid = np.linspace(onset + 0.005, top(closure), BETA_SAMPLES)
    betas = np.array([reduced(e, v, closure)[0] for v in grid])
    found = []
    for i in range(grid.size - 1):
        a, b = betas[i], betas[i + 1]
        if np.isfinite(a) and np.isfinite(b) and a * b < 0:
            found.append(
                float(brentq(lambda v: reduced(e, v, closure)[0], grid[i], grid[i + 1], xtol=1e-6))
            )
    return found


def dns_end(e: float, closure: Closure, points: int) -> dict:
    """The steady end state of the DNS at ν0 = 0.4 from Ā(0) = 0.01 (no ν_max stop)."""
    flow = GranularShear(e, 0.4, EPS, g=closure.g, transport=closure.transport)
    if not bool(flow.layering_unstable):
        return {}
    dns = LayeringDNS(flow, points=points)
    started = time.perf_counter()
    run = dns.run(amplitude=0.01, tau_end=5e6, nu_max=None)
    return {
        "status": run.status,
        "tau": run.tau[-1],
        "nu_max": run.nu.max(),
        "nu_min": run.nu.min(),
        "theta_min": run.theta.min() / dns.theta0,
        "inside": run.nu.max() <= closure.nu_max,
        "wall": time.perf_counter() - started,
    }


def branch(e: float, closure: Closure, length: float, points: int) -> dict:
    """Onset, fold and end of the one-layer branch in the box of length ``length``."""
    setting = Setting(e, 0.4, EPS, length, points=points, g=closure.g, transport=closure.transport)
    try:
        layer = LayerBranch(setting, "nu0", BRANCH_BOUNDS)
    except ValueError as err:
        return {"error": str(err)}
    points = list(layer)
    folds = [p for p in points if p.event == "fold"]
    return {
        "onset": layer.onset.value,
        "folds": [(p.value, p.summary.amplitude) for p in folds],
        "hopf": [p.value for p in points if p.event == "hopf"],
        "end": points[-1],
        "message": layer.message,
    }


def fmt(value: float, spec: str = ".4g") -> str:
    return "—" if not np.isfinite(value) else format(value, spec)


def table(e: float, points: int) -> list[str]:
    length = box(e)
    lines = [
        f"## e = {e}, ε = {EPS}",
        "",
        f"Fixed box L = {length:.6g} particle diameters (one closed-form critical wavelength "
        "of the paper's closure at ν0 = 0.4); DNS at ν0 = 0.4 with N = "
        f"{points}, branches with N = {points}.",
        "",
        "| g | transport | onset ν0 long-wave (r2 = 0) | onset ν0 box | β at 0.4 | εγ at 0.4 "
        "| β at 0.5 | εγ at 0.5 | β changes sign at ν0 | DNS end ν0 = 0.4: ν_max, ν_min, "
        "θ_min/θ0 | inside g's range | fold ν0 (\\|Ā\\|) | hysteresis | branch end |",
        "|" + "---|" * 14,
    ]
    for transport in TRANSPORTS:
        for g in RADIAL_DISTRIBUTIONS:
            closure = Closure(g, transport)
            started = time.perf_counter()
            lw = long_wave_onset(e, closure)
            found = onsets(
                Setting(e, 0.4, EPS, length, points=8, g=g, transport=transport),
                "nu0",
                (0.2, top(closure)),
            )
            at_box = found[0].value if found else np.nan
            coeffs = {nu0: reduced(e, nu0, closure) for nu0 in NU0_TABLE}
            changes = beta_sign_changes(e, closure, lw)
            end = dns_end(e, closure, points)
            layer = branch(e, closure, length, points)
            if "error" in layer:
                fold = hysteresis = "—"
                ending = layer["error"]
            else:
                fold = ", ".join(f"{v:.5f} ({a:.3g})" for v, a in layer["folds"]) or "none"
                hysteresis = (
                    f"{min(layer['folds'][0][0], layer['onset']):.5f} – "
                    f"{max(layer['folds'][0][0], layer['onset']):.5f}"
                    if layer["folds"]
                    else "none"
                )
                last, message = layer["end"], layer["message"]
                hopf = ", ".join(f"{v:.4g}" for v in layer["hopf"])
                reason = (
                    "; g's pole"
                    if "diverges" in message
                    else ("" if message.startswith("reached the bound") else f"; {message}")
                )
                ending = (
                    f"ν0 = {last.value:.4g}, ν_max = {last.summary.nu_max:.4f}, "
                    f"{'stable' if last.stable else 'unstable'}{reason}"
                    + (f"; Hopf at ν0 = {hopf}" if hopf else "")
                )
            dns = (
                f"{end['nu_max']:.4f}, {end['nu_min']:.4f}, {end['theta_min']:.4f}"
                if end
                else "stable (no layer)"
            )
            inside = ("yes" if end["inside"] else "no") if end else "—"
            lines.append(
                f"| {g} | {transport} | {fmt(lw, '.5f')} | {fmt(at_box, '.5f')} | "
                f"{fmt(coeffs[0.4][0], '.3e')} | {fmt(coeffs[0.4][1], '.3e')} | "
                f"{fmt(coeffs[0.5][0], '.3e')} | {fmt(coeffs[0.5][1], '.3e')} | "
                f"{', '.join(f'{c:.4f}' for c in changes) or 'none'} | {dns} | {inside} | "
                f"{fold} | {hysteresis} | {ending} |"
            )
            print(lines[-1], f"({time.perf_counter() - started:.0f} s)", flush=True)
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="e = 0.99, N = 32, ./benchmark-out")
    parser.add_argument("--out", default=None, help="output folder (default docs/)")
    parser.add_argument("--e", type=float, nargs="*", default=None, help="restitution values")
    args = parser.parse_args()
    out = output_dir(args.out, args.quick)
    es = args.e or ((0.99,) if args.quick else (0.99, 0.9))
    points = 32 if args.quick else 64
    lines = [
        "# The layering predictions under every closure (generated)",
        "",
        f"`python -m benchmarks.closures` on {machine()}.",
        "",
    ]
    for e in es:
        lines += [*table(e, points), ""]
    (out / "closures_generated.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
