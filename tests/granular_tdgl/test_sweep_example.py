"""The example sweep (examples/sweep_layering_nu0.*): its file, its ODE prediction, its plot."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from coefficients import GranularShear
from granular_tdgl import sweep_table
from granular_tdgl.sweep_point import run_point
from granular_tdgl.sweep_schema import load_sweep
from tests.support import ROOT

EXAMPLES = ROOT / "examples"


def example() -> ModuleType:
    """examples/sweep_layering_nu0.py as a module."""
    spec = importlib.util.spec_from_file_location(
        "sweep_example", EXAMPLES / "sweep_layering_nu0.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_the_example_sweep_maps_the_layering_run_over_nu0_and_four_seeds() -> None:
    spec = load_sweep(EXAMPLES / "sweeps" / "layering_nu0.toml")
    nu = spec.axes["model.nu0"]
    assert (nu[0], nu[-1]) == (0.34, 0.6)
    assert spec.axes["initial.seed"] == [0, 1, 2, 3]
    assert (spec.base.model.e, spec.base.model.eps) == (0.99, 0.01)
    assert spec.base.equation.kind == "layering"
    assert spec.size == len(nu) * 2 * 4


@pytest.mark.parametrize("nu0", [0.4, 0.55])
def test_the_homogeneous_prediction_equals_integrating_the_ode(nu0: float) -> None:
    c = GranularShear(e=0.99, nu0=nu0, eps=0.01).tdgl("analytic")
    sigma, beta, quintic = (float(np.real(v)) for v in (c.sigma_c, c.beta, 0.01 * c.gamma))

    def hit(t: float, a: np.ndarray) -> float:
        return a[0] - 0.5

    hit.terminal = True
    ode = solve_ivp(
        lambda t, a: sigma * a + beta * a**3 + quintic * a**5, (0.0, 1e7), [1e-3],
        events=hit, rtol=1e-10, atol=1e-14,
    )  # fmt: skip
    expected = ode.t_events[0][0]
    assert example().homogeneous_time(nu0, 1e-3, 0.5, 0.99, 0.01) == pytest.approx(expected, 1e-6)


@pytest.mark.slow
def test_the_example_figure_is_drawn_from_a_table(tmp_path: Path) -> None:
    spec = load_sweep(EXAMPLES / "sweeps" / "layering_nu0.toml")
    names = sweep_table.columns(spec)
    for point in spec.points():
        if point.values["model.nu0"] in (0.56, 0.6) and point.values["initial.seed"] < 2:
            results = run_point(spec.scene_data(point), "summary", str(tmp_path / "p"))
            row = {"index": point.index, **point.values, **results}
            sweep_table.append(tmp_path / sweep_table.FILENAME, names, [row])
    example().main(tmp_path, tmp_path / "figure.png")
    assert (tmp_path / "figure.png").stat().st_size > 10_000
    # as a script with DIR only, from another working directory: the figure goes into DIR
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    script = EXAMPLES / "sweep_layering_nu0.py"
    env = {**os.environ, "PYTHONPATH": str(EXAMPLES.parent)}
    command = [sys.executable, str(script), str(tmp_path)]
    subprocess.run(command, cwd=elsewhere, check=True, capture_output=True, env=env)
    assert (tmp_path / "sweep_layering_nu0.png").stat().st_size > 10_000
    assert not list(elsewhere.iterdir())
