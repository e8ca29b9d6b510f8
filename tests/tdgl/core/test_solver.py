"""The "spectral" py-pde solver: trackers, py-pde agreement, blow-up, ill-posedness, skipping."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pde
import pytest

import tdgl
from foundation.renames import RenamedWarning


def field_1d(data_of_z, n=32, length=10.0):
    grid = pde.CartesianGrid([[0, length]], [n], periodic=True)
    return pde.ScalarField(grid, data_of_z(grid.axes_coords[0]), dtype=complex)


def field_2d(data_of_xz, n=(8, 16), length=(6.0, 10.0)):
    grid = pde.CartesianGrid([[0, length[0]], [0, length[1]]], list(n), periodic=True)
    x, z = grid.cell_coords[..., 0], grid.cell_coords[..., 1]
    return pde.ScalarField(grid, data_of_xz(x, z), dtype=complex)


def wave(z):
    return 0.3 + 0.1 * np.cos(2 * np.pi * z / 10) + 0.05j * np.sin(4 * np.pi * z / 10)


def test_registered_solver_with_storage_tracker():
    eq = tdgl.LayeringTDGL(0.5 + 0.1j, 0.2, -1 + 0.3j)
    storage = pde.MemoryStorage()
    result = eq.solve(
        field_1d(wave),
        t_range=2.0,
        solver="spectral",
        tolerance=1e-8,
        tracker=[storage.tracker(0.5)],
    )
    np.testing.assert_allclose(storage.times, [0, 0.5, 1.0, 1.5, 2.0])
    np.testing.assert_allclose(storage.data[-1], result.data)
    info = eq.diagnostics["solver"]
    assert info["dt_adaptive"] and info["steps"] > 0
    assert "quintic term (εγ = 0)" in info["skipped"]
    assert info["phi_reused"] > 0


def test_the_old_solver_name_and_keyword_give_a_notice_and_the_same_run():
    """solver="etdrk4" is solver="spectral", method= is scheme= (each with a one-line notice)."""
    eq = tdgl.LayeringTDGL(0.5 + 0.1j, 0.2, -1 + 0.3j)
    new, info = eq.solve(
        field_1d(wave), t_range=1.0, solver="spectral", scheme="etd35", tracker=None,
        tolerance=1e-8, ret_info=True,
    )  # fmt: skip
    with pytest.warns(RenamedWarning, match="^'solver=\"etdrk4\"' is now 'solver=\"spectral\"'$"):
        old = eq.solve(field_1d(wave), t_range=1.0, solver="etdrk4", scheme="etd35", tracker=None,
                       tolerance=1e-8)  # fmt: skip
    np.testing.assert_array_equal(old.data, new.data)
    with pytest.warns(RenamedWarning, match="^'method=' is now 'scheme='$"):
        old, old_info = tdgl.solve(
            eq, field_1d(wave), 1.0, method="etd35", tolerance=1e-8, ret_info=True
        )
    np.testing.assert_array_equal(old.data, new.data)
    assert old_info["solver"]["method"] == info["solver"]["method"]
    assert old_info["solver"]["steps"] == info["solver"]["steps"]


@pytest.mark.slow
def test_agrees_with_py_pde_runge_kutta():
    """The same PDE class and stencils: py-pde's adaptive explicit RK vs ETDRK4 (stencil)."""
    eq = tdgl.LayeringTDGL(0.5 + 0.1j, 0.2 + 0.05j, -1 + 0.3j, gamma=-0.2, eps=0.5)
    state = field_1d(wave)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        reference = eq.solve(
            state,
            t_range=2.0,
            solver="runge-kutta",
            adaptive=True,
            tolerance=1e-9,
            tracker=None,
            backend="numba",
        )
    result = tdgl.solve(eq, state, 2.0, tolerance=1e-10, symbols="stencil")
    np.testing.assert_allclose(result.data, reference.data, atol=1e-7)


def test_fixed_step_through_py_pde():
    eq = tdgl.LayeringTDGL(0.5, 0.2, -1.0)
    _, info = eq.solve(
        field_1d(wave), t_range=1.0, dt=0.05, solver="spectral", tracker=None, ret_info=True
    )
    assert not info["solver"]["dt_adaptive"] and info["solver"]["steps"] == 20


def test_cubic_blow_up_time_within_one_percent():
    sigma, beta, a0 = 1.0, 2.0, 0.1
    t_star = math.log(1 + sigma / (beta * a0**2)) / (2 * sigma)
    eq = tdgl.LayeringTDGL(sigma, 0.1, beta)
    with pytest.raises(tdgl.BlowUpError, match="β > 0 cubic growth") as err:
        tdgl.solve(
            eq,
            field_1d(lambda z: np.full_like(z, a0), n=8),
            10.0,
            tolerance=1e-8,
            amplitude_bound=1e3,
        )
    assert err.value.t == pytest.approx(t_star, rel=0.01)
    assert isinstance(err.value.state, pde.ScalarField)
    assert np.all(np.isfinite(err.value.state.data))


def test_quintic_blow_up_and_step_collapse_are_reported():
    eq = tdgl.LayeringTDGL(1.0, 0.1, -1.0, gamma=2.0, eps=0.5)
    state = field_1d(lambda z: np.full_like(z, 0.5), n=8)
    with pytest.raises(tdgl.BlowUpError, match="quintic εγ > 0") as err:
        tdgl.solve(eq, state, 10.0)
    assert 0 < err.value.t < 10 and np.all(np.isfinite(err.value.state.data))
    with pytest.raises(tdgl.BlowUpError, match="step size collapsed"):
        tdgl.solve(eq, state, 10.0, tolerance=1e-15, dt_min=0.1)


