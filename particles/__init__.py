"""Grains: frictionless inelastic disks in uniform shear, run by LAMMPS, to hold the kinetic
theory's closures against.

* :mod:`particles.engine` — LAMMPS loaded from the optional ``[particles]`` extra;
* :mod:`particles.contact` — Hookean contacts with a given restitution;
* :mod:`particles.shear` — :class:`UniformShear`, the Lees–Edwards run in blocks;
* :mod:`particles.column` — :class:`~particles.column.ShearedColumn`, the same run in a box
  tall along the gradient, sampling the density's modes and profile (the layering
  instability);
* :mod:`particles.sampling` — equilibration and block-averaged error bars;
* :mod:`particles.units` — grains and the paper in one set of units, and each closure's
  prediction.

Imports :mod:`coefficients` and :mod:`foundation` only (never :mod:`tdgl` or :mod:`hydro`);
LAMMPS is imported only when a run starts.
"""

from .column import BandShape, ColumnSample, ShearedColumn, band_shape
from .contact import HookeanContact
from .sampling import Estimate, block_mean, equilibrated
from .shear import ShearBlock, Uniformity, UniformShear
from .units import Prediction, predict

__all__ = [
    "BandShape",
    "ColumnSample",
    "Estimate",
    "HookeanContact",
    "Prediction",
    "ShearBlock",
    "ShearedColumn",
    "UniformShear",
    "Uniformity",
    "band_shape",
    "block_mean",
    "equilibrated",
    "predict",
]
