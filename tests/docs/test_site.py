"""The documentation site: it builds (``bash docs/build.sh``, warnings as errors), its internal
links and anchors resolve, and headless Chromium renders the index, a tutorial and an API page:
a screenshot that is not blank and no message on the browser console.

Needs the ``[docs]`` extra and Debian's ``chromium``; without either the tests are skipped
with the reason, except in CI (``CI`` set), where that is a failure. The build is incremental:
a site already built from the same sources (as CI's ``bash docs/build.sh`` leaves it) is
checked as it is.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "site"
PAGES = {
    "index": "index.html",
    "tutorial": "generated/tutorials/tutorial_1_coefficients_and_tdgl.html",
    "api": "api/coefficients.html",
}
"""The pages rendered in Chromium, and what each must show."""
SHOWS = {
    "index": "granular-tdgl",
    "tutorial": "Coefficients and TDGL runs",
    "api": "GranularShear",
}
BUILD_TIMEOUT = 600.0
BROWSER_TIMEOUT = 120.0


def missing() -> str | None:
    """Why the site cannot be checked here, or None."""
    for module in ("sphinx", "myst_parser", "sphinx_gallery", "furo"):
        if importlib.util.find_spec(module) is None:
            return f'the [docs] extra is not installed (no {module}): pip install -e ".[docs]"'
    if chromium() is None:
        return "no chromium on PATH (Debian: apt-get install chromium)"
    return None


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def site() -> Path:
    """The built site (built or brought up to date here)."""
    reason = missing()
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(f"CI must check the documentation site, but {reason}")
        pytest.skip(reason)
    env = {**os.environ, "PYTHON": sys.executable}
    proc = subprocess.run(
        ["bash", str(ROOT / "docs" / "build.sh")],
        cwd=ROOT, capture_output=True, text=True, timeout=BUILD_TIMEOUT, env=env, check=False,
    )  # fmt: skip
    tail = "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-30:])
    assert proc.returncode == 0, f"bash docs/build.sh failed:\n{tail}"
    return SITE


class Links(HTMLParser):
    """The ids of a page and the targets of its href and src attributes."""

    def __init__(self) -> None:
        super().__init__()
        self.ids: set[str] = set()
        self.targets: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is None:
                continue
            if name in ("id", "name"):
                self.ids.add(value)
            elif name in ("href", "src") and not (tag == "link" and "preconnect" in str(attrs)):
                self.targets.append(value)


def parse(page: Path) -> Links:
    links = Links()
    links.feed(page.read_text(encoding="utf-8"))
    return links


def broken_links(root: Path) -> list[str]:
    """Every relative href/src of every page of ``root`` whose file or anchor is missing."""
    pages = {p: parse(p) for p in sorted(root.rglob("*.html")) if "_sources" not in p.parts}
    problems = []
    for page, links in pages.items():
        for target in links.targets:
            parts = urlsplit(target)
            if parts.scheme or parts.netloc or target.startswith(("mailto:", "javascript:")):
                continue
            path = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            where = f"{page.relative_to(root)}: {target}"
            if not path.exists():
                problems.append(f"{where}: no such file")
            elif parts.fragment and path.suffix == ".html":
                ids = pages[path].ids if path in pages else parse(path).ids
                if unquote(parts.fragment) not in ids:
                    problems.append(f"{where}: no anchor #{parts.fragment}")
    return problems


def render(page: Path, screenshot: Path) -> subprocess.CompletedProcess:
    """Chromium's screenshot of ``page``: its process, with the browser console on stderr."""
    command = [
        chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
        "--no-first-run", "--disable-extensions", "--window-size=1280,1600",
        "--enable-logging=stderr", "--v=0", f"--screenshot={screenshot}", page.as_uri(),
    ]  # fmt: skip
    return subprocess.run(
        command, capture_output=True, text=True, timeout=BROWSER_TIMEOUT, check=False
    )


CONSOLE = re.compile(r"(?:INFO|WARNING|ERROR):CONSOLE\S*\] (.*)|(Uncaught .*)")


def console_messages(stderr: str) -> list[str]:
    """What the page wrote to the browser console (messages, errors, uncaught exceptions)."""
    return [m.group(0) for m in map(CONSOLE.search, stderr.splitlines()) if m]


