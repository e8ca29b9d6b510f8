"""The 2D question: the shearing-box DNS of eq:hy1–eq:hy4 against the hybrid TDGL.

Run: ``python examples/shearing_box_2d.py [OUT.png] [--quick]`` (default
docs/figures/shearing_box_2d.png; prints the table of docs/hydro.md, "The 2D question").

One initial amplitude field Ā(ξ, ζ) — seeded complex noise of rms 10⁻², Gaussian-filtered over
one critical wavelength λ along both axes and kept in the envelope's band across the flow
(|k_ζ| < q_c/2) — starts three models at e = 0.99, ν0 = 0.4, ε = 0.01 in a box of 8λ × 4λ
(x along the flow, y across):

* the shearing-box DNS (:class:`hydro.ShearingBoxDNS`, 32 × 64 modes, ROS34PW2 at
  rtol 10⁻⁵), started on the layering carrier (:func:`hydro.box_amplitude.fields_from_amplitude`)
  and projected back onto the layering mode (:func:`hydro.box_amplitude.envelope`) at the
  times the box has been sheared by whole lengths (τ = n·ε L_x/L_y);
* the hybrid TDGL eq:hybrid_GL5_red with the paper's coefficients (Table tab:TDGL_constants,
  d̄1(τ), d̄2(τ) of eqs. all_d1, all_d2), integrated from τ = 0 through its ill-posed window
  (``allow_illposed=True``: the window is what is being tested);
* the same equation with the hydrodynamics' σ, d, β, γ (:func:`hydro.tdgl_coefficients`) and
  the paper's d̄1, d̄2.

The measures of the ξ-structure of Ā (coherence C, correlation length ℓ_ξ, band tilt, short-ξ
fraction) are those of :func:`hydro.box_amplitude.structure`.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np
import pde

import tdgl
from coefficients import GranularShear
from granular_tdgl.problem import noise
from hydro import ShearingBoxDNS, tdgl_coefficients
from hydro.blas import one_blas_thread
from hydro.box_amplitude import envelope, fields_from_amplitude, structure
from hydro.box_integrate import run
from tdgl.analysis import figures

E, NU0, EPS = 0.99, 0.4, 0.01
NOISE = 1e-2
ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "docs" / "figures" / "shearing_box_2d.png"
NAMES = ("nu", "u", "w", "theta")


def _tdgl_run(coefficients, state: pde.ScalarField, times: list[float]) -> dict:
    """The hybrid TDGL from τ = 0 with storage at ``times``; stops at |A| = 10 (blow-up)."""
    storage = pde.MemoryStorage()
    eq = tdgl.HybridTDGL.from_coefficients(coefficients)
    stop = None
    try:
        final = tdgl.solve(
            eq,
            state,
            (0.0, times[-1]),
            allow_illposed=True,
            amplitude_bound=10.0,
            tracker=[storage.tracker(times)],
        )
        if len(storage) < len(times):
            storage.append(final, times[-1])
    except tdgl.BlowUpError as err:
        stop = float(err.t)
    return {"tau": np.array(storage.times), "a": np.array([f.data for f in storage]),
            "blow_up": stop}  # fmt: skip


def compare(
    quick: bool = False, seed: int = 1, points: tuple[int, int] = (32, 64), tau_end: float = 6e4
) -> dict:
    """Run the three models from one Ā(ξ) (module docstring; ``quick``: a small box, the
    transient only). Returns their envelopes, diagnostics and the DNS's statistics."""
    flow = GranularShear(E, NU0, EPS)
    q = float(flow.q_c)
    wavelength = 2.0 * np.pi / (EPS * q)
    k = EPS * q
    mx, my = (2, 4) if quick else (8, 4)  # box lengths in wavelengths λ
    nx, ny = (8, 32) if quick else points
    box = ShearingBoxDNS(flow, (mx * wavelength, my * wavelength), (nx, ny))
    remap = EPS * mx / my  # τ between whole remaps: the laboratory grid is the sheared one
    transient = (np.arange(0, 5 if quick else 61) * remap).tolist()
    growth = (
        [] if quick else sorted({round(t / remap) * remap for t in np.geomspace(2, tau_end, 14)})
    )
    lengths = (EPS * mx * wavelength, EPS * my * wavelength)
    fine = pde.CartesianGrid([[0, lengths[0]], [0, lengths[1]]], [nx, ny], periodic=True)
    a0 = noise(fine, NOISE, seed, (EPS * wavelength, EPS * wavelength))
    index = np.fft.fftfreq(ny, 1.0 / ny)
    a0 = np.fft.ifft(np.fft.fft(a0, axis=1) * (np.abs(index) < 0.5 * my), axis=1)  # in the band
    a0 *= NOISE / np.sqrt(np.mean(np.abs(a0) ** 2))
    initial = fields_from_amplitude(box, a0, q)
    grid = pde.CartesianGrid([[0, lengths[0]], [0, lengths[1]]], [nx, 2 * my], periodic=True)
    rtol = 1e-3 if quick else 1e-5
    with one_blas_thread():
        first = run(box, initial, transient[-1], transient, rtol=rtol)
        frames = [{n: getattr(first, n)[i] for n in NAMES} for i in range(len(first.tau))]
        taus, stats = list(first.tau), dict(first.stats)
        if growth:
            start = frames[-1]
            shifted = [t - transient[-1] for t in growth]
            second = run(box, start, shifted[-1], shifted, rtol=rtol)
            frames += [{n: getattr(second, n)[i] for n in NAMES} for i in range(len(second.tau))]
            taus += [t + transient[-1] for t in second.tau]
            stats = {key: stats[key] + second.stats[key] for key in stats}
    shown = [int(np.argmin(np.abs(np.array(taus) - t))) for t in (0.0, 0.16, 0.5)]
    dns = np.array([envelope(box, f, q)[:, :: ny // (2 * my)] for f in frames])
    state = pde.ScalarField(grid, a0[:, :: ny // (2 * my)])
    paper = flow.tdgl("analytic")
    reduced = tdgl_coefficients(flow)
    mixed = dataclasses.replace(
        paper, sigma_c=reduced.sigma_c, d=reduced.d, beta=reduced.beta, gamma=reduced.gamma
    )
    times = transient + growth
    models = {
        "DNS": {"tau": np.array(taus), "a": dns, "blow_up": None},
        "TDGL, paper's coefficients": _tdgl_run(paper, state, times),
        "TDGL, hydrodynamic σ, d, β, γ": _tdgl_run(mixed, state, times),
    }
    dx = box.grid_.lengths[0] / nx
    for model in models.values():
        model["structure"] = [structure(a, dx, k) for a in model["a"]]
    window = tdgl.plan_hybrid(
        tdgl.HybridTDGL.from_coefficients(paper), grid.shape, grid.discretization,
        "spectral", (0.0, transient[-1]), hybrid_tol=1e-7, illposed="allow",
    ).wellposedness.intervals  # fmt: skip
    return {
        "models": models,
        "x": np.arange(nx) * dx,
        "y": np.arange(ny) * wavelength / ny,
        "frames": [frames[i] for i in shown],
        "frame_tau": [taus[i] for i in shown],
        "transient_end": transient[-1],
        "illposed": [(float(a), float(b)) for a, b, _ in window],
        "stats": stats,
        "box": (mx * wavelength, my * wavelength, nx, ny),
        "wavelength": wavelength,
        "rtol": rtol,
    }


def plot(data: dict, out: Path) -> None:
    """Draw ν − ν0 of the DNS, |Ā(ξ)| and the ξ-structure measures against τ; write the PNG."""
    fig = figures.new_figure(13.0, 7.4)
    axes = fig.subplots(2, 3)
    extent = (0, data["x"][-1] / 1e3, 0, data["box"][1] / 1e3)
    for ax, frame, tau in zip(axes[0], data["frames"], data["frame_tau"], strict=True):
        nu = frame["nu"]
        scale = np.abs(nu).max()
        image = ax.imshow(nu.T, origin="lower", extent=extent, aspect="auto", cmap="RdBu_r",
                          vmin=-scale, vmax=scale, interpolation="nearest")  # fmt: skip
        figures.colorbar(fig, image, ax, "δν = ν − ν0 (DNS)")
        ax.set_title(f"DNS, laboratory frame, τ = {tau:.3g}", fontsize=9)
        ax.set_xlabel("x (10³ particle diameters, flow →)")
        ax.set_ylabel("y (10³ particle diameters)")
    styles = {"DNS": "-", "TDGL, paper's coefficients": "--", "TDGL, hydrodynamic σ, d, β, γ": ":"}
    measures = [("coherence", "ξ-coherence C"), ("short", "short-ξ fraction of |Â|²")]
    for ax, (key, label) in zip(axes[1, :2], measures, strict=True):
        for name, model in data["models"].items():
            tau = model["tau"]
            keep = tau <= data["transient_end"] + 1e-9
            ax.plot(tau[keep], [s[key] for s in np.array(model["structure"])[keep]],
                    styles[name], marker=".", label=name)  # fmt: skip
        for a, b in data["illposed"]:
            ax.axvspan(a, b, color="0.85", zorder=0)
        ax.set_xlabel("τ = ε²t (grey: d̄1 < 0, the paper's ill-posed window)")
        ax.set_ylabel(label)
    ax = axes[1, 2]
    for name, model in data["models"].items():
        tau = model["tau"]
        keep = tau > 0
        ax.loglog(tau[keep], [s["rms"] for s in np.array(model["structure"])[keep]],
                  styles[name], marker=".", label=name)  # fmt: skip
    ax.set_xlabel("τ = ε²t")
    ax.set_ylabel("rms |Ā| (envelope of the layering mode)")
    figures.legend_below(fig, axes[1, 1], 3)
    lx, ly, nx, ny = data["box"]
    figures.title(
        fig,
        f"The 2D question: shearing-box DNS ({nx} × {ny} modes, box {lx:.5g} × {ly:.5g} "
        "particle diameters) against the hybrid TDGL, the paper's eq. (69), from one Ā(ξ)",
        figures.granular_point(E, NU0, EPS)
        + "; DNS: the paper's eqs. (1)–(3); TDGL: "
        + figures.model_name("analytic")
        + ", and the hydrodynamic σ, d, β, γ",
    )
    figures.save(fig, out)


def table(data: dict) -> list[str]:
    """The rows of docs/hydro.md's table: each model's measures at each output time."""
    rows = ["| model | τ | rms Ā | C | ℓ_ξ / λ | tilt (°) | short-ξ fraction |",
            "|---|---|---|---|---|---|---|"]  # fmt: skip
    wavelength = data["wavelength"]
    for name, model in data["models"].items():
        for tau, s in zip(model["tau"], model["structure"], strict=True):
            length = s["length"] / wavelength
            rows.append(f"| {name} | {tau:.4g} | {s['rms']:.3g} | {s['coherence']:.3f} | "
                        f"{length:.3g} | {s['tilt']:.2f} | {s['short']:.2e} |")  # fmt: skip
        if model["blow_up"] is not None:
            rows.append(f"| {name} | {model['blow_up']:.4g} | blow-up (|A| = 10) | | | | |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="a small box, the transient only")
    parser.add_argument("--points", type=int, nargs=2, default=(32, 64), help="N_x N_y")
    parser.add_argument("--tau-end", type=float, default=6e4, help="the last output time")
    args = parser.parse_args()
    data = compare(args.quick, points=tuple(args.points), tau_end=args.tau_end)
    plot(data, args.out)
    print("\n".join(table(data)))
    print(f"d̄1 < 0 (paper): {data['illposed']}")
    print(f"DNS statistics (rtol {data['rtol']:g}): {data['stats']}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
