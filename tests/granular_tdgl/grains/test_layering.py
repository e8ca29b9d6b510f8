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


def ornstein_uhlenbeck(sigma: np.ndarray, seeds: int, rng, power: float) -> np.ndarray:
    """Complex amplitudes obeying dn = σ n dγ + √D dW exactly at the samples (the AR(1)
    update of a sampled Ornstein–Uhlenbeck process), started at power ``power``, D set so
    that a stable mode's stationary power is ``power``."""
    dt, samples = 5.0, 300
    d_coeff = 2.0 * np.abs(sigma) * power
    growth = np.exp(sigma * dt)
    step_var = d_coeff * np.abs(growth**2 - 1.0) / (2.0 * np.abs(sigma))
    n = np.empty((seeds, samples, sigma.size), dtype=complex)

    def normal() -> np.ndarray:
        return rng.normal(size=(seeds, sigma.size)) + 1j * rng.normal(size=(seeds, sigma.size))

    n[:, 0] = np.sqrt(power / 2) * normal()
    for i in range(1, samples):
        n[:, i] = growth * n[:, i - 1] + np.sqrt(step_var / 2) * normal()
    return n


@pytest.mark.parametrize("seeds", [8, 64])
def test_the_fit_recovers_known_rates_of_stable_and_growing_modes(seeds: int) -> None:
    """Three modes, σ = +2e-3, +5e-4 and −2e-3 per strain, each the sum of that slow mode and
    a fast one (σ = −0.5) of equal noise power, as the density is a projection of sound and
    heat modes as well: the fitted σ lies within three jackknife errors of the true one."""
    rng = np.random.default_rng(7)
    sigma = np.array([2e-3, 5e-4, -2e-3])
    strain = np.arange(300) * 5.0
    n = ornstein_uhlenbeck(sigma, seeds, rng, 1e-3) + ornstein_uhlenbeck(
        np.full(3, -0.5), seeds, rng, 1e-3
    )
    fits = layering.fit_growth(strain, n, height=80.0, window=(0.0, 1000.0))
    for fit, true in zip(fits, sigma, strict=True):
        assert abs(fit.sigma - true) < 3 * fit.error, (fit, true)
    if seeds == 64:
        assert max(f.error for f in fits) < 5e-4


def test_the_linear_window_ends_where_a_mode_grows_large() -> None:
    """A mode growing as 1e-3·e^{5e-3 γ}: the window ends within one running mean of where
    it crosses the limit; one noisy sample above the limit does not end it."""
    strain = np.arange(0.0, 1500.0, 5.0)
    n = 1e-3 * np.exp(5e-3 * strain)[None, :, None] * np.ones((3, 1, 2))
    crossing = np.log(layering.LINEAR_LIMIT / 1e-3) / 5e-3
    half = layering.SMOOTHING / 2 * 5.0
    start, end = layering.linear_window(strain, n)
    assert start == layering.START
    assert crossing - half <= end <= crossing + half
    quiet = np.full((3, strain.size, 1), 1e-2, dtype=complex)
    quiet[:, 100] = 0.2  # a sample at 2.5 times the limit
    assert layering.linear_window(strain, quiet)[1] == strain[-1]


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
