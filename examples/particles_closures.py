"""Uniform shear in grains against every closure over a grid of (e, ν0): the closure table of a
particle sweep.

    granular-tdgl sweep examples/sweeps/particles_closures.toml --workers 1 --out DIR
    python examples/particles_closures.py DIR [--sweep FILE] [--out FILE] [--figures DIR]

The sweep (``kind = "particles"``, docs/sweeps.md) runs one ``granular-tdgl particles`` check
a point, the seed an axis. This script pools the seeds of each (e, ν0) (:func:`pooled`): their
mean, the standard error of that mean from the runs' own blocking errors, and the seeds'
scatter of T beside the error one run claims. A point where any seed is not uniform shear is
listed with its verdict, not compared. Writes a Markdown table (default
docs/particles_closures_generated.md): the grains' T, p, −P_xy and g(d⁺) and, per closure,
prediction / grains of T, and the nearest closure; and two figures (default docs/figures/):
``particles_temperature.png``, T/(m γ̇² d²) against ν0, a panel per e, the grains beside
every closure's curve (each g × each transport, :func:`particles.predict`), and
``particles_contact.png``, g(d⁺) against ν0 beside the g closures, and ``particles_ratio.png``,
each closure's T over the grains' (the verdict). A figure's error bar is the
larger of the seeds' standard error and the blocking one (:func:`grains`).
"""

from __future__ import annotations

import argparse
import json
import math
import platform
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullFormatter

from coefficients.closure import TRANSPORTS, Closure
from coefficients.radial import RADIAL_DISTRIBUTIONS
from granular_tdgl.grains.point import QUANTITIES, number
from granular_tdgl.grains.tables import comparison
from granular_tdgl.sweep_schema import Sweep, load_sweep
from particles import predict
from particles.base_state import Measurement
from particles.sampling import Estimate
from tdgl.analysis import figures

SWEEP = Path(__file__).parent / "sweeps" / "particles_closures.toml"
"""The sweep this table is made from."""


def read(directory: Path, sweep_file: Path = SWEEP) -> tuple[pd.DataFrame, Sweep]:
    """The sweep's table and its sweep, refused if the table is of another sweep."""
    spec = load_sweep(sweep_file)
    stored = json.loads((directory / "sweep.json").read_text())["identity"]
    if stored != spec.identity:
        msg = f"{directory}: its table is not of the sweep {str(sweep_file)!r}"
        raise ValueError(msg)
    return pd.read_csv(directory / "sweep.csv", keep_default_na=False, na_values=["nan", ""]), spec


def pooled(runs: pd.DataFrame, spec: Sweep) -> tuple[Measurement, float]:
    """The seeds' mean state of one (e, ν0), and the seeds' scatter of T over the error one
    run claims (about 1 if the blocking errors are honest; 0 for a single seed).

    The standard error of the mean is √(Σ σ_i²)/n from the runs' errors σ_i.
    """
    n = len(runs)
    fields = {}
    for q in QUANTITIES:
        error = math.sqrt(float((runs[f"{q}_err"] ** 2).sum())) / n
        fields[q] = Estimate(float(runs[q].mean()), error, n, bool(runs["converged"].all()))
    spread = float(runs["temperature"].std()) if n > 1 else 0.0
    claimed = fields["temperature"].error * math.sqrt(n)
    first = runs.iloc[0]
    base = spec.base
    m = Measurement(
        e=float(first["model.e"]),
        nu0=float(first["model.nu0"]),
        particles=base.particles,
        seed=int(first["initial.seed"]),
        strain=base.strain,
        start_strain=float(runs["start_strain"].max()),
        uniform=bool(runs["uniform"].all()),
        verdict="; ".join(v for v in runs["verdict"] if v != "uniform") or "uniform",
        **fields,
    )
    return m, spread / claimed if claimed else 0.0


