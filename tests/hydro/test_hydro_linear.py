"""The DNS's linearisation against the paper's 𝓛0, LAPACK and the independent Jacobian."""

from __future__ import annotations

import numpy as np
import pytest

from coefficients import GranularShear
from coefficients.dissipation import base_temperature
from coefficients.field_equations import rhs, transport_with_derivatives
from coefficients.hydrodynamics import linearized_operator
from hydro import LayeringDNS

PAPER = {"e": 0.99, "eps": 0.01}
Q_REF = 0.058543  # q_c at ν0 = 0.4 (closed form), used where the mode is stable


def _heating(e: float, nu0: float, eps: float, dissipation: str) -> float:
    th0 = float(base_temperature(nu0, e, eps, dissipation=dissipation))
    eta = float(transport_with_derivatives(nu0, e)["eta"][0])
    return eta * np.sqrt(th0) * eps**2


@pytest.mark.parametrize("dissipation", ["paper", "literal"])
@pytest.mark.parametrize(("e", "nu0", "eps"), [(0.99, 0.4, 0.01), (0.9, 0.6, 0.1)])
def test_uniform_shear_is_steady(e, nu0, eps, dissipation):
    flow = GranularShear(e=e, nu0=nu0, eps=eps)
    dns = LayeringDNS(flow, points=16, q=0.1, dissipation=dissipation)
    f = dns.rhs(dns.uniform_state())
    assert np.max(np.abs(f)) <= 1e-14 * _heating(e, nu0, eps, dissipation)


def test_steady_residual_detects_a_wrong_temperature():
    """Negative control: θ0 off by 1 % leaves an energy imbalance of order 1 % of the heating."""
    dns = LayeringDNS(GranularShear(nu0=0.4, **PAPER), points=16)
    z = dns.uniform_state()
    z[3 * dns.points :] *= 1.01
    assert np.max(np.abs(dns.rhs(z))) > 3e-3 * _heating(0.99, 0.4, 0.01, "paper")


@pytest.mark.parametrize("nu0", [0.3, 0.4, 0.5])
def test_fourier_blocks_are_L0(nu0):
    flow = GranularShear(nu0=nu0, **PAPER)
    dns = LayeringDNS(flow, points=16, q=Q_REF)
    for m in (1, 2, 5):
        k = dns.grid.mode_wavenumber(m)
        block = dns.linear_operator(m)
        printed = flow.L0(0.0, k)
        np.testing.assert_allclose(block, printed, rtol=1e-10, atol=1e-13 * np.abs(printed).max())
        independent = linearized_operator(0.0, k, dissipation="paper", **PAPER, nu0=nu0)
        np.testing.assert_allclose(
            block, independent, rtol=1e-6, atol=1e-9 * np.abs(printed).max()
        )


def test_literal_dissipation_is_a_different_operator():
    """Negative control: χ ∝ 1 − e² at e = 0.99, ε = 0.01 is not the paper's 𝓛0."""
    flow = GranularShear(nu0=0.4, **PAPER)
    dns = LayeringDNS(flow, points=16, dissipation="literal")
    k = dns.grid.mode_wavenumber(1)
    block = dns.linear_operator(1)
    assert np.abs(block - flow.L0(0.0, k)).max() > 0.1 * np.abs(block).max()
    np.testing.assert_allclose(
        block,
        linearized_operator(0.0, k, dissipation="literal", nu0=0.4, **PAPER),
        rtol=1e-6,
        atol=1e-9 * np.abs(block).max(),
    )


@pytest.mark.parametrize(("nu0", "q"), [(0.4, None), (0.5, None), (0.3, Q_REF)])
def test_growth_rate_is_the_lapack_eigenvalue(nu0, q):
    flow = GranularShear(nu0=nu0, **PAPER)
    dns = LayeringDNS(flow, points=16, q=q)
    lapack = float(flow.growth_rate(dns.q, "numeric"))
    assert abs(dns.growth_rate() / lapack - 1.0) <= 1e-6
    assert (lapack > 0) == (nu0 > 0.34)
    # the closed form r2 q² + r4 q⁴ is a different (q-truncated) number
    closed = float(flow.growth_rate(dns.q, "analytic"))
    assert abs(closed / lapack - 1.0) > 1e-3


