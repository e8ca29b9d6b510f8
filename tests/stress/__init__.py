"""The numerical stress suite of the TDGL solvers: its cases and their judge.

``tests/tdgl/core/test_stress_fast.py`` runs the fast judged cases as tests;
``python -m benchmarks.stress`` runs them all and writes their table
(docs/stress_generated.md).
"""

from __future__ import annotations

from .cases import cases
from .harness import Outcome, run_case

__all__ = ["Outcome", "cases", "run_case"]
