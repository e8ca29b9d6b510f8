"""The coefficient route option of ``coefficients`` and ``bifurcation``: ``--method``.

The routes are Table 2's closed forms (``analytic``), the paper's definitions with LAPACK
eigenvectors (``numeric``) and the hydrodynamics' own numerical weakly nonlinear reduction
(``dns``, :func:`hydro.tdgl_coefficients`).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

ROUTES = ("analytic", "numeric", "dns")
"""The coefficient routes: Table 2's closed forms, the LAPACK route of the paper's definitions,
and the hydrodynamics' own numerical reduction (hydro.tdgl_coefficients)."""


def add_route_option(parser: argparse.ArgumentParser, help: str) -> None:
    """``--method`` (default None: the command's own)."""
    parser.add_argument("--method", default=None, help=help)


def route_text(args: argparse.Namespace) -> str | None:
    """The text given to ``--method``, None if not given."""
    return args.method


def parse_routes(text: str) -> list[str]:
    """A comma list of coefficient routes, each once; ValueError naming --method."""
    routes = [r.strip() for r in text.split(",")]
    bad = [r for r in routes if r not in ROUTES]
    if bad or not routes:
        msg = f"--method {text!r}: give one or more of {', '.join(ROUTES)}, comma-separated"
        raise ValueError(msg)
    return list(dict.fromkeys(routes))


def coefficients_at(flow: Any, route: str, q: float) -> Any:
    """The TDGL coefficients of one route at q."""
    if route == "dns":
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

    route.name = "dns"
    return route
