"""``granular-tdgl coefficients``: the coefficient table of one parameter point.

Touches neither py-pde nor numba: the theory (:mod:`coefficients`), the sign check of d̄1
(:mod:`tdgl.core.wellposedness`) and, for the route ``hydro-reduction`` and the verdict line,
:mod:`hydro`.
"""

from __future__ import annotations

import argparse

from ..closure_args import closure_from, closure_options, dissipation_line
from .coefficient_table import (
    closure_notes,
    format_rows,
    point_rows,
    route_table,
)
from .routes import add_route_option, coefficients_at, parse_routes, route_text

DEFAULT_ROUTES = "analytic,numeric"
"""The routes tabulated without ``--route``."""


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """The ``coefficients`` sub-command's parser."""
    coeff = subparsers.add_parser(
        "coefficients",
        help="print the coefficient table of one parameter point",
        description="Print the theory's numbers at one point (e, nu0, eps): the base "
        "temperature, the Taylor coefficients, the linear operator's constants, q_c, and the "
        "TDGL coefficients by the closed forms beside the LAPACK route.",
    )
    coeff.add_argument(
        "--e", type=float, default=0.99, help="restitution coefficient, in (0, 1] (default 0.99)"
    )
    coeff.add_argument(
        "--nu0",
        type=float,
        default=0.4,
        help="mean area fraction, in [1e-12, top of g's range: 0.7 for henderson) (default 0.4)",
    )
    coeff.add_argument(
        "--eps",
        type=float,
        default=0.01,
        help="dimensionless shear rate, in [1e-6, 1] (default 0.01)",
    )
    coeff.add_argument(
        "--q",
        type=float,
        default=None,
        help="wave number to evaluate the TDGL coefficients at, in [1e-6, pi/eps) (default: "
        "the critical q_c; needed where the layering mode is stable and there is no q_c)",
    )
    add_route_option(
        coeff,
        help="the coefficient routes to tabulate, comma-separated: analytic (Table 2's closed "
        "forms), numeric (the paper's definitions with LAPACK eigenvectors), hydro-reduction "
        "(the hydrodynamics' own reduction, docs/hydro.md); default analytic,numeric",
    )
    closure_options(coeff)
    coeff.add_argument(
        "--kappa",
        default="table",
        choices=("table", "appendix"),
        help="form of the heat conductivity: the paper's Table 1 (default) or its appendix",
    )
    coeff.set_defaults(run=main)
    return coeff


def main(args: argparse.Namespace) -> int:
    """Print the table; 0 (also where there is no q_c and no ``--q``: the reason is printed)."""
    from coefficients import GranularShear, NoCriticalWavenumberError
    from coefficients.domain import check_wavenumber
    from tdgl.core.wellposedness import negative_d1

    from ..scene import Time

    text = route_text(args) or DEFAULT_ROUTES
    closure = closure_from(args)
    flow = GranularShear(
        e=args.e,
        nu0=args.nu0,
        eps=args.eps,
        g=closure.g,
        transport=closure.transport,
        kappa_form=closure.kappa_form,
    )
    if args.q is not None:
        check_wavenumber("--q", args.q, args.eps)
    rows = point_rows(flow, closure, (args.e, args.nu0, args.eps))
    notes = [dissipation_line(args.e, args.eps), *closure_notes(closure, args.nu0)]
    sigma_c = None
    try:
        q_c = f"{float(flow.q_c):.6g} / {float(flow.q_c_numeric):.6g}"
        sigma_c = (
            f"{float(flow.sigma_c):.6g} at q_c / "
            f"{float(flow.growth_rate(float(flow.q_c_numeric))):.6g} at its own q_c"
        )
    except NoCriticalWavenumberError as err:
        if args.q is None:
            print(format_rows(rows))
            print("\n".join(notes))
            print(f"\n{err.reason}. Pass --q Q for the TDGL coefficients at a chosen wave number.")
            return 0
        q_c = "none (the layering mode is stable here)"
    rows.append(("q_c closed form / LAPACK", q_c))
    if sigma_c is not None:
        rows.append(("sigma_c closed form / LAPACK", sigma_c))
    q = float(flow.q_c) if args.q is None else args.q
    rows.append(("coefficients evaluated at q", f"{q:.6g}"))
    routes = {r: coefficients_at(flow, r, q) for r in parse_routes(text)}
    print(format_rows(rows))
    print("\n".join(notes))
    print()
    print("\n".join(route_table(routes)))
    analytic = routes["analytic"] if "analytic" in routes else flow.tdgl("analytic", q=q)
    sign = negative_d1(analytic, (0.0, Time().end)).describe()
    print(f"\nsign of d1_bar (closed form, the run's check; docs/scenes.md): {sign}")
    print(
        "\neq:GL5_red: ∂τA = sigma_c*A + d_bar*∂ζ²A + beta_bar*A*|A|² + eps*gamma_bar*A*|A|⁴:"
        f" the quintic coefficient is eps*gamma_bar = {float(flow.eps) * analytic.gamma:.6e}"
        " (closed form)"
    )
    print(f"(qx of the non-layering mode = q = {q:.6g}; see docs/errata.md)")
    from ..compare.verdict import point_line

    print(point_line(flow, q))
    return 0
