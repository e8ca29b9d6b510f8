"""Fig. fig:diffusion: d̄1(τ), d̄2(τ), LAPACK route (markers) on Table 2 (lines).

Run: ``python examples/fig_diffusion.py [OUT.png] [--quick]`` (default
docs/figures/fig_diffusion.png). ε = 0.01, e = 0.99, ν0 = 0.4, q_x = q_c (the default of
``GranularShear.tdgl``; the paper does not state q_x, docs/errata.md item 5).

Lines: Table tab:TDGL_constants with the Appendix C Kelvin mode (``flow.tdgl("analytic")``).
Markers: eqs. all_d1, all_d2 with LAPACK left eigenvectors and the same Kelvin mode
(``flow.tdgl("numeric")``). For the route through the integrated Kelvin mode see
examples/diffusion_routes.py.

Poles are the sign changes of the common denominator 1 + φ̃·φ^NL of eqs. all_d1, all_d2,
with φ̃ = ``flow.eigenvectors(q_c, "numeric").left`` and φ^NL = ``flow.nonlayering(τ/ε²,
q_x)``, found on a τ grid of spacing 1e-4 (2e-4 in quick mode). Negative stretches are the
τ where the closed-form d̄1 < 0 between poles. Top: linear scale, clipped at ±1. Bottom:
|d̄1|, |d̄2| on a log scale, dashed where the value is negative, to show the decay.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from coefficients import GranularShear
from tdgl.analysis import figures

E, NU0, EPS = 0.99, 0.4, 0.01
TAU_MAX = 1.2
NUMBERS = {"d1": 64, "d2": 65}
"""The paper's printed equation numbers of d1(τ) (eq:all_d1) and d2(τ) (eq:all_d2)."""
DEFAULT_OUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "fig_diffusion.png"


def denominator(flow: GranularShear, tau: np.ndarray, q: float, qx: float) -> np.ndarray:
    """1 + φ̃·φ^NL of eqs. all_d1, all_d2 (LAPACK φ̃, Appendix C φ^NL) at the times τ."""
    left = flow.eigenvectors(q, "numeric").left
    phi_nl = np.stack(flow.nonlayering(tau / float(flow.eps) ** 2, qx), axis=-1)
    return 1.0 + phi_nl @ left


