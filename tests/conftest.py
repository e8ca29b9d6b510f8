"""Shared fixtures: the paper's parameter point and the hydrodynamic-limit family."""

import os

import numpy as np
import pytest
from hypothesis import settings

from coefficients import GranularShear

# CI draws the same examples every run (a failure there is reproducible); locally hypothesis
# explores new ones.
settings.register_profile("ci", derandomize=True, deadline=None)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture(scope="session")
def paper_flow() -> GranularShear:
    """ε = 0.01, e = 0.99, ν0 = 0.4 (Figs. fig:dispersion, fig:diffusion)."""
    return GranularShear(e=0.99, nu0=0.4, eps=0.01)


def hydrodynamic_limit(eps: float, nu0: float = 0.4) -> GranularShear:
    """A point on the hydrodynamic-limit line 1 − e² = ε²."""
    return GranularShear(e=np.sqrt(1.0 - eps**2), nu0=nu0, eps=eps)


def measured_order(h: np.ndarray, err: np.ndarray) -> float:
    """Slope of log(err) against log(h)."""
    return float(np.polyfit(np.log(h), np.log(err), 1)[0])
