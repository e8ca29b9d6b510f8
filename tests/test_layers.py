"""The import layers: every module imports only the layers below it (read from the source)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tests.support import ROOT

FORBIDDEN = {
    "coefficients": ("tdgl", "hydro", "continuation", "pde", "numba"),
    "continuation": ("tdgl", "hydro", "pde", "numba"),
    "hydro": ("tdgl", "pde"),
    "tdgl/core": ("tdgl.analysis", "tdgl.app", "hydro"),
    "tdgl/analysis": ("tdgl.app", "hydro", "pde", "numba"),
}
"""Per folder, the packages its modules must not import (at any depth of the file)."""


def imported(path: Path) -> set[str]:
    """Absolute module names imported by a file (relative imports resolved)."""
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            module = ".".join(p for p in (base, node.module or "") if p)
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


@pytest.mark.parametrize("folder", sorted(FORBIDDEN))
def test_layer_imports_nothing_above_it(folder: str) -> None:
    bad = []
    for path in sorted((ROOT / folder).rglob("*.py")):
        for name in imported(path):
            if any(name == f or name.startswith(f + ".") for f in FORBIDDEN[folder]):
                bad.append(f"{path.relative_to(ROOT)} imports {name}")
    assert not bad, "\n".join(bad)


def test_the_check_sees_a_violation(tmp_path: Path) -> None:
    """The parser resolves relative imports (so the check above can fail)."""
    path = ROOT / "tdgl" / "core" / "solver.py"
    names = imported(path)
    assert (
        "tdgl.core.stepping.Controller" in names and "tdgl.core.spectral.SpectralProblem" in names
    )
