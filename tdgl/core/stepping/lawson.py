r"""Lawson (integrating-factor) DOP853: the eighth-order pair on the equation without stiffness.

Design note
-----------
*Method.* With the step-mean operator L̄ and explicit part F of
:mod:`tdgl.core.stepping.exponential`, ``v(τ) = e^{−(τ − t)L̄} Â(τ)`` obeys
``v' = e^{−(τ − t)L̄} F(e^{(τ − t)L̄} v, τ)``, which has no stiff linear part; Dormand–Prince
8(5,3) (scipy's ``DOP853`` tableau, as :mod:`tdgl.core.stepping.dop853`) advances it. In the
variables of the step, with ``E_c = e^{c hL̄}`` at the stage nodes c::

    U_i = E_{c_i} (Â + h Σ_{j<i} a_ij G_j),   G_j = E_{−c_j} F(U_j, t + c_j h)
    Â(t + h) = E_1 (Â + h Σ_j b_j G_j)

and the estimate is DOP853's (Hairer's combination of its fifth- and third-order differences
``h Σ e_j G_j``, carried to t + h by E_1, RMS over the grid in physical space). The linear part
is exact, so the step is limited by the accuracy of the nonlinear part alone: where L is mildly
stiff (its largest rates a few times 1/h) the step of explicit DOP853 is at its stability
limit, and this one is not. Where L is stiff the method is stable but its error constant grows
with |hL̄| (Lawson methods have no stiff order): the exponential schemes are the method there.
E_{−c} overflows for |c hλ| > 709 (a non-finite trial, rejected: the step shrinks). 24 FFTs
per trial step (12 stages, the 13th at the new state is the next step's first), none for the
estimate (its norm is taken in Fourier space, Parseval).

*Weights.* E_c and E_{−c} at the distinct nodes of the tableau (10 nonzero), cached per step
size like the exponential schemes' (one shared row without ξ-terms, the point-symmetric half).

*References.* J. D. Lawson, SIAM J. Numer. Anal. 4, 372 (1967); E. Hairer, S. P. Nørsett and
G. Wanner, Solving Ordinary Differential Equations I (Springer, 1993), Section II.10.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from scipy.integrate import DOP853 as _TABLEAU

from ..kernels import rows
from ..stage_kernels import combination_kernel, lawson_error_kernel, lawson_stage_kernel
from .contract import Trial
from .exponential import ExponentialScheme

STAGES = _TABLEAU.n_stages
NODES = tuple(sorted({float(c) for c in _TABLEAU.C[:STAGES]} | {1.0}))
"""The distinct stage nodes (0 and 1 included)."""
_INDEX = {c: i for i, c in enumerate(NODES)}
CACHE_SIZE = 8
"""Cached weight sets (E_c and E_−c at every node: 2·len(NODES) arrays each)."""


class Accepted(NamedTuple):
    """A trial's state: Â and N̂ at t + h."""

    uh: np.ndarray
    n: np.ndarray


class Lawson8(ExponentialScheme, name="lawson8"):
    """Lawson (integrating-factor) DOP853 (module docstring)."""

    description = "Lawson DOP853 (integrating factor, eighth order) on the Fourier system"
    estimate_order = 8
    weight_count = 2 * len(NODES)
    cache_size = CACHE_SIZE
    arrays = 2 * len(NODES) * CACHE_SIZE + STAGES + 9
    """the cached E_±c; the stages and the new state's F; A, Â of the state and of a trial, the
    stage argument and FFT temporaries"""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._state: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None
        """(t, A, Â, N̂) of the current state"""
        self._stages: np.ndarray | None = None

    @property
    def u(self) -> np.ndarray:
        assert self._state is not None
        return self._state[1]

    def _compute_weights(self, z: np.ndarray, h: float, out: tuple[np.ndarray, ...]) -> None:
        n = len(NODES)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            for i, c in enumerate(NODES):
                np.exp(c * z, out=out[i])
                np.divide(1.0, out[i], out=out[n + i])  # E_−c = 1/E_c

    def start(self, u: np.ndarray, t: float) -> None:
        p = self.problem
        uh = p.forward(u)
        self.statistics.rhs += 1
        self._state = (t, u, uh, p.nonlinear(u))

    def trial(self, t: float, h: float, estimate: bool = True) -> Trial:
        assert self._state is not None
        _, _, uh, nu = self._state
        p = self.problem
        c = _TABLEAU.C
        if t < self.drop_time:
            self.statistics.trial_steps_with_xi_terms += 1
            mean1, mean2, remainders = self._hybrid_operator(t, h, NODES)
        else:
            mean1 = mean2 = 0j
            remainders = [None] * len(NODES)
        weights = self._weights(h, mean1, mean2)
        n = len(NODES)

        def e(node: float, sign: int) -> np.ndarray:
            return rows(weights[_INDEX[node] + (0 if sign > 0 else n)])

        y = rows(uh)
        if self._stages is None or self._stages.shape[1:] != y.shape:
            self._stages = np.empty((STAGES + 1, *y.shape), dtype=complex)
        k = self._stages
        k[0] = rows(self._explicit(uh, remainders[0], nu))  # G_0 = F(Â, t): E_0 = 1
        a = _TABLEAU.A
        stage = np.empty_like(uh)
        with np.errstate(all="ignore"):  # overflow of E_−c: a non-finite trial, rejected
            for s in range(1, STAGES):
                node = float(c[s])
                lawson_stage_kernel(y, k, h * a[s, :s], e(node, 1), rows(stage))
                fs = self._explicit(stage, remainders[_INDEX[node]], overwrite=True)
                combination_kernel((e(node, -1),), (rows(fs),), k[s])
            uh_new = np.empty_like(uh)
            lawson_stage_kernel(y, k, h * _TABLEAU.B, e(1.0, 1), rows(uh_new))
            u_new = p.backward(uh_new)
            self.statistics.rhs += 1
            n_new, amplitude = p.nonlinear_and_max(u_new)
            f_new = n_new
            if remainders[-1] is not None:
                f_new = n_new.copy()
                self._add_remainder(f_new, uh_new, remainders[-1])
            combination_kernel((e(1.0, -1),), (rows(f_new),), k[STAGES])
            error = math.nan
            if estimate:
                scale = math.sqrt(y.size) * math.sqrt(math.prod(p.shape))
                s5, s3 = lawson_error_kernel(k, _TABLEAU.E5, _TABLEAU.E3, e(1.0, 1))
                e5, e3 = math.sqrt(s5) / scale, math.sqrt(s3) / scale
                denominator = math.sqrt(e5 * e5 + 0.01 * e3 * e3)
                if denominator > 0:
                    error = h * e5 * e5 / denominator
                else:  # 0: an exact step; NaN: non-finite stages (rejected)
                    error = 0.0 if denominator == 0 else math.nan
        return Trial(u_new, amplitude, error, Accepted(uh_new, n_new))

    def accept(self, trial: Trial, t: float, h: float, h_nominal: float) -> None:
        self._state = (t + h, trial.u, trial.data.uh, trial.data.n)
