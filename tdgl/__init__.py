"""TDGL amplitude equations of sheared granular flow, as py-pde PDEs, with a fast solver.

:class:`LayeringTDGL` (eq:red_TDGL3_layer, eq:GL5_red) and :class:`HybridTDGL`
(eq:hybrid_GL3_red, eq:hybrid_GL5_red) are py-pde PDEs; their ``solve`` registers the
ETDRK4 solver under the name "etdrk4" (:mod:`tdgl.etdrk4`, :mod:`tdgl.solver`). Steady
amplitudes, plane waves and continuation (:mod:`tdgl.steady`, :mod:`tdgl.planewaves`,
:mod:`tdgl.continuation`) are pure numpy/scipy.

Names are imported lazily (PEP 562), so that ``import tdgl.steady`` or the command line's
``coefficients`` sub-command do not pay for importing py-pde and numba.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "BlowUpError": "errors",
    "IllPosedError": "errors",
    "HybridTDGL": "hybrid",
    "LayeringTDGL": "layering",
    "ETDRK4Solver": "solver",
    "solve": "solver",
    "WellPosedness": "wellposedness",
    "check_wellposed": "wellposedness",
    "SteadyStates": "steady",
    "Bistability": "steady",
    "steady_states": "steady",
    "classify": "steady",
    "bistability": "steady",
    "homogeneous_eigenvalues": "steady",
    "PlaneWaves": "planewaves",
    "plane_waves": "planewaves",
    "eckhaus_band": "planewaves",
    "bloch_eigenvalues": "planewaves",
    "PeriodicProblem": "continuation",
    "solve_steady": "continuation",
    "continue_branch": "continuation",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    msg = f"module 'tdgl' has no attribute {name!r}"
    raise AttributeError(msg)


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
