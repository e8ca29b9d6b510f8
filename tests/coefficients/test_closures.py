"""The closures: each g(ν) against the hard-disk virial series, its joints and poles; Garzó &
Dufty's coefficients against the Enskog and Boltzmann limits and a d-general transcription;
the closure's dissipation against the collision integral; jets against contour integrals."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from coefficients import (
    RADIAL_DISTRIBUTIONS,
    TRANSPORTS,
    Closure,
    GranularShear,
    radial,
    transport,
)
from coefficients import garzo_dufty as gd
from coefficients.base_state import cooling_from_series, linear_cooling
from foundation.jets import Jet

# Hard-disk virial coefficients B_k/B2^{k-1}: B3, B4 exact (4/3 − √3/π; 2 − 9√3/(2π) + 10/π²),
# B5 numerical (Clisby & McCoy, J. Stat. Phys. 122, 15 (2006)).
B3 = 4.0 / 3.0 - np.sqrt(3.0) / np.pi
B4 = 2.0 - 4.5 * np.sqrt(3.0) / np.pi + 10.0 / np.pi**2
B5 = 0.33355604
CLOSURES = [Closure(g, t) for t in TRANSPORTS for g in RADIAL_DISTRIBUTIONS]
IDS = [c.label for c in CLOSURES]


def _z(g, nu):
    """Z = p/(nT) = 1 + 2νg of hard disks."""
    return 1.0 + 2.0 * nu * g(nu)


# --- g(ν) ------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("name", "slope_error"),
    [("henderson", 2e-3), ("torquato", 2e-3), ("luding", 2e-3), ("scaled-particle", 0.05)],
)
def test_second_and_third_virial_coefficients(name, slope_error):
    """g = 1 + 2(B3/B2²)ν + 4(B4/B2³)ν² + …: g(0) = 1 (B2) exactly for every g; the slope is
    B3's to 0.1 % for Henderson's family (25/16 against 1.56401) and 4 % for scaled particles."""
    jet = RADIAL_DISTRIBUTIONS[name](Jet.variable(1e-9, 2))
    assert abs(jet[0] - 1.0) < 1e-8
    assert abs(jet[1] / (2.0 * B3) - 1.0) < slope_error
    assert abs(jet[2] / (4.0 * B4) - 1.0) < 3 * slope_error
    if name == "scaled-particle":  # the tolerance is needed: the test can fail
        assert abs(jet[1] / (2.0 * B3) - 1.0) > 0.03


def test_equations_of_state_follow_the_virial_series_at_low_density():
    """|Z − Z_virial(B2…B5)| < 2e-4 at ν ≤ 0.1 for Henderson's family, not for scaled particles."""
    nu = np.linspace(0.01, 0.1, 10)
    virial = 1.0 + 2.0 * nu + 4.0 * B3 * nu**2 + 8.0 * B4 * nu**3 + 16.0 * B5 * nu**4
    for name in ("henderson", "torquato", "luding"):
        assert np.max(np.abs(_z(RADIAL_DISTRIBUTIONS[name], nu) - virial)) < 2e-4
    assert np.max(np.abs(_z(radial.g_scaled_particle, nu) - virial)) > 1e-3


def test_torquato_is_continuous_with_a_kink_at_freezing():
    nu_f, nu_c = radial.NU_FREEZING, radial.NU_RANDOM_CLOSE
    below, above = radial.g_torquato(nu_f - 1e-12), radial.g_torquato(nu_f + 1e-12)
    assert abs(above - below) < 1e-9 * below
    lower = radial.g_torquato(Jet.variable(nu_f - 1e-9, 1))[1]
    upper = radial.g_torquato(Jet.variable(nu_f + 1e-9, 1))[1]
    assert lower == pytest.approx(radial.g_henderson(Jet.variable(nu_f, 1))[1], rel=1e-6)
    assert upper == pytest.approx(radial.g_henderson(nu_f) / (nu_c - nu_f), rel=1e-6)
    assert abs(upper - lower) > 0.1 * lower  # a kink, not a smooth joint
    henderson = radial.g_henderson(Jet.variable(nu_f, 1))[1]
    assert radial.g_torquato(Jet.variable(nu_f, 1))[1] == henderson  # the joint: lower branch


