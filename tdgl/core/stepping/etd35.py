r"""ETD(3,5) of Whalen, Brio and Moloney: a fifth-order exponential pair, third-order estimate.

Design note
-----------
*Method.* On ``∂τÂ = L̄Â + F(Â, τ)`` (the step-mean operator and explicit part of
:mod:`tdgl.core.stepping.exponential`) a step of size h from (t, Â) has six stages at the nodes
c = 0, 1/4, 1/4, 1/2, 3/4, 1 (those of Butcher's fifth-order Runge–Kutta method, whose weights
7, 32, 12, 32, 7 / 90 it takes for L̄ → 0), with ``E_c = e^{c hL̄}``, ``P1_c = h φ1(c hL̄)``,
``P2_c = 2h φ2(c hL̄)``, ``P3 = 6h φ3(hL̄)`` (``P_k`` without index: c = 1) and F_i = F(k_i) at
t + c_i h (F_1 = F(Â, t))::

    k2 = E_{1/4} Â + (P1_{1/4}/4) F1
    k3 = E_{1/4} Â + (P1_{1/4} − P2_{1/4}/2)/4 F1 + (P2_{1/4}/8) F2
    k4 = E_{1/2} Â + (P1_{1/2} − P2_{1/2})/2 F1 + (P2_{1/2}/2) F3
    k5 = E_{3/4} Â + 3(P1_{3/4} − 3P2_{3/4}/4)/4 F1 − (3P1_{3/4}/8)(F2 − F3) + (9P2_{3/4}/16) F4
    k6 = E Â + (−77P1 + 59P2)/42 F1 + (8P1/7)(F2 − 3F4/2) + (111P1 − 87P2)/28 F3
            + (−47P1 + 143P2)/84 F5
    Â(t + h) = E Â + 7(257P1 − 497P2 + 270P3)/2700 F1 + (1097P1 − 467P2 − 150P3)/1350 F3
            + 2(−49P1 + 199P2 − 135P3)/225 F4 + w5 F5 + (509P1 − 2129P2 + 1830P3)/2700 F6

with ``w5 = (−313P1 + 883P2 − 90P3)/1350`` (J. Comput. Phys. 280, 579 (2015), Table 4; the
coefficient 467 of P2 in the weight of F3 as corrected in rkstiff, the authors' code: with
the printed 497 the weights do not sum to E for constant F). The embedded third-order solution
differs by the fourth difference of the stage values at the equidistant nodes 0, 1/4, …, 1:
``δ = w5·(−F1 + 4F3 − 6F4 + 4F5 − F6)``, the controller's estimate (max|δ| in physical space,
O(h⁴)). A trial step costs 13 FFTs: five stages (two each), Â(t + h) in physical space and its
N̂ (the next step's F1), and max|δ|; against ETDRK4's 9 it must take 1.44× fewer steps to pay.

*Weights.* Per step size 30 arrays (the weights of each stage's terms, the differences
expanded: F2 − F3 and F2 − 3F4/2 as separate weights), from φ0…φ3 of hL̄/4, hL̄/2, 3hL̄/4
and hL̄ in one pass (:func:`~tdgl.core.stage_kernels.etd35_weights_kernel`), cached like ETDRK4's in
the layouts of :mod:`tdgl.core.kernels` (one shared row, the point-symmetric half); each stage
is one :func:`~tdgl.core.stage_kernels.combination_kernel` pass.

*References.* P. Whalen, M. Brio and J. V. Moloney, J. Comput. Phys. 280, 579 (2015);
rkstiff's ``etd35.py`` (the same coefficients, contour-integral φ-functions; ours are
:mod:`tdgl.core.phi_functions`'s Taylor and recurrence branches).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..kernels import max_abs, rows
from ..stage_kernels import combination_kernel, etd35_weights_kernel
from .contract import Trial
from .exponential import ExponentialScheme

NODES = (0.0, 0.25, 0.5, 0.75, 1.0)
"""The distinct stage nodes (the remainders of time-dependent ξ-terms are needed there)."""
_SLOTS = (2, 3, 3, 5, 6, 6, 5)
"""Terms of k2 … k6, of the update and of the estimate (their weights in this order)."""
CACHE_SIZE = 8
"""Cached weight sets (30 arrays each)."""


class Accepted(NamedTuple):
    """A trial's state: Â and N̂ at t + h."""

    uh: np.ndarray
    n: np.ndarray


