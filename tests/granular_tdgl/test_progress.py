"""The progress bar of ``run`` (granular_tdgl/progress.py): compiling is said and left out of the
estimate, and a run that stops at the validity bound ends its bar full, saying so."""

from __future__ import annotations

import io
import time

import numba
import numpy as np
import pytest

from granular_tdgl import progress, run
from tests.granular_tdgl.test_run import breakdown_scene


def test_a_compilation_is_shown_and_left_out_of_the_elapsed_time():
    out = io.StringIO()
    bar = progress.run_bar("scene", 0.0, 10.0, 0.0, True, file=out)

    @numba.njit  # not cached: compiled in this call
    def kernel(x):
        return np.sum(np.sin(x) ** 2)

    started = bar.start_t
    with progress.compile_status(bar, "scene") as compiling:
        begun = time.perf_counter()
        kernel(np.ones(3))
        spent = time.perf_counter() - begun
        shown = out.getvalue()
        bar.update(5.0)
        compiling.settle()
    assert f"scene: {progress.COMPILING}" in shown
    assert 0.5 * spent < compiling.seconds <= spent
    assert bar.start_t - started == pytest.approx(compiling.seconds)  # elapsed excludes it
    assert bar.desc.startswith("scene") and progress.COMPILING not in bar.desc
    assert f"compiled in {compiling.seconds:.1f} s" in out.getvalue().split("\r")[-1]
    bar.close()


def test_no_compilation_leaves_the_bar_alone():
    out = io.StringIO()
    bar = progress.run_bar("scene", 0.0, 10.0, 0.0, True, file=out)
    with progress.compile_status(bar, "scene") as compiling:
        bar.update(10.0)
        compiling.settle()
    bar.close()
    assert compiling.seconds == 0
    assert out.getvalue().split("\r")[-1].startswith("scene: 100%")
    assert "compil" not in out.getvalue()


def test_a_stop_at_the_validity_bound_ends_the_bar_full_saying_so(tmp_path, capsys):
    result = run.run(breakdown_scene(), out=tmp_path, progress=True, plots=False)
    assert result.status == "stopped"
    last = capsys.readouterr().err.split("\r")[-1]
    bound, tau = result.problem.bound[0], result.breakdown["tau"]
    span = tau - result.problem.t_start
    assert f"stopped at the validity bound max|Ā| = {bound:.4g} (τ = {tau:.4g})" in last
    assert "100%" in last and f"τ {span:.4g}/{span:.4g}" in last
