"""1D layering from seeded noise: selection of the envelope and, for the granular
coefficients, the approach to blow-up as the run itself reports it.

Run: ``python examples/layering_growth.py [OUT.png] [--model granular|generic] [--quick]``
(default docs/figures/layering_growth_<model>.png).

``--model granular`` (default): eq:GL5_red (first line) with the closed-form coefficients
of ε = 0.01, e = 0.99, ν0 = 0.4 (``GranularShear(...).tdgl()``): σ_c ≈ 9.5e-5, d̄ ≈ 0.56,
β̄ > 0 and γ̄ > 0, so nothing saturates. Envelope modes e^{ikζ} grow at σ_c − d̄k², i.e. only
|k| < k_max = √(σ_c/d̄) ≈ 0.013 grow (critical envelope length 2π/k_max ≈ 484); the domain
holds 8 such lengths and the run spans τ up to 2e5, long enough for the run to stop. The
ETDRK4 solver stops with :class:`tdgl.BlowUpError` (max|A| past ``amplitude_bound`` or a
collapsed step); its time, cause and last valid state are drawn and printed.

``--model generic``: σ = 1, d = 1, β = −1, γ = 0 (a supercritical, saturating model, for
comparison): the same selection of |k| < k_max = 1, then saturation at the steady amplitude
|A|² = σ/|β| = 1 given by :func:`tdgl.steady_states`.

Panels: (a) |A|(ζ) at several times (log scale); (b) the envelope spectrum |Â(k)|² at the
same times, with the linear prediction |Â(k, 0)|² e^{2(σ − dk²)τ} (dashed) for the early
times and k_max marked: the spectrum narrows onto the band |k| < k_max, then onto k → 0;
(c) max|A| and the rms of A against τ with the linear growth e^{σ τ}.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pde
from matplotlib import colormaps

import tdgl
from coefficients import GranularShear, TDGLCoefficients
from tdgl.analysis import figures

ROOT = Path(__file__).resolve().parents[1]
NOISE = 1e-3


def coefficients(model: str) -> TDGLCoefficients:
    """The TDGL coefficients of the model ("granular" or "generic")."""
    if model == "granular":
        return GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl("analytic")
    if model == "generic":
        return TDGLCoefficients(sigma_c=1.0, d=1.0, beta=-1.0, gamma=0.0, route="generic")
    msg = f"model = {model!r} is not 'granular' or 'generic'"
    raise ValueError(msg)


def growth_run(model: str = "granular", quick: bool = False, seed: int = 0) -> dict[str, object]:
    """Run the 1D layering equation from seeded complex noise of amplitude 1e-3.

    Args:
        model: "granular" or "generic" (see the module docstring).
        quick: a smaller grid and fewer snapshots (for tests).
        seed: the noise seed.

    Returns:
        ``coefficients``; ``zeta``, ``k`` (envelope wave numbers, FFT order), ``k_max``;
        ``times`` and ``states`` (complex, one row per snapshot, including the last valid
        state of a blow-up; granular snapshots sit at fixed fractions of the stop time of a
        first, identical pass); ``trace_t``, ``trace_max``, ``trace_rms``, ``trace_mean``
        (|⟨A⟩|, the k = 0 mode); ``blow_up`` (None or
        a dict with ``t``, ``cause``, ``message``, ``max``); ``steady_amplitude`` (√|A|² of the
        stable steady branch, NaN if none); ``info`` (the solver diagnostics, or {}).
    """
    c = coefficients(model)
    sigma, d = float(c.sigma_c), float(c.d)
    k_max = float(np.sqrt(sigma / d))
    length = 8 * 2 * np.pi / k_max
    n = 64 if quick else 256
    span = (2e5 if model == "granular" else 40.0) * (0.5 if quick else 1.0)
    grid = pde.CartesianGrid([[0.0, length]], [n], periodic=True)
    rng = np.random.default_rng(seed)
    noise = NOISE * (rng.standard_normal(n) + 1j * rng.standard_normal(n)) / np.sqrt(2)
    state = pde.ScalarField(grid, noise)
    eq = tdgl.LayeringTDGL.from_coefficients(c)
    fractions = np.array([0.0, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99, 0.999, 1.0])
    if model == "generic":
        fractions = np.array([0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.6, 1.0])
    end = span
    if model == "granular":  # a first pass finds where the run stops, to place snapshots
        try:
            tdgl.solve(eq, state, span, tolerance=1e-6, amplitude_bound=1e3)
        except tdgl.BlowUpError as err:
            end = float(err.t)
    storage = pde.MemoryStorage()
    trace: list[tuple[float, float, float, float]] = []

    def record(field: pde.ScalarField, t: float) -> None:
        a = np.abs(field.data)
        trace.append(
            (t, float(a.max()), float(np.sqrt(np.mean(a**2))), float(np.abs(field.data.mean())))
        )

    trackers = [
        storage.tracker(interrupts=(fractions[:-1] * end).tolist()),
        pde.CallbackTracker(record, interrupts=end / (50 if quick else 400)),
    ]
    blow_up, info = None, {}
    try:
        final, info = tdgl.solve(
            eq, state, span, tolerance=1e-6, ret_info=True, tracker=trackers, amplitude_bound=1e3
        )
        storage.append(final, span)
    except tdgl.BlowUpError as err:
        last = np.asarray(err.state.data)
        blow_up = {
            "t": float(err.t),
            "cause": err.cause,
            "message": str(err),
            "max": float(np.abs(last).max()),
        }
        storage.append(err.state, err.t)
        record(err.state, err.t)
    steady = tdgl.steady_states(sigma, float(c.beta), float(c.gamma), float(c.eps), d=d)
    node = steady.amplitude2[1]
    trace_arr = np.array(trace)
    return {
        "model": model,
        "coefficients": c,
        "zeta": grid.axes_coords[0],
        "k": 2 * np.pi * np.fft.fftfreq(n, d=length / n),
        "k_max": k_max,
        "times": np.array(storage.times),
        "states": np.array([f.data for f in storage]),
        "trace_t": trace_arr[:, 0],
        "trace_max": trace_arr[:, 1],
        "trace_rms": trace_arr[:, 2],
        "trace_mean": trace_arr[:, 3],
        "blow_up": blow_up,
        "steady_amplitude": float(np.sqrt(node)) if steady.stable[1] else float("nan"),
        "info": info,
    }


def linear_prediction(run: dict[str, object], index: int) -> np.ndarray:
    """|Â(k, τ)|² = |Â(k, 0)|² e^{2(σ − dk²)τ} for the snapshot ``index`` (linear theory)."""
    c = run["coefficients"]
    a0 = np.fft.fft(run["states"][0])
    rate = float(c.sigma_c) - float(c.d) * run["k"] ** 2
    return np.abs(a0) ** 2 * np.exp(2 * rate * run["times"][index])


def linear_trace(run: dict[str, object]) -> np.ndarray:
    """Mask of the trace times while max|A| < 0.1 √|σ/β| (the linear phase)."""
    c = run["coefficients"]
    return run["trace_max"] < 0.1 * np.sqrt(abs(float(c.sigma_c) / float(c.beta)))


def plot(run: dict[str, object], out: Path) -> None:
    """Draw the three panels of a :func:`growth_run` and write the PNG."""
    c, times, states = run["coefficients"], run["times"], run["states"]
    k, order = run["k"], np.argsort(run["k"])
    fig = figures.new_figure(7.5, 9.5)
    ax_a, ax_s, ax_t = fig.subplots(3, 1)
    colours = colormaps["viridis"](np.linspace(0, 0.95, len(times)))
    linear = np.abs(states).max(axis=1) < 0.1 * np.sqrt(abs(float(c.sigma_c) / float(c.beta)))
    for i, (t, a, colour) in enumerate(zip(times, states, colours, strict=True)):
        tag = "(BlowUpError.state)" if run["blow_up"] and i == len(times) - 1 else ""
        ax_a.semilogy(run["zeta"], np.abs(a), color=colour, lw=1, label=f"τ = {t:.4g} {tag}")
        spectrum = np.abs(np.fft.fft(a)) ** 2
        top = spectrum.max()
        ax_s.semilogy(k[order], spectrum[order] / top, color=colour, lw=1)
        if linear[i] and i > 0:
            ax_s.semilogy(
                k[order], linear_prediction(run, i)[order] / top, "--", color=colour, lw=0.8
            )
    if np.isfinite(run["steady_amplitude"]):
        ax_a.axhline(
            run["steady_amplitude"],
            color="k",
            ls="--",
            lw=0.8,
            label=f"steady |A| = {run['steady_amplitude']:.3g}",
        )
    ax_a.set_xlabel("ζ = εy (scaled length across the flow)")
    ax_a.set_ylabel("|A| (scaled amplitude)")
    figures.legend_below(fig, ax_a)
    for sign in (-1, 1):
        ax_s.axvline(sign * run["k_max"], color="C3", lw=0.8)
    ax_s.set_xlim(-6 * run["k_max"], 6 * run["k_max"])
    ax_s.set_ylim(1e-6, 3)
    ax_s.set_xlabel("envelope wave number k (per unit ζ)")
    ax_s.set_ylabel(r"$|\hat A(k)|^2$ / its maximum")
    ax_s.set_title(
        r"selection: red lines $\pm k_{max} = \sqrt{\sigma/d}$ = "
        f"{run['k_max']:.3g}; dashed: linear theory",
        fontsize=9,
    )
    ax_t.semilogy(run["trace_t"], run["trace_max"], "C0-", label="max|A|")
    ax_t.semilogy(run["trace_t"], run["trace_rms"], "C2-", label="rms A")
    ax_t.semilogy(run["trace_t"], run["trace_mean"], "C1-", label=r"$|\langle A\rangle|$ (k = 0)")
    t_lin = run["trace_t"][linear_trace(run)]
    ax_t.semilogy(
        t_lin,
        run["trace_mean"][0] * np.exp(float(c.sigma_c) * t_lin),
        "k--",
        lw=0.8,
        label=r"$|\langle A\rangle(0)|\,e^{\sigma\tau}$",
    )
    if run["blow_up"]:
        b = run["blow_up"]
        ax_t.axvline(b["t"], color="C3", lw=0.8)
        ax_t.set_title("BlowUpError at τ = {:.6g}: {}".format(b["t"], b["cause"]), fontsize=8)
    elif np.isfinite(run["steady_amplitude"]):
        ax_t.axhline(
            run["steady_amplitude"],
            color="k",
            ls=":",
            lw=0.8,
            label="steady amplitude (tdgl.steady_states)",
        )
    ax_t.set_xlabel("τ = ε²t (scaled time)")
    ax_t.set_ylabel("|A| over the domain")
    ax_t.legend(fontsize=7)
    terms = (
        f"σ = {float(c.sigma_c):.4g}, d = {float(c.d):.4g}, β = {float(c.beta):.4g}, "
        f"εγ = {float(c.eps) * float(c.gamma):.4g}"
    )
    point = (
        f"granular shear flow {figures.granular_point(0.99, 0.4, 0.01)}: {terms} "
        f"({figures.model_name('analytic')})"
        if run["model"] == "granular"
        else f"generic model {terms}"
    )
    figures.title(fig, "1D layering TDGL (the paper's eq. (61)) from seeded noise", point)
    out.parent.mkdir(parents=True, exist_ok=True)
    figures.save(fig, out, dpi=100)


def main(argv: list[str] | None = None) -> dict[str, object]:
    """Command line: run, print the outcome (blow-up report or steady amplitude), write PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=None)
    parser.add_argument("--model", choices=("granular", "generic"), default="granular")
    parser.add_argument("--quick", action="store_true", help="small grid, short span")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    out = args.out or ROOT / "docs" / "figures" / f"layering_growth_{args.model}.png"
    run = growth_run(args.model, args.quick, args.seed)
    plot(run, out)
    print(
        f"{args.model}: k_max = {run['k_max']:.4g}, domain = 8 critical lengths "
        f"({run['zeta'][-1] + run['zeta'][0]:.4g} in ζ)"
    )
    if run["blow_up"]:
        b = run["blow_up"]
        print(
            f"BlowUpError at τ = {b['t']:.6g} (max|A| of BlowUpError.state "
            f"{b['max']:.3g}): {b['message']}"
        )
    else:
        final = np.abs(run["states"][-1])
        print(
            f"no blow-up; final mean |A| = {final.mean():.4f}, steady amplitude "
            f"(tdgl.steady_states) = {run['steady_amplitude']:.4f}"
        )
    print(f"wrote {out}")
    return run


if __name__ == "__main__":
    main()
