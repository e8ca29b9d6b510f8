"""Transport functions of Table tab:subfunctions (the paper's closure, ``transport="paper"``).

Every function here is written once with ``+ - * / **`` only, so that it evaluates equally on
numpy arrays and on :class:`~foundation.jets.Jet` Taylor series (which is how Appendix
ap:Taylor's coefficients are obtained exactly). The restitution coefficient ``e`` may be an
array broadcasting against ν. The contact values g(ν) live in :mod:`coefficients.radial`
(re-exported here).
"""

from __future__ import annotations

import numpy as np

from foundation.jets import Jet

from .radial import RADIAL_DISTRIBUTIONS, RadialDistribution, g_henderson, g_scaled_particle

__all__ = [
    "RADIAL_DISTRIBUTIONS",
    "RadialDistribution",
    "eta_star",
    "g_henderson",
    "g_scaled_particle",
    "kappa_star",
    "lambda_star",
    "p_star",
    "theta0",
    "theta0_unscaled",
    "xi_star",
]

Value = np.ndarray | float | Jet

SQRT_2PI = np.sqrt(2.0 * np.pi)
SQRT_PI_2 = np.sqrt(np.pi / 2.0)


def p_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """Static pressure p*(ν) = ν[1 + (1 + e)νg]/2 (Table tab:subfunctions)."""
    return 0.5 * nu * (1.0 + (1.0 + e) * nu * g(nu))


def xi_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """Bulk viscosity ξ*(ν) = (1 + e)ν²g/√(2π) (Table tab:subfunctions)."""
    return (1.0 + e) * nu * nu * g(nu) / SQRT_2PI


def eta_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """Shear viscosity η*(ν) of Table tab:subfunctions."""
    gv = g(nu)
    return SQRT_PI_2 * (
        1.0 / (gv * (7.0 - 3.0 * e))
        + (1.0 + e) * (3.0 * e + 1.0) / (4.0 * (7.0 - 3.0 * e)) * nu
        + ((1.0 + e) * (3.0 * e - 1.0) / (8.0 * (7.0 - 3.0 * e)) + 1.0 / np.pi)
        * (1.0 + e)
        * nu
        * nu
        * gv
    )


def kappa_star(
    nu: Value, e: np.ndarray | float, g: RadialDistribution, form: str = "table"
) -> Value:
    """Heat conductivity κ*(ν).

    ``form="table"`` is Table tab:subfunctions, 9(1 + e)(2e − 1)/(32(19 − 15e)) in the last
    term; ``form="appendix"`` is eq:kappa of Appendix ap:scaling, with (1 + e)² there
    (docs/errata.md item 2). The paper's text uses the table.
    """
    if form == "table":
        restitution = 1.0 + e
    elif form == "appendix":
        restitution = (1.0 + e) ** 2
    else:
        msg = f"kappa form = {form!r} is not one of 'table', 'appendix'"
        raise ValueError(msg)
    gv = g(nu)
    return SQRT_2PI * (
        1.0 / (gv * (1.0 + e) * (19.0 - 15.0 * e))
        + 3.0 * (2.0 * e * e + e + 1.0) / (8.0 * (19.0 - 15.0 * e)) * nu
        + (9.0 * restitution * (2.0 * e - 1.0) / (32.0 * (19.0 - 15.0 * e)) + 1.0 / (4.0 * np.pi))
        * (1.0 + e)
        * nu
        * nu
        * gv
    )


def lambda_star(nu: Jet, e: np.ndarray | float, g: RadialDistribution) -> Jet:
    """Density-gradient heat-flux coefficient λ*(ν) of Table tab:subfunctions.

    It contains d(ν²g)/dν, so ``nu`` must be a :class:`Jet` (the result is one order shorter).
    """
    nu2g = nu * nu * g(nu)
    short = nu.truncate(nu.order - 1)
    prefactor = -SQRT_PI_2 * 3.0 * e * (1.0 - e) / (16.0 * (19.0 - 15.0 * e))
    return prefactor * (4.0 / (short * g(short)) + 3.0 * (1.0 + e)) * nu2g.derivative()


def theta0(nu0: np.ndarray | float, e: np.ndarray | float, g: RadialDistribution) -> np.ndarray:
    """Mean granular temperature in the hydrodynamic limit: eq:theta0 with 1 − e² = ε².

    θ0 = √(π/2) η*(ν0)/(ν0² g(ν0)). The paper scales 1 − e² = ε² "with the fixed θ0" right
    after eq:theta0, and its 𝓛0 (c1, c2, c3 of eq:L0) carries ε² where the dissipation has
    1 − e²: this θ0 is the one for which the printed 𝓛0 is the linearisation about a steady
    state (docs/errata.md). The restitution coefficient e still enters through Table 1.
    """
    return SQRT_PI_2 * eta_star(nu0, e, g) / (nu0**2 * g(nu0))


def theta0_unscaled(
    nu0: np.ndarray | float, e: np.ndarray | float, eps: np.ndarray | float, g: RadialDistribution
) -> np.ndarray | float:
    """eq:theta0 read with e and ε independent: √(π/2) ε² η*(ν0)/((1 − e²) ν0² g(ν0)).

    The balance of viscous heating and collisional loss for the literal dissipation (1 − e²).
    Combined with the printed 𝓛0 it is inconsistent unless 1 − e² = ε² (docs/errata.md).
    """
    return SQRT_PI_2 * eps**2 * eta_star(nu0, e, g) / ((1.0 - e**2) * nu0**2 * g(nu0))
