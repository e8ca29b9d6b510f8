"""``granular-tdgl bifurcation --model hydro``: the table, the figure, the summary, bad input and
Ctrl-C (granular_tdgl.compare.diagram)."""

from __future__ import annotations

import contextlib
import csv
import io
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from scipy.optimize import brentq

from coefficients import GranularShear
from granular_tdgl import cli
from hydro import LayeringDNS
from tests.support import ROOT

BOX = LayeringDNS(GranularShear(e=0.99, nu0=0.4, eps=0.01), points=8).grid.length
COLUMNS = {"model", "branch", "nu0", "amplitude", "nu_max", "nu_min", "stable", "event"}


@pytest.fixture(scope="module")
def diagram(tmp_path_factory):
    out = tmp_path_factory.mktemp("diagram") / "d"
    args = ["bifurcation", "--model", "hydro", "--nu0", "0.35:0.38:7", "--box", str(BOX)]
    args += ["--points", "16", "--out", f"{out}/", "--no-progress"]  # DIR/: created
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = cli.main(args)
    return out, code, printed.getvalue()


def _rows(out):
    with (out / "diagram.csv").open() as handle:
        return list(csv.DictReader(handle))


def test_writes_the_table_with_the_documented_columns(diagram):
    out, code, _ = diagram
    assert code == 0 and (out / "diagram.png").stat().st_size > 0
    rows = _rows(out)
    assert COLUMNS <= set(rows[0])
    assert {r["model"] for r in rows} == {"hydro", "tdgl-paper", "tdgl-dns"}
    assert {r["stable"] for r in rows} <= {"true", "false"}
    assert {r["event"] for r in rows} <= {"", "onset", "fold", "branch_point", "hopf"}


def test_onset_and_fold_rows_tell_the_branch(diagram):
    out, *_ = diagram
    rows = [r for r in _rows(out) if r["model"] == "hydro" and r["branch"] == "m=1"]
    (onset,) = [r for r in rows if r["event"] == "onset"]
    q = 2 * np.pi / (0.01 * BOX)

    def lapack(nu0: float) -> float:
        return float(GranularShear(e=0.99, nu0=nu0, eps=0.01).growth_rate(q, "numeric"))

    assert float(onset["nu0"]) == pytest.approx(brentq(lapack, 0.35, 0.38, xtol=1e-14), abs=1e-8)
    (fold,) = [r for r in rows if r["event"] == "fold"]
    assert float(fold["nu0"]) < float(onset["nu0"])  # subcritical, with hysteresis
    after = rows[rows.index(fold) + 1 :]
    assert all(r["stable"] == "true" for r in after) and float(after[-1]["nu0"]) == 0.38
    outside = [r for r in rows if r["outside_closure"] == "true"]
    assert outside and all(float(r["nu_max"]) > 0.7 for r in outside)  # kept, and marked


