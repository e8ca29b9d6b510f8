"""Linear and weakly nonlinear theory of 2D sheared granular flow (Saitoh & Hayakawa 2011)."""

from .tdgl_coefficients import TDGLCoefficients

__all__ = ["TDGLCoefficients"]
