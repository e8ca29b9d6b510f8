"""What the points say: the time to reach an error, the error reached in a time, per scene."""

from __future__ import annotations

import math
from typing import Any

from tdgl.core.stepping import DEFAULT

from .dedalus import DEDALUS_SCENES, DEDALUS_SCHEMES
from .runs import Point, num
from .scenes import OURS


def time_at(
    points: list[Point], solver_prefix: str, comparison: int, target: float, n: int | None = None
) -> tuple[float | None, str]:
    """Wall time to reach ``target`` error: log-log interpolation between measured points."""
    pts = [
        (p.error, p.seconds)
        for p in points
        if p.comparison == comparison
        and p.solver.startswith(solver_prefix)
        and p.seconds
        and p.error
        and (n is None or p.n == n)
    ]
    if not pts:
        return None, "no data"
    pts.sort()
    ok = [(e, s) for e, s in pts if e <= target]
    if not ok:
        # extrapolate from the two most accurate points
        (e0, s0), (e1, s1) = pts[0], pts[1] if len(pts) > 1 else pts[0]
        if e1 == e0 or len(pts) < 2:
            return None, f"not reached (best {e0:.1e})"
        slope = math.log(s1 / s0) / math.log(e1 / e0)
        if slope >= 0 or slope < -4 or comparison == 2:  # a plateau: not reachable
            return None, f"not reached (best {e0:.1e})"
        return s0 * (target / e0) ** slope, f"extrapolated from {e0:.1e}"
    cheapest = min(s for _, s in ok)
    worse = [(e, s) for e, s in pts if e > target and s < cheapest]
    if worse:
        e_hi, s_hi = min(worse, key=lambda p: p[0])
        e_lo, s_lo = min(((e, s) for e, s in ok if s == cheapest))
        if e_hi > e_lo:
            w = math.log(target / e_lo) / math.log(e_hi / e_lo)
            return math.exp(math.log(s_lo) + w * math.log(s_hi / s_lo)), "interpolated"
    return cheapest, "measured"


def error_at(points: list[Point], solver_prefix: str, seconds: float) -> float | None:
    """The best error a solver reaches within ``seconds`` (comparison 2, any grid)."""
    errs = [
        p.error
        for p in points
        if p.comparison == 2
        and p.solver.startswith(solver_prefix)
        and p.seconds
        and p.error
        and p.seconds <= seconds
    ]
    return min(errs) if errs else None


def summarise(results, scenes) -> dict[str, Any]:
    lines, rows = [], []
    for key, res in results.items():
        pts = res["points"]
        t_etd, how_etd = time_at(pts, f"{DEFAULT} (stencil)", 1, 1e-6)
        ours = {m: time_at(pts, f"{m} (stencil)", 1, 1e-6) for m in OURS[key]}
        best, best_name, best_how = None, None, ""
        for name in ("runge-kutta", "euler", "implicit", "crank-nicolson", "scipy"):
            t, how = time_at(pts, name, 1, 1e-6)
            if t is not None and (best is None or t < best):
                best, best_name, best_how = t, name, how
        ratio = best / t_etd if (best and t_etd) else None
        ratios = {m: best / t if (best and t) else None for m, (t, _) in ours.items()}
        # comparison 2: the error each reaches in the wall time of ETDRK4 (default) at 1e-6
        t2, _ = time_at(pts, "etdrk4 (spectral", 2, 1e-6, n=None)
        e_etd = error_at(pts, "etdrk4 (spectral", t2 * 1.05) if t2 else None
        e_rk = error_at(pts, "runge-kutta", t2 * 1.05) if t2 else None
        budget_rk = max(
            (
                p.seconds
                for p in pts
                if p.comparison == 2 and p.solver == "runge-kutta" and p.seconds
            ),
            default=None,
        )
        e_rk_best = error_at(pts, "runge-kutta", budget_rk) if budget_rk else None
        e_etd_rk = error_at(pts, "etdrk4 (spectral", budget_rk) if budget_rk else None
        rows.append(
            dict(
                scene=key,
                t_etd=t_etd,
                how_etd=how_etd,
                best=best_name,
                t_best=best,
                how_best=best_how,
                ratio=ratio,
                t2=t2,
                e_etd=e_etd,
                e_rk=e_rk,
                budget_rk=budget_rk,
                e_rk_best=e_rk_best,
                e_etd_rk=e_etd_rk,
                ours=ours,
                ratios=ratios,
            )
        )
        lines.append(
            f"({key}) at 1e-6: {', '.join(f'{m} {t} ({h})' for m, (t, h) in ours.items())}; "
            f"best py-pde {best_name} {best} ({best_how}); ratios {ratios}"
        )
    dedalus = dedalus_rows(results)
    for r in dedalus:
        lines.append(
            f"({r['scene']}) at {r['target']:.0e}, comparison (2): etdrk4 {num(r['t_etd'])} "
            f"({r['how_etd']}); dedalus {r['scheme']} {num(r['t_ded'])} ({r['how_ded']}); "
            f"speed-up {num(r['ratio'], '{:.1f}×')}"
        )
    return {"lines": lines, "rows": rows, "dedalus": dedalus}


def dedalus_rows(results) -> list[dict[str, Any]]:
    """ETDRK4 (spectral) against each Dedalus scheme: time to 1e-4 and 1e-6, comparison (2)."""
    rows = []
    for key, res in results.items():
        if key not in DEDALUS_SCENES:
            continue
        pts = res["points"]
        missing = any(p.solver == "dedalus" and p.note == "not installed" for p in pts)
        for target in (1e-4, 1e-6):
            t_etd, how_etd = time_at(pts, "etdrk4 (spectral", 2, target)
            for scheme in DEDALUS_SCHEMES:
                name = f"dedalus {scheme}"
                t_ded, how_ded = (
                    (None, "not installed") if missing else time_at(pts, name, 2, target)
                )
                builds = [p.compile_s for p in pts if p.solver == name]
                rows.append(
                    dict(
                        scene=key,
                        target=target,
                        scheme=scheme,
                        t_etd=t_etd,
                        how_etd=how_etd,
                        t_ded=t_ded,
                        how_ded=how_ded,
                        ratio=t_ded / t_etd if (t_ded and t_etd) else None,
                        build=(min(builds), max(builds)) if builds else None,
                    )
                )
    return rows
