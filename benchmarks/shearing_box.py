"""The shearing-box DNS: cost per unit τ against the grid, a step against its FFTs, tolerance.

    .venv/bin/python -m benchmarks.shearing_box [--quick] [--budget SECONDS] [--out DIR]

At e = 0.99, ν0 = 0.4, ε = 0.01 in a box of 8λ × 4λ (λ the closed-form critical wavelength),
from the initial state of examples/shearing_box_2d.py (an envelope Ā of rms 10⁻² with
ξ-structure, on the layering carrier), ROS34PW2:

1. per grid N_x × N_y (32², 64², 128²): the wall time of one right-hand side, of one step,
   and of the 2D real transforms the step makes (counted, and timed one by one on the same
   arrays: ``numpy.fft.rfftn``/``irfftn`` of one field), so the step's cost against its
   FFTs; steps and wall time per unit τ on the transient τ ∈ [0, 0.04] at rtol 10⁻⁵;
2. how far 64² and 128² get towards τ = 10⁵ in ``--budget`` seconds (default 600: ten
   minutes) from τ = 0 at rtol 10⁻⁵, and how long the transient τ ≤ 2 took;
3. tolerance: the envelope's rms and ξ-coherence at τ = 0.16 (the shear's transient: k_x ≠ 0
   modes in the opposite window of the band) at rtol 10⁻⁴, 10⁻⁵, 10⁻⁶ on 32 × 64, against
   rtol 10⁻⁷.

Writes ``shearing_box_generated.md`` into docs/ (``--quick``: 32² only, a 20 s budget, into
./benchmark-out). BLAS threads are pinned to 1.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402
from collections.abc import Iterator  # noqa: E402
from contextlib import contextmanager  # noqa: E402
from unittest.mock import patch  # noqa: E402

import numpy as np  # noqa: E402

from benchmarks.report import machine, output_dir  # noqa: E402
from coefficients import GranularShear  # noqa: E402
from hydro import LayeringDNS, ShearingBoxDNS  # noqa: E402
from hydro.box_amplitude import envelope, fields_from_amplitude  # noqa: E402

E, NU0, EPS = 0.99, 0.4, 0.01
FLOW = GranularShear(E, NU0, EPS)
WAVELENGTH = LayeringDNS(FLOW, points=8).grid.length
NAMES = ("nu", "u", "w", "theta")


def make_box(nx: int, ny: int) -> tuple[ShearingBoxDNS, dict]:
    """The 8λ × 4λ box and the initial fields of an envelope with ξ-structure."""
    box = ShearingBoxDNS(FLOW, (8 * WAVELENGTH, 4 * WAVELENGTH), (nx, ny))
    x, _ = box.grid()
    rng = np.random.default_rng(1)
    k = 2 * np.pi / WAVELENGTH
    a = np.zeros(x.shape, complex)
    for i in range(1, 6):  # modes along the flow, uniform across it
        a += (rng.normal() + 1j * rng.normal()) * np.exp(1j * i * k * x / 8) * np.exp(-0.1 * i**2)
    a = 1e-2 * (1 + a / np.sqrt(np.mean(np.abs(a) ** 2)))
    return box, fields_from_amplitude(box, a, float(FLOW.q_c))


@contextmanager
def counting_transforms() -> Iterator[list[int]]:
    """Counts the 2D real transforms (``numpy.fft.rfftn``/``irfftn``, in fields) made inside."""
    count = [0]
    forward, inverse = np.fft.rfftn, np.fft.irfftn

    def counted(function):
        def wrapped(values, *args, **kwargs):
            count[0] += values.size // (values.shape[-1] * values.shape[-2])
            return function(values, *args, **kwargs)

        return wrapped

    with (
        patch.object(np.fft, "rfftn", counted(forward)),
        patch.object(np.fft, "irfftn", counted(inverse)),
    ):
        yield count


def per_grid(nx: int, ny: int) -> dict:
    """Right-hand side, step and FFT costs, steps per τ on the transient."""
    box, initial = make_box(nx, ny)
    spectra = box.conservative(initial)
    box.rhs(spectra, 0.1)  # warm
    repeats = max(3, int(2e5 / (nx * ny)))
    started = time.perf_counter()
    for _ in range(repeats):
        box.rhs(spectra, 0.1)
    rhs = (time.perf_counter() - started) / repeats
    field = box.grid_.inverse(spectra)[0]
    spectrum = spectra[0]
    started = time.perf_counter()
    for _ in range(repeats * 10):
        np.fft.rfftn(field)
        np.fft.irfftn(spectrum, s=field.shape, axes=(0, 1))
    transform = (time.perf_counter() - started) / (repeats * 20)
    with counting_transforms() as count:
        res = box.run(initial, 0.04, [0.04], rtol=1e-5)
    steps = res.stats["steps"] + res.stats["rejected"]
    per_step = res.stats["wall_s"] / steps
    transforms = count[0] / steps
    return {
        "grid": f"{nx} × {ny}",
        "rhs_ms": 1e3 * rhs,
        "step_ms": 1e3 * per_step,
        "transforms": transforms,
        "fft_ms": 1e3 * transforms * transform,
        "ratio": per_step / (transforms * transform),
        "steps_per_tau": res.stats["steps"] / 0.04,
        "wall_per_tau": res.stats["wall_s"] / 0.04,
    }


def budget_run(nx: int, ny: int, budget: float) -> dict:
    """How far the box gets from τ = 0 in ``budget`` seconds (towards τ = 10⁵), and when it
    passed the transient τ = 2."""
    box, initial = make_box(nx, ny)
    started = time.perf_counter()
    reached, transient = [0.0], [np.inf]

    def progress(tau: float) -> None:
        reached[0] = tau
        if tau >= 2.0 and transient[0] == np.inf:
            transient[0] = time.perf_counter() - started
        if time.perf_counter() - started > budget:
            raise KeyboardInterrupt  # the run returns what it has, status "interrupted"

    res = box.run(initial, 1e5, [1e5], rtol=1e-5, progress=progress)
    wall = time.perf_counter() - started
    ended = f"the {budget:g} s budget" if res.status == "interrupted" else res.message
    return {"grid": f"{nx} × {ny}", "tau": reached[0], "wall": wall, "steps": res.stats["steps"],
            "transient": transient[0], "ended": ended}  # fmt: skip


def tolerance(nx: int, ny: int) -> list[dict]:
    """Envelope measures at τ = 0.16 against rtol."""
    box, initial = make_box(nx, ny)
    q = float(FLOW.q_c)
    out = []
    for rtol in (1e-7, 1e-6, 1e-5, 1e-4):
        res = box.run(initial, 0.16, [0.16], rtol=rtol)
        a = envelope(box, {n: getattr(res, n)[-1] for n in NAMES}, q)
        rms = float(np.sqrt(np.mean(np.abs(a) ** 2)))
        out.append({"rtol": rtol, "rms": rms, "steps": res.stats["steps"],
                    "wall": res.stats["wall_s"], "a": a})  # fmt: skip
    reference = out[0]["a"]
    for row in out:
        row["error"] = float(np.abs(row["a"] - reference).max() / np.abs(reference).max())
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="32² only, 20 s budget")
    parser.add_argument("--budget", type=float, default=600.0, help="seconds per budget run")
    parser.add_argument("--out", default=None, help="output folder")
    args = parser.parse_args()
    out = output_dir(args.out, args.quick)
    grids = ((32, 32),) if args.quick else ((32, 32), (64, 64), (128, 128))
    budget = 20.0 if args.quick else args.budget
    lines = [
        "# Shearing-box DNS benchmark (generated)",
        "",
        f"`python -m benchmarks.shearing_box` on {machine()}. Box 8λ × 4λ, e = {E}, "
        f"ν0 = {NU0}, ε = {EPS}, ROS34PW2, one BLAS thread.",
        "",
        "## Cost against the grid (transient τ ∈ [0, 0.04], rtol 10⁻⁵)",
        "",
        "| grid | rhs (ms) | step (ms) | 2D transforms per step | their cost (ms) "
        "| step / its FFTs | steps per τ | wall s per τ |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for nx, ny in grids:
        r = per_grid(nx, ny)
        lines.append(
            f"| {r['grid']} | {r['rhs_ms']:.2f} | {r['step_ms']:.2f} | {r['transforms']:.0f} "
            f"| {r['fft_ms']:.2f} | {r['ratio']:.2f} | {r['steps_per_tau']:.0f} "
            f"| {r['wall_per_tau']:.0f} |"
        )
        print(lines[-1], flush=True)
    lines += [
        "",
        f"## How far a run gets in {budget:g} s (from τ = 0, rtol 10⁻⁵)",
        "",
        "| grid | τ reached (of 10⁵) | steps | wall (s) | the transient τ ≤ 2 took (s) | ended |",
        "|---|---|---|---|---|---|",
    ]
    for nx, ny in ((32, 32),) if args.quick else ((64, 64), (128, 128)):
        r = budget_run(nx, ny, budget)
        lines.append(
            f"| {r['grid']} | {r['tau']:.4g} | {r['steps']} | {r['wall']:.0f} "
            f"| {r['transient']:.0f} | {r['ended']} |"
        )
        print(lines[-1], flush=True)
    lines += [
        "",
        "## Tolerance (32 × 64, envelope Ā at τ = 0.16 against rtol 10⁻⁷)",
        "",
        "| rtol | steps | wall (s) | rms Ā | max abs(Ā − Ā_ref) / max abs(Ā_ref) |",
        "|---|---|---|---|---|",
    ]
    for row in tolerance(*((16, 32) if args.quick else (32, 64))):
        lines.append(
            f"| {row['rtol']:g} | {row['steps']} | {row['wall']:.1f} | {row['rms']:.5g} "
            f"| {row['error']:.1e} |"
        )
        print(lines[-1], flush=True)
    path = out / "shearing_box_generated.md"
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
