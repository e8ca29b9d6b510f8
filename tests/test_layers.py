"""The import layers: every package imports only the floors below it, and no module imports itself
back through others (read from the source, lazy imports included)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from tests.support import ROOT

PACKAGES = (
    "foundation", "coefficients", "continuation", "hydro", "particles", "tdgl", "granular_tdgl",
)  # fmt: skip
"""Every top-level package of the project, bottom floor first."""

MAY_IMPORT = {
    "foundation": (),
    "coefficients": ("foundation",),
    "continuation": ("foundation",),
    "hydro": ("foundation", "coefficients", "continuation"),
    "particles": ("foundation", "coefficients"),
    "tdgl": ("foundation", "coefficients", "continuation"),
    "granular_tdgl": ("foundation", "coefficients", "continuation", "hydro", "particles", "tdgl"),
}
"""Per package, the project's packages it may import: the floors below it."""

FORBIDDEN_LIBRARIES = {
    "foundation": ("scipy", "pde", "numba", "matplotlib"),
    "coefficients": ("pde", "numba"),
    "continuation": ("pde", "numba"),
    "hydro": ("pde", "numba"),
    "particles": ("pde", "numba"),
    "tdgl/analysis": ("pde", "numba"),
}
"""Per folder, third-party libraries its modules must not import."""

FORBIDDEN_INSIDE = {"tdgl/core": ("tdgl.analysis",)}
"""Within a package: the sub-packages a folder must not import."""


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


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


def project_modules() -> dict[str, Path]:
    return {module_name(p): p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py"))}


def import_graph() -> dict[str, set[str]]:
    """Module → the project's modules it imports (a name resolves to its longest module)."""
    modules = project_modules()

    def resolve(name: str) -> str | None:
        while name and name not in modules:
            name = name.rpartition(".")[0]
        return name or None

    graph = {}
    for name, path in modules.items():
        targets = {resolve(n) for n in imported(path)} - {None, name}
        # a package's own __init__ is imported with any of its modules: not an edge of the module
        graph[name] = {t for t in targets if not name.startswith(t + ".")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_every_package_is_listed() -> None:
    found = {p.parent.name for p in ROOT.glob("*/__init__.py")} - {"tests", "benchmarks"}
    assert found == set(PACKAGES)


@pytest.mark.parametrize("package", PACKAGES)
def test_package_imports_only_the_floors_below(package: str) -> None:
    allowed = (package, *MAY_IMPORT[package])
    bad = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for name in imported(path):
            top = name.split(".")[0]
            if top in PACKAGES and top not in allowed:
                bad.append(f"{path.relative_to(ROOT)} imports {name}")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("folder", sorted(FORBIDDEN_LIBRARIES | FORBIDDEN_INSIDE))
def test_folder_avoids_what_it_must_not_import(folder: str) -> None:
    forbidden = FORBIDDEN_LIBRARIES.get(folder, ()) + FORBIDDEN_INSIDE.get(folder, ())
    bad = []
    for path in sorted((ROOT / folder).rglob("*.py")):
        for name in imported(path):
            if any(name == f or name.startswith(f + ".") for f in forbidden):
                bad.append(f"{path.relative_to(ROOT)} imports {name}")
    assert not bad, "\n".join(bad)


def test_no_import_circles() -> None:
    assert cycles(import_graph()) == []


def test_the_cycle_check_sees_a_circle() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_the_check_sees_a_violation() -> None:
    """The parser resolves relative imports (so the checks above can fail)."""
    path = ROOT / "tdgl" / "core" / "solver.py"
    names = imported(path)
    assert (
        "tdgl.core.stepping.Controller" in names and "tdgl.core.spectral.SpectralProblem" in names
    )


@pytest.mark.parametrize("package", PACKAGES)
def test_package_imports_alone_in_a_fresh_interpreter(package: str) -> None:
    """Each package imports by itself, and pulls in no project package above its floor."""
    code = (
        f"import sys, {package}\n"
        f"above = sorted(m for m in sys.modules if m.split('.')[0] in {PACKAGES!r}"
        f" and m.split('.')[0] not in {(package, *MAY_IMPORT[package])!r})\n"
        "print(above)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]"
