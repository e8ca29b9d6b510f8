"""The printed 𝓛0, 𝓛1, 𝓛2 against the numerical Jacobian of eq:hy1–eq:hy4."""

import dataclasses

import numpy as np
import pytest

from coefficients import Closure, GranularShear
from coefficients.base_state import BaseState
from coefficients.hydrodynamics import linearized_operator
from coefficients.transport import g_henderson, theta0_unscaled

K = [(0.3, 0.7), (0.01, -0.02), (-0.4, 0.05), (0.0, 0.6)]


@pytest.mark.parametrize(("nu0", "eps"), [(0.4, 0.01), (0.15, 0.05), (0.6, 0.1)])
def test_printed_L0_is_the_jacobian_on_the_hydrodynamic_line(nu0, eps):
    """On 1 − e² = ε² the printed 𝓛0 equals the independent linearisation entry by entry."""
    e = np.sqrt(1 - eps**2)
    flow = GranularShear(e=e, nu0=nu0, eps=eps)
    for kx, ky in K:
        numeric = linearized_operator(kx, ky, e=e, nu0=nu0, eps=eps)
        printed = flow.L0(kx, ky)
        np.testing.assert_allclose(printed, numeric, rtol=1e-8, atol=1e-9 * np.abs(numeric).max())


def test_L_of_t_is_L0_at_the_kelvin_wavevector(paper_flow):
    """eq:L: 𝓛0 + t𝓛1 + t²𝓛2 = 𝓛0(k_x, k_y0 − εt k_x) (docs/errata.md item 8)."""
    kx, ky0 = 0.02, 0.01
    for t in (0.0, 3.0, 250.0, 1e4):
        lhs = paper_flow.L0(kx, ky0) + t * paper_flow.L1(kx, ky0) + t**2 * paper_flow.L2(kx, ky0)
        np.testing.assert_allclose(
            lhs, paper_flow.L0(kx, ky0 - 0.01 * t * kx), rtol=1e-12, atol=1e-15
        )


def test_printed_L0_off_the_hydrodynamic_line():
    """Off 1 − e² = ε², the printed c1, c2, c3 keep ε² where the dissipation has 1 − e².

    With θ0 read literally from eq:theta0 (e = 0.99, ε = 0.01 gives θ0 = 0.0135), the printed
    𝓛0 has a growing k = 0 temperature mode (σ/ε² ≈ +8.3) that the true linearisation does not
    have: the uniform state is steady only for the θ0 of the scaled model. Only row 4 differs.
    """
    e, nu0, eps = 0.99, 0.4, 0.01
    flow = GranularShear(e=e, nu0=nu0, eps=eps)
    literal = BaseState.build(e, nu0, eps, Closure())
    th = theta0_unscaled(nu0, e, eps, g_henderson)
    from coefficients.taylor import taylor_coefficients

    literal = dataclasses.replace(
        literal,
        theta0=np.asarray(th),
        taylor=taylor_coefficients(np.asarray(nu0), np.asarray(e), np.asarray(th), Closure()),
    )
    from coefficients.linear_operator import L0

    printed_literal = L0(literal, 0.0, 0.0)
    true = linearized_operator(0.0, 0.0, e=e, nu0=nu0, eps=eps, dissipation="literal")
    assert np.max(np.linalg.eigvals(printed_literal).real) / eps**2 > 8.0
    assert np.max(np.linalg.eigvals(true).real) <= 1e-15
    kx, ky = 0.3, 0.7
    diff = L0(literal, kx, ky) - linearized_operator(
        kx, ky, e=e, nu0=nu0, eps=eps, dissipation="literal"
    )
    assert np.abs(diff[:3]).max() < 1e-10 and np.abs(diff[3]).max() > 1e-4
    # the scaled model (θ0 of the hydrodynamic limit) has no such mode
    assert np.max(np.linalg.eigvals(flow.L0(0.0, 0.0)).real) <= 1e-15
