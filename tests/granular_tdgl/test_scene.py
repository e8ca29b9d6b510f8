"""Scenes: TOML loading, validation messages naming the key, quick mode, reconstruction of ν."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

from coefficients import GranularShear
from granular_tdgl import problem, reconstruct
from granular_tdgl.scene import SceneError, default_scene, load_scene, quick, scene_from_dict
from tests.support import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def test_examples_load_and_the_default_file_is_the_builtin_scene():
    assert len(EXAMPLES) >= 6
    scenes = {path.stem: load_scene(path) for path in EXAMPLES}
    written = dataclasses.replace(scenes["default"], name="default", base=".")
    assert written == default_scene()
    assert {s.initial.kind for s in scenes.values()} >= {"noise", "plane_wave", "bump", "file"}


def test_to_dict_round_trip():
    scene = load_scene(EXAMPLES[0])
    assert scene_from_dict(scene.to_dict()) == scene


def test_quick_mode_keeps_the_spacing():
    scene = default_scene()
    small = quick(scene)
    assert small.domain.points == (32, 32)
    for L, n, Lq, nq in zip(
        scene.domain.length,
        scene.domain.points,
        small.domain.length,
        small.domain.points,
        strict=True,
    ):
        assert L / n == pytest.approx(Lq / nq)
    assert small.time.end == 2 * scene.time.interval


BAD = [
    ({"domain": {"lenght": [1.0, 2.0]}}, "domain.lenght"),
    ({"modle": {}}, "modle"),
    ({"domain": {"length": [-1.0, 2.0]}}, r"domain.length\[0\]"),
    ({"domain": {"points": [64, 0]}}, r"domain.points\[1\]"),
    ({"domain": {"points": [64.5, 128]}}, r"domain.points\[0\]"),
    ({"initial": {"amplitude": math.nan}}, "initial.amplitude"),
    ({"model": {"eps": math.inf}}, "model.eps"),
    ({"time": {"interval": -1.0}}, "time.interval"),
    ({"time": {"end": -1.0}}, "time.end"),
    ({"equation": {"kind": "hybird"}}, "equation.kind"),
    ({"model": {"nu0": 0.8}}, "model.nu0"),
    ({"initial": {"kind": "file", "path": "no-such-file.npy"}}, "initial.path"),
    ({"initial": {"kind": "file"}}, "initial.path"),
    ({"domain": {"length": [1.0]}}, "domain.length"),
]


@pytest.mark.parametrize(("table", "key"), BAD)
def test_bad_scene_names_the_key(table, key):
    with pytest.raises(SceneError, match=key):
        scene_from_dict(table)


def test_non_finite_number_in_a_toml_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[solver]\ntolerance = nan\n")
    with pytest.raises(SceneError, match=r"solver\.tolerance"):
        load_scene(path)


def test_missing_scene_file(tmp_path):
    with pytest.raises(SceneError, match="does not exist"):
        load_scene(tmp_path / "nothing.toml")


def test_grid_too_coarse_for_the_diffusion_length():
    """√(d̄/σ_c) ≈ 77 in ζ; 8 points on 20 critical wavelengths (2146) is far too coarse."""
    scene = dataclasses.replace(
        default_scene(), domain=dataclasses.replace(default_scene().domain, points=(8, 8))
    )
    with pytest.raises(SceneError, match=r"domain.points\[1\] = 8 is too coarse"):
        problem.build(scene)


def test_refuse_policy_names_the_illposed_interval():
    scene = quick(default_scene())
    scene = dataclasses.replace(
        scene, equation=dataclasses.replace(scene.equation, illposed="refuse")
    )
    with pytest.raises(SceneError, match=r"equation.illposed = 'refuse'.*d1\(τ\) < 0"):
        problem.build(scene)


@pytest.mark.parametrize("factor", [1, 3])
def test_reconstructed_area_fraction_of_a_plane_wave(paper_flow, factor):
    """ν = ν0 + 2ε^{1/2} Re(Ā ν_qc e^{i q_c ζ}) at every point, Ā = a e^{i k ζ}."""
    q_c = float(paper_flow.q_c)
    nu_q = float(np.real(paper_flow.eigenvectors(q_c, "analytic").right[0]))
    carrier = problem.Carrier(0.01, q_c, 0.4, (nu_q, 0.0, 0.0, 0.0), 1.0)
    n, length, mode, a = 48, 7 * 2 * np.pi / q_c, 3, 0.7 - 0.4j
    zeta = (np.arange(n) + 0.5) * length / n
    amplitude = a * np.exp(2j * np.pi * mode * zeta / length)
    field = reconstruct.area_fraction(amplitude, (length,), carrier, (factor,))
    fine = (np.arange(n * factor) / factor + 0.5) * length / n
    expected = 0.4 + 2 * 0.1 * np.real(
        a * np.exp(2j * np.pi * mode * fine / length) * nu_q * np.exp(1j * q_c * fine)
    )
    np.testing.assert_allclose(field.zeta, fine)
    np.testing.assert_allclose(field.nu, expected, rtol=0, atol=1e-14)


def test_validity_bound_follows_the_largest_relative_perturbation():
    flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
    built = problem.build(quick(default_scene()))
    phi = np.real(flow.eigenvectors(flow.q_c, "analytic").right)
    theta0 = float(flow.theta0)
    worst = max(
        abs(phi[0]) / 0.4,
        abs(phi[1]) / theta0**0.5,
        abs(phi[2]) / theta0**0.5,
        abs(phi[3]) / theta0,
    )
    assert built.bound[0] == pytest.approx(0.1 / (2 * 0.1 * worst))
    assert built.bound[1] == "validity bound: max|δvelocity u| is 0.1 of its base value"


def test_model_route_hydro_reduction_takes_the_hydrodynamic_coefficients():
    """model.route = "hydro-reduction": the equation carries hydro.tdgl_coefficients, not
    Table 2's."""
    from hydro import tdgl_coefficients

    data = default_scene().to_dict()
    data["model"]["route"] = "hydro-reduction"
    data["equation"]["kind"] = "layering"
    data["domain"] = {**data["domain"], "points": [128], "length": [8.0]}
    data["initial"] = {**data["initial"], "correlation": [0.0]}
    built = problem.build(scene_from_dict(data))
    hydro = tdgl_coefficients(GranularShear(e=0.99, nu0=0.4, eps=0.01))
    paper = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
    assert built.eq.beta == pytest.approx(hydro.beta, rel=1e-12)
    assert built.eq.quintic == pytest.approx(0.01 * hydro.gamma, rel=1e-12)
    assert abs(built.eq.beta) < 1e-3 * abs(paper.beta)  # β of the hydrodynamics ≪ β̄
    assert any("hydro-reduction:" in note for note in built.notes)


