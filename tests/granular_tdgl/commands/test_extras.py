"""A missing optional extra: the command names the module, its extra and the pip command in one
line (exit 2), before it touches the output directory."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.support import ROOT

MISSING = """
import sys
sys.modules[sys.argv[1]] = None  # as if the module were not installed
from granular_tdgl import cli
sys.exit(cli.main(sys.argv[2:]))
"""


@pytest.mark.parametrize(
    ("module", "extra", "args"),
    [
        ("pandas", "sweep", ["sweep", str(ROOT / "examples/sweeps/layering_nu0.toml")]),
        ("distributed", "sweep", ["sweep", str(ROOT / "examples/sweeps/layering_nu0.toml")]),
        ("lammps", "particles", ["particles", "--e", "0.9", "--nu0", "0.3"]),
    ],
)
def test_a_missing_extra_is_named_with_its_pip_command(tmp_path, module, extra, args):
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-c", MISSING, module, *args, "--out", str(out)],
        capture_output=True, text=True, cwd=ROOT, timeout=120,
    )  # fmt: skip
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert module.lower() in lines[0].lower() and f"[{extra}]" in lines[0], lines[0]
    assert "pip install" in lines[0] and ": error: " in lines[0], lines[0]
    assert not out.exists()
