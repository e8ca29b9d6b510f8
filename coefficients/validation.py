"""Input checks that name the parameter, its value and the valid range."""

from __future__ import annotations

import numpy as np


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
        ValueError: naming the parameter, the offending value and the valid range.
    """
    interval = f"{'[' if closed_low else '('}{low:g}, {high:g}{']' if closed_high else ')'}"
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        msg = f"{name} = {value!r} is not a real number; valid range {interval}"
        raise ValueError(msg) from err
    if np.iscomplexobj(value):
        msg = f"{name} = {value!r} must be real; valid range {interval}"
        raise ValueError(msg)
    finite = np.isfinite(array)
    above = array >= low if closed_low else array > low
    below = array <= high if closed_high else array < high
    bad = ~(finite & above & below)
    if np.any(bad):
        offending = float(array[bad].flat[0]) if array.ndim else float(array)
        where = "" if array.ndim == 0 else f" (first bad element of {array.size})"
        msg = f"{name} = {offending!r}{where} is outside the valid range {interval}"
        raise ValueError(msg)
    return array
