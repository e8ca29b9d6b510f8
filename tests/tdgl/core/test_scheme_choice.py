"""``scheme="auto"``: the rule on problems whose stiffness is known in closed form, and that the
choice runs exactly the scheme chosen.

The largest linear rate of the Fourier operator is known analytically: |σ − d k²| at the
Nyquist wave number k = πn/L for spectral symbols, |σ − 4d/Δ²| for py-pde's stencil; the rule
is checked on those numbers, never on timings (the measurements behind its constants are
benchmarks/method_choice.py's).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pde
import pytest

import tdgl
from granular_tdgl import run
from granular_tdgl.scene import default_scene
from tdgl.core.spectral import SpectralProblem
from tdgl.core.stepping.choice import (
    LOOSE_TOLERANCE,
    STIFF_RATIO,
    coupled,
    decide,
    linear_max,
    nonlinear_rate,
    stiff_ratio_bound,
)

SIGMA, D, BETA = 1 + 0.3j, 1.0, -1 + 0.6j
"""A complex (Benjamin–Feir stable) layering equation."""


def _state(n: int, length: float, amplitude: float = 0.1) -> pde.ScalarField:
    grid = pde.CartesianGrid([[0, length]], [n], periodic=True)
    z = grid.axes_coords[0]
    data = amplitude * (np.exp(2j * np.pi * z / length) + 0.5 * np.cos(6 * np.pi * z / length))
    return pde.ScalarField(grid, data, dtype=complex)


@pytest.mark.parametrize("symbols", ["spectral", "stencil"])
def test_the_largest_linear_rate_is_the_nyquist_modes(symbols):
    n, length = 64, 32.0
    dz = length / n
    k2 = (math.pi / dz) ** 2 if symbols == "spectral" else 4 / dz**2
    eq = tdgl.LayeringTDGL(SIGMA, D, BETA)
    problem = SpectralProblem(eq, (n,), (dz,), symbols)
    assert linear_max(problem, 0.0) == pytest.approx(abs(SIGMA - D * k2), rel=1e-12)
    d1, d2 = 0.8, 0.3  # 2D, constant ξ-terms: the corner mode (Nyquist on both axes)
    eq2 = tdgl.HybridTDGL(SIGMA, D, BETA, d1=lambda t: d1, d2=lambda t: d2)
    p2 = SpectralProblem(eq2, (n, n), (dz, dz), symbols)
    s_xz = 0.0  # the odd first-derivative symbol vanishes at Nyquist in both kinds
    corner = abs(SIGMA - (D + d1) * k2 + d2 * s_xz)
    assert linear_max(p2, 0.0) >= corner * (1 - 1e-12)
    assert linear_max(p2, 0.0) <= abs(SIGMA) + (D + d1 + d2) * k2


def test_the_rule_on_known_stiffness_classes():
    rate = nonlinear_rate(SIGMA, BETA, 0.0, 0.1)
    assert rate == pytest.approx(abs(SIGMA) + abs(BETA) * 0.01)
    mild, stiff = 10 * rate, 1e4 * rate  # S = 10 and S = 10⁴
    assert decide(mild, rate, 1e-6, coupled=True, real_coefficients=False).scheme == "lawson8"
    assert decide(mild, rate, 1e-6, coupled=False, real_coefficients=False).scheme == "lawson8"
    assert decide(stiff, rate, 1e-6, coupled=True, real_coefficients=False).scheme == "etdrk4"
    # a loose tolerance, uncoupled rows with real coefficients and fixed steps: ETDRK4
    # whatever S
    assert decide(mild, rate, 1e-4, coupled=True, real_coefficients=False).scheme == "etdrk4"
    assert decide(mild, rate, 1e-6, coupled=False, real_coefficients=True).scheme == "etdrk4"
    assert decide(mild, rate, 1e-6, True, False, adaptive=False).scheme == "etdrk4"
    # the bound: 300 at 1e-6, growing as tol^(-1/8); both sides of it at 1e-8
    assert stiff_ratio_bound(1e-6) == pytest.approx(STIFF_RATIO)
    bound = stiff_ratio_bound(1e-8)
    assert bound == pytest.approx(STIFF_RATIO * 100**0.125)
    assert decide(0.99 * bound * rate, rate, 1e-8, True, False).scheme == "lawson8"
    assert decide(1.01 * bound * rate, rate, 1e-8, True, False).scheme == "etdrk4"
    assert decide(mild, rate, LOOSE_TOLERANCE, True, False).scheme == "lawson8"
    choice = decide(stiff, rate, 1e-6, True, False)
    assert choice.stiffness == pytest.approx(1e4)
    assert "stiff: S = max|L̂|/ν" in choice.reason and "> 300" in choice.reason


@pytest.mark.parametrize(("n", "expected"), [(64, "lawson8"), (1024, "etdrk4")])
def test_auto_runs_the_scheme_it_chose_to_round_off(n, expected):
    """L = 32: S = |σ − d(πn/L)²|/ν ≈ 35 at 64 points (mildly stiff), ≈ 9000 at 1024."""
    length, a = 32.0, 0.1
    state = _state(n, length, a)
    eq = tdgl.LayeringTDGL(SIGMA, D, BETA)
    expected_s = abs(SIGMA - D * (math.pi * n / length) ** 2) / nonlinear_rate(
        SIGMA, BETA, 0.0, np.abs(state.data).max()
    )
    options = {"tolerance": 1e-6, "symbols": "spectral", "ret_info": True}
    auto, info = tdgl.solve(eq, state, 1.0, **options)
    fixed, fixed_info = tdgl.solve(eq, state, 1.0, scheme=expected, **options)
    solver = info["solver"]
    assert solver["scheme"] == expected
    assert solver["method"] == fixed_info["solver"]["method"]
    assert f"= {expected_s:.3g}" in solver["scheme_choice"]
    assert solver["steps"] == fixed_info["solver"]["steps"]
    np.testing.assert_allclose(auto.data, fixed.data, rtol=0, atol=1e-14)


def test_the_run_summary_says_what_auto_chose(tmp_path):
    base = default_scene()
    scene = dataclasses.replace(base, time=dataclasses.replace(base.time, end=2.0e3))
    assert scene.solver.scheme == "auto"
    result = run.run(scene, out=tmp_path, progress=False, plots=False)
    text = run.summary(result)
    assert result.scheme == "etdrk4" and "ETDRK4 steps" in text
    lines = [line for line in text.splitlines() if line.strip().startswith("scheme auto: ")]
    assert len(lines) == 1 and "ETDRK4 (rows on their own (no ξ-terms act), real" in lines[0]


def test_the_rows_are_coupled_only_where_the_xi_terms_act():
    shape, spacing = (8, 16), (0.5, 0.5)
    alone = SpectralProblem(tdgl.HybridTDGL(SIGMA, D, BETA), shape, spacing, "spectral")
    assert not coupled(alone, 0.0, math.inf)
    eq = tdgl.HybridTDGL(SIGMA, D, BETA, d1=lambda t: 0.8 + 0 * t, d2=lambda t: 0.3 + 0 * t)
    acting = SpectralProblem(eq, shape, spacing, "spectral")
    assert coupled(acting, 0.0, 1.0) and not coupled(acting, 1.0, 1.0)
    acting.fold_constant_hybrid(0.8, 0.3)
    assert coupled(acting, 0.0, math.inf)
    assert not coupled(
        SpectralProblem(tdgl.LayeringTDGL(SIGMA, D, BETA), (16,), (0.5,), "spectral"),
        0.0,
        math.inf,
    )
