"""Centre-manifold reduction to fifth order: ȧ = λa + c3|a|²a + c5|a|⁴a (γ of eq:GL5_red).

The manifold is W(a, ā) = Σ W_pq a^p ā^q e^{i(p−q)ky} (+ the uniform state), W_10 = v. Because
the equations are invariant under translations in y, each (p, q) of one order n = p + q sits on
its own Fourier mode (p − q)k, so the whole expansion is obtained from *real* Taylor jets in one
amplitude s (a = ā = s): the s^n coefficient of F(c0 + Σ_{j<n} s^j W_j), read on mode (p − q)k,
is the a^p ā^q forcing g_pq. Invariance, ∂_t W = F(W) with ȧ as above, gives order by order

    (J_{(p−q)k} − (p + q)λ) W_pq = T_pq − g_pq,
    T_pq = Σ_{j ≥ 1} [(p − j) c_{2j+1} + (q − j) c̄_{2j+1}] W_{p−j, q−j},

with, on the resonant mode p − q = 1, c_n = ṽ·(g − T′) (T′ without the unknown c_n v term) and
ṽ·W_pq = 0 (a is the projection on ṽ). The mean mode keeps the conserved ν, m, n components at
zero. n = 3 reproduces :func:`hydro.reduction.landau` (growing-mode slaving) and is tested
against it. For the TDGL's Ā (projection of the primitive fields, a_p = a + κ|a|²a + μ|a|⁴a)

    c3_p = c3 + 2λκ,      c5_p = c5 + 4λμ − 6λκ²       (λ, c, κ real),

and in the TDGL's units (τ = ε²t, a = ε^{1/2}Ā): β = c3_p/ε and the quintic term εγ = c5_p.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foundation.jets import Jet

from .dns import LayeringDNS
from .layering_discretisation import T_FACTORS


@dataclass(frozen=True)
class NormalForm:
    """ȧ = λa + c3|a|²a + c5|a|⁴a in the TDGL's units (τ, Ā).

    Attributes:
        sigma: σ/ε².
        beta: cubic coefficient for the TDGL's Ā (= :attr:`LandauCoefficients.beta`).
        gamma: quintic coefficient γ such that the quintic term is εγĀ|Ā|⁴ (eq:GL5_red).
        beta5: the quintic term's coefficient εγ itself.
        conservative: (β, εγ) for the amplitude of the conservative fields.
    """

    sigma: float
    beta: float
    gamma: float
    beta5: float
    conservative: tuple[float, float]


def _series(dns: LayeringDNS, terms: list[np.ndarray], order: int, primitive: bool) -> list:
    base = dns.uniform_state().reshape(4, dns.points)
    zeros = [0.0] * (order + 1 - len(terms) - 1)
    fields = [Jet([base[a], *(t[a] for t in terms), *zeros]) for a in range(4)]
    out = dns.equations.primitive(fields) if primitive else dns.equations.rhs(fields)
    return [np.broadcast_to(f.c[order], (dns.points,)) for f in out]


def normal_form(dns: LayeringDNS) -> NormalForm:
    """The fifth-order reduction of the discretised equations (module docstring).

    Raises:
        ValueError: if points < 10 × wavelengths (the fifth harmonic must be resolved).
    """
    mc = dns.critical_mode
    if dns.points < 10 * mc:
        msg = f"points = {dns.points} must be ≥ 10 × wavelengths = {10 * mc} for fifth order"
        raise ValueError(msg)
    eps = dns.eps
    lam = dns.growth_rate() * eps**2
    v, left = dns.conservative_eigenvectors
    ell_p = dns.eigenvectors[1] / T_FACTORS
    blocks = {m: dns.fourier_block(m * mc) for m in range(6)}
    coeff: dict[tuple[int, int], np.ndarray] = {(1, 0): v}
    c: dict[int, complex] = {}

    def field(vectors: dict[int, np.ndarray]) -> np.ndarray:
        out = np.zeros((4, dns.points))
        for m, vec in vectors.items():
            wave = dns.grid.wave(m * mc)
            out += vec.real[:, None] if m == 0 else 2.0 * (vec[:, None] * wave[None, :]).real
        return out

    terms = [field({1: v})]
    for n in range(2, 5):
        g_all = np.array(_series(dns, terms, n, primitive=False))
        new: dict[int, np.ndarray] = {}
        for q in range(n // 2 + 1):
            p, m = n - q, n - 2 * q
            g = dns.grid.mode(g_all, m * mc)
            t = sum(
                ((p - j) * c[2 * j + 1] + (q - j) * np.conj(c[2 * j + 1])) * coeff[(p - j, q - j)]
                for j in range(1, q + 1)
                if (p - j, q - j) in coeff and (p - j, q - j) != (1, 0)
            ) + np.zeros(4)
            mu = n * lam
            if m == 1:
                c[n] = complex(left @ (g - t))
                bordered = np.zeros((5, 5), dtype=complex)
                bordered[:4, :4] = blocks[1] - mu * np.eye(4)
                bordered[:4, 4], bordered[4, :4] = v, left
                rhs = np.append(c[n] * v + t - g, 0.0)
                w = np.linalg.solve(bordered, rhs)[:4]
            elif m == 0:
                w = np.zeros(4, dtype=complex)
                w[3] = (t - g)[3] / (blocks[0][3, 3] - mu)
            else:
                w = np.linalg.solve(blocks[m] - mu * np.eye(4), t - g)
            coeff[(p, q)] = w
            new[m] = w
        terms.append(field(new))
    g5 = np.array(_series(dns, terms, 5, primitive=False))
    c[5] = complex(left @ dns.grid.mode(g5, mc))
    kappa = complex(ell_p @ dns.grid.mode(np.array(_series(dns, terms[:3], 3, True)), mc))
    mu5 = complex(ell_p @ dns.grid.mode(np.array(_series(dns, terms, 5, True)), mc))
    c3, c5 = c[3].real, c[5].real
    c3p = c3 + 2 * lam * kappa.real
    c5p = c5 + 4 * lam * mu5.real - 6 * lam * kappa.real**2
    return NormalForm(
        sigma=lam / eps**2,
        beta=c3p / eps,
        gamma=c5p / eps,
        beta5=c5p,
        conservative=(c3 / eps, c5),
    )
