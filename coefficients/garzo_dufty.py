"""Garzó & Dufty's inelastic Enskog closure for hard disks (``transport="garzo-dufty"``).

V. Garzó and J. W. Dufty, Phys. Rev. E 59, 5895 (1999) ("GD99"): the revised Enskog equation
solved by the Chapman–Enskog method to Navier–Stokes order in the standard first Sonine
approximation, for d dimensions; here d = 2 (φ = ν, χ = g(ν), α = e). Their reduced
coefficients are

    c* = 32(1 − α)(1 − 2α²)/[9 + 24d + (8d − 41)α + 30α²(1 − α)]       (the HCS cumulant, 2a2)
    ζ0* = (d + 2)/(4d) χ(1 − α²)(1 + 3c*/32)                            (cooling rate / ν0)
    p* = 1 + 2^{d−2}(1 + α)φχ
    ν_η* = 3/(4d) χ(1 − α + 2d/3)(1 + α)(1 − c*/64)
    η_k* = [1 − 2^{d−2}/(d + 2) (1 + α)(1 − 3α)φχ]/(ν_η* − ζ0*/2)
    λ* = 2^{2d+1}/(π(d + 2)) φ²χ(1 + α)(1 − c*/32)                       (bulk viscosity)
    η* = η_k*[1 + 2^{d−1}/(d + 2) φχ(1 + α)] + d/(d + 2) λ*
    ν_κ* = (1 + α)/d χ[(d − 1)/2 + 3(d + 8)(1 − α)/16 + (4 + 5d − 3(4 − d)α)c*/1024]
    κ_k* = (d − 1)/d [1 + (1 + p*)c*/2 + 3·2^{d−3}/(d + 2) φχ(1 + α)²
           (2α − 1 + ((1 + α)/2 − (d + 2)/(3(1 + α)))c*)]/(ν_κ* − 2ζ0*)
    κ* = κ_k*[1 + 3·2^{d−2}/(d + 2) φχ(1 + α)]
         + 2^{2d+1}(d − 1)/((d + 2)²π) φ²χ(1 + α)(1 + 7c*/32)
    μ_k* = 2[(1 + φ∂_φ ln χ)ζ0*κ_k* + (d − 1)/(2d) (p* + φ∂_φ p*)c*
           − 3·2^{d−2}(d − 1)/(d(d + 2)) (1 + φ/2 ∂_φ ln χ)φχ(1 + α)
             (α(1 − α) + (2(d − 1)/3 + α(1 − α))c*/4)]/(2ν_κ* − 3ζ0*)
    μ* = μ_k*[1 + 3·2^{d−2}/(d + 2) φχ(1 + α)]
    ζ_U ⊇ ζ10 = −3·2^{d−2}/d φχ(1 − α²)                                  (∇·U part of ζ)

with η = η0η*, κ = κ0κ*, μ = (Tκ0/n)μ*, η0 = (d + 2)Γ(d/2)√(mT)/(8π^{(d−1)/2}σ^{d−1}),
κ0 = d(d + 2)η0/(2(d − 1)m), ν0 = nT/η0, ζ = ν0ζ0* + ζ_U ∇·U. What is checked, and how:
every line but ζ10 is the first Sonine Chapman–Enskog solution of the inelastic Enskog
equation, evaluated by quadrature at d = 2 and d = 3 (tests/coefficients/
garzo_dufty_quadrature.py, derived in docs/garzo_dufty_d2.md): each collision frequency,
source and collisional-transfer integral, linearised in a2 = c*/2 as GD99 do and split into
its a2⁰ and a2¹ parts, equals its term above to round-off at both d, and η*, κ*, μ*, λ*, ζ0*,
c* of this module equal the quadrature's for e = 0.5–0.99, ν = 0.05–0.6
(tests/coefficients/test_garzo_dufty_d2.py). At d = 3 the lines are, term by term, the GD99
transcription of MFIX (its ``GD_99`` kinetic theory, with ∂_φ ln χ where its μ has ∂_φ χ),
which the quadrature reproduces; at d = 2 and α = 1 η*, κ*, λ* are Gass's Enskog
coefficients of hard disks (= Table tab:subfunctions at e = 1,
tests/coefficients/test_closures.py); ζ10 reproduces the ∇·v part of eq:chi and of Lun et
al.'s 3D rate. The d-dependence written for κ_k*'s O(c*) collisional term ((d + 2)/(3(1 + α)),
5/(3(1 + α)) at d = 3) and for μ's last bracket (3·2^{d−2}(d − 1)/(d(d + 2)) and 2(d − 1)/3,
4/5 and 4/3 at d = 3) is established at d = 2 and 3 only. Left out: ζ11 c_D, the part of ζ_U
from the first-order distribution (its expression could not be obtained here; it is
O((1 − α)²) in ζ_U). docs/hydro.md, "Closures", summarises the closure.

In the paper's units (:mod:`coefficients.transport`; m = σ = 1, speeds in U/2, so
n = 4ν/π, T = θ/2, stresses scaled by π/4) these become p* = ν[1 + (1 + e)νg]/2 (Table 1's),
ξ* = √(π/2)λ*/8, η* = √(π/2)η*/4, κ* = √(π/2)κ*/4, λ* = √(π/2)μ*/(4ν) and the dissipation
χ = νθζ/2 = D_χ[χ0*θ^{3/2} − χ1*θ ∇·v] with χ0* = 2ν²g(1 + 3c*/32)/√(2π), χ1* = 3ν²g/4
per unit of D_χ = 1 − e² (ε² in the paper's hydrodynamic limit). At e = 1 η*, κ*, ξ*, p*
equal Table 1's exactly; χ0*, χ1* are twice eq:chi's (docs/errata.md, "eq:chi").

Every function is written with ``+ − × ÷ **`` so that it evaluates on arrays (real or
complex) and on :class:`~foundation.jets.Jet` series; the μ-type coefficient contains
dg/dν, so :func:`lambda_star` takes a jet and returns one one order shorter (like
:func:`coefficients.transport.lambda_star`).
"""

