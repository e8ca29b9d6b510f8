"""The summary of ``granular-tdgl bifurcation --model hydro``: per hydrodynamic branch its onset,
direction, folds, hysteresis and end, then one line for each TDGL on the same box modes."""

from __future__ import annotations

from coefficients import Closure
from hydro.steady import PARAMETERS

from . import diagram_checks as checks
from .diagram_request import FIXED, MODES_MAX, Diagram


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
        f"({s.closure.g_name}); {checks.words(s.closure)}"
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
            doubt = " (under-resolved: not a result)" if r["resolved"] == "false" else ""
            parts.append(f"{kind.replace('_', ' ')} {symbol} = {r[p_col]:.6g}{doubt}")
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
    flagged = _flags(rows, p_col, symbol, closure)
    return f"{name} layers: " + "; ".join(parts) + (f"; {flagged}" if flagged else "")


def _flags(rows: list[dict], p_col: str, symbol: str, closure: Closure) -> str:
    """Where the rows are unphysical or under-resolved (:mod:`.diagram_checks`), in words."""
    parts = []
    bad = [r for r in rows if r["unphysical"] == "true"]
    if bad:
        parts.append(
            f"unphysical (ν outside [0, {checks.nu_limit(closure):.4g}]) at {len(bad)} of "
            f"{len(rows)} points, first at {symbol} = {bad[0][p_col]:.6g}"
        )
    coarse = [r for r in rows if r["resolved"] == "false"]
    if coarse:
        worst = max(float(r["spectral_tail"]) for r in coarse)
        parts.append(
            f"under-resolved (spectral tail up to {worst:.2g} > {checks.TAIL_MAX:g}) at "
            f"{len(coarse)} of {len(rows)} points, first at {symbol} = {coarse[0][p_col]:.6g}: "
            "not a result there, raise --points"
        )
    return "; ".join(parts)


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
        flagged = _flags(of_m, p_col, symbol, diagram.request.setting.closure)
        parts.append(text + (f"; {flagged}" if flagged else ""))
    if not parts:
        return f"{words}: no finite steady amplitude for any followed box mode in this range"
    return f"{words}: " + "; ".join(parts)
