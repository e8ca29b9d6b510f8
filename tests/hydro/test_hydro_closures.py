"""The checks of the linearisation and the reduction, run over every closure (small N).

For each g(ν) and transport: the linear operator 𝓛0 (printed for the paper's closure, from jets
otherwise) equals the independent dual-number Jacobian of eq:hy1–eq:hy4; the DNS's Fourier
blocks equal 𝓛0; the complex-step Jacobian equals finite differences of the right-hand side;
the 2D shearing box's blocks equal 𝓛0; the reduction's β equals the fit of a DNS trajectory;
and the validity stop follows g's range.
"""

from __future__ import annotations

import numpy as np
import pytest

from coefficients import RADIAL_DISTRIBUTIONS, TRANSPORTS, Closure, GranularShear
from coefficients.hydrodynamics import linearized_operator
from hydro import LayeringDNS, ShearingBoxDNS, fit_cubic
from hydro.layering_discretisation import T_FACTORS
from hydro.steady import Setting, summarize

E, EPS = 0.99, 0.01
CLOSURES = [Closure(g, t) for t in TRANSPORTS for g in RADIAL_DISTRIBUTIONS]
# (closure, ν0): every closure at 0.4, and Torquato's and Luding's dense branches at 0.75
POINTS = [(c, 0.4) for c in CLOSURES] + [
    (c, 0.75) for c in CLOSURES if c.g in ("torquato", "luding")
]
IDS = [f"{c.g}-{c.transport}-{nu0}" for c, nu0 in POINTS]


def _flow(closure: Closure, nu0: float, e: float = E) -> GranularShear:
    return GranularShear(e=e, nu0=nu0, eps=EPS, g=closure.g, transport=closure.transport)


@pytest.mark.parametrize(("closure", "nu0"), POINTS, ids=IDS)
def test_L0_is_the_independent_jacobian(closure, nu0):
    for e in (E, 0.9):
        flow = _flow(closure, nu0, e)
        for kx, ky in [(0.3, 0.7), (0.0, 0.05), (-0.2, 0.01), (0.0, 0.5)]:
            printed = flow.L0(kx, ky)
            independent = linearized_operator(
                kx, ky, e=e, nu0=nu0, eps=EPS, closure=flow.closure, dissipation="paper"
            )
            scale = np.abs(printed).max()
            np.testing.assert_allclose(independent, printed, rtol=1e-6, atol=1e-9 * scale)


@pytest.mark.parametrize(("closure", "nu0"), POINTS, ids=IDS)
def test_fourier_blocks_are_L0_and_the_complex_step_is_exact(closure, nu0):
    flow = _flow(closure, nu0)
    dns = LayeringDNS(flow, points=16, q=0.05)
    for m in (1, 2, 5):
        k = dns.grid.mode_wavenumber(m)
        printed = flow.L0(0.0, k)
        np.testing.assert_allclose(
            dns.linear_operator(m), printed, rtol=1e-10, atol=1e-13 * np.abs(printed).max()
        )
    rng = np.random.default_rng(3)
    z = dns.uniform_state() * (1 + 0.02 * rng.standard_normal(4 * dns.points))
    jac = dns.jacobian(z)
    h = 1e-6 * np.repeat(dns.scales, dns.points)
    for j in rng.choice(z.size, 6, replace=False):
        step = np.zeros(z.size)
        step[j] = h[j]
        central = (dns.rhs(z + step) - dns.rhs(z - step)) / (2 * h[j])
        np.testing.assert_allclose(jac[:, j], central, rtol=1e-5, atol=1e-7 * np.abs(jac).max())


@pytest.mark.parametrize(("closure", "nu0"), POINTS, ids=IDS)
def test_shearing_box_blocks_are_L0(closure, nu0):
    """The 2D box's per-mode blocks (k_x ≠ 0, strains 0 and 0.3) are 𝓛0 at the Kelvin
    wavevector under every closure: the box takes g, transport and χ from the flow."""
    flow = _flow(closure, nu0)
    box = ShearingBoxDNS(flow, box=(2e4, 4e4), points=(8, 16))
    st = box.column._s_matrix * T_FACTORS[None, :]
    for strain in (0.0, 0.3):
        blocks, ky = box.blocks(strain), box.grid_.ky(strain)
        for ix, iy in [(1, 1), (1, 3), (2, 5), (0, 2), (3, 14)]:
            op = EPS**2 * np.linalg.solve(st, blocks[ix, iy] @ st)
            printed = flow.L0(float(box.grid_.kx[ix, 0]), float(ky[ix, iy]))
            np.testing.assert_allclose(op, printed, rtol=1e-10, atol=1e-13 * np.abs(printed).max())


@pytest.mark.parametrize(("closure", "nu0"), POINTS, ids=IDS)
@pytest.mark.slow
def test_dns_fit_equals_the_reduction(closure, nu0):
    """d ln|Ā|/dτ − σ fitted against |Ā|² on a trajectory from the slow manifold."""
    dns = LayeringDNS(_flow(closure, nu0), points=16)
    lc = dns.landau()
    res = dns.run(amplitude=0.05, tau_end=np.log(24.0) / lc.sigma, rtol=1e-8, outputs=40)
    fit = fit_cubic(res, lc.sigma, amplitude_max=1.0)
    assert fit.samples > 20
    assert abs(fit.beta / lc.beta - 1.0) < 0.01
    if abs(lc.beta_static / lc.beta - 1.0) > 0.05:  # where the slavings differ, the fit
        assert abs(fit.beta / lc.beta_static - 1.0) > 0.03  # tells them apart


def test_garzo_dufty_changes_the_operator():
    """Negative control: Garzó & Dufty's 𝓛0 is not the paper's (its χ is twice eq:chi)."""
    paper, gd = (_flow(Closure(transport=t), 0.4) for t in TRANSPORTS)
    assert float(gd.theta0) == pytest.approx(float(paper.theta0) / 2, rel=0.02)
    assert np.abs(gd.L0(0.0, 0.05) - paper.L0(0.0, 0.05)).max() > 0.1


@pytest.mark.parametrize("g", RADIAL_DISTRIBUTIONS)
def test_validity_stop_follows_g(g):
    """The DNS stops at the top of g's range by default, and a state is outside the closure
    beyond it; the summaries say which closure."""
    closure = Closure(g)
    dns = LayeringDNS(_flow(closure, 0.4), points=16)
    assert dns.closure == closure
    z = dns.uniform_state()
    z[0] = closure.nu_max - 1e-3
    assert not summarize(dns, z).outside_validity
    z[0] = closure.nu_max + 1e-3
    assert summarize(dns, z).outside_validity
    assert Setting(E, 0.4, EPS, 1e4, g=g).closure == closure
    if g == "henderson":
        res = dns.run(amplitude=0.01, tau_end=2e5)  # the paper's default stops at 0.7
        assert res.status == "nu_max" and res.nu.max() == pytest.approx(0.7, abs=1e-9)
        assert "(henderson) is outside its range" in res.message
