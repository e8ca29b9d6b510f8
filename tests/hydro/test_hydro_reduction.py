"""The numerical reduction: exact forms, grid independence, ε-scaling, and the DNS fit."""

from __future__ import annotations

import numpy as np
import pytest

from coefficients import GranularShear, TDGLCoefficients
from hydro import LayeringDNS, fit_cubic, normal_form, pressure_cubic, tdgl_coefficients
from hydro.reduction import _series

PAPER = {"e": 0.99, "eps": 0.01}


@pytest.fixture(scope="module")
def dns04() -> LayeringDNS:
    return LayeringDNS(GranularShear(nu0=0.4, **PAPER), points=16)


def test_series_forms_equal_finite_differences(dns04):
    """Q(x) = B(x, x) and K(x) = C(x, x, x) from the jets vs central differences of rhs."""
    rng = np.random.default_rng(2)
    x = rng.normal(size=(4, dns04.points)) * dns04.scales[:, None] * 1e-2
    quad, cubic = _series(dns04, x[None].astype(complex))
    z0 = dns04.uniform_state()

    def f(s: float) -> np.ndarray:
        return dns04.rhs(z0 + s * x.reshape(-1)).reshape(4, dns04.points)

    h = 0.5
    second = (f(h) + f(-h) - 2 * f(0.0)) / h**2  # = Q + O(h²)·(quartic)
    second2 = (f(2 * h) + f(-2 * h) - 2 * f(0.0)) / (2 * h) ** 2
    third = (f(2 * h) - 2 * f(h) + 2 * f(-h) - f(-2 * h)) / (2 * h**3)
    scale_q, scale_k = np.abs(quad[0]).max(), np.abs(cubic[0]).max()
    np.testing.assert_allclose((4 * second - second2) / 3, quad[0].real, atol=1e-6 * scale_q)
    np.testing.assert_allclose(third, cubic[0].real, atol=1e-3 * scale_k)


@pytest.mark.parametrize("nu0", [0.4, 0.5])
def test_reduction_does_not_depend_on_points(nu0):
    flow = GranularShear(nu0=nu0, **PAPER)
    ref = LayeringDNS(flow, points=64).landau()
    for points in (8, 16, 32):
        lc = LayeringDNS(flow, points=points).landau()
        for a, b in ((lc.beta, ref.beta), (lc.beta_static, ref.beta_static)):
            assert abs(a / b - 1.0) < 1e-7
    assert abs(sum(ref.parts.values()) / ref.beta - 1.0) < 1e-12


def test_slaving_and_projection_matter(dns04):
    """Static vs growing-mode slaving differ by a factor ~1.8 at ν0 = 0.4 (pitfall 6)."""
    lc = dns04.landau()
    assert 1.5 < lc.beta_static / lc.beta < 2.0
    assert abs(lc.dynamic.beta_conservative / lc.beta - 1.0) > 0.03


def test_cubic_coefficient_scales_with_eps_while_the_closed_form_does_not():
    eps = np.array([0.005, 0.01, 0.02])
    beta, closed = [], []
    for e_ in eps:
        flow = GranularShear(e=0.99, nu0=0.4, eps=float(e_))
        beta.append(LayeringDNS(flow, points=8).landau().beta)
        closed.append(float(flow.amplitude("analytic").beta))
    slope = np.polyfit(np.log(eps), np.log(beta), 1)[0]
    slope_closed = np.polyfit(np.log(eps), np.log(closed), 1)[0]
    assert abs(slope - 1.0) < 1e-4
    assert abs(slope_closed) < 1e-4
    assert beta[1] < 1e-3 * closed[1]  # orders of magnitude below β̄ at ε = 0.01


@pytest.mark.parametrize("nu0", [0.4, 0.5])
def test_dns_fit_equals_the_reduction(nu0):
    """d ln|Ā|/dτ − σ on a DNS trajectory from the slow manifold, fitted against |Ā|², equals
    the reduction with the same slaving (growing mode) and amplitude (primitive projection)."""
    dns = LayeringDNS(GranularShear(nu0=nu0, **PAPER), points=16)
    lc = dns.landau()
    res = dns.run(amplitude=0.03, tau_end=np.log(40.0) / lc.sigma, rtol=1e-9, outputs=80)
    fit = fit_cubic(res, lc.sigma, amplitude_max=1.0)
    assert fit.samples > 30
    assert abs(fit.beta / lc.beta - 1.0) < 0.01
    # the next coefficient of the same fit is the fifth-order reduction's εγ (measured 1e-3)
    assert abs(fit.beta5 / normal_form(dns).beta5 - 1.0) < 0.01
    # and it discriminates: the other slaving and the other amplitude are excluded
    assert abs(fit.beta / lc.beta_static - 1.0) > 0.03
    assert abs(fit.beta / lc.dynamic.beta_conservative - 1.0) > 0.03


