r"""Fourth-order exponential time differencing (Cox–Matthews ETDRK4): weights, stages, estimate.

Design note
-----------
*Method.* The equation in Fourier space is ``∂τ Â = L(τ) Â + N̂(A)``
(:mod:`tdgl.core.spectral`), stepped with the step-mean operator L̄ and the explicit part
``F(v̂, τ) = N̂(v) + (L(τ) − L̄) v̂`` (:mod:`tdgl.core.stepping.exponential`). A step of size h
from (t, Â) with ``E = e^{hL̄}``, ``E2 = e^{hL̄/2}``, ``Q = (h/2)φ1(hL̄/2)`` and the weights
``b1 = h(φ1 − 3φ2 + 4φ3)``, ``b2 = h(2φ2 − 4φ3)``, ``b4 = h(4φ3 − φ2)`` of ``hL̄`` is::

    â = E2 Â + Q F(Â, t)
    b̂ = E2 Â + Q F(â, t + h/2)
    ĉ = E2 â + Q (2F(b̂, t + h/2) − F(Â, t))
    Â(t + h) = E Â + b1 F(Â, t) + b2 [F(â, t + h/2) + F(b̂, t + h/2)] + b4 F(ĉ, t + h)

The element-wise work of each line is one fused numba kernel (:mod:`tdgl.core.kernels`); the
φ-functions are those of :mod:`tdgl.core.phi_functions`, φ0, φ1 of hL̄/2 formed without the
φ2, φ3 that E2 and Q do not need, and E = E2² (one complex exponential per mode).

*Error estimate* (embedded, no step doubling). The last line is the exponential quadrature
of F through F(t), the mean (F(â) + F(b̂))/2 at t + h/2 and F(ĉ) at t + h. Replacing F(ĉ)
(ĉ is only second-order accurate) by F(Â(t + h)), which the next step needs anyway (first
same as last), gives an embedded third-order solution from the same stages; their difference
``δ = b4 [F(Â(t + h), t + h) − F(ĉ, t + h)]`` is O(h⁴), an estimate of the local error of the
third-order solution and a bound on that of the accepted fourth-order one (local
extrapolation). A trial step costs eight FFTs (two per stage, one for Â(t + h) in physical
space, one for its N̂) plus one for max|δ| in physical space, against 23 for step doubling;
the φ-weights are computed once per trial step (one step size, not h and h/2).

*The quadrature term of the estimate.* δ sees the step's errors only through the Jacobian of
N (F(ĉ) − F(Â(t + h)) = N'·(ĉ − Â(t + h))); it is blind to the error of the exponential
quadrature of F along the solution, which dominates where N' is small: in the growth of a
pattern from small noise (N' ∝ |A|² ≈ 1e-4 at |A| = 0.01, while N ∝ e^{3σt} varies on the time
scale 1/3σ). Scene (c) of the benchmarks took steps h = 1 there and its final error stalled
near 4e-7 at any tolerance, while fixed steps h = 0.08 reached 4e-7 in 250 steps. The estimate
is therefore the difference to a second embedded solution, which also replaces the mid-step
values (F(â) + F(b̂))/2 by the quadratic through F̂ at the previous step's start, at t and at
t + h (an exponential Adams–Moulton rule of order three, whose error, unlike the symmetric
Cox–Matthews quadrature's, does not vanish for L̄ → 0): ``δ + wq·(l0 F̂_{n−1} + l1 F̂_n +
l2 F̂_{n+1} − (F̂(â) + F̂(b̂))/2)`` with ``wq = 4h(φ2 − 2φ3) = 2b2`` and the Lagrange weights l at
t + h/2, still O(h⁴). No extra FFT: it is added to δ before its transform. The first step of a
run (and steps with time-dependent d1, d2, whose F depends on the step's L̄) use δ alone; a run
continued from where the last one ended keeps its previous F̂.

*Local and global error.* The tolerance bounds the per-step estimate δ (a third-order
local error), which overestimates the accepted fourth-order step's own local error (measured
by a factor 10–50 at h = 0.1 … 0.0125, ``tests/tdgl/core/test_embedded.py``); the global error
is the accumulation of the fourth-order local errors, amplified or damped by the dynamics.
Measured (with δ alone and the scale max(1, max|A|), before the quadrature term and the
relative scale) on the smooth 2D problem with time-dependent d1, d2 of the order test (max|A| ≈
0.6, τ = 0 … 2): tolerance 1e-4, 1e-6, 1e-8 give global max-errors 1.1e-5, 1.6e-7, 1.4e-9, i.e.
about 0.15·tolerance; at the stability edge of large steps (a slow approach to an equilibrium
over τ = 10⁶) about 0.4·tolerance. Growing or chaotic dynamics amplify the local errors: there
the global error can exceed the tolerance, and the tolerance must be taken smaller. The growth
of a pattern from noise of 0.01 is not such a case any more (relative scale, quadrature term):
1D cubic–quintic, tolerance 1e-5, 1e-7, 1e-9 give 3.9e-7, 3.4e-8, 3.4e-10 relative max-error
against DOP853 (``tests/tdgl/core/test_growth_control.py``).

*References.* S. M. Cox and P. C. Matthews, J. Comput. Phys. 176, 430 (2002) (the method);
the embedded estimate from the same stages is in the spirit of the embedded ETD Runge–Kutta
pairs of P. Whalen, M. Brio and J. V. Moloney, J. Comput. Phys. 280, 579 (2015). The equations
are eq:red_TDGL3_layer, eq:GL5_red, eq:hybrid_GL3_red and eq:hybrid_GL5_red of the paper.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..kernels import (
    combine_estimate_kernel,
    combine_kernel,
    estimate_final_kernel,
    estimate_kernel,
    flat,
    max_abs,
    rows,
    stage_a_kernel,
    stage_b_kernel,
    stage_c_kernel,
    weights_kernel,
)
from .contract import Trial
from .exponential import CACHE_SIZE, ExponentialScheme


class Stages(NamedTuple):
    """What one step leaves for its embedded error estimate."""

    uh: np.ndarray
    """Â at t + h (fourth order)"""
    fc: np.ndarray
    """F(ĉ, t + h), or (with ``c2``) the part of the estimate without F(Â(t + h))"""
    b4: np.ndarray
    """the weight of F(ĉ)"""
    remainder: Any
    """the coefficients (d1 − mean d1, d2 − mean d2) of (L(t + h) − L̄), or None"""
    b2: np.ndarray
    """the weight of the mid-step values (half the weight 4h(φ2 − 2φ3) of the quadrature term
    of the estimate)"""
    c2: float | None
    """2·l2, the Lagrange weight of F(Â(t + h)) in the quadrature term (None: δ alone)"""


class Accepted(NamedTuple):
    """A trial's state: Â and N̂ at t + h."""

    uh: np.ndarray
    n: np.ndarray


