"""The shearing-box DNS: cost of a step, steps to the steady bands, x-independent data, tolerance.

    .venv/bin/python -m benchmarks.shearing_box [--quick] [--budget SECONDS] [--out DIR]

At e = 0.99, ν0 = 0.4, ε = 0.01 in a box of 8λ × 4λ (λ the closed-form critical wavelength),
ROS34PW2 at rtol 10⁻⁵, one BLAS thread:

1. per grid N_x × N_y (32², 64², 128²), from the initial state of examples/shearing_box_2d.py:
   the wall time of one right-hand side, of one step, and of the 2D real transforms the step
   makes (counted, and timed one by one on the same arrays), so the step's cost against its
   FFTs; steps and wall time per unit τ on the transient τ ∈ [0, 0.04];
2. whole runs from the scenes' noise (examples/shearing_box.toml and
   examples/shearing_box_growth.toml start from the same: rms Ā = 10⁻², seed 1) to
   τ = 1.2·10⁵ on 32 × 64 (the growth example), 64² and 128² (each within ``--budget``
   seconds, default 900): steps, rejected steps and wall time to τ = 2, 200, saturation (the
   x-mean ν_max within 1 % of its final deviation) and the end, the steps per unit τ before
   and after saturation, the end state (rms|Ā|, ν range) and the last steps;
3. x-independent data: the box at N_x = 2 against the 1D DNS (:class:`hydro.LayeringDNS`,
   Radau) at the same N_y, rtol and start (four wavelengths, N_y = 64, the slow manifold of
   Ā = 0.01) to τ = 1.2·10⁵;
4. tolerance: the envelope at τ = 0.16 at rtol 10⁻⁴ … 10⁻⁶ on 32 × 64 against rtol 10⁻⁷.

Writes ``shearing_box_generated.md`` into docs/ (``--quick``: 32² and 16 × 32 only, short
spans, into ./benchmark-out). BLAS threads are pinned to 1.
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

from benchmarks.report import ROOT, machine, output_dir  # noqa: E402
from coefficients import GranularShear  # noqa: E402
from hydro import LayeringDNS, ShearingBoxDNS  # noqa: E402
from hydro.box_amplitude import envelope, fields_from_amplitude  # noqa: E402
from hydro.box_integrate import BoxStepper  # noqa: E402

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


def _scene_box(nx: int, ny: int):
    """The box and initial fields of the example scenes' noise on N_x × N_y."""
    import dataclasses

    from granular_tdgl.box_job import build
    from granular_tdgl.scene import load_scene

    scene = load_scene(ROOT / "examples" / "shearing_box_growth.toml")
    scene = dataclasses.replace(scene, domain=dataclasses.replace(scene.domain, points=(nx, ny)))
    problem = build(scene)
    return problem.box, problem.initial, problem.q


def whole_run(nx: int, ny: int, tau_end: float, budget: float) -> dict:
    """From the scenes' noise to ``tau_end`` (within ``budget`` seconds): steps and wall time
    at τ = 2, 200, saturation and the end; steps per unit τ before and after saturation."""
    box, initial, q = _scene_box(nx, ny)
    stepper = BoxStepper(box, box.conservative(initial), h=1e-4, rtol=1e-5, atol=1e-12)
    started = time.perf_counter()
    trace: list[tuple[float, int, int, float, float]] = []  # τ, steps, rejected, wall, ν_max

    def progress(tau: float) -> None:
        nu = box.mean_state(stepper.spectra)[: box.grid_.points[1]]
        st = stepper.statistics
        trace.append((tau, st.steps, st.rejected, time.perf_counter() - started, nu.max()))
        if time.perf_counter() - started > budget:
            raise KeyboardInterrupt

    ended = f"reached τ = {tau_end:g}"
    try:
        outcome = stepper.advance(tau_end, progress)
        if not outcome.reached:
            ended = outcome.message
    except KeyboardInterrupt:
        ended = f"the {budget:g} s budget"
    t, steps, rejected, wall, nu_max = (np.array(c) for c in zip(*trace, strict=True))
    deviation = nu_max - NU0
    saturated = int(np.argmax(deviation >= 0.99 * deviation[-1])) if deviation[-1] > 0.1 else -1

    def at(tau: float) -> int:
        return min(int(np.searchsorted(t, tau)), t.size - 1)

    rows = {"2": at(2.0), "200": at(200.0), "saturation": saturated, "end": t.size - 1}
    out = {"grid": f"{nx} × {ny}", "ended": ended, "tau": t[-1], "steps": int(steps[-1]),
           "rejected": int(rejected[-1]), "wall": wall[-1], "nu": (nu_max[-1],)}  # fmt: skip
    out["marks"] = {k: (t[i], int(steps[i]), wall[i]) for k, i in rows.items() if i >= 0}
    if saturated > 0 and t[-1] > t[saturated]:
        i2 = at(2.0)
        out["before"] = (steps[saturated] - steps[i2]) / (t[saturated] - t[i2])
        out["after"] = (steps[-1] - steps[saturated]) / (t[-1] - t[saturated])
        out["last_h"] = float(np.diff(t[-4:]).mean()) if t.size > 4 else float("nan")
    fields = stepper.primitive()
    a = envelope(box, fields, q) if abs(stepper.strain) < 1e-6 else None
    out["rms"] = float(np.sqrt(np.mean(np.abs(a) ** 2))) if a is not None else float("nan")
    out["nu_range"] = (float(fields["nu"].min() + NU0), float(fields["nu"].max() + NU0))
    return out