def test_tdgl_coefficients_from_the_hydrodynamics():
    flow = GranularShear(nu0=0.4, **PAPER)
    c = tdgl_coefficients(flow)
    assert isinstance(c, TDGLCoefficients) and c.route == "hydro-reduction"
    assert abs(c.sigma_c / float(flow.growth_rate(flow.q_c, "numeric")) - 1) < 1e-6
    # d = −σ''/2 of the LAPACK growth rate (an independent route to the curvature)
    q, h = float(flow.q_c), 1e-3
    s = [float(flow.growth_rate(q + j * h, "numeric")) for j in (-1, 0, 1)]
    assert abs(c.d / (-(s[0] + s[2] - 2 * s[1]) / (2 * h * h)) - 1) < 1e-4
    assert c.gamma == normal_form(LayeringDNS(flow, points=16)).gamma < 0
    static = LayeringDNS(flow, points=16).landau().beta_static
    assert tdgl_coefficients(flow, slaving="static").beta == static
    with pytest.raises(ValueError, match="slaving"):
        tdgl_coefficients(flow, slaving="adiabatic")


def test_tdgl_coefficients_refuse_a_negative_diffusion_constant():
    """Where σ(q) is convex, d = −σ''/2 < 0 (no TDGL about q): an error naming q and d.
    Predicted independently: the closed form σ = r2q² + r4q⁴ is convex for q² < r2/(6|r4|);
    the literal dissipation's LAPACK growth rate is convex at the paper's q_c."""
    flow = GranularShear(nu0=0.4, **PAPER)
    convex_below = float(np.sqrt(flow.r2 / (6 * abs(flow.r4))))
    with pytest.raises(ValueError, match=r"d = −σ''\(q\)/2 = -[0-9.e-]+ ≤ 0 at q = 0\.0169"):
        tdgl_coefficients(flow, q=0.5 * convex_below)
    assert tdgl_coefficients(flow, q=1.5 * convex_below).d > 0
    literal = [
        LayeringDNS(flow, points=8, q=float(flow.q_c) + j * 1e-3, dissipation="literal")
        for j in (-1, 0, 1)
    ]
    s = [dns.growth_rate() for dns in literal]
    assert s[0] + s[2] - 2 * s[1] > 0  # convex: the literal model's maximum lies elsewhere
    with pytest.raises(ValueError, match="dissipation = 'literal'"):
        tdgl_coefficients(flow, dissipation="literal")


@pytest.mark.parametrize(("nu0", "eps"), [(0.4, 0.01), (0.5, 0.01), (0.4, 0.02)])
def test_paper_n3_w_row_lacks_the_pressure_derivative(nu0, eps):
    """The exact cubic part of −(1/ν)∂_y(p*θ) on the eigenmode is eq:all_beta's w-row × εq."""
    dns = LayeringDNS(GranularShear(e=0.99, nu0=nu0, eps=eps), points=16)
    pc = pressure_cubic(dns)
    assert abs(pc.exact / (pc.paper * pc.k) - 1.0) < 1e-6
    # and that w-row is (almost) all of the paper's β: β̄ε differs from it by < 0.1 %
    beta = float(dns.flow.amplitude("numeric", q=dns.q).beta) * eps
    assert abs(pc.paper / beta - 1.0) < 1e-3


@pytest.mark.parametrize(("nu0", "q"), [(0.3, 0.058543), (0.4, None), (0.5, None)])
def test_normal_form_third_order_is_the_landau_coefficient(nu0, q):
    """Two independent bookkeepings of the cubic order (polarised forms vs jets on W(s))."""
    dns = LayeringDNS(GranularShear(nu0=nu0, **PAPER), points=16, q=q)
    nf, lc = normal_form(dns), dns.landau()
    assert abs(nf.beta / lc.beta - 1.0) < 1e-9
    assert abs(nf.conservative[0] / lc.dynamic.beta_conservative - 1.0) < 1e-9


def test_normal_form_does_not_depend_on_points():
    flow = GranularShear(nu0=0.45, **PAPER)
    ref = normal_form(LayeringDNS(flow, points=32))
    for points in (10, 16):
        nf = normal_form(LayeringDNS(flow, points=points))
        assert abs(nf.beta5 / ref.beta5 - 1.0) < 1e-8
    with pytest.raises(ValueError, match="points"):
        normal_form(LayeringDNS(flow, points=8))
