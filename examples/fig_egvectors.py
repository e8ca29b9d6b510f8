"""Fig. fig:egvectors_ap: the right layering eigenvector against q, LAPACK (markers) on
eq:varphiq_ap (lines).

Run: ``python examples/fig_egvectors.py [OUT.png] [--quick]`` (default
docs/figures/fig_egvectors.png). ε = 0.01, e = 0.99, ν0 = 0.4 as in the paper.

Lines: the closed form eq:varphiq_ap with the corrections of docs/errata.md item 3
(``flow.eigenvectors(q, "analytic").right``). Markers: the LAPACK eigenvector of
𝓛0(0, εq) for the largest real eigenvalue, normalised to unit length with the sign of the
closed form (``flow.eigenvectors(q, "numeric").right``). Panels (a) ν_q, (b) u_q, (c) w_q,
(d) θ_q; w_q = εC_φ1 is O(ε) and drawn on its own scale.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from coefficients import GranularShear
from tdgl.analysis import figures

E, NU0, EPS = 0.99, 0.4, 0.01
COMPONENTS = (r"$\nu_q$", r"$u_q$", r"$w_q$", r"$\theta_q$")
DEFAULT_OUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "fig_egvectors.png"


def egvectors_data(quick: bool = False) -> dict[str, np.ndarray | float]:
    """The numbers the figure plots.

    Args:
        quick: fewer points (for tests).

    Returns:
        ``q_line`` with ``analytic`` (shape (n, 4)) on it, ``q_markers`` with ``numeric``
        (shape (m, 4)) on them, ``q_c`` and ``max_diff`` (per component, LAPACK minus closed
        form at the markers).
    """
    flow = GranularShear(E, NU0, EPS)
    q_line = np.linspace(2e-3, 0.1, 60 if quick else 300)
    q_markers = np.linspace(0.005, 0.1, 8 if quick else 25)
    analytic = np.real(flow.eigenvectors(q_line, "analytic").right)
    numeric = np.real(flow.eigenvectors(q_markers, "numeric").right)
    at_markers = np.real(flow.eigenvectors(q_markers, "analytic").right)
    return {
        "q_line": q_line,
        "analytic": analytic,
        "q_markers": q_markers,
        "numeric": numeric,
        "q_c": float(flow.q_c),
        "max_diff": np.max(np.abs(numeric - at_markers), axis=0),
    }


def plot(data: dict[str, np.ndarray | float], out: Path) -> None:
    """Draw the figure from :func:`egvectors_data` and write it to ``out``."""
    fig = figures.new_figure(8, 6)
    axes = fig.subplots(2, 2, sharex=True)
    for i, (ax, label) in enumerate(zip(axes.ravel(), COMPONENTS, strict=True)):
        ax.plot(data["q_line"], data["analytic"][:, i], "k-", lw=1, label="the paper's eq. (164)")
        ax.plot(
            data["q_markers"],
            data["numeric"][:, i],
            "o",
            mfc="none",
            color="C3",
            ms=5,
            label="LAPACK",
        )
        ax.axvline(data["q_c"], color="0.6", ls=":", lw=0.8)
        ax.set_title(
            f"({'abcd'[i]}) {label}; max |LAPACK − closed| = {data['max_diff'][i]:.1e}", fontsize=9
        )
        ax.set_ylabel(f"{label} (unit-norm eigenvector)")
    axes[0, 0].legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("q (scaled wave number; k = εq)")
    figures.title(
        fig,
        f"Right layering eigenvector (the paper's Fig. 6); dotted: q_c = {data['q_c']:.4f}",
        f"granular shear flow {figures.granular_point(E, NU0, EPS)}: the paper's closed form "
        "eq. (164) (corrected, docs/errata.md) and LAPACK",
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> dict[str, np.ndarray | float]:
    """Command line: compute, print the largest differences, write the PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="fewer points")
    args = parser.parse_args(argv)
    data = egvectors_data(args.quick)
    plot(data, args.out)
    for label, diff in zip(("nu_q", "u_q", "w_q", "theta_q"), data["max_diff"], strict=True):
        print(f"max |{label} LAPACK − closed form| over q ∈ [0.005, 0.1]: {diff:.2e}")
    print(f"wrote {args.out}")
    return data


if __name__ == "__main__":
    main()