from __future__ import annotations

import numpy as np

from foundation.jets import Jet

from .radial import RadialDistribution, Value

SQRT_2PI = np.sqrt(2.0 * np.pi)
SQRT_PI_2 = np.sqrt(np.pi / 2.0)


def c_star(e: np.ndarray | float) -> np.ndarray | float:
    """c* = 2a2 of the homogeneous cooling state for d = 2: 32(1 − α)(1 − 2α²)/(57 − 25α +
    30α²(1 − α))."""
    return 32.0 * (1.0 - e) * (1.0 - 2.0 * e * e) / (57.0 - 25.0 * e + 30.0 * e * e * (1.0 - e))


def zeta0_reduced(gv: Value, e: np.ndarray | float) -> Value:
    """ζ0* = ζ^(0)/ν0 = χ(1 − α²)(1 + 3c*/32)/2 (d = 2)."""
    return 0.5 * gv * (1.0 - e * e) * (1.0 + 3.0 * c_star(e) / 32.0)


def _nu_eta(gv: Value, e: np.ndarray | float) -> Value:
    """ν_η* = χ(7 − 3α)(1 + α)(1 − c*/64)/8 (d = 2)."""
    return gv * (7.0 - 3.0 * e) * (1.0 + e) * (1.0 - c_star(e) / 64.0) / 8.0


def _nu_kappa(gv: Value, e: np.ndarray | float) -> Value:
    """ν_κ* = (1 + α)χ[1/2 + 15(1 − α)/8 + (14 − 6α)c*/1024]/2 (d = 2)."""
    return (
        0.5
        * (1.0 + e)
        * gv
        * (0.5 + 15.0 * (1.0 - e) / 8.0 + (14.0 - 6.0 * e) * c_star(e) / 1024.0)
    )


def _pressure_reduced(nu: Value, gv: Value, e: np.ndarray | float) -> Value:
    """p* = p/(nT) = 1 + (1 + α)φχ (d = 2)."""
    return 1.0 + (1.0 + e) * nu * gv


def _bulk(nu: Value, gv: Value, e: np.ndarray | float) -> Value:
    """λ*/η0 (bulk viscosity) = (8/π)φ²χ(1 + α)(1 − c*/32) (d = 2)."""
    return 8.0 / np.pi * nu * nu * gv * (1.0 + e) * (1.0 - c_star(e) / 32.0)


