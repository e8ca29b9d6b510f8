"""The ``granular-tdgl bifurcation`` command (granular_tdgl.commands.bifurcation) on the analysis
layer."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

from granular_tdgl.cli import build_parser, main
from tdgl.analysis import sweep

HUGE = "100000000"


def test_cli_writes_both_files_and_refuses_to_overwrite(tmp_path, capsys):
    out = str(tmp_path / "nu")
    argv = ["bifurcation", "--nu0", "0.01:0.69:60", "--e", "0.99", "--eps", "0.01", "--out", out]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "trivial-stable" in printed and "subcritical-unbounded" in printed
    assert "onset" in printed and "No finite steady amplitude" in printed
    png, csv_path = tmp_path / "nu.png", tmp_path / "nu.csv"
    assert png.stat().st_size > 0 and csv_path.read_text().startswith("nu0,e,eps,sigma_c")
    before = csv_path.read_bytes()
    assert main([*argv[:2], "0.01:0.69:30", *argv[3:]]) == 2
    assert "--force" in capsys.readouterr().err
    assert csv_path.read_bytes() == before
    assert main([*argv[:2], "0.01:0.69:30", *argv[3:], "--force"]) == 0
    assert len(csv_path.read_text().splitlines()) == 31
    assert (
        main(["bifurcation", "--e", "0.5:1:5", "--nu0", "0.3", "--out", str(tmp_path / "e")]) == 0
    )
    assert (tmp_path / "e.csv").exists() and (tmp_path / "e.png").exists()


def test_cli_generic_model(tmp_path, capsys):
    out = str(tmp_path / "g")
    argv = ["bifurcation", "--sigma=-0.5:0.5:51", "--beta", "1", "--gamma", "-1", "--out", out]
    assert main(argv) == 0
    assert "fold σ = β²/(4εγ) = -0.25" in capsys.readouterr().out
    assert (tmp_path / "g.png").exists() and (tmp_path / "g.csv").exists()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--nu0", "0:0.5:10"], "--nu0"),
        (["--nu0", "0.1:0.7:10"], "[1e-12, 0.7)"),
        (["--nu0", "0.1:0.5:1"], "COUNT"),
        (["--nu0", "0.1:0.5:x"], "COUNT"),
        (["--nu0", "0.5:0.1:10"], "START must be < STOP"),
        (["--e", "0.5:1.1:10"], "--e"),
        (["--e", "0:1:10"], "(0, 1]"),
        (["--nu0", "0.1:0.5:10", "--eps", "0"], "--eps"),
        (["--nu0", "0.1:0.5:10", "--e", "0.1:0.5:10"], "exactly one"),
        (["--nu0", "0.4"], "exactly one"),
    ],
)
def test_cli_bad_ranges_name_the_argument(tmp_path, capsys, args, needle):
    assert main(["bifurcation", *args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert needle in err
    assert "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_huge_count_refused_at_once_naming_option_estimate_and_limit(tmp_path, capsys):
    out = str(tmp_path / "x")
    started = time.perf_counter()
    assert main(["bifurcation", "--nu0", f"0.1:0.6:{HUGE}", "--out", out]) == 2
    assert time.perf_counter() - started < 1.0
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert f"--nu0 COUNT = {HUGE}" in err
    needed = sweep.memory_estimate(int(HUGE)) / 2**20
    limit = sweep.memory_limit() / 2**20
    assert f"{needed:,.0f} MiB" in err and f"limit of {limit:,.0f} MiB" in err
    assert needed > limit  # else this machine could run it and the test means nothing
    assert not list(tmp_path.iterdir())
    generic = ["bifurcation", f"--sigma=-1:1:{HUGE}", "--beta", "1", "--out", out]
    assert main(generic) == 2
    assert "--sigma COUNT" in capsys.readouterr().err


def test_out_into_a_missing_directory_makes_it(tmp_path, capsys):
    """--out DIR/ and --out DIR/PREFIX make DIR, as run's --out does; a file is named."""
    for out, png in (
        (f"{tmp_path / 'new'}/", tmp_path / "new" / "diagram.png"),
        (str(tmp_path / "other" / "x"), tmp_path / "other" / "x.png"),
    ):
        assert main(["bifurcation", "--nu0", "0.35:0.6:5", "--out", out]) == 0
        assert png.is_file() and png.with_suffix(".csv").is_file()
    (tmp_path / "afile").write_text("x")
    assert main(["bifurcation", "--nu0", "0.35:0.6:5", "--out", f"{tmp_path / 'afile'}/"]) == 2
    err = capsys.readouterr().err
    assert f"output directory '{tmp_path / 'afile'}' is a file, not a directory" in err
    assert (tmp_path / "afile").read_text() == "x"