def test_eigenvectors_are_lapacks():
    flow = GranularShear(nu0=0.4, **PAPER)
    dns = LayeringDNS(flow, points=16)
    right, left = dns.eigenvectors
    ref = flow.eigenvectors(dns.q, "numeric")
    np.testing.assert_allclose(right, ref.right, atol=1e-9)
    np.testing.assert_allclose(left @ right, 1.0, rtol=1e-12)


def _smooth_state(dns: LayeringDNS, size: float) -> np.ndarray:
    """A finite-amplitude state made of the first three Fourier modes."""
    rng = np.random.default_rng(3)
    z = dns.uniform_state().reshape(4, dns.points)
    for m in (1, 2, 3):
        phase = rng.uniform(0, 2 * np.pi, 4)
        amp = size * rng.uniform(0.3, 1.0, 4) / m
        z += (dns.scales * amp)[:, None] * np.cos(
            dns.grid.mode_wavenumber(m) * dns.y[None, :] + phase[:, None]
        )
    return z.reshape(-1)


def test_nonlinear_rhs_matches_the_independent_pointwise_rhs():
    """Flux form (this package) vs the dual-number rhs of coefficients.field_equations, at a
    finite-amplitude state, with spectral derivatives of the primitive fields fed to the latter.
    """
    flow = GranularShear(nu0=0.4, **PAPER)
    dns = LayeringDNS(flow, points=96)
    z = _smooth_state(dns, 0.05)
    prim = dns.primitive(z)
    d = dns.grid.derivative
    grad = np.zeros((2, 4, dns.points))
    hess = np.zeros((3, 4, dns.points))
    grad[1] = d(prim)
    grad[1, 1] += dns.eps  # ∂_y u = ε + ∂_y u'
    hess[2] = d(d(prim))
    f_point = rhs(prim, grad, hess, e=0.99, dissipation="paper", eps=0.01)
    # the pointwise rhs is in the lab frame at u = u' + εy: its advection −u∂_x vanishes (∂x = 0)
    fc = dns.rhs(z).reshape(4, dns.points)
    nu = prim[0]
    f_flux = np.stack(
        [
            fc[0],
            (fc[1] - prim[1] * fc[0]) / nu,
            (fc[2] - prim[2] * fc[0]) / nu,
            (2 * fc[3] - prim[3] * fc[0]) / nu,
        ]
    )
    scale = np.abs(f_point).max(axis=1, keepdims=True)
    assert np.all(scale > 0)
    np.testing.assert_allclose(f_flux / scale, f_point / scale, atol=1e-9)


def test_complex_step_jacobian_against_finite_differences():
    dns = LayeringDNS(GranularShear(nu0=0.45, **PAPER), points=16)
    z = _smooth_state(dns, 0.1)
    jac = dns.jacobian(z)
    rng = np.random.default_rng(5)
    v = rng.normal(size=z.size) * np.repeat(dns.scales, dns.points)
    h = 1e-4
    fd = [(dns.rhs(z + s * h * v) - dns.rhs(z - s * h * v)) / (2 * s * h) for s in (1.0, 2.0)]
    richardson = (4 * fd[0] - fd[1]) / 3
    np.testing.assert_allclose(jac @ v, richardson, rtol=0, atol=1e-8 * np.abs(jac @ v).max())


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"points": 15}, ValueError, "points"),
        ({"points": 6}, ValueError, "points"),
        ({"points": 16.0}, TypeError, "points"),
        ({"wavelengths": 0}, ValueError, "wavelengths"),
        ({"wavelengths": 2, "points": 8}, ValueError, "points"),
        ({"q": -0.1}, ValueError, "q"),
        ({"q": float("nan")}, ValueError, "q"),
        ({"dissipation": "ideal"}, ValueError, "dissipation"),
    ],
)
def test_bad_input(kwargs, error, match):
    with pytest.raises(error, match=match):
        LayeringDNS(GranularShear(nu0=0.4, **PAPER), **kwargs)


def test_bad_flow_and_stable_point_without_q():
    with pytest.raises(TypeError, match="flow"):
        LayeringDNS({"nu0": 0.4})
    with pytest.raises(ValueError, match="one parameter point"):
        LayeringDNS(GranularShear(e=0.99, nu0=np.array([0.4, 0.5]), eps=0.01))
    with pytest.raises(ValueError, match="pass q"):
        LayeringDNS(GranularShear(nu0=0.3, **PAPER))
