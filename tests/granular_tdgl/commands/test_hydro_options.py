"""``bifurcation --model hydro``: a box too short for its grid is refused naming --box (the
library would name the wave number it makes of it)."""

from __future__ import annotations

import math

import pytest

from coefficients.domain import check_wavenumber
from granular_tdgl import cli


@pytest.mark.parametrize(("box", "points"), [("10", 64), ("62", 64), ("30:100", 64), ("13", 16)])
def test_a_box_too_short_for_its_modes_names_box_and_points(box, points, tmp_path, capsys):
    shortest = float(box.split(":")[0])
    eps, m = 0.01, points // 2 - 1  # the finest mode of the uniform state's spectrum
    with pytest.raises(ValueError, match="outside the valid range"):  # what the library says
        check_wavenumber("q", 2 * math.pi * m / (eps * shortest), eps)
    check_wavenumber("q", 2 * math.pi * m / (eps * (points - 2 + 0.5)), eps)  # just longer: fine
    fixed = [] if ":" in box else ["--nu0", "0.35:0.38"]  # exactly one range
    args = [*fixed, "--box", box, "--points", str(points)]
    code = cli.main(["bifurcation", "--model", "hydro", *args, "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert f"--box {box}" in err and f"--points {points}" in err and "q = " not in err, err
    assert f"exceed {points - 2}" in err
    assert not (tmp_path / "x").exists()
