"""Every ```python block of README.md and docs/*.md is a tested example.

Each block runs as written, as a script in a subprocess (so that a block starting worker
processes must guard itself as a pasted script must), with OPENBLAS_NUM_THREADS=1,
MPLBACKEND=Agg and a timeout. Its working directory is a temporary one holding links to the
repository's top-level entries, so that paths relative to the repository root resolve while
what the block writes stays out of the repository; imports resolve from the repository
(PYTHONPATH). New blocks are found automatically.

What a block prints, the doc states: a ``print(...)`` carries, as its trailing comment, the
numbers it prints, in order (``print(f"{flow.q_c:.4f}")  # 0.0585 (closed form)``; words may
stand between them, other numbers may not), and each printed number must equal the comment's
to the digits the comment shows. A print whose output holds numbers without such a comment
fails, and so does a bare expression whose comment states a decimal number (a script does not
show its value). What each line of the block writes to stdout is recorded by a wrapper of
``sys.stdout`` in the runner (:data:`RUNNER`); the block's code is not changed.

A block that cannot run here is preceded, on the line just before its fence, by
``<!-- not run: REASON -->``; no other block is exempt, and a marker without a reason or
without a block after it fails.
"""

from __future__ import annotations

import ast
import io
import json
import math
import os
import re
import subprocess
import sys
import tokenize
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TIMEOUT = 300.0  # seconds per block
FENCE = re.compile(r"^(\s*)```\s*(python|py|python3)\s*$")
CLOSE = re.compile(r"^\s*```\s*$")
MARKER = re.compile(r"<!--\s*not run\b(.*?)-->")
REASON = re.compile(r"^:\s*(\S.*?)\s*$")
WORD = r"(?<![\w.\u0300-\u036f])"  # not inside a word such as ν0 or d̄1 (combining marks)
NUMBER = re.compile(WORD + r"[-+−]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?!\w)")
DECIMAL = re.compile(WORD + r"[-+−]?(?:\d*\.\d+(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)(?!\w)")
RUNNER = """
import json, runpy, sys

path, log = sys.argv[1], sys.argv[2]


class Recorder:
    def __init__(self, stream):
        self.stream = stream

    def write(self, text):
        frame = sys._getframe(1)
        while frame is not None and frame.f_code.co_filename != path:
            frame = frame.f_back
        if frame is not None:
            with open(log, "a", encoding="utf-8") as f:
                f.write(json.dumps([frame.f_lineno, text]) + "\\n")
        return self.stream.write(text)

    def __getattr__(self, name):
        return getattr(self.stream, name)


sys.stdout = Recorder(sys.stdout)
sys.argv = [path]
runpy.run_path(path, run_name="__main__")
"""
"""Runs the block file as ``__main__`` (spawned workers import it as they import a script)
and logs every write to stdout with the line of the block that made it."""


@dataclass(frozen=True)
class Block:
    """A ```python block: where it is, its code, and its "not run" marker (if any)."""

    doc: str
    line: int
    code: str
    marker: str | None  # the text after "not run" in the marker just before the fence

    @property
    def name(self) -> str:
        return f"{self.doc}:{self.line}"


def documents() -> list[Path]:
    """README.md and docs/*.md."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def blocks_of(text: str, doc: str) -> list[Block]:
    """The ```python blocks of a Markdown text (fence line numbers from 1)."""
    lines = text.splitlines()
    found, i = [], 0
    while i < len(lines):
        opening = FENCE.match(lines[i])
        if opening is None:
            i += 1
            continue
        end = next((j for j in range(i + 1, len(lines)) if CLOSE.match(lines[j])), None)
        if end is None:
            msg = f"{doc}:{i + 1}: the ```python block is not closed"
            raise ValueError(msg)
        indent = len(opening.group(1))
        code = "\n".join(line[indent:] for line in lines[i + 1 : end]) + "\n"
        marker = MARKER.search(lines[i - 1]) if i > 0 else None
        found.append(Block(doc, i + 1, code, None if marker is None else marker.group(1)))
        i = end + 1
    return found


