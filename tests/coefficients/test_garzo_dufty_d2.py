"""coefficients.garzo_dufty against GD99's integrals evaluated by quadrature (an independent
route: tests/coefficients/garzo_dufty_quadrature.py, derived in docs/garzo_dufty_d2.md).

Every piece of every coefficient (collision frequencies, sources, collisional transfer), in
its a2⁰ and a2¹ parts, against the d-general closed form at d = 3 (where it is GD99's, as
MFIX transcribes it) and d = 2; the assembled d = 3 coefficients against MFIX's; the elastic
d = 2 values against Gass's Enskog coefficients of disks and Table tab:subfunctions; and the
module's d = 2 η*, κ*, μ*, λ*, ζ0*, c* against the quadrature's.
"""

from __future__ import annotations

from math import gamma

import numpy as np
import pytest

from coefficients import garzo_dufty as gd
from coefficients import radial, transport
from foundation.jets import Jet
from tests.coefficients import garzo_dufty_quadrature as quad
from tests.coefficients.test_closures import _mfix_gd99

NAMES = [n for n in quad.Pieces.__dataclass_fields__ if n not in ("d", "alpha", "a2")]


def _closed_pieces(d: int, a: float) -> dict[str, tuple[float, float]]:
    """The pieces of the module docstring's d-general form, as (a2⁰, a2¹) pairs (c* = 2a2)."""
    k = 3 * 2 ** (d - 2) * (d - 1) / (d * (d + 2))
    zeta = (d + 2) / (4 * d) * (1 - a * a)
    nu_eta = 3 / (4 * d) * (1 - a + 2 * d / 3) * (1 + a)
    bulk = 2 ** (2 * d + 1) / (np.pi * (d + 2)) * (1 + a)
    gradient = 2 ** (2 * d + 1) * (d - 1) / ((d + 2) ** 2 * np.pi) * (1 + a)
    collisional = 3 * 2 ** (d - 3) / (d + 2) * (1 + a) ** 2
    return {
        "zeta": (zeta, zeta * 3 / 16),
        "nu_eta": (nu_eta, -nu_eta / 32),
        "nu_kappa": (
            (1 + a) / d * ((d - 1) / 2 + 3 * (d + 8) * (1 - a) / 16),
            (1 + a) / d * (4 + 5 * d - 3 * (4 - d) * a) / 512,
        ),
        "eta_source": (-(2 ** (d - 2)) / (d + 2) * (1 + a) * (1 - 3 * a), 0.0),
        "kappa_source": (
            (d - 1) / d * collisional * (2 * a - 1),
            2
            * (d - 1)
            / d
            * (2 ** (d - 3) * (1 + a) + collisional * ((1 + a) / 2 - (d + 2) / (3 * (1 + a)))),
        ),
        "kappa_source_kinetic": ((d - 1) / d, 2 * (d - 1) / d),
        "mu_source": (
            -k * (1 + a) * a * (1 - a),
            2
            * (
                (d - 1) / (2 * d) * 2 ** (d - 1) * (1 + a)
                - k * (1 + a) * (2 * (d - 1) / 3 + a * (1 - a)) / 4
            ),
        ),
        "mu_source_kinetic": (0.0, (d - 1) / d),
        "eta_transfer": (2 ** (d - 1) / (d + 2) * (1 + a), 0.0),
        "bulk": (bulk, -bulk / 16),
        "kappa_transfer": (3 * 2 ** (d - 2) / (d + 2) * (1 + a), 0.0),
        "kappa_gradient": (gradient, gradient * 7 / 16),
    }


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("alpha", [1.0, 0.9, 0.7, 0.3])
def test_every_piece_is_the_closed_form(d, alpha):
    """Each collision frequency, source and transfer integral, a2⁰ and a2¹ parts apart, and the
    HCS cumulant a2 = c*/2 (van Noije & Ernst's, linearised) equal the closed forms."""
    p = quad.pieces(d, alpha)
    closed = _closed_pieces(d, alpha)
    for name in NAMES:
        np.testing.assert_allclose(
            getattr(p, name), closed[name], rtol=1e-11, atol=1e-12, err_msg=name
        )
    c = (
        32
        * (1 - alpha)
        * (1 - 2 * alpha**2)
        / (9 + 24 * d + (8 * d - 41) * alpha + 30 * alpha**2 * (1 - alpha))
    )
    assert 2 * p.a2 == pytest.approx(c, rel=1e-11, abs=1e-14)


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("alpha", [0.9, 0.5])
def test_mu_source_is_its_gaussian_moments(d, alpha):
    """The a2⁰ part of μ_k's collisional source integral (I6), by hand: the G, |g| and σ̂
    moments of σ̂·ΔS give −(3/2)|S^{d−1}|β(1 − β)(1 − 2β), β = (1 + α)/2, in every d (so
    μ's factor is 3·2^{d−2}(d − 1)/(d(d + 2)), 3/8 at d = 2)."""
    beta = (1 + alpha) / 2
    area = 2 * np.pi ** (d / 2) / gamma(d / 2)
    value = quad._integrals(d, alpha, quad.ORDERS[d])["JB"][0]
    assert value == pytest.approx(-1.5 * area * beta * (1 - beta) * (1 - 2 * beta), rel=1e-12)


