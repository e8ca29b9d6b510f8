"""``granular-tdgl bifurcation --model hydro``: the bifurcation diagram of the hydrodynamics.

The branches of steady layered states of eq:hy1–eq:hy4 (:mod:`hydro.branches`, the layering
geometry in a box of fixed length L), followed by continuation from the onset of every box
mode m whose onset lies in the parameter range, with their stability, folds and branch points;
the uniform state with its stability; and beside them the steady amplitudes of the TDGL for the
same box mode (the Landau equation dĀ/dτ = σĀ + βĀ|Ā|² + εγĀ|Ā|⁴ at q = 2πm/(εL), eq:GL5_red
with ∂_ζ = 0) with the paper's coefficients (Table tab:TDGL_constants, ``tdgl-paper``) and with
the hydrodynamics' own reduction (:func:`hydro.tdgl_coefficients`, ``tdgl-dns``). Rows are
written to ``diagram.csv`` as they are computed (Ctrl-C keeps them and draws the figure of what
was computed); the figure is :mod:`granular_tdgl.hydro_diagram_plot`.
"""

from __future__ import annotations

import csv
import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from coefficients import Closure, GranularShear
from hydro import LayeringDNS, normal_form
from hydro.branches import LayerBranch, SteadyPoint, onsets
from hydro.steady import PARAMETERS, Setting
from tdgl.analysis.steady import steady_states

from .reconstruct import Carrier

FIXED = ("e", "nu0", "eps", "box")
"""The setting's parameters, one of which is continued."""
MODES_MAX = 4
"""Box modes tried by default (those with an onset in the range are followed)."""
SAMPLES = 61
"""Parameter values at which the uniform state and the TDGL branches are evaluated."""
COEFFICIENTS = ("sigma_c", "beta", "gamma")
"""The Landau coefficients of the paper's route (σ, β̄, γ̄; the quintic term is εγ̄Ā|Ā|⁴); the
reduced route's are the DNS's growth rate and :func:`hydro.normal_form`'s β, γ (the ones
:func:`hydro.tdgl_coefficients` returns, without its d)."""


@dataclass(frozen=True)
class Request:
    """What the command was asked for.

    Args:
        parameter: the continued parameter (one of :data:`hydro.steady.PARAMETERS`).
        bounds: its range.
        setting: the setting with the other parameters (its value of ``parameter`` is the
            range's midpoint, replaced along the branch).
        modes: the box modes to follow (None: those with an onset in the range).
        samples: parameter values of the uniform and TDGL branches.
    """

    parameter: str
    bounds: tuple[float, float]
    setting: Setting
    modes: tuple[int, ...] | None = None
    samples: int = SAMPLES

    def columns(self) -> list[str]:
        """The CSV columns: the continued parameter first, the fixed ones at the end."""
        fixed = [name for name in FIXED if name != self.parameter]
        return [
            "model",
            "branch",
            "mode",
            self.parameter,
            "amplitude",
            "nu_max",
            "nu_min",
            "theta_min",
            "shear_min",
            "shear_max",
            "stable",
            "leading_eigenvalue",
            "event",
            "outside_closure",
            *fixed,
            "points",
        ]


@dataclass
class Diagram:
    """What was computed, for the summary and the figure.

    Attributes:
        request: the request.
        rows: every CSV row, as dicts, in the order written.
        messages: per hydrodynamic branch, why its continuation ended.
        stats: per hydrodynamic branch, its continuation statistics.
        onsets: per hydrodynamic branch, its :class:`hydro.branches.Onset`.
        interrupted: Ctrl-C ended the computation.
    """

    request: Request
    rows: list[dict] = field(default_factory=list)
    messages: dict[str, str] = field(default_factory=dict)
    stats: dict[str, object] = field(default_factory=dict)
    onsets: dict[str, object] = field(default_factory=dict)
    interrupted: bool = False

    def of(self, model: str, branch: str | None = None) -> list[dict]:
        """The rows of one model (and branch)."""
        return [
            r
            for r in self.rows
            if r["model"] == model and (branch is None or r["branch"] == branch)
        ]