def marker_problems(text: str, doc: str) -> list[str]:
    """Markers without a reason, or not on the line just before a ```python fence."""
    lines = text.splitlines()
    problems = []
    for i, line in enumerate(lines):
        for match in MARKER.finditer(line):
            where = f"{doc}:{i + 1}"
            if REASON.match(match.group(1)) is None:
                problems.append(f"{where}: '{match.group(0)}' gives no reason (not run: REASON)")
            if i + 1 >= len(lines) or FENCE.match(lines[i + 1]) is None:
                problems.append(f"{where}: '{match.group(0)}' is not just before a ```python")
    return problems


def all_blocks() -> list[Block]:
    return [
        block
        for path in documents()
        for block in blocks_of(path.read_text(encoding="utf-8"), path.relative_to(ROOT).name)
    ]


def numbers(text: str) -> list[str]:
    """The numbers in a text, as written (a Unicode minus read as '-')."""
    return [m.replace("−", "-") for m in NUMBER.findall(text)]


def agrees(printed: str, stated: str) -> bool:
    """``printed`` rounds to ``stated`` at the last digit ``stated`` shows."""
    mantissa, _, exponent = stated.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    quantum = 10.0 ** (int(exponent or 0) - decimals)
    value, expected = float(printed), float(stated)
    return math.isfinite(value) and abs(value - expected) <= 0.5 * quantum * (1 + 1e-9)


def _comments(code: str) -> dict[int, str]:
    """The comment of every line that has one, by line number."""
    tokens = tokenize.generate_tokens(io.StringIO(code).readline)
    return {t.start[0]: t.string for t in tokens if t.type == tokenize.COMMENT}


def _is_print(node: ast.AST) -> bool:
    return (
        isinstance(node, ast.Expr)
        and isinstance(node.value, ast.Call)
        and isinstance(node.value.func, ast.Name)
        and node.value.func.id == "print"
    )


@dataclass(frozen=True)
class Statement:
    """A simple statement of a block: its lines, its comments' text, whether it is a print."""

    first: int
    last: int
    said: str
    prints: bool


def statements(code: str) -> tuple[list[Statement], list[str]]:
    """The simple statements of a block, and the claims a script cannot show: bare
    expressions whose comment states a decimal number."""
    comments = _comments(code)
    found, unshown = [], []
    for node in ast.walk(ast.parse(code)):
        if not isinstance(node, ast.stmt) or hasattr(node, "body"):
            continue  # compound statements: their simple statements say what they print
        first, last = node.lineno, node.end_lineno or node.lineno
        said = " ".join(comments[n] for n in range(first, last + 1) if n in comments)
        found.append(Statement(first, last, said, _is_print(node)))
        claim = DECIMAL.search(said)
        if isinstance(node, ast.Expr) and not _is_print(node) and claim:
            unshown.append(
                f"line {first}: a bare expression whose comment states {claim.group(0)}: "
                "a script does not show it; print it"
            )
    return found, unshown


def check_output(code: str, records: list[tuple[int, str]]) -> list[str]:
    """What the block printed (line, text) against what its comments state; the problems."""
    found, problems = statements(code)
    ran = set()
    for line, text in records:
        here = [s for s in found if s.first <= line <= s.last]
        if not here:
            problems.append(f"line {line}: printed {text.strip()!r} outside any statement")
            continue
        statement = min(here, key=lambda s: s.last - s.first)
        ran.add(statement)
        got, stated = numbers(text), numbers(statement.said)
        shown = text.strip()
        if got and not stated:
            problems.append(
                f"line {statement.first} prints {shown!r}: state its numbers in a trailing comment"
            )
        elif len(got) != len(stated) or not all(map(agrees, got, stated)):
            problems.append(
                f"line {statement.first} prints {shown!r}, its comment states {' '.join(stated)}"
            )
    for statement in found:
        if statement.prints and statement not in ran and numbers(statement.said):
            problems.append(
                f"line {statement.first}: its comment states numbers, but it never printed"
            )
    return problems


