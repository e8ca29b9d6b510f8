"""Shared fixtures (the paper's parameter point) and the test tiers.

Tests marked ``slow`` (over about 5 s each; the marker is declared in pyproject.toml) run only
with ``--runslow``, which CI passes; the default ``pytest -q`` is the quick tier.
"""

import os

import pytest
from hypothesis import settings

from coefficients import GranularShear

# CI draws the same examples every run (a failure there is reproducible); locally hypothesis
# explores new ones.
settings.register_profile("ci", derandomize=True, deadline=None)
if os.environ.get("CI"):
    settings.load_profile("ci")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--runslow", action="store_true", default=False, help="run slow tests")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="slow: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def paper_flow() -> GranularShear:
    """ε = 0.01, e = 0.99, ν0 = 0.4 (Figs. fig:dispersion, fig:diffusion)."""
    return GranularShear(e=0.99, nu0=0.4, eps=0.01)
