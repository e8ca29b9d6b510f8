"""The FFTs of the spectral stepper: one backend chosen by measurement, scipy.fft as the fallback.

Backends (``benchmarks/fft_backends.py`` and docs/benchmarks.md, "FFT backends", measured side
by side in one process, one thread, in place as the stepper calls them):

- ``"ducc0"`` (the default where the package is installed): ducc0's FFTs, the 1/M of the
  inverse folded into the transform (``inorm=2``), in place where allowed; at 2048 points
  0.009 ms against scipy's 0.024 ms per transform (scipy's per-call overhead), at 256² complex
  0.38 against 0.48 ms.
- ``"fftw"``: pyFFTW's planned FFTW objects (``FFTW_MEASURE``, wisdom kept on disk in
  :data:`WISDOM`), one per shape, direction and in-place or not, executed on the caller's
  arrays when they have FFTW's SIMD alignment (else through the plan's own arrays); the 1/M of
  the inverse is one more pass.
- ``"scipy"``: scipy.fft (pocketfft), ``overwrite_x`` where the input is a temporary.

The transforms are unnormalised forward and 1/M-normalised inverse (numpy's convention) in
every backend; their results agree to round-off (≈ 1e-16 relative), not bitwise.
:func:`use_backend` switches (the benchmarks); :data:`BACKENDS` lists what is installed.
"""

from __future__ import annotations

import importlib.util
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
from scipy import fft as _scipy_fft

WISDOM = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "granular-tdgl"
"""Where FFTW's wisdom is kept between processes (``fftw-wisdom``)."""
PREFERENCE = ("ducc0", "scipy")
"""The automatic choice, in order: the first installed (fftw only when asked for)."""
_MODULES = {"ducc0": "ducc0", "fftw": "pyfftw", "scipy": "scipy"}
BACKENDS = tuple(n for n, m in _MODULES.items() if importlib.util.find_spec(m) is not None)
"""The backends installed here."""

_backend = next(n for n in PREFERENCE if n in BACKENDS)


def backend_name() -> str:
    """The backend in use."""
    return _backend


def use_backend(name: str) -> str:
    """Use the backend ``name`` (one of :data:`BACKENDS`, or "auto"); returns the previous."""
    global _backend
    if name == "auto":
        name = next(n for n in PREFERENCE if n in BACKENDS)
    if name not in BACKENDS:
        msg = f"FFT backend must be one of {('auto', *BACKENDS)} (installed), got {name!r}"
        raise ValueError(msg)
    previous, _backend = _backend, name
    return previous


