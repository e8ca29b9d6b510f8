"""The hydro-check command (granular_tdgl/compare/check.py) and its uniform-TDGL integrator."""

from __future__ import annotations

import re

import numpy as np
import pytest

from coefficients import GranularShear
from granular_tdgl.cli import build_parser
from granular_tdgl.compare.check import main, uniform_tdgl


def test_cubic_blow_up_time_is_the_closed_form():
    sigma, beta, a0 = 1e-4, 3e-3, 0.01
    run = uniform_tdgl("cubic", sigma, beta, 0.0, a0, 1e6)
    exact = np.log(1.0 + sigma / (beta * a0 * a0)) / (2.0 * sigma)
    assert abs(run.blow_up / exact - 1.0) < 1e-8
    assert run.amplitude[-1] > 100 * a0


def test_negative_beta_saturates_at_the_steady_amplitude():
    sigma, beta = 4e-4, -2.6e-7
    run = uniform_tdgl("supercritical", sigma, beta, 0.0, 0.01, 1e5)
    assert not np.isfinite(run.blow_up)
    assert abs(run.amplitude[-1] / np.sqrt(-sigma / beta) - 1.0) < 1e-6


def test_command_writes_the_table_and_figures(tmp_path):
    args = build_parser().parse_args(
        ["hydro-check", "--nu0", "0.5", "--points", "16", "--amplitude", "0.05", "--out",
         str(tmp_path)]
    )  # fmt: skip
    assert main(args) == 0
    table = (tmp_path / "table.md").read_text()
    flow = GranularShear(e=0.99, nu0=0.5, eps=0.01)
    assert f"{float(flow.growth_rate(flow.q_c, 'numeric')):.6e}" in table
    assert f"{float(flow.amplitude('analytic').beta):.6e}" in table
    assert "nu_max" in table  # the run stopped at the top of g's range
    assert "D_chi = eps^2 = 0.0001 (the paper's limit 1-e^2 = eps^2), not 1-e^2 = 0.0199" in table
    phi = np.real(flow.eigenvectors(flow.q_c, "analytic").right)
    scales = (0.5, float(flow.theta0) ** 0.5, float(flow.theta0) ** 0.5, float(flow.theta0))
    worst = max(abs(v) / s for v, s in zip(phi, scales, strict=True))
    validity = [r for r in table.splitlines() if r.startswith("| validity bound")]
    departure = [r for r in table.splitlines() if r.startswith("| nonlinear departure")]
    assert len(validity) == len(departure) == 1 and "weak nonlinearity" not in table
    assert f"\\|Ā\\| = {0.1 / (2 * 0.1 * worst):.4g};" in validity[0]
    assert "growth rate 10 % off σ" in departure[0]
    for name in ("amplitude.png", "growth.png", "profiles.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_progress_follows_the_dns_and_ends_full_saying_why(tmp_path, capsys):
    args = build_parser().parse_args(
        ["hydro-check", "--nu0", "0.5", "--points", "16", "--amplitude", "0.05", "--out",
         str(tmp_path)]
    )  # fmt: skip
    assert main(args) == 0
    frames = capsys.readouterr().err.split("\r")
    assert any("DNS, N = 16" in f and "%|" in f for f in frames)  # the DNS in τ
    taus = [float(f.split("| τ ")[1].split("/")[0]) for f in frames if "| τ " in f]
    assert taus == sorted(taus)
    table = (tmp_path / "table.md").read_text()
    end = float(re.search(r"\| DNS end \| τ, .* \| ([-+.e0-9]+), ", table).group(1))
    last = frames[-1]
    assert "hydro-check, DNS stopped at ν_max = 0.7 (top of g's range)" in last
    assert "100%" in last and f"τ {end:.4g}/{end:.4g}" in last and "figures" in last


def test_no_progress_writes_nothing_on_stderr(tmp_path, capsys):
    args = build_parser().parse_args(
        ["hydro-check", "--nu0", "0.5", "--points", "16", "--amplitude", "0.05",
         "--no-progress", "--out", str(tmp_path)]
    )  # fmt: skip
    assert main(args) == 0
    assert capsys.readouterr().err == ""


def test_sizes_and_wave_numbers_are_refused_before_out_is_made(tmp_path):
    for argv, needle in [
        (["--points", "1000000000"], "--points = 1000000000: needs about"),
        (["--q", "1e9"], "--q = 1000000000.0 is outside the valid range [1e-06, π/ε"),
        (["--points", "7"], "--points 7"),
        (
            ["--nu-max", "2"],
            "--nu-max 2.0 is not an area fraction the DNS can reach: at most 0.9069",
        ),
        (["--nu-max", "nan"], "--nu-max nan is not an area fraction"),
        (["--g", "torquato", "--nu-max", "0.85"], "at most 0.82 (where g = torquato diverges"),
    ]:
        args = build_parser().parse_args(["hydro-check", *argv, "--out", str(tmp_path / "o")])
        with pytest.raises(ValueError, match=re.escape(needle)):
            main(args)
        assert not (tmp_path / "o").exists()


def test_a_refusal_of_the_library_names_the_flag(tmp_path):
    """hydro's messages name its parameters (tau_end = …); the command names its flags."""
    for flags, needle in (
        (["--tau-end", "-5"], "--tau-end -5.0 must be a finite number > 0"),
        (["--points", "9"], "--points 9 must be even"),
        (["--nu-max", "0.3"], "--nu-max 0.3 must exceed nu0 = 0.4"),
    ):
        args = build_parser().parse_args(["hydro-check", *flags, "--out", str(tmp_path)])
        with pytest.raises(ValueError) as err:
            main(args)
        assert str(err.value) == needle
