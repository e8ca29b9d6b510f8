"""Input checks that name the parameter, its value and the valid range — the project's one home.

Every public entry point (``coefficients``, the TDGL equations, the analysis functions, scenes
and the command line) validates its numbers here, so that one rule has one wording:

* :class:`Interval` and :data:`GRANULAR_DOMAIN`, the domain of the granular parameters
  (e, ν0, ε) used by :class:`coefficients.GranularShear`, scenes and the CLI, and
  :func:`check_wavenumber`, the domain of the scaled layering wave number q (every ``q=`` of
  :class:`~coefficients.GranularShear`, :class:`hydro.LayeringDNS` and the CLI);
* :func:`check_range` (arrays within an interval), :func:`check_parameter` (a granular
  parameter), :func:`real_array`, :func:`positive_array`, :func:`complex_array` (arrays of any
  sign), :func:`real_scalar`, :func:`complex_scalar` (one number);
* :func:`memory_limit` and :func:`check_memory`: the memory guard of every solver (a size
  whose memory need exceeds the limit is refused before anything is allocated).

Strings, booleans and ``None`` are not numbers (:class:`NotANumberError`, both a TypeError
and a ValueError); non-finite values and values out of range are :class:`ValueError`.
"""

from __future__ import annotations

import numbers
import os
from dataclasses import dataclass
from typing import Any

import numpy as np

ArrayLike = float | complex | np.ndarray


@dataclass(frozen=True)
class Interval:
    """A real interval, open or closed at each end.

    Args:
        low: the lower bound.
        high: the upper bound.
        closed_low: whether ``low`` itself is valid.
        closed_high: whether ``high`` itself is valid.
    """

    low: float = -np.inf
    high: float = np.inf
    closed_low: bool = False
    closed_high: bool = False

    def __str__(self) -> str:
        left = "[" if self.closed_low else "("
        right = "]" if self.closed_high else ")"
        return f"{left}{self.low:g}, {self.high:g}{right}"

    def contains(self, value: Any) -> np.ndarray:
        """Elementwise: finite and within the interval."""
        x = np.asarray(value, dtype=float)
        above = x >= self.low if self.closed_low else x > self.low
        below = x <= self.high if self.closed_high else x < self.high
        return np.isfinite(x) & above & below


NU_MAX = 0.7
"""Top of the validity of Henderson's g(ν) (eq:radial): the granular ν0 of the default closure
lies below it (another g has its own top, :attr:`coefficients.closure.Closure.nu_max`)."""

NU_MIN = 1e-12
"""Smallest ν0 (docs/errata.md, "Lower ends of ν0, ε and q"). The dilute base state is hot,
θ0 ≈ 0.4/ν0², and the closed forms carry powers of it (γ̄ ∝ θ0⁻⁵): every number of the
coefficient table is finite, without a floating-point warning, down to ν0 = 1e-16 at every
corner of the domain (e → 0 or 1, ε = 1e-6 … 1, q = 1e-6 … π/ε); the first failures are the
LAPACK q_c at ν0 = 1.1e-16 (e = 0.99, ε = 1) and overflows below 3e-20. The bound keeps four
decades from them."""

EPS_MAX = 1.0
"""Largest ε the theory is used at: an expansion in small ε (docs/errata.md, "Valid range of
ε"). Up to ε = 1 the closed forms and the LAPACK route agree in d̄, β̄, γ̄ within 0.7 %
(e = 0.99, ν0 = 0.35 … 0.6); at ε = 3 they differ by up to 5 %, at ε = 10 by up to 55 %, and
at ε = 10³ by orders of magnitude."""

EPS_MIN = 1e-6
"""Smallest ε: the LAPACK route, the independent check of every closed form, resolves the
growth rate ε²σ of entries of order one only down to here (docs/errata.md, "Lower ends of ν0,
ε and q"). At e = 0.99, ν0 = 0.4 its q_c is 0.05957 at ε = 1e-3 … 1e-6, 0.0604 at 1e-7, 0.0666
at 1e-8 and NaN at 1e-13."""

Q_MIN = 1e-6
"""Smallest scaled wave number q: below it the LAPACK route loses its digits (relative
difference to the closed forms in d̄, β̄, γ̄: ~1e-5 at q = 1e-6, 1e-3 at 1e-7, 1e-2 to 1 at
1e-8, for ε = 1e-3 … 1 and ν0 = 0.1 … 0.6), and the closed forms fail at q ≈ 1e-20."""

