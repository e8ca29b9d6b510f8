"""``granular-tdgl bifurcation --model hydro``: the bifurcation diagram of the hydrodynamics.

The branches of steady layered states of eq:hy1–eq:hy4 (:mod:`hydro.branches`, the layering
geometry in a box of fixed length L), followed by continuation from the onset of every box
mode m whose onset lies in the parameter range, with their stability, folds and branch points;
the uniform state with its stability; and beside them the steady amplitudes of the TDGL for the
same box mode (the Landau equation dĀ/dτ = σĀ + βĀ|Ā|² + εγĀ|Ā|⁴ at q = 2πm/(εL), eq:GL5_red
with ∂_ζ = 0) with the paper's coefficients (Table tab:TDGL_constants, ``tdgl-paper``) and with
the hydrodynamics' own reduction (:func:`hydro.tdgl_coefficients`, ``tdgl-dns``). Rows are
written to ``diagram.csv`` as they are computed (Ctrl-C keeps them and draws the figure of what
was computed). The request and the diagram are :mod:`granular_tdgl.compare.diagram_request`,
the summary :mod:`granular_tdgl.compare.diagram_summary`, the figure
:mod:`granular_tdgl.compare.diagram_plot`.
"""

from __future__ import annotations

import csv
import math
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from coefficients import GranularShear
from hydro import LayeringDNS, normal_form
from hydro.branches import LayerBranch, SteadyPoint, onsets
from hydro.steady import PARAMETERS, Setting
from tdgl.analysis import figures
from tdgl.analysis.steady import steady_states

from ..reconstruct import Carrier
from .diagram_checks import TAIL_MAX, spectral_tail, unphysical
from .diagram_request import COEFFICIENTS, FIXED, MODES_MAX, ROUTES, Diagram, Request
from .diagram_summary import summary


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
    row.update(
        route=ROUTES[model],
        g=request.setting.g,
        transport=request.setting.transport,
        version=figures.version(),
    )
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
        **_checks(request, s.nu_min, s.nu_max, spectral_tail(point.z, request.setting.points)),
    )
    return row


def _checks(request: Request, nu_min: float, nu_max: float, tail: float | None) -> dict:
    """The ``unphysical``, ``spectral_tail`` and ``resolved`` cells of a row
    (:mod:`granular_tdgl.compare.diagram_checks`; no tail for a TDGL row)."""
    return {
        "unphysical": str(unphysical(nu_min, nu_max, request.setting.closure)).lower(),
        "spectral_tail": "" if tail is None else tail,
        "resolved": "" if tail is None else str(tail <= TAIL_MAX).lower(),
    }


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
            **_checks(request, setting.nu0, setting.nu0, 0.0),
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
        **_checks(request, setting.nu0 - swing, setting.nu0 + swing, None),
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


def main(request: Request, png: Path, table: Path, *, progress: bool = True) -> int:
    """Compute, write ``table`` row by row and ``png`` at the end, print the summary.

    Returns:
        0, or 130 if Ctrl-C ended the computation (the files hold what was computed).
    """
    from ..lock import output_lock
    from .diagram_plot import plot_diagram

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
