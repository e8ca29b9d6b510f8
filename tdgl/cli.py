"""The ``granular-tdgl`` command line.

Sub-commands import only what they need: ``coefficients`` touches neither py-pde nor numba.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np


def _coefficients(args: argparse.Namespace) -> int:
    from coefficients import GranularShear, NoCriticalWavenumberError

    flow = GranularShear(e=args.e, nu0=args.nu0, eps=args.eps, g=args.g, kappa_form=args.kappa)
    rows: list[tuple[str, str]] = [
        ("e, nu0, eps", f"{args.e:g}, {args.nu0:g}, {args.eps:g}  (g = {args.g})"),
        ("theta0 (eq:theta0, 1-e^2 = eps^2)", f"{float(flow.theta0):.6g}"),
    ]
    t = flow.taylor
    for name in ("g0", "p0", "dp0", "xi0", "eta0", "deta0", "kappa0", "lambda0"):
        rows.append((f"  {name}", f"{float(getattr(t, name)):.6g}"))
    for name in ("c1", "c2", "c3", "J", "r_a", "r_b", "r_c", "r2", "r4"):
        rows.append((name, f"{float(getattr(flow, name)):.6g}"))
    try:
        q = float(flow.q_c) if args.q is None else args.q
    except NoCriticalWavenumberError as err:
        print("\n".join(f"{k:<36} {v}" for k, v in rows))
        print(f"\n{err}")
        return 0
    rows.append(
        ("q_c closed form / LAPACK", f"{float(flow.q_c):.6g} / {float(flow.q_c_numeric):.6g}")
    )
    rows.append(("coefficients evaluated at q", f"{q:.6g}"))
    analytic, numeric = flow.tdgl("analytic", q=q), flow.tdgl("numeric", q=q)
    header = f"{'TDGL coefficient':<36} {'closed form':>14} {'LAPACK route':>14} {'rel. diff':>10}"
    table = []
    for label, name in (
        ("sigma_c", "sigma_c"),
        ("d_bar", "d"),
        ("beta_bar", "beta"),
        ("gamma_bar", "gamma"),
    ):
        a, n = getattr(analytic, name), getattr(numeric, name)
        table.append(f"{label:<36} {a:>14.6e} {n:>14.6e} {abs(a - n) / abs(n):>10.2e}")
    tau = np.array([0.0, 0.01, 0.1, 1.0])
    for label, fn in (("d1_bar", "d1"), ("d2_bar", "d2")):
        for ti, a, n in zip(
            tau, getattr(analytic, fn)(tau), getattr(numeric, fn)(tau), strict=True
        ):
            table.append(f"{label + f'(tau={ti:g})':<36} {a:>14.6e} {n:>14.6e}")
    print("\n".join(f"{k:<36} {v}" for k, v in rows))
    print()
    print(header)
    print("\n".join(table))
    print(f"\n(qx of the non-layering mode = q = {q:.6g}; see docs/errata.md)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``granular-tdgl``."""
    parser = argparse.ArgumentParser(prog="granular-tdgl", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    coeff = sub.add_parser("coefficients", help="print the coefficient table of one point")
    coeff.add_argument("--e", type=float, default=0.99, help="restitution coefficient (0, 1]")
    coeff.add_argument("--nu0", type=float, default=0.4, help="area fraction (0, 0.7)")
    coeff.add_argument("--eps", type=float, default=0.01, help="shear rate epsilon > 0")
    coeff.add_argument("--q", type=float, default=None, help="wave number (default q_c)")
    coeff.add_argument("--g", default="henderson", help="radial distribution function")
    coeff.add_argument("--kappa", default="table", choices=("table", "appendix"))
    coeff.set_defaults(run=_coefficients)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``granular-tdgl``."""
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except ValueError as err:
        print(f"granular-tdgl {args.command}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
