"""Blow-up time and breakdown τ of the granular 1D layering run against ν0, simulated and
predicted by the homogeneous ODE.

Reads ``DIR/sweep.csv`` of ``granular-tdgl sweep examples/sweeps/layering_nu0.toml --out DIR``
and draws, against ν0: the breakdown τ (runs with ``stop.validity = 0.1``) and the blow-up
time (``stop.validity = 0``), mean and min–max over the seeds, beside the homogeneous ODE
da/dτ = σa + βa³ + εγa⁵ (Ā uniform, from a0 = initial.amplitude): its time from a0 to the
breakdown amplitude, τ = ∫ dR / (2R(σ + βR + εγR²)) with R = a², and to a = ∞ (blow-up).

Usage: python examples/sweep_layering_nu0.py DIR [OUT.png] (default DIR/sweep_layering_nu0.png)
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import quad

from coefficients import GranularShear
from granular_tdgl.scene import load_scene
from tdgl.analysis import figures

SCENE = Path(__file__).with_name("granular_layering_1d.toml")


def homogeneous_time(nu0: float, a0: float, a1: float, e: float, eps: float) -> float:
    """τ for the homogeneous ODE to take |A| from a0 to a1 (a1 = inf: the blow-up time)."""
    c = GranularShear(e=e, nu0=nu0, eps=eps).tdgl("analytic")
    sigma, beta, quintic = (float(np.real(v)) for v in (c.sigma_c, c.beta, eps * c.gamma))

    def rate(r: float) -> float:
        return 1.0 / (2.0 * r * (sigma + beta * r + quintic * r * r))

    value, _ = quad(rate, a0 * a0, a1 * a1 if np.isfinite(a1) else np.inf, limit=200)
    return value


def main(directory: Path, out: Path) -> None:
    """Draw the figure from the sweep table."""
    scene = load_scene(SCENE)
    e, eps, a0 = scene.model.e, scene.model.eps, scene.initial.amplitude
    table = pd.read_csv(directory / "sweep.csv")
    nu = np.linspace(table["model.nu0"].min(), table["model.nu0"].max(), 60)
    fig = figures.new_figure(11, 4.4)
    ax, gap = fig.subplots(1, 2)
    predicted, simulated = {}, {}
    cases = ((0.1, "breakdown_tau", "breakdown τ"), (0.0, "blowup_time", "blow-up time"))
    for validity, column, label in cases:
        runs = table[(table["stop.validity"] == validity) & np.isfinite(table[column])]
        stats = runs.groupby("model.nu0")[column].agg(["mean", "min", "max"])
        (line,) = ax.plot(stats.index, stats["mean"], "o", label=f"{label} (runs)")
        ax.fill_between(stats.index, stats["min"], stats["max"], color=line.get_color(), alpha=0.3)
        if column == "breakdown_tau":
            bound = runs.groupby("model.nu0")["breakdown_amplitude"].mean()
            ends = np.interp(nu, bound.index, bound.to_numpy())
        else:
            ends = np.full_like(nu, np.inf)
        predicted[column] = np.array(
            [homogeneous_time(n, a0, a1, e, eps) for n, a1 in zip(nu, ends, strict=True)]
        )
        simulated[column] = runs.groupby(["model.nu0", "initial.seed"])[column].mean()
        ax.plot(nu, predicted[column], "-", color=line.get_color(), label=f"{label} (ODE)")
    top = max(float(np.nanmax(v[np.isfinite(v)], initial=0.0)) for v in predicted.values())
    top = max(top, float(table[[c for _, c, _ in cases]].max(skipna=True).max()))
    figures.mark_level(ax, scene.time.end, "time.end of the runs", top, color="0.5")
    ax.set_yscale("log")
    ax.set_xlabel("area fraction ν0")
    ax.set_ylabel("τ = ε²t (scaled time)")
    ax.set_title("breakdown τ and blow-up time", fontsize=10)
    ax.legend(fontsize="small")
    difference = (simulated["blowup_time"] - simulated["breakdown_tau"]).dropna()
    per_nu = difference.groupby("model.nu0").agg(["mean", "min", "max"])
    gap.errorbar(
        per_nu.index, per_nu["mean"],
        yerr=[per_nu["mean"] - per_nu["min"], per_nu["max"] - per_nu["mean"]], fmt="o",
        label="runs (mean, min–max over seeds)",
    )  # fmt: skip
    gap.plot(nu, predicted["blowup_time"] - predicted["breakdown_tau"], "-", label="ODE")
    gap.set_yscale("log")
    gap.set_xlabel("area fraction ν0")
    gap.set_ylabel("blow-up time − breakdown τ (scaled time)")
    gap.set_title("how long after the breakdown the TDGL blows up", fontsize=10)
    gap.legend(fontsize="small")
    figures.title(
        fig,
        f"Granular 1D layering TDGL, {len(table)} runs against the homogeneous ODE",
        f"granular shear flow {figures.granular_point(e, 'swept', eps)}; "
        f"{figures.model_name(scene.model.route)}",
    )
    figures.save(fig, out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    directory = Path(sys.argv[1])
    main(
        directory, Path(sys.argv[2]) if len(sys.argv) > 2 else directory / "sweep_layering_nu0.png"
    )