@pytest.mark.parametrize(
    ("name", "pole", "order", "residue"),
    [
        ("henderson", 1.0, 2, 9.0 / 16.0),
        ("scaled-particle", 1.0, 2, 0.5),
        ("torquato", 0.82, 1, radial.g_henderson(0.69) * (0.82 - 0.69)),
    ],
)
def test_poles(name, pole, order, residue):
    g = RADIAL_DISTRIBUTIONS[name]
    for gap in (1e-4, 1e-6):
        assert gap**order * g(pole - gap) == pytest.approx(residue, rel=10 * gap)


def test_luding_pole_is_the_free_volume_divergence_of_the_hexagonal_solid():
    """Z → 2ν_m/(ν_m − ν) at hexagonal close packing (Salsburg & Wood's free-volume limit for
    disks), i.e. (ν_m − ν)Z → 2ν_m."""
    nu_m = np.pi / (2.0 * np.sqrt(3.0))
    for gap in (1e-4, 1e-6):
        assert gap * _z(radial.g_luding, nu_m - gap) == pytest.approx(
            2.0 * nu_m, rel=1e-2 * gap / 1e-4
        )


def test_luding_joins_its_branches_where_it_says():
    """The merit function is 1/2 at ν_c = 0.7; below ν = 0.5 g is the fluid branch, above 0.8
    the dense one, each to its merit-function weight; the pressure νZ rises monotonically
    through the transition (no loop); at ν = 0.3, where the dense term is dropped, the jump is
    at round-off."""
    assert radial.luding_merit(0.7) == 0.5
    nu = np.linspace(0.05, 0.5, 10)
    assert np.max(np.abs(radial.g_luding(nu) / radial.g_luding_fluid(nu) - 1)) < 1e-7
    nu = np.linspace(0.8, 0.9, 6)
    assert np.max(np.abs(radial.g_luding(nu) / radial.g_luding_dense(nu) - 1)) < 1e-3
    nu = np.linspace(0.01, 0.9, 891)
    assert np.all(np.diff(nu * _z(radial.g_luding, nu)) > 0)
    joint = radial.LUDING_DILUTE
    jump = radial.g_luding(joint + 1e-15) - radial.g_luding(joint)
    assert abs(jump) < 1e-14 * radial.g_luding(joint)


def test_g_on_complex_steps_and_jets():
    """Every g evaluates on complex arrays (the DNS's complex step) with derivative = jet's."""
    for name, g in RADIAL_DISTRIBUTIONS.items():
        for nu in (0.3, 0.6, 0.75 if name in ("torquato", "luding") else 0.65):
            h = 1e-30
            step = np.imag(g(np.array([nu + 1j * h]))[0]) / h
            assert step == pytest.approx(g(Jet.variable(nu, 1))[1], rel=1e-12), name


