"""The optional extras of pyproject.toml, for the one line a command prints when one is
missing: the module, the extra that brings it and the pip command that installs it."""

from __future__ import annotations

EXTRAS = {
    "dask": "sweep",
    "distributed": "sweep",
    "pandas": "sweep",
    "lammps": "particles",
    "mpich": "particles",
}
"""Top-level module -> the extra (``[project.optional-dependencies]``) that installs it."""


def missing_extra(err: BaseException) -> str | None:
    """The one line for a module of an optional extra that is not installed (the library's own
    message if it names the pip command already); None for any other error."""
    if not isinstance(err, ImportError):
        return None
    if "pip install" in str(err):
        return " ".join(str(err).split())
    module = (err.name or "").partition(".")[0]
    if module not in EXTRAS:
        return None
    extra = EXTRAS[module]
    return (
        f"{module} is not installed; it comes with the {extra!r} extra: "
        f'pip install -e ".[{extra}]" (in the checkout)'
    )
