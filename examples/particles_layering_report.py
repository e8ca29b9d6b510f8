"""The layering instability in grains against the hydrodynamics: the table and the figure.

    .venv/bin/python examples/particles_layering_report.py RUN [RUN ...]
        [--table docs/particles_layering_generated.md]
        [--figure docs/figures/particles_layering.png]

Each RUN is a directory written by ``examples/particles_layering.py`` (one seed of the same
column). The growth rates of the density's Fourier modes are fitted over the ensemble
(:func:`granular_tdgl.grains.layering.fit_growth`) and set beside each closure's σ(k) from
the hydrodynamics' 4×4 block (:func:`~granular_tdgl.grains.layering.hydro_rates`); the late
state's band (ν_max, ν_min, width, :func:`particles.column.band_shape`) beside the steady band
of the hydrodynamics (:mod:`hydro`'s 1D DNS run to its end state, same box, same closure).
"""

from __future__ import annotations

import argparse
import platform
import re
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from coefficients.closure import Closure
from granular_tdgl.grains import layering
from granular_tdgl.grains.column_files import ColumnRecord, read_column
from granular_tdgl.grains.tables import every_closure
from hydro.steady import Setting
from particles.column import BandShape, band_shape

LATE = 0.2
"""The last fraction of the common strain whose profiles make the late state."""
BANDS = (
    (Closure("torquato", "garzo-dufty"), 1),
    (Closure("torquato", "garzo-dufty"), 2),
    (Closure("torquato", "paper"), 1),
)
"""The (closure, box mode m) whose steady band is computed: Torquato's g, whose range reaches
the bands' density (up to its pole at random close packing, ν = 0.82)."""


@dataclass(frozen=True)
class Ensemble:
    """The seeds of one column, cut to their common strains."""

    e: float
    nu0: float
    height: float
    width: float
    particles: int
    strain: np.ndarray
    modes: np.ndarray  # (seeds, S, M)
    profiles: np.ndarray  # (seeds, S, layers)
    flow: np.ndarray  # (seeds, S, layers)
    temperature: np.ndarray  # (seeds, S)


def ensemble(runs: list[Path]) -> Ensemble:
    records: list[ColumnRecord] = [read_column(r) for r in runs]
    n = min(r.strain.size for r in records)
    made = records[0].made[1]
    value = {k: float(v) for k, v in re.findall(r"(\w+) = ([0-9.eE+-]+)", made)}
    box = re.search(r"box ([0-9.]+) x ([0-9.]+) d", made)
    return Ensemble(
        e=value["e"],
        nu0=value["nu0"],
        height=float(box.group(2)),
        width=float(box.group(1)),
        particles=int(value["particles"]),
        strain=records[0].strain[:n],
        modes=np.array([r.modes[:n] for r in records]),
        profiles=np.array([r.profiles[:n] for r in records]),
        flow=np.array([r.flow[:n] for r in records]),
        temperature=np.array([r.temperature[:n] for r in records]),
    )


def aligned_late_profile(ens: Ensemble) -> np.ndarray:
    """The late profiles of every seed, each shifted to put its band's centre mid-box, averaged."""
    late = ens.strain >= ens.strain[-1] * (1 - LATE)
    layers = ens.profiles.shape[2]
    out = []
    for seed in ens.profiles:
        for p in seed[late]:
            centre = band_shape(p, ens.height).centre
            shift = layers // 2 - int(centre / ens.height * layers)
            out.append(np.roll(p, shift))
    return np.mean(out, axis=0)


def hydro_band(
    ens: Ensemble, closure: Closure, mode: int, cache: Path
) -> tuple[np.ndarray, np.ndarray, str]:
    """The 1D DNS end state of mode ``mode`` (y, ν) in the same box, and how it ended; kept
    in ``cache`` (a run takes minutes)."""
    path = cache / f"hband_{closure.transport}_{closure.g_name}_{mode}.npz"
    if path.exists():
        kept = np.load(path)
        return kept["y"], kept["nu"], str(kept["message"])
    setting = Setting(
        e=ens.e,
        nu0=ens.nu0,
        eps=layering.EPS,
        box=ens.height,
        mode=mode,
        points=96,
        g=closure.g_name,
        transport=closure.transport,
        dissipation="literal",
    )
    run = setting.dns().run(amplitude=0.01, tau_end=3000.0)
    cache.mkdir(parents=True, exist_ok=True)
    np.savez(path, y=run.y, nu=run.nu, message=run.message)
    return run.y, run.nu, run.message


