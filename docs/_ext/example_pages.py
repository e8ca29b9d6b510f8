"""The gallery of examples/: one page per script, its picture beside its code.

Each script's picture is the committed one in docs/ (the script regenerates it; its numbers are
checked by tests/test_examples.py). The few scripts that take seconds (:data:`RUN`) are run at
every build instead, into the generated page's folder, so that what they show is made then.
A script missing from :data:`PICTURES` fails the build, so that a new example gets a page.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

from sphinx.application import Sphinx
from sphinx.errors import ExtensionError

PICTURES = {
    "bifurcation_diagram": [],
    "diffusion_routes": ["d1_d2_routes.png"],
    "fig_beta_gamma": ["figures/fig_beta_gamma.png"],
    "fig_diffusion": ["figures/fig_diffusion.png"],
    "fig_dispersion": ["figures/fig_dispersion.png"],
    "fig_egvectors": ["figures/fig_egvectors.png"],
    "generic_cubic_quintic": ["figures/generic_cubic_quintic.png"],
    "layering_growth": [
        "figures/layering_growth_granular.png",
        "figures/layering_growth_generic.png",
    ],
    "particles_closures": [],
    "particles_layering": [],
    "particles_layering_report": ["figures/particles_layering.png"],
    "readme_snippet": [],
    "shear_bands_2d": ["figures/shear_bands_2d.png"],
    "shearing_box_2d": ["figures/shearing_box_2d.png"],
    "sweep_layering_nu0": ["figures/sweep_layering_nu0.png"],
}
"""Each example's committed pictures, relative to docs/."""

RUN = {
    "bifurcation_diagram": ["{out}/bifurcation_diagram.png"],
    "readme_snippet": [],
}
"""The examples run at build time (seconds each), with their arguments; they write into the
page's own folder ({out}); the pictures they write there are shown."""

NOTES = {
    "particles_closures": "It writes the table [particles_closures_generated.md]"
    "(../../particles_closures_generated.md) (hours of LAMMPS runs; not run here).",
    "particles_layering": "One seed of the sheared column, about 1 s of one core per unit "
    "strain ([particles.md](../../particles.md)); not run here.",
    "particles_layering_report": "It reads the runs of `particles_layering.py` and writes "
    "[particles_layering_generated.md](../../particles_layering_generated.md); not run here.",
    "sweep_layering_nu0": "It reads the `sweep.csv` of `granular-tdgl sweep "
    "examples/sweeps/layering_nu0.toml` ([sweeps.md](../../sweeps.md)).",
}
FOLDER = "generated/examples"


UNTITLED = {"readme_snippet": "The README's library example: a TDGL run and its plot"}
"""Titles of the scripts without a docstring."""


def title(script: Path) -> str:
    """The first paragraph of the script's docstring, on one line (or :data:`UNTITLED`)."""
    text = script.read_text(encoding="utf-8")
    if not text.startswith('"""'):
        return UNTITLED.get(script.stem, script.stem.replace("_", " "))
    first = text[3:].split('"""', 1)[0].strip().split("\n\n", 1)[0]
    return " ".join(first.split()).rstrip(".")


def run(script: Path, args: list[str], out: Path) -> list[Path]:
    """Run one example in ``out`` (its working directory); the pictures it wrote. A script
    unchanged since its last run here is not run again (a fresh checkout, as in CI, runs all)."""
    stamp = hashlib.sha256(script.read_bytes() + repr(args).encode()).hexdigest()
    done = out / "source.sha256"
    if done.is_file() and done.read_text() == stamp and (out / "output.txt").is_file():
        return sorted(out.glob("*.png"))
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("*.png"):
        old.unlink()
    env = {**os.environ, "MPLBACKEND": "Agg", "OPENBLAS_NUM_THREADS": "1"}
    env["PYTHONPATH"] = os.pathsep.join([str(script.parents[1]), env.get("PYTHONPATH", "")])
    proc = subprocess.run(
        [sys.executable, str(script), *(a.format(out=out) for a in args)],
        cwd=out,
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    if proc.returncode != 0:
        msg = f"examples/{script.name} failed:\n{proc.stderr[-2000:]}"
        raise ExtensionError(msg)
    (out / "output.txt").write_text(proc.stdout.replace(str(out), "."), encoding="utf-8")
    done.write_text(stamp)
    return sorted(out.glob("*.png"))


def page(script: Path, pictures: list[str], output: str | None) -> str:
    """The Markdown page of one example."""
    lines = [f"# {title(script)}", "", f"`examples/{script.name}`"]
    if script.stem in NOTES:
        lines += ["", NOTES[script.stem]]
    for picture in pictures:
        lines += ["", f"![{script.stem}]({picture})"]
    if output:
        lines += ["", "What it printed at this build:", "", "```text", output.rstrip(), "```"]
    lines += [
        "",
        f"```{{literalinclude}} ../../../examples/{script.name}",
        ":language: python",
        "```",
        "",
    ]
    return "\n".join(lines)


def write_pages(app: Sphinx) -> None:
    srcdir = Path(app.srcdir)
    examples = sorted((srcdir.parent / "examples").glob("*.py"))
    missing = sorted({s.stem for s in examples} - PICTURES.keys())
    if missing:
        msg = f"docs/_ext/example_pages.py: no entry in PICTURES for examples {missing}"
        raise ExtensionError(msg)
    out = srcdir / FOLDER
    out.mkdir(parents=True, exist_ok=True)
    entries = []
    for script in examples:
        pictures = [f"../../{p}" for p in PICTURES[script.stem]]
        output = None
        if script.stem in RUN:
            made = run(script, RUN[script.stem], out / script.stem)
            pictures += [f"{script.stem}/{p.name}" for p in made]
            output = (out / script.stem / "output.txt").read_text(encoding="utf-8")
        text = page(script, pictures, output)
        target = out / f"{script.stem}.md"
        if not target.is_file() or target.read_text(encoding="utf-8") != text:
            target.write_text(text, encoding="utf-8")
        entries.append(script.stem)
    index = [
        "# Gallery of examples",
        "",
        "Every script of `examples/` with its picture and its code. The pictures are the ones",
        "committed in `docs/` (each script regenerates its own: `python examples/NAME.py`); the",
        "scripts that take seconds are run at this build, and their pictures and output are",
        "that run's.",
        "",
        "```{toctree}",
        ":maxdepth: 1",
        "",
        *entries,
        "```",
        "",
    ]
    (out / "index.md").write_text("\n".join(index), encoding="utf-8")


def setup(app: Sphinx) -> dict[str, bool]:
    app.connect("builder-inited", write_pages)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
