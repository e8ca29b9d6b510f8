"""``granular-tdgl bifurcation``: the steady states of the TDGL amplitude equation and their
stability along a sweep of one parameter, a figure and a table (:mod:`tdgl.analysis`).

Needs only the coefficients and the analysis layer (matplotlib, no py-pde). The granular model
sweeps one of ν0, e, ε with the coefficients of a route (:mod:`granular_tdgl.commands.routes`);
the generic cubic-quintic model sweeps σ with fixed β, γ, ε. ``--model hydro`` is
:mod:`granular_tdgl.commands.hydro_bifurcation`.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..closure_args import closure_from, closure_options
from . import hydro_bifurcation, ranges
from .diagram_outputs import add_output_options, diagram_outputs
from .routes import add_route_option, hydro_reduction_route, parse_routes, route_text

DEFAULTS = {"nu0": "0.4", "e": "0.99", "beta": None, "gamma": "0"}
"""The values of the options not given (ε: :func:`_defaults`)."""


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """The ``bifurcation`` sub-command's parser (both models)."""
    bif = subparsers.add_parser(
        "bifurcation",
        help="steady states and their stability along a parameter sweep: a figure and a table",
        description="Follow the homogeneous steady states of the TDGL amplitude equation "
        "(A = 0 and the finite-amplitude branches), their stability and the kind of "
        "bifurcation, along a sweep of one parameter. Granular model: sweep exactly one of "
        "--nu0, --e, --eps; the TDGL coefficients come from the granular hydrodynamics. "
        "Generic cubic-quintic model: sweep --sigma with fixed --beta, --gamma, --eps. "
        f"{ranges.HELP} Writes a PNG figure and a CSV table (one row per value) and prints a "
        "summary. A COUNT so "
        "large that the sweep would need more than half of the memory available now is "
        "refused before any work.",
    )
    bif.add_argument(
        "--nu0",
        default=None,
        help="area fraction of the grains, between 0 and the top of g's range (0.7 for "
        "henderson; default 0.4)",
    )
    bif.add_argument(
        "--e",
        default=None,
        help="restitution coefficient of a collision, above 0 and at most 1 (default 0.99)",
    )
    bif.add_argument(
        "--eps",
        default=None,
        help="the small parameter epsilon > 0: shear rate of the granular model (default "
        "0.01), or the factor of the quintic term of the generic model (default 1)",
    )
    bif.add_argument(
        "--sigma",
        default=None,
        help="generic model: range START:STOP[:COUNT] of the linear growth rate sigma; a "
        "negative START needs the = form, e.g. --sigma=-0.5:0.5:201",
    )
    bif.add_argument(
        "--beta", default=None, help="generic model: cubic coefficient beta (required)"
    )
    bif.add_argument(
        "--gamma", default=None, help="generic model: quintic coefficient gamma (default 0)"
    )
    add_output_options(bif)
    bif.add_argument(
        "--model",
        choices=("tdgl", "hydro"),
        default="tdgl",
        help="tdgl (default): the homogeneous steady states of the TDGL amplitude equation; "
        "hydro: the steady layered states of the hydrodynamics (eqs. hy1-hy4) by continuation "
        "in a box of fixed length, beside the TDGL's for the same box mode (docs/hydro.md). "
        "With hydro, exactly one of --nu0, --e, --eps, --box is a range",
    )
    hydro_bifurcation.add_options(bif)
    add_route_option(
        bif,
        help="--model tdgl, granular: the coefficient route, analytic (Table 2's closed forms, "
        "default), numeric (the paper's definitions, LAPACK) or hydro-reduction (the "
        "hydrodynamics' own reduction, tens of ms per point)",
    )
    closure_options(bif)
    bif.add_argument("--no-progress", action="store_true", help="no progress bar")
    bif.set_defaults(run=main)
    return bif