def runs(tau: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    """(first, last) τ of every run of True in ``mask``."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return [
        (float(tau[a]), float(tau[b - 1])) for a, b in zip(edges[::2], edges[1::2], strict=True)
    ]


def diffusion_data(quick: bool = False) -> dict[str, object]:
    """The numbers the figure plots.

    Args:
        quick: fewer points (for tests).

    Returns:
        ``tau`` with ``d1``, ``d2`` (Table 2) on it; ``tau_markers`` with ``d1_numeric``,
        ``d2_numeric`` (eqs. all_d1, all_d2, LAPACK); ``poles`` (τ of the sign changes of
        the denominator); ``negative`` (intervals where d̄1 < 0); ``q_c``; ``decay``
        (max |d̄1|, |d̄2| over τ ≥ 1).
    """
    flow = GranularShear(E, NU0, EPS)
    q_c = float(flow.q_c)
    analytic, numeric = flow.tdgl("analytic"), flow.tdgl("numeric")
    tau = np.linspace(0.0, TAU_MAX, 6001 if quick else 12001)
    tau_markers = np.linspace(0.0, TAU_MAX, 25 if quick else 97)
    d1, d2 = analytic.d1(tau), analytic.d2(tau)
    den = denominator(flow, tau, q_c, q_c)
    poles = [
        float(0.5 * (tau[i] + tau[i + 1])) for i in np.flatnonzero(np.diff(np.sign(den)) != 0)
    ]
    late = tau >= 1.0
    return {
        "tau": tau,
        "d1": d1,
        "d2": d2,
        "denominator": den,
        "tau_markers": tau_markers,
        "d1_numeric": numeric.d1(tau_markers),
        "d2_numeric": numeric.d2(tau_markers),
        "poles": poles,
        "negative": runs(tau, d1 < 0),
        "q_c": q_c,
        "decay": (float(np.max(np.abs(d1[late]))), float(np.max(np.abs(d2[late])))),
    }


def plot(data: dict[str, object], out: Path) -> None:
    """Draw the figure from :func:`diffusion_data` and write it to ``out``."""
    tau, tm = data["tau"], data["tau_markers"]
    fig = figures.new_figure(7.5, 7)
    top, bottom = fig.subplots(2, 1)
    for name, colour, line, marker, label in (
        ("d1", "C0", "-", "o", r"$\bar d_1$"),
        ("d2", "C3", "--", "s", r"$\bar d_2$"),
    ):
        top.plot(tau, data[name], line, color=colour, lw=1, label=label + " (Table 2)")
        top.plot(
            tm,
            data[name + "_numeric"],
            marker,
            mfc="none",
            color=colour,
            ms=4,
            label=f"{label} (LAPACK, the paper's eq. ({NUMBERS[name]}))",
        )
        values = np.abs(data[name])
        bottom.semilogy(
            tau,
            np.where(data[name] >= 0, values, np.nan),
            "-",
            color=colour,
            lw=1,
            label=label + " > 0",
        )
        bottom.semilogy(
            tau,
            np.where(data[name] < 0, values, np.nan),
            ":",
            color=colour,
            lw=1.2,
            label=label + " < 0 (|.| shown)",
        )
        bottom.semilogy(
            tm, np.abs(data[name + "_numeric"]), marker, mfc="none", color=colour, ms=4
        )
    for ax in (top, bottom):
        for pole in data["poles"]:
            ax.axvline(pole, color="k", lw=0.4, alpha=0.5)
        for a, b in data["negative"]:
            ax.axvspan(a, b, color="C1", alpha=0.15, lw=0)
    top.axhline(0, color="0.5", lw=0.5)
    top.set_ylim(-1, 1)
    top.set_xlim(0, 0.6)
    top.set_ylabel(r"$\bar d_1(\tau)$, $\bar d_2(\tau)$" + "\n(ξ-diffusion, mixed; clipped)")
    poles = data["poles"]
    figures.title(
        fig,
        "The hybrid equation's ξ-coefficients d̄1(τ), d̄2(τ) (the paper's Fig. 5): "
        f"{len(poles)} poles (black) in τ ∈ [{poles[0]:.4f}, {poles[-1]:.4f}]; "
        "orange: d̄1 < 0 (ill posed)",
        f"granular shear flow {figures.granular_point(E, NU0, EPS)}, q_x = q_c = "
        f"{data['q_c']:.4f}; paper's closed forms (Table 2) and LAPACK",
    )
    top.legend(fontsize=7, loc="upper right")
    bottom.set_ylim(1e-14, 1e2)
    bottom.set_xlim(0, TAU_MAX)
    for ax in (top, bottom):
        ax.set_xlabel("τ = ε²t (scaled time)")
    bottom.set_ylabel(r"$|\bar d_1|$, $|\bar d_2|$ (log scale)")
    bottom.legend(fontsize=7, loc="upper right", ncol=2)
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> dict[str, object]:
    """Command line: compute, print poles and negative stretches, write the PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="fewer points")
    args = parser.parse_args(argv)
    data = diffusion_data(args.quick)
    plot(data, args.out)
    print(
        f"poles (denominator sign changes): {len(data['poles'])} in τ ∈ "
        f"[{data['poles'][0]:.4f}, {data['poles'][-1]:.4f}]"
    )
    negative = [(round(a, 4), round(b, 4)) for a, b in data["negative"]]
    print(f"d̄1 < 0 on {negative}")
    closed = GranularShear(E, NU0, EPS).tdgl("analytic")
    for name in ("d1", "d2"):
        diff = np.abs(data[name + "_numeric"] - getattr(closed, name)(data["tau_markers"]))
        finite = np.isfinite(diff) & (np.abs(data[name + "_numeric"]) < 1)
        print(
            f"max |{name} LAPACK − Table 2| at the markers with |{name}| < 1: "
            f"{diff[finite].max():.2e}"
        )
    print(f"max |d̄1|, |d̄2| for τ ≥ 1: {data['decay'][0]:.2e}, {data['decay'][1]:.2e}")
    print(f"wrote {args.out}")
    return data


if __name__ == "__main__":
    main()
