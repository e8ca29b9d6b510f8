"""Fig. fig:beta_gamma: β̄ and γ̄ against ν0, LAPACK (markers) on the closed forms (lines).

Run: ``python examples/fig_beta_gamma.py [OUT.png] [--quick]`` (default
docs/figures/fig_beta_gamma.png). ε = 0.01, e = 0.99 (the caption states only ε; e = 0.99
is the value of every other figure), columns (a) 0 < ν0 < 0.7 and (b) 0 < ν0 < 0.3.

Lines: Table tab:TDGL_constants (closed-form eigenvectors). Markers: eqs. all_beta,
all_gamma (and all_d) with LAPACK eigenvectors, β̄ = β/ε, γ̄ = γ/ε, at the same q.

Which q. The coefficients are defined at the critical wave number q_c(ν0) = √(−r2/(2r4)).
With the definitions implemented exactly the layering mode is linearly stable (r2 < 0, no
q_c) for ν0 below the onset ν0 ≈ 0.334 (docs/errata.md). There the figure evaluates every
coefficient at the fixed wave number q_ref = q_c(ν0 = 0.4) of the closed form (the paper's
own parameter point for Figs. fig:dispersion and fig:diffusion) and shades the range grey:
"stable, no q_c, evaluated at q_ref". Where the mode is unstable the coefficients are
evaluated at q_c(ν0); the curves jump at the onset because q_c → 0 there. This choice was
made before looking at the result and is not tuned: the ν0 where β̄ and γ̄ change sign do
not depend on it (:func:`sign_changes` finds the same crossings to 1e-3 for q = 0.01 …
0.09, returned as ``crossings_by_q``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from coefficients import GranularShear
from tdgl.analysis import figures

E, EPS, NU0_REF = 0.99, 0.01, 0.4
NU_MIN, NU_MAX = 0.005, 0.695
DEFAULT_OUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "fig_beta_gamma.png"


def q_reference() -> float:
    """q_ref = q_c(ν0 = 0.4) of the closed form, used where the layering mode is stable."""
    return float(GranularShear(E, NU0_REF, EPS).q_c)


def onset() -> float:
    """The ν0 where r2 changes sign (layering mode unstable above it), by brentq."""
    return float(brentq(lambda nu: float(GranularShear(E, nu, EPS).r2), 0.2, 0.5, xtol=1e-10))


def wave_numbers(nu0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The q each ν0 is evaluated at (q_c where unstable, q_ref elsewhere) and the mask."""
    flow = GranularShear(E, nu0, EPS)
    unstable = np.asarray(flow.layering_unstable)
    return np.where(unstable, flow.q_c_where_unstable, q_reference()), unstable


def sign_changes(quantity: str, q: float, method: str = "analytic") -> list[float]:
    """The ν0 in (NU_MIN, NU_MAX) where β̄ ("beta"), γ̄ ("gamma") or d̄ ("d") at fixed q
    change sign, each refined by brentq."""

    def f(nu: float) -> float:
        return float(getattr(GranularShear(E, nu, EPS).amplitude(method, q=q), quantity))

    grid = np.linspace(NU_MIN, NU_MAX, 140)
    values = getattr(GranularShear(E, grid, EPS).amplitude(method, q=q), quantity)
    where = np.flatnonzero(np.diff(np.sign(values)) != 0)
    return [float(brentq(f, grid[i], grid[i + 1], xtol=1e-10)) for i in where]