GRANULAR_DOMAIN: dict[str, Interval] = {
    "e": Interval(0.0, 1.0, closed_high=True),
    "nu0": Interval(NU_MIN, NU_MAX, closed_low=True),
    "eps": Interval(EPS_MIN, EPS_MAX, closed_low=True, closed_high=True),
}
"""The domain of the granular parameters: restitution e, area fraction ν0, shear rate ε."""


class NotANumberError(TypeError, ValueError):
    """A string, boolean, None or other non-number where a number is needed."""


def _refuse_non_numbers(name: str, value: Any) -> None:
    """TypeError for strings, booleans, None and other non-numbers (also inside lists)."""
    items = value if isinstance(value, list | tuple) else [value]
    for item in items:
        if isinstance(item, np.ndarray):
            if item.dtype.kind not in "iufc":
                msg = f"{name} is not a real number (an array of dtype {item.dtype})"
                raise NotANumberError(msg)
            continue
        if isinstance(item, bool | np.bool_) or not isinstance(item, numbers.Number):
            msg = f"{name} = {item!r} is not a real number (got {type(item).__name__})"
            raise NotANumberError(msg)


def check_range(
    name: str,
    value: object,
    low: float = -np.inf,
    high: float = np.inf,
    *,
    closed_low: bool = False,
    closed_high: bool = False,
) -> np.ndarray:
    """Return ``value`` as a float array after checking low < value < high elementwise.

    Args:
        name: the parameter's name, used in the error message.
        value: a number or array-like.
        low, high: the bounds of the valid range.
        closed_low, closed_high: whether the bounds themselves are valid.

    Returns:
        The value as a float ndarray (0-d for a scalar).

    Raises:
        TypeError: for a string, boolean, None or other non-number.
        ValueError: naming the parameter, the offending value and the valid range.
    """
    return check_interval(name, value, Interval(low, high, closed_low, closed_high))


def check_interval(name: str, value: object, interval: Interval) -> np.ndarray:
    """Like :func:`check_range`, with the interval given as an :class:`Interval`."""
    _refuse_non_numbers(name, value)
    if np.iscomplexobj(value):
        msg = f"{name} = {value!r} must be real; valid range {interval}"
        raise ValueError(msg)
    array = np.asarray(value, dtype=float)
    bad = ~interval.contains(array)
    if np.any(bad):
        offending = float(array[bad].flat[0]) if array.ndim else float(array)
        where = "" if array.ndim == 0 else f" (first bad element of {array.size})"
        msg = f"{name} = {offending!r}{where} is outside the valid range {interval}"
        raise ValueError(msg)
    return array


def check_parameter(name: str, value: object) -> np.ndarray:
    """A granular parameter (``"e"``, ``"nu0"``, ``"eps"``) checked against its domain."""
    return check_interval(name, value, GRANULAR_DOMAIN[name])


def check_wavenumber(name: str, q: object, eps: object) -> np.ndarray:
    """The scaled layering wave number, Q_MIN ≤ q and εq < π, as a float array.

    k = εq is the wave number in inverse particle diameters (eq:long_scales_d): εq < π is a
    wavelength 2π/(εq) longer than two particle diameters, below which a continuum field has
    no meaning (and the pseudo-spectral grid of :mod:`hydro` none either). :data:`Q_MIN` is
    where the LAPACK route stops resolving the closed forms.

    Args:
        name: the argument's name, for the message.
        q: the wave number (number or array; broadcasts with ``eps``).
        eps: the shear rate ε (checked elsewhere).

    Raises:
        TypeError, ValueError: naming ``name``, the offending value and the valid range.
    """
    _refuse_non_numbers(name, q)
    if np.iscomplexobj(q):
        msg = f"{name} = {q!r} must be real"
        raise ValueError(msg)
    q = np.asarray(q, dtype=float)
    q_b, top = np.broadcast_arrays(q, np.pi / np.asarray(eps, dtype=float))
    bad = ~((q_b >= Q_MIN) & (q_b < top))  # NaN too
    if np.any(bad):
        value, high = float(q_b[bad].flat[0]), float(top[bad].flat[0])
        where = "" if q_b.ndim == 0 else f" (first bad element of {q_b.size})"
        msg = (
            f"{name} = {value!r}{where} is outside the valid range [{Q_MIN:g}, π/ε = {high:.6g}) "
            "(εq < π: a layering wavelength longer than 2 particle diameters)"
        )
        raise ValueError(msg)
    return q


