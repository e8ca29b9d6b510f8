"""Newton–Krylov steady states and pseudo-arclength continuation (tdgl.analysis.continuation)."""

from __future__ import annotations

import numpy as np
import pytest

from tdgl.analysis.continuation import (
    PeriodicProblem,
    continue_branch,
    linear_spectrum,
    solve_steady,
)
from tdgl.analysis.planewaves import bloch_eigenvalues, plane_waves
from tdgl.analysis.steady import homogeneous_eigenvalues, steady_states


def test_homogeneous_fold_of_the_cubic_quintic_equation():
    beta, gamma, eps, d = 1.0, -1.0, 0.5, 1.0
    problem = PeriodicProblem(beta, gamma, eps, d, length=8.0, n=16)
    sigma0 = 0.3
    s0 = steady_states(sigma0, beta, gamma, eps).amplitude2[1]
    branch = continue_branch(
        problem, np.full(problem.n, np.sqrt(s0)), sigma0, sigma_bounds=(-1.0, 1.0), direction=-1
    )
    assert branch.symmetries == ("gauge",)
    assert "A = 0" in branch.message  # the saddle returns to A = 0 at σ = 0
    (fold,) = branch.folds
    assert fold.sigma == pytest.approx(beta**2 / (4 * eps * gamma), abs=1e-6)
    assert fold.amplitude2 == pytest.approx(-beta / (2 * eps * gamma), abs=1e-5)
    # every point on the closed-form branches, node before the fold and saddle after
    states = steady_states(branch.sigma, beta, gamma, eps, d=d)
    before = np.arange(branch.sigma.size) < fold.index
    expected = np.where(before, states.amplitude2[:, 1], states.amplitude2[:, 2])
    np.testing.assert_allclose(branch.amplitude2, expected, rtol=1e-9, atol=1e-10)
    np.testing.assert_array_equal(
        branch.stable, np.where(before, states.stable_fourier[:, 1], states.stable_fourier[:, 2])
    )
    # leading eigenvalue: the closed-form Fourier eigenvalues without the gauge mode
    for sigma, s, leading in zip(branch.sigma, expected, branch.leading_eigenvalue, strict=True):
        closed = homogeneous_eigenvalues(s, problem.wavenumbers, sigma, beta, gamma, eps, d=d)
        closed = np.sort(closed.ravel())[::-1]
        closed = np.delete(closed, np.argmin(np.abs(closed)))
        assert leading == pytest.approx(closed[0], abs=1e-9)


@pytest.mark.slow
def test_plane_wave_branch_matches_closed_form_and_bloch_spectrum():
    beta, d, k = -1.0, 1.0, 0.5
    problem = PeriodicProblem(beta, d=d, length=8 * np.pi, n=48)
    x = problem.grid
    sigma0 = 1.5
    a0 = np.sqrt(plane_waves(k, sigma0, beta, d=d).amplitude2[0])
    branch = continue_branch(
        problem, a0 * np.exp(1j * k * x), sigma0, sigma_bounds=(0.0, 2.0), ds=0.05
    )
    assert branch.symmetries == ("gauge",)  # translation = gauge on a plane wave
    assert "A = 0" in branch.message and "0.25" in branch.message  # onset σ = dK²
    assert branch.folds == ()
    np.testing.assert_allclose(branch.amplitude2, branch.sigma - d * k**2, atol=1e-10)
    modulus2 = np.abs(branch.values) ** 2
    np.testing.assert_allclose(modulus2 - branch.amplitude2[:, None], 0.0, atol=1e-9)
    allowed_q = 2 * np.pi * np.arange(1, 12) / problem.length
    for sigma, leading, stable in zip(
        branch.sigma, branch.leading_eigenvalue, branch.stable, strict=True
    ):
        bloch = bloch_eigenvalues(allowed_q, k, sigma, beta, d=d).real.max()
        amplitude_mode = 2 * plane_waves(k, sigma, beta, d=d).growth_slope[0].real
        assert leading == pytest.approx(max(bloch, amplitude_mode), abs=1e-9)
        # the discrete Eckhaus criterion: unstable iff an allowed Q has Q² < 4K² + 2c/d
        c = amplitude_mode / 2
        assert stable == (not np.any(allowed_q**2 < 4 * k**2 + 2 * c / d))
    assert branch.stable[0] and not branch.stable[-1]  # Eckhaus boundary σ = 3dK² crossed


