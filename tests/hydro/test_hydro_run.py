"""DNS runs: conservation, convergence in points, stopping rules, below onset, coarsening box."""

from __future__ import annotations

import numpy as np
import pytest

from coefficients import GranularShear
from hydro import LayeringDNS

PAPER = {"e": 0.99, "eps": 0.01}
Q_REF = 0.058543


@pytest.fixture(scope="module")
def dns05() -> LayeringDNS:
    return LayeringDNS(GranularShear(nu0=0.5, **PAPER), points=16)


@pytest.mark.slow
def test_mass_and_y_momentum_are_conserved(dns05):
    res = dns05.run(amplitude=3.0, tau_end=1000.0, outputs=3, nu_max=None)
    assert res.status == "tau_end" and abs(res.amplitude[-1]) > 3.5  # grown, nonlinear
    z0 = dns05.uniform_state()
    n = dns05.points
    mass = np.mean(res.nu)
    momentum = np.mean(res.nu * res.w)
    assert abs(mass / np.mean(z0[:n]) - 1.0) < 1e-13
    assert abs(momentum) < 1e-13 * dns05.scales[2]
    assert np.abs(res.w).max() > 1e-6 * dns05.scales[2] / dns05.nu0  # something to conserve


def _analytic_state(dns: LayeringDNS) -> np.ndarray:
    """A smooth finite-amplitude state that is not band-limited (exponential spectra)."""
    y = 2 * np.pi * dns.y / dns.grid.length
    s = np.sqrt(dns.theta0)
    nu = dns.nu0 * (1 + 0.3 * np.sin(y) / (1.3 - np.cos(y)))
    u = 0.2 * s * np.cos(y) / (1.4 + np.sin(y))
    w = 0.05 * s * np.exp(np.cos(y)) * np.sin(2 * y)
    theta = dns.theta0 * (1 + 0.4 * np.cos(y) / (1.5 - np.sin(y)))
    return np.concatenate([nu, nu * u, nu * w, 0.5 * nu * theta])


def test_rhs_converges_exponentially_in_points():
    """rhs on N points vs 2N points (at the common points): exponential (spectral) order."""
    flow = GranularShear(nu0=0.4, **PAPER)
    sizes = np.array([16, 32, 48, 64])
    errors = []
    for n in sizes:
        coarse, fine = LayeringDNS(flow, points=int(n)), LayeringDNS(flow, points=int(2 * n))
        fc = coarse.rhs(_analytic_state(coarse)).reshape(4, n)
        ff = fine.rhs(_analytic_state(fine)).reshape(4, 2 * n)[:, ::2]
        errors.append(np.max(np.abs(fc - ff) / np.abs(ff).max(axis=1, keepdims=True)))
    errors = np.array(errors)
    rate = -np.polyfit(sizes, np.log(errors), 1)[0]  # error ∝ e^{−rate·N}
    assert rate > 0.25  # measured 0.33 per point: a factor ~14 per 8 points
    assert errors[-1] < 1e-5 * errors[0]
    assert np.all(np.diff(np.log(errors)) < -3.0)


@pytest.mark.slow
def test_finite_amplitude_run_converges_in_points():
    flow = GranularShear(nu0=0.5, **PAPER)
    ends = {}
    for n in (12, 24, 36):
        res = LayeringDNS(flow, points=n).run(amplitude=0.5, tau_end=7000.0, outputs=3)
        ends[n] = np.array([res.nu.max(), res.theta.min()])
    err12 = np.abs(ends[12] - ends[36])
    err24 = np.abs(ends[24] - ends[36])
    assert ends[36][0] > 0.58  # nonlinear by then (ν0 = 0.5, |Ā| ≈ 10.5)
    assert np.all(err12 > 1e-6)  # the coarse grid is visibly off
    assert np.all(err24 < 1e-3 * err12)  # spectral: measured ~3e-5 per doubling


@pytest.mark.slow
def test_stops_at_nu_max_with_the_state_kept(dns05):
    res = dns05.run(amplitude=5.0, tau_end=1e5, nu_max=0.55)
    assert res.status == "nu_max" and "nu_max" in res.message
    assert abs(res.nu.max() - 0.55) < 1e-6
    assert res.nu_max[-1] == res.nu.max() and not res.outside_validity


@pytest.mark.slow
def test_without_nu_max_the_result_is_flagged_outside_validity(dns05):
    res = dns05.run(amplitude=5.0, tau_end=1e5, nu_max=None)
    assert res.status == "steady"
    assert res.nu.max() > 0.7 and res.outside_validity
    assert "outside the closure's validity" in res.message
    # the end state is a single dense, cold, slowly sheared layer
    dense = np.argmax(res.nu)
    assert np.argmin(res.theta) == dense and np.argmin(res.shear_rate) == dense


@pytest.mark.slow
def test_below_onset_an_amplitude_above_the_tdgl_threshold_decays():
    flow = GranularShear(nu0=0.3, **PAPER)
    coeffs = flow.amplitude("analytic", q=Q_REF)
    sigma, beta = float(coeffs.sigma_c), float(coeffs.beta)
    threshold = np.sqrt(-sigma / beta)  # cubic TDGL: amplitudes above it blow up
    assert sigma < 0 < beta and threshold < 1.0
    dns = LayeringDNS(flow, points=16, q=Q_REF)
    res = dns.run(amplitude=3.0 * threshold, tau_end=2.0 / abs(dns.growth_rate()), outputs=20)
    assert res.status == "tau_end"
    assert abs(res.amplitude[-1]) < 0.2 * abs(res.amplitude[0])


def test_several_wavelengths():
    flow = GranularShear(nu0=0.4, **PAPER)
    one = LayeringDNS(flow, points=16)
    two = LayeringDNS(flow, wavelengths=2, points=32)
    assert two.critical_mode == 2
    assert abs(two.growth_rate() / one.growth_rate() - 1) < 1e-9
    assert abs(two.growth_rate(1) / float(flow.growth_rate(flow.q_c / 2, "numeric")) - 1) < 1e-6
    assert abs(two.landau().beta / one.landau().beta - 1) < 1e-8
    res = two.run(amplitude=0.1, tau_end=2000.0, outputs=3)
    assert res.status == "tau_end"
    growth = np.log(abs(res.amplitude[-1] / res.amplitude[0])) / res.tau[-1]
    assert abs(growth / one.growth_rate() - 1) < 1e-3


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"amplitude": -1.0}, ValueError, "amplitude"),
        ({"amplitude": float("nan")}, ValueError, "amplitude"),
        ({"amplitude": "big"}, TypeError, "amplitude"),
        ({"tau_end": 0.0}, ValueError, "tau_end"),
        ({"nu_max": 0.3}, ValueError, "nu_max"),
        ({"outputs": 1}, ValueError, "outputs"),
        ({"amplitude": 400.0}, ValueError, "non-positive"),
    ],
)
def test_run_bad_input(dns05, kwargs, error, match):
    with pytest.raises(error, match=match):
        dns05.run(**{"amplitude": 0.01, "tau_end": 10.0, **kwargs})
