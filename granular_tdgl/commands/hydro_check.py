"""``granular-tdgl hydro-check``: the TDGL held against a direct simulation of the
hydrodynamics; the check is :mod:`granular_tdgl.compare.check`."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..closure_args import closure_options
from ..startup import interrupts_raise


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """The ``hydro-check`` sub-command's parser."""
    check = subparsers.add_parser(
        "hydro-check",
        help="hold the TDGL against a direct simulation of the hydrodynamics (1D layering)",
        description="Run the granular hydrodynamics (eqs. hy1-hy4, variation along y only, "
        "in the frame of the uniform shear) from a small layering amplitude, beside the "
        "uniform TDGL with the paper's coefficients and with the coefficients the "
        "hydrodynamics implies; write a table (growth rates, cubic and quintic coefficients, "
        "blow-up against the simulated amplitude, the validity bound where `run` stops and the "
        "nonlinear departure of the growth rate, end state) and "
        "three figures into --out. See docs/hydro.md.",
    )
    check.add_argument("--e", type=float, default=0.99, help="restitution coefficient, in (0, 1]")
    check.add_argument(
        "--nu0", type=float, default=0.4, help="area fraction, in [1e-12, top of g's range)"
    )
    check.add_argument("--eps", type=float, default=0.01, help="shear rate, in [1e-6, 1]")
    check.add_argument(
        "--amplitude", type=float, default=0.01, help="initial layering amplitude |A| (TDGL units)"
    )
    check.add_argument(
        "--points",
        type=int,
        default=64,
        help="grid points of the simulation (even, >= 8; refused if its dense Jacobian would "
        "need more than half of the memory available)",
    )
    check.add_argument(
        "--q",
        type=float,
        default=None,
        help="layering wave number, in [1e-6, pi/eps) (default: the critical q_c, or q_c at "
        "nu0 = 0.4 where the mode is stable)",
    )
    check.add_argument(
        "--tau-end",
        type=float,
        default=None,
        help="final tau (default: 12 e-folding times of the growth rate)",
    )
    check.add_argument(
        "--nu-max",
        type=float,
        default=None,
        help="stop the simulation when the largest area fraction reaches this (default: the "
        "top of the radial distribution function's range, 0.7 for henderson; 0: never)",
    )
    check.add_argument(
        "--out", type=Path, default=Path("hydro_check"), help="output folder (default hydro_check)"
    )
    check.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the table and figures of an earlier check",
    )
    closure_options(check)
    check.add_argument("--no-progress", action="store_true", help="no progress bar")
    check.set_defaults(run=main)
    return check


def main(args: argparse.Namespace) -> int:
    """Run the check, write its table and figures; 0."""
    from ..compare.check import main as check

    interrupts_raise()
    return check(args)