# --- Garzó & Dufty -------------------------------------------------------------------------------
def _gd_d(d, nu, chi, dchi, alpha):
    """GD99's standard first Sonine Navier–Stokes coefficients in d dimensions, written from
    their d-general form (module docstring of coefficients.garzo_dufty), independently of it:
    (η*, bulk λ*, κ*, μ*, ζ0*). The d-dependence of κ_k*'s O(c*) collisional term and of μ's
    last bracket is the one the quadrature gives at d = 2 and 3
    (tests/coefficients/test_garzo_dufty_d2.py)."""
    c = (
        32
        * (1 - alpha)
        * (1 - 2 * alpha**2)
        / (9 + 24 * d + (8 * d - 41) * alpha + 30 * alpha**2 * (1 - alpha))
    )
    zeta = (d + 2) / (4 * d) * chi * (1 - alpha**2) * (1 + 3 * c / 32)
    p = 1 + 2 ** (d - 2) * (1 + alpha) * nu * chi
    dp = 2 ** (d - 2) * (1 + alpha) * (chi + nu * dchi)
    nu_eta = 3 / (4 * d) * chi * (1 - alpha + 2 * d / 3) * (1 + alpha) * (1 - c / 64)
    eta_k = (1 - 2 ** (d - 2) / (d + 2) * (1 + alpha) * (1 - 3 * alpha) * nu * chi) / (
        nu_eta - zeta / 2
    )
    bulk = 2 ** (2 * d + 1) / (np.pi * (d + 2)) * nu**2 * chi * (1 + alpha) * (1 - c / 32)
    eta = eta_k * (1 + 2 ** (d - 1) / (d + 2) * nu * chi * (1 + alpha)) + d / (d + 2) * bulk
    nu_k = (
        (1 + alpha)
        / d
        * chi
        * (
            (d - 1) / 2
            + 3 * (d + 8) * (1 - alpha) / 16
            + (4 + 5 * d - 3 * (4 - d) * alpha) * c / 1024
        )
    )
    kap_k = (
        (d - 1)
        / d
        * (
            1
            + (1 + p) * c / 2
            + 3
            * 2 ** (d - 3)
            / (d + 2)
            * nu
            * chi
            * (1 + alpha) ** 2
            * (2 * alpha - 1 + ((1 + alpha) / 2 - (d + 2) / (3 * (1 + alpha))) * c)
        )
        / (nu_k - 2 * zeta)
    )
    kap = kap_k * (1 + 3 * 2 ** (d - 2) / (d + 2) * nu * chi * (1 + alpha)) + 2 ** (2 * d + 1) * (
        d - 1
    ) / ((d + 2) ** 2 * np.pi) * nu**2 * chi * (1 + alpha) * (1 + 7 * c / 32)
    mu_k = (
        2
        * (
            (1 + nu * dchi / chi) * zeta * kap_k
            + (d - 1) / (2 * d) * (p + nu * dp) * c
            - 3
            * 2 ** (d - 2)
            * (d - 1)
            / (d * (d + 2))
            * (1 + nu / 2 * dchi / chi)
            * nu
            * chi
            * (1 + alpha)
            * (alpha * (1 - alpha) + (2 * (d - 1) / 3 + alpha * (1 - alpha)) * c / 4)
        )
        / (2 * nu_k - 3 * zeta)
    )
    mu = mu_k * (1 + 3 * 2 ** (d - 2) / (d + 2) * nu * chi * (1 + alpha))
    return eta, bulk, kap, mu, zeta


def _mfix_gd99(phi, chi, dchi, alpha):
    """The d = 3 GD99 coefficients as MFIX transcribes them (its GD_99 kinetic theory:
    c_star, zeta0_star, nu_eta_star, gamma_star, eta_star, nu_kappa_star, kappa_star,
    qmu_star), with ∂_φ ln χ where MFIX writes ∂_φ χ in μ."""
    c = 32 * (1 - alpha) * (1 - 2 * alpha**2) / (81 - 17 * alpha + 30 * alpha**2 * (1 - alpha))
    zeta = 5 / 12 * chi * (1 - alpha**2) * (1 + 3 / 32 * c)
    nu_eta = chi * (1 - 0.25 * (1 - alpha) ** 2) * (1 - c / 64)
    gamma = 4 / 5 * 32 / np.pi * phi**2 * chi * (1 + alpha) * (1 - c / 32)
    eta_k = (1 - 2 / 5 * (1 + alpha) * (1 - 3 * alpha) * phi * chi) / (nu_eta - 0.5 * zeta)
    eta = eta_k * (1 + 4 / 5 * phi * chi * (1 + alpha)) + 3 / 5 * gamma
    p = 1 + 2 * (1 + alpha) * phi * chi
    nu_k = chi / 3 * (1 + alpha) * (1 + 33 / 16 * (1 - alpha) + (19 - 3 * alpha) / 1024 * c)
    kap_k = (
        2
        / 3
        * (
            1
            + 0.5 * (1 + p) * c
            + 3
            / 5
            * phi
            * chi
            * (1 + alpha) ** 2
            * (2 * alpha - 1 + (0.5 * (1 + alpha) - 5 / (3 * (1 + alpha))) * c)
        )
        / (nu_k - 2 * zeta)
    )
    kap = kap_k * (1 + 6 / 5 * phi * chi * (1 + alpha)) + 256 / 25 * phi**2 / np.pi * chi * (
        1 + alpha
    ) * (1 + 7 / 32 * c)
    lnd = dchi / chi
    mu_k = (
        2
        * (
            (1 + phi * lnd) * zeta * kap_k
            + (p / 3 + 2 / 3 * phi * (1 + alpha) * (chi + phi * dchi)) * c
            - 4
            / 5
            * phi
            * chi
            * (1 + phi / 2 * lnd)
            * (1 + alpha)
            * (alpha * (1 - alpha) + 0.25 * (4 / 3 + alpha * (1 - alpha)) * c)
        )
        / (2 * nu_k - 3 * zeta)
    )
    mu = mu_k * (1 + 6 / 5 * phi * chi * (1 + alpha))
    return eta, gamma, kap, mu, zeta


