"""Costs at equal error: each code's error–cost frontier, read at common error levels."""

from __future__ import annotations

import itertools
import math
from typing import Any


def frontier(rows: list[dict[str, Any]], key: str) -> list[tuple[float, float]]:
    """(error, cost) of the runs no other run beats in both, sorted by error."""
    points = sorted((r["error"], r[key]) for r in rows)
    best: list[tuple[float, float]] = []
    for error, cost in points:
        if not best or cost < best[-1][1]:
            best.append((error, cost))
    return best


def cost_at(rows: list[dict[str, Any]], key: str, error: float) -> tuple[float, bool] | None:
    """The least cost ``key`` at which a code reaches an error ≤ ``error``, and whether that
    is its floor.

    Log-log interpolation between neighbours on the frontier; above the frontier's largest
    error the cheapest run (the floor: looser tolerances measured gave no cheaper run, e.g.
    the old code's steps are set by its per-segment restart, not by the tolerance); below its
    smallest error None.
    """
    points = frontier(rows, key)
    if not points or error < points[0][0]:
        return None
    if error >= points[-1][0]:
        return points[-1][1], True
    for (e0, c0), (e1, c1) in itertools.pairwise(points):
        if e0 <= error <= e1:
            w = math.log(error / e0) / math.log(e1 / e0) if e1 > e0 else 0.0
            return math.exp((1 - w) * math.log(c0) + w * math.log(c1)), False
    return None


def error_levels(table: dict[str, list[dict[str, Any]]]) -> list[tuple[str, float]]:
    """The errors at which the two are compared: each code's at the default 1e-6, round ones."""
    levels = []
    for name, label in (("old", "old code at its default 1e-6"), ("new", "new code at 1e-6")):
        for r in table[name]:
            if r["tolerance"] == 1e-6:
                levels.append((label, r["error"]))
    for e in (1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        levels.append((f"{e:.0e}", e))
    return levels


def speedups(table: dict[str, list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """Old over new cost (time, trial steps) at each error level both codes reach."""
    out = []
    for label, error in error_levels(table):
        row: dict[str, Any] = {"level": label, "error": error}
        for key in (
            "seconds_to_tc",
            "seconds_total",
            "cpu_to_tc",
            "cpu_total",
            "trials_to_tc",
            "steps_to_tc",
        ):
            old, new = cost_at(table["old"], key, error), cost_at(table["new"], key, error)
            ratio = old[0] / new[0] if old and new else None
            row[key] = (old, new, ratio)
        out.append(row)
    return out
