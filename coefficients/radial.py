"""The radial distribution function at contact g(ν) of hard disks: the choices and their range.

Every g here is written with ``+ − × ÷ **`` and :func:`numpy.exp` only, so that it evaluates
on numpy arrays (real or complex, for the complex-step Jacobian of :mod:`hydro`) and on
:class:`~foundation.jets.Jet` Taylor series (Appendix ap:Taylor's coefficients, exactly).
A g that is pieced (:func:`g_torquato`) selects its branch by the (real part of the) value of
ν, coefficient by coefficient, so a jet at ν0 is the Taylor series of the branch ν0 lies on
(the lower one at the joint).

For hard disks the equation of state is Z = p/(nT) = 1 + 2νg(ν); the exact virial series is
Z = 1 + 2ν + 4(B3/B2²)ν² + 8(B4/B2³)ν³ + …, B3/B2² = 4/3 − √3/π (Tonks; Hemmer), so
g(ν) = 1 + (8/3 − 2√3/π)ν + O(ν²) = 1 + 1.564008ν + … .

:data:`VALIDITY` is the top of each g's range: where the direct simulation stops
(:func:`hydro.integrate.run`), where a steady state is flagged ``outside_validity`` and the
largest ν0 a :class:`~coefficients.GranularShear` accepts.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from coefficients.domain import NU_MAX
from foundation.jets import Jet

Value = np.ndarray | float | complex | Jet
RadialDistribution = Callable[[Value], Value]

NU_FREEZING = 0.69
"""ν_f of :func:`g_torquato`: the freezing point of hard disks, where Henderson's form ends."""
NU_RANDOM_CLOSE = 0.82
"""ν_c of :func:`g_torquato`: random close packing of disks, the pole of its dense branch."""
NU_HEXAGONAL = float(np.pi / (2.0 * np.sqrt(3.0)))
"""Hexagonal close packing π/(2√3) = 0.9069, the pole of :func:`g_luding`."""
LUDING_NU_C = 0.7
"""ν_c of Luding's merit function m(ν) (the centre of the fluid–solid crossover)."""
LUDING_M0 = 0.0111
"""m0 of Luding's merit function (the width of the crossover)."""
LUDING_C1 = -0.04
"""c1 of Luding's h(x) = 1 + c1 x + c3 x³ (dense branch)."""
LUDING_C3 = 3.25
"""c3 of Luding's h(x)."""
LUDING_DILUTE = 0.3
"""Below this ν the dense branch's weight m(ν) < 3e-16 and :func:`g_luding` is its fluid branch:
the dense term has a pole at ν = 0 (Z_d(0) ≠ 1) whose Taylor coefficients, times m ≈ 4e-28,
would still swamp a jet's higher coefficients at ν0 ≲ 1e-3."""


def g_henderson(nu: Value) -> Value:
    """Henderson's contact value for hard disks, eq:radial: g = (1 − 7ν/16)/(1 − ν)².

    Valid for ν < 0.7 (the paper's default). Equivalent to the equation of state
    Z = (1 + ν²/8)/(1 − ν)² through Z = 1 + 2νg.
    """
    return (1.0 - 7.0 * nu / 16.0) / (1.0 - nu) ** 2


def g_scaled_particle(nu: Value) -> Value:
    """Scaled-particle theory for hard disks: g = (1 − ν/2)/(1 − ν)².

    Helfand, Frisch & Lebowitz, J. Chem. Phys. 34, 1037 (1961): Z = 1/(1 − ν)², with
    Z = 1 + 2νg. A published alternative to :func:`g_henderson`, slightly larger at contact.
    """
    return (1.0 - nu / 2.0) / (1.0 - nu) ** 2


def _branch(nu: Value, lower: Value, upper: Value, joint: float) -> Value:
    """``lower`` where ν ≤ joint, ``upper`` above (by the value of ν, coefficient by coefficient
    for a jet; by the real part for a complex step)."""
    if isinstance(nu, Jet):
        below = np.real(nu.c[0]) <= joint
        return Jet([np.where(below, a, b) for a, b in zip(lower.c, upper.c, strict=True)])
    return np.where(np.real(nu) <= joint, lower, upper)


