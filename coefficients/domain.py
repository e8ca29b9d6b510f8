"""The domain of the granular parameters (e, ν0, ε) and of the scaled wave number q.

:data:`GRANULAR_DOMAIN` is used by :class:`coefficients.GranularShear`, scenes and the command
line; :func:`check_wavenumber` is the domain of every ``q=`` (:class:`~coefficients.GranularShear`,
:class:`hydro.LayeringDNS` and the command line). The checks themselves are
:mod:`foundation.checks`.
"""

from __future__ import annotations

import numpy as np

from foundation.checks import Interval, check_interval, refuse_non_numbers

NU_MAX = 0.7
"""Top of the validity of Henderson's g(ν) (eq:radial): the granular ν0 of the default closure
lies below it (another g has its own top, :attr:`coefficients.closure.Closure.nu_max`)."""

NU_MIN = 1e-12
"""Smallest ν0 (docs/errata.md, "Lower ends of ν0, ε and q"). The dilute base state is hot,
θ0 ≈ 0.4/ν0², and the closed forms carry powers of it (γ̄ ∝ θ0⁻⁵): every number of the
coefficient table is finite, without a floating-point warning, down to ν0 = 1e-16 at every
corner of the domain (e → 0 or 1, ε = 1e-6 … 1, q = 1e-6 … π/ε); the first failures are the
LAPACK q_c at ν0 = 1.1e-16 (e = 0.99, ε = 1) and overflows below 3e-20. The bound keeps four
decades from them."""

EPS_MAX = 1.0
"""Largest ε the theory is used at: an expansion in small ε (docs/errata.md, "Valid range of
ε"). Up to ε = 1 the closed forms and the LAPACK route agree in d̄, β̄, γ̄ within 0.7 %
(e = 0.99, ν0 = 0.35 … 0.6); at ε = 3 they differ by up to 5 %, at ε = 10 by up to 55 %, and
at ε = 10³ by orders of magnitude."""

EPS_MIN = 1e-6
"""Smallest ε: the LAPACK route, the independent check of every closed form, resolves the
growth rate ε²σ of entries of order one only down to here (docs/errata.md, "Lower ends of ν0,
ε and q"). At e = 0.99, ν0 = 0.4 its q_c is 0.05957 at ε = 1e-3 … 1e-6, 0.0604 at 1e-7, 0.0666
at 1e-8 and NaN at 1e-13."""

Q_MIN = 1e-6
"""Smallest scaled wave number q: below it the LAPACK route loses its digits (relative
difference to the closed forms in d̄, β̄, γ̄: ~1e-5 at q = 1e-6, 1e-3 at 1e-7, 1e-2 to 1 at
1e-8, for ε = 1e-3 … 1 and ν0 = 0.1 … 0.6), and the closed forms fail at q ≈ 1e-20."""

GRANULAR_DOMAIN: dict[str, Interval] = {
    "e": Interval(0.0, 1.0, closed_high=True),
    "nu0": Interval(NU_MIN, NU_MAX, closed_low=True),
    "eps": Interval(EPS_MIN, EPS_MAX, closed_low=True, closed_high=True),
}
"""The domain of the granular parameters: restitution e, area fraction ν0, shear rate ε."""


def check_parameter(name: str, value: object) -> np.ndarray:
    """A granular parameter (``"e"``, ``"nu0"``, ``"eps"``) checked against its domain."""
    return check_interval(name, value, GRANULAR_DOMAIN[name])


def check_wavenumber(name: str, q: object, eps: object) -> np.ndarray:
    """The scaled layering wave number, Q_MIN ≤ q and εq < π, as a float array.

    k = εq is the wave number in inverse particle diameters (eq:long_scales_d): εq < π is a
    wavelength 2π/(εq) longer than two particle diameters, below which a continuum field has
    no meaning (and the pseudo-spectral grid of :mod:`hydro` none either). :data:`Q_MIN` is
    where the LAPACK route stops resolving the closed forms.

    Args:
        name: the argument's name, for the message.
        q: the wave number (number or array; broadcasts with ``eps``).
        eps: the shear rate ε (checked elsewhere).

    Raises:
        TypeError, ValueError: naming ``name``, the offending value and the valid range.
    """
    refuse_non_numbers(name, q)
    if np.iscomplexobj(q):
        msg = f"{name} = {q!r} must be real"
        raise ValueError(msg)
    q = np.asarray(q, dtype=float)
    q_b, top = np.broadcast_arrays(q, np.pi / np.asarray(eps, dtype=float))
    bad = ~((q_b >= Q_MIN) & (q_b < top))  # NaN too
    if np.any(bad):
        value, high = float(q_b[bad].flat[0]), float(top[bad].flat[0])
        where = "" if q_b.ndim == 0 else f" (first bad element of {q_b.size})"
        msg = (
            f"{name} = {value!r}{where} is outside the valid range [{Q_MIN:g}, π/ε = {high:.6g}) "
            "(εq < π: a layering wavelength longer than 2 particle diameters)"
        )
        raise ValueError(msg)
    return q
