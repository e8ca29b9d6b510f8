"""The coefficient route option of ``coefficients`` and ``bifurcation``: ``--route``.

The routes are Table 2's closed forms (``analytic``), the paper's definitions with LAPACK
eigenvectors (``numeric``) and the hydrodynamics' own numerical weakly nonlinear reduction
(``hydro-reduction``, :func:`hydro.tdgl_coefficients`). The old spellings ``--method`` and
``dns`` still work; each use says so once (:func:`foundation.renames.renamed`).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from foundation.renames import renamed

ROUTES = ("analytic", "numeric", "hydro-reduction")
"""The coefficient routes: Table 2's closed forms, the LAPACK route of the paper's definitions,
and the hydrodynamics' own numerical reduction (hydro.tdgl_coefficients)."""
OLD_VALUES = {"dns": "hydro-reduction"}
"""Old route names and the new ones."""


def add_route_option(parser: argparse.ArgumentParser, help: str) -> None:
    """``--route`` (default None: the command's own), and its old spelling ``--method``,
    hidden from the help."""
    parser.add_argument("--route", default=None, help=help)
    parser.add_argument("--method", default=None, help=argparse.SUPPRESS)


def route_text(args: argparse.Namespace) -> str | None:
    """The text given to ``--route`` (or to its old spelling ``--method``), None if neither."""
    if args.method is None:
        return args.route
    renamed("--method", "--route")
    if args.route is not None:
        msg = "--method is the old spelling of --route: give --route only"
        raise ValueError(msg)
    return args.method


def parse_routes(text: str) -> list[str]:
    """A comma list of coefficient routes, each once; ValueError naming --route."""
    routes = [r.strip() for r in text.split(",")]
    bad = [r for r in routes if r not in ROUTES and r not in OLD_VALUES]
    if bad or not routes:
        msg = f"--route {text!r}: give one or more of {', '.join(ROUTES)}, comma-separated"
        raise ValueError(msg)
    for old in dict.fromkeys(r for r in routes if r in OLD_VALUES):
        renamed(f"--route {old}", f"--route {OLD_VALUES[old]}")
    return list(dict.fromkeys(OLD_VALUES.get(r, r) for r in routes))


def coefficients_at(flow: Any, route: str, q: float) -> Any:
    """The TDGL coefficients of one route at q."""
    if route == "hydro-reduction":
        from hydro import tdgl_coefficients

        return tdgl_coefficients(flow, q=q)
    return flow.tdgl(route, q=q)


def hydro_reduction_route(progress: bool, closure: Any) -> Any:
    """The hydrodynamic coefficients at one point (``granular_sweep``'s route), with a bar."""
    from coefficients import GranularShear
    from hydro import tdgl_coefficients

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(desc="hydrodynamic coefficients", unit=" points", file=sys.stderr)

    def route(e: float, nu0: float, eps: float, q: float) -> tuple[float, ...]:
        flow = GranularShear(e=e, nu0=nu0, eps=eps, g=closure.g, transport=closure.transport)
        c = tdgl_coefficients(flow, q=q)
        if bar is not None:
            bar.update()
        return c.sigma_c, c.d, c.beta, c.gamma

    route.name = "hydro-reduction"
    return route
