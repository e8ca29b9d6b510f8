"""Uniform shear in grains against every closure, over a grid of (e, ν0): the closure table.

    .venv/bin/python examples/particles_closures.py [--particles N] [--strain S] [--out FILE]

Each point is one :class:`particles.UniformShear` run (seed 0) measured by
:func:`particles.base_state.measure`; a point that is not uniform shear is listed with its
verdict, not compared. Writes a Markdown table (default docs/particles_closures_generated.md):
the grains' T, p, −P_xy and g(d⁺) with their errors and, per closure, prediction / grains.
"""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

from particles import UniformShear
from particles.base_state import measure

from granular_tdgl.grains.tables import comparison

E_VALUES = (0.99, 0.9, 0.7)
NU_VALUES = (0.1, 0.3, 0.5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=500)
    parser.add_argument("--strain", type=float, default=40.0)
    parser.add_argument("--out", type=Path, default=Path("docs/particles_closures_generated.md"))
    args = parser.parse_args()
    lines = [
        "# Grains against the closures (generated)",
        "",
        f"`python examples/particles_closures.py --particles {args.particles} --strain "
        f"{args.strain:g}` on {platform.machine()}, python {platform.python_version()}: one "
        "seed per point, frictionless Hookean disks (stiffness 1e5), units m γ̇² d².",
        "",
        "| e | ν0 | T ± | p ± | −P_xy ± | g(d⁺) ± | state | T ratio (g × transport: prediction / grains) | nearest |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for e in E_VALUES:
        for nu0 in NU_VALUES:
            start = time.perf_counter()
            shear = UniformShear(e, nu0, particles=args.particles, seed=0)
            try:
                blocks = shear.run(args.strain)
            finally:
                shear.close()
            m = measure(blocks, e=e, nu0=nu0, particles=shear.particles, seed=0)
            cells = [
                f"{x.mean:.4g} ± {x.error:.2g}"
                for x in (m.temperature, m.pressure, m.shear_stress, m.g_contact)
            ]
            if m.uniform:
                rows = comparison(m)
                ratios = ", ".join(
                    f"{p.g[:4]}×{p.transport[:5]} {r['temperature']:.3g}" for p, r in rows
                )
                best = min(rows, key=lambda pr: pr[1]["distance"])
                nearest = f"{best[0].g}, {best[0].transport} ({best[1]['distance']:.3g})"
            else:
                ratios, nearest = "—", "—"
            lines.append(
                f"| {e} | {nu0} | " + " | ".join(cells) + f" | {m.verdict} | {ratios} | {nearest} |"
            )
            print(lines[-1], f"({time.perf_counter() - start:.0f} s)", flush=True)
    args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
