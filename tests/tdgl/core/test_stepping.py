"""The stepping framework: the registry, ETD(3,5), Lawson8, typed statistics, FFT backends.

Every scheme is checked against something independent: ETD(3,5)'s fixed-step order against a
fine ETDRK4 run, Lawson8's against a fine ETD(3,5) run, on the time-dependent 2D problem of the
order test; their adaptive results against the Landau closed form; the FFT backends against
numpy's FFT; the FFT count against the count the schemes state (ETDRK4 9 per trial step,
ETD(3,5) 13, Lawson8 24, two per start).
"""

from __future__ import annotations

import math

import numpy as np
import pde
import pytest

import tdgl
from granular_tdgl.problem import resource_estimate
from granular_tdgl.scene import SceneError, default_scene, scene_from_dict
from tdgl.core import transforms
from tdgl.core.solver import SpectralSolver
from tdgl.core.stepping import DEFAULT, SCHEMES, Scheme, scheme_arrays, scheme_names

from .test_etdrk4 import _order_problem, cubic_exact, field_1d


def test_the_registry_names_every_scheme_once_and_is_what_the_scene_accepts():
    assert scheme_names() == ("auto", "dop853", "etd35", "etdrk4", "lawson8")
    for name, cls in SCHEMES.items():
        assert cls.name == name and cls.arrays > 0 and cls.estimate_order >= 4
    with pytest.raises(ValueError, match="scheme name 'etdrk4' is registered already"):

        class Again(Scheme, name="etdrk4"):  # the registry refuses a second "etdrk4"
            pass

    for name in scheme_names():
        assert scene_from_dict({"solver": {"scheme": name}}).solver.scheme == name
    with pytest.raises(SceneError, match=r"solver\.scheme = 'rk4' is not one of 'auto', 'dop"):
        scene_from_dict({"solver": {"scheme": "rk4"}})


def test_the_scene_and_the_solver_default_to_the_registrys_default():
    """One default, "auto": the scene's literal and the solver's argument are the registry's;
    the scheme is chosen at the first step (None until then)."""
    assert DEFAULT == "auto" and DEFAULT not in SCHEMES
    assert default_scene().solver.scheme == DEFAULT
    eq = tdgl.LayeringTDGL(1.0, 1.0, -1.0)
    assert SpectralSolver(eq).scheme is None
    assert SpectralSolver(eq, scheme="lawson8").scheme is SCHEMES["lawson8"]


def test_the_resource_estimate_counts_the_arrays_the_scheme_states():
    """Solver memory = (the scheme's arrays + the adapter's 4) complex grid-sized arrays."""
    base = default_scene()
    points = np.prod(base.domain.points)
    for name in scheme_names():
        scene = scene_from_dict({"solver": {"scheme": name}})
        need = resource_estimate(scene, None).parts["solver arrays"]
        assert need == (scheme_arrays(name) + 4) * 16 * points
    assert scheme_arrays("auto") == max(SCHEMES["etdrk4"].arrays, SCHEMES["lawson8"].arrays)
    # ETDRK4's 16 cached weight sets of six arrays
    assert SCHEMES["etdrk4"].arrays == 6 * 16 + 16


@pytest.mark.slow
def test_etd35_has_order_five_on_time_dependent_hybrid_terms():
    eq, state = _order_problem()
    reference = tdgl.solve(eq, state, 1.0, dt=1 / 256, hybrid_cutoff=math.inf).data
    steps = np.array([1 / 4, 1 / 8, 1 / 16])
    errors = [
        np.abs(
            tdgl.solve(eq, state, 1.0, dt=h, scheme="etd35", hybrid_cutoff=math.inf).data
            - reference
        ).max()
        for h in steps
    ]
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert order >= 4.8, (order, errors)  # measured 5.0


@pytest.mark.slow
def test_lawson8_has_order_eight_on_time_dependent_hybrid_terms():
    """Fixed steps h = 1, 1/2, 1/4 over τ = 0…4 against ETD(3,5) at h = 1/64 (a different
    scheme: its error there is below 1e-13); measured order 7.75."""
    eq, state = _order_problem()
    reference = tdgl.solve(eq, state, 4.0, dt=1 / 64, scheme="etd35", hybrid_cutoff=math.inf)
    steps = np.array([1.0, 0.5, 0.25])
    errors = [
        np.abs(
            tdgl.solve(eq, state, 4.0, dt=h, scheme="lawson8", hybrid_cutoff=math.inf).data
            - reference.data
        ).max()
        for h in steps
    ]
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert order >= 7.3, (order, errors)


def test_etd35_adaptive_meets_the_landau_solution_and_counts_its_ffts():
    sigma, beta, a0, t_end = 1 + 0.5j, -1 - 0.7j, 0.1 * np.exp(0.3j), 5.0
    eq = tdgl.LayeringTDGL(sigma, 0.2, beta)
    for name, per_step in (("etdrk4", 9), ("etd35", 13), ("lawson8", 24)):
        result, info = tdgl.solve(
            eq, field_1d(a0), t_end, tolerance=1e-10, scheme=name, ret_info=True
        )
        np.testing.assert_allclose(result.data, cubic_exact(sigma, beta, a0, t_end), rtol=1e-9)
        solver = info["solver"]
        trials = solver["steps"] + solver["steps_rejected"]
        assert solver["transforms"] == per_step * trials + 2  # + Â and N̂ of the start
        assert solver["method"] == SCHEMES[name].description


@pytest.mark.parametrize("backend", transforms.BACKENDS)
@pytest.mark.parametrize("real", [False, True])
def test_every_fft_backend_is_numpys_transform(backend, real):
    rng = np.random.default_rng(4)
    shape = (12, 10)
    x = rng.normal(size=shape) if real else rng.normal(size=shape) + 1j * rng.normal(size=shape)
    previous = transforms.use_backend(backend)
    try:
        pair = transforms.Transforms(shape, real)
        xh = pair.forward(x.copy())
        expected = np.fft.rfftn(x) if real else np.fft.fftn(x)
        np.testing.assert_allclose(xh, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
        back = pair.backward(xh.copy(), overwrite=True)
        np.testing.assert_allclose(back, x, rtol=0, atol=1e-14 * np.abs(x).max())
        assert pair.count == 2
    finally:
        transforms.use_backend(previous)
    with pytest.raises(ValueError, match="FFT backend must be one of"):
        transforms.use_backend("mkl")


def test_two_fft_threads_give_the_same_run_and_bad_counts_are_refused():
    eq = tdgl.HybridTDGL(1.0 + 0.3j, 1.0, -1.0)
    grid = pde.CartesianGrid([[0, 20.0], [0, 20.0]], [32, 32], periodic=True)
    rng = np.random.default_rng(1)
    state = pde.ScalarField(grid, 0.1 * (rng.normal(size=(32, 32)) + 1j), dtype=complex)
    one = tdgl.solve(eq, state, 2.0, fft_workers=1)
    two = tdgl.solve(eq, state, 2.0, fft_workers=2)
    np.testing.assert_allclose(two.data, one.data, rtol=0, atol=1e-12)
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match=f"fft_workers = {bad!r} must be an integer ≥ 1"):
            tdgl.solve(eq, state, 2.0, fft_workers=bad)
