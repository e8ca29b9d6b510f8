"""TDGL coefficients: Table 2 closed forms against eqs. all_d … all_d2 with LAPACK vectors."""

import numpy as np
import pytest

from coefficients import GranularShear, TDGLCoefficients
from coefficients import amplitude as amp
from coefficients.nonlayering import kelvin_mode_analytic
from foundation.renames import RenamedWarning
from tests.support import hydrodynamic_limit, measured_order

EPS_LADDER = np.array([0.04, 0.02, 0.01, 0.005])


def test_table3_is_the_definitions_on_the_closed_form_vectors(paper_flow):
    """Table 2 = eqs. all_d, all_beta, all_gamma on eq:varphiq/eq:adjointq, to O(ε²)."""
    s, q = paper_flow.base, float(paper_flow.q_c)
    v = paper_flow.eigenvectors(q, "analytic")
    eps = float(paper_flow.eps)
    pairs = [
        (amp.d_bar_closed(s, v, q), amp.d_definition(s, v.right, v.left)),
        (amp.beta_bar_closed(s, v, q), amp.beta_definition(s, v.right, v.left) / eps),
        (amp.gamma_bar_closed(s, v, q), amp.gamma_definition(s, v.right, v.left) / eps),
    ]
    for closed, definition in pairs:
        assert abs(closed / definition - 1) < 10 * eps**2


def test_coefficient_orders_along_the_hydrodynamic_limit():
    """d̄, β̄, γ̄ closed form vs LAPACK route at a common q: O(ε²) along 1 − e² = ε²."""
    rel = []
    for f in map(hydrodynamic_limit, EPS_LADDER):
        a, n = f.amplitude("analytic"), f.amplitude("numeric")
        rel.append([abs(a.d / n.d - 1), abs(a.beta / n.beta - 1), abs(a.gamma / n.gamma - 1)])
    for column in np.array(rel).T:
        assert 1.9 < measured_order(EPS_LADDER, column) < 2.1


def test_coefficient_plateau_at_fixed_e():
    """At fixed e the difference tends to a constant ∝ 1 − e (λ0 is O(1 − e), not O(ε²))."""
    x = np.array([0.04, 0.02, 0.01])
    rel = []
    for one_minus_e in x:
        f = GranularShear(e=1 - one_minus_e, nu0=0.4, eps=1e-3)
        a, n = f.amplitude("analytic"), f.amplitude("numeric")
        rel.append(abs(a.beta / n.beta - 1))
    assert 0.9 < measured_order(x, np.array(rel)) < 1.1


def test_paper_point_differences(paper_flow):
    """ε = 0.01, e = 0.99, ν0 = 0.4: the closed forms agree with LAPACK to a few 1e-4."""
    a, n = paper_flow.amplitude("analytic"), paper_flow.amplitude("numeric")
    for name in ("d", "beta", "gamma"):
        assert abs(getattr(a, name) / getattr(n, name) - 1) < 1e-3
    assert a.beta > 0 and a.gamma > 0 and a.d > 0  # the subcritical, unbounded case


def test_d1_d2_routes():
    """d̄1, d̄2: Table 2 vs eqs. all_d1, all_d2 on the same Kelvin mode, O(ε) apart at τ = 0.

    Table 2 drops the w̃-terms of eq:all_d1, eq:all_d2, and w̃ = εC̃_φ1 = O(ε).
    """
    err = []
    for f in map(hydrodynamic_limit, EPS_LADDER):
        a, n = f.tdgl("analytic"), f.tdgl("numeric")
        err.append(abs(a.d1(0.0) - n.d1(0.0)) + abs(a.d2(0.0) - n.d2(0.0)))
    assert 0.95 < measured_order(EPS_LADDER, np.array(err)) < 1.05
    f = hydrodynamic_limit(0.01)
    a, n = f.tdgl("analytic"), f.tdgl("numeric")
    tau = np.linspace(0.0, 0.5, 101)
    assert np.max(np.abs(a.d1(tau) - n.d1(tau))) < 0.02 * np.max(np.abs(n.d1(tau)))


def test_d1_d2_definition_matches_hand_evaluation(paper_flow):
    c = paper_flow.tdgl("numeric")
    q, eps = c.q_c, c.eps
    left = paper_flow.eigenvectors(q, "numeric").left
    t = paper_flow.taylor
    for tau in (0.0, 0.05, 0.3):
        nu, u, w, th = kelvin_mode_analytic(
            paper_flow.base, np.asarray(tau / eps**2), np.asarray(q)
        )
        den = 1 + left @ np.array([nu, u, w, th])
        d1 = (
            t.eta0 / 2 * (left[1] * u + left[2] * w)
            + t.xi0 * left[1] * u
            + 2 * t.kappa0 * left[3] * th
        ) / den
        assert np.isclose(c.d1(tau), d1, rtol=1e-12)
        assert np.isclose(c.d2(tau), t.xi0 * (left[1] * w + left[2] * u) / den, rtol=1e-12)


def test_d1_d2_decay_and_are_vectorised(paper_flow):
    for route in ("analytic", "numeric", "integrated"):
        c = paper_flow.tdgl(route)
        tau = np.array([0.0, 0.1, 1.0, 10.0])
        d1 = c.d1(tau)
        assert d1.shape == (4,) and isinstance(c.d1(0.1), float)
        assert abs(d1[-1]) < 1e-12 and abs(c.d2(10.0)) < 1e-12
        with pytest.raises(ValueError, match="tau"):
            c.d1(-1.0)


def test_tdgl_returns_the_value_type(paper_flow):
    c = paper_flow.tdgl()
    assert (
        isinstance(c, TDGLCoefficients) and c.eps == 0.01 and c.q_c == pytest.approx(0.0585, 1e-3)
    )
    with pytest.raises(ValueError, match="one parameter point"):
        GranularShear(e=0.99, nu0=[0.4, 0.5], eps=0.01).tdgl()
    with pytest.raises(ValueError, match="route"):
        paper_flow.tdgl("lapack")


def test_the_old_keyword_method_is_route(paper_flow):
    """``method=`` still chooses the route, with the notice naming ``route=``."""
    tau = np.array([0.0, 1.0])
    for route in ("analytic", "numeric", "integrated"):
        new = paper_flow.tdgl(route=route)
        with pytest.warns(RenamedWarning, match=r"^'method=' is now 'route='$"):
            old = paper_flow.tdgl(method=route)
        assert (old.sigma_c, old.d, old.beta, old.gamma) == (
            new.sigma_c,
            new.d,
            new.beta,
            new.gamma,
        )
        np.testing.assert_array_equal(old.d1(tau), new.d1(tau))
        np.testing.assert_array_equal(old.d2(tau), new.d2(tau))
    q = float(paper_flow.q_c)
    with pytest.warns(RenamedWarning):
        assert paper_flow.growth_rate(q, method="reduced") == paper_flow.growth_rate(q, "reduced")
    with pytest.warns(RenamedWarning):
        old = paper_flow.amplitude(method="numeric")
    assert vars(old) == vars(paper_flow.amplitude(route="numeric"))
    with pytest.warns(RenamedWarning):
        old = paper_flow.eigenvectors(q, method="numeric")
    np.testing.assert_array_equal(old.right, paper_flow.eigenvectors(q, "numeric").right)
