"""2D hybrid run (eq:hybrid_GL5_red): what becomes of structure along the mean flow.

Run: ``python examples/shear_bands_2d.py [OUT.png] [--quick] [--no-gif]`` (default
docs/figures/shear_bands_2d.png, and shear_bands_2d.gif beside it when pillow is importable;
pillow is a dependency of matplotlib, so it normally is).

Coefficients: ``GranularShear(0.99, 0.4, 0.01).tdgl("analytic")``
(Table tab:TDGL_constants, q_x = q_c),
equation ``tdgl.HybridTDGL.from_coefficients``, axes (ξ, ζ), periodic, each side 4 critical
envelope lengths 2π/k_max (k_max = √(σ_c/d̄)). Initial state: seeded complex noise of rms
1e-3, Gaussian-filtered over 1/(2k_max) along both axes (``granular_tdgl.problem.noise``), so it
has structure along ξ on the scale of the envelope, as a real disturbance would.

Why the run starts at τ = t_safe, not at 0. For τ ≲ 0.38 the denominator of eqs. all_d1,
all_d2 passes through zero (poles) and d̄1 < 0 (anti-diffusion along ξ): the equation is
ill posed there, and ``tdgl.solve`` refuses a run from τ = 0 with ``tdgl.IllPosedError``.
Its ``t_safe`` is the time from which the run is admissible: the ξ-terms are dropped from
then on because ∫|d̄1|, |d̄2| over the rest of the run is below the solver's tolerance. The
script catches that error, prints it, and starts at its ``t_safe``. For what the skipped
early phase could have done along ξ, it prints L_ξ = √(2∫d̄1 dτ) over the well-posed part
before the first pole (the diffusion length along ξ that d̄1 > 0 would give).

Reconstruction (not from tdgl/reconstruct.py, which is built elsewhere):
ν(x, y) − ν0 = 2ε^{1/2} Re(A ν_qc e^{i k_c y}), with k_c = ε q_c, x = ξ/ε, y = ζ/ε, so
k_c y = q_c ζ, and ν_qc = ``flow.eigenvectors(q_c, "analytic").right[0]``. A is Fourier-
interpolated along ζ onto 4× finer points to resolve the carrier. The layering bands are
the stripes of e^{i q_c ζ}, parallel to the mean flow x; they are parallel *as bands* only
where A does not vary along ξ.

The measure of "bands parallel to the mean flow" is the ξ-coherence
C(τ) = Σ_ζ |⟨A⟩_ξ|² / Σ_{ξ,ζ} |A|² (1 when A is independent of ξ, ~1/N_ξ for independent
columns). What the equations give: once d̄1, d̄2 have decayed (here from t_safe on) the
equation has no ∂ξ term at all, so every ξ-column evolves on its own, ∂τA = σ_c A +
d̄∂ζ²A + β̄A|A|² + εγ̄A|A|⁴. Structure along ξ is neither smoothed nor removed; the
nonlinear terms (β̄, γ̄ > 0) even sharpen it, because the column with the largest amplitude
blows up first. The script reports C(τ) and says whether the bands end parallel to the flow.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pde

import tdgl
from coefficients import GranularShear
from granular_tdgl.problem import noise
from granular_tdgl.reconstruct import Carrier, area_fraction
from tdgl.analysis import figures

E, NU0, EPS = 0.99, 0.4, 0.01
NOISE = 1e-3
ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "docs" / "figures" / "shear_bands_2d.png"


def coherence(a: np.ndarray) -> float:
    """ξ-coherence Σ_ζ|⟨A⟩_ξ|² / Σ|A|² of a field A[ξ, ζ] (1: independent of ξ)."""
    return float(np.sum(np.abs(a.mean(axis=0)) ** 2) * a.shape[0] / np.sum(np.abs(a) ** 2))


def reconstruct(
    a: np.ndarray, zeta_length: float, nu_q: float, q_c: float, refine: int = 4
) -> np.ndarray:
    """ν − ν0 = 2ε^{1/2} Re(A ν_qc e^{i q_c ζ}) on a ζ grid ``refine`` times finer.

    The library's :func:`granular_tdgl.reconstruct.area_fraction` with ν0 = 0 and only ν_qc known.
    """
    carrier = Carrier(EPS, q_c, 0.0, (nu_q, math.nan, math.nan, math.nan))
    return area_fraction(a, (1.0, zeta_length), carrier, (1, refine)).nu


def bands_run(quick: bool = False, seed: int = 0) -> dict[str, object]:
    """Run the hybrid equation from t_safe to blow-up (or the end of the span).

    Args:
        quick: a small grid and fewer snapshots (for tests).
        seed: the noise seed.

    Returns:
        ``coefficients``, ``lengths`` (L_ξ, L_ζ), ``illposed`` (the refused run's message,
        intervals and t_safe), ``t_safe``, ``xi_diffusion_length``, ``times``, ``states``
        (A[ξ, ζ] per snapshot), ``coherence`` (per snapshot), ``blow_up`` (dict or None),
        ``info`` (solver diagnostics of the completed part, when available), ``nu_q``,
        ``q_c``.
    """
    flow = GranularShear(E, NU0, EPS)
    c = flow.tdgl("analytic")
    k_max = float(np.sqrt(c.sigma_c / c.d))
    side = 4 * 2 * np.pi / k_max
    shape = (16, 32) if quick else (48, 128)
    grid = pde.CartesianGrid([[0, side], [0, side]], list(shape), periodic=True)
    correlation = (0.5 / k_max, 0.5 / k_max)  # filters out |k| ≳ 2 k_max, as a band limit
    state = pde.ScalarField(grid, noise(grid, NOISE, seed, correlation))
    eq = tdgl.HybridTDGL.from_coefficients(c)
    span = 1e5 if quick else 2e5
    try:
        tdgl.solve(eq, state, (0.0, span))
        msg = "the hybrid run from τ = 0 was accepted; expected tdgl.IllPosedError"
        raise RuntimeError(msg)
    except tdgl.IllPosedError as err:
        illposed = {"message": str(err), "intervals": err.intervals, "t_safe": err.t_safe}
    t_safe = float(illposed["t_safe"])
    first_pole = float(illposed["intervals"][0][0])
    tau = np.linspace(0.0, first_pole, 4001)
    xi_length = float(np.sqrt(2 * np.trapezoid(c.d1(tau), tau)))
    end = span
    try:  # a first pass finds the stop time, to place the snapshots
        tdgl.solve(eq, state, (t_safe, span), amplitude_bound=1e3)
    except tdgl.BlowUpError as err:
        end = float(err.t)
    fractions = np.array(
        [0.0, 0.5, 0.8, 0.95, 0.99, 0.999]
        if quick
        else [0.0, 0.3, 0.6, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.998, 0.999]
    )
    times = (t_safe + fractions * (end - t_safe)).tolist()
    storage = pde.MemoryStorage()
    blow_up, info = None, {}
    try:
        final, info = tdgl.solve(
            eq,
            state,
            (t_safe, span),
            ret_info=True,
            amplitude_bound=1e3,
            tracker=[storage.tracker(times)],
        )
        storage.append(final, span)
    except tdgl.BlowUpError as err:
        blow_up = {"t": float(err.t), "cause": err.cause, "message": str(err)}
        storage.append(err.state, err.t)
    states = np.array([f.data for f in storage])
    q_c = float(flow.q_c)
    return {
        "coefficients": c,
        "lengths": (side, side),
        "illposed": illposed,
        "t_safe": t_safe,
        "xi_diffusion_length": xi_length,
        "times": np.array(storage.times),
        "states": states,
        "coherence": np.array([coherence(a) for a in states]),
        "blow_up": blow_up,
        "info": info,
        "nu_q": Carrier.from_flow(flow, q_c).nu_q,
        "q_c": q_c,
        "shape": shape,
    }


def _frame_indices(run: dict[str, object], count: int = 4) -> list[int]:
    """Snapshots to draw: the first, the last, and evenly chosen ones between."""
    n = len(run["times"])
    return sorted({round(float(i)) for i in np.linspace(0, n - 1, count)})


def plot(run: dict[str, object], out: Path) -> None:
    """Draw ν(x, y) − ν0 at several times and the ξ-coherence; write the PNG."""
    indices = _frame_indices(run)
    side_x, side_z = run["lengths"]
    fig = figures.new_figure(3.9 * len(indices), 6.6)
    axes = fig.subplots(2, len(indices), gridspec_kw={"height_ratios": [3, 1.4]})
    extent = (0, side_x / EPS / 1e3, 0, side_z / EPS / 1e3)
    for ax, i in zip(axes[0], indices, strict=True):
        nu = reconstruct(run["states"][i], side_z, run["nu_q"], run["q_c"])
        scale = np.abs(nu).max()
        image = ax.imshow(
            nu.T,
            origin="lower",
            extent=extent,
            aspect="auto",
            cmap="RdBu_r",
            vmin=-scale,
            vmax=scale,
            interpolation="nearest",
        )
        figures.colorbar(fig, image, ax, "δν = ν − ν0")
        ax.set_title(f"τ = {run['times'][i]:.5g}, C = {run['coherence'][i]:.2f}", fontsize=8)
        last = run["blow_up"] and i == len(run["times"]) - 1
        ax.set_xlabel(
            "x = ξ/ε (10³ diameters, flow →)" + ("\nBlowUpError.state" if last else ""),
            fontsize=8,
        )
        ax.tick_params(labelsize=7)
        if ax is not axes[0, 0]:
            ax.sharey(axes[0, 0])
            ax.tick_params(labelleft=False)
    axes[0, 0].set_ylabel("y = ζ/ε (10³ particle diameters)", fontsize=8)
    gs = axes[1, 0].get_gridspec()
    for ax in axes[1]:
        ax.remove()
    ax = fig.add_subplot(gs[1, :])
    ax.plot(run["times"], run["coherence"], "o-", ms=3)
    ax.axhline(1.0, color="0.5", ls="--", lw=0.6)
    ax.axhline(1.0 / run["shape"][0], color="0.5", ls=":", lw=0.6)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("τ = ε²t (scaled time)")
    ax.set_ylabel("ξ-coherence C\n(1: bands along the flow)")
    stop = (
        f"BlowUpError at τ = {run['blow_up']['t']:.6g}"
        if run["blow_up"]
        else "no blow-up in the span"
    )
    ax.set_title(
        f"started at t_safe = {run['t_safe']:.4g} (IllPosedError before); ξ-terms "
        f"dropped from then on; {stop}",
        fontsize=8,
    )
    figures.title(
        fig,
        "Reconstructed area fraction δν(x, y) = ν − ν0 = 2ε^½ Re(A ν_qc e^{i k_c y}) of the "
        "2D hybrid TDGL, each panel on its own colour scale",
        f"granular shear flow {figures.granular_point(E, NU0, EPS)}; "
        f"{figures.model_name('analytic')}",
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def write_gif(run: dict[str, object], out: Path) -> bool:
    """Write an animated GIF of ν(x, y) − ν0 with PillowWriter; False if pillow is absent."""
    if importlib.util.find_spec("PIL") is None:
        return False
    from matplotlib.animation import FuncAnimation, PillowWriter

    side_x, side_z = run["lengths"]
    fig, ax = plt.subplots(figsize=(3.2, 3.2))
    frames = [reconstruct(a, side_z, run["nu_q"], run["q_c"]) for a in run["states"]]
    image = ax.imshow(
        frames[0].T,
        origin="lower",
        extent=(0, side_x / EPS, 0, side_z / EPS),
        aspect="auto",
        cmap="RdBu_r",
    )
    ax.set_xlabel("x (mean flow →)", fontsize=7)
    ax.set_ylabel("y", fontsize=7)
    ax.tick_params(labelsize=6)

    def update(i: int) -> list:
        scale = np.abs(frames[i]).max()
        image.set_data(frames[i].T)
        image.set_clim(-scale, scale)
        ax.set_title(f"ν − ν0, τ = {run['times'][i]:.5g}", fontsize=7)
        return [image]

    animation = FuncAnimation(fig, update, frames=len(frames))
    animation.save(out, writer=PillowWriter(fps=2), dpi=60)
    plt.close(fig)
    return True


def main(argv: list[str] | None = None) -> dict[str, object]:
    """Command line: run, print the refusal, the coherence verdict, write PNG (and GIF)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--quick", action="store_true", help="small grid, short span")
    parser.add_argument("--no-gif", action="store_true", help="do not write the GIF")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    run = bands_run(args.quick, args.seed)
    plot(run, args.out)
    print(
        f"from τ = 0: IllPosedError, {len(run['illposed']['intervals'])} intervals, first "
        f"{run['illposed']['intervals'][0][:2]}; t_safe = {run['t_safe']:.6g}"
    )
    print(
        f"ξ-diffusion length √(2∫d̄1) before the first pole: {run['xi_diffusion_length']:.3g}"
        f" (grid spacing along ξ {run['lengths'][0] / run['shape'][0]:.3g})"
    )
    if run["blow_up"]:
        print(f"BlowUpError at τ = {run['blow_up']['t']:.6g}: {run['blow_up']['cause']}")
    skipped = run["info"].get("skipped") if isinstance(run["info"], dict) else None
    if skipped:
        print(f"solver skipped: {skipped}")
    c0, c1 = run["coherence"][0], run["coherence"][-1]
    verdict = "parallel to the mean flow" if c1 > 0.9 else "NOT parallel to the mean flow"
    print(
        f"ξ-coherence C: {c0:.3f} at t_safe → {c1:.3f} at τ = {run['times'][-1]:.6g}: "
        f"the bands end {verdict}"
    )
    print(f"wrote {args.out}")
    if not args.no_gif:
        gif = args.out.with_suffix(".gif")
        print(f"wrote {gif}" if write_gif(run, gif) else "pillow not importable: no GIF")
    return run


if __name__ == "__main__":
    main()