@pytest.mark.parametrize(
    ("flag", "text", "needle"),
    [
        ("--beta", "abc", "--beta 'abc': not a number: give a number, e.g. --beta 0.5"),
        ("--nu0", "0.3:abc:5", "--nu0 '0.3:abc:5': START and STOP must be numbers"),
    ],
)
def test_a_flag_that_wants_a_number_says_so(tmp_path, capsys, flag, text, needle):
    args = ["--sigma=-1:1:5", flag, text] if flag == "--beta" else [flag, text]
    assert main(["bifurcation", *args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("slash", [True, False])
def test_out_directory_gets_diagram_png_and_csv(tmp_path, capsys, slash):
    directory = tmp_path / "results"
    directory.mkdir()
    out = f"{directory}/" if slash else str(directory)  # a separator at the end, or none
    if not slash:  # the name alone says where: a prefix that is a directory is refused
        assert main(["bifurcation", "--e", "0.5:1:6", "--nu0", "0.3", "--out", out]) == 2
        assert f"write --out {directory}/" in capsys.readouterr().err
        assert not list(directory.iterdir())
        out = f"{directory}/"
    assert main(["bifurcation", "--e", "0.5:1:6", "--nu0", "0.3", "--out", out]) == 0
    assert sorted(p.name for p in directory.iterdir()) == ["diagram.csv", "diagram.png"]
    assert (directory / "diagram.csv").read_text().startswith("nu0,e,eps")
    assert str(directory / "diagram.png") in capsys.readouterr().out
    assert main(["bifurcation", "--e", "0.5:1:6", "--out", out]) == 2
    assert "--force" in capsys.readouterr().err


def test_help_is_plain_language(capsys):
    with pytest.raises(SystemExit) as stop:
        build_parser().parse_args(["bifurcation", "--help"])
    assert stop.value.code == 0
    text = capsys.readouterr().out
    for role in (":func:", ":mod:", ":class:", "``"):
        assert role not in text
    for option in ("--nu0", "--e", "--eps", "--sigma", "--beta", "--gamma", "--out", "--force"):
        assert option in text
    assert "diagram.png" in text and "START:STOP:COUNT" in text and "memory" in text


def test_installed_command_refuses_huge_count(tmp_path):
    command = Path(sys.executable).with_name("granular-tdgl")
    argv = [str(command), "bifurcation", "--nu0", f"0.1:0.6:{HUGE}", "--out", str(tmp_path)]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert "--nu0" in done.stderr and HUGE in done.stderr and "MiB" in done.stderr
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("route", "model", "beta"),
    [
        ("numeric", "paper's coefficients (LAPACK route)", "β̄"),
        ("hydro-reduction", "hydrodynamic coefficients", "β (coefficient"),
    ],
)
def test_the_picture_names_the_route_of_its_coefficients(tmp_path, route, model, beta):
    """The title names the route the sweep used (its result's ``route``), not Table 2's closed
    forms; the coefficient legend uses that route's symbols."""
    from tdgl.analysis import figures

    argv = ["bifurcation", "--nu0", "0.35:0.6:5", "--route", route, "--no-progress"]
    with figures.collect() as saved:
        assert main([*argv, "--out", str(tmp_path / "x")]) == 0
    ((_, fig),) = saved
    title = fig.get_suptitle().replace("\n", " ")
    assert model in title and "closed forms" not in title
    labels = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().texts]
    assert any(label.startswith(beta) for label in labels), labels
    if route == "hydro-reduction":
        words = [t.get_text() for ax in fig.axes for t in ax.texts]
        assert not any("β̄" in w or "γ̄" in w for w in [*labels, *words, title]), (labels, words)


