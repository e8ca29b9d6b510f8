"""The output lock (granular_tdgl.lock): one holder, named to a second one, no file left."""

from __future__ import annotations

import os

import pytest

from granular_tdgl.lock import LOCKFILE, OutputLockedError, output_lock


def test_the_lock_file_names_the_holder_and_is_gone_after_release(tmp_path):
    out = tmp_path / "out"
    with output_lock(out):
        assert f"pid {os.getpid()}" in (out / LOCKFILE).read_text()
        with pytest.raises(OutputLockedError, match=f"pid {os.getpid()}"), output_lock(out):
            pass
        assert (out / LOCKFILE).exists()  # the refused one left it alone
    assert out.is_dir() and not list(out.iterdir())
    with output_lock(out):  # taken again after release
        assert (out / LOCKFILE).exists()
    assert not list(out.iterdir())


def test_a_file_left_by_a_killed_holder_is_reused_and_removed(tmp_path):
    (tmp_path / LOCKFILE).write_text("pid 1 on elsewhere: killed\n")
    with output_lock(tmp_path):
        assert f"pid {os.getpid()}" in (tmp_path / LOCKFILE).read_text()
    assert not list(tmp_path.iterdir())
