"""GD99's first-Sonine Navier–Stokes coefficients by quadrature of the Enskog collision integrals.

An independent route to :mod:`coefficients.garzo_dufty` (docs/garzo_dufty_d2.md derives every
integral): the inelastic Enskog operator for smooth hard spheres (d = 3) or disks (d = 2) with
constant restitution α, the homogeneous cooling state f0 = f_M[1 + a2 S2(c²)], the trial
functions f_M D_ij and f_M S_i, and every integral linearised in a2 (a2 = c*/2) exactly as
GD99 do. Units m = T = σ = 1 and n = 1 (the densities enter through φχ, kept apart).

Each collision integral ∫dV1 dV2 f_M(V1) f_M(V2) ∫dσ̂ Θ(σ̂·g) F(V1, V2, σ̂) is taken in the
centre-of-mass variables G = (V1 + V2)/2, g = V1 − V2 (weight (2π)^{−d} e^{−G²} e^{−g²/4}):
Gauss–Hermite in each component of G, generalised Gauss–Laguerre in g²/4 for the even and
the odd part in |g| (both exact for the polynomial integrands), ĝ fixed along e1 (every
integrand here is a rotation scalar, so ∫dĝ is the area of the unit sphere), and σ̂ on the
hemisphere σ̂·ĝ > 0: Gauss–Legendre in the polar angle (d = 2) or in cos θ with the
trapezoid in the azimuth (d = 3). :data:`ORDERS` is converged to round-off
(tests/coefficients/test_garzo_dufty_d2.py measures it against raised orders).

The results are the pieces of each coefficient as functions of α, each split into its a2⁰
and a2¹ parts (:class:`Pieces`), and :func:`coefficients` assembles η*, λ*, κ*, μ*, ζ0*, c*.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from math import gamma, pi

import numpy as np
from numpy.polynomial.hermite import hermgauss
from numpy.polynomial.legendre import leggauss
from scipy.special import roots_genlaguerre

ORDERS = {2: (5, 6, 12), 3: (5, 6, 6)}
"""Quadrature orders: Gauss–Hermite nodes per component of G (5 is exact: the integrands are
of degree ≤ 8 in G), generalised Gauss–Laguerre nodes per parity in |g|, angular nodes."""


@dataclass(frozen=True)
class Pieces:
    """The pieces of GD99's coefficients at one (d, α), each a pair (a2⁰ part, a2¹ part).

    The sources are those of κ_k*(ν_κ* − 2ζ0*) and of μ_k*(2ν_κ* − 3ζ0*)/2 − (1 + φ∂_φ ln χ)
    ζ0*κ_k*, and of η_k*(ν_η* − ζ0*/2) − 1."""

    d: int
    alpha: float
    a2: float  # the HCS cumulant from the fourth moment, linearised (c* = 2 a2)
    zeta: tuple[float, float]  # ζ0*/χ
    nu_eta: tuple[float, float]  # ν_η*/χ
    nu_kappa: tuple[float, float]  # ν_κ*/χ
    eta_source: tuple[float, float]  # collisional source of η_k per φχ
    kappa_source: tuple[float, float]  # collisional source of κ_k per φχ
    kappa_source_kinetic: tuple[float, float]  # kinetic source of κ_k
    mu_source: tuple[float, float]  # collisional source of μ_k per φχ(1 + φ∂_φ ln χ / 2)
    mu_source_kinetic: tuple[float, float]  # kinetic source of μ_k
    eta_transfer: tuple[float, float]  # η_c/η_k per φχ (collisional transfer of f1)
    bulk: tuple[float, float]  # λ*/(φ²χ)
    kappa_transfer: tuple[float, float]  # κ_c/κ_k = μ_c/μ_k per φχ
    kappa_gradient: tuple[float, float]  # collisional κ* from f0's gradient, per φ²χ

    def at(self, name: str, a2: float | None = None) -> float:
        """A piece at a2 (default: the HCS value)."""
        c0, c1 = getattr(self, name)
        return c0 + (self.a2 if a2 is None else a2) * c1


def eta0(d: int) -> float:
    """η0 = (d + 2)Γ(d/2)√(mT)/(8π^{(d−1)/2}σ^{d−1}) at m = T = σ = 1."""
    return (d + 2) * gamma(d / 2) / (8 * pi ** ((d - 1) / 2))


def density(d: int) -> float:
    """nσ^d per unit of the volume fraction φ = π^{d/2}nσ^d/(2^{d−1}dΓ(d/2))."""
    return 2 ** (d - 1) * d * gamma(d / 2) / pi ** (d / 2)


@cache
def _rule(d: int, orders: tuple[int, int, int]) -> tuple[np.ndarray, ...]:
    """Nodes and weights: G (n_G^d, d), |g| (n_r,), σ̂ (n_s, d), with the Gaussian weights and
    (2π)^{−d} × area of S^{d−1} folded in."""
    n_g, n_r, n_s = orders
    x, w = hermgauss(n_g)
    grids = np.meshgrid(*([x] * d), indexing="ij")
    g_nodes = np.stack([a.ravel() for a in grids], axis=-1)
    g_weights = np.prod(np.meshgrid(*([w] * d), indexing="ij"), axis=0).ravel()
    # ∫_0^∞ r^{d−1}e^{−r²/4}P(r)dr for a polynomial P: its even part by generalised
    # Gauss–Laguerre in t = r²/4 (exponent (d−2)/2), its odd part by the one of exponent
    # (d−1)/2, both from P(±r) (P is a polynomial in r also for r < 0)
    t, wt = roots_genlaguerre(n_r, (d - 2) / 2)
    t2, wt2 = roots_genlaguerre(n_r, (d - 1) / 2)
    re, ro = 2 * np.sqrt(t), 2 * np.sqrt(t2)
    r = np.concatenate([re, -re, ro, -ro])
    area = 2 * pi ** (d / 2) / gamma(d / 2)
    even, odd = 2 ** (d - 2) * wt, 2 ** (d - 1) * wt2 / ro
    r_weights = np.concatenate([even, even, odd, -odd]) * area / (2 * pi) ** d
    u, wu = leggauss(n_s)
    if d == 2:
        theta = 0.25 * pi * (u + 1.0)
        c, s = np.cos(theta), np.sin(theta)
        sigma = np.concatenate([np.stack([c, s], -1), np.stack([c, -s], -1)])
        s_weights = np.concatenate([0.25 * pi * wu] * 2)
    elif d == 3:
        cos = 0.5 * (u + 1.0)
        n_phi = 2 * n_s
        phi = 2 * pi * np.arange(n_phi) / n_phi
        cc, pp = np.meshgrid(cos, phi, indexing="ij")
        ss = np.sqrt(1.0 - cc * cc)
        sigma = np.stack([cc, ss * np.cos(pp), ss * np.sin(pp)], -1).reshape(-1, 3)
        s_weights = np.outer(0.5 * wu, np.full(n_phi, 2 * pi / n_phi)).ravel()
    else:
        msg = f"d = {d} is not 2 or 3"
        raise ValueError(msg)
    return g_nodes, g_weights, r, r_weights, sigma, s_weights


def _lin_mul(a: tuple, b: tuple) -> tuple:
    """(a0 + a2 a1)(b0 + a2 b1) to first order in a2."""
    return a[0] * b[0], a[0] * b[1] + a[1] * b[0]


def _scale(a: tuple, k) -> tuple:
    return a[0] * k, a[1] * k


def _add(a: tuple, b: tuple) -> tuple:
    return a[0] + b[0], a[1] + b[1]


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


class _Distribution:
    """f0/f_M, (T∂_T f0)/f_M and (∂_V f0)/(f_M V) as (a2⁰, a2¹) pairs of arrays."""

    def __init__(self, d: int, v: np.ndarray):
        x = 0.5 * _dot(v, v)
        s2 = 0.5 * x * x - 0.5 * (d + 2) * x + d * (d + 2) / 8
        ds2 = x - 0.5 * (d + 2)
        one = np.ones_like(x)
        self.f0 = (one, s2)
        self.temperature = (x - 0.5 * d, (x - 0.5 * d) * s2 - x * ds2)
        self.slope = (-one, ds2 - s2)
        self.heat = (x - 0.5 * (d + 2))[..., None] * v  # S(V)
        self.traceless = v[..., :, None] * v[..., None, :] - (2 * x / d)[..., None, None] * np.eye(
            d
        )


def _sum(acc: dict, key: str, pair: tuple, weights: np.ndarray) -> None:
    acc.setdefault(key, [0.0, 0.0])
    acc[key][0] += float(np.sum(pair[0] * weights))
    acc[key][1] += float(np.sum(pair[1] * weights))


@cache
def _integrals(d: int, alpha: float, orders: tuple[int, int, int]) -> dict:
    """Every two-particle integral (a2⁰, a2¹) at one α (docs/garzo_dufty_d2.md, (I1)–(I10))."""
    g_nodes, g_weights, radii, r_weights, sigma, s_weights = _rule(d, orders)
    e1 = np.zeros(d)
    e1[0] = 1.0
    big_g = g_nodes[:, None, :]
    s = sigma[None, :, :]
    acc: dict = {}
    for r, wr in zip(radii, r_weights, strict=True):
        v1, v2 = big_g + 0.5 * r * e1, big_g - 0.5 * r * e1
        gs = r * sigma[None, :, 0]  # σ̂·g
        v1p = v1 - 0.5 * (1 + alpha) * gs[..., None] * s
        w = wr * g_weights[:, None] * s_weights[None, :]
        one, two, prime = _Distribution(d, v1), _Distribution(d, v2), _Distribution(d, v1p)
        v1p2, v12 = _dot(v1p, v1p), _dot(v1, v1)
        f00 = _lin_mul(one.f0, two.f0)
        # (I1) energy and fourth moment: the cooling rate and the HCS cumulant
        _sum(acc, "J2", _scale(f00, gs * (v1p2 - v12)), w)
        _sum(acc, "J4", _scale(f00, gs * (v1p2**2 - v12**2)), w)
        # (I2) ν_η: ∫D:L(f_M D) = −[J(f0, f_M D) + J(f_M D, f0)]
        d_change = prime.traceless - one.traceless
        cross = np.sum(d_change * two.traceless, axis=(-1, -2))
        self_ = np.sum(d_change * one.traceless, axis=(-1, -2))
        _sum(acc, "Neta", _add(_scale(one.f0, gs * cross), _scale(two.f0, gs * self_)), w)
        # (I3) ν_κ
        s_change = prime.heat - one.heat
        _sum(
            acc,
            "Nkappa",
            _add(
                _scale(one.f0, gs * _dot(s_change, two.heat)),
                _scale(two.f0, gs * _dot(s_change, one.heat)),
            ),
            w,
        )
        # (I4) collisional source of η_k: σ̂_j ΔD_ij f0(1) (∂_i f0)(2)
        sdv = np.einsum("...ij,...j,...i->...", d_change, s * np.ones_like(v1), v2)
        _sum(acc, "Jeta", _scale(_lin_mul(one.f0, two.slope), gs * sdv), w)
        # (I5), (I6) collisional sources of κ_k (T∂_T f0) and μ_k (f0)
        sds = _dot(s, s_change)
        _sum(acc, "JA", _scale(_lin_mul(one.f0, two.temperature), gs * sds), w)
        _sum(acc, "JB", _scale(f00, gs * sds), w)
        # (I7) collisional transfer of momentum from f1 = f_M D (η_c/η_k)
        sd1 = np.einsum("...i,...ij,...j->...", s, one.traceless, s)
        sd2 = np.einsum("...i,...ij,...j->...", s, two.traceless, s)
        _sum(acc, "JP1", _add(_scale(one.f0, gs**2 * sd2), _scale(two.f0, gs**2 * sd1)), w)
        # (I8) collisional transfer of momentum from f0's velocity gradient (η, bulk)
        sv1, sv2 = _dot(s, v1), _dot(s, v2)
        _sum(
            acc,
            "JP2",
            _add(
                _scale(_lin_mul(one.f0, two.slope), -(gs**2) * sv2),
                _scale(_lin_mul(one.slope, two.f0), gs**2 * sv1),
            ),
            w,
        )
        # (I9) collisional transfer of energy from f1 = f_M S (κ_c/κ_k, μ_c/μ_k)
        sG = _dot(s, big_g)
        _sum(
            acc,
            "JQ1",
            _add(
                _scale(one.f0, gs**2 * sG * _dot(s, two.heat)),
                _scale(two.f0, gs**2 * sG * _dot(s, one.heat)),
            ),
            w,
        )
        # (I10) collisional transfer of energy from f0's temperature gradient
        _sum(
            acc,
            "JQ2",
            _add(
                _scale(_lin_mul(one.f0, two.temperature), gs**2 * sG),
                _scale(_lin_mul(one.temperature, two.f0), -(gs**2) * sG),
            ),
            w,
        )
    return {k: tuple(v) for k, v in acc.items()}


def one_body(d: int, n_g: int = 8) -> dict:
    """The kinetic sources ∫S·A_kin and ∫S·B_kin (I11) by Gauss–Hermite in V (weight f_M)."""
    x, w = hermgauss(n_g)
    grids = np.meshgrid(*([np.sqrt(2.0) * x] * d), indexing="ij")
    v = np.stack([a.ravel() for a in grids], axis=-1)
    weights = np.prod(np.meshgrid(*([w] * d), indexing="ij"), axis=0).ravel() / pi ** (d / 2)
    f = _Distribution(d, v)
    sv = _dot(f.heat, v)
    # A_kin = −V T∂_T f0 − p*(T/m)∂_V f0; B_kin = −V f0 − (p* + φ∂_φ p*)(T/m)∂_V f0: the ∂_V f0
    # parts are returned separately (they must vanish).
    return {
        "A": tuple(float(np.sum(-c * sv * weights)) for c in f.temperature),
        "B": tuple(float(np.sum(-c * sv * weights)) for c in f.f0),
        "slope": tuple(float(np.sum(c * sv * weights)) for c in f.slope),
    }


@cache
def pieces(d: int, alpha: float, orders: tuple[int, int, int] | None = None) -> Pieces:
    """GD99's pieces at (d, α) from the integrals (docs/garzo_dufty_d2.md, "Assembly")."""
    orders = ORDERS[d] if orders is None else orders
    i = _integrals(d, float(alpha), orders)
    k = one_body(d)
    h, n_phi = eta0(d), density(d)

    def scaled(pair, factor):
        return (pair[0] * factor, pair[1] * factor)

    j2, j4 = i["J2"], i["J4"]
    # ∫V²J/∫V²f0 = J2/d, ∫V⁴J/∫V⁴f0 = J4/(d(d+2)(1+a2)); HCS: the second is twice the first
    a2 = (2 * (d + 2) * j2[0] - j4[0]) / (j4[1] - 2 * (d + 2) * (j2[0] + j2[1]))
    norm_d, norm_s = (d - 1) * (d + 2), d * (d + 2) / 2
    kappa_norm = -2 * (d - 1) / (d * d * (d + 2))  # κ_k*(ν_κ* − 2ζ0*) per ∫S·A
    return Pieces(
        d=d,
        alpha=float(alpha),
        a2=a2,
        zeta=scaled(j2, -h / d),
        nu_eta=scaled(i["Neta"], -h / norm_d),
        nu_kappa=scaled(i["Nkappa"], -h / norm_s),
        eta_source=scaled(i["Jeta"], n_phi / norm_d),
        kappa_source=scaled(i["JA"], kappa_norm * n_phi),
        kappa_source_kinetic=scaled(k["A"], kappa_norm),
        mu_source=scaled(i["JB"], kappa_norm * n_phi),
        mu_source_kinetic=scaled(k["B"], kappa_norm),
        eta_transfer=scaled(i["JP1"], (1 + alpha) * n_phi / (4 * norm_d)),
        bulk=scaled(i["JP2"], -(1 + alpha) * n_phi**2 / (8 * d * d * h)),
        kappa_transfer=scaled(i["JQ1"], (1 + alpha) * n_phi / (2 * d * (d + 2))),
        kappa_gradient=scaled(
            i["JQ2"], -(1 + alpha) * n_phi**2 / (8 * d) * 2 * (d - 1) / (d * (d + 2) * h)
        ),
    )