def modes_to_follow(request: Request) -> list[tuple[int, float]]:
    """(m, onset) of each requested mode with an onset in the range (all tried: 1 … MODES_MAX)."""
    modes = request.modes or tuple(range(1, MODES_MAX + 1))
    found = []
    for m in modes:
        if request.setting.points < 8 * m:
            continue
        at = onsets(_mode(request.setting, m), request.parameter, request.bounds)
        if at:
            found.append((m, at[0].value))
    return found


def _mode(setting: Setting, m: int) -> Setting:
    return Setting(**{**setting.__dict__, "mode": m})


def compute(request: Request, write: callable, progress: bool = True) -> Diagram:
    """Every branch of the diagram; each row is passed to ``write`` as soon as it exists.

    Args:
        request: what to compute.
        write: called with every row (a dict of :meth:`Request.columns`).
        progress: show a progress bar on stderr.

    Returns:
        The :class:`Diagram` (``interrupted`` if Ctrl-C ended it; the rows so far are kept).
    """
    diagram = Diagram(request)

    def emit(row: dict) -> None:
        diagram.rows.append(row)
        write(row)

    try:
        followed = modes_to_follow(request)
        for row in _uniform_rows(request, [o for _, o in followed]):
            emit(row)
        for m, _ in followed:
            for row in _tdgl_rows(request, m):
                emit(row)
        for m, _ in followed:
            name = f"m={m}"
            branch = LayerBranch(_mode(request.setting, m), request.parameter, request.bounds)
            diagram.onsets[name] = branch.onset
            for point in _with_progress(branch, name, request, progress):
                emit(_hydro_row(request, point, name))
            diagram.messages[name] = branch.message
            diagram.stats[name] = branch.stats
    except KeyboardInterrupt:
        diagram.interrupted = True
    return diagram


def _with_progress(
    branch: LayerBranch, name: str, request: Request, progress: bool
) -> Iterator[SteadyPoint]:
    if not progress:
        yield from branch
        return
    from tqdm import tqdm

    symbol = PARAMETERS[request.parameter]
    with tqdm(desc=f"hydro {name} layers", unit=" points", file=sys.stderr) as bar:
        for point in branch:
            bar.set_postfix_str(
                f"{symbol} = {point.value:.6g}, |Ā| = {point.summary.amplitude:.4g}"
                + (f", {point.event}" if point.event else "")
            )
            bar.update()
            yield point


def _base(request: Request, value: float, model: str, branch: str, mode: int) -> dict:
    row = {"model": model, "branch": branch, "mode": mode, request.parameter: value}
    for name in FIXED:
        if name != request.parameter:
            row[name] = getattr(request.setting, name)
    row["points"] = request.setting.points
    return row


def _hydro_row(request: Request, point: SteadyPoint, name: str) -> dict:
    s = point.summary
    row = _base(request, point.value, "hydro", name, point.mode)
    row.update(
        amplitude=s.amplitude,
        nu_max=s.nu_max,
        nu_min=s.nu_min,
        theta_min=s.theta_min,
        shear_min=s.shear_min,
        shear_max=s.shear_max,
        stable="" if point.stable is None else str(point.stable).lower(),
        leading_eigenvalue="" if point.leading is None else point.leading.real,
        event=point.event,
        outside_closure=str(s.outside_validity).lower(),
    )
    return row


def _flow(request: Request, value: float) -> tuple[GranularShear, Setting]:
    setting = request.setting.at(request.parameter, value)
    flow = GranularShear(
        e=setting.e, nu0=setting.nu0, eps=setting.eps, g=setting.g, transport=setting.transport
    )
    return flow, setting


def _grid(request: Request, extra: list[float]) -> np.ndarray:
    low, high = request.bounds
    return np.unique(np.concatenate([np.linspace(low, high, request.samples), extra]))


