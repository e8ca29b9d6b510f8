"""LAMMPS, loaded without a single environment variable set by the user.

The PyPI ``lammps`` wheel links against ``libmpi.so.12``, which the ``mpich`` wheel ships in the
environment's ``lib/`` folder, off the loader's path. :func:`lammps_instance` loads that
library by its path in the ``mpich`` distribution's own file list (globally, so that LAMMPS's
symbols resolve against it) before ``lammps`` is imported, and then starts a LAMMPS instance
that writes no log and prints nothing.

LAMMPS is GPL-2.0 and optional: the ``[particles]`` extra installs it
(``pip install -e ".[particles]"``); without it, :class:`MissingLammpsError` says so in one line.
"""

from __future__ import annotations

import ctypes
import importlib.metadata
from functools import cache
from typing import Any

EXTRA = 'pip install -e ".[particles]"'
"""The command that installs the optional particle engine."""

REQUIRED_STYLES = (
    ("pair", "gran/hooke"),
    ("fix", "deform"),
    ("fix", "enforce2d"),
    ("fix", "nve/sphere"),
    ("compute", "temp/deform"),
    ("compute", "rdf"),
)
"""The LAMMPS styles the particle runs use (GRANULAR package and the core)."""


class MissingLammpsError(ImportError):
    """LAMMPS (or its MPI library) is not installed, or lacks a style the runs need."""


@cache
def _load_mpi() -> None:
    """Load the mpich wheel's ``libmpi.so.12`` globally (once per process)."""
    try:
        files = importlib.metadata.distribution("mpich").files or []
    except importlib.metadata.PackageNotFoundError as error:
        msg = f"the particle engine needs the mpich wheel beside lammps: {EXTRA}"
        raise MissingLammpsError(msg) from error
    paths = [f.locate() for f in files if f.name == "libmpi.so.12"]
    if not paths:
        msg = f"the mpich wheel has no libmpi.so.12 (reinstall it: {EXTRA})"
        raise MissingLammpsError(msg)
    ctypes.CDLL(str(paths[0]), mode=ctypes.RTLD_GLOBAL)


def lammps_module() -> Any:
    """The ``lammps`` Python module, its MPI library loaded first."""
    _load_mpi()
    try:
        import lammps
    except ImportError as error:
        msg = f"the particle engine needs LAMMPS (GPL-2.0, optional): {EXTRA}"
        raise MissingLammpsError(msg) from error
    return lammps


def lammps_instance(threads: int = 1) -> Any:
    """A silent LAMMPS instance (no log file, no screen output) that has every style of
    :data:`REQUIRED_STYLES`; with ``threads`` > 1 the OPENMP versions of the styles run on
    that many threads."""
    args = ["-log", "none", "-screen", "none", "-nocite"]
    if threads > 1:
        args += ["-pk", "omp", str(threads), "-sf", "omp"]
    lmp = lammps_module().lammps(cmdargs=args)
    missing = [
        f"{kind} {style}" for kind, style in REQUIRED_STYLES if not lmp.has_style(kind, style)
    ]
    if missing:
        lmp.close()
        msg = f"this LAMMPS build lacks {', '.join(missing)} (the PyPI wheel has them: {EXTRA})"
        raise MissingLammpsError(msg)
    return lmp