@pytest.mark.parametrize("alpha", [1.0, 0.9, 0.7, 0.3])
@pytest.mark.parametrize("phi", [0.05, 0.3, 0.45])
def test_d_general_form_is_mfix_at_d3(alpha, phi):
    """The d-general transcription equals MFIX's d = 3 one (Carnahan–Starling χ)."""
    chi = (1 - phi / 2) / (1 - phi) ** 3
    dchi = (2.5 - phi) / (1 - phi) ** 4
    np.testing.assert_allclose(
        _gd_d(3, phi, chi, dchi, alpha), _mfix_gd99(phi, chi, dchi, alpha), rtol=1e-13
    )


@pytest.mark.parametrize("g", ["henderson", "luding"])
@pytest.mark.parametrize("alpha", [1.0, 0.99, 0.9, 0.6])
@pytest.mark.parametrize("nu", [0.1, 0.4, 0.65])
def test_module_is_the_d_general_form_at_d2(g, alpha, nu):
    gf = RADIAL_DISTRIBUTIONS[g]
    gj = gf(Jet.variable(nu, 1))
    eta, bulk, kap, mu, zeta = _gd_d(2, nu, gj[0], gj[1], alpha)
    assert gd.eta_reduced(nu, alpha, gf) == pytest.approx(eta, rel=1e-13)
    assert gd.bulk_reduced(nu, alpha, gf) == pytest.approx(bulk, rel=1e-13)
    assert gd.kappa_reduced(nu, alpha, gf) == pytest.approx(kap, rel=1e-13)
    assert gd.zeta0_reduced(gj[0], alpha) == pytest.approx(zeta, rel=1e-13)
    assert gd.mu_reduced(Jet.variable(nu, 1), alpha, gf)[0] == pytest.approx(
        mu, rel=1e-12, abs=1e-15
    )


@pytest.mark.parametrize("nu", [0.05, 0.3, 0.6])
def test_elastic_limit_is_gass_enskog_and_table_1(nu):
    """At α = 1: Gass's Enskog coefficients of hard disks (J. Chem. Phys. 54, 1898 (1971)),
    η/η0 = 1/g + 2ν + (1 + 8/π)ν²g, κ/κ0 = 1/g + 3ν + (9/4 + 4/π)ν²g, bulk/η0 = (16/π)ν²g, μ = 0;
    and in the paper's units Table 1 at e = 1 (a different derivation, Jenkins & Richman's)."""
    g = radial.g_henderson
    gv = g(nu)
    assert gd.eta_reduced(nu, 1.0, g) == pytest.approx(
        1 / gv + 2 * nu + (1 + 8 / np.pi) * nu**2 * gv, rel=1e-14
    )
    assert gd.kappa_reduced(nu, 1.0, g) == pytest.approx(
        1 / gv + 3 * nu + (2.25 + 4 / np.pi) * nu**2 * gv, rel=1e-14
    )
    assert gd.bulk_reduced(nu, 1.0, g) == pytest.approx(16 / np.pi * nu**2 * gv, rel=1e-14)
    assert gd.mu_reduced(Jet.variable(nu, 1), 1.0, g)[0] == 0.0
    for name in ("xi_star", "eta_star", "kappa_star"):
        paper = getattr(transport, name)(nu, 1.0, g)
        assert getattr(gd, name)(nu, 1.0, g) == pytest.approx(paper, rel=1e-14), name