def beta_gamma_data(quick: bool = False) -> dict[str, object]:
    """The numbers the figure plots.

    Args:
        quick: fewer points (for tests).

    Returns:
        ``nu_line``, ``q_line``, ``unstable_line`` and the closed forms ``beta``, ``gamma``,
        ``d``, ``sigma_c`` on it; ``nu_markers``, ``q_markers``, ``unstable_markers`` and
        the LAPACK-route ``beta_numeric``, ``gamma_numeric``, ``d_numeric``,
        ``sigma_numeric``; ``q_ref``, ``onset``; ``beta_zero``, ``gamma_zero`` (sign changes
        at q_ref, closed form) and ``beta_zero_numeric``, ``gamma_zero_numeric`` (LAPACK
        route); ``crossings_by_q`` ({q: (β̄ zeros, γ̄ zeros)} for q = 0.01, 0.03, 0.09).
    """
    nu_line = np.linspace(NU_MIN, NU_MAX, 120 if quick else 691)
    nu_markers = np.linspace(0.02, 0.68, 12 if quick else 34)
    out: dict[str, object] = {
        "nu_line": nu_line,
        "nu_markers": nu_markers,
        "q_ref": q_reference(),
        "onset": onset(),
    }
    for key, nu, method, suffix in (
        ("line", nu_line, "analytic", ""),
        ("markers", nu_markers, "numeric", "_numeric"),
    ):
        q, unstable = wave_numbers(nu)
        a = GranularShear(E, nu, EPS).amplitude(method, q=q)
        out[f"q_{key}"], out[f"unstable_{key}"] = q, unstable
        out["beta" + suffix], out["gamma" + suffix] = a.beta, a.gamma
        out["d" + suffix] = a.d
        out["sigma_c" if method == "analytic" else "sigma_numeric"] = a.sigma_c
    q_ref = out["q_ref"]
    out["beta_zero"], out["gamma_zero"] = (sign_changes(n, q_ref) for n in ("beta", "gamma"))
    out["beta_zero_numeric"], out["gamma_zero_numeric"] = (
        sign_changes(n, q_ref, "numeric") for n in ("beta", "gamma")
    )
    out["crossings_by_q"] = (
        {}
        if quick
        else {q: (sign_changes("beta", q), sign_changes("gamma", q)) for q in (0.01, 0.03, 0.09)}
    )
    return out