def check_workers(workers: Any) -> int:
    """A thread count of the FFTs: an integer ≥ 1."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        msg = f"fft_workers = {workers!r} must be an integer ≥ 1"
        raise ValueError(msg)
    return workers


class Transforms:
    """Forward and inverse FFTs over all axes of fields of one shape.

    Args:
        shape: the physical shape.
        real: real fields and the half spectrum (real-to-complex transforms).
        workers: threads per transform.
    """

    def __init__(self, shape: tuple[int, ...], real: bool, workers: int = 1):
        self.shape = shape
        self.real = real
        self.workers = workers
        self.axes = tuple(range(len(shape)))
        self.count = 0
        """transforms done (forward and inverse)"""
        self._plans: dict[tuple[Any, ...], Any] = {}

    def forward(self, u: np.ndarray, overwrite: bool = False) -> np.ndarray:
        """Â of the physical field u (``overwrite``: u may be destroyed)."""
        self.count += 1
        backend = _backend
        if backend == "ducc0":
            return _ducc_forward(u, self.axes, self.real, overwrite, self.workers)
        if backend == "fftw":
            return self._fftw(u, True, overwrite)
        if self.real:
            return _scipy_fft.rfftn(u, axes=self.axes, workers=self.workers, overwrite_x=overwrite)
        return _scipy_fft.fftn(u, axes=self.axes, workers=self.workers, overwrite_x=overwrite)

    def backward(self, uh: np.ndarray, overwrite: bool = False) -> np.ndarray:
        """The physical field of Â (real in real mode; ``overwrite``: Â may be destroyed)."""
        self.count += 1
        backend = _backend
        if backend == "ducc0":
            return _ducc_backward(uh, self.axes, self.shape, self.real, overwrite, self.workers)
        if backend == "fftw":
            return self._fftw(uh, False, overwrite)
        if self.real:
            return _scipy_fft.irfftn(
                uh, s=self.shape, axes=self.axes, workers=self.workers, overwrite_x=overwrite
            )
        return _scipy_fft.ifftn(uh, axes=self.axes, workers=self.workers, overwrite_x=overwrite)

    def _fftw(self, x: np.ndarray, forward: bool, overwrite: bool) -> np.ndarray:
        import pyfftw

        in_place = overwrite and not self.real
        key = (forward, in_place, x.dtype)
        plan = self._plans.get(key)
        if plan is None:
            plan = self._plans[key] = _fftw_plan(self.shape, self.real, forward, in_place,
                                                  self.workers)  # fmt: skip
        x = np.ascontiguousarray(x)
        out = x if in_place else pyfftw.empty_aligned(plan.output_shape, plan.output_dtype)
        try:
            plan.update_arrays(x, out)
        except ValueError:  # not aligned as the plan needs: through the plan's own arrays
            plan.input_array[...] = x
            plan.execute()
            result = plan.output_array.copy()
        else:
            plan.execute()
            result = out
        if not forward:
            result *= 1.0 / math.prod(self.shape)
        return result


def _ducc_forward(u: np.ndarray, axes: tuple[int, ...], real: bool, overwrite: bool,
                  workers: int) -> np.ndarray:  # fmt: skip
    import ducc0

    if real:
        return ducc0.fft.r2c(u, axes=axes, nthreads=workers)
    out = u if overwrite and u.flags.c_contiguous and u.dtype == complex else None
    return ducc0.fft.c2c(u, axes=axes, out=out, nthreads=workers)


def _ducc_backward(uh: np.ndarray, axes: tuple[int, ...], shape: tuple[int, ...], real: bool,
                   overwrite: bool, workers: int) -> np.ndarray:  # fmt: skip
    import ducc0

    if real:
        return ducc0.fft.c2r(uh, axes=axes, lastsize=shape[-1], forward=False, inorm=2,
                             nthreads=workers, allow_overwriting_input=overwrite)  # fmt: skip
    out = uh if overwrite and uh.flags.c_contiguous and uh.dtype == complex else None
    return ducc0.fft.c2c(uh, axes=axes, forward=False, inorm=2, out=out, nthreads=workers)


def _fftw_plan(shape: tuple[int, ...], real: bool, forward: bool, in_place: bool,
               workers: int) -> Any:  # fmt: skip
    """A planned FFTW object (wisdom read from and written to :data:`WISDOM`)."""
    import pyfftw

    path = WISDOM / "fftw-wisdom"
    if path.exists():
        try:
            pyfftw.import_wisdom(tuple(path.read_bytes().split(b"\0\0")))
        except (ValueError, OSError):
            pass
    half = (*shape[:-1], shape[-1] // 2 + 1)
    physical = pyfftw.empty_aligned(shape, dtype=float if real else complex)
    spectral = pyfftw.empty_aligned(half if real else shape, dtype=complex)
    a, b = (physical, spectral) if forward else (spectral, physical)
    if in_place:
        b = a
    flags = ("FFTW_MEASURE", "FFTW_DESTROY_INPUT")
    plan = pyfftw.FFTW(a, b, axes=tuple(range(len(shape))), flags=flags, threads=workers,
                       direction="FFTW_FORWARD" if forward else "FFTW_BACKWARD")  # fmt: skip
    try:
        WISDOM.mkdir(parents=True, exist_ok=True)
        path.write_bytes(b"\0\0".join(pyfftw.export_wisdom()))
    except OSError:
        pass  # a read-only cache costs the planning time, nothing else
    return plan
