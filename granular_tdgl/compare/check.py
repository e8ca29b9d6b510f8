"""``granular-tdgl hydro-check``: the TDGL held against the hydrodynamics it was derived from.

Runs the layering DNS of eq:hy1–eq:hy4 (:mod:`hydro`) and the spatially uniform TDGL
(eq:GL5_red, first line; with ∂_ζ Ā = 0 it is the ODE dĀ/dτ = σĀ + βĀ|Ā|² + εγĀ|Ā|⁴) with the
paper's coefficients (Table tab:TDGL_constants) and with the coefficients of the numerical
reduction to fifth order (:func:`hydro.tdgl_coefficients`), all from the same Ā(0). Writes
``table.md`` and three PNGs to ``--out``. Uses :mod:`hydro`, :mod:`coefficients` and the
carrier of :mod:`granular_tdgl.reconstruct` (no py-pde).

Two amplitudes are reported, under two names that are never mixed (docs/hydro.md):

* the *nonlinear departure*: the first τ at which the DNS growth rate d ln|Ā|/dτ is
  :data:`DEPARTURE` (10 %) off σ — the nonlinear terms then matter for the growth;
* the *validity bound*: the max|Ā| at which a field is ``stop.validity`` (10 %) off its base
  value, where ``granular-tdgl run`` stops
  (:meth:`~granular_tdgl.reconstruct.Carrier.validity_bound`),
  and when the DNS amplitude reaches it.

Before any work a ``--points`` whose dense Jacobian and Radau factors
(:func:`hydro.integrate.run_memory`) need more than half of the memory available is refused;
while it works a progress bar on stderr (``--no-progress``: none) follows the DNS in τ and
names the phase (reduction, DNS, TDGL, figures).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad, solve_ivp
from tqdm import tqdm

from coefficients import GranularShear
from coefficients.closure import Closure
from coefficients.domain import check_wavenumber
from coefficients.radial import NU_HEXAGONAL
from foundation.memory import check_memory
from hydro import (
    DNSRun,
    LayeringDNS,
    TooFewSamplesError,
    fit_cubic,
    pressure_cubic,
    tdgl_coefficients,
)
from hydro.fit import MIN_SAMPLES
from hydro.integrate import run_memory

from ..closure_args import closure_from, dissipation_line
from ..lock import output_lock
from ..reconstruct import Carrier
from ..scene import Stop

OUTPUTS = ("table.md", "amplitude.png", "growth.png", "profiles.png")
"""The files a check writes into ``--out``."""

#: where the layering mode is stable the box holds the wavelength of q_c(ν0 = 0.4)
NU0_REFERENCE = 0.4
OUTPUTS_DNS = 401
"""Output times of the DNS (:func:`hydro.integrate.run`'s default)."""
DEPARTURE = 0.1
"""The nonlinear departure: the DNS growth rate this fraction off σ."""


@dataclass(frozen=True)
class TDGLRun:
    """|Ā|(τ) of the uniform TDGL and its blow-up time (inf if none)."""

    label: str
    tau: np.ndarray
    amplitude: np.ndarray
    blow_up: float


def uniform_tdgl(
    label: str, sigma: float, beta: float, quintic: float, a0: float, tau_end: float
) -> TDGLRun:
    """R = |Ā|²: dR/dτ = 2R(σ + βR + εγR²); blow-up time ∫_{R0}^∞ dR/(2R f(R)) if f > 0."""

    def f(r: float) -> float:
        return sigma + beta * r + quintic * r * r

    r0 = a0 * a0
    roots = np.roots([quintic, beta, sigma]) if quintic else np.roots([beta, sigma])
    real = [x.real for x in np.atleast_1d(roots) if abs(x.imag) < 1e-12 and x.real > r0]
    grows_forever = f(r0) > 0 and not real and (quintic > 0 or (quintic == 0 and beta > 0))
    blow_up = np.inf
    if grows_forever:
        blow_up = quad(lambda r: 1.0 / (2.0 * r * f(r)), r0, np.inf, limit=200)[0]
    end = min(tau_end, 0.9999 * blow_up) if np.isfinite(blow_up) else tau_end

    def rhs(_t: float, s: np.ndarray) -> np.ndarray:  # s = ln R
        return np.array([2.0 * f(np.exp(s[0]))])

    sol = solve_ivp(rhs, (0.0, end), [np.log(r0)], rtol=1e-10, atol=1e-12, dense_output=True)
    tau = np.linspace(0.0, sol.t[-1], 400)
    return TDGLRun(label, tau, np.exp(0.5 * sol.sol(tau)[0]), float(blow_up))


def _departure(run: DNSRun, sigma: float, tolerance: float = DEPARTURE) -> tuple[float, float]:
    """The nonlinear departure: the first τ where |d ln|Ā|/dτ − σ| > tolerance·|σ|, and |Ā|
    there (NaN if never)."""
    off = np.flatnonzero(np.abs(run.growth - sigma) > tolerance * abs(sigma))
    if off.size == 0:
        return float("nan"), float("nan")
    return float(run.tau[off[0]]), float(abs(run.amplitude[off[0]]))


def _default_q(flow: GranularShear, e: float, eps: float) -> tuple[float, str]:
    if bool(flow.layering_unstable):
        return float(flow.q_c), "q_c (closed form)"
    ref = GranularShear(
        e=e, nu0=NU0_REFERENCE, eps=eps, g=flow.closure.g, transport=flow.transport
    )
    return float(ref.q_c), f"q_c at nu0 = {NU0_REFERENCE} (the mode is stable here)"


FLAGS = (
    ("tau_end = ", "--tau-end "),
    ("nu_max = ", "--nu-max "),
    ("points = ", "--points "),
    ("amplitude = ", "--amplitude "),
    ("eps*q = ", "--eps × --q = "),
    ("q = ", "--q "),
)
"""The library's parameter names in an error, and the flags that set them."""


def main(args: argparse.Namespace) -> int:
    """Run the check and write the table and the figures (one writer per folder); returns 0.

    The parameters and the size are checked before ``--out`` is made. A refusal of the
    library (:mod:`hydro`) names its parameter (``tau_end = -5.0 …``); it is reworded with the
    flag (``--tau-end -5.0 …``), so that the advice is in command-line terms.
    """
    try:
        return _main(args)
    except (ValueError, TypeError) as err:
        text = str(err)
        for name, flag in FLAGS:
            if text.startswith(name):
                raise ValueError(flag + text[len(name) :]) from None
        raise


def _main(args: argparse.Namespace) -> int:
    closure = closure_from(args)
    flow = GranularShear(
        e=args.e, nu0=args.nu0, eps=args.eps, g=closure.g, transport=closure.transport
    )
    if args.q is not None:
        check_wavenumber("--q", args.q, args.eps)
    if args.nu_max:  # 0: never stop; values up to ν0 the library refuses, naming ν0
        _check_nu_max(args.nu_max, closure)
    if args.points > 0:  # other values: LayeringDNS says why
        check_memory("--points", args.points, run_memory(args.points, OUTPUTS_DNS))
    q, q_note = (args.q, "given") if args.q is not None else _default_q(flow, args.e, args.eps)
    dns = LayeringDNS(flow, points=args.points, q=q)
    with output_lock(args.out):
        existing = [n for n in OUTPUTS if (args.out / n).exists()]
        if existing and not args.overwrite:
            msg = (
                f"--out {str(args.out)!r} already holds {', '.join(existing)}; pass "
                "--overwrite to replace them"
            )
            raise ValueError(msg)
        return _check(args, dns, q_note)


def _check_nu_max(nu_max: float, closure: Closure) -> None:
    """--nu-max at most where g diverges and at most hexagonal close packing of disks."""
    cap = min(closure.pole, NU_HEXAGONAL)
    if not nu_max <= cap:
        why = (
            "hexagonal close packing of disks"
            if cap == NU_HEXAGONAL
            else f"where g = {closure.g_name} diverges"
        )
        msg = (
            f"--nu-max {nu_max!r} is not an area fraction the DNS can reach: at most "
            f"{cap:.4g} ({why}; the top of g's range, the default, is {closure.nu_max:g}), "
            "or 0 to never stop"
        )
        raise ValueError(msg)


def _check(args: argparse.Namespace, dns: LayeringDNS, q_note: str) -> int:
    """The check itself."""
    flow, q = dns.flow, dns.q
    bar = _progress(args)
    try:
        lc = dns.landau()
        sigma = lc.sigma
        tau_end = args.tau_end if args.tau_end is not None else 12.0 / abs(sigma)
        top = dns.closure.nu_max
        nu_max = top if args.nu_max is None else None if args.nu_max == 0 else args.nu_max

        def advance(tau: float) -> None:  # called once the run has accepted its arguments
            if bar.total != tau_end:
                bar.reset(total=tau_end)
                bar.set_postfix_str(f"DNS, N = {dns.points}")
            bar.update(tau - bar.n)

        run = dns.run(
            amplitude=args.amplitude,
            tau_end=tau_end,
            nu_max=nu_max,
            outputs=OUTPUTS_DNS,
            progress=advance,
        )
        _dns_done(bar, run)
        try:
            fit = fit_cubic(run, sigma, amplitude_max=max(1.0, 1.01 * args.amplitude))
        except TooFewSamplesError as err:
            msg = (
                f"--tau-end {tau_end:g}: the DNS outputs are evenly spaced to --tau-end, and "
                f"only {err.samples} of them had |Ā| ≤ {err.amplitude_max:g} before the DNS "
                f"ended (τ = {run.tau[-1]:.4g}: {run.status}); the cubic fit needs "
                f"{MIN_SAMPLES}: choose a shorter --tau-end (default 12/σ = "
                f"{12.0 / abs(sigma):.4g}) or a smaller --amplitude"
            )
            raise ValueError(msg) from None
        paper = flow.amplitude("analytic", q=q)
        lapack = flow.amplitude("numeric", q=q)
        bar.set_postfix_str("reduction to 5th order, uniform TDGL")
        reduced = tdgl_coefficients(flow, q=q)
        tdgls = _tdgl_runs(args, flow, paper, reduced, tau_end)
        table = _table(args, q, q_note, dns, lc, run, fit, paper, lapack, tdgls, reduced)
        (args.out / "table.md").write_text(table)
        bar.set_postfix_str("figures")
        _figures(args, q, dns, lc, run, paper, tdgls, tau_end)
    finally:
        bar.close()
    print(table)
    print(f"wrote {args.out / 'table.md'} and 3 PNGs")
    return 0


def _progress(args: argparse.Namespace) -> tqdm:
    """The bar (stderr, as ``run``'s): τ of the DNS, the phase in its postfix."""
    return tqdm(
        total=1.0,
        unit="τ",
        desc="hydro-check",
        disable=args.no_progress,
        postfix="linearisation, cubic reduction",
        bar_format="{l_bar}{bar}| τ {n:.4g}/{total:.4g} [{elapsed}<{remaining}{postfix}]",
    )


def _dns_done(bar: tqdm, run: DNSRun) -> None:
    """The DNS part of the bar ends full where the DNS ended (early or at --tau-end), saying
    why it ended."""
    ended = {
        "nu_max": f"DNS stopped at ν_max = {run.nu_max[-1]:.3g} (top of g's range)",
        "steady": "DNS steady",
        "tau_end": "DNS at --tau-end",
        "failed": "DNS failed (see the table)",
    }
    bar.total = bar.n = float(run.tau[-1])
    bar.set_description(f"hydro-check, {ended[run.status]}")


def _tdgl_runs(
    args: argparse.Namespace, flow: GranularShear, paper, reduced, tau_end: float
) -> list[TDGLRun]:
    """The uniform TDGL with the paper's and the reduced coefficients, from Ā(0)."""
    eps = float(flow.eps)
    return [
        uniform_tdgl(
            "TDGL, paper (Table 2)",
            float(paper.sigma_c),
            float(paper.beta),
            eps * float(paper.gamma),
            args.amplitude,
            tau_end,
        ),
        uniform_tdgl(
            "TDGL, reduced (hydro)",
            reduced.sigma_c,
            reduced.beta,
            eps * reduced.gamma,
            args.amplitude,
            tau_end,
        ),
    ]


def _at(run: DNSRun, tau: float) -> str:
    if not np.isfinite(tau):
        return "—"
    if tau > run.tau[-1]:
        return f"DNS ended at τ = {run.tau[-1]:.4g} (|Ā| = {abs(run.amplitude[-1]):.4g})"
    return f"{np.interp(tau, run.tau, np.abs(run.amplitude)):.4g}"


def _table(args, q, q_note, dns, lc, run, fit, paper, lapack, tdgls, reduced) -> str:
    flow = dns.flow
    tau_w, a_w = _departure(run, lc.sigma)
    bound, field = Carrier.from_flow(flow, q).validity_bound(Stop().validity)
    reached = np.flatnonzero(np.abs(run.amplitude) >= bound)
    tau_v = f"DNS reaches it at τ = {run.tau[reached[0]]:.6g}" if reached.size else "never"
    pc = pressure_cubic(dns)
    header = [
        f"# hydro-check at e = {args.e:g}, ν0 = {args.nu0:g}, ε = {args.eps:g}",
        "",
        f"Box: one wavelength 2π/(εq), q = {q:.6g} ({q_note}), L = {dns.grid.length:.5g}"
        f" diameters, N = {dns.points}; χ ∝ ε² (paper's convention); Ā(0) = {args.amplitude:g}"
        f" on the slow manifold. Closure: {dns.closure.label}.",
        "",
        dissipation_line(args.e, args.eps) + ".",
        "",
        "| quantity | route | value |",
        "|---|---|---|",
    ]
    cells = [
        ("σ/ε²", "DNS Jacobian (4×4 block at k = εq)", f"{lc.sigma:.6e}"),
        (
            "σ/ε²",
            "LAPACK, 𝓛0(0, εq) (eq:eigen_pb)",
            f"{float(flow.growth_rate(q, 'numeric')):.6e}",
        ),
        (
            "σ/ε²",
            "closed form r2q² + r4q⁴ (eq:dispersion)",
            f"{float(flow.growth_rate(q, 'analytic')):.6e}",
        ),
        ("cubic β", "closed form β̄ (Table 2)", f"{float(paper.beta):.6e}"),
        ("cubic β", "eq:all_beta with LAPACK vectors, /ε", f"{float(lapack.beta):.6e}"),
        ("cubic β", "reduction, slaved to the growing mode", f"{lc.beta:.6e}"),
        ("cubic β", "reduction, static slaving", f"{lc.beta_static:.6e}"),
        (
            "cubic β",
            "reduction, conservative-field amplitude",
            f"{lc.dynamic.beta_conservative:.6e}",
        ),
        (
            "cubic β",
            f"DNS fit, |Ā| ≤ {fit.amplitude_max:g} ({fit.samples} outputs)",
            f"{fit.beta:.6e}",
        ),
        (
            "β parts",
            "direct cubic / mean mode / 2nd harmonic / projection",
            " / ".join(f"{lc.parts[k]:.3e}" for k in ("cubic", "mean", "harmonic", "projection")),
        ),
        (
            "diagnosis",
            "eq:N3 w-row (paper) / exact cubic −∂_y(p*θ)/ν (A1, t units) / ratio ÷ εq",
            f"{pc.paper:.4e} / {pc.exact:.4e} / {pc.exact / (pc.paper * pc.k):.6f}",
        ),
        (
            "quintic εγ",
            "closed form εγ̄ / reduction (fifth order) / DNS fit β5",
            f"{dns.eps * float(paper.gamma):.4e} / {dns.eps * reduced.gamma:.4e} / "
            + (
                f"{fit.beta5:.4e}"
                if fit.amplitude_reached >= 0.5
                else f"not resolved (|Ā| ≤ {fit.amplitude_reached:.3g})"
            ),
        ),
    ]
    for t in tdgls:
        end = "none" if not np.isfinite(t.blow_up) else f"{t.blow_up:.6g}"
        cells.append(("blow-up τ", t.label, f"{end} (last |Ā| {t.amplitude[-1]:.4g})"))
        cells.append(("DNS |Ā| at that τ", t.label, _at(run, t.blow_up)))
    cells += [
        (
            "validity bound (`run` stops here)",
            f"max|Ā| with a field {100 * Stop().validity:g} % off its base value ({field})",
            f"|Ā| = {bound:.4g}; {tau_v}",
        ),
        (
            "nonlinear departure",
            f"first τ with |d ln|Ā|/dτ − σ| > {DEPARTURE:g}|σ| (growth rate "
            f"{100 * DEPARTURE:g} % off σ)",
            f"τ = {tau_w:.6g}, |Ā| = {a_w:.4g}" if np.isfinite(tau_w) else "never",
        ),
        ("DNS end", "status", f"{run.status}: {run.message}"),
        ("DNS end", "τ, |Ā|", f"{run.tau[-1]:.6g}, {abs(run.amplitude[-1]):.4g}"),
        ("DNS end", "ν_max, ν_min", f"{run.nu.max():.5f}, {run.nu.min():.5f}"),
        (
            "DNS end",
            f"θ_min, θ_max (θ0 = {dns.theta0:.5g})",
            f"{run.theta.min():.5g}, {run.theta.max():.5g}",
        ),
        (
            "DNS end",
            "local shear rate ∂_y u / ε, min – max",
            f"{run.shear_rate.min() / dns.eps:.4f} – {run.shear_rate.max() / dns.eps:.4f}",
        ),
        (
            "DNS cost",
            "Radau: f-evals, Jacobians, wall",
            f"{run.stats['nfev']}, {run.stats['njev']}, {run.stats['wall_s']:.2f} s",
        ),
    ]
    rows = header + [
        "| " + " | ".join(c.replace("|", "\\|") for c in cell) + " |" for cell in cells
    ]
    rows.append("")
    return "\n".join(rows)


def _dns_stop(run: DNSRun) -> str:
    """Why the DNS ended, in the words of a legend."""
    return {
        "nu_max": f"max ν reached {run.nu_max[-1]:.3g}, the top of g(ν)'s range (--nu-max)",
        "steady": "steady end state",
        "tau_end": "--tau-end reached",
    }.get(run.status, run.message)


def _figures(args, q, dns, lc, run, paper, tdgls, tau_end) -> None:
    from tdgl.analysis import figures

    where = figures.granular_point(args.e, args.nu0, args.eps)
    point = (
        f"granular hydrodynamics (the paper's eqs. (1)–(3)) at {where}; box 2π/(εq), q = {q:.4g}, "
        f"{dns.points} points, {dns.closure.label}; TDGL: paper's coefficients (Table 2), "
        "hydrodynamic (reduced) ones"
    )
    stop = f"DNS ends at τ = {run.tau[-1]:.6g}: {_dns_stop(run)}"
    tau_w, a_w = _departure(run, lc.sigma)
    amplitude = np.abs(run.amplitude)

    fig = figures.new_figure(8.5, 5.0)
    ax = fig.add_subplot()
    ax.semilogy(run.tau, amplitude, "k-", lw=2, label="DNS (the paper's eqs. (1)–(3))")
    ax.plot(run.tau[-1], amplitude[-1], "ko", ms=6, mfc="none", label=stop)
    for t, style in zip(tdgls, ("C3--", "C0-."), strict=True):
        ax.semilogy(t.tau, t.amplitude, style, label=t.label)
        if np.isfinite(t.blow_up):
            ax.plot(t.tau[-1], t.amplitude[-1], style[:2] + "x", ms=8)
            blow_up = f"{t.label}: blow-up at τ = {t.blow_up:.6g}"
            figures.mark_time(ax, t.blow_up, blow_up, color=style[:2])
    if np.isfinite(tau_w):
        weak = f"nonlinear departure (growth rate 10 % off σ): τ = {tau_w:.6g}, |Ā| = {a_w:.3g}"
        ax.plot(tau_w, a_w, "ks", ms=6, mfc="none", label=weak)
    figures.mark_time(ax, tau_end, f"--tau-end = {tau_end:.6g}: end of the computed span")
    ax.set_xlabel("τ = ε²t (scaled time)")
    ax.set_ylabel("|Ā| (scaled amplitude, TDGL normalisation of the paper's eq. (50))")
    figures.legend_below(fig, ax)
    figures.title(fig, "Amplitude of the layering mode: hydrodynamics against the TDGL", point)
    figures.save(fig, args.out / "amplitude.png")

    fig = figures.new_figure(8.5, 5.0)
    ax = fig.add_subplot()
    r = amplitude**2
    ax.loglog(r, np.abs((run.growth - lc.sigma) / lc.sigma), "k.", ms=3, label="DNS")
    rr = np.geomspace(max(r.min(), 1e-8), max(r.max(), 1e-6), 50)
    ax.loglog(rr, np.abs(lc.beta * rr / lc.sigma), "C0-", label="reduced (hydro): β|Ā|²/σ")
    ax.loglog(rr, np.abs(float(paper.beta) * rr / lc.sigma), "C3--", label="paper: β̄|Ā|²/σ")
    ax.axvline(r[-1], color="0.35", ls=":", lw=1.2, label=stop)
    ax.set_xlabel("|Ā|² (squared scaled amplitude)")
    ax.set_ylabel("|d ln|Ā|/dτ − σ| / σ\n(relative nonlinear change of the growth rate)")
    figures.legend_below(fig, ax)
    figures.title(fig, "Nonlinear correction to the growth rate (cubic term: slope 1)", point)
    figures.save(fig, args.out / "growth.png")

    fig = figures.new_figure(8.5, 7.0)
    axes = fig.subplots(3, 1, sharex=True)
    y = run.y / dns.grid.length
    for ax, values, label in zip(
        axes,
        (run.nu, run.theta / dns.theta0, run.shear_rate / dns.eps),
        (
            "area fraction ν",
            f"temperature θ/θ0\n(θ0 = {dns.theta0:.4g})",
            "local shear rate\n∂_y u / ε (imposed: 1)",
        ),
        strict=True,
    ):
        ax.plot(y, values, "k-")
        ax.set_ylabel(label)
    axes[0].axhline(dns.nu0, color="0.5", lw=0.8, ls="--", label=f"ν0 = {dns.nu0:g}")
    if run.status == "nu_max":
        cap = f"--nu-max = {run.nu_max[-1]:.3g}: the DNS stops when max ν reaches it"
        figures.mark_level(axes[0], run.nu_max[-1], cap, float(run.nu.max()), color="C3")
    axes[0].legend(fontsize=7, loc="center")
    axes[-1].set_xlabel(f"y / L (across the flow; L = {dns.grid.length:.5g} particle diameters)")
    figures.title(fig, f"DNS end state, τ = {run.tau[-1]:.6g}: {_dns_stop(run)}", point)
    figures.save(fig, args.out / "profiles.png")
