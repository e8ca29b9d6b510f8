"""The example scripts: the numbers each figure plots, against the coefficients package.

Each figure script's data function is run in quick mode and its numbers are checked against
independent calls of ``coefficients`` (not against stored images); the demos run in quick
mode; the README snippet runs as written and must equal the README's marked block.
"""

from __future__ import annotations

import importlib.util
import runpy
import sys
from pathlib import Path
from types import ModuleType

import matplotlib

matplotlib.use("Agg")
import numpy as np
import pytest

from coefficients import GranularShear

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
E, NU0, EPS = 0.99, 0.4, 0.01


def load(name: str) -> ModuleType:
    """Import examples/<name>.py as a module."""
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def flow() -> GranularShear:
    return GranularShear(E, NU0, EPS)


def test_fig_dispersion_numbers(flow: GranularShear, tmp_path: Path) -> None:
    mod = load("fig_dispersion")
    data = mod.dispersion_data(quick=True)
    q, qm = data["q_line"], data["q_markers"]
    np.testing.assert_allclose(data["analytic"], flow.r2 * q**2 + flow.r4 * q**4, rtol=1e-12)
    np.testing.assert_allclose(data["reduced"], flow.growth_rate(q, "reduced"), rtol=1e-12)
    np.testing.assert_allclose(data["numeric"], flow.growth_rate(qm, "numeric"), rtol=1e-12)
    assert data["q_c"] == pytest.approx(np.sqrt(-flow.r2 / (2 * flow.r4)), rel=1e-12)
    assert data["q_c"] == pytest.approx(0.0585, abs=5e-4)
    assert data["q_c_numeric"] == pytest.approx(0.0596, abs=5e-4)
    # LAPACK markers sit on the closed form near the maximum (within the q⁴ truncation)
    near = qm < 0.07
    np.testing.assert_allclose(
        data["numeric"][near], flow.growth_rate(qm[near], "analytic"), rtol=0.1
    )
    mod.plot(data, tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 0


def test_fig_beta_gamma_numbers(tmp_path: Path) -> None:
    mod = load("fig_beta_gamma")
    data = mod.beta_gamma_data(quick=True)
    nu, nu_m = data["nu_line"], data["nu_markers"]
    flows = GranularShear(E, nu, EPS), GranularShear(E, nu_m, EPS)
    for f, key in zip(flows, ("line", "markers"), strict=True):
        unstable = f.r2 > 0
        np.testing.assert_array_equal(data[f"unstable_{key}"], unstable)
        q_expected = np.where(unstable, np.sqrt(np.abs(f.r2 / (2 * f.r4))), data["q_ref"])
        np.testing.assert_allclose(data[f"q_{key}"], q_expected, rtol=1e-12)
    a = flows[0].amplitude("analytic", q=data["q_line"])
    n = flows[1].amplitude("numeric", q=data["q_markers"])
    for name in ("beta", "gamma", "d"):
        np.testing.assert_allclose(data[name], getattr(a, name), rtol=1e-12)
        np.testing.assert_allclose(data[name + "_numeric"], getattr(n, name), rtol=1e-12)
    assert data["q_ref"] == pytest.approx(float(GranularShear(E, 0.4, EPS).q_c), rel=1e-12)
    assert float(GranularShear(E, data["onset"], EPS).r2) == pytest.approx(0, abs=1e-9)
    (b0,), (g0,) = data["beta_zero"], data["gamma_zero"]
    q_ref = data["q_ref"]
    assert float(GranularShear(E, b0, EPS).amplitude(q=q_ref).beta) == pytest.approx(0, abs=1e-10)
    assert float(GranularShear(E, g0, EPS).amplitude(q=q_ref).gamma) == pytest.approx(0, abs=1e-12)
    assert b0 == pytest.approx(0.2457, abs=1e-3) and g0 == pytest.approx(0.2750, abs=1e-3)
    assert b0 < g0 < data["onset"]  # both thresholds where the layering mode is stable
    unstable = data["unstable_line"]
    assert np.all(data["beta"][unstable] > 0) and np.all(data["gamma"][unstable] > 0)
    mod.plot(data, tmp_path / "bg.png")


def test_fig_diffusion_numbers(flow: GranularShear, tmp_path: Path) -> None:
    mod = load("fig_diffusion")
    data = mod.diffusion_data(quick=True)
    analytic, numeric = flow.tdgl("analytic"), flow.tdgl("numeric")
    tau, tm = data["tau"], data["tau_markers"]
    np.testing.assert_allclose(data["d1"], analytic.d1(tau), rtol=1e-12)
    np.testing.assert_allclose(data["d2"], analytic.d2(tau), rtol=1e-12)
    np.testing.assert_allclose(data["d1_numeric"], numeric.d1(tm), rtol=1e-12)
    np.testing.assert_allclose(data["d2_numeric"], numeric.d2(tm), rtol=1e-12)
    # poles: sign changes of 1 + φ̃·φ^NL, computed here independently
    left = flow.eigenvectors(flow.q_c, "numeric").left
    for pole in data["poles"]:
        a, b = pole - 2e-4, pole + 2e-4
        den = [1 + np.stack(flow.nonlayering(t / EPS**2, flow.q_c), -1) @ left for t in (a, b)]
        assert np.sign(den[0]) != np.sign(den[1])
    assert len(data["poles"]) >= 5
    assert 0.35 < data["poles"][0] < data["poles"][-1] < 0.39
    # after the last pole d̄1 is negative to the end of the plot, and decays
    assert data["negative"][-1][0] == pytest.approx(data["poles"][-1], abs=1e-3)
    assert data["negative"][-1][1] == pytest.approx(tau[-1])
    assert data["decay"][0] < 1e-6 and data["decay"][1] < 1e-6
    mod.plot(data, tmp_path / "df.png")


def test_fig_egvectors_numbers(flow: GranularShear, tmp_path: Path) -> None:
    mod = load("fig_egvectors")
    data = mod.egvectors_data(quick=True)
    np.testing.assert_allclose(
        data["analytic"], np.real(flow.eigenvectors(data["q_line"], "analytic").right), rtol=1e-12
    )
    numeric = np.real(flow.eigenvectors(data["q_markers"], "numeric").right)
    np.testing.assert_allclose(data["numeric"], numeric, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(numeric, axis=-1), 1.0, rtol=1e-10)
    assert np.all(data["max_diff"] < 1e-3)
    mod.plot(data, tmp_path / "ev.png")


def test_layering_growth_granular_blows_up_after_linear_selection() -> None:
    mod = load("layering_growth")
    run = mod.growth_run("granular", quick=True)
    c = GranularShear(E, NU0, EPS).tdgl("analytic")
    assert run["k_max"] == pytest.approx(np.sqrt(c.sigma_c / c.d), rel=1e-12)
    assert run["blow_up"] is not None and "quintic" in run["blow_up"]["cause"]
    assert run["blow_up"]["t"] > 1e4
    # the linear phase: every envelope mode grows by e^{(σ_c − d̄k²)τ}
    i = 2
    assert np.abs(run["states"][i]).max() < 0.1 * np.sqrt(c.sigma_c / c.beta)
    a0, ai = np.fft.fft(run["states"][0]), np.fft.fft(run["states"][i])
    growing = np.abs(run["k"]) < run["k_max"]
    factor = np.exp((c.sigma_c - c.d * run["k"] ** 2) * run["times"][i])
    np.testing.assert_allclose(np.abs(ai / a0)[growing], factor[growing], rtol=1e-3)


def test_layering_growth_generic_saturates() -> None:
    mod = load("layering_growth")
    run = mod.growth_run("generic", quick=True)
    assert run["blow_up"] is None
    assert run["steady_amplitude"] == pytest.approx(1.0)
    assert np.abs(run["states"][-1]).mean() == pytest.approx(1.0, abs=0.05)


def test_shear_bands_2d_starts_at_t_safe_and_keeps_xi_structure(tmp_path: Path) -> None:
    mod = load("shear_bands_2d")
    run = mod.bands_run(quick=True)
    assert run["illposed"]["intervals"]
    assert run["t_safe"] > run["illposed"]["intervals"][0][0]
    assert run["times"][0] == pytest.approx(run["t_safe"])
    assert run["blow_up"] is not None
    # no ∂ξ term after t_safe: the bands do not become ξ-independent
    assert run["coherence"][-1] < 0.5
    assert mod.coherence(np.ones((4, 8), dtype=complex)) == pytest.approx(1.0)
    nu = mod.reconstruct(np.ones((2, 8), dtype=complex), 8.0, 0.5, 0.0, refine=2)
    np.testing.assert_allclose(nu, 2 * np.sqrt(EPS) * 0.5)
    mod.plot(run, tmp_path / "sb.png")


def test_generic_cubic_quintic_matches_steady_states() -> None:
    mod = load("generic_cubic_quintic")
    grown, small, large = mod.generic_runs(quick=True)
    for r in (grown, large):
        assert r["mean_abs"][-1] == pytest.approx(r["steady"], rel=1e-4)
    assert small["mean_abs"][-1] < 0.05  # inside the hysteresis interval A = 0 is stable
    assert grown["steady"] == pytest.approx(np.sqrt((1 + np.sqrt(3)) / 2))


def test_readme_snippet_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(EXAMPLES / "readme_snippet.py"), run_name="__main__")
    mean, steady = map(float, capsys.readouterr().out.split())
    assert mean == pytest.approx(steady, rel=1e-5)
    assert (tmp_path / "amplitude.png").exists()