@pytest.mark.parametrize("alpha", [0.99, 0.9, 0.7, 0.5])
def test_dilute_limit_is_the_boltzmann_first_sonine(alpha):
    """φ → 0: Brey, Dufty, Kim & Santos (PRE 58, 4638 (1998)), d = 2, a2 = c*/2:
    η* = 1/(ν_η − ζ/2), κ* = (d − 1)(1 + 2a2)/(d(ν_κ − 2ζ)), μ* = 2ζ(κ* + (d − 1)a2/(dζ))
    /(2ν_κ − 3ζ), ν_η = (3/(4d))(1 − α + 2d/3)(1 + α)(1 − a2/32), ν_κ = ((1 + α)/d)[(d − 1)/2 +
    3(d + 8)(1 − α)/16 + (4 + 5d − 3(4 − d)α)a2/512], ζ = ((d + 2)/(4d))(1 − α²)(1 + 3a2/16)."""
    d = 2
    a2 = (
        16
        * (1 - alpha)
        * (1 - 2 * alpha**2)
        / (9 + 24 * d + (8 * d - 41) * alpha + 30 * alpha**2 * (1 - alpha))
    )
    zeta = (d + 2) / (4 * d) * (1 - alpha**2) * (1 + 3 * a2 / 16)
    nu_eta = 3 / (4 * d) * (1 - alpha + 2 * d / 3) * (1 + alpha) * (1 - a2 / 32)
    nu_k = (
        (1 + alpha)
        / d
        * (
            (d - 1) / 2
            + 3 * (d + 8) * (1 - alpha) / 16
            + (4 + 5 * d - 3 * (4 - d) * alpha) * a2 / 512
        )
    )
    kappa = (d - 1) * (1 + 2 * a2) / (d * (nu_k - 2 * zeta))
    mu = 2 * zeta * (kappa + (d - 1) * a2 / (d * zeta)) / (2 * nu_k - 3 * zeta)
    g, tiny = radial.g_henderson, 1e-10
    assert gd.eta_reduced(tiny, alpha, g) == pytest.approx(1 / (nu_eta - zeta / 2), rel=1e-8)
    assert gd.kappa_reduced(tiny, alpha, g) == pytest.approx(kappa, rel=1e-8)
    assert gd.mu_reduced(Jet.variable(tiny, 1), alpha, g)[0] == pytest.approx(mu, rel=1e-8)
    assert gd.c_star(alpha) == pytest.approx(2 * a2, rel=1e-14)


def test_cooling_rate_is_the_enskog_collision_integral_twice_eq_chi():
    """The energy lost per unit area in collisions of disks with Maxwellian velocities,
    (1/2)n²gσ(1 − α²)(m/4)⟨∫dσ̂ Θ(g·σ̂)(g·σ̂)³⟩, by quadrature, in the paper's units (n = 4ν/π,
    T = θ/2, m = σ = 1, energy density scaled by π/4): χ = D 2ν²gθ^{3/2}/√(2π), the closure's
    χ0* for Garzó & Dufty at c* = 0; eq:chi's ν²gθ^{3/2}/√(2π) is half of it."""
    nu, theta = 0.3, 1.7
    n, temperature, gv = 4 * nu / np.pi, theta / 2, radial.g_henderson(nu)
    s2 = 2 * temperature  # variance of each component of the relative velocity
    speed3 = quad(lambda r: r**3 * r / s2 * np.exp(-r * r / (2 * s2)), 0, np.inf)[0]
    angles = quad(lambda phi: np.cos(phi) ** 3, -np.pi / 2, np.pi / 2)[0]
    loss = 0.5 * n * n * gv * 0.25 * speed3 * angles  # per unit of (1 − α²)
    chi = np.pi / 4 * loss / theta**1.5
    gd_closure, paper = Closure(transport="garzo-dufty"), Closure()
    assert chi == pytest.approx(float(gd_closure.cooling(nu, 1.0)[0]), rel=1e-10)
    assert chi == pytest.approx(2 * float(paper.cooling(nu, 1.0)[0]), rel=1e-10)


