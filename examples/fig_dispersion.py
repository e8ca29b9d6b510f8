"""Fig. fig:dispersion: σ(q)/ε² of the layering mode, LAPACK (markers) on the closed form (line).

Run: ``python examples/fig_dispersion.py [OUT.png] [--quick]`` (default
docs/figures/fig_dispersion.png). ε = 0.01, e = 0.99, ν0 = 0.4 as in the paper.

Markers: the largest real eigenvalue of 𝓛0(0, εq) by LAPACK (eq:eigen_pb), divided by ε².
Solid line: r2 q² + r4 q⁴ (eq:dispersion). Dashed line: σ2^(1)(q) of eq:sigma2_ap, the
closed form before its expansion in q. Vertical lines: q_c of the closed form,
√(−r2/(2r4)), and the maximum of the LAPACK growth rate.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from coefficients import GranularShear
from tdgl.analysis import figures

E, NU0, EPS = 0.99, 0.4, 0.01
DEFAULT_OUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "fig_dispersion.png"


def dispersion_data(quick: bool = False) -> dict[str, np.ndarray | float]:
    """The numbers the figure plots.

    Args:
        quick: fewer points (for tests).

    Returns:
        ``q_line`` and ``analytic``, ``reduced`` on it (lines); ``q_markers`` and
        ``numeric`` on them (markers); ``q_c`` (closed form), ``q_c_numeric`` (LAPACK),
        ``sigma_c`` (closed form at q_c) and ``sigma_c_numeric`` (LAPACK at its q_c).
    """
    flow = GranularShear(E, NU0, EPS)
    q_line = np.linspace(1e-3, 0.1, 60 if quick else 400)
    q_markers = np.linspace(0.005, 0.1, 8 if quick else 25)
    q_c_numeric = float(flow.q_c_numeric)
    return {
        "q_line": q_line,
        "analytic": flow.growth_rate(q_line, "analytic"),
        "reduced": flow.growth_rate(q_line, "reduced"),
        "q_markers": q_markers,
        "numeric": flow.growth_rate(q_markers, "numeric"),
        "q_c": float(flow.q_c),
        "q_c_numeric": q_c_numeric,
        "sigma_c": float(flow.sigma_c),
        "sigma_c_numeric": float(flow.growth_rate(q_c_numeric, "numeric")),
    }


def plot(data: dict[str, np.ndarray | float], out: Path) -> None:
    """Draw the figure from :func:`dispersion_data` and write it to ``out``."""
    fig = figures.new_figure(6.5, 4.2)
    ax = fig.subplots()
    ax.plot(
        data["q_line"],
        data["analytic"],
        "k-",
        lw=1.2,
        label=r"$r_2q^2 + r_4q^4$ (the paper's eq. (31))",
    )
    ax.plot(
        data["q_line"],
        data["reduced"],
        "C0--",
        lw=1,
        label=r"$\sigma_2^{(1)}(q)$ (the paper's eq. (156))",
    )
    ax.plot(
        data["q_markers"],
        data["numeric"],
        "o",
        mfc="none",
        color="C3",
        label="LAPACK, the paper's eq. (29)",
    )
    ax.axvline(data["q_c"], color="k", ls=":", lw=0.8)
    ax.axvline(data["q_c_numeric"], color="C3", ls=":", lw=0.8)
    ax.annotate(
        f"$q_c$ = {data['q_c']:.4f} (closed)\n{data['q_c_numeric']:.4f} (LAPACK)\npaper: 0.057",
        (data["q_c"], data["sigma_c"]),
        xytext=(0.025, -0.9e-4),
        fontsize=8,
        arrowprops={"arrowstyle": "->", "lw": 0.6},
    )
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel("q (scaled wave number; k = εq)")
    ax.set_ylabel(r"growth rate $\sigma(q)/\varepsilon^2$ (per unit τ = ε²t)")
    figures.title(
        fig,
        "Dispersion of the layering mode (the paper's Fig. 2)",
        f"granular shear flow {figures.granular_point(E, NU0, EPS)}; paper's closed forms and "
        "LAPACK",
    )
    ax.legend(fontsize=8, loc="lower left")
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> dict[str, np.ndarray | float]:
    """Command line: compute, print q_c and σ_c, write the PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="fewer points")
    args = parser.parse_args(argv)
    data = dispersion_data(args.quick)
    plot(data, args.out)
    print(
        f"q_c = {data['q_c']:.6f} (closed form), {data['q_c_numeric']:.6f} (LAPACK); paper 0.057"
    )
    print(f"σ_c = {data['sigma_c']:.6e} (closed form), {data['sigma_c_numeric']:.6e} (LAPACK)")
    print(f"wrote {args.out}")
    return data


if __name__ == "__main__":
    main()
