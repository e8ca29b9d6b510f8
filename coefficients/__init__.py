"""Linear and weakly nonlinear theory of 2D sheared granular flow (Saitoh & Hayakawa 2011).

``GranularShear(e, nu0, eps)`` computes, from the hydrodynamic parameters, every quantity of
the paper's Sections 2–4 and Appendices A–D, each closed form beside its numerical twin.
Pure numpy/scipy: importing this package does not import py-pde or numba.
"""

from .flow import AmplitudeCoefficients, GranularShear, NoCriticalWavenumberError
from .layering import Eigenvectors
from .tdgl_coefficients import TDGLCoefficients
from .transport import RADIAL_DISTRIBUTIONS, g_henderson, g_scaled_particle

__all__ = [
    "RADIAL_DISTRIBUTIONS",
    "AmplitudeCoefficients",
    "Eigenvectors",
    "GranularShear",
    "NoCriticalWavenumberError",
    "TDGLCoefficients",
    "g_henderson",
    "g_scaled_particle",
]
