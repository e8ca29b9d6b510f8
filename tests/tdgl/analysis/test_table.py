"""The CSV schema of a sweep, its writer and reader (tdgl.analysis.table)."""

from __future__ import annotations

import csv

import numpy as np

from tdgl.analysis import table
from tdgl.analysis.sweep import generic_sweep

from .conftest import NU0


def test_csv_columns_and_empty_cells(nu_sweep, tmp_path):
    path = table.write_csv(nu_sweep, tmp_path / "s.csv")
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
        handle.seek(0)
        header = next(csv.reader(handle))
    assert header[:8] == ["nu0", "e", "eps", "sigma_c", "q_c", "beta", "gamma", "class"]
    assert len(rows) == NU0.size
    stable = ~nu_sweep.unstable
    assert stable.any() and nu_sweep.unstable.any()
    for row, is_stable, i in zip(rows, stable, range(NU0.size), strict=True):
        assert float(row["nu0"]) == NU0[i]
        assert float(row["e"]) == 0.99 and float(row["eps"]) == 0.01
        if is_stable:
            assert row["q_c"] == row["beta"] == row["gamma"] == row["sigma_c"] == ""
            assert row["class"] == "trivial-stable"
        else:
            assert float(row["q_c"]) == nu_sweep.q_c[i]
            assert float(row["beta"]) == nu_sweep.beta[i]
            assert float(row["gamma"]) == nu_sweep.gamma[i]
            assert float(row["sigma_c"]) > 0
    back = table.read_csv(path)
    np.testing.assert_array_equal(back["class"], nu_sweep.classes)
    np.testing.assert_array_equal(np.isnan(back["q_c"]), stable)


def test_header_is_the_schema_and_reads_back(nu_sweep, tmp_path):
    generic = generic_sweep(np.linspace(-0.5, 0.5, 11), 1.0, -1.0, 1.0)
    for sweep, names in ((nu_sweep, table.GRANULAR_COLUMNS), (generic, table.GENERIC_COLUMNS)):
        path = table.write_csv(sweep, tmp_path / "t.csv")
        with path.open(newline="") as handle:
            assert tuple(next(csv.reader(handle))) == names
        back = table.read_csv(path)
        assert tuple(back) == names
        np.testing.assert_array_equal(back[names[0]], sweep.x)
        np.testing.assert_array_equal(back["amp2_node"], sweep.amplitude2[:, 1])
        np.testing.assert_array_equal(back["trivial_stable"], sweep.stable[:, 0])
    assert "d" in table.GRANULAR_COLUMNS and "d" not in table.GENERIC_COLUMNS
    np.testing.assert_array_equal(back["beta"], np.full(11, 1.0))


def test_reader_skips_comment_lines_and_reads_how_the_table_was_made(nu_sweep, tmp_path):
    """A ``#`` line (a note added by hand) is skipped; route, g, transport and version read
    back as text, the same in every row."""
    from importlib.metadata import version

    path = table.write_csv(nu_sweep, tmp_path / "s.csv")
    noted = tmp_path / "noted.csv"
    noted.write_text("# made for the talk\n" + path.read_text())
    back, plain = table.read_csv(noted), table.read_csv(path)
    assert tuple(back) == tuple(plain) == table.GRANULAR_COLUMNS
    np.testing.assert_array_equal(back["amp2_node"], plain["amp2_node"])
    made = {
        (r, g, t, v)
        for r, g, t, v in zip(
            *(back[n] for n in ("route", "g", "transport", "version")), strict=True
        )
    }
    assert made == {("analytic", "henderson", "paper", version("granular-tdgl"))}
