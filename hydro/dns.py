"""`LayeringDNS`: the direct simulation of eq:hy1–eq:hy4 for the layering geometry.

The discretisation (:class:`hydro.layering_discretisation.LayeringDiscretisation`: grid,
right-hand side, Jacobian, amplitude conventions) together with its numerical weakly nonlinear
reduction (:func:`hydro.reduction.landau`, computed once) and its time integration from the
slow manifold (:func:`hydro.integrate.run`).
"""

from __future__ import annotations

from .integrate import DNSRun, run
from .layering_discretisation import LayeringDiscretisation
from .reduction import LandauCoefficients, landau


class LayeringDNS(LayeringDiscretisation):
    """The layering discretisation with its reduction and runs (arguments of
    :class:`~hydro.layering_discretisation.LayeringDiscretisation`)."""

    _landau: LandauCoefficients | None = None

    def landau(self) -> LandauCoefficients:
        """The numerical weakly nonlinear reduction of this RHS (:func:`hydro.reduction.landau`,
        computed once)."""
        if self._landau is None:
            self._landau = landau(self)
        return self._landau

    def run(self, amplitude: float = 0.01, tau_end: float = 1.2e5, **options: object) -> DNSRun:
        """Integrate from the slow manifold, :func:`hydro.integrate.run` (options there), from
        this discretisation's reduction (:meth:`landau`)."""
        return run(self, amplitude, tau_end, reduction=LayeringDNS.landau, **options)
