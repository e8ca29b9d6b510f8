"""The closure through the command line and the scenes: --g, --transport, model.g,
model.transport, the ranges they set, and the summaries that name them."""

from __future__ import annotations

import re

import pytest

from coefficients import Closure, GranularShear, garzo_dufty
from granular_tdgl import cli
from granular_tdgl.compare.diagram_request import request_from
from granular_tdgl.scene import SceneError, parameter_point, scene_from_dict
from granular_tdgl.sweep_schema import SweepError, sweep_from_dict


def test_coefficients_names_the_closure_and_uses_it(capsys):
    args = ["coefficients", "--g", "luding", "--transport", "garzo-dufty", "--nu0", "0.8"]
    assert cli.main([*args, "--route", "analytic"]) == 0
    out = capsys.readouterr().out
    assert "closure                              g = luding, transport = garzo-dufty" in out
    flow = GranularShear(0.99, 0.8, 0.01, g="luding", transport="garzo-dufty")
    # Garzó–Dufty's θ0 balances η* against its own cooling χ0*, not eq:theta0's form
    gd = garzo_dufty.eta_star(0.8, 0.99, flow.closure.g_function) / (
        2.0 * garzo_dufty.chi0_star(0.8, 0.99, flow.closure.g_function)
    )
    row = "theta0 (eta*/(2 chi0*), Garzo-Dufty, 1-e^2 = eps^2)"
    assert re.search(rf"{re.escape(row)} +{float(gd):.6g}\n", out)
    assert cli.main(["coefficients", "--route", "analytic"]) == 0
    out = capsys.readouterr().out
    assert "g = henderson, transport = paper" in out
    assert "theta0 (eq:theta0, 1-e^2 = eps^2)" in out


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--g", "carnahan"], "--g 'carnahan': give one of henderson, scaled-particle, torquato"),
        (["--transport", "lun"], "--transport 'lun': give one of paper, garzo-dufty"),
        (["--kappa", "appendix", "--transport", "garzo-dufty"], "--kappa appendix: applies to"),
        (["--nu0", "0.8"], "nu0 = 0.8 is outside the valid range [1e-12, 0.7) (the range of g"),
        (["--nu0", "0.83", "--g", "torquato"], "0.82) (the range of g = torquato)"),
    ],
)
def test_coefficients_refuses_in_one_line(args, words, capsys):
    assert cli.main(["coefficients", *args]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1


def test_bifurcation_sweeps_the_closure_range(tmp_path, capsys):
    out = str(tmp_path / "d") + "/"
    code = cli.main(["bifurcation", "--nu0", "0.35:0.85:6", "--g", "luding", "--out", out])
    assert code == 0
    text = capsys.readouterr().out
    assert "(g = luding, transport = paper)" in text
    assert cli.main(["bifurcation", "--nu0", "0.35:0.85:6", "--out", out, "--force"]) == 2
    assert "0.85 is out of range (nu0 must lie in [1e-12, 0.7) for g = henderson)" in (
        capsys.readouterr().err
    )
    code = cli.main(
        ["bifurcation", "--sigma=-1:1:5", "--beta", "1", "--g", "luding", "--out", out, "--force"]
    )
    assert code == 2
    assert "--g and --transport belong to the granular model" in capsys.readouterr().err


def test_hydro_request_carries_the_closure():
    closure = Closure("torquato", "garzo-dufty")
    values = {"nu0": (0.3, 0.8, 5), "e": 0.99, "eps": 0.01, "box": 1e4}
    request = request_from(values, 16, None, closure)
    assert request.setting.closure == closure
    assert request.setting.dns().closure == closure


def test_scene_model_closure():
    scene = scene_from_dict({"model": {"g": "torquato", "transport": "garzo-dufty", "nu0": 0.75}})
    assert scene.model.closure == Closure("torquato", "garzo-dufty")
    assert "(g = torquato, transport = garzo-dufty)" in parameter_point(scene)
    assert "(g = henderson, transport = paper)" in parameter_point(scene_from_dict({}))
    for data, words in (
        ({"model": {"g": "carnahan"}}, "model.g = 'carnahan' is not one of 'henderson'"),
        ({"model": {"transport": "lun"}}, "model.transport = 'lun' is not one of 'paper'"),
        ({"model": {"nu0": 0.75}}, "model.nu0 must lie in [1e-12, 0.7) for the granular model"),
        ({"model": {"nu0": 0.85, "g": "torquato"}}, "0.82) for the granular model with model.g"),
        ({"model": {"kind": "coefficients", "g": "luding"}}, "apply to the granular model"),
    ):
        with pytest.raises(SceneError, match=re.escape(words)):
            scene_from_dict(data)


def test_closure_is_a_sweep_axis(tmp_path):
    axes = {"model.g": ["henderson", "luding"], "model.nu0": [0.4, 0.5]}
    sweep = sweep_from_dict({"scene": {}, "axes": axes}, tmp_path)
    assert sweep.axes["model.g"] == ["henderson", "luding"]
    with pytest.raises(SweepError, match=r"model\.g = 'x' is not one of"):
        sweep_from_dict({"scene": {}, "axes": {"model.g": ["x"]}}, tmp_path)


def test_run_uses_the_scene_closure():
    from granular_tdgl.problem import build

    scene = scene_from_dict(
        {
            "model": {"g": "luding", "transport": "garzo-dufty", "nu0": 0.8},
            "equation": {"kind": "layering"},
            "domain": {"length": [4.0], "points": [32]},
        }
    )
    problem = build(scene)
    c = GranularShear(0.99, 0.8, 0.01, g="luding", transport="garzo-dufty").tdgl("analytic")
    assert problem.eq.sigma == pytest.approx(c.sigma_c, rel=1e-12)
    assert problem.eq.beta == pytest.approx(c.beta, rel=1e-12)
    assert any("closure: g = luding, transport = garzo-dufty" in n for n in problem.notes)
