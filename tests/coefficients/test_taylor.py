"""Taylor coefficients (Appendix ap:Taylor): exact jets against Cauchy integrals and print."""

import numpy as np
import pytest

from coefficients import GranularShear, g_henderson, g_scaled_particle
from coefficients.transport import eta_star, kappa_star, lambda_star, p_star, xi_star
from foundation.jets import Jet

E, NU0 = 0.97, 0.45


def cauchy(f, z0: float, n: int, radius: float = 0.05, points: int = 64) -> np.ndarray:
    """Taylor coefficients c_0..c_n of an analytic f at z0 by the trapezoidal Cauchy integral."""
    theta = 2 * np.pi * np.arange(points) / points
    values = f(z0 + radius * np.exp(1j * theta))
    c = np.fft.fft(values) / points
    return (c[: n + 1] / radius ** np.arange(n + 1)).real


def cauchy_derivative(f):
    """f' on complex arguments, by central complex differences of high order (independent)."""
    h = 1e-4

    def df(z):
        return (-f(z + 2 * h) + 8 * f(z + h) - 8 * f(z - h) + f(z - 2 * h)) / (12 * h)

    return df


@pytest.fixture(scope="module")
def flow():
    return GranularShear(e=E, nu0=NU0, eps=0.02)


@pytest.mark.parametrize("g", [g_henderson, g_scaled_particle])
def test_jet_coefficients_match_cauchy_integrals(g):
    """Every named coefficient against an FFT contour integral of the Table 1 function."""
    f = GranularShear(e=E, nu0=NU0, eps=0.02, g=g)
    t, th = f.taylor, float(f.theta0)
    sq = np.sqrt(th)
    cases = {
        "g": (lambda z: g(z), 1.0, [t.g0, t.g1, t.g2, t.g3, t.g4]),
        "p": (lambda z: p_star(z, E, g) / z, th, [t.p0, t.p1, t.p2, t.p3]),
        "xi": (lambda z: xi_star(z, E, g) / z, sq, [t.xi0, t.xi1]),
        "eta": (lambda z: eta_star(z, E, g) / z, sq, [t.eta0, t.eta1]),
        "kappa": (lambda z: kappa_star(z, E, g) / z, sq, [t.kappa0, t.kappa1]),
    }
    derivs = {
        "dp": (lambda z: p_star(z, E, g), th, [t.dp0, t.dp1, t.dp2, t.dp3]),
        "dxi": (lambda z: xi_star(z, E, g), sq, [t.dxi0]),
        "deta": (lambda z: eta_star(z, E, g), sq, [t.deta0]),
        "dkappa": (lambda z: kappa_star(z, E, g), sq, [t.dkappa0, t.dkappa1]),
    }
    for name, (fn, scale, values) in cases.items():
        ref = scale * cauchy(fn, NU0, len(values) - 1)
        np.testing.assert_allclose(values, ref, rtol=1e-10, err_msg=name)
    for name, (fn, scale, values) in derivs.items():
        d = cauchy_derivative(fn)
        ref = scale * cauchy(lambda z, d=d: d(z) / z, NU0, len(values) - 1)
        np.testing.assert_allclose(values, ref, rtol=1e-8, err_msg=name)


def test_lambda0_matches_its_definition(flow):
    """λ0 = θ0^{3/2} λ*(ν0)/ν0 with d(ν²g)/dν by complex differences."""
    g = g_henderson
    d = cauchy_derivative(lambda z: z * z * g(z))(NU0 + 0j).real
    lam = (
        -np.sqrt(np.pi / 2)
        * 3
        * E
        * (1 - E)
        / (16 * (19 - 15 * E))
        * (4 / (NU0 * g(NU0)) + 3 * (1 + E))
        * d
    )
    assert np.isclose(flow.taylor.lambda0, float(flow.theta0) ** 1.5 * lam / NU0, rtol=1e-9)
    jet = lambda_star(Jet.variable(NU0, 3), E, g)
    assert np.isclose(jet[0], lam, rtol=1e-9)


