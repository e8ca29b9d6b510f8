"""The fault-injection suite (tests/faults/): each bad input or fault, through the real
command line where it is the entry point, ends in a clear error or a correct result, and no run
is lost or damaged. Also: random scenes, valid or not, never end in a traceback."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from granular_tdgl import problem, resources
from granular_tdgl.scene import SceneError, scene_from_dict
from tests import faults


@pytest.mark.parametrize(
    "case",
    [pytest.param(c, id=c.name, marks=[pytest.mark.slow] if c.slow else []) for c in faults.CASES],
)
def test_fault_case(case: faults.Case, tmp_path: Path) -> None:
    outcome = faults.run_case(case, tmp_path)
    assert outcome.passed, outcome.detail


numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**6), 10**6),
    st.sampled_from([0, -1, 1e308, -1e308, 1e-300]),
)
values = st.one_of(
    numbers,
    st.booleans(),
    st.text(max_size=5),
    st.lists(numbers, max_size=3),
    st.sampled_from(["granular", "coefficients", "hybrid", "layering", "noise", "file"]),
    st.sampled_from(["torquato", "luding", "garzo-dufty"]),
)
keys = {
    "model": [
        "kind",
        "e",
        "nu0",
        "eps",
        "q",
        "sigma",
        "d",
        "beta",
        "gamma",
        "q_c",
        "nu_q",
        "d1",
        "g",
        "transport",
    ],
    "equation": ["kind", "order", "illposed"],
    "domain": ["unit", "length", "points"],
    "initial": ["kind", "amplitude", "seed", "mode", "width", "correlation"],
    "time": ["start", "end", "interval", "dt"],
    "solver": ["tolerance", "amplitude_bound"],
    "output": ["points_per_wavelength", "plots"],
    "bogus": ["x"],
}
scenes = st.dictionaries(
    st.sampled_from(sorted(keys)),
    st.sampled_from(sorted(keys)).flatmap(
        lambda section: st.dictionaries(st.sampled_from(keys[section]), values, max_size=3)
    ),
    max_size=4,
)


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes)
def test_random_scenes_never_end_in_a_traceback(data: dict) -> None:
    """Validation and the problem build (with a memory guard of 50 MB) raise SceneError or
    ValueError with a message, or succeed with finite numbers."""
    try:
        scene = scene_from_dict(data)
        built = problem.build(
            scene, guard=lambda need: resources.check(need, Path("."), max_memory=5e7)
        )
    except (SceneError, ValueError) as err:
        assert str(err), "an error without a message"
        return
    assert math.isfinite(built.t_start) and built.t_end > built.t_start
