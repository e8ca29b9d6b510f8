"""d̄1(τ), d̄2(τ) by the three routes (Table 2, LAPACK + Appendix C, integrated Kelvin mode).

Run: ``python examples/diffusion_routes.py [OUT.png]`` (default docs/d1_d2_routes.png).
ε = 0.01, e = 0.99, ν0 = 0.4, q_x = q_c (the default; the paper does not state q_x).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from coefficients import GranularShear
from tdgl.analysis import figures


def main(out: Path) -> None:
    flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
    tau = np.linspace(0.0, 0.6, 6001)
    routes = {m: flow.tdgl(m) for m in ("analytic", "numeric", "integrated")}
    styles = {
        "analytic": ("k-", "Table 2 (closed form)"),
        "numeric": ("C0--", "eqs. all_d1/all_d2, LAPACK φ̃, Appendix C φ^NL"),
        "integrated": ("C3-", "eqs. all_d1/all_d2, LAPACK φ̃, integrated φ^NL"),
    }
    fig = figures.new_figure(8, 6.5)
    axes = fig.subplots(2, 1, sharex=True)
    for ax, name in zip(axes, ("d1", "d2"), strict=True):
        for method, c in routes.items():
            style, label = styles[method]
            ax.plot(tau, getattr(c, name)(tau), style, lw=1, label=label)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_ylim(-1.5, 1.5)  # the quotients have poles (docs/errata.md item 6): clipped
        meaning = {"d1": "ξ-diffusion", "d2": "mixed ξζ"}[name]
        ax.set_ylabel(f"$\\bar d_{name[1]}(\\tau)$ ({meaning}; clipped)")
        if name == "d1":
            negative = routes["analytic"].d1(tau) < -1e-3
            ax.fill_between(
                tau,
                0,
                1,
                where=negative,
                color="C1",
                alpha=0.15,
                transform=ax.get_xaxis_transform(),
                label="d̄1 < −1e-3 (Table 2): ill-posed",
            )
            figures.legend_below(fig, ax, columns=1)
    axes[-1].set_xlabel("τ = ε²t (scaled time)")
    figures.title(
        fig,
        "d̄1(τ), d̄2(τ) of the hybrid TDGL by three routes",
        f"granular shear flow {figures.granular_point(0.99, 0.4, 0.01)}, q_x = q_c = "
        f"{routes['analytic'].q_c:.4f}; the paper's definitions",
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=110)
    a, n, i = (routes[m] for m in ("analytic", "numeric", "integrated"))
    for name in ("d1", "d2"):
        fa, fn, fi = (getattr(c, name)(tau) for c in (a, n, i))
        print(
            f"max |{name}| Table3 vs LAPACK route: {np.max(np.abs(fa - fn)):.3g}; "
            f"Appendix C vs integrated: {np.max(np.abs(fn - fi)):.3g} "
            f"(max |{name}| = {np.max(np.abs(fi)):.3g})"
        )
    print(f"wrote {out}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("docs/d1_d2_routes.png"))
