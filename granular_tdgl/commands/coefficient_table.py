"""The table of ``granular-tdgl coefficients``: the point's numbers, then the TDGL coefficients
of each route side by side (eq:GL5_red's σ_c, d̄, β̄, γ̄ and d̄1, d̄2 of Table tab:TDGL_constants).
"""

from __future__ import annotations

from typing import Any

WIDTH = 36
"""Width of the label column."""
TITLES = {"analytic": "closed form", "numeric": "LAPACK route", "hydro-reduction": "hydrodynamics"}
"""Column titles of the routes (:data:`granular_tdgl.commands.routes.ROUTES`)."""
TAYLOR = ("g0", "p0", "dp0", "xi0", "eta0", "deta0", "kappa0", "lambda0")
"""The Taylor coefficients of the base state, listed under θ0."""
CONSTANTS = ("c1", "c2", "c3", "J", "r_a", "r_b", "r_c", "r2", "r4")
"""The linear operator's constants."""
COEFFICIENTS = (("sigma_c at q", "sigma_c"), ("d_bar", "d"), ("beta_bar", "beta"),
                ("gamma_bar", "gamma"))  # fmt: skip
"""(label, attribute) of the TDGL coefficients of a route."""
TAUS = (0.0, 0.01, 0.1, 1.0)
"""Times at which the time-dependent d̄1(τ), d̄2(τ) are tabulated."""


def format_rows(rows: list[tuple[str, str]]) -> str:
    """Label and value rows, the labels in a column of :data:`WIDTH`."""
    return "\n".join(f"{k:<{WIDTH}} {v}" for k, v in rows)


def point_rows(
    flow: Any, closure: Any, point: tuple[float, float, float]
) -> list[tuple[str, str]]:
    """The rows of the point (e, nu0, eps): the closure, θ0, the Taylor coefficients of the
    base state and the linear operator's constants."""
    e, nu0, eps = point
    rows = [
        ("e, nu0, eps", f"{e:g}, {nu0:g}, {eps:g}"),
        ("closure", closure.label),
        (f"theta0 ({closure.theta0_rule}, 1-e^2 = eps^2)", f"{float(flow.theta0):.6g}"),
        (
            "theta0 literal (1-e^2, not used)",
            f"{float(closure.theta0_literal(nu0, e, eps)):.6g}" if e < 1 else "none (e = 1)",
        ),
    ]
    t = flow.taylor
    rows += [(f"  {name}", f"{float(getattr(t, name)):.6g}") for name in TAYLOR]
    rows += [(name, f"{float(getattr(flow, name)):.6g}") for name in CONSTANTS]
    return rows


def closure_notes(closure: Any, nu0: float) -> list[str]:
    """What the closure means at ν0 beyond its label (one line each, maybe none)."""
    from coefficients.radial import NU_FREEZING

    if closure.g_name == "torquato" and nu0 <= NU_FREEZING:
        return [
            f"g = torquato is Henderson's g (eq:radial) for nu <= {NU_FREEZING:g}: at nu0 = "
            f"{nu0:g} these are the numbers of --g henderson"
        ]
    return []


def route_table(routes: dict[str, Any]) -> list[str]:
    """The header and lines of the TDGL coefficients of each route (a relative difference
    column where both the closed forms and the LAPACK route are shown; no d̄1, d̄2 from the
    hydrodynamics' reduction)."""
    import numpy as np

    both = "analytic" in routes and "numeric" in routes
    header = f"{'TDGL coefficient':<{WIDTH}}" + "".join(f" {TITLES[m]:>14}" for m in routes)
    header += f" {'rel. diff':>10}" if both else ""
    table = [header]
    for label, name in COEFFICIENTS:
        line = f"{label:<{WIDTH}}" + "".join(
            f" {getattr(c, name):>14.6e}" for c in routes.values()
        )
        if both:
            a, n = getattr(routes["analytic"], name), getattr(routes["numeric"], name)
            line += f" {abs(a - n) / abs(n):>10.2e}"
        table.append(line)
    tau = np.array(TAUS)
    for label, fn in (("d1_bar", "d1"), ("d2_bar", "d2")):
        for i, ti in enumerate(tau):
            cells = [
                f" {'—':>14}" if m == "hydro-reduction" else f" {getattr(c, fn)(tau)[i]:>14.6e}"
                for m, c in routes.items()
            ]
            table.append(f"{label + f'(tau={ti:g})':<{WIDTH}}" + "".join(cells))
    return table
