"""``granular-tdgl particles``: its tables, its summary, its refusals and its Ctrl-C."""

from __future__ import annotations

import csv
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from coefficients.closure import Closure
from granular_tdgl import cli
from granular_tdgl.grains.tables import BASE_STATE_COLUMNS, CLOSURE_COLUMNS
from particles import predict
from tests.support import ROOT

ARGS = ["particles", "--e", "0.9", "--nu0", "0.3", "--particles", "128", "--no-progress"]


def rows(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


@pytest.mark.slow
def test_tables_carry_the_interface_and_the_closures_their_predictions(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert cli.main([*ARGS, "--strain", "20", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    base = rows(out / "base_state.csv")
    assert list(base[0]) == list(BASE_STATE_COLUMNS)
    assert base[0]["uniform"] == "true", base[0]["verdict"]
    closures = rows(out / "closures.csv")
    assert list(closures[0]) == list(CLOSURE_COLUMNS)
    assert len(closures) == 8  # 4 g × 2 transports, all in range at ν0 = 0.3
    t_grains = float(base[0]["temperature"])
    for row in closures:
        p = predict(Closure(g=row["g"], transport=row["transport"]), 0.9, 0.3)
        assert float(row["temperature"]) == pytest.approx(p.temperature, rel=1e-5)
        assert float(row["temperature_ratio"]) == pytest.approx(p.temperature / t_grains, rel=1e-3)
    assert "paper's closure" in text and "nearest closure: g = " in text
    assert (out / "base_state.csv").read_text().startswith("# granular-tdgl ")
    blocks = rows(out / "blocks.csv")
    assert len(blocks) == 40 and math.isclose(float(blocks[-1]["strain"]), 20.0)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--e", "1.5"], "--e = 1.5"),
        (["--nu0", "0.9"], "--nu0 = 0.9"),
        (["--particles", "3"], "--particles = 3"),
        (["--strain", "4"], "--strain = 4"),
    ],
)
def test_bad_input_is_one_line_naming_the_option(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    base = dict(zip(ARGS[1::2], ARGS[2::2], strict=False))
    given = dict(zip(args[::2], args[1::2], strict=True))
    argv = ["particles", "--no-progress", "--out", str(tmp_path / "o")]
    for key, value in (base | given).items():
        if key.startswith("--") and key != "--no-progress":
            argv += [key, value]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not (tmp_path / "o").exists()  # refused before the output directory is made


@pytest.mark.slow
def test_ctrl_c_keeps_the_blocks_and_averages_them(tmp_path: Path) -> None:
    out = tmp_path / "out"
    command = [
        sys.executable,
        "-m",
        "granular_tdgl.cli",
        *ARGS,
        "--strain",
        "400",
        "--out",
        str(out),
    ]
    proc = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=os.environ | {"PYTHONPATH": str(ROOT)})  # fmt: skip
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        path = out / "blocks.csv"
        if path.exists() and len(rows(path)) >= 40:
            break
        time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "status: interrupted" in stdout
    kept = rows(out / "blocks.csv")
    assert len(kept) >= 40
    base = rows(out / "base_state.csv")
    assert float(base[0]["strain"]) == pytest.approx(float(kept[-1]["strain"]))