def test_printed_closed_forms(flow):
    """eq:Tg1234, p_n, p'_n (eq:p'_0), ξ1, η1, κ1, ξ'0 as printed; η'0, κ'0, κ'1 relabelled.

    The printed η'0, κ'0, κ'1 hold once their (a, b, c) are read as (b, c, a) of η1, κ1, with
    c the coefficient of the ν-linear term, which the paper never defines (docs/errata.md).
    """
    t, th, n, e = flow.taylor, float(flow.theta0), NU0, E
    g0 = g_henderson(n)
    g1, g2, g3, g4 = ((25 + 9 * k - 7 * n) / (16 * (1 - n) ** (3 + k)) for k in range(4))
    np.testing.assert_allclose([t.g1, t.g2, t.g3, t.g4], [g1, g2, g3, g4], rtol=1e-12)
    p = [0.5 * (1 + e) * (a + n * b) * th for a, b in ((g0, g1), (g1, g2), (g2, g3))]
    np.testing.assert_allclose([t.p1, t.p2, t.p3], p, rtol=1e-12)
    dp = [
        ((1 + e) * n * (2 * g0 + n * g1) + 1) * th / (2 * n),
        ((1 + e) * n**2 * (3 * g1 + 2 * n * g2) - 1) * th / (2 * n**2),
        ((1 + e) * n**3 * (4 * g2 + 3 * n * g3) + 1) * th / (2 * n**3),
        ((1 + e) * n**4 * (5 * g3 + 4 * n * g4) - 1) * th / (2 * n**4),
    ]
    np.testing.assert_allclose([t.dp0, t.dp1, t.dp2, t.dp3], dp, rtol=1e-12)
    s2pi, spi2 = np.sqrt(2 * np.pi), np.sqrt(np.pi / 2)
    a_eta = spi2 * ((1 + e) * (3 * e - 1) / (8 * (7 - 3 * e)) + 1 / np.pi) * (1 + e)
    b_eta = spi2 / (7 - 3 * e)
    c_eta = spi2 * (1 + e) * (3 * e + 1) / (4 * (7 - 3 * e))
    a_k = s2pi * (9 * (1 + e) * (2 * e - 1) / (32 * (19 - 15 * e)) + 1 / (4 * np.pi)) * (1 + e)
    b_k = s2pi / ((1 + e) * (19 - 15 * e))
    c_k = s2pi * 3 * (2 * e**2 + e + 1) / (8 * (19 - 15 * e))
    sq = np.sqrt(th)
    assert np.isclose(t.xi1, (1 + e) / s2pi * (g0 + n * g1) * sq, rtol=1e-12)
    assert np.isclose(t.eta1, (a_eta - b_eta / (n * g0) ** 2) * (g0 + n * g1) * sq, rtol=1e-12)
    assert np.isclose(t.kappa1, (a_k - b_k / (n * g0) ** 2) * (g0 + n * g1) * sq, rtol=1e-12)
    assert np.isclose(t.dxi0, (1 + e) / s2pi * (2 * g0 + n * g1) * sq, rtol=1e-12)

    def d0(a, b, c):  # the printed η'0 / κ'0 pattern
        return (-a * g1 + g0**2 * (c * n * (2 * g0 + n * g1) + b)) * sq / (n * g0**2)

    assert np.isclose(t.deta0, d0(b_eta, c_eta, a_eta), rtol=1e-12)
    assert np.isclose(t.dkappa0, d0(b_k, c_k, a_k), rtol=1e-12)
    dk1 = (
        (
            b_k * (2 * n * g1**2 + g0 * (g1 - 2 * n * g2))
            + g0**3 * (a_k * n**2 * (3 * g1 + 2 * n * g2) - c_k)
        )
        * sq
        / (n**2 * g0**3)
    )
    assert np.isclose(t.dkappa1, dk1, rtol=1e-12)
    # read with the printed labels (a, b, c) = (a_η, b_η, c_η), η'0 is wrong by far
    assert not np.isclose(t.deta0, d0(a_eta, b_eta, c_eta), rtol=1e-2)


def test_kappa_forms_differ_only_in_last_term():
    """Table 1 against eq:kappa (docs/errata.md item 2): the difference is 9(1+e)e(2e−1)…ν²g."""
    nu, e = np.linspace(0.05, 0.65, 7), 0.8
    diff = kappa_star(nu, e, g_henderson, "appendix") - kappa_star(nu, e, g_henderson, "table")
    expected = (
        np.sqrt(2 * np.pi)
        * 9
        * (1 + e)
        * e
        * (2 * e - 1)
        / (32 * (19 - 15 * e))
        * ((1 + e) * nu**2 * g_henderson(nu))
    )
    np.testing.assert_allclose(diff, expected, rtol=1e-12)


def test_jet_arithmetic_against_known_series():
    """exp, log, sqrt and powers of jets against their textbook series."""
    x0 = np.array([0.3, 1.7])
    x = Jet.variable(x0, 4)
    from math import factorial

    for n in range(5):
        np.testing.assert_allclose(np.exp(x)[n], np.exp(x0) / factorial(n), rtol=1e-13)
    np.testing.assert_allclose(np.log(x)[3], 1 / (3 * x0**3), rtol=1e-13)
    np.testing.assert_allclose(np.sqrt(x)[2], -(x0**-1.5) / 8, rtol=1e-13)
    np.testing.assert_allclose((x**-2)[4], 5 * x0**-6, rtol=1e-13)
    np.testing.assert_allclose((1 / (1 - x))[4], (1 - x0) ** -5, rtol=1e-13)
