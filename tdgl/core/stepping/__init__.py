"""Time integration: one stepper contract, one step-size controller, schemes in a registry.

The controller is the TDGL's :class:`foundation.stepper.Stepper` (the project's contract);
importing this package registers every scheme in :data:`foundation.stepper.STEPPERS`, run by
:class:`Controller`.

``contract`` (what a scheme supplies and the controller guarantees; the registry
:data:`SCHEMES`, :class:`StepControl`, :class:`StepStatistics`) → ``controller`` (the one
accept/reject/grow rule, step rounding, bounds, ``max_steps``, collapse) → ``exponential``
(the step-mean operator, the φ-weight cache and spare arrays of the exponential schemes) →
the schemes, registered by name on import: ``etdrk4`` (Cox–Matthews ETDRK4), ``etd35``
(Whalen–Brio–Moloney ETD(3,5)), ``dop853`` (explicit Dormand–Prince 8(5,3)), ``lawson8``
(Dormand–Prince 8(5,3) with the integrating factor, for mildly stiff problems); ``choice``
(``scheme="auto"``, the default: ETDRK4 or Lawson8 chosen per problem before the first
step); ``causes`` names what a blow-up is blamed on.
"""

from __future__ import annotations

from collections.abc import Callable

from foundation.stepper import register

from ..spectral import SpectralProblem
from . import dop853, etd35, etdrk4, lawson  # noqa: F401  (register the schemes)
from .choice import AUTO, Choice, scheme_arrays
from .contract import (
    DEFAULT,
    SCHEMES,
    Scheme,
    StepControl,
    StepStatistics,
    Trial,
    scheme,
    scheme_names,
)
from .controller import Controller

for _name in SCHEMES:
    register(_name, Controller)


def integrator(
    name: str,
    problem: SpectralProblem,
    control: StepControl,
    drop_time: float = float("inf"),
    describe_cause: Callable[[float], str] | None = None,
) -> Controller:
    """The controller of the scheme ``name`` on ``problem`` (its ``scheme`` and ``statistics``
    are attributes); ``describe_cause`` defaults to an empty cause."""
    statistics = StepStatistics()
    stepper = scheme(name)(problem, control, statistics, drop_time)
    return Controller(stepper, control, statistics, describe_cause or (lambda t: ""))


__all__ = [
    "AUTO",
    "DEFAULT",
    "SCHEMES",
    "Choice",
    "Controller",
    "Scheme",
    "StepControl",
    "StepStatistics",
    "Trial",
    "integrator",
    "scheme",
    "scheme_arrays",
    "scheme_names",
]