def points(table: pd.DataFrame) -> list[tuple[float, float, pd.DataFrame]]:
    """Each (e, ν0) with its seeds' rows that ran, in the sweep's order."""
    done = table[table["status"] == "complete"]
    return [
        (e, nu0, rows) for (e, nu0), rows in done.groupby(["model.e", "model.nu0"], sort=False)
    ]


def markdown(table: pd.DataFrame, spec: Sweep, command: str) -> str:
    """The closure table as Markdown."""
    seeds = len(spec.axes["initial.seed"])
    base = spec.base
    wall = table["wall_time"]
    failed = table[table["status"] != "complete"]
    lines = [
        "# Grains against the closures (generated)",
        "",
        f"`{command}` on {platform.machine()}, python {platform.python_version()}: {seeds} "
        f"seed(s) per point, N = {base.particles} frictionless Hookean disks (stiffness "
        f"{number(base.stiffness)}), strain {base.strain:g}, units m γ̇² d²; ± is the standard "
        "error of the seeds' mean; 'scatter' is the seeds' spread of T over the error one run "
        f"claims (about 1 if the error bars are honest). {len(table)} runs, "
        f"{wall.sum() / 3600:.2g} h of one worker ({wall.min():.0f}–{wall.max():.0f} s a run, "
        "on a shared machine).",
        "",
        "| e | ν0 | T | p | −P_xy | g(d⁺) | scatter | state "
        "| T: prediction / grains (g × transport) | nearest (rms log of T, p, −P_xy ratios) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for _, _, rows in points(table):
        m, scatter = pooled(rows, spec)
        cells = [f"{getattr(m, q).mean:.4g} ± {getattr(m, q).error:.2g}" for q in QUANTITIES]
        if m.uniform:
            pairs = comparison(m)
            ratios = ", ".join(f"{p.g}×{p.transport} {r['temperature']:.3g}" for p, r in pairs)
            best = min(pairs, key=lambda pr: pr[1]["distance"])
            nearest = f"{best[0].g}, {best[0].transport} ({best[1]['distance']:.3g})"
        else:
            ratios, nearest = "—", "—"
        lines.append(
            f"| {m.e:g} | {m.nu0:g} | " + " | ".join(cells) + f" | {scatter:.2g} | {m.verdict} "
            f"| {ratios} | {nearest} |"
        )
    for _, row in failed.iterrows():
        lines.append(f"\nNot run: e = {row['model.e']:g}, ν0 = {row['model.nu0']:g}, seed "
                     f"{row['initial.seed']}: {row['error']}")  # fmt: skip
    return "\n".join(lines) + "\n"


def grains(table: pd.DataFrame, spec: Sweep) -> pd.DataFrame:
    """A row per (e, ν0): the seeds' mean T and g(d⁺), each with an error bar that is the
    larger of the seeds' standard error (their spread over √n) and the blocking one of
    :func:`pooled`, and whether every seed was uniform shear."""
    rows = []
    for e, nu0, runs in points(table):
        m, _ = pooled(runs, spec)
        row = {"e": e, "nu0": nu0, "uniform": m.uniform}
        for q in ("temperature", "g_contact"):
            seeds = float(runs[q].std()) / math.sqrt(len(runs)) if len(runs) > 1 else 0.0
            row[q], row[f"{q}_err"] = getattr(m, q).mean, max(seeds, getattr(m, q).error)
        rows.append(row)
    return pd.DataFrame(rows)


def curves(e: float, nu: np.ndarray) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """Each closure's (ν0, T/(m γ̇² d²)) at restitution e, within its g's range."""
    out = {}
    for g in RADIAL_DISTRIBUTIONS:
        for transport in TRANSPORTS:
            closure = Closure(g=g, transport=transport)
            x = nu[nu < closure.nu_max]
            out[g, transport] = x, np.array([predict(closure, e, v).temperature for v in x])
    return out


G_COLOURS = {g: f"C{k}" for k, g in enumerate(RADIAL_DISTRIBUTIONS)}
TRANSPORT_LINES = {"garzo-dufty": "-", "paper": "--"}
TRANSPORT_NAMES = {"garzo-dufty": "Garzó–Dufty", "paper": "the paper's (1 − e² literal)"}
ERROR_BAR = "error bar: the larger of the seeds' and the blocking standard error"
CONTACT_TICKS = (1, 1.5, 2, 3, 5, 7, 10, 15, 20)
"""The labelled values of g(d⁺) on its logarithmic axis."""


def _model(spec: Sweep, data: pd.DataFrame) -> str:
    """The parameter point and the model, for the titles."""
    base, seeds = spec.base, len(spec.axes["initial.seed"])
    e, nu = sorted(data["e"].unique()), sorted(data["nu0"].unique())
    return (
        f"frictionless inelastic disks in uniform shear (LAMMPS, Hookean contacts, "
        f"k_n·d²/T_s = {number(base.stiffness)}, Lees–Edwards), N = {base.particles}, strain "
        f"{base.strain:g}, {seeds} seeds a point; e = {e[0]:g}–{e[-1]:g}, "
        f"ν0 = {nu[0]:g}–{nu[-1]:g}"
    )


def _grains(ax: Any, rows: pd.DataFrame, q: str, **style: Any) -> None:
    """The grains' points with their error bars; a state that is not uniform shear open."""
    for uniform, part in rows.groupby("uniform"):
        face = style.get("color", "k") if uniform else "none"
        label = style.pop("label", None) if uniform else "not uniform shear (not compared)"
        ax.errorbar(part["nu0"], part[q], yerr=part[f"{q}_err"], fmt="o", ms=4, mfc=face,
                    capsize=2, zorder=3, label=label, **style)  # fmt: skip


def panels_per_e(data: pd.DataFrame) -> tuple[list[float], Any, dict[str, Any]]:
    """The restitutions of the table (largest first), a figure and a panel per e (keys "0",
    "1", …; up to five, in two rows)."""
    values = sorted(data["e"].unique(), reverse=True)
    fig = figures.new_figure(10.0, 6.4)
    layout = (
        [["0", "1", "2"], ["3", "4", "."]] if len(values) > 3 else [list("012")[: len(values)]]
    )
    return values, fig, fig.subplot_mosaic(layout)


def plot_temperature(data: pd.DataFrame, spec: Sweep, path: Path) -> Path:
    """T/(m γ̇² d²) against ν0, a panel per e: the grains and every closure's curve."""
    values, fig, panels = panels_per_e(data)
    nu = np.linspace(0.8 * data["nu0"].min(), 0.72, 91)
    for k, e in enumerate(values):
        ax = panels[str(k)]
        for (g, transport), (x, t) in curves(e, nu).items():
            ax.plot(x, t, TRANSPORT_LINES[transport], color=G_COLOURS[g], lw=1.1,
                    label=f"g: {g}, transport: {TRANSPORT_NAMES[transport]}")  # fmt: skip
        _grains(ax, data[data["e"] == e], "temperature", color="k", label=f"grains ({ERROR_BAR})")
        ax.set_yscale("log")
        ax.set_title(f"e = {e:g}", fontsize=9)
        ax.set_xlabel("area fraction ν0")
        ax.set_ylabel("T/(m γ̇² d²)")
    handles, labels = panels["0"].get_legend_handles_labels()
    for ax in panels.values():  # an open marker may appear in any panel
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=7)
    figures.title(fig, "granular temperature: grains against each closure's prediction",
                  _model(spec, data))  # fmt: skip
    return figures.save(fig, path)