# --- the closure object -------------------------------------------------------------------
@pytest.mark.parametrize("closure", CLOSURES, ids=IDS)
def test_series_are_the_taylor_coefficients_of_the_values(closure):
    """closure.series (jets) against Cauchy contour integrals of closure.values (complex ν)."""
    e, order, radius = 0.9, 4, 0.02
    for nu0 in (0.4, *((0.75,) if closure.nu_max > 0.8 else ())):
        angles = 2 * np.pi * np.arange(64) / 64
        circle = nu0 + radius * np.exp(1j * angles)
        values = closure.values(circle, e)
        series = closure.series(Jet.variable(nu0, order), e)
        for name in closure.names:
            cauchy = [
                np.mean(values[name] * np.exp(-1j * k * angles)).real / radius**k
                for k in range(order)
            ]
            np.testing.assert_allclose(
                series[name].c[:order], cauchy, rtol=1e-9, atol=1e-11, err_msg=name
            )


def test_paper_closure_general_forms_are_its_printed_ones():
    """θ0 = η*/(2χ0*) and the jets' c1, c2, c3 of the dissipation equal eq:theta0 and the
    printed c1, c2, c3 for the paper's closure (which keeps the printed forms)."""
    flow = GranularShear(e=np.array([0.99, 0.9, 0.7]), nu0=np.array([0.2, 0.4, 0.6]), eps=0.05)
    closure = flow.closure
    chi0, _ = closure.cooling(flow.nu0, flow.e)
    np.testing.assert_allclose(
        transport.eta_star(flow.nu0, flow.e, closure.g_function) / (2 * chi0),
        flow.theta0,
        rtol=1e-14,
    )
    for jets, printed in zip(
        cooling_from_series(closure, flow.base), linear_cooling(closure, flow.base), strict=True
    ):
        np.testing.assert_allclose(jets, printed, rtol=1e-13)


def test_garzo_dufty_base_state_balances_heating_and_cooling():
    for g in RADIAL_DISTRIBUTIONS:
        flow = GranularShear(e=0.9, nu0=0.45, eps=0.01, g=g, transport="garzo-dufty")
        c = flow.closure
        heating = 0.5 * float(gd.eta_star(0.45, 0.9, c.g_function)) * np.sqrt(float(flow.theta0))
        cooling = float(c.cooling(0.45, 0.9)[0]) * float(flow.theta0) ** 1.5
        assert heating == pytest.approx(cooling, rel=1e-14)


def test_closure_choices_and_refusals():
    assert Closure(radial.g_luding) == Closure("luding")  # a named g passed as its function
    assert Closure().label == "g = henderson, transport = paper"
    assert [Closure(g).nu_max for g in RADIAL_DISTRIBUTIONS] == [
        0.7,
        0.7,
        0.82,
        pytest.approx(0.9069, abs=1e-4),
    ]
    for kwargs, words in (
        ({"g": "carnahan"}, "g = 'carnahan' is not one of"),
        ({"g": 3}, "must be a name or a callable"),
        ({"transport": "lun"}, "transport = 'lun' is not one of paper, garzo-dufty"),
        ({"transport": "garzo-dufty", "kappa_form": "appendix"}, "applies to transport = 'paper'"),
    ):
        with pytest.raises((ValueError, TypeError), match=words):
            Closure(**kwargs)
    with pytest.raises(
        ValueError, match=r"nu0 = 0\.75 is outside .*0\.7\) \(the range of g = henderson\)"
    ):
        GranularShear(0.99, 0.75, 0.01)
    assert float(GranularShear(0.99, 0.75, 0.01, g="torquato").nu0) == 0.75
    with pytest.raises(ValueError, match=r"0\.82\) \(the range of g = torquato\)"):
        GranularShear(0.99, 0.83, 0.01, g="torquato")
    assert "g='luding', transport='garzo-dufty'" in repr(
        GranularShear(0.99, 0.4, 0.01, g="luding", transport="garzo-dufty")
    )
