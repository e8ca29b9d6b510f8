"""TDGL amplitude equations of sheared granular flow, as py-pde PDEs, with a fast solver.

:class:`LayeringTDGL` (eq:red_TDGL3_layer, eq:GL5_red) and :class:`HybridTDGL`
(eq:hybrid_GL3_red, eq:hybrid_GL5_red) are py-pde PDEs; their ``solve`` registers the
spectral solver under the name "spectral" (the old name "etdrk4" works with a notice).

Two layers, each a sub-package that imports only the ones below it (and :mod:`coefficients`,
:mod:`continuation`, :mod:`foundation`):

* :mod:`tdgl.core` — the equations and the solver (py-pde, numba, scipy.fft);
* :mod:`tdgl.analysis` — steady states, plane waves, continuation and bifurcation sweeps
  (pure numpy/scipy, plots with matplotlib).

Scenes, runs, sweeps of runs and the command line are the application, :mod:`granular_tdgl`,
which imports this package and never the reverse.

Names are imported lazily (PEP 562), so that ``import tdgl.analysis.steady`` or the command
line's ``coefficients`` sub-command do not pay for importing py-pde and numba.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "AmplitudeStop": "core.errors",
    "BlowUpError": "core.errors",
    "IllPosedError": "core.errors",
    "HybridTDGL": "core.hybrid",
    "LayeringTDGL": "core.layering",
    "SpectralSolver": "core.solver",
    "solve": "core.solver",
    "WellPosedness": "core.wellposedness",
    "check_wellposed": "core.wellposedness",
    "HybridPlan": "core.wellposedness",
    "plan_hybrid": "core.wellposedness",
    "SteadyStates": "analysis.steady",
    "Bistability": "analysis.steady",
    "steady_states": "analysis.steady",
    "classify": "analysis.steady",
    "bistability": "analysis.steady",
    "homogeneous_eigenvalues": "analysis.steady",
    "PlaneWaves": "analysis.planewaves",
    "plane_waves": "analysis.planewaves",
    "eckhaus_band": "analysis.planewaves",
    "bloch_eigenvalues": "analysis.planewaves",
    "PeriodicProblem": "analysis.continuation",
    "solve_steady": "analysis.continuation",
    "continue_branch": "analysis.continuation",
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
