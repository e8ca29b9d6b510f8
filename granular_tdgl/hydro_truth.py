"""The hydrodynamics' verdict for :mod:`granular_tdgl.problem` and :mod:`granular_tdgl.box_job`:
:func:`granular_tdgl.compare.verdict.point_line`."""

from .compare.verdict import point_line

__all__ = ["point_line"]