def g_torquato(nu: Value) -> Value:
    """Torquato's contact value for disks: Henderson below freezing, a pole at random close
    packing above it.

    g = g_H(ν) for ν ≤ ν_f = 0.69 and g = g_H(ν_f)(ν_c − ν_f)/(ν_c − ν) for ν_f < ν < ν_c =
    0.82 (S. Torquato, Phys. Rev. E 51, 3170 (1995), for disks; the values of ν_f and ν_c as
    the issue states them). Continuous at ν_f, with a kink; diverges at ν_c.
    """
    g_f = g_henderson(NU_FREEZING)
    dense = g_f * (NU_RANDOM_CLOSE - NU_FREEZING) / (NU_RANDOM_CLOSE - nu)
    return _branch(nu, g_henderson(nu), dense, NU_FREEZING)


def g_luding_fluid(nu: Value) -> Value:
    """The fluid branch of Luding's equation of state: g4 = g_H − ν³/(128(1 − ν)⁴)."""
    return g_henderson(nu) - nu**3 / (128.0 * (1.0 - nu) ** 4)


def g_luding_dense(nu: Value) -> Value:
    """The dense branch, Z_d = 2ν_m h(ν_m − ν)/(ν_m − ν), as g = (Z_d − 1)/(2ν).

    h(x) = 1 + c1 x + c3 x³; near ν_m, Z_d → 2ν_m/(ν_m − ν), the free-volume divergence of a
    hexagonal solid of disks (Salsburg & Wood 1962).
    """
    x = NU_HEXAGONAL - nu
    h = 1.0 + LUDING_C1 * x + LUDING_C3 * x**3
    return (2.0 * NU_HEXAGONAL * h / x - 1.0) / (2.0 * nu)


def luding_merit(nu: Value) -> Value:
    """Luding's merit function m(ν) = 1/(1 + exp(−(ν − ν_c)/m0)), the weight of the dense
    branch."""
    return 1.0 / (1.0 + np.exp(-(nu - LUDING_NU_C) / LUDING_M0))


def g_luding(nu: Value) -> Value:
    """Luding's global equation of state of hard disks, from dilute to hexagonal packing.

    Z = 1 + 2νg with g = g4 + m(ν)(g_d − g4): the fluid branch g4 (:func:`g_luding_fluid`),
    the dense branch g_d (:func:`g_luding_dense`) and the merit function m
    (:func:`luding_merit`) with ν_c = 0.7, m0 = 0.0111, c1 = −0.04, c3 = 3.25 and
    ν_m = π/(2√3) (S. Luding, Phys. Rev. E 63, 042201 (2001); the constants as quoted in his
    later papers, not checked against the 2001 paper here: docs/hydro.md, "Closures").
    Diverges at hexagonal close packing. Below ν = 0.3 (:data:`LUDING_DILUTE`) the dense
    branch's weight is below round-off and g is the fluid branch alone.
    """
    fluid = g_luding_fluid(nu)
    return _branch(
        nu, fluid, fluid + luding_merit(nu) * (g_luding_dense(nu) - fluid), LUDING_DILUTE
    )


RADIAL_DISTRIBUTIONS: dict[str, RadialDistribution] = {
    "henderson": g_henderson,
    "scaled-particle": g_scaled_particle,
    "torquato": g_torquato,
    "luding": g_luding,
}
"""The named contact values (``GranularShear(g=NAME)``, a scene's ``model.g``, ``--g``)."""

VALIDITY: dict[str, float] = {
    "henderson": NU_MAX,
    "scaled-particle": NU_MAX,
    "torquato": NU_RANDOM_CLOSE,
    "luding": NU_HEXAGONAL,
}
"""Top of each g's range: the paper's ν < 0.7 for eq:radial (and for the scaled-particle form,
a fluid theory like it); the pole for Torquato's and Luding's, whose pressure diverges there."""

POLES: dict[str, float] = {
    "henderson": 1.0,
    "scaled-particle": 1.0,
    "torquato": NU_RANDOM_CLOSE,
    "luding": NU_HEXAGONAL,
}
"""Where each g diverges (a layer running into it ends a branch of steady states)."""