def smoothed(profiles: np.ndarray, layers: int = 6, samples: int = 4) -> np.ndarray:
    """Profiles averaged over ``layers`` neighbouring layers and ``samples`` samples."""
    s, n = profiles.shape
    cut = profiles[: s // samples * samples, : n // layers * layers]
    return cut.reshape(s // samples, samples, n // layers, layers).mean(axis=(1, 3))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--table", type=Path, default=Path("docs/particles_layering_generated.md"))
    parser.add_argument("--figure", type=Path, default=Path("docs/figures/particles_layering.png"))
    parser.add_argument("--fit-modes", type=int, default=3)
    parser.add_argument("--hydro-cache", type=Path, default=Path("hydro-bands"))
    a = parser.parse_args()
    ens = ensemble(a.runs)
    fits = layering.fit_growth(ens.strain, ens.modes[:, :, : a.fit_modes], ens.height)
    closures = [c for c in every_closure() if ens.nu0 < c.nu_max]
    wavelengths = [f.wavelength for f in fits]
    rates = {c.label: layering.hydro_rates(c, ens.e, ens.nu0, wavelengths) for c in closures}
    late = aligned_late_profile(ens)
    grains_band = band_shape(late, ens.height)
    bands = {}
    for closure, mode in BANDS:
        y, nu, message = hydro_band(ens, closure, mode, a.hydro_cache)
        bands[(closure.label, mode)] = (y, nu, band_shape(nu, ens.height, smoothing=1), message)
    write_table(a.table, ens, fits, rates, grains_band, bands, a.runs)
    figure(a.figure, ens, fits, closures, late, bands)


def write_table(path, ens, fits, rates, grains_band: BandShape, bands, runs) -> None:
    lines = [
        "# The layering instability in grains against the hydrodynamics",
        "",
        f"Generated by `python examples/particles_layering_report.py {' '.join(map(str, runs))}` "
        f"on {platform.machine()}, Python {platform.python_version()}.",
        "",
        f"Column: e = {ens.e}, ν0 = {ens.nu0}, L_x × L_y = {ens.width:.4g} × {ens.height:.4g} d, "
        f"N = {ens.particles}, {ens.modes.shape[0]} seeds to strain {ens.strain[-1]:g}; "
        f"fit window γ ∈ [{fits[0].window[0]:g}, {fits[0].window[1]:g}].",
        "",
        "Growth rates σ per unit strain (grains: the slope of ln|ρ_m(Δ)| over the lags "
        f"Δ ∈ [{layering.LAGS[0]:g}, {layering.LAGS[1]:g}], jackknife error over the seeds; "
        "hydrodynamics: the 4×4 block at k = 2πm/L_y, 1 − e² literal):",
        "",
        "| m | λ/d | grains | " + " | ".join(rates) + " |",
        "|---|---|---|" + "---|" * len(rates),
    ]
    for i, f in enumerate(fits):
        cells = [f"{r[i]:.3g}" for r in rates.values()]
        lines.append(
            f"| {f.mode} | {f.wavelength:.1f} | {f.sigma:.3g} ± {f.error:.2g} | "
            + " | ".join(cells)
            + " |"
        )
    boundary = ens.profiles[:, ens.strain >= layering.START].mean(axis=(0, 1))
    edge = max(1, round(5.0 / ens.height * boundary.size))
    near = np.concatenate((boundary[:edge], boundary[-edge:])).mean()
    lines += [
        "",
        f"Mean ν over every sample after strain {layering.START:g} and every seed, not centred: "
        f"{near:.3f} within 5 d of the Lees–Edwards boundary (y = 0 ≡ L_y), "
        f"{boundary[edge:-edge].mean():.3f} elsewhere.",
        "",
        "Late state (the last 20 % of the strain, each profile centred on its band):",
        "",
    ]
    lines += ["| state | ν_max | ν_min | width/d |", "|---|---|---|---|"]
    lines.append(
        f"| grains | {grains_band.nu_max:.3f} | {grains_band.nu_min:.3f} | "
        f"{grains_band.width:.1f} |"
    )
    for (label, mode), (_, _, shape, message) in bands.items():
        lines.append(
            f"| hydrodynamics, {label}, m = {mode} | {shape.nu_max:.3f} | {shape.nu_min:.3f} | "
            f"{shape.width:.1f} ({message[:60]}) |"
        )
    path.write_text("\n".join(lines) + "\n")


def figure(path, ens, fits, closures, late, bands) -> None:
    fig, ax = plt.subplots(2, 2, figsize=(12, 10), layout="constrained")
    inside = (ens.strain >= fits[0].window[0]) & (ens.strain <= fits[0].window[1])
    for f in fits:
        delta, rho = layering.correlation(ens.strain[inside], ens.modes[:, inside, f.mode - 1])
        (line,) = ax[0, 0].semilogy(delta, rho, "o", ms=3, label=f"m = {f.mode}")
        c = np.exp(np.mean(np.log(rho) - f.sigma * delta))
        ax[0, 0].semilogy(delta, c * np.exp(f.sigma * delta), "-", color=line.get_color())
    ax[0, 0].set(
        xlabel="lag Δ (strain)",
        ylabel="|ρ_m(Δ)|, the modes' correlation over the seeds",
        title=f"grains: σ_m from the slope (strain {fits[0].window[0]:g}–{fits[0].window[1]:g})",
    )
    ax[0, 0].legend(title="mode (line: fitted slope σ_m)", fontsize=8)
    k = np.linspace(2 * np.pi / ens.height * 0.8, 2 * np.pi / 20.0, 60)
    styles = {"henderson": "-", "scaled-particle": "--", "torquato": ":", "luding": "-."}
    colours = {"paper": "tab:red", "garzo-dufty": "tab:blue"}
    for c in closures:
        rates = [1e3 * layering.hydro_rate(c, ens.e, ens.nu0, 2 * np.pi / q) for q in k]
        ax[0, 1].plot(k, rates, styles[c.g_name], color=colours[c.transport], label=c.label, lw=1)
    ax[0, 1].errorbar(
        [2 * np.pi / f.wavelength for f in fits],
        [1e3 * f.sigma for f in fits],
        yerr=[1e3 * f.error for f in fits],
        fmt="ko",
        label="grains",
    )
    ax[0, 1].axhline(0.0, color="0.6", lw=0.5)
    ax[0, 1].set(
        xlabel="k d (k = 2πm/L_y)",
        ylabel="10³ σ per unit strain",
        ylim=(-3.0, 4.0),
        title="σ(k): grains, and the hydrodynamics with 1 − e²",
    )
    ax[0, 1].legend(fontsize=7, ncols=2, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    seed0 = smoothed(ens.profiles[0])
    image = ax[1, 0].imshow(
        seed0.T,
        origin="lower",
        aspect="auto",
        extent=(ens.strain[0], ens.strain[-1], 0.0, ens.height),
        cmap="viridis",
    )
    fig.colorbar(image, ax=ax[1, 0], label="area fraction ν (mean over 4 d and strain 20)")
    ax[1, 0].set(xlabel="strain γ̇t", ylabel="y/d", title="grains, seed 0: ν(y, γ)")
    y = (np.arange(late.size) + 0.5) * ens.height / late.size
    ax[1, 1].plot(y, late, "k", label="grains (late, centred, seed mean)")
    boundary = ens.profiles[:, ens.strain >= layering.START].mean(axis=(0, 1))
    ax[1, 1].plot(
        y,
        boundary,
        color="0.55",
        label="grains, every sample, not centred (y = 0: the LE boundary)",
    )
    for (label, mode), (yh, nu, _, _) in bands.items():
        shift = ens.height / 2 - band_shape(nu, ens.height, smoothing=1).centre
        ax[1, 1].plot((yh + shift) % ens.height, nu, ".", ms=2, label=f"hydro {label}, m = {mode}")
    ax[1, 1].set(
        xlabel="y/d (each state centred on its band)",
        ylabel="area fraction ν",
        title=f"grains at strain {ens.strain[-1]:g}; steady bands",
        ylim=(0.2, 1.0),
    )
    ax[1, 1].legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    fig.suptitle(
        f"Layering in grains: frictionless disks, e = {ens.e}, ν0 = {ens.nu0}, "
        f"{ens.width:.3g} × {ens.height:.3g} d, N = {ens.particles}, "
        f"{ens.modes.shape[0]} seeds"
    )
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