def farm(directory: Path) -> Path:
    """A working directory that looks like the repository root: links to its entries."""
    directory.mkdir(parents=True, exist_ok=True)
    for entry in ROOT.iterdir():
        if not entry.name.startswith("."):
            (directory / entry.name).symlink_to(entry)
    return directory


def run_block(block: Block, tmp: Path) -> tuple[subprocess.CompletedProcess, list[str]]:
    """Run a block as a script in ``tmp``; the process and the problems with its output."""
    cwd = farm(tmp / "root")
    script = tmp / (re.sub(r"\W", "_", block.name) + ".py")
    script.write_text(block.code, encoding="utf-8")
    log = tmp / "prints.jsonl"
    env = {
        **os.environ,
        "OPENBLAS_NUM_THREADS": "1",
        "MPLBACKEND": "Agg",
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.run(
        [sys.executable, "-c", RUNNER, str(script), str(log)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        env=env,
        check=False,
    )
    writes = []
    if log.is_file():
        writes = [tuple(json.loads(line)) for line in log.read_text().splitlines()]
    return proc, check_output(block.code, printed_lines(writes))


def printed_lines(writes: list[tuple[int, str]]) -> list[tuple[int, str]]:
    """The writes of each block line joined up to a newline: one record per print call."""
    records: list[tuple[int, str]] = []
    open_line = None
    for line, text in writes:
        if line == open_line:
            records[-1] = (line, records[-1][1] + text)
        else:
            records.append((line, text))
        open_line = None if records[-1][1].endswith("\n") else line
    return records


BLOCKS = all_blocks()


def test_the_docs_have_python_blocks() -> None:
    assert {b.doc for b in BLOCKS} >= {"README.md", "library.md", "hydro.md", "sweeps.md"}


def test_the_library_page_shows_the_readme_snippet_as_written() -> None:
    """The block after ``<!-- readme-snippet -->`` in docs/library.md is
    examples/readme_snippet.py, the script tests/test_examples.py runs."""
    text = (ROOT / "docs" / "library.md").read_text(encoding="utf-8")
    shown = re.search(r"<!-- readme-snippet -->\s*\n```python\n(.*?)```", text, re.DOTALL)
    assert shown is not None, "docs/library.md has no '<!-- readme-snippet -->' block"
    snippet = (ROOT / "examples" / "readme_snippet.py").read_text(encoding="utf-8")
    assert shown.group(1).strip() == snippet.strip()


def test_every_not_run_marker_has_a_reason_and_a_block() -> None:
    problems = [
        problem
        for path in documents()
        for problem in marker_problems(path.read_text(encoding="utf-8"), path.name)
    ]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("block", BLOCKS, ids=[b.name for b in BLOCKS])
def test_doc_block_runs_as_written_and_prints_what_it_states(block: Block, tmp_path: Path) -> None:
    if block.marker is not None:
        reason = REASON.match(block.marker)
        assert reason is not None, f"{block.name}: a 'not run' marker without a reason"
        pytest.skip(f"not run: {reason.group(1)}")
    proc, problems = run_block(block, tmp_path)
    tail = "\n".join(proc.stderr.strip().splitlines()[-15:])
    assert proc.returncode == 0, f"{block.name} failed (exit {proc.returncode}):\n{tail}"
    assert not problems, f"{block.name}:\n" + "\n".join(problems)


# --- the checker itself ------------------------------------------------------------------------
def test_numbers_agree_to_the_stated_digits_only() -> None:
    assert agrees("0.05854340371739046", "0.0585")
    assert not agrees("0.05854340371739046", "0.0586")
    assert not agrees("0.06", "0.0585")  # fewer digits printed than stated
    assert agrees("9.686135e-05", "9.686135e-05") and not agrees("9.686135e-05", "9.686136e-05")
    assert agrees("-1.27828676e-08", "-1.28e-08") and not agrees("1.28e-08", "-1.28e-08")
    assert agrees("79170", "79170") and not agrees("79171", "79170")
    assert not agrees("nan", "0.0")
    assert numbers("[ 9.64e-02 -1.3e-08] d1 ν0 d̄1 (256, 256) nu_max −0.5") == [
        "9.64e-02", "-1.3e-08", "256", "256", "-0.5",
    ]  # fmt: skip


def test_the_checker_finds_wrong_unstated_and_unshown_numbers() -> None:
    code = (
        "x = 0.05854\n"
        'print(f"{x:.4f}")  # 0.0585 (closed form)\n'
        "print(x)  # 0.0586\n"
        "print(x)\n"
        "print('done')\n"
        "x  # 0.0585\n"
        "print(\n    x,\n)  # 0.05854\n"
        "print(2)  # 2\n"
    )
    records = [
        (2, "0.0585\n"),
        (3, "0.05854\n"),
        (4, "0.05854\n"),
        (5, "done\n"),
        (8, "0.05854\n"),
    ]
    problems = check_output(code, records)
    assert len(problems) == 4, problems
    assert "line 3 prints '0.05854', its comment states 0.0586" in problems
    assert any(p.startswith("line 4 prints '0.05854': state its numbers") for p in problems)
    assert any(p.startswith("line 6: a bare expression") for p in problems)
    assert "line 10: its comment states numbers, but it never printed" in problems


def test_blocks_and_markers_are_found_as_written() -> None:
    text = (
        "intro\n```python\nprint(1)  # 1\n```\n"
        "<!-- not run: needs a cluster -->\n```python\nimport cluster\n```\n"
        "<!-- not run -->\n```python\nx\n```\n"
        "<!-- not run: stray -->\ntext\n"
        "  ```python\n  y = 2\n  ```\n"
    )
    blocks = blocks_of(text, "t.md")
    assert [(b.line, b.code, b.marker) for b in blocks] == [
        (2, "print(1)  # 1\n", None),
        (6, "import cluster\n", ": needs a cluster "),
        (10, "x\n", " "),
        (15, "y = 2\n", None),
    ]
    assert marker_problems(text, "t.md") == [
        "t.md:9: '<!-- not run -->' gives no reason (not run: REASON)",
        "t.md:13: '<!-- not run: stray -->' is not just before a ```python",
    ]
    with pytest.raises(ValueError, match="not closed"):
        blocks_of("```python\nx = 1\n", "t.md")


def test_a_failing_block_fails_and_its_prints_are_recorded(tmp_path: Path) -> None:
    failing = Block("t.md", 1, 'print(f"{2 / 3:.3f}")  # 0.667\nraise SystemExit(3)\n', None)
    proc, problems = run_block(failing, tmp_path / "a")
    assert proc.returncode == 3 and problems == []
    code = (
        "import sys\n"
        "def show(x):\n"
        "    print(x,\n"
        "          2 * x)  # 1 2\n"
        "show(1)\n"
        "for k in (1, 1):\n"
        '    print(f"{k / 3:.2f}", end="")  # 0.33\n'
        "    print()\n"
        "print(3.5, file=sys.stderr)\n"
        'print(f"{2 / 3:.3f}")  # 0.666\n'
    )
    proc, problems = run_block(Block("t.md", 1, code, None), tmp_path / "b")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "1 2\n0.33\n0.33\n0.667\n"
    assert problems == ["line 10 prints '0.667', its comment states 0.666"]


def test_what_the_docs_say_of_defaults_and_arrays_is_what_the_code_does() -> None:
    import inspect

    import numpy as np

    from coefficients import GranularShear, hydrodynamics

    hydro_md = " ".join((ROOT / "docs" / "hydro.md").read_text().split())
    for function in (hydrodynamics.jacobian_blocks, hydrodynamics.linearized_operator):
        default = inspect.signature(function).parameters["dissipation"].default
        assert f'`coefficients.hydrodynamics` defaults to `"{default}"`' in hydro_md
    library_md = " ".join((ROOT / "docs" / "library.md").read_text().split())
    assert "Everything is vectorised" not in library_md
    with pytest.raises(ValueError, match="one parameter point"):
        GranularShear(0.99, np.array([0.4, 0.5]), 0.01).tdgl()
    assert "`flow.tdgl()` (with d̄1(τ), d̄2(τ)) takes one parameter point" in library_md