def test_summary_says_both_truths(diagram):
    *_, text = diagram
    (branch,) = [line for line in text.splitlines() if "m=1 layers" in line]
    assert "subcritical" in branch and "hysteresis" in branch and "fold" in branch
    assert "paper's TDGL" in text and "reduced TDGL" in text
    assert "layering geometry" in text


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--nu0", "0.35:0.38"], "--box"),
        (["--nu0", "0.35:0.38", "--box", "1e4:2e4"], "exactly one"),
        (["--nu0", "0.35:0.38", "--box", "1"], "--box"),
        (["--nu0", "0.35:0.38", "--box", "1e4", "--points", "17"], "--points 17"),
        (["--nu0", "0.35:0.38", "--box", "1e4", "--points", "16", "--modes", "3"], "--modes"),
        (["--nu0", "0.35:0.9", "--box", "1e4"], "--nu0"),
        (["--nu0", "abc", "--box", "1e4"], "--nu0"),
        (["--sigma=-1:1:5", "--box", "1e4"], "--sigma"),
    ],
)
def test_bad_input_is_one_line_naming_the_option(args, words, tmp_path, capsys):
    code = cli.main(["bifurcation", "--model", "hydro", *args, "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert code == 2 and words in err and err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.slow
def test_ctrl_c_keeps_the_rows_computed_and_draws_them(tmp_path):
    out = tmp_path / "d"
    command = [sys.executable, "-m", "granular_tdgl.console", "bifurcation", "--model", "hydro"]
    command += ["--nu0", "0.3:0.6", "--box", str(BOX), "--points", "48", "--out", f"{out}/"]
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    process = subprocess.Popen(command, cwd=ROOT, env=env, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        table = out / "diagram.csv"
        if table.exists() and any(",m=1," in line for line in table.read_text().splitlines()):
            break
        time.sleep(0.2)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    rows = _rows(out)
    assert any(r["branch"] == "m=1" for r in rows)
    assert (out / "diagram.png").stat().st_size > 0
    assert "Traceback" not in err


def test_rows_record_route_closure_and_version_and_no_lock_file_is_left(diagram):
    """Each row names its coefficient route, the closure and the version; the title the
    version; the folder holds the two files only (the lock file is gone)."""
    from importlib.metadata import version

    out, *_ = diagram
    rows = _rows(out)
    routes = {r["model"]: r["route"] for r in rows}
    assert routes == {"hydro": "", "tdgl-paper": "analytic", "tdgl-dns": "hydro-reduction"}
    made = {(r["g"], r["transport"], r["version"]) for r in rows}
    assert made == {("henderson", "paper", version("granular-tdgl"))}
    assert sorted(p.name for p in out.iterdir()) == ["diagram.csv", "diagram.png"]


def test_spectral_tail_of_a_known_spectrum():
    """Modes a^k (k = 1 … 7) of N = 16: the last eighth below the pinned Nyquist mode (k = 6,
    7) against k = 1 is a^5; a field constant to round-off (the transverse momentum) and the
    Nyquist coefficient are not looked at."""
    from granular_tdgl.compare.diagram_checks import spectral_tail

    y = 2 * np.pi * np.arange(16) / 16
    a = 0.5
    smooth = sum(a**k * np.cos(k * y) for k in range(1, 8))
    noise = 1e-22 * np.cos(3 * y)
    z = np.concatenate([0.4 + smooth, 0.1 * smooth + np.cos(8 * y), noise, 0.5 + 0.2 * smooth])
    assert spectral_tail(z, 16) == pytest.approx(a**5, rel=1e-12)
    assert spectral_tail(np.concatenate([np.full(16, 0.4)] * 4), 16) == 0.0


def test_under_resolved_rows_are_flagged_in_table_summary_and_figure(diagram):
    """N = 16 resolves the branch near its onset only: the rows whose spectral tail exceeds
    10⁻³ are resolved = false, the others true, and the summary says so."""
    out, _, text = diagram
    rows = [r for r in _rows(out) if r["model"] == "hydro" and r["branch"] == "m=1"]
    tails = np.array([float(r["spectral_tail"]) for r in rows])
    resolved = np.array([r["resolved"] == "true" for r in rows])
    np.testing.assert_array_equal(resolved, tails <= 1e-3)
    assert resolved[:3].all() and not resolved[-1]  # small amplitudes fine, large ones not
    (branch,) = [line for line in text.splitlines() if "m=1 layers" in line]
    assert "under-resolved" in branch and "raise --points" in branch
    for r in _rows(out):
        low, high = float(r["nu_min"]), float(r["nu_max"])
        assert r["unphysical"] == str(low < 0 or high > np.pi / (2 * np.sqrt(3))).lower()


def test_a_tdgl_amplitude_beyond_the_packing_is_unphysical():
    """|Ā| = 2·10⁴ puts ν0 − 2√ε|Ā||ν_q| far below 0: the row says unphysical."""
    from granular_tdgl.compare.diagram import _tdgl_row
    from granular_tdgl.compare.diagram_request import request_from

    request = request_from({"nu0": (0.35, 0.38, 5), "e": 0.99, "eps": 0.01, "box": BOX}, 16, None)
    small, huge = (_tdgl_row(request, 1, "tdgl-dns", 0.37, "node", s2, True, 0.5)
                   for s2 in (1.0, 4e8))  # fmt: skip
    assert 0.37 - 2 * 0.1 * 2e4 * 0.5 == pytest.approx(huge["nu_min"])
    assert (small["unphysical"], huge["unphysical"]) == ("false", "true")


@pytest.mark.slow
def test_spurious_hopf_points_of_a_coarse_grid_are_flagged(tmp_path):
    """N = 8 finds Hopf points on the m = 1 branch (N = 64 has none): each is under-resolved,
    and the summary says that it is not a result."""
    out = tmp_path / "d"
    args = ["bifurcation", "--model", "hydro", "--nu0", "0.3:0.6", "--box", str(BOX)]
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = cli.main([*args, "--points", "8", "--out", f"{out}/", "--no-progress"])
    assert code == 0
    hopf = [r for r in _rows(out) if r["event"] == "hopf"]
    assert hopf and all(r["resolved"] == "false" for r in hopf)
    assert (
        "hopf ν0 = " in printed.getvalue()
        and "(under-resolved: not a result)" in printed.getvalue()
    )
