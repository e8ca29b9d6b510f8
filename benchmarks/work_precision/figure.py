"""The work-precision figure: wall time against error, per scene and comparison."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def plot(results: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(results)
    fig, axes = plt.subplots(2, len(keys), figsize=(4.2 * len(keys), 7.2), squeeze=False)
    markers = {
        "etdrk4": "o",
        "etd35": "h",
        "runge-kutta": "s",
        "euler": "v",
        "implicit": "^",
        "crank-nicolson": "D",
        "scipy": "P",
        "dedalus": "*",
    }
    for col, key in enumerate(keys):
        pts = results[key]["points"]
        for row, comp in enumerate((1, 2)):
            ax = axes[row][col]
            labels = sorted({(p.solver, p.n) for p in pts if p.comparison == comp})
            for solver, n in labels:
                sel = [
                    (p.seconds, p.error)
                    for p in pts
                    if p.comparison == comp
                    and p.solver == solver
                    and p.n == n
                    and p.seconds
                    and p.error
                ]
                if not sel:
                    continue
                sel.sort(key=lambda x: x[1])
                s, e = zip(*sel, strict=True)
                mk = next((m for k, m in markers.items() if solver.startswith(k)), "x")
                ax.loglog(e, s, marker=mk, ms=4, lw=1, label=f"{solver} n={n}")
            ax.axvline(1e-6, color="grey", lw=0.5, ls=":")
            ax.set_xlabel("relative L2 error at final time")
            ax.set_ylabel("wall time [s]")
            ax.set_title(f"({key}) comparison ({comp})", fontsize=9)
            ax.legend(fontsize=5)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
