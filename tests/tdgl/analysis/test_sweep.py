"""Bifurcation sweeps (tdgl.analysis.sweep): classes, onset, folds, map, memory, layering."""

from __future__ import annotations

import ast
import inspect
import os
import subprocess
import sys
import textwrap
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from coefficients import GranularShear, NoCriticalWavenumberError
from foundation.memory import check_memory
from tdgl.analysis import plot, report, roots, table
from tdgl.analysis import sweep as sweeps
from tdgl.analysis.classification import classification_map
from tdgl.analysis.steady import classify
from tdgl.analysis.sweep import generic_sweep, granular_sweep

from .conftest import NU0


def test_granular_classes_match_pointwise_coefficients(nu_sweep):
    assert set(nu_sweep.classes) == {"trivial-stable", "subcritical-unbounded"}
    for i in range(0, NU0.size, 7):
        flow = GranularShear(e=0.99, nu0=NU0[i], eps=0.01)
        if bool(flow.layering_unstable):
            c = flow.amplitude("analytic")
            expected = classify(float(c.sigma_c), float(c.beta), float(c.gamma), 0.01)
            assert nu_sweep.q_c[i] == pytest.approx(float(flow.q_c), rel=1e-12)
            assert nu_sweep.beta[i] == pytest.approx(float(c.beta), rel=1e-12)
            assert nu_sweep.gamma[i] == pytest.approx(float(c.gamma), rel=1e-12)
        else:
            with pytest.raises(NoCriticalWavenumberError):
                _ = flow.q_c
            expected = "trivial-stable"
            assert np.isnan(nu_sweep.sigma_c[i]) and np.isnan(nu_sweep.beta[i])
        assert nu_sweep.classes[i] == expected


def test_onset_where_pointwise_q_c_appears(nu_sweep):
    (onset,) = nu_sweep.onset()
    assert 0.3 < onset < 0.36
    below = GranularShear(e=0.99, nu0=onset - 1e-7, eps=0.01)
    above = GranularShear(e=0.99, nu0=onset + 1e-7, eps=0.01)
    with pytest.raises(NoCriticalWavenumberError):
        _ = below.q_c
    assert float(above.q_c) > 0 and float(above.sigma_c) > 0
    np.testing.assert_array_equal(nu_sweep.unstable, NU0 > onset)
    (trivial, a, b), (unbounded, c, d) = nu_sweep.class_intervals()
    assert (trivial, unbounded) == ("trivial-stable", "subcritical-unbounded")
    assert b < onset < c and a == NU0[0] and d == NU0[-1]


def test_map_has_onset_line_and_all_classes():
    cmap = classification_map(np.linspace(0.05, 1.0, 12), np.linspace(0.2, 0.4, 41), eps=0.01)
    assert set(np.unique(cmap.classes)) >= {"trivial-stable", "subcritical-unbounded"}
    assert cmap.onset_line.shape[0] >= 12
    for e, nu in cmap.onset_line[:: max(1, len(cmap.onset_line) // 5)]:
        r2 = GranularShear(e=e, nu0=[nu - 3e-3, nu + 3e-3], eps=0.01).r2
        assert r2[0] < 0 < r2[1] or r2[0] > 0 > r2[1]


@pytest.mark.parametrize(("beta", "gamma", "eps"), [(1.0, -1.0, 1.0), (0.3, -2.0, 0.05)])
def test_generic_fold_at_beta2_over_4_eps_gamma(beta, gamma, eps):
    fold = beta**2 / (4 * eps * gamma)
    sigma = np.linspace(2 * fold, -fold, 301)
    sweep = generic_sweep(sigma, beta, gamma, eps)
    (f,) = sweep.folds
    assert f.x == pytest.approx(fold, rel=1e-14)
    assert f.amplitude2 == pytest.approx(-beta / (2 * eps * gamma), rel=1e-14)
    assert sweep.hysteresis == pytest.approx((fold, 0.0))
    node, saddle = sweep.amplitude2[:, 1], sweep.amplitude2[:, 2]
    below, inside = sigma < fold, (sigma > fold) & (sigma < 0)
    assert np.all(np.isnan(node[below])) and np.all(np.isnan(saddle[below]))
    assert np.all(sweep.stable[inside, 1]) and not np.any(sweep.stable[inside, 2])
    np.testing.assert_array_equal(sweep.bistable, inside)
    assert np.all(sweep.classes[below] == "trivial-stable")
    assert np.all(sweep.classes[sigma > fold] == "subcritical-saturated")
    _, message = plot.plot_sweep(sweep)
    assert message is None


def _imported_top_level_names(source: str) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def test_modules_and_handler_do_not_import_pde():
    from granular_tdgl.commands import bifurcation

    for source in (
        *(inspect.getsource(m) for m in (sweeps, roots, table, report, plot)),
        inspect.getsource(bifurcation),
    ):
        assert "pde" not in _imported_top_level_names(textwrap.dedent(source))


@pytest.mark.slow
def test_memory_estimate_bounds_the_measured_peak(tmp_path):
    """tracemalloc sees numpy's buffers: the estimate must cover sweep + CSV + figure."""
    from tdgl.analysis import plot, table

    n = 10_000
    values = np.linspace(0.1, 0.6, n)
    tracemalloc.start()
    try:
        result = granular_sweep("nu0", values, e=0.99, eps=0.01)
        table.write_csv(result, tmp_path / "m.csv")
        plot.plot_sweep(result, tmp_path / "m.png")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak <= sweeps.memory_estimate(n) <= 2 * peak
    assert sweeps.memory_estimate(2 * n) == 2 * sweeps.memory_estimate(n)


def test_memory_limit_is_half_of_available():
    available = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    assert 0.4 * available < sweeps.memory_limit() < 0.6 * available
    assert sweeps.memory_limit(0.25) < sweeps.memory_limit()


def test_check_memory_names_everything():
    check_memory("--nu0 COUNT", 10, 10 * 2**20, 20 * 2**20)  # fits: silent
    with pytest.raises(ValueError, match=r"--nu0 COUNT = 30: needs about 30 MiB.*limit of 20 MiB"):
        check_memory("--nu0 COUNT", 30, 30 * 2**20, 20 * 2**20)


def test_analysis_imports_nothing_from_app_and_stays_cheap():
    root = Path(sweeps.__file__).parent
    for path in root.glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                module = "." * node.level + (node.module or "")
                assert not module.startswith(("granular_tdgl", "..app")), path.name
            elif isinstance(node, ast.Import):
                assert not any(a.name.startswith("granular_tdgl") for a in node.names), path.name
    code = (
        "import sys; import tdgl.analysis.steady, tdgl.analysis.sweep, tdgl.analysis.table, "
        "tdgl.analysis.report, tdgl.analysis.plot, tdgl.analysis.continuation; "
        "print(sorted({'matplotlib', 'pde', 'numba'} & set(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
