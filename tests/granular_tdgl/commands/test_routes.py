"""The coefficient route option, ``--route`` (granular_tdgl.commands.routes): the old spellings
``--method`` and ``dns`` print one notice line each and change nothing else."""

from __future__ import annotations

import pytest

from granular_tdgl.cli import build_parser, main

NOTICE = "granular-tdgl: notice: '--method' is now '--route'\n"
DNS = "granular-tdgl: notice: '--route dns' is now '--route hydro-reduction'\n"


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    printed = capsys.readouterr()
    return code, printed.out, printed.err


@pytest.mark.parametrize(
    ("old", "new", "notices"),
    [
        (["--method", "analytic"], ["--route", "analytic"], NOTICE),
        (["--route", "numeric,dns"], ["--route", "numeric,hydro-reduction"], DNS),
        (["--method", "dns"], ["--route", "hydro-reduction"], NOTICE + DNS),
    ],
)
def test_coefficients_old_spelling_gives_the_notice_and_the_same_table(old, new, notices, capsys):
    code, out, err = _run(["coefficients", *old], capsys)
    assert (code, err) == (0, notices)
    assert _run(["coefficients", *new], capsys) == (0, out, "")


def test_bifurcation_old_spelling_gives_the_notice_and_the_same_diagram(tmp_path, capsys):
    common = ["bifurcation", "--nu0", "0.45:0.55:3", "--out", str(tmp_path / "d"), "--force"]
    code, out, err = _run([*common, "--method", "dns", "--no-progress"], capsys)
    assert (code, err) == (0, NOTICE + DNS)
    table = (tmp_path / "d.csv").read_text()
    assert _run([*common, "--route", "hydro-reduction", "--no-progress"], capsys) == (0, out, "")
    assert (tmp_path / "d.csv").read_text() == table
    code, out, err = _run([*common, "--method", "numeric"], capsys)
    assert (code, err) == (0, NOTICE)
    assert _run([*common, "--route", "numeric"], capsys) == (0, out, "")


def test_a_notice_each_run(capsys):
    for _ in range(2):
        assert _run(["coefficients", "--method", "analytic"], capsys)[2] == NOTICE


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["coefficients", "--route", "analytic", "--method", "numeric"], "give --route only"),
        (
            ["coefficients", "--route", "paper"],
            "--route 'paper': give one or more of analytic, numeric, hydro-reduction",
        ),
        (["bifurcation", "--sigma=-1:1:5", "--beta", "1", "--route", "numeric"], "--route (the"),
        (["bifurcation", "--nu0", "0.4:0.5:3", "--route", "analytic,numeric"], "one route"),
    ],
)
def test_a_bad_route_is_one_line_naming_the_option(argv, words, tmp_path, capsys):
    argv = [*argv, "--out", str(tmp_path / "x")] if argv[0] == "bifurcation" else argv
    code, _, err = _run(argv, capsys)
    assert code == 2 and words in err and err.endswith("\n") and "Traceback" not in err
    assert err.splitlines()[-1].startswith(f"granular-tdgl {argv[0]}: error: ")


@pytest.mark.parametrize("command", ["coefficients", "bifurcation"])
def test_help_names_the_new_spelling_only(command, capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args([command, "--help"])
    text = capsys.readouterr().out
    assert "--route" in text and "hydro-reduction" in text.replace("-\n", "-").replace(" ", "")
    assert "--method" not in text and "dns" not in text
