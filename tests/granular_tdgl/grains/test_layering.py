"""Growth rates of the layering instability: the fit against an exact ensemble, the
hydrodynamics' rate against the independent linearisation, and the column's files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from coefficients.closure import Closure
from coefficients.hydrodynamics import linearized_operator
from granular_tdgl.grains import layering
from granular_tdgl.grains.column_files import read_column, run_column


def ensemble(sigma: np.ndarray, seeds: int, rng: np.random.Generator) -> tuple:
    """Complex amplitudes obeying dn = σ n dγ + √D dW exactly (the discrete-time
    Ornstein–Uhlenbeck update), from a stationary-noise start of power 1/N."""
    strain = np.arange(0.0, 1500.0, 5.0)
    dt, d_coeff, power0 = 5.0, 2e-6, 1e-3
    growth = np.exp(sigma * dt)
    step_var = d_coeff * (growth**2 - 1.0) / (2.0 * sigma)
    n = np.empty((seeds, strain.size, sigma.size), dtype=complex)
    n[:, 0] = np.sqrt(power0 / 2) * (
        rng.normal(size=(seeds, sigma.size)) + 1j * rng.normal(size=(seeds, sigma.size))
    )
    for i in range(1, strain.size):
        kick = rng.normal(size=(seeds, sigma.size)) + 1j * rng.normal(size=(seeds, sigma.size))
        n[:, i] = growth * n[:, i - 1] + np.sqrt(step_var / 2) * kick
    return strain, n


def test_the_fit_recovers_known_growth_rates_within_its_error() -> None:
    """An ensemble of 64 linear stochastic modes with σ = 2e-3 and 1e-3 per strain: the fitted
    σ is within three jackknife errors of the true one, and that error is small."""
    rng = np.random.default_rng(7)
    sigma = np.array([2e-3, 1e-3])
    strain, n = ensemble(sigma, 64, rng)
    fits = layering.fit_growth(strain, n, height=80.0, window=(50.0, 1000.0))
    for fit, true in zip(fits, sigma, strict=True):
        assert abs(fit.sigma - true) < 3 * fit.error
        assert fit.error < 0.2 * true


def test_the_linear_window_ends_where_a_mode_grows_large() -> None:
    strain = np.arange(0.0, 1000.0, 10.0)
    n = 1e-3 * np.exp(5e-3 * strain)[None, :, None] * np.ones((3, 1, 2))
    start, end = layering.linear_window(strain, n)
    assert start == layering.START
    assert 1e-3 * np.exp(5e-3 * end) > layering.LINEAR_LIMIT
    assert 1e-3 * np.exp(5e-3 * (end - 10.0)) <= layering.LINEAR_LIMIT


def test_too_few_seeds_are_refused() -> None:
    with pytest.raises(ValueError, match=r"seeds ≥ 2"):
        layering.fit_growth(np.arange(3.0), np.zeros((1, 3, 2)), height=10.0)


@pytest.mark.parametrize("transport", ["paper", "garzo-dufty"])
def test_the_hydro_rate_is_the_independent_linearisation(transport: str) -> None:
    """σ per unit strain from the DNS's own 4×4 block equals the largest real eigenvalue of
    coefficients.hydrodynamics' finite-difference linearisation at k_x = 0, k_y = 2π/λ
    (per unit of the paper's time 2d/U = ε/γ̇, so divided by ε), and does not depend on ε."""
    closure = Closure("henderson", transport)
    e, nu0, wavelength = 0.7, 0.6, 40.0
    rate = layering.hydro_rate(closure, e, nu0, wavelength)
    for eps in (1e-2, 3e-2):
        op = linearized_operator(
            0.0, 2 * np.pi / wavelength, e=e, nu0=nu0, eps=eps, closure=closure,
            dissipation="literal",
        )  # fmt: skip
        assert np.linalg.eigvals(op).real.max() / eps == pytest.approx(rate, rel=1e-4)


def test_an_interrupted_column_leaves_readable_files(tmp_path: Path) -> None:
    """Ctrl-C after two samples: the files hold those two rows, read back equal."""

    class Interrupted:
        modes, layers = 2, 4
        shear = type("S", (), {"e": 0.9, "nu0": 0.3, "particles": 16, "seed": 0,
                               "stiffness": 1e5, "lx": 4.0, "ly": 10.0})()  # fmt: skip
        closed = False

        def samples(self, strain: float):
            from particles.column import ColumnSample

            for i in (1, 2):
                yield ColumnSample(
                    float(i), 0.5 * i, np.array([0.1j * i, 0.2]), np.full(4, 0.3), np.zeros(4)
                )
            raise KeyboardInterrupt

        def close(self) -> None:
            self.closed = True

    column = Interrupted()
    assert run_column(column, 10.0, tmp_path) == 2
    assert column.closed
    record = read_column(tmp_path)
    np.testing.assert_array_equal(record.strain, [1.0, 2.0])
    np.testing.assert_allclose(record.modes[:, 0], [0.1j, 0.2j])
    assert record.profiles.shape == (2, 4) and record.flow.shape == (2, 4)
    assert any("e = 0.9" in line for line in record.made)
