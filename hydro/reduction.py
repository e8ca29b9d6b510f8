"""Numerical weakly nonlinear reduction of the discretised eq:hy1–eq:hy4 (Landau coefficient).

The same right-hand side F as the simulation (:mod:`hydro.equations`) is expanded about the
uniform state c0 *exactly*: evaluated on a Taylor jet c0 + s x in the amplitude s it returns
F(c0 + s x) = s J x + s² Q(x)/2 + s³ K(x)/6 + O(s⁴), with Q(x) = B(x, x), K(x) = C(x, x, x)
the quadratic and cubic forms. Mixed forms follow by polarisation (exact identities):
B(x, y) = [Q(x + y) − Q(x − y)]/4 and C(x, x, y) = [K(x + y) − K(x − y) − 2K(y)]/6.

With V = v e^{iky} the critical eigenmode (J V = λV, left vector ṽ, ṽ·v = 1), the centre
manifold to second order is δc = aV + a²H2 + |a|²H0 + c.c. (conjugates of the first two),

    (J_{2k} − 2λ) h2 = −B(V, V)_{2k}/2,       (J_0 − 2λ) h0 = −B(V, V̄)_0,

"slaved to the growing mode" (λ kept: a² ∝ e^{2λt}) or "static" (λ → 0). Only the energy
component of h0 is non-zero: mean ν, n and m are conserved. Projecting the O(|a|²a) e^{iky}
part of F on ṽ gives ȧ = λa + c|a|²a with

    c = ṽ·[C(V, V, V̄)/2 + B(V, H0) + B(V̄, H2)]_k        (direct cubic, mean mode, 2nd harmonic).

In the TDGL's units, τ = ε²t and a = ε^{1/2}Ā (eq:A_bar), the cubic coefficient is c/ε. This is
the amplitude a of the *conservative* fields; the TDGL's Ā projects the primitive fields
(:meth:`LayeringDNS.amplitude`), a_p = a + κ|a|²a, which adds 2σκ: β = (c + 2λκ)/ε. The
paper's β̄ (eq:all_beta, Table tab:TDGL_constants) is a closed form of the same quantity.
Nothing here is fitted: the result is a property of the discretised equations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foundation.jets import Jet

from .layering_discretisation import T_FACTORS, LayeringDiscretisation

ORDER = 3


@dataclass(frozen=True)
class Slaving:
    """One slaving choice: the cubic coefficient (τ units, TDGL Ā) and its parts.

    Attributes:
        beta: cubic coefficient for the primitive-field amplitude Ā (the TDGL's).
        beta_conservative: the same for the amplitude of the conservative fields.
        parts: ``cubic`` (direct, from C), ``mean`` (via the mean mode H0), ``harmonic`` (via
            the second harmonic H2), ``projection`` (primitive vs conservative amplitude);
            they sum to ``beta``.
        h2: second-harmonic vector (conservative variables, a² e^{2iky} coefficient).
        h0: mean-mode vector (|a|² coefficient).
    """

    beta: float
    beta_conservative: float
    parts: dict[str, float]
    h2: np.ndarray
    h0: np.ndarray


@dataclass(frozen=True)
class LandauCoefficients:
    """Result of :func:`landau`.

    Attributes:
        sigma: σ/ε² of the critical mode (from the same Jacobian).
        beta: cubic coefficient, harmonics slaved to the growing mode (TDGL's Ā).
        beta_static: the same with static slaving.
        parts: parts of ``beta`` (see :class:`Slaving`).
        dynamic: the full result of the growing-mode slaving.
        static: the full result of the static slaving.
        eigenvector: conservative right eigenvector v = S T φ̄ (complex, 4).
        points: grid size it was computed on.
    """

    sigma: float
    beta: float
    beta_static: float
    parts: dict[str, float]
    dynamic: Slaving
    static: Slaving
    eigenvector: np.ndarray
    points: int


def _series(dns: LayeringDiscretisation, directions: np.ndarray, primitive: bool = False) -> tuple:
    """Q(x) and K(x) of F (or of the primitive map) for directions x of shape (B, 4, N)."""
    base = dns.uniform_state().reshape(4, dns.points)
    fields = [Jet([base[a], directions[:, a, :], *([0.0] * (ORDER - 1))]) for a in range(4)]
    if primitive:
        out = dns.equations.primitive(fields)
    else:
        out = dns.equations.rhs(fields)
    shape = (directions.shape[0], dns.points)
    quad = np.stack([np.broadcast_to(2.0 * f.c[2], shape) for f in out], axis=1)
    cubic = np.stack([np.broadcast_to(6.0 * f.c[3], shape) for f in out], axis=1)
    return quad, cubic


def _forms(
    dns: LayeringDiscretisation,
    v_mode: np.ndarray,
    h2: np.ndarray,
    h0: np.ndarray,
    primitive: bool,
):
    """C(V,V,V̄)/2, B(V,H0), B(V̄,H2) at mode m_c (4-vectors each)."""
    m = dns.critical_mode
    vv = v_mode
    vb = np.conj(v_mode)
    big_h2 = h2[:, None] * dns.grid.wave(2 * m)[None, :]
    big_h0 = h0[:, None] * np.ones(dns.points)[None, :]
    dirs = np.stack([vv + vb, vv - vb, vb, vv + big_h0, vv - big_h0, vb + big_h2, vb - big_h2])
    quad, cubic = _series(dns, dirs, primitive)
    c_vvv = (cubic[0] - cubic[1] - 2.0 * cubic[2]) / 6.0
    b_vh0 = (quad[3] - quad[4]) / 4.0
    b_vh2 = (quad[5] - quad[6]) / 4.0
    return (dns.grid.mode(f, m) for f in (0.5 * c_vvv, b_vh0, b_vh2))


def _slaving(dns: LayeringDiscretisation, lam: float, v: np.ndarray, left: np.ndarray) -> Slaving:
    m = dns.critical_mode
    v_mode = v[:, None] * dns.grid.wave(m)[None, :]
    quad, _ = _series(dns, np.stack([v_mode, v_mode + np.conj(v_mode), v_mode - np.conj(v_mode)]))
    b2 = dns.grid.mode(quad[0], 2 * m)
    b0 = dns.grid.mode((quad[1] - quad[2]) / 4.0, 0)
    h2 = np.linalg.solve(dns.fourier_block(2 * m) - 2.0 * lam * np.eye(4), -0.5 * b2)
    j0 = dns.fourier_block(0)
    conserved = np.abs(b0[:3]).max()
    if conserved > 1e-9 * np.abs(b0).max():
        msg = f"mean forcing of conserved fields is {conserved:.3e}, expected round-off"
        raise RuntimeError(msg)
    h0 = np.zeros(4, dtype=complex)
    h0[3] = -b0[3] / (j0[3, 3] - 2.0 * lam)
    eps = dns.eps
    cubic, mean, harmonic = (left @ f / eps for f in _forms(dns, v_mode, h2, h0, False))
    ell_p = dns.eigenvectors[1] / T_FACTORS
    kappa = sum(ell_p @ f for f in _forms(dns, v_mode, h2, h0, True))
    projection = 2.0 * lam * kappa / eps
    parts = {
        "cubic": float(cubic.real),
        "mean": float(mean.real),
        "harmonic": float(harmonic.real),
        "projection": float(np.real(projection)),
    }
    total = complex(cubic + mean + harmonic)
    imag = abs(total.imag) + abs(projection.imag)
    if imag > 1e-6 * max(abs(total), 1e-300):
        msg = f"Landau coefficient is not real: {total!r} (projection {projection!r})"
        raise RuntimeError(msg)
    return Slaving(
        beta=float(total.real + projection.real),
        beta_conservative=float(total.real),
        parts=parts,
        h2=h2,
        h0=h0,
    )


def landau(dns: LayeringDiscretisation) -> LandauCoefficients:
    """Cubic Landau coefficient of the discretised equations at the critical mode.

    Args:
        dns: the discretisation (its grid, parameters and dissipation convention).

    Returns:
        :class:`LandauCoefficients` in the TDGL's units (module docstring).
    """
    v, left = dns.conservative_eigenvectors
    sigma = dns.growth_rate()
    lam = sigma * dns.eps**2
    dynamic = _slaving(dns, lam, v, left)
    static = _slaving(dns, 0.0, v, left)
    return LandauCoefficients(
        sigma=sigma,
        beta=dynamic.beta,
        beta_static=static.beta,
        parts=dynamic.parts,
        dynamic=dynamic,
        static=static,
        eigenvector=v,
        points=dns.points,
    )


def slow_manifold(
    dns: LayeringDiscretisation, lc: LandauCoefficients, amplitude: complex
) -> np.ndarray:
    """The state c0 + aV + a²H2 + |a|²H0 + c.c. (growing-mode slaving), a = ε^{1/2}Ā, flat."""
    a = np.sqrt(dns.eps) * amplitude
    m = dns.critical_mode
    wave = dns.grid.wave(m)
    first = a * lc.eigenvector[:, None] * wave[None, :]
    second = a * a * lc.dynamic.h2[:, None] * (wave * wave)[None, :]
    delta = 2.0 * (first + second).real + abs(a) ** 2 * lc.dynamic.h0.real[:, None]
    return dns.uniform_state() + delta.reshape(-1)
