"""Steady amplitudes and their stability, cross-checked by integrating the TDGL.

Each case integrates ∂τA = σA + d∂ζ²A + βA|A|² + εγA|A|⁴ with the ETDRK4 solver from a
small and a large homogeneous amplitude, each with a Fourier perturbation, and compares the
end state with :func:`tdgl.steady_states` / :func:`tdgl.classify` (computed independently,
from the roots of σ + βs + εγs² = 0).
"""

from __future__ import annotations

import numpy as np
import pde
import pytest

import tdgl
from coefficients import GranularShear

GRID = pde.CartesianGrid([[0, 20.0]], [16], periodic=True)
Z = GRID.axes_coords[0]


def run(sigma, beta, gamma, eps, amplitude, t_end, d=1.0):
    """End state from A(0) = a(1 + 0.05 cos(2πζ/L)) e^{0.3i}."""
    eq = tdgl.LayeringTDGL(sigma, d, beta, gamma, eps)
    data = amplitude * (1 + 0.05 * np.cos(2 * np.pi * Z / 20.0)) * np.exp(0.3j)
    state = pde.ScalarField(GRID, data.astype(complex))
    return tdgl.solve(eq, state, t_end, tolerance=1e-11).data


def branch(sigma, beta, gamma, eps, name):
    s = tdgl.steady_states(sigma, beta, gamma, eps)
    i = ("trivial", "node", "saddle").index(name)
    return float(s.amplitude2[i]), bool(s.stable[i]), bool(s.stable_fourier[i])


@pytest.mark.parametrize(
    ("sigma", "beta", "gamma", "eps", "label"),
    [
        (1.0, -1.0, 0.0, 1.0, "supercritical"),
        (0.5, -1.0, -0.5, 1.0, "supercritical"),
        (0.1, 1.0, -1.0, 1.0, "subcritical-saturated"),
        (0.02, 0.5, -0.4, 0.5, "subcritical-saturated"),
    ],
)
def test_finite_branch_reached_from_small_and_large(sigma, beta, gamma, eps, label):
    assert tdgl.classify(sigma, beta, gamma, eps) == label
    s_node, stable, stable_fourier = branch(sigma, beta, gamma, eps, "node")
    assert stable and stable_fourier
    for a0 in (1e-3, 2.0 * np.sqrt(s_node)):
        end = run(sigma, beta, gamma, eps, a0, t_end=60.0 / min(1.0, abs(sigma)))
        np.testing.assert_allclose(np.abs(end) ** 2, s_node, rtol=1e-6)
        assert np.ptp(np.angle(end)) < 1e-6  # the Fourier perturbation has decayed


@pytest.mark.parametrize(("sigma", "beta", "gamma"), [(-1.0, -1.0, 0.0), (-0.5, 1.0, -3.0)])
def test_trivial_stable(sigma, beta, gamma):
    assert tdgl.classify(sigma, beta, gamma) == "trivial-stable"
    end = run(sigma, beta, gamma, 1.0, 0.2, t_end=60.0)
    assert np.max(np.abs(end)) < 1e-12


def test_hysteresis_between_the_fold_and_onset():
    """σ_fold = β²/(4εγ) < σ < 0: small amplitudes decay, large ones reach the node branch."""
    beta, gamma, eps = 1.0, -1.0, 1.0
    sigma_fold = beta**2 / (4 * eps * gamma)
    for sigma in (0.5 * sigma_fold, 0.9 * sigma_fold):
        s_node, node_stable, _ = branch(sigma, beta, gamma, eps, "node")
        s_saddle, saddle_stable, _ = branch(sigma, beta, gamma, eps, "saddle")
        assert node_stable and not saddle_stable and s_saddle < s_node
        below = run(sigma, beta, gamma, eps, 0.8 * np.sqrt(s_saddle), t_end=200.0)
        above = run(sigma, beta, gamma, eps, 1.2 * np.sqrt(s_saddle), t_end=200.0)
        assert np.max(np.abs(below)) < 1e-6
        np.testing.assert_allclose(np.abs(above) ** 2, s_node, rtol=1e-6)
    # beyond the fold only A = 0 remains: the large amplitude decays too
    end = run(1.1 * sigma_fold, beta, gamma, eps, 1.0, t_end=400.0)
    assert np.isnan(branch(1.1 * sigma_fold, beta, gamma, eps, "node")[0])
    assert np.max(np.abs(end)) < 1e-6


def test_blow_up_where_no_finite_branch_exists():
    """Subcritical-unbounded: generic cubic, and the granular coefficients at ν0 = 0.4."""
    sigma, beta, a0 = 0.1, 1.0, 0.1
    assert tdgl.classify(sigma, beta) == "subcritical-unbounded"
    t_star = np.log(1 + sigma / (beta * a0**2)) / (2 * sigma)
    eq = tdgl.LayeringTDGL(sigma, 1.0, beta)
    state = pde.ScalarField(GRID, np.full(16, a0, dtype=complex))
    with pytest.raises(tdgl.BlowUpError) as err:
        tdgl.solve(eq, state, 2 * t_star, tolerance=1e-10, amplitude_bound=1e4)
    assert err.value.t == pytest.approx(t_star, rel=1e-2)
    c = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
    assert tdgl.classify(c.sigma_c, c.beta, c.gamma, c.eps) == "subcritical-unbounded"
    eq = tdgl.LayeringTDGL.from_coefficients(c)
    state = pde.ScalarField(GRID, np.full(16, 0.5, dtype=complex))
    with pytest.raises(tdgl.BlowUpError) as err:
        tdgl.solve(eq, state, 1e6, tolerance=1e-8, amplitude_bound=1e3)
    assert np.all(np.isfinite(err.value.state.data))