def bulk_reduced(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """λ*/η0, the bulk viscosity in GD99's units."""
    return _bulk(nu, g(nu), e)


def eta_reduced(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """η* = η/η0 (d = 2): η_k*[1 + φχ(1 + α)/2] + λ*/2."""
    gv = g(nu)
    kinetic = (1.0 - 0.25 * (1.0 + e) * (1.0 - 3.0 * e) * nu * gv) / (
        _nu_eta(gv, e) - 0.5 * zeta0_reduced(gv, e)
    )
    return kinetic * (1.0 + 0.5 * nu * gv * (1.0 + e)) + 0.5 * _bulk(nu, gv, e)


def _kappa_kinetic(nu: Value, gv: Value, e: np.ndarray | float) -> Value:
    """κ_k* (d = 2): [1 + (1 + p*)c*/2 + (3/8)φχ(1 + α)²(2α − 1 + ((1 + α)/2 −
    4/(3(1 + α)))c*)]/(2(ν_κ* − 2ζ0*))."""
    c = c_star(e)
    collisional = (
        3.0
        / 8.0
        * nu
        * gv
        * (1.0 + e) ** 2
        * (2.0 * e - 1.0 + (0.5 * (1.0 + e) - 4.0 / (3.0 * (1.0 + e))) * c)
    )
    bracket = 1.0 + 0.5 * (1.0 + _pressure_reduced(nu, gv, e)) * c + collisional
    return 0.5 * bracket / (_nu_kappa(gv, e) - 2.0 * zeta0_reduced(gv, e))


def kappa_reduced(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """κ* = κ/κ0 (d = 2): κ_k*[1 + 3φχ(1 + α)/4] + (2/π)φ²χ(1 + α)(1 + 7c*/32)."""
    gv = g(nu)
    return _kappa_kinetic(nu, gv, e) * (
        1.0 + 0.75 * nu * gv * (1.0 + e)
    ) + 2.0 / np.pi * nu * nu * gv * (1.0 + e) * (1.0 + 7.0 * c_star(e) / 32.0)


def mu_reduced(nu: Jet, e: np.ndarray | float, g: RadialDistribution) -> Jet:
    """μ* = nμ/(Tκ0) (d = 2), with the last bracket −(3/8)(1 + φ∂_φ ln χ/2)φχ(1 + α)(α(1 − α)
    + (2/3 + α(1 − α))c*/4). It contains dχ/dφ, so ``nu`` must be a :class:`Jet` (the result
    is one order shorter)."""
    gj = g(nu)
    order = nu.order - 1
    phi, gv, dg = nu.truncate(order), gj.truncate(order), gj.derivative()
    c = c_star(e)
    zeta = zeta0_reduced(gv, e)
    dlng = dg / gv
    pressure = _pressure_reduced(phi, gv, e)
    dpressure = (1.0 + e) * (gv + phi * dg)
    inelastic = e * (1.0 - e) + 0.25 * (2.0 / 3.0 + e * (1.0 - e)) * c
    bracket = (
        (1.0 + phi * dlng) * zeta * _kappa_kinetic(phi, gv, e)
        + 0.25 * (pressure + phi * dpressure) * c
        - 0.375 * (1.0 + 0.5 * phi * dlng) * phi * gv * (1.0 + e) * inelastic
    )
    kinetic = 2.0 * bracket / (2.0 * _nu_kappa(gv, e) - 3.0 * zeta)
    return kinetic * (1.0 + 0.75 * phi * gv * (1.0 + e))


# --- the closure in the paper's units (coefficients.transport's signatures) -------------------
def xi_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """Bulk viscosity ξ* = √(π/2)λ*/8 = (1 + e)ν²g(1 − c*/32)/√(2π)."""
    return 0.125 * SQRT_PI_2 * bulk_reduced(nu, e, g)


def eta_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """Shear viscosity η* = √(π/2)η*_GD/4."""
    return 0.25 * SQRT_PI_2 * eta_reduced(nu, e, g)


def kappa_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """Heat conductivity κ* = √(π/2)κ*_GD/4."""
    return 0.25 * SQRT_PI_2 * kappa_reduced(nu, e, g)


def lambda_star(nu: Jet, e: np.ndarray | float, g: RadialDistribution) -> Jet:
    """Density-gradient heat-flux coefficient λ* = √(π/2)μ*/(4ν) (a jet one order shorter)."""
    return 0.25 * SQRT_PI_2 * mu_reduced(nu, e, g) / nu.truncate(nu.order - 1)


def chi0_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """χ0* = 2ν²g(1 + 3c*/32)/√(2π): the θ^{3/2} part of χ per unit of D_χ."""
    return 2.0 * nu * nu * g(nu) * (1.0 + 3.0 * c_star(e) / 32.0) / SQRT_2PI


def chi1_star(nu: Value, e: np.ndarray | float, g: RadialDistribution) -> Value:
    """χ1* = 3ν²g/4: minus the θ∇·v part of χ per unit of D_χ (from ζ10; ``e`` unused, ζ11
    left out, module docstring)."""
    del e
    return 0.75 * nu * nu * g(nu)
