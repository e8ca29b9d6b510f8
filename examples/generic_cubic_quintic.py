"""The same machinery with hand-made, saturating coefficients from another model.

Run: ``python examples/generic_cubic_quintic.py [OUT.png] [--quick]`` (default
docs/figures/generic_cubic_quintic.png).

A model other than granular shear supplies its own σ, d, β, γ as a
:class:`coefficients.TDGLCoefficients` (no granular physics involved). Here a subcritical
cubic–quintic model, β = 1 > 0 (cubic destabilising), γ = −1 < 0 (quintic saturating),
d = 1, ε = 1, for two σ:

- σ = 0.5 > 0: every small disturbance grows and saturates on the stable branch
  |A|² = (β + √(β² + 4σ|γ|))/(2|γ|) ("subcritical-saturated" in :func:`tdgl.classify`);
- σ = −0.1, inside the hysteresis interval β²/(4εγ) = −0.25 < σ < 0: A = 0 is stable too.
  A small start (|A| = 0.1) decays; a large one (|A| = 1) saturates on the same branch.

Each run starts from a uniform amplitude plus seeded noise (1% of it) on a periodic 1D
domain, and its final mean |A| is compared with the stable branch of
:func:`tdgl.steady_states`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pde

import tdgl
from coefficients import TDGLCoefficients
from tdgl.analysis import figures

BETA, GAMMA, D = 1.0, -1.0, 1.0
CASES = ((0.5, 0.05), (-0.1, 0.1), (-0.1, 1.0))
DEFAULT_OUT = (
    Path(__file__).resolve().parents[1] / "docs" / "figures" / "generic_cubic_quintic.png"
)


def _recorder(trace: list[tuple[float, float]]) -> object:
    """A py-pde callback appending (τ, mean |A|) to ``trace``."""

    def record(field: pde.ScalarField, t: float) -> None:
        trace.append((t, float(np.abs(field.data).mean())))

    return record


def generic_runs(quick: bool = False, seed: int = 0) -> list[dict[str, object]]:
    """Run the three cases (σ, initial |A|) of the module docstring.

    Args:
        quick: a smaller grid and shorter span (for tests).
        seed: the noise seed.

    Returns:
        One dict per case: ``sigma``, ``a0``, ``classification``, ``steady`` (√|A|² of the
        stable finite branch, NaN if none), ``fold_sigma``, ``t``, ``mean_abs`` (mean |A| at
        the times ``t``), ``zeta``, ``final`` (complex A at the end).
    """
    n, length, span = (64, 40.0, 30.0) if quick else (256, 80.0, 60.0)
    grid = pde.CartesianGrid([[0.0, length]], [n], periodic=True)
    rng = np.random.default_rng(seed)
    results = []
    for sigma, a0 in CASES:
        c = TDGLCoefficients(sigma_c=sigma, d=D, beta=BETA, gamma=GAMMA, route="generic")
        eq = tdgl.LayeringTDGL.from_coefficients(c)
        data = a0 * (1 + 0.01 * (rng.standard_normal(n) + 1j * rng.standard_normal(n)))
        trace: list[tuple[float, float]] = []
        final = tdgl.solve(
            eq,
            pde.ScalarField(grid, data + 0j),
            span,
            tolerance=1e-8,
            tracker=[pde.CallbackTracker(_recorder(trace), interrupts=span / 100)],
        )
        states = tdgl.steady_states(sigma, BETA, GAMMA, 1.0, d=D)
        t, mean_abs = np.array(trace).T
        results.append(
            {
                "sigma": sigma,
                "a0": a0,
                "classification": tdgl.classify(sigma, BETA, GAMMA),
                "steady": float(np.sqrt(states.amplitude2[1])) if states.stable[1] else np.nan,
                "fold_sigma": float(states.fold_sigma),
                "t": t,
                "mean_abs": mean_abs,
                "zeta": grid.axes_coords[0],
                "final": final.data.copy(),
            }
        )
    return results


def plot(results: list[dict[str, object]], out: Path) -> None:
    """Draw mean |A| against τ for each case with the steady amplitude; write the PNG."""
    fig = figures.new_figure(7, 4.4)
    ax = fig.subplots()
    for i, r in enumerate(results):
        ax.plot(
            r["t"],
            r["mean_abs"],
            color=f"C{i}",
            label=f"σ = {r['sigma']}, |A(0)| = {r['a0']} ({r['classification']})",
        )
    steady = results[0]["steady"], results[1]["steady"]
    for i, s in enumerate(steady):
        ax.axhline(
            s,
            color=f"C{i}",
            ls="--",
            lw=0.8,
            label=f"tdgl.steady_states, σ = {results[i]['sigma']}: |A| = {s:.4f}",
        )
    ax.set_xlabel("τ (scaled time)")
    ax.set_ylabel("mean |A| over the domain")
    ax.set_yscale("log")
    ax.set_ylim(1e-4, 3)
    figures.title(
        fig,
        f"Saturation of a subcritical cubic-quintic TDGL (fold at σ = "
        f"{results[0]['fold_sigma']:.3g})",
        f"generic model ∂τA = σA + ∂ζ²A + βA|A|² + γA|A|⁴, β = {BETA}, γ = {GAMMA}",
    )
    ax.legend(fontsize=7, loc="lower right")
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> list[dict[str, object]]:
    """Command line: run, print final vs steady amplitudes, write the PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="small grid, short span")
    args = parser.parse_args(argv)
    results = generic_runs(args.quick)
    plot(results, args.out)
    for r in results:
        print(
            f"σ = {r['sigma']:5}, |A(0)| = {r['a0']}: {r['classification']}; final mean "
            f"|A| = {r['mean_abs'][-1]:.6f}, stable branch |A| = {r['steady']:.6f}"
        )
    print(f"wrote {args.out}")
    return results


if __name__ == "__main__":
    main()
