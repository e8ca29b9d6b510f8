"""``granular-tdgl particles``: uniform shear in grains (LAMMPS) beside every closure."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..startup import interrupts_raise


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """The ``particles`` sub-command's parser."""
    p = subparsers.add_parser(
        "particles",
        help="uniform shear of inelastic disks in LAMMPS beside every closure's prediction",
        description="Run frictionless inelastic disks in uniform shear (LAMMPS, Lees-Edwards; "
        "the optional [particles] extra) and compare the stationary T, p, -P_xy and g(d+) "
        "with every closure's prediction. Writes OUT/blocks.csv as it goes, then "
        "OUT/base_state.csv and OUT/closures.csv; Ctrl-C keeps the blocks run so far and "
        "averages them. Units: m gamma_dot^2 d^2 (docs/particles.md).",
    )
    p.add_argument("--e", type=float, required=True, help="restitution coefficient, 0 < e ≤ 1")
    p.add_argument("--nu0", type=float, required=True, help="area fraction, 0 < nu0 ≤ 0.72")
    p.add_argument("--particles", type=int, default=2000, help="disks (≥ 16; default 2000)")
    p.add_argument("--strain", type=float, default=40.0, help="total strain γ̇t (≥ 16; default 40)")
    p.add_argument("--seed", type=int, default=0, help="seed of the initial state (default 0)")
    p.add_argument(
        "--stiffness",
        type=float,
        default=1e5,
        help="spring constant k_n d²/T_s (≥ 1e3; default 1e5: overlaps ~0.3 %% of d)",
    )
    p.add_argument("--out", required=True, help="output directory (made if missing)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=main)
    return p


def main(args: argparse.Namespace) -> int:
    """Run the check and print its summary; 0, or 130 if Ctrl-C ended it early."""
    from ..grains.check import check, summary

    interrupts_raise()
    result = check(
        args.e,
        args.nu0,
        Path(args.out),
        particles=args.particles,
        strain=args.strain,
        seed=args.seed,
        stiffness=args.stiffness,
        progress=not args.no_progress,
    )
    print(summary(result))
    if result.status == "interrupted":
        print("granular-tdgl particles: interrupted (Ctrl-C); the blocks run so far are kept",
              file=sys.stderr)  # fmt: skip
        return 130
    return 0