def plot_ratio(data: pd.DataFrame, spec: Sweep, path: Path) -> Path:
    """Each closure's T over the grains' at every uniform point, a panel per e: the verdict."""
    values, fig, panels = panels_per_e(data)
    for k, e in enumerate(values):
        ax = panels[str(k)]
        rows = data[(data["e"] == e) & data["uniform"]]
        for g in RADIAL_DISTRIBUTIONS:
            for transport in TRANSPORTS:
                closure = Closure(g=g, transport=transport)
                part = rows[rows["nu0"] < closure.nu_max]
                t = np.array([predict(closure, e, v).temperature for v in part["nu0"]])
                ratio = t / part["temperature"].to_numpy()
                error = ratio * part["temperature_err"].to_numpy() / part["temperature"].to_numpy()
                ax.errorbar(part["nu0"], ratio, yerr=error, fmt="o" + TRANSPORT_LINES[transport],
                            ms=3, lw=1.0, capsize=2, color=G_COLOURS[g],
                            label=f"g: {g}, transport: {TRANSPORT_NAMES[transport]}")  # fmt: skip
        ax.axhline(1.0, color="0.4", lw=0.8)
        ax.plot([], [], " ", label=f"{ERROR_BAR} of the grains' T")
        ax.set_title(f"e = {e:g}", fontsize=9)
        ax.set_xlabel("area fraction ν0")
        ax.set_ylabel("T predicted / T of the grains")
    fig.legend(*panels["0"].get_legend_handles_labels(), loc="outside lower center", ncols=2,
               fontsize=7)  # fmt: skip
    figures.title(fig, "each closure's temperature over the grains'", _model(spec, data))
    return figures.save(fig, path)