class ETDRK4(ExponentialScheme, name="etdrk4"):
    """Cox–Matthews ETDRK4 with its embedded third-order estimate (module docstring)."""

    description = "ETDRK4 (Cox–Matthews), step-mean integrating factor"
    estimate_order = 4
    weight_count = 6
    arrays = 6 * CACHE_SIZE + 16
    """six weight arrays per cached set; the state (A, Â, N̂), the previous F̂, the three
    stage buffers, a trial's A, Â, N̂ and estimate, the spare arrays and FFT temporaries"""

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._history: tuple[float, np.ndarray] | None = None
        """(t, F̂) at the start of the last accepted step (the quadrature term of the estimate)"""
        self._work: list[np.ndarray] = []
        """three buffers for the stages that die within a trial step (â, b̂, ĉ, each then
        holding its F), reused so that the step allocates only what it returns"""
        self._state: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None
        """(t, A, Â, N̂) of the current state"""
        self._own = False
        """whether the current A is the scheme's (else the caller's: never reused)"""

    @property
    def u(self) -> np.ndarray:
        assert self._state is not None
        return self._state[1]

    def _compute_weights(self, z: np.ndarray, h: float, out: tuple[np.ndarray, ...]) -> None:
        weights_kernel(z, self._full_rows(), self.problem.shape[-1], h, *(flat(w) for w in out))

    # the scheme's state ----------------------------------------------------------------------
    def start(self, u: np.ndarray, t: float) -> None:
        last = self._state
        if last is None or last[0] != t or not np.array_equal(last[1], u):
            self._history = None  # not a continuation of the last run: no previous F̂
        p = self.problem
        uh = p.forward(u)
        self.statistics.rhs += 1
        self._state = (t, u, uh, p.nonlinear(u))
        self._own = False

    def trial(self, t: float, h: float, estimate: bool = True) -> Trial:
        """A step with its embedded error estimate max|δ| (see the module docstring);
        without ``estimate`` the plain fourth-order step (no quadrature term, no max|δ|)."""
        assert self._state is not None
        _, _, uh, nu = self._state
        p = self.problem
        if not estimate:
            uh_new = self.step(uh, nu, t, h).uh
            u_new = p.backward(uh_new)
            self.statistics.rhs += 1
            n_new, amplitude = p.nonlinear_and_max(u_new)
            return Trial(u_new, amplitude, np.nan, Accepted(uh_new, n_new))
        stages = self.step(uh, nu, t, h, self._history)
        if p.real:  # real FFTs do not work in place
            u_new = p.backward(stages.uh)
        else:
            u_new = self._take(stages.uh)
            np.copyto(u_new, stages.uh)
            u_new = p.backward(u_new, overwrite=True)
        self.statistics.rhs += 1
        n_new, amplitude = p.nonlinear_and_max(u_new, self._take(u_new))
        f_new = n_new
        if stages.remainder is not None:
            f_new = n_new.copy()
            self._add_remainder(f_new, stages.uh, stages.remainder)
        delta = stages.fc  # F(ĉ) is no longer needed: δ reuses its memory
        if stages.c2 is not None:  # δ and the quadrature term: add their F(Â(t + h)) part
            estimate_final_kernel(stages.b4, stages.b2, stages.c2, rows(f_new), rows(delta))
        else:
            estimate_kernel(stages.b4, rows(f_new), rows(delta))
        error = max_abs(p.backward(delta, overwrite=True))
        return Trial(u_new, amplitude, error, Accepted(stages.uh, n_new))

    def accept(self, trial: Trial, t: float, h: float, h_nominal: float) -> None:
        assert self._state is not None
        _, u, uh, nu = self._state
        dead = [uh, u if self._own else None]
        if self._history is None or h >= h_nominal / 16:
            # a step clipped far below h_nominal (to end a segment) keeps the older node:
            # nodes closer than h/16 would amplify round-off in the quadrature term
            dead.append(self._history[1] if self._history is not None else None)
            self._history = (t, nu)
        else:
            dead.append(nu)
        self._state = (t + h, trial.u, trial.data.uh, trial.data.n)
        self._release(*dead)
        self._own = True

    def reject(self, trial: Trial) -> None:
        self._release(trial.data.uh, trial.u, trial.data.n)

    # one step -------------------------------------------------------------------------------
    def step(
        self,
        uh: np.ndarray,
        nu: np.ndarray,
        t: float,
        h: float,
        history: tuple[float, np.ndarray] | None = None,
    ) -> Stages:
        """One ETDRK4 step of size h from (t, Â), given N̂(A) at t (see the module docstring).

        Args:
            uh: Fourier coefficients Â at t.
            nu: N̂ of the same state.
            t: the time.
            h: the step.
            history: (t_prev, F̂ at t_prev) of the previous step, for the quadrature term of
                the estimate (used when the step has no remainders).

        Returns:
            Â at t + h, and F(ĉ) (or the estimate's part without F(Â(t + h))), b4, b2 and
            the remainder at t + h for the embedded estimate.
        """
        if t < self.drop_time:
            self.statistics.trial_steps_with_xi_terms += 1
            mean1, mean2, (r0, rh, r1) = self._hybrid_operator(t, h, (0.0, 0.5, 1.0))
        else:
            mean1 = mean2 = 0j
            r0 = rh = r1 = None
        e, e2, q, b1, b2, b4 = self._weights(h, mean1, mean2)
        F = self._explicit
        fu = F(uh, r0, nu)
        work = self._work
        if not work or work[0].shape != uh.shape or work[0].dtype != uh.dtype:
            work[:] = [np.empty_like(uh) for _ in range(3)]
        ah, bh, ch = work
        e2a = self._take(uh)  # E2·â's memory becomes Â(t + h), which the step returns
        stage_a_kernel(e2, rows(uh), q, rows(fu), rows(ah), rows(e2a))
        fa = F(ah, rh, overwrite=True)  # â is no longer needed: F(â) is formed in its memory
        stage_b_kernel(e2, rows(uh), q, rows(fa), rows(bh))  # b̂ = E2 Â + Q F(â)
        fb = F(bh, rh, overwrite=True)  # b̂ is no longer needed: F(b̂) is formed in its memory
        stage_c_kernel(rows(e2a), q, rows(fb), rows(fu), rows(ch))  # ĉ
        fc = F(ch, r1, overwrite=True)
        out = e2a  # E2·â is no longer needed: the update reuses its memory
        if history is not None and r1 is None and history[0] < t:
            # the quadratic through F̂ at t_prev, t, t + h, at t + h/2 (Lagrange weights)
            r = (t - history[0]) / h
            l0, l1, l2 = (
                -0.25 / (r * (r + 1.0)),
                (1.0 + 2.0 * r) / (4.0 * r),
                (1.0 + 2.0 * r) / (4.0 * (1.0 + r)),
            )
            combine_estimate_kernel(
                e, rows(uh), b1, rows(fu), b2, rows(fa), rows(fb), b4, rows(fc),
                rows(history[1]), 2.0 * l0, 2.0 * l1, rows(out),
            )  # fmt: skip
            return Stages(out, fc, b4, r1, b2, 2.0 * l2)
        combine_kernel(e, rows(uh), b1, rows(fu), b2, rows(fa), rows(fb), b4, rows(fc), rows(out))
        return Stages(out, fc, b4, r1, b2, None)