def plot(data: dict[str, object], out: Path) -> None:
    """Draw the figure from :func:`beta_gamma_data` and write it to ``out``."""
    rows = (
        ("beta", r"$\bar\beta$ (cubic coefficient)", "C0"),
        (
            "gamma",
            r"$\bar\gamma$ (quintic; the term" + "\n" + r"is $\varepsilon\bar\gamma A|A|^4$)",
            "C3",
        ),
        ("sigma_c", r"growth rate $\sigma(q)/\varepsilon^2$" + "\n(per unit τ)", "C2"),
    )
    fig = figures.new_figure(10, 8.5)
    axes = fig.subplots(3, 2, sharex="col")
    nu, nu_m = data["nu_line"], data["nu_markers"]
    stable = ~data["unstable_line"]
    for column, (limit, tag) in enumerate(((0.7, "(a)"), (0.3, "(b) dilute"))):
        for row, (name, label, colour) in enumerate(rows):
            ax = axes[row, column]
            in_view = nu <= limit
            for part in (stable & in_view, ~stable & in_view):
                ax.plot(nu[part], data[name][part], "-", color=colour, lw=1.2)
            marker_name = {"sigma_c": "sigma_numeric"}.get(name, name + "_numeric")
            view_m = nu_m <= limit
            ax.plot(
                nu_m[view_m],
                data[marker_name][view_m],
                "o" if name != "gamma" else "s",
                mfc="none",
                color=colour,
                ms=5,
            )
            if name == "sigma_c":
                twin = ax.twinx()
                for part in (stable & in_view, ~stable & in_view):
                    twin.plot(nu[part], data["d"][part], "-", color="C4", lw=1)
                twin.plot(
                    nu_m[view_m], data["d_numeric"][view_m], "^", mfc="none", color="C4", ms=5
                )
                twin.axhline(0, color="C4", lw=0.4, ls="--")
                twin.set_ylim(-3, 3)
                twin.set_ylabel(r"$\bar d$ (diffusion along ζ)", color="C4")
                ax.set_ylim(-1.5e-3, 1.5e-3)
            ax.fill_between(
                nu,
                0,
                1,
                where=stable,
                color="0.85",
                alpha=0.6,
                lw=0,
                transform=ax.get_xaxis_transform(),
            )
            ax.axhline(0, color="0.5", lw=0.5)
            zeros = data.get(name + "_zero", [])
            for z in zeros:
                if z <= limit:
                    ax.axvline(z, color=colour, ls=":", lw=0.8)
                    ax.annotate(
                        f"{z:.4f}",
                        (z, 0),
                        xytext=(-3, 6),  # above zero left of a rising curve's crossing
                        textcoords="offset points",
                        ha="right",
                        fontsize=7,
                        color=colour,
                    )
            if name in ("beta", "gamma"):
                paper = {"beta": 0.245, "gamma": 0.275}[name]
                ax.axvline(paper, color="k", ls="--", lw=0.5)
                ax.annotate(
                    f"paper {paper}",
                    (paper, 1),
                    xycoords=("data", "axes fraction"),
                    xytext=(-3, -12),  # left of the line: the zero lies just right of it
                    textcoords="offset points",
                    ha="right",
                    fontsize=7,
                )
            ax.axvline(data["onset"], color="k", lw=0.6)
            ax.set_ylabel(label)
            ax.set_xlim(0, limit)
            if name == "gamma" and column == 1:
                ax.set_ylim(-3e-5, 5e-5)
            if name == "beta" and column == 1:
                ax.set_ylim(-1.2e-3, 2.5e-3)
        axes[0, column].set_title(tag, fontsize=9, loc="left")
        axes[-1, column].set_xlabel("area fraction ν0")
    figures.title(
        fig,
        "TDGL coefficients against ν0 (the paper's Fig. 3): lines the closed forms (Table 2), "
        "markers LAPACK (the paper's eqs. (48), (59), (47))",
        f"granular shear flow e = {E}, ε = {EPS}, ν0 swept; grey: layering mode stable (no "
        f"q_c), evaluated at q_ref = {data['q_ref']:.4f}; white: at q_c(ν0); black line: onset "
        f"ν0 = {data['onset']:.4f}; dotted: sign changes; dashed: the paper's thresholds",
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> dict[str, object]:
    """Command line: compute, print the sign changes and the onset, write the PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="fewer points")
    args = parser.parse_args(argv)
    data = beta_gamma_data(args.quick)
    plot(data, args.out)
    unstable = data["unstable_line"]
    print(f"onset of the layering instability (r2 = 0): ν0 = {data['onset']:.4f}")
    print(
        f"β̄ changes sign at ν0 = {data['beta_zero']} (closed), {data['beta_zero_numeric']} "
        f"(LAPACK), q = q_ref = {data['q_ref']:.4f}; paper 0.245"
    )
    print(
        f"γ̄ changes sign at ν0 = {data['gamma_zero']} (closed), "
        f"{data['gamma_zero_numeric']} (LAPACK); paper 0.275"
    )
    for q, (b, g) in data["crossings_by_q"].items():
        print(
            f"  at q = {q}: β̄ zero {[round(x, 4) for x in b]}, γ̄ zero {[round(x, 4) for x in g]}"
        )
    print(
        f"where unstable (q = q_c): min β̄ = {data['beta'][unstable].min():.3e}, "
        f"min γ̄ = {data['gamma'][unstable].min():.3e}, "
        f"min d̄ = {data['d'][unstable].min():.3f}, min σ_c = "
        f"{data['sigma_c'][unstable].min():.3e}"
    )
    stable = ~unstable
    print(
        f"where stable (q = q_ref): max σ = {data['sigma_c'][stable].max():.3e}, "
        f"d̄ < 0 for ν0 in {sign_changes('d', data['q_ref'])}"
    )
    closed = GranularShear(E, data["nu_markers"], EPS).amplitude("analytic", q=data["q_markers"])
    for name in ("beta", "gamma", "d"):
        rel = np.abs(data[name + "_numeric"] / getattr(closed, name) - 1)
        print(f"max rel. diff. of {name} (LAPACK vs closed) at the markers: {rel.max():.2e}")
    print(f"wrote {args.out}")
    return data


if __name__ == "__main__":
    main()