def test_table_and_picture_record_how_they_were_made(tmp_path):
    """Route, closure and version are in every row of the CSV and in the figure's title; a
    --g luding table differs from the default one there."""
    import csv
    from importlib.metadata import version

    from tdgl.analysis import figures

    made = {}
    for name, extra in (("default", []), ("luding", ["--g", "luding"])):
        argv = ["bifurcation", "--nu0", "0.35:0.6:4", *extra, "--out", str(tmp_path / name)]
        with figures.collect() as saved:
            assert main(argv) == 0
        with (tmp_path / f"{name}.csv").open(newline="") as handle:
            rows = list(csv.DictReader(handle))
        made[name] = {(r["route"], r["g"], r["transport"], r["version"]) for r in rows}
        title = saved[0][1].get_suptitle().replace("\n", " ")
        assert f"granular-tdgl {version('granular-tdgl')}" in title
        assert f"g = {name if extra else 'henderson'}" in title
    assert made["default"] == {("analytic", "henderson", "paper", version("granular-tdgl"))}
    assert made["luding"] == {("analytic", "luding", "paper", version("granular-tdgl"))}
    generic = ["bifurcation", "--sigma=-1:1:5", "--beta", "1", "--out", str(tmp_path / "s")]
    assert main(generic) == 0
    with (tmp_path / "s.csv").open(newline="") as handle:
        assert {r["version"] for r in csv.DictReader(handle)} == {version("granular-tdgl")}


@pytest.mark.parametrize(
    ("out", "written"),
    [("diagram.png", "diagram"), ("d.csv", "d"), ("sub/x", "sub/x"), ("sub/", "sub/diagram")],
)
def test_out_is_read_from_the_name_alone(tmp_path, monkeypatch, out, written):
    """--out NAME.png writes NAME.png and NAME.csv (not NAME.png.png); DIR/ writes
    DIR/diagram.*; nothing else (no lock file) is left in the folder."""
    monkeypatch.chdir(tmp_path)
    assert main(["bifurcation", "--nu0", "0.35:0.6:4", "--out", out]) == 0
    expected = {Path(written + ".png"), Path(written + ".csv")}
    assert {p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file()} == expected


def test_one_range_syntax_for_both_models(tmp_path, capsys):
    """START:STOP means COUNT = 61 in both models (the tdgl sweep refused it), a malformed range
    is refused naming the option in both, and --help says what COUNT does for each model."""
    assert main(["bifurcation", "--nu0", "0.35:0.6", "--out", str(tmp_path / "a")]) == 0
    assert len((tmp_path / "a.csv").read_text().splitlines()) == 1 + 61
    for model in (["--model", "tdgl"], ["--model", "hydro", "--box", "1e4"]):
        for bad in ("0.35:0.38:", "0.35:0.38:1", "0.35:0.36:0.37:4", ":0.38"):
            code = main(["bifurcation", *model, "--nu0", bad, "--out", str(tmp_path / "b")])
            err = capsys.readouterr().err
            assert code == 2 and f"--nu0 {bad!r}" in err, (model, bad, err)
    with pytest.raises(SystemExit):
        build_parser().parse_args(["bifurcation", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "START:STOP for COUNT = 61" in text and "--model hydro: the points of the" in text
    assert "--sigma=-0.5:0.5:201" in text
