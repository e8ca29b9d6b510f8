"""Grains in uniform shear: the hard-disk limit, the box size and the equation of state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from particles import UniformShear
from particles.base_state import Measurement, measure
from particles.shear import ShearBlock, Uniformity

pytestmark = pytest.mark.slow


def run(e: float, nu0: float, strain: float = 24.0, **options: float) -> Measurement:
    shear = UniformShear(e, nu0, seed=int(options.pop("seed", 1)), **options)
    try:
        blocks = shear.run(strain)
    finally:
        shear.close()
    return measure(blocks, e=e, nu0=nu0, particles=shear.particles, seed=shear.seed)


def agree(a: Measurement, b: Measurement, name: str, sigmas: float = 3.0) -> bool:
    x, y = getattr(a, name), getattr(b, name)
    return abs(x.mean - y.mean) <= sigmas * math.hypot(x.error, y.error)


@pytest.fixture(scope="module")
def reference() -> Measurement:
    return run(0.9, 0.3, particles=256)


def test_the_reference_state_is_uniform_shear(reference: Measurement) -> None:
    assert reference.uniform, reference.verdict
    assert reference.temperature.error < 0.05 * reference.temperature.mean


def test_stiffer_contacts_change_nothing(reference: Measurement) -> None:
    """The hard-disk limit: ten times the spring constant, the same T, p and −P_xy."""
    stiff = run(0.9, 0.3, particles=256, stiffness=1e6, seed=2)
    for name in ("temperature", "pressure", "shear_stress", "g_contact"):
        assert agree(reference, stiff, name), name


def test_a_larger_box_changes_nothing(reference: Measurement) -> None:
    larger = run(0.9, 0.3, particles=576, seed=3)
    for name in ("temperature", "pressure", "shear_stress"):
        assert agree(reference, larger, name), name


def test_equation_of_state_holds_where_collisions_are_nearly_elastic() -> None:
    """p = nT(1 + (1 + e)νg(d⁺)), n = 4ν/π, from the measured T and g (e = 0.99)."""
    s = run(0.99, 0.3, particles=256)
    n = 4.0 * s.nu0 / math.pi
    enskog = n * s.temperature.mean * (1.0 + (1.0 + s.e) * s.nu0 * s.g_contact.mean)
    error = enskog * math.hypot(
        s.temperature.error / s.temperature.mean,
        (1.0 + s.e) * s.nu0 * s.g_contact.error / (1.0 + (1.0 + s.e) * s.nu0 * s.g_contact.mean),
    )
    assert abs(s.pressure.mean - enskog) <= 3.0 * math.hypot(error, s.pressure.error)


def synthetic(modes: np.ndarray, profile: np.ndarray, count: int = 40) -> list[ShearBlock]:
    rng = np.random.default_rng(0)
    return [
        ShearBlock(0.5 * (i + 1), 3.0 + 0.01 * rng.normal(), 4.0, 4.0, -1.0, 2.0,
                   Uniformity(modes, profile))
        for i in range(count)
    ]  # fmt: skip


def test_a_band_and_an_uneven_flow_are_flagged_not_averaged() -> None:
    quiet = np.ones((2, 4))
    uniform = measure(synthetic(quiet, np.zeros(16)), e=0.9, nu0=0.3, particles=256, seed=0)
    assert uniform.uniform and uniform.verdict == "uniform"
    band = quiet.copy()
    band[1, 0] = 200.0
    banded = measure(synthetic(band, np.zeros(16)), e=0.9, nu0=0.3, particles=256, seed=0)
    assert not banded.uniform and "mode 1 along y" in banded.verdict
    flow = measure(synthetic(quiet, np.full(16, 1.0)), e=0.9, nu0=0.3, particles=256, seed=0)
    assert not flow.uniform and "unevenly" in flow.verdict