def plot_contact(data: pd.DataFrame, spec: Sweep, path: Path) -> Path:
    """g(d⁺) against ν0: the grains at each e and the g closures (which do not depend on e)."""
    fig = figures.new_figure(7.0, 5.6)
    ax = fig.subplots()
    nu = np.linspace(0.8 * data["nu0"].min(), 0.72, 141)
    for g, function in RADIAL_DISTRIBUTIONS.items():
        x = nu[nu < Closure(g=g).nu_max]
        ax.plot(x, function(x), color=G_COLOURS[g], lw=1.1, label=f"closure g(ν): {g}")
    markers = "osD^v"
    for k, e in enumerate(sorted(data["e"].unique(), reverse=True)):
        rows = data[data["e"] == e]
        ax.errorbar(rows["nu0"], rows["g_contact"], yerr=rows["g_contact_err"],
                    fmt=markers[k % len(markers)], ms=4, mfc="none", capsize=2,
                    color=f"C{k + len(G_COLOURS)}", label=f"grains, e = {e:g}")  # fmt: skip
    ax.plot([], [], " ", label=ERROR_BAR)
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(FixedLocator(CONTACT_TICKS))
    ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("area fraction ν0")
    ax.set_ylabel("pair correlation at contact g(d⁺)")
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncols=3, fontsize=7)
    figures.title(fig, "pair correlation at contact: grains against the g closures",
                  _model(spec, data))  # fmt: skip
    return figures.save(fig, path)


def main(argv: list[str] | None = None) -> Any:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path, help="the particle sweep's directory")
    parser.add_argument("--sweep", type=Path, default=SWEEP, help="its sweep file")
    parser.add_argument("--out", type=Path, default=Path("docs/particles_closures_generated.md"))
    parser.add_argument("--figures", type=Path, default=Path("docs/figures"))
    args = parser.parse_args(argv)
    table, spec = read(args.directory, args.sweep)
    shown = "examples/sweeps/particles_closures.toml" if args.sweep == SWEEP else args.sweep
    command = (
        f"granular-tdgl sweep {shown} --workers 1 --out DIR && python "
        "examples/particles_closures.py DIR"
    )
    args.out.write_text(markdown(table, spec, command))
    data = grains(table, spec)
    plot_temperature(data, spec, args.figures / "particles_temperature.png")
    plot_contact(data, spec, args.figures / "particles_contact.png")
    plot_ratio(data, spec, args.figures / "particles_ratio.png")
    return args.out


if __name__ == "__main__":
    main()
