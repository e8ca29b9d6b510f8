"""Every granular summary states what the hydrodynamics says beside the paper
(granular_tdgl.compare.verdict): coefficients, bifurcation (both models) and run."""

from __future__ import annotations

import pytest

from coefficients import GranularShear
from granular_tdgl.cli import main
from granular_tdgl.compare.verdict import point_line, sweep_line
from hydro import tdgl_coefficients


@pytest.mark.parametrize(("nu0", "kind"), [(0.4, "subcritical"), (0.5, "supercritical")])
def test_point_line_names_the_hydrodynamic_kind_and_the_ratio(nu0, kind):
    flow = GranularShear(e=0.99, nu0=nu0, eps=0.01)
    line = point_line(flow)
    beta = tdgl_coefficients(flow).beta
    assert f"({kind})" in line and line.count("\n") == 0
    assert f"{float(flow.amplitude('analytic').beta) / beta:.3g} × β" in line
    # the paper's β̄ is positive at both points: it calls both subcritical
    assert float(flow.amplitude("analytic").beta) > 0


def test_sweep_line_finds_where_beta_changes_sign():
    import numpy as np

    line = sweep_line("nu0", np.linspace(0.35, 0.6, 26), {"e": 0.99, "eps": 0.01})
    at = float(line.split("β changes sign at ν0 = ")[1].split(" ")[0])
    flow = GranularShear  # the sign change, checked on both sides by the reduction itself
    below = tdgl_coefficients(flow(e=0.99, nu0=at - 2e-3, eps=0.01)).beta
    above = tdgl_coefficients(flow(e=0.99, nu0=at + 2e-3, eps=0.01)).beta
    assert below > 0 > above


def test_coefficients_command_tabulates_the_hydrodynamic_route(capsys):
    assert main(["coefficients", "--route", "analytic,hydro-reduction"]) == 0
    out = capsys.readouterr().out
    header = next(line for line in out.splitlines() if line.startswith("TDGL coefficient"))
    assert "closed form" in header and "hydrodynamics" in header and "LAPACK" not in header
    row = next(line for line in out.splitlines() if line.startswith("beta_bar"))
    beta = tdgl_coefficients(GranularShear(e=0.99, nu0=0.4, eps=0.01)).beta
    assert float(row.split()[2]) == pytest.approx(beta, rel=1e-6)
    assert "hydrodynamics (its reduction" in out


def test_bad_route_is_refused(capsys):
    assert main(["coefficients", "--route", "paper"]) == 2
    assert "--route" in capsys.readouterr().err


def test_bifurcation_with_the_hydrodynamic_route_changes_the_verdict(tmp_path, capsys):
    common = ["bifurcation", "--nu0", "0.45:0.55:3", "--force"]
    assert main([*common, "--out", str(tmp_path / "a")]) == 0
    paper = capsys.readouterr().out
    reduced = ["--route", "hydro-reduction", "--out", str(tmp_path / "b"), "--no-progress"]
    assert main([*common, *reduced]) == 0
    hydro = capsys.readouterr().out
    assert "subcritical-unbounded" in paper and "supercritical" not in paper.split("hydro")[0]
    assert "supercritical" in hydro and "β (hydrodynamic)" in hydro
    assert "hydrodynamics (its reduction" in paper  # the paper's summary says it too


def test_run_summary_of_a_granular_scene_says_what_the_hydrodynamics_says():
    from granular_tdgl import problem, scene

    built = problem.build(scene.quick(scene.default_scene()))
    lines = [n for n in built.notes if n.startswith("hydrodynamics (its reduction")]
    assert len(lines) == 1 and "the paper's β̄" in lines[0]
