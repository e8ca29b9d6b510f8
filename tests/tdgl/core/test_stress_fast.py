"""The fast cases of the stress suite (tests/stress): each ends in a correct result
or in the project's own clear error, never a NaN, a hang or a dependency's exception."""

from __future__ import annotations

import pytest

from tests import stress

FAST = [
    (case, solver, fn)
    for case, solver, fn, judged, fast in stress.cases(quick=True)
    if judged and fast
]


@pytest.mark.parametrize(("case", "solver", "fn"), FAST, ids=[c for c, _, _ in FAST])
def test_stress_case(case, solver, fn):
    result = stress.run_case(case, solver, fn, limit=30.0)
    assert result.passed, f"{result.outcome}: {result.detail}"
