"""Means with honest error bars from a correlated time series, and where it became stationary.

* :func:`equilibrated` — the start of the stationary part: the MSER rule (White 1997), the
  truncation that minimises the standard error of the mean of what remains, over batches of
  :data:`MSER_BATCH` samples and never more than half the series.
* :func:`block_mean` — the mean and its standard error by blocking (Flyvbjerg & Petersen,
  J. Chem. Phys. 91, 461 (1989)): the samples are averaged in pairs again and again; once the
  blocks are longer than the correlation time the naive error of the block means stops
  growing, and that plateau is the error. The plateau is taken as the first level whose
  error agrees with the next one within that level's own uncertainty, err/√(2(n − 1)).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

MSER_BATCH = 5
"""Samples per batch of the MSER rule (MSER-5)."""
MIN_BLOCKS = 8
"""The fewest blocks a standard error is taken from."""


@dataclass(frozen=True)
class Estimate:
    """A mean and its standard error.

    Attributes:
        mean: the mean of the stationary samples.
        error: its standard error (blocks longer than the correlation time).
        blocks: how many blocks the error rests on.
        converged: whether the blocking error reached its plateau; if not, ``error`` is a
            lower bound (the series is too short for its correlation time).
    """

    mean: float
    error: float
    blocks: int
    converged: bool


def equilibrated(samples: np.ndarray) -> int:
    """The index from which ``samples`` are stationary (MSER-5; 0 if all of them are)."""
    x = np.asarray(samples, dtype=float)
    n = x.size // MSER_BATCH
    if n < 4:
        return 0
    batches = x[: n * MSER_BATCH].reshape(n, MSER_BATCH).mean(axis=1)
    best, cut = np.inf, 0
    for d in range(n // 2 + 1):
        rest = batches[d:]
        score = rest.var() / rest.size
        if score < best:
            best, cut = score, d
    return cut * MSER_BATCH


def block_mean(samples: np.ndarray) -> Estimate:
    """Mean and blocking standard error of stationary ``samples``."""
    x = np.asarray(samples, dtype=float)
    if x.size < MIN_BLOCKS:
        msg = f"samples: {x.size} are too few for an error bar (at least {MIN_BLOCKS})"
        raise ValueError(msg)
    levels = []
    blocks = x
    while blocks.size >= MIN_BLOCKS:
        n = blocks.size
        err = blocks.std(ddof=1) / np.sqrt(n)
        levels.append((err, err / np.sqrt(2.0 * (n - 1)), n))
        blocks = 0.5 * (blocks[: n // 2 * 2 : 2] + blocks[1 : n // 2 * 2 : 2])
    for (err, spread, n), (err_next, _, _) in itertools.pairwise(levels):
        if abs(err_next - err) <= spread:
            return Estimate(float(x.mean()), float(err), n, True)
    err, _, n = max(levels)
    return Estimate(float(x.mean()), float(err), n, False)
