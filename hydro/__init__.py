"""Direct simulation of the granular hydrodynamics (eq:hy1–eq:hy4) in the layering geometry.

``LayeringDNS(flow, wavelengths, points)`` discretises eq:hy1–eq:hy4 with ∂x = 0 in the frame
co-moving with the uniform shear (flux form, Fourier pseudo-spectral in y); ``dns.landau()``
is the numerical weakly nonlinear reduction of the same right-hand side (cubic order, both
slavings, with its parts), :func:`normal_form` the same to fifth order; ``dns.run()``
integrates it from the slow manifold and :func:`fit_cubic` measures β on the trajectory;
:func:`tdgl_coefficients` returns the TDGL coefficients the hydrodynamics implies;
:func:`pressure_cubic` isolates where eq:N3 departs from it; :class:`LayerBranch` follows the
branches of steady layered states (:class:`SteadyLayers`, the steady equations with their
degeneracies removed) from their :func:`onsets` by the project's continuation engine.
numpy/scipy (and threadpoolctl: :mod:`hydro.blas` sets the BLAS threads of its dense linear
algebra); depends on :mod:`coefficients` and :mod:`continuation` only (docs/hydro.md). Every
dense operation is sized before it runs (:func:`hydro.layering_discretisation.dense_memory`,
refused beyond the memory limit).
"""

from .box_integrate import BoxRun
from .branches import LayerBranch, Onset, SteadyPoint, onsets
from .diagnosis import PressureCubic, pressure_cubic
from .dns import LayeringDNS
from .fit import CubicFit, TooFewSamplesError, fit_cubic
from .integrate import DNSRun
from .normal_form import NormalForm, normal_form
from .reduction import LandauCoefficients, Slaving
from .shearing_box import ShearingBoxDNS
from .steady import Setting, StateSummary, SteadyLayers
from .tdgl_coefficients import tdgl_coefficients

__all__ = [
    "BoxRun",
    "CubicFit",
    "DNSRun",
    "LandauCoefficients",
    "LayerBranch",
    "LayeringDNS",
    "NormalForm",
    "Onset",
    "PressureCubic",
    "Setting",
    "ShearingBoxDNS",
    "Slaving",
    "StateSummary",
    "SteadyLayers",
    "SteadyPoint",
    "TooFewSamplesError",
    "fit_cubic",
    "normal_form",
    "onsets",
    "pressure_cubic",
    "tdgl_coefficients",
]