def x_independent(ny: int, tau_end: float) -> dict:
    """The box at N_x = 2 and the 1D DNS from the same slow-manifold state, rtol 10⁻⁵."""
    from hydro.reduction import slow_manifold

    dns = LayeringDNS(FLOW, 4, ny)
    z = slow_manifold(dns, dns.landau(), 0.01)
    started = time.perf_counter()
    ref = dns.run(amplitude=0.01, tau_end=tau_end, rtol=1e-5, nu_max=None, steady_tol=1e-300,
                  outputs=2)  # fmt: skip
    wall_1d = time.perf_counter() - started
    box = ShearingBoxDNS(FLOW, (8 * WAVELENGTH, 4 * WAVELENGTH), (2, ny))
    prim = dns.primitive(z)
    values = (prim[0] - NU0, prim[1], prim[2], prim[3] - box.theta0)
    initial = {n: np.broadcast_to(v, (2, ny)).copy() for n, v in zip(NAMES, values, strict=True)}
    res = box.run(initial, tau_end, [tau_end], rtol=1e-5)
    difference = np.abs(res.nu[-1, 0] + NU0 - ref.nu).max() / (ref.nu.max() - NU0)
    return {"ny": ny, "wall_1d": wall_1d, "rhs_1d": ref.stats["nfev"], "jac_1d": ref.stats["njev"],
            "wall_box": res.stats["wall_s"], "steps_box": res.stats["steps"],
            "rejected_box": res.stats["rejected"], "difference": float(difference),
            "nu_max": float(ref.nu.max())}  # fmt: skip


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
    parser.add_argument("--budget", type=float, default=900.0, help="seconds per whole run")
    parser.add_argument("--out", default=None, help="output folder")
    args = parser.parse_args()
    out = output_dir(args.out, args.quick)
    grids = ((32, 32),) if args.quick else ((32, 32), (64, 64), (128, 128))
    budget = 20.0 if args.quick else args.budget
    runs = (
        ((16, 32, 10.0),) if args.quick else ((32, 64, 1.2e5), (64, 64, 1.2e5), (128, 128, 1.2e5))
    )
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
        "## Whole runs from the scenes' noise (rtol 10⁻⁵)",
        "",
        "Steps (accepted; rejected in brackets) and wall time at τ = 2 (the transient's sheared "
        "modes gone), τ = 200, saturation (the x-mean ν_max within 1 % of its last deviation) "
        "and the end; steps per unit τ from τ = 2 to saturation and after it.",
        "",
        "| grid | ended | τ = 2 | τ = 200 | saturation | end | steps/τ before | steps/τ after "
        "| last steps (τ) | end state: rms\\|Ā\\|, ν |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for nx, ny, span in runs:
        r = whole_run(nx, ny, span, budget)
        marks = {k: f"{s} ({r['wall'] if k == 'end' else w:.0f} s)" for k, (_, s, w) in
                 r["marks"].items()}  # fmt: skip
        sat = r["marks"].get("saturation")
        sat_cell = f"τ = {sat[0]:.4g}: {marks['saturation']}" if sat else "—"
        end_cell = f"τ = {r['tau']:.4g}: {r['steps']} [{r['rejected']}] ({r['wall']:.0f} s)"
        lines.append(
            f"| {r['grid']} | {r['ended']} | {marks.get('2', '—')} | {marks.get('200', '—')} "
            f"| {sat_cell} | {end_cell} | {r.get('before', float('nan')):.3g} "
            f"| {r.get('after', float('nan')):.3g} | {r.get('last_h', float('nan')):.3g} "
            f"| {r['rms']:.4g}, {r['nu_range'][0]:.3f}–{r['nu_range'][1]:.3f} |"
        )
        print(lines[-1], flush=True)
    x = x_independent(32 if args.quick else 64, 2e3 if args.quick else 1.2e5)
    lines += [
        "",
        f"## x-independent data (N_y = {x['ny']}, four wavelengths, rtol 10⁻⁵, to the band)",
        "",
        "| | wall (s) | steps / right-hand sides | ν_max at the end |",
        "|---|---|---|---|",
        f"| 1D DNS (Radau) | {x['wall_1d']:.1f} | {x['rhs_1d']} right-hand sides, "
        f"{x['jac_1d']} Jacobians | {x['nu_max']:.4f} |",
        f"| box, N_x = 2 (ROS34PW2) | {x['wall_box']:.1f} | {x['steps_box']} steps "
        f"({x['rejected_box']} rejected) | ν(y) = the 1D one to {x['difference']:.1e} of its "
        "deviation |",
        f"| box / 1D | {x['wall_box'] / x['wall_1d']:.2f} | | |",
    ]
    print("\n".join(lines[-4:]), flush=True)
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