def test_console_messages_are_found() -> None:
    stderr = (
        '[1:1:1224/1.1:INFO:CONSOLE:1] "boom", source: file:///p.html (1)\n'
        "[1:1:1224/1.1:WARNING:media/gpu/vaapi/vaapi_wrapper.cc:1655] no devices\n"
        '[1:1:1224/1.1:INFO:CONSOLE:3] "Uncaught ReferenceError: f is not defined"\n'
    )
    found = console_messages(stderr)
    assert len(found) == 2 and "boom" in found[0] and "Uncaught" in found[1]


def test_broken_links_are_found(tmp_path: Path) -> None:
    (tmp_path / "a.html").write_text(
        '<p id="x"><a href="b.html#y">1</a><a href="a.html#x">2</a><a href="c.html">3</a>'
        '<img src="i.png"><a href="https://example.org/z">4</a><a href="#x">5</a></p>'
    )
    (tmp_path / "b.html").write_text('<h1 id="z">b</h1>')
    assert broken_links(tmp_path) == [
        "a.html: b.html#y: no anchor #y",
        "a.html: c.html: no such file",
        "a.html: i.png: no such file",
    ]


@pytest.mark.slow
def test_every_internal_link_and_anchor_resolves(site: Path) -> None:
    assert (site / "index.html").is_file()
    problems = broken_links(site)
    assert not problems, "\n".join(problems[:40])


@pytest.mark.slow
def test_every_page_of_the_site_is_built(site: Path) -> None:
    """Each page of docs/, each tutorial, each example and each API page is in the site."""
    expected = [f"{p.stem}.html" for p in (ROOT / "docs").glob("*.md")]
    expected += [f"api/{p.stem}.html" for p in (ROOT / "docs" / "api").glob("*.md")]
    tutorials = (ROOT / "docs" / "tutorials").glob("tutorial_*.py")
    expected += [f"generated/tutorials/{p.stem}.html" for p in tutorials]
    expected += [f"generated/examples/{p.stem}.html" for p in (ROOT / "examples").glob("*.py")]
    absent = [page for page in expected if not (site / page).is_file()]
    assert not absent, absent


PUBLIC = {
    "coefficients": "coefficients", "tdgl": "tdgl", "hydro": "hydro",
    "continuation": "continuation", "particles": "particles",
    "granular_tdgl.scene": "granular_tdgl", "granular_tdgl.run": "granular_tdgl",
}  # fmt: skip
"""Each package's ``__all__`` and the API page that documents it."""


@pytest.mark.slow
@pytest.mark.parametrize("package", sorted(PUBLIC))
def test_every_public_name_has_an_api_entry(site: Path, package: str) -> None:
    """Each name of ``__all__`` has an entry, under the package's name or under the module
    that defines it (a constant's entry is where its docstring is)."""
    module = importlib.import_module(package)
    ids = parse(site / "api" / f"{PUBLIC[package]}.html").ids
    absent = [n for n in module.__all__ if not any(i.endswith(f".{n}") for i in ids)]
    assert not absent, f"{package}: no API entry for {absent}"


@pytest.mark.slow
def test_an_equation_label_links_to_its_row(site: Path) -> None:
    api = (site / "api" / "coefficients.html").read_text(encoding="utf-8")
    assert 'href="../equations.html#label-eq-radial"' in api
    assert 'id="label-eq-radial"' in (site / "equations.html").read_text(encoding="utf-8")


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PAGES))
def test_chromium_renders_the_page(site: Path, name: str, tmp_path: Path) -> None:
    from matplotlib.image import imread

    page = site / PAGES[name]
    screenshot = tmp_path / f"{name}.png"
    shot = render(page, screenshot)
    assert shot.returncode == 0 and screenshot.is_file(), shot.stderr[-2000:]
    pixels = imread(screenshot)[..., :3]
    assert pixels.shape[:2] == (1600, 1280)
    assert pixels.std() > 0.05, f"{name}: the screenshot is blank (std {pixels.std():.3g})"
    dark = (pixels.mean(axis=-1) < 0.5).mean()
    assert 0.005 < dark < 0.5, f"{name}: {dark:.1%} of the screenshot is dark text or ink"
    messages = console_messages(shot.stderr)
    assert not messages, f"{name}: the browser console says\n" + "\n".join(messages)
    html = page.read_text(encoding="utf-8")
    assert SHOWS[name] in html, f"{name}: the page lacks {SHOWS[name]!r}"
    if name == "tutorial":
        assert len(re.findall(r"<img[^>]+sphx-glr-single-img", html)) >= 3  # its figures
