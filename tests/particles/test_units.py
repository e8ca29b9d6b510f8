"""Grains and the paper in one set of units, both ways."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coefficients.closure import Closure
from coefficients.radial import RADIAL_DISTRIBUTIONS
from particles import units
from particles.units import predict


@pytest.mark.parametrize("eps", [1e-3, 0.01, 0.3])
def test_temperature_and_theta_round_trip(eps: float) -> None:
    for t in (1e-3, 2.5, 4e3):
        assert units.temperature_from_theta(units.theta_from_temperature(t, eps), eps) == (
            pytest.approx(t, rel=1e-14)
        )
        p = 7.0 * t
        assert units.pressure_from_paper(units.pressure_to_paper(p, eps), eps) == pytest.approx(
            p, rel=1e-14
        )


@pytest.mark.parametrize("transport", ["paper", "garzo-dufty"])
@pytest.mark.parametrize(("e", "nu0"), [(0.9, 0.4), (0.7, 0.1), (0.99, 0.6)])
def test_prediction_is_the_enskog_pressure_of_disks(transport: str, e: float, nu0: float) -> None:
    """Independently of the paper's scaling: p = nT(1 + (1 + e)νg) with n = 4ν/(πd²)."""
    closure = Closure(transport=transport)
    s = predict(closure, e, nu0)
    g = RADIAL_DISTRIBUTIONS["henderson"](nu0)
    n = 4.0 * nu0 / math.pi
    assert s.pressure == pytest.approx(n * s.temperature * (1.0 + (1.0 + e) * nu0 * g), rel=1e-12)
    assert s.g_contact == pytest.approx(g, rel=1e-14)


@pytest.mark.parametrize(("e", "nu0"), [(0.9, 0.4), (0.7, 0.1), (0.99, 0.6)])
def test_prediction_balances_viscous_heating_and_cooling(e: float, nu0: float) -> None:
    """The other way round, in DEM units: −P_xy γ̇ = the cooling rate per area of the closure.

    Heating −P_xy γ̇ in m γ̇³ per area; cooling of the paper's eq:chi at ∇·v = 0 is
    D_χ ν²g θ^{3/2}/√(2π) in ρ_p (U/2)³/d; with T* = θ/(2ε²), ρ_p = 4m/π, U/2 = γ̇d/ε it is
    (4/π)(1 − e²) ν²g (2T*)^{3/2}/√(2π) m γ̇³.
    """
    s = predict(Closure(), e, nu0)
    g = RADIAL_DISTRIBUTIONS["henderson"](nu0)
    cooling = 4.0 / math.pi * (1.0 - e * e) * nu0**2 * g * (2.0 * s.temperature) ** 1.5
    assert s.shear_stress == pytest.approx(cooling / math.sqrt(2.0 * math.pi), rel=1e-12)


def test_paper_temperature_is_independent_of_eps() -> None:
    """θ0 with D_χ = 1 − e² is ∝ ε², so T* = θ0/(2ε²) is a function of e and ν0 alone."""
    c = Closure()
    t = [c.theta0_literal(0.4, 0.9, eps) / (2 * eps**2) for eps in (1e-3, 1e-2, 0.1)]
    np.testing.assert_allclose(t, t[0], rtol=1e-12)
    assert predict(c, 0.9, 0.4).temperature == pytest.approx(t[0], rel=1e-12)