class ETD35(ExponentialScheme, name="etd35"):
    """ETD(3,5) of Whalen, Brio and Moloney (module docstring)."""

    description = "ETD(3,5) (Whalen–Brio–Moloney, fifth order, third-order estimate)"
    estimate_order = 4
    weight_count = sum(_SLOTS)
    cache_size = CACHE_SIZE
    arrays = sum(_SLOTS) * CACHE_SIZE + 18
    """30 weight arrays per cached set; the state (A, Â, N̂), five stage buffers, a trial's A,
    Â, N̂ and estimate, the spare arrays and FFT temporaries"""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._state: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None
        """(t, A, Â, N̂) of the current state"""
        self._own = False
        self._work: list[np.ndarray] = []

    @property
    def u(self) -> np.ndarray:
        assert self._state is not None
        return self._state[1]

    def _compute_weights(self, z: np.ndarray, h: float, out: tuple[np.ndarray, ...]) -> None:
        etd35_weights_kernel(z.reshape(-1), h, tuple(w.reshape(-1) for w in out))

    def _groups(self, weights: tuple[np.ndarray, ...]) -> list[tuple[np.ndarray, ...]]:
        """The weight set split by stage (:data:`_SLOTS`)."""
        groups, i = [], 0
        for n in _SLOTS:
            groups.append(tuple(rows(w) for w in weights[i : i + n]))
            i += n
        return groups

    # the scheme's state ----------------------------------------------------------------------
    def start(self, u: np.ndarray, t: float) -> None:
        p = self.problem
        uh = p.forward(u)
        self.statistics.rhs += 1
        self._state = (t, u, uh, p.nonlinear(u))
        self._own = False

    def trial(self, t: float, h: float, estimate: bool = True) -> Trial:
        assert self._state is not None
        _, _, uh, nu = self._state
        p = self.problem
        if t < self.drop_time:
            self.statistics.trial_steps_with_xi_terms += 1
            mean1, mean2, (r0, r14, r12, r34, r1) = self._hybrid_operator(t, h, NODES)
        else:
            mean1 = mean2 = 0j
            r0 = r14 = r12 = r34 = r1 = None
        w2, w3, w4, w5, w6, w7, we = self._groups(self._weights(h, mean1, mean2))
        work = self._work
        if not work or work[0].shape != uh.shape or work[0].dtype != uh.dtype:
            work[:] = [np.empty_like(uh) for _ in range(6)]
        F = self._explicit
        f1 = F(uh, r0, nu)
        u2 = rows(uh)

        def stage(ws: tuple[np.ndarray, ...], xs: tuple[np.ndarray, ...], i: int, r: Any) -> Any:
            combination_kernel(ws, tuple(rows(x) for x in xs), rows(work[i]))
            return F(work[i], r, overwrite=True)

        f2 = stage(w2, (u2, f1), 0, r14)
        f3 = stage(w3, (u2, f1, f2), 1, r14)
        f4 = stage(w4, (u2, f1, f3), 2, r12)
        f5 = stage(w5, (u2, f1, f2, f3, f4), 3, r34)
        f6 = stage(w6, (u2, f1, f2, f3, f4, f5), 4, r1)
        uh_new = self._take(uh)
        combination_kernel(w7, tuple(rows(x) for x in (uh, f1, f3, f4, f5, f6)), rows(uh_new))
        u_new = p.backward(uh_new)
        self.statistics.rhs += 1
        n_new, amplitude = p.nonlinear_and_max(u_new, self._take(u_new))
        error = np.nan
        if estimate:
            delta = work[5]
            combination_kernel(we, tuple(rows(x) for x in (f1, f3, f4, f5, f6)), rows(delta))
            error = max_abs(p.backward(delta, overwrite=True))
        return Trial(u_new, amplitude, error, Accepted(uh_new, n_new))

    def accept(self, trial: Trial, t: float, h: float, h_nominal: float) -> None:
        assert self._state is not None
        _, u, uh, nu = self._state
        self._state = (t + h, trial.u, trial.data.uh, trial.data.n)
        self._release(uh, nu, u if self._own else None)
        self._own = True

    def reject(self, trial: Trial) -> None:
        self._release(trial.data.uh, trial.u, trial.data.n)
