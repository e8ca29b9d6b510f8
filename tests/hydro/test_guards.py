"""hydro's guards: the memory estimate of the dense operations (against tracemalloc), refusing
a size before allocating it, the wave-number rule, the BLAS thread limit and run progress."""

from __future__ import annotations

import math
import os
import time
import tracemalloc

import numpy as np
import pytest
import threadpoolctl

from coefficients import GranularShear
from coefficients.domain import check_wavenumber
from foundation.memory import memory_limit
from hydro import LayeringDNS, blas
from hydro.integrate import run_memory
from hydro.layering_discretisation import JACOBIAN_BYTES, dense_memory

FLOW = GranularShear(e=0.99, nu0=0.4, eps=0.01)


def peak(f) -> int:
    """Peak bytes traced while ``f()`` runs."""
    tracemalloc.start()
    try:
        f()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize("points", [32, 64])
def test_the_estimates_bound_the_measured_peaks(points):
    """The Jacobian's and a run's estimates lie above what tracemalloc measures, and not far
    above (else they would refuse sizes that fit)."""
    dns = LayeringDNS(FLOW, points=points)
    jacobian = peak(lambda: dns.jacobian(dns.uniform_state()))
    assert 0.7 * dense_memory(points, JACOBIAN_BYTES) < jacobian
    assert jacobian < dense_memory(points, JACOBIAN_BYTES)
    dns.landau()
    running = peak(lambda: dns.run(amplitude=0.01, tau_end=2000.0, outputs=401))
    assert 0.5 * run_memory(points, 401) < running < run_memory(points, 401)


def test_a_huge_grid_is_refused_at_construction_naming_points():
    started = time.perf_counter()
    with pytest.raises(ValueError) as err:
        LayeringDNS(FLOW, points=10**9)
    assert time.perf_counter() - started < 1.0
    text = str(err.value)
    needed = dense_memory(10**9, JACOBIAN_BYTES) / 2**20
    assert text.startswith("points = 1000000000: needs about ")
    assert f"{needed:.3g} MiB" in text and "limit of" in text


def test_max_memory_sets_the_limit_of_every_dense_operation():
    needed = dense_memory(64, JACOBIAN_BYTES)
    LayeringDNS(FLOW, points=64, max_memory=1.01 * needed)
    with pytest.raises(ValueError, match=r"points = 64: needs about 6 MiB.*limit of 5 MiB"):
        LayeringDNS(FLOW, points=64, max_memory=5 * 2**20)
    dns = LayeringDNS(FLOW, points=16, max_memory=run_memory(16, 401))
    with pytest.raises(ValueError, match=r"^outputs = 100000:.*; use fewer outputs"):
        dns.run(outputs=100_000)
    with pytest.raises(ValueError, match="max_memory"):
        LayeringDNS(FLOW, points=16, max_memory=0)


def test_a_run_with_huge_outputs_is_refused_before_it_allocates():
    started = time.perf_counter()
    with pytest.raises(ValueError, match=r"^outputs = 1000000000: needs about"):
        LayeringDNS(FLOW, points=16).run(outputs=10**9)
    assert time.perf_counter() - started < 1.0
    assert run_memory(16, 10**9) > memory_limit()  # else the case means nothing here


def test_the_wave_number_rule_is_the_one_of_coefficients():
    for bad in (math.pi / 0.01, 1e9, 1e-9):
        with pytest.raises(ValueError) as expected:
            check_wavenumber("q", bad, 0.01)
        with pytest.raises(ValueError) as got:
            LayeringDNS(FLOW, points=8, q=bad)
        assert str(got.value) == str(expected.value)


def blas_threads() -> set[int]:
    return {i["num_threads"] for i in threadpoolctl.threadpool_info() if i["user_api"] == "blas"}


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores for two BLAS threads")
def test_runs_use_one_blas_thread_and_give_the_same_result(monkeypatch):
    """Inside a run the BLAS has one thread even where the caller allowed two, the caller's
    setting is back afterwards, and two threads give the same trajectory."""
    dns = LayeringDNS(FLOW, points=16)
    seen: list[set[int]] = []
    with threadpoolctl.threadpool_limits(limits=2, user_api="blas"):
        limited = dns.run(
            amplitude=0.01, tau_end=4000.0, progress=lambda _: seen.append(blas_threads())
        )
        after = blas_threads()
        monkeypatch.setattr(blas, "BLAS_THREADS", 2)
        threaded = dns.run(amplitude=0.01, tau_end=4000.0)
    assert seen and all(s == {1} for s in seen)
    assert after == {2}
    # round-off apart (the threaded LU sums in another order): 1e-8 against Radau's rtol 1e-7
    np.testing.assert_allclose(np.abs(limited.amplitude), np.abs(threaded.amplitude), rtol=1e-8)
    np.testing.assert_array_equal(limited.tau, threaded.tau)


def test_progress_reports_increasing_tau_up_to_the_end():
    reached: list[float] = []
    result = LayeringDNS(FLOW, points=16).run(
        amplitude=0.01, tau_end=4000.0, progress=reached.append
    )
    assert reached == sorted(reached) and len(set(reached)) == len(reached)
    assert 0 < reached[0] and reached[-1] == pytest.approx(result.tau[-1], rel=1e-9)


def test_progress_never_passes_a_stopping_event():
    """Radau's last step overshoots the τ where max ν crosses nu_max; the progress must not
    report that overshoot and then fall back to the run's end (hydro-check's bar did)."""
    reached: list[float] = []
    result = LayeringDNS(GranularShear(e=0.99, nu0=0.5, eps=0.01), points=16).run(
        amplitude=0.05, tau_end=3e4, progress=reached.append
    )
    assert result.status == "nu_max"
    assert reached == sorted(reached) and len(set(reached)) == len(reached)
    assert reached[-1] == result.tau[-1]
