"""The layering instability in grains: one sheared column, run into OUT as it goes.

    .venv/bin/python examples/particles_layering.py --seed 0 --out grains/column-0/
        [--e 0.7] [--nu0 0.6] [--height 80] [--width 30] [--strain 3000] [--stiffness 2e4]

A :class:`particles.column.ShearedColumn` from uniform shear, sampled every strain 5 into
``OUT/column.csv`` and ``OUT/profiles.csv`` (:mod:`granular_tdgl.grains.column_files`); an
ensemble of seeds is compared with the hydrodynamics by ``examples/particles_layering_report.py``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from granular_tdgl.grains.column_files import run_column
from particles.column import ShearedColumn


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--e", type=float, default=0.7)
    parser.add_argument("--nu0", type=float, default=0.6)
    parser.add_argument("--height", type=float, default=80.0)
    parser.add_argument("--width", type=float, default=30.0)
    parser.add_argument("--strain", type=float, default=3000.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--stiffness", type=float, default=2e4)
    parser.add_argument("--out", type=Path, required=True)
    a = parser.parse_args()
    column = ShearedColumn(
        a.e, a.nu0, height=a.height, width=a.width, seed=a.seed, stiffness=a.stiffness
    )
    samples = run_column(column, a.strain, a.out)
    print(f"{samples} samples in {a.out}")


if __name__ == "__main__":
    main()