def _uniform_rows(request: Request, at_onsets: list[float]) -> Iterator[dict]:
    """The uniform state: stable where every box mode decays (LAPACK σ of 𝓛0(0, 2πm/L))."""
    for value in _grid(request, at_onsets):
        flow, setting = _flow(request, value)
        modes = np.arange(1, setting.points // 2)
        sigma = np.max(flow.growth_rate(2 * np.pi * modes / (setting.eps * setting.box)))
        row = _base(request, value, "hydro", "uniform", 0)
        row.update(
            amplitude=0.0,
            nu_max=setting.nu0,
            nu_min=setting.nu0,
            theta_min=1.0,
            shear_min=1.0,
            shear_max=1.0,
            stable=str(bool(sigma < 0)).lower(),
            leading_eigenvalue=float(sigma),
            event="onset" if value in at_onsets else "",
            outside_closure=str(setting.nu0 > setting.closure.nu_max).lower(),
        )
        yield row


def _landau(request: Request, m: int, value: float, model: str) -> tuple[float, ...]:
    """(σ, β, γ, ν_q) of one TDGL route for the box mode m at the parameter value."""
    flow, setting = _flow(request, value)
    q = 2 * np.pi * m / (setting.eps * setting.box)
    if model == "tdgl-paper":
        c = flow.amplitude("analytic", q)
        landau = tuple(float(getattr(c, n)) for n in COEFFICIENTS)
        vectors = "analytic"
    else:  # the box mode's Landau equation needs no d (hydro.tdgl_coefficients refuses d ≤ 0)
        dns = LayeringDNS(flow, points=16, q=q)
        form = normal_form(dns)
        landau, vectors = (dns.growth_rate(), form.beta, form.gamma), "numeric"
    return (*landau, Carrier.from_flow(flow, q, vectors).nu_q)


def _tdgl_row(request: Request, m: int, model: str, value: float, kind: str, s2: float,
              stable: bool, nu_q: float, event: str = "") -> dict:  # fmt: skip
    setting = request.setting.at(request.parameter, value)
    amplitude = math.sqrt(s2)
    swing = 2.0 * math.sqrt(setting.eps) * amplitude * abs(nu_q)
    row = _base(request, value, model, f"m={m} {kind}", m)
    row.update(
        amplitude=amplitude,
        nu_max=setting.nu0 + swing,
        nu_min=setting.nu0 - swing,
        theta_min="",
        shear_min="",
        shear_max="",
        stable=str(bool(stable)).lower(),
        leading_eigenvalue="",
        event=event,
        outside_closure=str(setting.nu0 + swing > setting.closure.nu_max).lower(),
    )
    return row


def _tdgl_rows(request: Request, m: int) -> Iterator[dict]:
    """The steady amplitudes of the box mode's Landau equation, paper's and reduced, on the
    sample grid; then its onset (σ = 0) and fold (β² = 4εγσ with |Ā|² = −β/(2εγ) > 0), located
    by Brent's method on the coefficients."""
    eps = request.setting.eps
    for model in ("tdgl-paper", "tdgl-dns"):
        grid = _grid(request, [])
        samples = [_landau(request, m, v, model) for v in grid]
        for value, (sigma, beta, gamma, nu_q) in zip(grid, samples, strict=True):
            e = request.setting.at(request.parameter, value).eps
            states = steady_states(sigma, beta, gamma, e)
            for index, kind in ((1, "node"), (2, "saddle")):
                s2 = float(np.asarray(states.amplitude2)[index])
                if math.isfinite(s2):
                    stable = bool(np.asarray(states.stable)[index])
                    yield _tdgl_row(request, m, model, value, kind, s2, stable, nu_q)
        yield from _tdgl_events(request, m, model, grid, samples, eps)


def _tdgl_events(request: Request, m: int, model: str, grid: np.ndarray, samples: list,
                 eps: float) -> Iterator[dict]:  # fmt: skip
    """Onset and fold rows of one TDGL route (module docstring of :func:`_tdgl_rows`)."""

    def e_of(value: float) -> float:
        return request.setting.at(request.parameter, value).eps

    def sigma(value: float) -> float:
        return _landau(request, m, value, model)[0]

    def disc(value: float) -> float:
        s, b, g, _ = _landau(request, m, value, model)
        return b * b - 4.0 * e_of(value) * g * s

    sig = np.array([x[0] for x in samples])
    dis = np.array(
        [x[1] ** 2 - 4.0 * e_of(v) * x[2] * x[0] for v, x in zip(grid, samples, strict=True)]
    )
    for i in np.flatnonzero(np.sign(sig[:-1]) * np.sign(sig[1:]) < 0):
        value = brentq(sigma, grid[i], grid[i + 1], xtol=1e-12)
        nu_q = _landau(request, m, value, model)[3]
        yield _tdgl_row(request, m, model, value, "node", 0.0, False, nu_q, "onset")
    for i in np.flatnonzero(np.sign(dis[:-1]) * np.sign(dis[1:]) < 0):
        value = brentq(disc, grid[i], grid[i + 1], xtol=1e-12)
        _, beta, gamma, nu_q = _landau(request, m, value, model)
        s_fold = -beta / (2.0 * e_of(value) * gamma)
        if s_fold > 0:
            yield _tdgl_row(request, m, model, value, "node", s_fold, False, nu_q, "fold")


def write_rows(path: Path, columns: list[str]) -> tuple[callable, callable]:
    """A CSV writer that flushes every row: (write(row), close())."""
    handle = path.open("w", newline="", encoding="utf-8")
    writer = csv.DictWriter(handle, fieldnames=columns, extrasaction="raise")
    writer.writeheader()
    handle.flush()

    def write(row: dict) -> None:
        writer.writerow({k: _cell(v) for k, v in row.items()})
        handle.flush()

    return write, handle.close


def _cell(value: object) -> object:
    if isinstance(value, float):
        return f"{value:.10g}"
    return value


# --- the summary ------------------------------------------------------------------------------
def _events(rows: list[dict], kind: str) -> list[dict]:
    return [r for r in rows if r["event"] == kind]


def summary(diagram: Diagram) -> str:
    """The report: per branch its onset, direction, folds, hysteresis and end; then one line
    for each TDGL (paper's, reduced) on the same box modes."""
    req = diagram.request
    p, symbol = req.parameter, PARAMETERS[req.parameter]
    s = req.setting
    fixed = ", ".join(
        f"{PARAMETERS[n]} = {getattr(s, n):.6g}" for n in FIXED if n not in (p, "box")
    )
    box = f"box L = {s.box:.6g} particle diameters" if p != "box" else "box length L continued"
    lines = [
        f"hydrodynamic bifurcation diagram (eqs. hy1-hy4, layering geometry, N = {s.points}): "
        f"{fixed}, {box}; {symbol} in [{req.bounds[0]:g}, {req.bounds[1]:g}]; closure: "
        f"{s.closure.label}"
    ]
    branches = sorted({r["branch"] for r in diagram.of("hydro")} - {"uniform"})
    if not branches:
        lines.append(
            f"  the uniform state changes stability to no box mode m ≤ {MODES_MAX} in this "
            "range: no layered branch bifurcates here"
        )
    for name in branches:
        rows = diagram.of("hydro", name)
        line = _branch_line(rows, name, symbol, diagram.onsets.get(name), s.closure)
        message = diagram.messages.get(name)
        lines.append(f"  {line}" + (f" ({message})" if message else ""))
    lines.append(
        "  stability is in the layering geometry (perturbations along y only); "
        f"outside_closure: ν_max > {s.closure.nu_max:.4g}, beyond the range of g(ν) "
        f"({s.closure.g_name})"
    )
    for model, words in (("tdgl-paper", "paper's TDGL (Table 2's σ, β̄, γ̄)"),
                         ("tdgl-dns", "reduced TDGL (the hydrodynamics' σ, β, γ)")):  # fmt: skip
        lines.append(_tdgl_line(diagram, model, words, symbol))
    if diagram.interrupted:
        lines.append("interrupted (Ctrl-C): the table and figure hold the points computed so far")
    return "\n".join(lines)


def _branch_line(
    rows: list[dict], name: str, symbol: str, onset_point: object, closure: Closure
) -> str:
    onset = _events(rows, "onset")
    folds = _events(rows, "fold")
    parts = []
    p_col = next(k for k in rows[0] if k not in ("model", "branch", "mode"))
    first = next((r for r in rows if not r["event"]), None)
    if onset and first is not None and onset_point is not None:
        p_c = onset[0][p_col]
        below = first[p_col] < p_c
        # subcritical: the branch lies where the uniform state is stable to its mode
        kind = "subcritical" if below == (onset_point.slope > 0) else "supercritical"
        side = "below" if below else "above"
        parts.append(f"onset {symbol} = {p_c:.6g}, {kind} (the branch starts {side} it)")
    for fold in folds:
        parts.append(f"fold {symbol} = {fold[p_col]:.6g} (|Ā| = {fold['amplitude']:.4g})")
    if onset and folds:
        low, high = sorted([folds[0][p_col], onset[0][p_col]])
        parts.append(f"hysteresis {low:.6g} < {symbol} < {high:.6g}")
    for kind in ("branch_point", "hopf"):
        for r in _events(rows, kind):
            parts.append(f"{kind.replace('_', ' ')} {symbol} = {r[p_col]:.6g}")
    end = rows[-1]
    stable = "stable" if end["stable"] == "true" else "unstable"
    parts.append(
        f"last point {symbol} = {end[p_col]:.6g}: |Ā| = {end['amplitude']:.4g}, "
        f"ν_max = {end['nu_max']:.4g}, ν_min = {end['nu_min']:.4g}, {stable}"
    )
    outside = [r[p_col] for r in rows if r["outside_closure"] == "true"]
    if outside:
        parts.append(
            f"ν_max > {closure.nu_max:.4g} (outside g's range) from {symbol} = {outside[0]:.6g} on"
        )
    return f"{name} layers: " + "; ".join(parts)


def _tdgl_line(diagram: Diagram, model: str, words: str, symbol: str) -> str:
    rows = diagram.of(model)
    p_col = diagram.request.parameter
    parts = []
    for m in sorted({r["mode"] for r in rows}):
        of_m = [r for r in rows if r["mode"] == m]
        stable = [r[p_col] for r in of_m if r["stable"] == "true"]
        values = [r[p_col] for r in of_m]
        text = (
            f"m={m}: steady |Ā| ≤ {max(r['amplitude'] for r in of_m):.4g} for {symbol} in "
            f"[{min(values):.6g}, {max(values):.6g}], "
        )
        if stable:
            text += f"stable for {symbol} in [{min(stable):.6g}, {max(stable):.6g}]"
        else:
            text += "all unstable: above them the amplitude blows up"
        parts.append(text)
    if not parts:
        return f"{words}: no finite steady amplitude for any followed box mode in this range"
    return f"{words}: " + "; ".join(parts)


# --- the command ------------------------------------------------------------------------------
def request_from(
    values: dict[str, object],
    points: int,
    modes: tuple[int, ...] | None,
    closure: Closure | None = None,
) -> Request:
    """The :class:`Request` of parsed options: exactly one of e, nu0, eps, box is a range
    (low, high, samples); the others are numbers; the closure (default the paper's)."""
    closure = Closure() if closure is None else closure
    ranges = [n for n in FIXED if isinstance(values[n], tuple)]
    if len(ranges) != 1:
        got = ", ".join(f"--{n}" for n in ranges) or "none"
        msg = (
            "with --model hydro exactly one of --nu0, --e, --eps, --box must be a range "
            f"START:STOP (got {got})"
        )
        raise ValueError(msg)
    parameter = ranges[0]
    low, high, samples = values[parameter]
    middle = {n: values[n] for n in FIXED if n != parameter}
    setting = Setting(
        **middle,
        **{parameter: 0.5 * (low + high)},
        points=points,
        mode=1,
        g=closure.g_name,
        transport=closure.transport,
    )
    return Request(parameter, (low, high), setting, modes, samples)


def main(request: Request, png: Path, table: Path, *, progress: bool = True) -> int:
    """Compute, write ``table`` row by row and ``png`` at the end, print the summary.

    Returns:
        0, or 130 if Ctrl-C ended the computation (the files hold what was computed).
    """
    from .hydro_diagram_plot import plot_diagram
    from .lock import output_lock

    with output_lock(png.parent):
        write, close = write_rows(table, request.columns())
        try:
            diagram = compute(request, write, progress)
        finally:
            close()
        plot_diagram(diagram, png)
    print(summary(diagram))
    print(f"wrote {png} and {table} ({len(diagram.rows)} rows)")
    return 130 if diagram.interrupted else 0
