"""`ShearingBoxDNS`: the direct simulation of eq:hy1–eq:hy4 in a 2D periodic shearing box.

The discretisation (:class:`hydro.box_discretisation.BoxDiscretisation`: the sheared grid, the
right-hand side, the 4×4 blocks of each mode, the fields :data:`FIELDS`) together with its
time integration (:func:`hydro.box_integrate.run`).
"""

from __future__ import annotations

import numpy as np

from .box_discretisation import FIELDS, STATE_BYTES, BoxDiscretisation
from .box_integrate import BoxRun, run

__all__ = ["FIELDS", "STATE_BYTES", "ShearingBoxDNS"]


class ShearingBoxDNS(BoxDiscretisation):
    """The shearing-box discretisation with its runs (arguments of
    :class:`~hydro.box_discretisation.BoxDiscretisation`)."""

    def run(
        self,
        initial: dict[str, np.ndarray],
        tau_end: float,
        outputs: list[float] | np.ndarray,
        **options: object,
    ) -> BoxRun:
        """Integrate from the primitive deviations ``initial`` (laboratory frame, τ = 0) to
        ``tau_end``, with the fields at ``outputs``: :func:`hydro.box_integrate.run` (its
        options: ``rtol``, ``atol``, ``h0``, ``scheme``, ``progress``)."""
        return run(self, initial, tau_end, outputs, **options)