def real_array(name: str, value: ArrayLike) -> np.ndarray:
    """Return ``value`` as a finite real float array, or raise naming ``name``.

    Complex input is accepted when every imaginary part is zero.

    Args:
        name: the argument's name, for the message.
        value: a number or array.

    Returns:
        The values as a float array.
    """
    _refuse_non_numbers(name, value)
    arr = np.asarray(value)
    if np.iscomplexobj(arr):
        if np.any(arr.imag != 0):
            msg = f"{name} = {value!r} must be real here"
            raise ValueError(msg)
        arr = arr.real
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        msg = f"{name} = {value!r} must be finite"
        raise ValueError(msg)
    return arr


def positive_array(name: str, value: ArrayLike) -> np.ndarray:
    """Like :func:`real_array`, and every value must be > 0 (e.g. ε).

    Args:
        name: the argument's name, for the message.
        value: a number or array.

    Returns:
        The values as a float array.
    """
    arr = real_array(name, value)
    if np.any(arr <= 0):
        msg = f"{name} = {value!r} must be > 0"
        raise ValueError(msg)
    return arr


def complex_array(name: str, value: ArrayLike) -> np.ndarray:
    """Return ``value`` as a finite complex array, or raise naming ``name``."""
    _refuse_non_numbers(name, value)
    arr = np.asarray(value).astype(complex)
    if not np.all(np.isfinite(arr)):
        msg = f"{name} = {value!r} must be finite"
        raise ValueError(msg)
    return arr


def real_scalar(name: str, value: float, *, positive: bool = False) -> float:
    """One finite real number (> 0 with ``positive``), or raise naming ``name``."""
    if np.ndim(value) != 0:
        msg = f"{name} = {value!r} must be a single number"
        raise ValueError(msg)
    check = positive_array if positive else real_array
    return float(check(name, value))


def complex_scalar(name: str, value: Any) -> complex:
    """One finite (real or complex) number, or raise naming ``name``."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Number | np.number):
        msg = f"{name} must be a finite (real or complex) number, got {value!r}"
        raise NotANumberError(msg)
    if not np.isfinite(value):
        msg = f"{name} must be finite, got {value!r}"
        raise ValueError(msg)
    return complex(value)


def integer_at_least(name: str, value: object, minimum: int) -> int:
    """An integer ≥ ``minimum`` (booleans and floats are not integers), or raise naming it."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        msg = f"{name} = {value!r} must be an integer ≥ {minimum}"
        raise NotANumberError(msg)
    if value < minimum:
        msg = f"{name} = {value!r} must be an integer ≥ {minimum}"
        raise ValueError(msg)
    return int(value)


MEMORY_FRACTION = 0.5
"""The default memory limit of every size check: this fraction of the memory available now."""


def available_memory() -> int:
    """Bytes of memory free now (``SC_AVPHYS_PAGES × SC_PAGE_SIZE``): the base of every
    memory limit (scenes, bifurcation sweeps, run sweeps, the hydrodynamic solvers)."""
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def memory_limit(max_memory: float | None = None) -> float:
    """The bytes a computation may hold: ``max_memory`` if given (> 0), else
    :data:`MEMORY_FRACTION` of :func:`available_memory`."""
    if max_memory is None:
        return MEMORY_FRACTION * available_memory()
    return real_scalar("max_memory", max_memory, positive=True)


def check_memory(
    name: str,
    count: int,
    needed: float,
    limit: float | None = None,
    advice: str = "ask for fewer points",
) -> None:
    """Refuse a size whose memory need exceeds a limit, before any of it is allocated.

    Every solver estimates what a size costs it (e.g. :func:`hydro.dns.dense_memory`) and calls
    this with the argument that sets the size, so that the refusal names it.

    Args:
        name: what sets the size (an option or argument), for the message.
        count: the size asked for.
        needed: the estimated bytes that size needs.
        limit: the bytes allowed (default :func:`memory_limit`).
        advice: what to do instead, the end of the message.

    Raises:
        ValueError: naming ``name``, ``count``, the estimate and the limit (in MiB).
    """
    limit = memory_limit() if limit is None else limit
    if needed > limit:
        msg = (
            f"{name} = {count}: needs about {_mib(needed)}, more than the limit of "
            f"{_mib(limit)}; {advice}"
        )
        raise ValueError(msg)


def _mib(value: float) -> str:
    """Bytes as MiB, with thousands separators (in powers of ten beyond 10⁹ MiB)."""
    mib = value / 2**20
    return f"{mib:,.0f} MiB" if mib < 1e9 else f"{mib:.3g} MiB"