def parse_value(name: str, text: str, closure: Any) -> Any:
    """A number, or a range (:mod:`granular_tdgl.commands.ranges`) as an ascending linspace;
    ValueError naming --name (a granular parameter within its domain under the closure,
    :meth:`Closure.interval`)."""
    import numpy as np

    value = ranges.parse(name, text, "0.35:0.6:20")
    granular = name in ("e", "nu0", "eps")
    for v in ranges.values(value):
        if not np.isfinite(v) or (granular and not closure.interval(name).contains(v)):
            limit = (
                f"{name} must lie in {closure.interval(name)}"
                + (f" for g = {closure.g_name}" if name == "nu0" else "")
                if granular
                else f"{name} must be finite"
            )
            msg = f"--{name} {text!r}: {v:g} is out of range ({limit})"
            raise ValueError(msg)
    if isinstance(value, ranges.Range):
        return np.linspace(value.start, value.stop, value.count)
    return value


def main(args: argparse.Namespace) -> int:
    """Sweep, write the figure and the table, print the summary; 0."""
    if args.model == "hydro":
        return hydro_bifurcation.main(args)
    import numpy as np

    from foundation.memory import check_memory
    from tdgl.analysis import report, sweep, table

    closure = closure_from(args)
    route = route_text(args)
    if args.sigma is not None and route is not None:
        msg = "--route (the granular coefficient route) does not apply to the generic --sigma"
        raise ValueError(msg)
    if args.box is not None or args.points is not None or args.modes is not None:
        msg = "--box, --points and --modes belong to --model hydro"
        raise ValueError(msg)
    generic = args.sigma is not None
    if generic and closure != type(closure)():
        msg = "--g and --transport belong to the granular model, not the generic --sigma"
        raise ValueError(msg)
    names = ("sigma", "beta", "gamma", "eps") if generic else ("nu0", "e", "eps")
    if generic and (args.nu0 is not None or args.e is not None):
        msg = "--sigma (generic model) cannot be combined with --nu0 or --e"
        raise ValueError(msg)
    if not generic and (args.beta is not None or args.gamma is not None):
        msg = "--beta and --gamma need --sigma START:STOP[:COUNT] (generic model)"
        raise ValueError(msg)
    defaults = {**DEFAULTS, "eps": "0.01" if not generic else "1"}
    values: dict[str, float | np.ndarray] = {}
    for name in names:
        text = getattr(args, name)
        text = defaults[name] if text is None else text
        if text is None:
            msg = f"--{name} is required with --sigma"
            raise ValueError(msg)
        count = ranges.count_text(text) or ""
        if count.isdigit():  # refused before the range is built
            n = int(count)
            check_memory(f"--{name} COUNT", n, sweep.memory_estimate(n), sweep.memory_limit())
        values[name] = parse_value(name, text, closure)
    swept = [n for n, v in values.items() if np.ndim(v) == 1]
    if generic and swept != ["sigma"]:
        msg = "with --sigma only σ is swept: --beta, --gamma and --eps must be single numbers"
        if np.ndim(values["sigma"]) == 0:
            msg = "--sigma must be a range START:STOP[:COUNT]"
        raise ValueError(msg)
    if len(swept) != 1:
        flags = ", ".join(f"--{n}" for n in names)
        got = ", ".join(f"--{n}" for n in swept) or "none"
        msg = f"exactly one of {flags} must be a range START:STOP[:COUNT] (got {got})"
        raise ValueError(msg)
    png, csv = diagram_outputs(args)
    if generic:
        result = sweep.generic_sweep(
            values["sigma"], values["beta"], values["gamma"], values["eps"]
        )
    else:
        fixed = {n: float(v) for n, v in values.items() if n != swept[0]}
        routes = parse_routes(route or "analytic")
        if len(routes) != 1:
            msg = f"--route {route!r}: a sweep takes one route, not a list"
            raise ValueError(msg)
        chosen = (
            hydro_reduction_route(not args.no_progress, closure)
            if routes[0] == "hydro-reduction"
            else routes[0]
        )
        result = sweep.granular_sweep(
            swept[0],
            values[swept[0]],
            **fixed,
            g=closure.g,
            transport=closure.transport,
            route=chosen,
        )
    from tdgl.analysis.plot import plot_sweep

    table.write_csv(result, csv)
    plot_sweep(result, png)
    print(report.summary(result))
    if not generic:
        from ..compare.verdict import sweep_line

        x = np.asarray(values[swept[0]])
        print(sweep_line(swept[0], x[np.asarray(result.unstable)], fixed, closure))
    print(f"wrote {png} and {csv}")
    return 0
