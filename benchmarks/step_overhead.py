"""Where an ETDRK4 step's time goes besides its FFTs (target: step time ≤ 1.5× its FFTs).

Run: ``python -m benchmarks.step_overhead [--scenes cba] [--rounds 5]``.

Per scene of :mod:`work_precision` (full size: (c) and (b) at 256², (a) at 2048 points), warm:

* the whole run's step time against its FFTs, timed as ``work_precision.runs.fft_time_ratio`` does
  (the run's FFT count, the solver's own, of transform pairs by the same backend, right after
  each run; median ratio of the rounds);
* the run's time split by what it calls: φ-weights (``_weights``), trial steps, the rest
  (set-up and the driver), in FFT-equivalents per step;
* the element-wise work of one trial step (its kernels, each timed alone, min of repeats), with
  the φ-weights in the run's layout (one row shared by every row of the spectrum where the
  operator has no ξ-terms, half the rows where it is point-symmetric, else full).

Ratios of one run are side by side; absolute times on a shared machine are not.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

import numpy as np

from tdgl.core import kernels
from tdgl.core.kernels import flat
from tdgl.core.stepping.etdrk4 import ETDRK4
from tdgl.core.transforms import Transforms

from .report import machine
from .work_precision.runs import run_etdrk4
from .work_precision.scenes import make_scenes


class Split:
    """Wall time spent in some ETDRK4 methods (wrapped while the context is open)."""

    NAMES = ("_weights", "trial")

    def __init__(self):
        self.seconds: dict[str, float] = defaultdict(float)
        self.weight_rows = 0
        """rows of the φ-weights the run used last (1: shared; n//2 + 1: point-symmetric)"""
        self._originals = {name: getattr(ETDRK4, name) for name in self.NAMES}

    def __enter__(self):
        for name, function in self._originals.items():
            setattr(ETDRK4, name, self._timed(name, function))
        return self

    def _timed(self, name, function):
        def wrapped(*a, **k):
            start = time.perf_counter()
            try:
                result = function(*a, **k)
                if name == "_weights":
                    self.weight_rows = result[0].shape[0]
                return result
            finally:
                self.seconds[name] += time.perf_counter() - start

        return wrapped

    def __exit__(self, *exc):
        for name, function in self._originals.items():
            setattr(ETDRK4, name, function)


def best(fn, repeats: int = 50) -> float:
    """The shortest of ``repeats`` calls (the least disturbed on a shared machine)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def fft_seconds(data: np.ndarray, count: int, real: bool) -> float:
    """Wall time of ``count`` FFTs as ``work_precision.runs.fft_time_ratio`` times them."""
    pair = Transforms(data.shape, real)
    x = np.ascontiguousarray(data.real if real else data)
    start = time.perf_counter()
    for _ in range(count // 2):
        x = pair.backward(pair.forward(x), overwrite=True)
    return time.perf_counter() - start


def kernel_times(shape: tuple[int, ...], weight_rows: int) -> dict[str, float]:
    """Each element-wise pass of a trial step alone, on arrays of the scene's size (complex),
    with φ-weights of ``weight_rows`` rows (the run's layout)."""
    rng = np.random.default_rng(0)

    def array(rows: int) -> np.ndarray:
        x = rng.standard_normal((rows, shape[-1])) + 1j * rng.standard_normal((rows, shape[-1]))
        return np.ascontiguousarray(x)

    rows = int(np.prod(shape[:-1]))
    a = [array(rows) for _ in range(14)]
    w = [array(weight_rows) for _ in range(4)]  # E or E2, Q or b1, b2, b4
    b, q = 1.0 + 0j, -1.0 + 0j
    return {
        "stage a": best(lambda: kernels.stage_a_kernel(w[0], a[0], w[1], *a[1:4])),
        "stage b": best(lambda: kernels.stage_b_kernel(w[0], a[0], w[1], *a[1:3])),
        "stage c": best(lambda: kernels.stage_c_kernel(a[0], w[1], *a[1:4])),
        "3 × N in place": 3 * best(lambda: kernels.nonlinear_kernel(flat(a[6]), b, q, True)),
        "update + estimate part": best(
            lambda: kernels.combine_estimate_kernel(
                w[0], a[0], w[1], a[1], w[2], a[2], a[3], w[3], a[4], a[5], 0.5, 0.5, a[10]
            )
        ),
        "copy of Â(t+h)": best(lambda: np.copyto(a[11], a[0])),
        "N and max|A(t+h)|": best(
            lambda: kernels.nonlinear_max_kernel(flat(a[0]), b, q, True, flat(a[12]))
        ),
        "estimate final": best(
            lambda: kernels.estimate_final_kernel(w[3], w[2], 0.75, a[2], a[3])
        ),
        "max|δ|": best(lambda: kernels.max_abs(a[13])),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", default="cba")
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    print(f"machine: {machine()}")
    scenes = make_scenes(False)
    for key in args.scenes:
        scene = scenes[key]
        state = scene.state()
        run_etdrk4(scene, state, 1e-6, "spectral", 1)  # warm (numba cache, scipy plans)
        _, _, info = run_etdrk4(scene, state, 1e-6, "spectral", 1)
        count, steps = info["transforms"], info["steps"] + info["steps_rejected"]
        rows = []
        for _ in range(args.rounds):
            with Split() as split:
                run_s, _, _ = run_etdrk4(scene, state, 1e-6, "spectral", 1)
            fft_s = fft_seconds(state.data, count, info["arithmetic"].startswith("real"))
            rows.append((run_s, fft_s, dict(split.seconds)))
        ratios = [r / f for r, f, _ in rows]
        i = int(np.argsort(ratios)[len(ratios) // 2])
        run_s, fft_s, parts = rows[i]
        fft_one = fft_s / count
        per_step = run_s / steps / fft_one
        weights = parts["_weights"] / steps / fft_one
        trial = parts["trial"] / steps / fft_one - weights
        print(
            f"\nscene ({key}), {'×'.join(map(str, state.data.shape))}: {steps} steps, "
            f"{count / steps:.2f} FFTs per step, {info['phi_evaluations']} φ-weight "
            f"evaluations; {1e3 * run_s / steps:.3f} ms per step, {1e3 * fft_one:.4f} ms per FFT"
        )
        print(
            f"  step time / FFT time: {np.median(ratios):.3f} (rounds: "
            f"{', '.join(f'{r:.3f}' for r in ratios)})"
        )
        print(
            f"  per step, in FFTs (median round): total {per_step:.2f} = trial steps "
            f"{trial:.2f} + φ-weights {weights:.2f} + set-up and driver "
            f"{per_step - trial - weights:.2f}"
        )
        times = kernel_times(state.data.shape, split.weight_rows)
        total = sum(times.values())
        print(
            f"  element-wise passes of one trial step, each alone (φ-weights of "
            f"{split.weight_rows} rows): {1e3 * total:.3f} ms = {total / fft_one:.2f} FFTs"
        )
        for name, seconds in times.items():
            print(f"    {name:24s} {1e3 * seconds:7.3f} ms")


if __name__ == "__main__":
    main()
