"""Sphinx configuration of the documentation site (``bash docs/build.sh`` builds it into site/)."""

from __future__ import annotations

import logging
import os
import re
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path[:0] = [str(ROOT), str(DOCS / "_ext")]
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

project = "granular-tdgl"
author = "the granular-tdgl authors"
copyright = "the granular-tdgl authors, MIT licence"
release = version = "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
    "equation_labels",
    "example_pages",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = [
    "figures",
    "_ext",
    "tutorials",
    "generated/tutorials/*.ipynb",
    "generated/tutorials/*.py",
    "generated/tutorials/*.zip",
    "generated/tutorials/*.json",
]
suppress_warnings = ["config.cache"]  # sphinx-gallery's configuration holds functions

# Markdown: the pages are docs/*.md as they are; headings get GitHub's anchors, which the pages
# link to (hydro.md#the-bifurcation-diagram-...).
myst_heading_anchors = 4

# API reference from the docstrings (Google style: Args, Returns, Raises, Attributes)
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "description"
autodoc_typehints_format = "short"
autodoc_preserve_defaults = True
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_rtype = False

html_theme = "furo"
html_title = "granular-tdgl"
html_static_path: list[str] = []
html_show_sourcelink = False
html_last_updated_fmt = None

# Tutorials: scripts in docs/tutorials, run at every build (each small: see its text)
sphinx_gallery_conf = {
    "examples_dirs": ["tutorials"],
    "gallery_dirs": ["generated/tutorials"],
    "filename_pattern": r"/tutorial_",
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "show_signature": False,
    "reset_modules": ("matplotlib",),
    "capture_repr": (),
    "min_reported_time": 1e9,
}

suppress_warnings += ["myst.header"]  # the generated tables start at any heading level


def _inline_type_guard(app, what, name, obj, options, lines) -> None:
    """A property's docstring is prose: keep napoleon from reading "Top of g's range (...):"
    as an inline type (its rule for attributes); a blank first line switches that off."""
    if what in ("property", "attribute", "data") and lines and ":" in lines[0]:
        lines.insert(0, "")


CODE = re.compile(r"(``.+?``|:\w+:`[^`]+`|`[^`]+`_?)")


STAR = re.compile(r"(?<![^\s(\[])\*(?=\w)")


def _unclosed_star(match: re.Match[str]) -> str:
    """A star that opens no emphasis (no closing star after it on the line), escaped."""
    rest = match.string[match.end() :]
    return "*" if re.search(r"[^\s*]\*(?![\w*])", rest) else "\\*"


def _plain_bars_and_stars(app, what, name, obj, options, lines) -> None:
    """The docstrings write |Ā| and (N, *shape) as plain text; reST reads a bar as a
    substitution and a star as emphasis. Outside inline code, both are escaped."""
    for i, line in enumerate(lines):
        parts = CODE.split(line)
        for j in range(0, len(parts), 2):
            parts[j] = re.sub(r"(?<!\\)([|])", r"\\\1", parts[j])
            parts[j] = STAR.sub(_unclosed_star, parts[j])
        lines[i] = "".join(parts)


LINKS = {"](../ARCHITECTURE.md)": "](architecture.md)"}
"""Links of the pages to files outside docs/, and the page of the site that shows each."""


def _source(app, docname: str, source: list[str]) -> None:
    """The pages as they are, with a title for a generated table that has none and the
    links to files outside docs/ pointed at their pages."""
    text = source[0]
    for old, new in LINKS.items():
        text = text.replace(old, new)
    if docname.endswith("_generated") and not re.search(r"^#{1,6} ", text, re.MULTILINE):
        text = f"# {docname}.md\n\n{text}"
    source[0] = text


def _quiet_root_logger(app) -> None:
    """furo's accessible-pygments calls ``logging.basicConfig(level=INFO)`` when imported: a
    handler on the root logger that prints every library's INFO records (py-pde's, Dask's)
    during the tutorials. It keeps warnings."""
    root = logging.getLogger()
    root.setLevel(logging.WARNING)
    for handler in root.handlers:
        handler.setLevel(logging.WARNING)


def setup(app) -> None:
    app.connect("builder-inited", _quiet_root_logger, priority=100)
    app.connect("autodoc-process-docstring", _plain_bars_and_stars, priority=390)
    app.connect("autodoc-process-docstring", _inline_type_guard, priority=400)
    app.connect("source-read", _source)
