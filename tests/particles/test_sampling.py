"""Error bars of correlated series against the exact ones, and the end of a transient."""

from __future__ import annotations

import numpy as np
import pytest

from particles.sampling import block_mean, equilibrated


def ar1(phi: float, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    noise = rng.normal(size=n)
    x = np.empty(n)
    x[0] = noise[0] / np.sqrt(1 - phi**2)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + noise[i]
    return x


@pytest.mark.parametrize("phi", [0.0, 0.5, 0.9])
def test_blocking_error_matches_the_exact_error_of_an_ar1_mean(phi: float) -> None:
    """Var(mean) of AR(1) with unit innovations → (1/n)/(1 − φ)² for n ≫ the correlation time."""
    n = 2**15
    exact = np.sqrt(1.0 / n) / (1.0 - phi)
    errors = [block_mean(ar1(phi, n, seed)).error for seed in range(8)]
    assert np.mean(errors) == pytest.approx(exact, rel=0.15)
    assert block_mean(ar1(phi, n, 0)).converged


def test_naive_error_would_be_too_small() -> None:
    """At φ = 0.9 the naive σ/√n is 4.4× too small: the check above can fail."""
    x = ar1(0.9, 2**15, 1)
    assert block_mean(x).error > 3.0 * x.std(ddof=1) / np.sqrt(x.size)


def test_a_transient_is_cut_off() -> None:
    x = ar1(0.5, 4000, 3)
    x[:600] += np.linspace(20.0, 0.0, 600)
    cut = equilibrated(x)
    assert 300 <= cut <= 900
    assert equilibrated(ar1(0.5, 4000, 4)) < 400


def test_too_few_samples_are_refused() -> None:
    with pytest.raises(ValueError, match="samples"):
        block_mean(np.ones(5))