@pytest.mark.parametrize("d", [2, 3])
def test_kinetic_sources_drop_the_pressure_terms(d):
    """The −(p*T/m)∂_V f0 parts of the kinetic sources project to zero on S (both a2 parts)."""
    np.testing.assert_allclose(quad.one_body(d)["slope"], (0.0, 0.0), atol=1e-13)


def test_quadrature_is_converged():
    """Raising every order changes no piece beyond round-off (the rules are exact for the
    polynomial integrands)."""
    for d, higher in ((2, (7, 9, 20)), (3, (6, 8, 8))):
        base, more = quad.pieces(d, 0.7), quad.pieces(d, 0.7, higher)
        for name in NAMES:
            np.testing.assert_allclose(
                getattr(base, name), getattr(more, name), rtol=1e-11, atol=1e-12, err_msg=name
            )


@pytest.mark.parametrize("alpha", [1.0, 0.9, 0.7, 0.3])
@pytest.mark.parametrize("phi", [0.05, 0.3, 0.45])
def test_d3_is_gd99_as_mfix_transcribes_it(alpha, phi):
    """d = 3, Carnahan–Starling χ: η*, λ*, κ*, μ*, ζ0* equal MFIX's GD_99 forms."""
    chi = (1 - phi / 2) / (1 - phi) ** 3
    dchi = (2.5 - phi) / (1 - phi) ** 4
    q = quad.coefficients(3, alpha, phi, chi, phi * dchi / chi)
    np.testing.assert_allclose(
        (q.eta, q.bulk, q.kappa, q.mu, q.zeta),
        _mfix_gd99(phi, chi, dchi, alpha),
        rtol=1e-11,
        atol=1e-13,
    )


@pytest.mark.parametrize("nu", [0.05, 0.3, 0.6])
def test_elastic_d2_is_gass_enskog_and_table_1(nu):
    """α = 1, d = 2: Gass's η*, κ*, λ* of hard disks, μ* = 0, and Table tab:subfunctions."""
    g = radial.g_henderson
    gj = g(Jet.variable(nu, 1))
    chi = gj[0]
    q = quad.coefficients(2, 1.0, nu, chi, nu * gj[1] / chi)
    assert q.eta == pytest.approx(1 / chi + 2 * nu + (1 + 8 / np.pi) * nu**2 * chi, rel=1e-12)
    assert q.kappa == pytest.approx(1 / chi + 3 * nu + (2.25 + 4 / np.pi) * nu**2 * chi, rel=1e-12)
    assert q.bulk == pytest.approx(16 / np.pi * nu**2 * chi, rel=1e-12)
    assert abs(q.mu) < 1e-13
    root = np.sqrt(np.pi / 2)
    assert root * q.eta / 4 == pytest.approx(transport.eta_star(nu, 1.0, g), rel=1e-12)
    assert root * q.kappa / 4 == pytest.approx(transport.kappa_star(nu, 1.0, g), rel=1e-12)
    assert root * q.bulk / 8 == pytest.approx(transport.xi_star(nu, 1.0, g), rel=1e-12)


@pytest.mark.parametrize("g", ["henderson", "luding"])
@pytest.mark.parametrize("e", [0.99, 0.9, 0.8, 0.7, 0.5])
@pytest.mark.parametrize("nu", [0.05, 0.3, 0.6])
def test_module_is_the_quadrature_at_d2(g, e, nu):
    gf = radial.RADIAL_DISTRIBUTIONS[g]
    gj = gf(Jet.variable(nu, 1))
    chi = gj[0]
    q = quad.coefficients(2, e, nu, chi, nu * gj[1] / chi)
    assert gd.eta_reduced(nu, e, gf) == pytest.approx(q.eta, rel=1e-11)
    assert gd.bulk_reduced(nu, e, gf) == pytest.approx(q.bulk, rel=1e-11)
    assert gd.kappa_reduced(nu, e, gf) == pytest.approx(q.kappa, rel=1e-11)
    assert gd.mu_reduced(Jet.variable(nu, 1), e, gf)[0] == pytest.approx(q.mu, rel=1e-11)
    assert gd.zeta0_reduced(chi, e) == pytest.approx(q.zeta, rel=1e-11)
    assert gd.c_star(e) == pytest.approx(q.c, rel=1e-11)