@dataclass(frozen=True)
class Coefficients:
    """η*, λ* (bulk), κ*, μ*, ζ0*, c* in GD99's reduced units."""

    eta: float
    bulk: float
    kappa: float
    mu: float
    zeta: float
    c: float


def coefficients(
    d: int,
    alpha: float,
    phi: float,
    chi: float,
    dlnchi: float,
) -> Coefficients:
    """Assemble the coefficients at volume fraction φ, contact value χ and φ∂_φ ln χ =
    ``dlnchi`` (docs/garzo_dufty_d2.md, "Assembly")."""
    p = pieces(d, float(alpha))
    at = p.at

    pc = phi * chi
    zeta = chi * at("zeta")
    eta_k = (1 + pc * at("eta_source")) / (chi * at("nu_eta") - 0.5 * zeta)
    bulk = phi * pc * at("bulk")
    eta = eta_k * (1 + pc * at("eta_transfer")) + d / (d + 2) * bulk
    nu_k = chi * at("nu_kappa")
    kappa_k = (at("kappa_source_kinetic") + pc * at("kappa_source")) / (nu_k - 2 * zeta)
    transfer = 1 + pc * at("kappa_transfer")
    kappa = kappa_k * transfer + phi * pc * at("kappa_gradient")
    mu_source = at("mu_source_kinetic") + pc * (1 + 0.5 * dlnchi) * at("mu_source")
    mu_k = 2 * ((1 + dlnchi) * zeta * kappa_k + mu_source) / (2 * nu_k - 3 * zeta)
    return Coefficients(eta, bulk, kappa, mu_k * transfer, zeta, 2 * p.a2)
