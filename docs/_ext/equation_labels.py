"""The paper's equation labels (``eq:hy1``, ``tab:TDGL_constants``, ...) as links to their rows.

docs/equations.md lists every label of the paper in the first column of its tables. Each such
row gets an anchor (``label-eq-hy1``), and every mention of a listed label elsewhere on the
site (API docstrings, tutorials, pages; plain text or inline code) becomes a link to that row.
The docstrings are not changed: the labels are found in the built pages.
"""

from __future__ import annotations

import re
from pathlib import Path

from docutils import nodes
from sphinx.application import Sphinx

PAGE = "equations"
ROW = re.compile(r"^\| `((?:eq|ap|fig|tab|sec|sub):[^`]+)` \|", re.MULTILINE)
SKIP = (nodes.reference, nodes.literal_block, nodes.raw, nodes.title, nodes.FixedTextElement)


def anchor(label: str) -> str:
    """The HTML id of a label's row: ``eq:p'_0`` -> ``label-eq-p-0``."""
    return "label-" + re.sub(r"[^a-z0-9]+", "-", label.lower()).strip("-")


def labels(srcdir: Path) -> dict[str, str]:
    """Every label in the tables of docs/equations.md, with its anchor (refused if two
    labels share one)."""
    found = ROW.findall((srcdir / f"{PAGE}.md").read_text(encoding="utf-8"))
    ids = {label: anchor(label) for label in found}
    if len(set(ids.values())) != len(ids):
        msg = "two labels of docs/equations.md share an anchor"
        raise ValueError(msg)
    return ids


def pattern(ids: dict[str, str]) -> re.Pattern[str]:
    """A label as a whole word, the longest first (``eq:L0`` before ``eq:L``)."""
    names = "|".join(re.escape(label) for label in sorted(ids, key=len, reverse=True))
    return re.compile(rf"(?<![\w:])({names})(?![\w'+])")


def setup_labels(app: Sphinx) -> None:
    app.env.equation_labels = labels(Path(app.srcdir))  # type: ignore[attr-defined]


def mark_rows(app: Sphinx, doctree: nodes.document) -> None:
    """On docs/equations.md: an id on each table row whose first cell is a label."""
    if app.env.docname != PAGE:
        return
    ids = app.env.equation_labels  # type: ignore[attr-defined]
    for row in doctree.findall(nodes.row):
        cells = list(row.findall(nodes.entry))
        text = cells[0].astext().strip() if cells else ""
        if text in ids:
            row["ids"].append(ids[text])


def link_labels(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Every listed label in a page (not the equations page) links to its row."""
    if docname == PAGE:
        return
    ids = app.env.equation_labels  # type: ignore[attr-defined]
    find = pattern(ids)
    target = app.builder.get_relative_uri(docname, PAGE)

    def link(label: str, content: nodes.Node) -> nodes.reference:
        ref = nodes.reference("", "", internal=True, refuri=f"{target}#{ids[label]}")
        ref["classes"].append("equation-label")
        ref += content
        return ref

    for literal in list(doctree.findall(nodes.literal)):
        if literal.astext() in ids and not isinstance(literal.parent, SKIP):
            literal.replace_self(link(literal.astext(), literal.deepcopy()))
    for text in list(doctree.findall(nodes.Text)):
        if any(isinstance(p, (*SKIP, nodes.literal)) for p in _parents(text)):
            continue
        parts = find.split(text.astext())
        if len(parts) == 1:
            continue
        new = [
            link(part, nodes.Text(part)) if i % 2 else nodes.Text(part)
            for i, part in enumerate(parts)
            if part
        ]
        text.parent.replace(text, new)


def _parents(node: nodes.Node):
    parent = node.parent
    while parent is not None:
        yield parent
        parent = parent.parent


def setup(app: Sphinx) -> dict[str, bool]:
    app.connect("builder-inited", setup_labels)
    app.connect("doctree-read", mark_rows)
    app.connect("doctree-resolved", link_labels)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
