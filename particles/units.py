r"""Grains and the paper in one set of units: T, p, −P_xy in m γ̇² d², and the paper's θ.

The particle runs measure the granular temperature T = m⟨|C|²⟩/2 per disk (C the velocity
relative to the uniform shear u_x = γ̇y) and the stresses per unit area, in units of m, d and
the shear rate γ̇: T* = T/(m γ̇² d²), P*_ij = P_ij d²/(m γ̇² d²) (d = 1).

The paper (Sec. 2 and Appendix ap:scaling) measures lengths in d, speeds in U/2 and masses in
m, with L the distance between the walls moving at ±U/2: γ̇ = U/L and ε = 2d/L, so
U/2 = γ̇ d/ε. Its momentum balance ν Dv/Dt = −∇·P (eq:hy2) makes its stresses those divided
by ρ_p (U/2)², ρ_p = 4m/(πd²) the mass per area of a disk (ρ = ρ_p ν). Its pressure,
P = p*(ν) θ with p* = ν[1 + (1 + e)νg]/2 (eq:stress, Table tab:subfunctions), equals the
Enskog pressure of disks n T [1 + (1 + e)νg], n = 4ν/(πd²), exactly when

    T = m (U/2)² θ / 2,   i.e.   T* = θ / (2ε²).

Then p* θ in the paper's units is p = (8/π) p*(ν) T* m γ̇², and the shear stress
−P_xy = η*(ν) θ^{1/2} ε/2 (eq:stress with D'_xy = ε/2) is −P*_xy = (2/π) η*(ν) (2T*)^{1/2}.
Uniform shear is stationary where the viscous heating balances the dissipation, which gives
θ0 (eq:theta0); with the dissipation prefactor D_χ = 1 − e² read literally (not ε², the
paper's hydrodynamic-limit scaling), θ0/ε² depends on e and ν0 only, and so does T*.
Each closure's prediction (:func:`predict`) is that balance, its p* and its η*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from coefficients.closure import Closure

EPS_REFERENCE = 1e-2
"""The ε at which θ0 is evaluated for a prediction (T* does not depend on it: θ0 ∝ ε²)."""


def theta_from_temperature(temperature: float, eps: float) -> float:
    """The paper's θ of a temperature T* = T/(m γ̇² d²) at shear rate ε: θ = 2ε²T*."""
    return 2.0 * eps * eps * temperature


def temperature_from_theta(theta: float, eps: float) -> float:
    """T* = θ/(2ε²)."""
    return theta / (2.0 * eps * eps)


def pressure_from_paper(p_star_theta: float, eps: float) -> float:
    """p/(m γ̇²) of the paper's P = p*θ (stresses in ρ_p (U/2)², U/2 = γ̇d/ε)."""
    return 4.0 / math.pi * p_star_theta / (eps * eps)


def pressure_to_paper(pressure: float, eps: float) -> float:
    """The paper's p*θ of p/(m γ̇²): the inverse of :func:`pressure_from_paper`."""
    return math.pi / 4.0 * pressure * eps * eps


@dataclass(frozen=True)
class Prediction:
    """A closure's uniform shear state in m γ̇² d² units.

    Attributes:
        g: the closure's g(ν) name; transport: its transport's name.
        temperature: T* = θ0/(2ε²) with D_χ = 1 − e².
        pressure: (8/π) p*(ν0) T*.
        shear_stress: −P*_xy = (2/π) η*(ν0) (2T*)^{1/2}.
        g_contact: g(ν0).
    """

    g: str
    transport: str
    temperature: float
    pressure: float
    shear_stress: float
    g_contact: float


def predict(closure: Closure, e: float, nu0: float) -> Prediction:
    """The uniform shear state that ``closure`` predicts for restitution e and area fraction
    ν0 (the module docstring derives each line)."""
    values = closure.values(np.asarray(nu0, dtype=float), e)
    theta = closure.theta0_literal(nu0, e, EPS_REFERENCE)
    temperature = float(temperature_from_theta(theta, EPS_REFERENCE))
    p_star = float(values["p"])
    eta = float(values["eta"])
    return Prediction(
        g=closure.g_name,
        transport=closure.transport,
        temperature=temperature,
        pressure=8.0 / math.pi * p_star * temperature,
        shear_stress=2.0 / math.pi * eta * math.sqrt(2.0 * temperature),
        g_contact=float(closure.g_function(nu0)),
    )