def test_illposed_d1_is_refused_with_interval():
    def d1(t):
        return (np.asarray(t) - 0.3) * (np.asarray(t) - 0.7)  # negative on (0.3, 0.7)

    eq = tdgl.HybridTDGL(0.1, 1.0, -1.0, d1=d1)
    state = field_2d(lambda x, z: 0.1 + 0.01 * np.cos(2 * np.pi * x / 6))
    with pytest.raises(tdgl.IllPosedError, match=r"d1\(τ\) < 0.*τ ∈ \[0\.3") as err:
        tdgl.solve(eq, state, 2.0)
    ((start, end, _),) = err.value.intervals
    assert start == pytest.approx(0.3, abs=2e-3) and end == pytest.approx(0.7, abs=2e-3)
    assert err.value.t_safe == end
    result = tdgl.solve(eq, state, (err.value.t_safe, 2.0))  # starting after the interval
    assert np.all(np.isfinite(result.data))
    with pytest.warns(RuntimeWarning, match="ill posed"):
        tdgl.solve(eq, state, 0.5, allow_illposed=True)


def test_decaying_negative_d1_has_a_finite_safe_start():
    """d1 < 0 that decays without changing sign (as the granular d̄1 does): the run becomes
    well posed once the ξ-terms are dropped, so t_safe is the drop time, not inf."""

    def d1(t):
        t = np.asarray(t)
        return -t * np.exp(-40.0 * t**2)  # negative for every τ > 0, decaying to -0

    eq = tdgl.HybridTDGL(0.1, 1.0, -1.0, d1=d1)
    state = field_2d(lambda x, z: 0.1 + 0.01 * np.cos(2 * np.pi * x / 6))
    with pytest.raises(tdgl.IllPosedError) as err:
        tdgl.solve(eq, state, 5.0)
    t_safe = err.value.t_safe
    assert 0.3 < t_safe < 5.0
    # dropping d1 from t_safe on changes a mode by at most the tolerance: |∫ d1| k² small
    tau = np.linspace(t_safe, 5.0, 20001)
    k2 = (np.pi / (6.0 / 8)) ** 2
    assert np.trapezoid(np.abs(d1(tau)), tau) * k2 < 1e-6
    _, info = tdgl.solve(eq, state, (t_safe, 5.0), ret_info=True)
    assert any("ξ-terms from" in s for s in info["solver"]["skipped"])


def test_poles_and_indefinite_tensor_are_refused():
    state = field_2d(lambda x, z: 0.1 + 0.01 * np.cos(2 * np.pi * x / 6))
    pole = tdgl.HybridTDGL(0.1, 1.0, -1.0, d1=lambda t: 1.0 / (np.asarray(t) - 0.5))
    with pytest.raises(tdgl.IllPosedError, match="d1"):
        tdgl.solve(pole, state, 1.0)
    strong_shear = tdgl.HybridTDGL(0.1, 1.0, -1.0, d1=lambda t: 0.5, d2=lambda t: 2.0)
    with pytest.raises(tdgl.IllPosedError, match="positive semidefinite"):
        tdgl.solve(strong_shear, state, 1.0)
    nan_valued = tdgl.HybridTDGL(0.1, 1.0, -1.0, d1=lambda t: np.where(t > 0.5, np.nan, 1.0))
    with pytest.raises(tdgl.IllPosedError, match="non-finite"):
        tdgl.solve(nan_valued, state, 1.0)


def test_state_without_xi_variation_is_advanced_as_1d():
    eq = tdgl.HybridTDGL(0.5, 0.2, -1 + 0.3j, d1=lambda t: np.exp(-t), d2=lambda t: 0.1)
    state = field_2d(lambda x, z: wave(z) + 0 * x)
    result, info = tdgl.solve(eq, state, 2.0, tolerance=1e-10, ret_info=True)
    assert any("advanced as 1D" in item for item in info["solver"]["skipped"])
    row = field_1d(wave, n=16)
    expected = tdgl.solve(tdgl.LayeringTDGL(0.5, 0.2, -1 + 0.3j), row, 2.0, tolerance=1e-10)
    np.testing.assert_allclose(result.data, np.broadcast_to(expected.data, (8, 16)), atol=1e-12)


def test_decayed_xi_terms_are_dropped():
    eq = tdgl.HybridTDGL(
        0.5,
        0.2,
        -1.0,
        d1=lambda t: 0.3 * np.exp(-5 * np.asarray(t)),
        d2=lambda t: 0.1 * np.exp(-5 * np.asarray(t)),
    )
    state = field_2d(lambda x, z: 0.2 + 0.05 * np.cos(2 * np.pi * x / 6) * np.sin(np.pi * z / 5))
    result, info = tdgl.solve(eq, state, 20.0, tolerance=1e-8, ret_info=True)
    drop = info["solver"]["hybrid_drop_time"]
    assert 1.0 < drop < 10.0
    assert any("ξ-terms from τ" in item for item in info["solver"]["skipped"])
    kept = tdgl.solve(eq, state, 20.0, tolerance=1e-8, hybrid_cutoff=math.inf)
    np.testing.assert_allclose(result.data, kept.data, atol=1e-6)
