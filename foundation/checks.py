"""Input checks that name the parameter, its value and the valid range.

The one wording of every refusal in the project: :class:`Interval` (a valid range),
:func:`check_range` and :func:`check_interval` (arrays within an interval), :func:`real_array`,
:func:`positive_array`, :func:`complex_array` (arrays of any sign), :func:`real_scalar`,
:func:`complex_scalar` (one number) and :func:`integer_at_least`.

Strings, booleans and ``None`` are not numbers (:class:`NotANumberError`, both a TypeError
and a ValueError); non-finite values and values out of range are :class:`ValueError`.
"""

from __future__ import annotations

import numbers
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


class NotANumberError(TypeError, ValueError):
    """A string, boolean, None or other non-number where a number is needed."""


def refuse_non_numbers(name: str, value: Any) -> None:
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
    refuse_non_numbers(name, value)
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


def real_array(name: str, value: ArrayLike) -> np.ndarray:
    """Return ``value`` as a finite real float array, or raise naming ``name``.

    Complex input is accepted when every imaginary part is zero.

    Args:
        name: the argument's name, for the message.
        value: a number or array.

    Returns:
        The values as a float array.
    """
    refuse_non_numbers(name, value)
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
    refuse_non_numbers(name, value)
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
