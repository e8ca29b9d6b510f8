"""FFT backends for the spectral stepper, measured side by side in one process.

Times a forward plus inverse transform pair of the shapes of the benchmark scenes (2048 points
complex, 256² complex, 256² real-to-complex) with scipy.fft (complex: in place, with
``overwrite_x``; real: into new arrays, as scipy has no output argument), pyFFTW (planned FFTW
objects between fixed arrays, FFTW_MEASURE and FFTW_PATIENT, the inverse normalised by the
object) and ducc0 (into given arrays, the 1/M in the transform), where installed, on one and
on two threads. The backends are interleaved round by round (the machine is shared: only
ratios of one run mean anything); each number is the median over rounds of the best of a few
repeats. Prints a table; ``--quick`` takes fewer rounds.

Run: ``python -m benchmarks.fft_backends [--quick]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from scipy import fft

from benchmarks.report import machine

Pair = Callable[[], None]


def _scipy(x: np.ndarray, real: bool, workers: int) -> Pair:
    axes = tuple(range(x.ndim))
    if real:

        def pair() -> None:
            fft.irfftn(fft.rfftn(x, axes=axes, workers=workers), s=x.shape, axes=axes,
                       workers=workers)  # fmt: skip

    else:
        buffer = x.copy()

        def pair() -> None:  # in place, as the stepper transforms its stages
            y = fft.fftn(buffer, axes=axes, workers=workers, overwrite_x=True)
            fft.ifftn(y, axes=axes, workers=workers, overwrite_x=True)

    return pair


def _fftw(x: np.ndarray, real: bool, workers: int, effort: str) -> Pair | None:
    try:
        import pyfftw
    except ImportError:
        return None
    axes = tuple(range(x.ndim))
    a = pyfftw.empty_aligned(x.shape, dtype=x.dtype)
    a[...] = x
    if real:
        spectral = (*x.shape[:-1], x.shape[-1] // 2 + 1)
        b = pyfftw.empty_aligned(spectral, dtype=complex)
    else:
        b = pyfftw.empty_aligned(x.shape, dtype=complex)
    c = pyfftw.empty_aligned(x.shape, dtype=x.dtype)
    flags = (effort, "FFTW_DESTROY_INPUT")
    forward = pyfftw.FFTW(a, b, axes=axes, flags=flags, threads=workers)
    backward = pyfftw.FFTW(b, c, axes=axes, direction="FFTW_BACKWARD", flags=flags,
                           threads=workers)  # fmt: skip

    def pair() -> None:
        forward()
        backward()

    return pair


def _ducc(x: np.ndarray, real: bool, workers: int) -> Pair | None:
    try:
        import ducc0
    except ImportError:
        return None
    axes = tuple(range(x.ndim))
    f = ducc0.fft
    if real:
        spectral = np.empty((*x.shape[:-1], x.shape[-1] // 2 + 1), dtype=complex)
        out = np.empty_like(x)

        def pair() -> None:
            f.r2c(x, axes=axes, out=spectral, nthreads=workers)
            f.c2r(spectral, axes=axes, lastsize=x.shape[-1], forward=False, inorm=2, out=out,
                  nthreads=workers)  # fmt: skip

    else:
        spectral = np.empty_like(x)
        out = np.empty_like(x)

        def pair() -> None:
            f.c2c(x, axes=axes, out=spectral, nthreads=workers)
            f.c2c(spectral, axes=axes, forward=False, inorm=2, out=out, nthreads=workers)

    return pair


def _best(pair: Pair, repeats: int, inner: int) -> float:
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(inner):
            pair()
        best = min(best, (time.perf_counter() - t0) / inner)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    rounds = 3 if args.quick else 9
    rng = np.random.default_rng(1)
    cases = {
        "2048 complex": rng.normal(size=2048) + 1j * rng.normal(size=2048),
        "256² complex": rng.normal(size=(256, 256)) + 1j * rng.normal(size=(256, 256)),
        "256² real": rng.normal(size=(256, 256)),
    }
    print(machine())
    print("| shape | threads | backend | ms per transform | vs scipy |")
    print("|---|---|---|---|---|")
    for label, x in cases.items():
        real = not np.iscomplexobj(x)
        inner = 200 if x.ndim == 1 else 20
        for workers in (1, 2):
            t0 = time.perf_counter()
            pairs = {
                "scipy.fft": _scipy(x, real, workers),
                "pyFFTW (MEASURE)": _fftw(x, real, workers, "FFTW_MEASURE"),
                "pyFFTW (PATIENT)": _fftw(x, real, workers, "FFTW_PATIENT")
                if workers == 1
                else None,
                "ducc0": _ducc(x, real, workers),
            }
            plan_s = time.perf_counter() - t0
            times: dict[str, list[float]] = {k: [] for k, v in pairs.items() if v is not None}
            for _ in range(rounds):
                for name in times:
                    times[name].append(_best(pairs[name], 3, inner))  # type: ignore[arg-type]
            base = np.median(times["scipy.fft"])
            for name, values in times.items():
                ms = 0.5e3 * float(np.median(values))  # a pair is two transforms
                print(
                    f"| {label} | {workers} | {name} | {ms:.4f} | {base / np.median(values):.2f} |"
                )
            print(f"<!-- planning {plan_s:.1f} s -->")


if __name__ == "__main__":
    main()