def test_full_spectrum_of_a_plane_wave_is_the_bloch_spectrum():
    beta, gamma, eps, d, k, sigma = 1.0, -1.0, 1.0, 0.8, 0.25, 0.4
    problem = PeriodicProblem(beta, gamma, eps, d, length=16 * np.pi, n=64)
    s = plane_waves(k, sigma, beta, gamma, eps, d).amplitude2[0]
    spectrum = linear_spectrum(problem, np.sqrt(s) * np.exp(1j * k * problem.grid), sigma)
    q = 2 * np.pi * np.arange(1, 8) / problem.length
    bloch = bloch_eigenvalues(q, k, sigma, beta, gamma, eps, d).real.ravel()
    c = plane_waves(k, sigma, beta, gamma, eps, d).growth_slope[0].real
    expected = np.sort(np.concatenate([[2 * c], bloch, bloch]))[::-1]  # Q > 0 modes are double
    np.testing.assert_allclose(spectrum[:12], expected[:12], atol=1e-10)


def test_newton_krylov_recovers_a_perturbed_plane_wave():
    beta, gamma, eps, d, k, sigma = -1.0, 0.2, 1.0, 1.0, 0.5, 0.8
    problem = PeriodicProblem(beta, gamma, eps, d, length=4 * np.pi, n=32)
    rng = np.random.default_rng(5)
    exact2 = plane_waves(k, sigma, beta, gamma, eps, d).amplitude2[0]
    guess = (
        0.9
        * np.sqrt(exact2)
        * np.exp(1j * k * problem.grid)
        * (1 + 0.05 * rng.standard_normal(problem.n))
    )
    result = solve_steady(problem, sigma, guess)
    assert result.success and result.residual < 1e-9
    np.testing.assert_allclose(np.abs(result.values) ** 2, exact2, rtol=1e-8)


def test_newton_krylov_finds_a_standing_wave_with_its_first_integral():
    """Real periodic solution of σA + dA'' + βA³ + εγA⁵ = 0: the 'energy' is constant in ζ."""
    beta, gamma, eps, d, sigma = -1.0, -0.5, 1.0, 1.0, 1.0
    problem = PeriodicProblem(beta, gamma, eps, d, length=4 * np.pi, n=64)
    q = 2 * np.pi / problem.length
    a = np.sqrt(4 * (sigma - d * q**2) / (3 * -beta))  # one-mode Galerkin estimate
    result = solve_steady(problem, sigma, a * np.cos(q * problem.grid))
    assert result.success and result.residual < 1e-9
    values = result.values * np.exp(-1j * np.angle(result.values[np.argmax(abs(result.values))]))
    assert np.max(np.abs(values.imag)) < 1e-8  # a real standing wave, not a plane wave
    u = values.real
    du = np.fft.ifft(1j * problem.wavenumbers * np.fft.fft(u)).real
    energy = d * du**2 / 2 + sigma * u**2 / 2 + beta * u**4 / 4 + eps * gamma * u**6 / 6
    assert np.ptp(energy) < 1e-8 * np.max(np.abs(energy))
    assert np.ptp(u**2) > 0.1  # non-uniform
    # an unstable saddle of the gradient flow: one unstable mode beyond the two symmetries
    spectrum = linear_spectrum(problem, values, sigma)
    assert spectrum.size == 2 * problem.n - 2
    assert spectrum[0] > 0


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"beta": np.nan}, "beta"),
        ({"beta": 1.0, "eps": 0.0}, "eps"),
        ({"beta": 1.0, "length": -1.0}, "length"),
        ({"beta": 1.0, "n": 3}, "n"),
        ({"beta": 1.0, "d": 1j}, "d"),
    ],
)
def test_bad_problem_inputs(kwargs, name):
    with pytest.raises(ValueError, match=name):
        PeriodicProblem(**kwargs)


def test_bad_continuation_inputs():
    problem = PeriodicProblem(-1.0, n=8)
    with pytest.raises(ValueError, match="direction"):
        continue_branch(problem, np.ones(8), 1.0, sigma_bounds=(0, 2), direction=0)
    with pytest.raises(ValueError, match="sigma"):
        continue_branch(problem, np.ones(8), np.inf, sigma_bounds=(0, 2))
    with pytest.raises(ValueError, match="shape"):
        solve_steady(problem, 1.0, np.ones(7))
