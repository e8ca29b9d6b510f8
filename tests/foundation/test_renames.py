"""The notice of an old spelling: one line, naming the new one."""

from __future__ import annotations

import warnings

import pytest

from foundation.renames import RenamedWarning, one_line_notices, renamed


def test_renamed_warns_naming_both_spellings() -> None:
    with pytest.warns(RenamedWarning, match=r"^'model.method' is now 'model.route'$"):
        renamed("model.method", "model.route")


def test_the_command_line_shows_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        with one_line_notices("granular-tdgl"):
            renamed("--method", "--route")
            with pytest.warns(UserWarning, match="other"):  # other warnings pass through
                warnings.warn("other", UserWarning, stacklevel=1)
    assert capsys.readouterr().err == "granular-tdgl: notice: '--method' is now '--route'\n"
