"""Uniform shear in grains against every closure, over a grid of (e, ν0): the closure table.

    .venv/bin/python examples/particles_closures.py [--e E ...] [--nu0 N ...] [--seeds S]
        [--particles N] [--strain S] [--out FILE]

Each point is ``--seeds`` independent :class:`particles.UniformShear` runs measured by
:func:`particles.base_state.measure`; their means are averaged, with the standard error of
that average from the runs' own errors (and the scatter of the seeds shown beside it). A
point where any run is not uniform shear is listed with its verdict, not compared. Writes a
Markdown table (default docs/particles_closures_generated.md): the grains' T, p, −P_xy and
g(d⁺) and, per closure, prediction / grains of T.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import platform
import statistics
import time
from pathlib import Path

from granular_tdgl.grains.tables import comparison
from particles import UniformShear
from particles.base_state import Measurement, measure
from particles.sampling import Estimate

QUANTITIES = ("temperature", "pressure", "shear_stress", "g_contact")


def run(e: float, nu0: float, seed: int, particles: int, strain: float) -> Measurement:
    shear = UniformShear(e, nu0, particles=particles, seed=seed)
    try:
        blocks = shear.run(strain)
    finally:
        shear.close()
    return measure(blocks, e=e, nu0=nu0, particles=shear.particles, seed=seed)


def pooled(runs: list[Measurement]) -> tuple[Measurement, float]:
    """The seeds' mean state, and the seeds' scatter of T over its standard error."""
    fields = {}
    for name in QUANTITIES:
        values = [getattr(m, name) for m in runs]
        mean = statistics.fmean(v.mean for v in values)
        error = math.sqrt(sum(v.error**2 for v in values)) / len(values)
        fields[name] = Estimate(mean, error, sum(v.blocks for v in values), True)
    spread = statistics.stdev(m.temperature.mean for m in runs) if len(runs) > 1 else 0.0
    t_error = fields["temperature"].error * math.sqrt(len(runs))
    return dataclasses.replace(runs[0], **fields), spread / t_error if t_error else 0.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--e", type=float, nargs="+", default=[0.99, 0.9, 0.7])
    parser.add_argument("--nu0", type=float, nargs="+", default=[0.1, 0.3, 0.5])
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--particles", type=int, default=500)
    parser.add_argument("--strain", type=float, default=40.0)
    parser.add_argument("--out", type=Path, default=Path("docs/particles_closures_generated.md"))
    args = parser.parse_args()
    command = (
        f"python examples/particles_closures.py --e {' '.join(map(str, args.e))} --nu0 "
        f"{' '.join(map(str, args.nu0))} --seeds {args.seeds} --particles {args.particles} "
        f"--strain {args.strain:g}"
    )
    lines = [
        "# Grains against the closures (generated)",
        "",
        f"`{command}` on {platform.machine()}, python {platform.python_version()}: "
        f"{args.seeds} seed(s) per point, frictionless Hookean disks (stiffness 1e5), units "
        "m γ̇² d²; ± is the standard error of the seeds' mean; 'scatter' is the seeds' spread of "
        "T over the error one run claims (about 1 if the error bars are honest).",
        "",
        "| e | ν0 | T | p | −P_xy | g(d⁺) | scatter | state "
        "| T: prediction / grains (g × transport) | nearest (rms log of T, p, −P_xy ratios) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for e in args.e:
        for nu0 in args.nu0:
            start = time.perf_counter()
            runs = [run(e, nu0, s, args.particles, args.strain) for s in range(args.seeds)]
            m, scatter = pooled(runs)
            cells = [f"{getattr(m, q).mean:.4g} ± {getattr(m, q).error:.2g}" for q in QUANTITIES]
            bad = [r.verdict for r in runs if not r.uniform]
            if not bad:
                rows = comparison(m)
                ratios = ", ".join(f"{p.g}×{p.transport} {r['temperature']:.3g}" for p, r in rows)
                best = min(rows, key=lambda pr: pr[1]["distance"])
                nearest = f"{best[0].g}, {best[0].transport} ({best[1]['distance']:.3g})"
                state = "uniform"
            else:
                ratios, nearest, state = "—", "—", "; ".join(bad)
            lines.append(
                f"| {e} | {nu0} | " + " | ".join(cells) + f" | {scatter:.2g} | {state} | "
                f"{ratios} | {nearest} |"
            )
            print(lines[-1], f"({time.perf_counter() - start:.0f} s)", flush=True)
    args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
