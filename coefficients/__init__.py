"""Linear and weakly nonlinear theory of 2D sheared granular flow (Saitoh & Hayakawa 2011).

``GranularShear(e, nu0, eps)`` computes, from the hydrodynamic parameters, every quantity of
the paper's Sections 2–4 and Appendices A–D, each closed form beside its numerical twin; the
constitutive closure (g(ν), transport functions, dissipation) is a choice,
``GranularShear(e, nu0, eps, g="luding", transport="garzo-dufty")`` (:class:`Closure`).
Pure numpy/scipy: importing this package does not import py-pde or numba.
"""

from .closure import TRANSPORTS, Closure
from .flow import AmplitudeCoefficients, GranularShear, NoCriticalWavenumberError
from .layering import Eigenvectors
from .radial import (
    RADIAL_DISTRIBUTIONS,
    g_henderson,
    g_luding,
    g_scaled_particle,
    g_torquato,
)
from .tdgl_coefficients import TDGLCoefficients

__all__ = [
    "RADIAL_DISTRIBUTIONS",
    "TRANSPORTS",
    "AmplitudeCoefficients",
    "Closure",
    "Eigenvectors",
    "GranularShear",
    "NoCriticalWavenumberError",
    "TDGLCoefficients",
    "g_henderson",
    "g_luding",
    "g_scaled_particle",
    "g_torquato",
]