def test_the_sign_of_d1_is_said_once_and_the_same_everywhere(capsys):
    """The run summary, `coefficients`, README.md and docs/scenes.md give the stretches of
    negative_d1 (the one owner); the default 2D run drops its ξ-terms at its first step."""
    from granular_tdgl.cli import main
    from tdgl.core.wellposedness import negative_d1

    c = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
    sign = negative_d1(c, (0.0, 2.0e5))
    built = problem.build(default_scene())
    assert built.notes[1] == f"ξ-terms: {sign.describe()}"
    assert main(["coefficients"]) == 0
    assert f"the run's check; docs/scenes.md): {sign.describe()}\n" in capsys.readouterr().out
    (first, _), *_, (start, end) = sign.stretches
    numbers = [f"τ ∈ [{start:.4g}, {end:.4g}]", f"{len(sign.stretches) - 1} shorter stretches"]
    numbers.append(f"from τ = {first:.4g}")
    for doc in ("README.md", "docs/scenes.md"):
        text = " ".join((ROOT / doc).read_text().split())
        assert all(n in text for n in numbers), (doc, numbers)
    # the ξ-terms are dropped where the run starts: no ξ-coupling acts (said in the summary)
    assert built.options["hybrid_cutoff"] == built.t_start
    assert c.d1(built.t_start) < -sign.tolerance  # still negative there, but never acting
    assert "no coupling along ξ acts in this run" in built.notes[3]


def test_model_q_sets_the_layering_wave_number_of_a_granular_scene():
    """model.q: the coefficients at q (Table 2 at that q), the length unit 2π/q; needed at a
    stable point, where the message names model.q (not the library's q=...)."""
    data = {
        "model": {"nu0": 0.3},
        "equation": {"kind": "layering"},
        "domain": {"length": [4.0], "points": [64]},
        "time": {"end": 100.0, "interval": 50.0},
    }
    with pytest.raises(SceneError, match=r"set model\.q to evaluate") as err:
        problem.build(scene_from_dict(data))
    assert "q=..." not in str(err.value)
    data["model"]["q"] = 0.0585
    built = problem.build(scene_from_dict(data))
    expected = GranularShear(e=0.99, nu0=0.3, eps=0.01).amplitude("analytic", q=0.0585)
    assert built.eq.sigma == pytest.approx(float(expected.sigma_c), rel=1e-12)
    assert built.eq.beta == pytest.approx(float(expected.beta), rel=1e-12)
    assert built.state.grid.axes_bounds[0][1] == pytest.approx(4 * 2 * math.pi / 0.0585)
    assert "at q = model.q = 0.0585" in built.notes[0]
    for bad, needle in (
        ({"model": {"q": 0.0}}, "model.q must be > 0"),
        ({"model": {"q": "0.05"}}, "model.q must be a number"),
        ({"model": {"kind": "coefficients", "q": 0.05}, "domain": {"unit": "zeta"}}, "model.q_c"),
    ):
        with pytest.raises(SceneError, match=re.escape(needle)):
            scene_from_dict(bad)


def test_no_critical_wavenumber_error_keeps_its_reason_across_processes():
    import pickle

    from coefficients import NoCriticalWavenumberError

    with pytest.raises(NoCriticalWavenumberError) as err:
        _ = GranularShear(e=0.99, nu0=0.3, eps=0.01).q_c
    again = pickle.loads(pickle.dumps(err.value))
    assert str(again) == str(err.value) and again.reason == err.value.reason
    assert str(err.value) == f"{err.value.reason}. Coefficients at a chosen q remain available " \
        "(pass q=...)."  # fmt: skip


def test_an_illposed_refusal_gives_its_advice_in_scene_keys():
    scene = dataclasses.replace(
        quick(default_scene()),
        equation=dataclasses.replace(default_scene().equation, illposed="refuse"),
    )
    with pytest.raises(SceneError) as err:
        problem.build(scene)
    text = str(err.value)
    assert text.startswith("equation.illposed = 'refuse': the hybrid equation is ill posed: ")
    assert "set time.start ≥ 0.7995" in text and "equation.illposed = 'allow'" in text
    assert "t_range=" not in text and "allow_illposed=True" not in text
