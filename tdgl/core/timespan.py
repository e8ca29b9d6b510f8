"""The time span and step of a run, checked (py-pde's ``t_range`` and ``dt``)."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np


def check_t_range(t_range: Any) -> tuple[float, float]:
    """(t_start, t_end) of a py-pde ``t_range`` (a number means (0, t_end)), checked.

    Raises:
        ValueError: unless both are finite numbers with t_end > t_start.
    """
    try:
        t_start, t_end = (0.0, t_range) if np.ndim(t_range) == 0 else tuple(t_range)
        t_start, t_end = float(t_start), float(t_end)
    except (TypeError, ValueError):
        msg = f"t_range = {t_range!r} must be t_end or (t_start, t_end), finite numbers"
        raise ValueError(msg) from None
    if not (np.isfinite(t_start) and np.isfinite(t_end) and t_end > t_start):
        msg = f"t_range = {t_range!r} must be finite with t_end > t_start"
        raise ValueError(msg)
    return t_start, t_end


def check_dt(dt: Any) -> float:
    """A time step: a finite number > 0."""
    if isinstance(dt, bool) or not isinstance(dt, numbers.Real) or not np.isfinite(dt) or dt <= 0:
        msg = f"dt = {dt!r} must be a finite number > 0"
        raise ValueError(msg)
    return float(dt)
