"""Where eq:all_beta departs from the hydrodynamics: the cubic pressure-gradient term.

eq:O3 / eq:N3 give the cubic forcing of the w-equation as −p'_2 ν³ − (p'_1 + p_2) ν²θ/θ0
(w-row of N3), which carries 99.99 % of β at e = 0.99, ε = 0.01. The term it stands for is the
cubic part of −(1/ν) ∂_y(p*θ) in eq:hy2 (y-component). :func:`pressure_cubic` computes that
part exactly (Taylor jets of the same transport functions and the same spectral ∂_y as the
DNS) on the layering eigenmode, projects it on the left eigenvector, and returns it beside the
paper's w-row: their ratio is k = εq, the factor a y-derivative contributes (ik, with the i of
the w-component), so eq:N3's w-row has lost the derivative of the pressure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foundation.jets import Jet

from .dns import LayeringDNS
from .equations import transport
from .layering_discretisation import T_FACTORS


@dataclass(frozen=True)
class PressureCubic:
    """The w-row cubic coefficient (A1 normalisation, t units, as eq:all_beta's β).

    Attributes:
        exact: φ̃_w × [cubic part of −(1/ν)∂_y(p*θ)] on the eigenmode, coefficient of |A|²A.
        paper: −w̃(p'_2 ν³ + (p'_1 + p_2) ν²θ/θ0), the w-row of eq:all_beta.
        k: the wave number εq.
    """

    exact: float
    paper: float
    k: float


def pressure_cubic(dns: LayeringDNS) -> PressureCubic:
    """Exact cubic pressure-gradient term of the w-equation vs eq:all_beta's w-row."""
    flow = dns.flow
    right, left = dns.eigenvectors
    m = dns.critical_mode
    wave = dns.grid.wave(m)
    mode = (T_FACTORS * right)[:, None] * wave[None, :]  # primitive eigenmode, eq:neutral
    base = np.ones(dns.points)

    def cubic(x: np.ndarray) -> np.ndarray:
        nu = Jet([dns.nu0 * base, x[0], 0.0, 0.0])
        theta = Jet([dns.theta0 * base, x[3], 0.0, 0.0])
        p = transport(nu, dns.e, dns.closure)["p"]
        return 6.0 * np.broadcast_to(
            (-(1.0 / nu) * dns.grid.derivative(p * theta)).c[3], base.shape
        )

    conj = np.conj(mode)
    c_vvv = (cubic(mode + conj) - cubic(mode - conj) - 2.0 * cubic(conj)) / 6.0
    exact = left[2] * dns.grid.mode(0.5 * c_vvv, m) / 1j
    t, th0 = flow.base.taylor, float(flow.theta0)
    nu_q, _, _, th_q = right
    paper = -left[2] * (t.dp2 * nu_q**3 + (t.dp1 + t.p2) / th0 * nu_q**2 * th_q)
    return PressureCubic(float(exact.real), float(paper), dns.eps * dns.q)
