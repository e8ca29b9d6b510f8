"""Steady layered states of the hydrodynamics by continuation, held against independent routes:
the LAPACK growth rate of the paper's 𝓛0, the numerical reduction, and the DNS itself."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from coefficients import GranularShear
from coefficients.transport import p_star
from hydro import LayeringDNS
from hydro.branches import LayerBranch, onsets
from hydro.steady import Setting, SteadyLayers

E, EPS = 0.99, 0.01
N = 24


@pytest.fixture(scope="module")
def box() -> float:
    """One closed-form critical wavelength at ν0 = 0.4, in particle diameters."""
    return LayeringDNS(GranularShear(e=E, nu0=0.4, eps=EPS), points=8).grid.length


@pytest.fixture(scope="module")
def branch(box):
    """The m = 1 branch from its onset to ν0 = 0.4 (it folds below the onset and ends there,
    on the bound, on the upper branch)."""
    b = LayerBranch(Setting(E, 0.4, EPS, box, points=N), "nu0", (0.3, 0.4))
    return b, list(b)


def test_onset_is_where_the_lapack_growth_rate_of_L0_crosses_zero(box):
    q = 2 * np.pi / (EPS * box)

    def lapack(nu0: float) -> float:  # the paper's printed 𝓛0(0, εq), LAPACK eigenvalues
        return float(GranularShear(e=E, nu0=nu0, eps=EPS).growth_rate(q, "numeric"))

    expected = brentq(lapack, 0.34, 0.39, xtol=1e-14)
    (found,) = onsets(Setting(E, 0.4, EPS, box, points=N), "nu0", (0.3, 0.6))
    assert found.value == pytest.approx(expected, abs=1e-8)
    assert found.slope > 0  # unstable above


def test_near_onset_the_amplitude_follows_the_reduction_and_beta_sets_the_direction(branch):
    b, points = branch
    onset = points[0]
    assert onset.event == "onset" and onset.summary.amplitude == 0.0
    near = [p for p in points[1:] if 0.3 <= p.summary.amplitude <= 1.5]
    assert len(near) >= 2
    for p in near:
        dns = b.problem.dns(p.value)
        lc = dns.landau()
        predicted = -lc.sigma / lc.beta_static  # |Ā|² of the cubic reduction at that ν0
        assert p.summary.amplitude**2 == pytest.approx(predicted, rel=1e-2)
        # subcritical: β > 0, so the branch lies where the uniform state is stable (σ < 0)
        assert lc.beta_static > 0 and p.value < onset.value and not p.stable


def test_branch_folds_below_onset_and_its_upper_part_is_stable(branch):
    _, points = branch
    (fold,) = [p for p in points if p.event == "fold"]
    onset = points[0].value
    assert 0.35 < fold.value < onset
    after = points[points.index(fold) + 1 :]
    assert all(p.stable for p in after) and after[-1].value == 0.4
    before = [p for p in points[1 : points.index(fold)] if not p.event]
    assert not any(p.stable for p in before)


@pytest.mark.slow
def test_stable_branch_at_nu0_04_is_the_dns_end_state(branch):
    _, points = branch
    end = points[-1]  # solved at ν0 = 0.4 exactly
    dns = LayeringDNS(GranularShear(e=E, nu0=0.4, eps=EPS), points=N)  # the same box
    res = dns.run(amplitude=0.01, tau_end=4e5, nu_max=None, steady_tol=1e-8, rtol=1e-9)
    assert res.status == "steady"
    nu = end.z[:N]
    np.testing.assert_allclose(res.nu, nu, atol=1e-8)  # same phase: both start from cos(ky)
    assert abs(res.amplitude[-1]) == pytest.approx(end.summary.amplitude, rel=1e-8)


@pytest.mark.parametrize("which", ["upper", "lower"])
@pytest.mark.slow
def test_leading_eigenvalue_is_the_rate_of_a_small_perturbation_in_the_dns(branch, which):
    b, points = branch
    if which == "upper":
        point = points[-1]
    else:
        point = next(p for p in points if p.stable is False and 8 < p.summary.amplitude < 12)
    problem = b.problem
    u = np.concatenate([point.z, np.zeros(7)])
    leading = problem.spectrum(u, point.value)[0]
    assert (leading.real < 0) == (which == "upper") and leading.imag == 0
    # the eigenvector (numpy, on the subspace of conserved functionals), lifted to a state
    q = problem.invariant_basis
    lam, vec = np.linalg.eig(q.T @ problem.flux_jacobian(point.z, point.value) @ q)
    dz = (q @ vec[:, np.argmin(np.abs(lam - leading))]).real
    dz *= 1e-3 * point.z.max() / np.abs(dz).max()
    dns = problem.dns(point.value)
    span = 1.0 / abs(leading.real)
    res = dns.run(
        amplitude=1.0, tau_end=span, state=point.z + dz, nu_max=None, steady_tol=1e-300,
        rtol=1e-9, outputs=3,
    )  # fmt: skip
    gap = np.abs(np.abs(res.amplitude) - point.summary.amplitude)
    rate = np.log(gap[-1] / gap[0]) / span
    assert rate == pytest.approx(leading.real, rel=1e-2)


@pytest.mark.slow
def test_hysteresis_between_fold_and_onset(box):
    """Between fold and onset the saddle (lower branch) separates the stable band from the
    stable uniform state; below the fold a band decays. N = 16 (fold within 2e-6 of N = 32)."""
    b = LayerBranch(Setting(E, 0.4, EPS, box, points=16), "nu0", (0.3, 0.37))
    points = list(b)
    (fold,) = [p for p in points if p.event == "fold"]
    problem = b.problem
    lower = next(p for p in points if p.stable is False and 8 < p.summary.amplitude < 12)
    dns = problem.dns(lower.value)
    uniform = dns.uniform_state()
    q = problem.invariant_basis
    lam, vec = np.linalg.eig(q.T @ problem.flux_jacobian(lower.z, lower.value) @ q)
    push = (q @ vec[:, np.argmax(lam.real)]).real  # the saddle's unstable direction
    push *= np.sign(push @ (lower.z - uniform)) * np.linalg.norm(lower.z - uniform)
    push /= np.linalg.norm(push)
    res = dns.run(amplitude=1.0, tau_end=3e5, state=lower.z + 0.05 * push, nu_max=None)
    upper = sorted(points[points.index(fold) + 1 :], key=lambda p: p.value)
    amplitudes = [p.summary.amplitude for p in upper]
    expected = np.interp(lower.value, [p.value for p in upper], amplitudes)
    assert res.status == "steady"
    assert abs(res.amplitude[-1]) == pytest.approx(expected, rel=1e-2)  # the band, not uniform
    # below the fold: the fold's band with its mean area fraction lowered by 0.02, at the same
    # pressure p*θ (so that no sound wave is launched), returns to uniform shear
    nu, u, w, theta = problem.dns(fold.value).primitive(fold.z)
    below = fold.value - 0.02
    g = GranularShear(e=E, nu0=below, eps=EPS).g
    shifted = nu + (below - fold.value)
    theta = theta * p_star(nu, E, g) / p_star(shifted, E, g)
    state = np.concatenate([shifted, shifted * u, shifted * w, shifted * theta / 2])
    res = problem.dns(below).run(amplitude=1.0, tau_end=1e5, state=state, nu_max=None)
    assert abs(res.amplitude[0]) > 10 and abs(res.amplitude[-1]) < 1e-2 * abs(res.amplitude[0])


@pytest.mark.slow
def test_fold_location_converges_spectrally_in_points(box):
    folds = []
    for points in (16, 24, 32):
        b = LayerBranch(Setting(E, 0.4, EPS, box, points=points), "nu0", (0.3, 0.37))
        folds.append(next(p.value for p in b if p.event == "fold"))
    assert abs(folds[0] - folds[2]) < 1e-5
    assert abs(folds[1] - folds[2]) < 1e-2 * abs(folds[0] - folds[2])


@pytest.mark.slow
def test_two_layers_repeat_the_one_layer_state_and_are_unstable_to_coarsening(branch, box):
    _, points = branch
    two = LayerBranch(Setting(E, 0.4, EPS, 2 * box, points=2 * N, mode=2), "nu0", (0.3, 0.4))
    last = list(two)[-1]
    assert last.value == 0.4
    one = points[-1].summary
    assert last.summary.nu_max == pytest.approx(one.nu_max, abs=1e-9)
    assert last.summary.amplitude == pytest.approx(one.amplitude, rel=1e-8)
    assert last.stable is False  # stable in one wavelength, unstable in two: layers merge
    # the unstable mode breaks the two-layer periodicity (it carries the box's mode 1)
    problem = two.problem
    q = problem.invariant_basis
    lam, vec = np.linalg.eig(q.T @ problem.flux_jacobian(last.z, 0.4) @ q)
    nu = (q @ vec[:, np.argmax(lam.real)]).real[: 2 * N]
    spectrum = np.abs(np.fft.rfft(nu))
    assert spectrum[1] > 0.1 * spectrum.max()


def test_bad_settings_are_refused(box):
    setting = Setting(E, 0.4, EPS, box, points=N)
    with pytest.raises(ValueError, match="parameter"):
        setting.at("sigma", 1.0)
    with pytest.raises(ValueError, match="uniform"):
        SteadyLayers(setting, "nu0", setting.dns().uniform_state())
    with pytest.raises(ValueError, match="no onset"):
        LayerBranch(setting, "nu0", (0.45, 0.6))  # mode 1 is unstable throughout


def test_a_continuation_too_large_for_the_memory_is_refused_naming_points(box):
    setting = Setting(E, 0.4, EPS, box, points=4096)
    with pytest.raises(ValueError, match="points = 4096"):
        LayerBranch(setting, "nu0", (0.3, 0.6))


@pytest.mark.slow
def test_a_branch_through_a_dns_end_state_finds_the_same_fold(box):
    """From a DNS end state (not from the onset), continued down in ν0: the same fold."""
    setting = Setting(E, 0.4, EPS, box, points=16)
    res = setting.dns().run(amplitude=0.01, tau_end=4e5, nu_max=None)
    assert res.status == "steady"
    z = np.concatenate([res.nu, res.nu * res.u, res.nu * res.w, res.nu * res.theta / 2])
    from_dns = LayerBranch(setting, "nu0", (0.3, 0.4), start=z, direction=-1)
    fold = next(p.value for p in from_dns if p.event == "fold")
    from_onset = LayerBranch(setting, "nu0", (0.3, 0.37))
    assert fold == pytest.approx(next(p.value for p in from_onset if p.event == "fold"), abs=1e-9)


def test_continuation_in_the_box_length_starts_at_the_lapack_onset():
    """At ν0 = 0.4 the uniform state is unstable to the box's mode 1 for L > L_c, where the
    LAPACK growth rate of the paper's 𝓛0 at k = 2π/L crosses zero."""
    flow = GranularShear(e=E, nu0=0.4, eps=EPS)
    L_c = brentq(lambda L: float(flow.growth_rate(2 * np.pi / (EPS * L), "numeric")), 5e3, 1e4)
    branch = LayerBranch(Setting(E, 0.4, EPS, 8e3, points=16), "box", (6e3, 8e3))
    points = list(branch)
    assert points[0].event == "onset" and points[0].value == pytest.approx(L_c, rel=1e-9)
    assert points[-1].value == 8e3 and all(p.value > L_c for p in points[1:])


def test_steady_states_scale_with_eps_at_fixed_eps_times_box(branch, box):
    """With the ε² dissipation (paper's convention) F(z; ε, L) scales as a whole when εL is
    kept: the state steady at ε = 0.01 is steady at ε = 0.02 in the box L/2 (and not in the
    box L, the control)."""
    _, points = branch
    u = np.concatenate([points[-1].z, np.zeros(7)])

    def residual(length: float) -> float:
        problem = SteadyLayers(Setting(E, 0.4, 2 * EPS, length, points=N), "nu0", u[: 4 * N])
        return float(np.abs(problem.residual(u, 0.4)).max())

    assert residual(box / 2) < 1e-8 * residual(box)
