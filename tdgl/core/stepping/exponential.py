r"""What the exponential schemes share: the step-mean operator, the weight cache, spare arrays.

*Time dependence at fourth order.* Over a step [t, t+h] we form the exact integrating
factor ``Λ = ∫ L dt = h(σ + d s_ζζ) + (∫d1) s_ξξ + (∫d2) s_ξζ``, the integrals by 4-point
Gauss–Legendre quadrature (exact to degree 7), and run the scheme with the step-mean operator
``L̄ = Λ/h``; the remainder ``(L(τ) − L̄)Â``, which is O(h) and smooth in τ, is the second part
of the explicit term ``F(v̂, τ) = N̂(v) + (L(τ) − L̄) v̂``. The scheme therefore treats
``∂τÂ = L̄Â + F`` with a constant L̄ and a smooth explicit part, for which an exponential
Runge–Kutta method keeps its order; freezing d1, d2 at mid-step would instead commit an O(h²)
error. The measured order is tested (``tests/tdgl/core/test_etdrk4.py``). Every step checks
the diffusion tensor at its quadrature nodes (:class:`~tdgl.IllPosedError` unless
``allow_illposed``).

*Weights* are cached, one cache keyed on (h, mean d1, mean d2) holding the
:data:`CACHE_SIZE` sets used last (the set dropped lends its arrays to the new one): while L
is constant (no active ξ-terms, or constant d1, d2) they are computed once per step size while
it stays among them (the controller rounds adaptive steps to the grid 2^(j/8) so that the
cache hits). Modes with the same hL̄ share their weights: an L̄ without ξ-terms (after the drop
time, or no d1, d2) is the same in every row of the spectrum, and its weights are one row; L̄
is even in the wave vector (so are all the symbols, :mod:`tdgl.core.operators`), so the weights
of a full (complex) spectrum with ξ-terms are its rows 0…n//2, the other rows reading them
mirrored (:mod:`tdgl.core.kernels`, checked exactly on L̄).

*Spare arrays.* A fresh 1 MB array costs its page faults whenever glibc has returned the freed
one to the system (256²: 0.5 ms of a 5.8 ms trial step), so arrays found dead (rejected
trials, the states a step leaves behind) are kept by shape and dtype for the next trial.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any

import numpy as np

from ..errors import IllPosedError
from ..kernels import remainder_kernel, rows
from ..wellposedness import bad_points, evaluate, intervals_of
from .contract import Scheme, StepControl, StepStatistics

GL_NODES, GL_WEIGHTS = np.polynomial.legendre.leggauss(4)
CACHE_SIZE = 16
"""Cached sets of φ-weights. Misses of ETDRK4 in the benchmark scenes at tolerance 1e-6 by
cache size 8 / 16 / 32: (c) 59 / 44 / 41 of 541 steps, (a) 51 / 43 / 32 of 1691; a new entry's
fresh memory costs about as much as its φ-work (256², six fresh 1 MB arrays 2.1 ms, reused
0.11 ms), so a full cache recycles the arrays of the entry it drops."""
SPARE = 4
"""Dead arrays kept per shape and dtype for reuse (a step frees at most three)."""
STEP_GRID = 8
"""Adaptive steps are rounded down to powers of 2^(1/STEP_GRID) (cached weights are reused)."""

Remainder = tuple[Any, Any] | None
"""The coefficients (d1(τ) − mean d1, d2(τ) − mean d2) of (L(τ) − L̄), or None."""


class ExponentialScheme(Scheme):
    """An exponential Runge–Kutta scheme on the step-mean operator (module docstring).

    A subclass states ``weight_count`` (and ``cache_size``, the sets kept) and computes a
    weight set in :meth:`_compute_weights`.
    """

    step_grid = STEP_GRID
    weight_count: int
    cache_size = CACHE_SIZE

    def __init__(
        self,
        problem: Any,
        control: StepControl,
        statistics: StepStatistics,
        drop_time: float,
    ):
        super().__init__(problem, control, statistics, drop_time)
        self._cache: OrderedDict[tuple[float, complex, complex], tuple[np.ndarray, ...]] = (
            OrderedDict()
        )
        self._linear0 = self._compact(rows(problem.linear0))
        """the rows of L0 its weights need (one if it has no ξ-terms: the weights are then
        one row, read by every row of the spectrum)"""
        self._spare: dict[tuple[tuple[int, ...], np.dtype], list[np.ndarray]] = {}

    # weights --------------------------------------------------------------------------------
    def _weights(self, h: float, mean1: complex = 0j, mean2: complex = 0j) -> tuple[Any, ...]:
        """The weight set of z = hL̄ with L̄ = L0 + mean1 s_ξξ + mean2 s_ξζ (cached), as 2D
        arrays (rows, last axis): one row shared by every row of the spectrum when L̄ is the
        same in each (no ξ-terms); the rows 0…rows//2 when L̄ is point-symmetric (the other
        rows are their mirrors, :mod:`tdgl.core.kernels`); else one row per row."""
        key = (h, mean1, mean2)
        weights = self._cache.get(key)
        if weights is not None:
            self.statistics.phi_reused += 1
            self._cache.move_to_end(key)
            return weights
        p = self.problem
        if mean1 == 0 and mean2 == 0:
            linear = self._linear0
        else:
            linear = self._compact(rows(p.linear0 + mean1 * p.s_xx + mean2 * p.s_xz))
        z = np.ascontiguousarray(h * linear, dtype=complex)
        weights = None
        if (
            len(self._cache) >= self.cache_size
        ):  # the least recently used entry's arrays are reused
            _, weights = self._cache.popitem(last=False)
            if weights[0].shape != z.shape:
                weights = None
        if weights is None:
            weights = tuple(np.empty_like(z) for _ in range(self.weight_count))
        self._compute_weights(z, h, weights)
        self.statistics.phi_evaluations += 1
        self._cache[key] = weights
        return weights

    def _compute_weights(self, z: np.ndarray, h: float, out: tuple[np.ndarray, ...]) -> None:
        """Write the weights of z = hL̄ (2D: the rows the layout needs) into ``out``."""
        raise NotImplementedError

    def _full_rows(self) -> int:
        """Rows of the full spectrum (the mirror of row r is row full_rows − r)."""
        return rows(self.problem.linear0).shape[0]

    def _compact(self, linear: np.ndarray) -> np.ndarray:
        """The rows of an operator (2D: rows, last axis) that its weights need: one if all rows
        are equal; rows 0…rows//2 if it is point-symmetric, L̄[−r, −c] = L̄[r, c] (exactly; a
        full spectrum, three rows or more); else all."""
        if np.all(linear == linear[:1]):
            return linear[:1]
        n = linear.shape[0]
        if self.problem.real or n < 3:
            return linear
        mirrored = np.roll(linear[::-1, ::-1], 1, axis=(0, 1))  # [r, c] -> [−r, −c]
        return linear[: n // 2 + 1] if np.array_equal(linear, mirrored) else linear

    # the step-mean operator ------------------------------------------------------------------
    def _hybrid_operator(
        self, t: float, h: float, nodes: tuple[float, ...]
    ) -> tuple[complex, complex, list[Remainder]]:
        """Means of d1, d2 over [t, t + h] and the remainders (L(τ) − L̄) at τ = t + c·h for
        the stage nodes c, each as the pair (d1(τ) − mean d1, d2(τ) − mean d2).

        Constant d1, d2 have no remainders (``None``).
        """
        p = self.problem
        times = np.concatenate([t + 0.5 * h * (1 + GL_NODES), [t + c * h for c in nodes]])
        d1v, d2v = evaluate(p.d1, times), evaluate(p.d2, times)
        self._check_coefficients(times, d1v, d2v)
        if np.all(d1v == d1v[0]) and np.all(d2v == d2v[0]):
            return complex(d1v[0]), complex(d2v[0]), [None] * len(nodes)
        w = 0.5 * GL_WEIGHTS
        mean1, mean2 = complex(np.dot(w, d1v[:4])), complex(np.dot(w, d2v[:4]))
        remainders: list[Remainder] = [
            (d1v[4 + i] - mean1, d2v[4 + i] - mean2) for i in range(len(nodes))
        ]
        return mean1, mean2, remainders

    def _check_coefficients(self, times: np.ndarray, d1v: np.ndarray, d2v: np.ndarray) -> None:
        """Refuse to step where the diffusion tensor is ill posed (unless allowed)."""
        if self.control.allow_illposed:
            return
        order = np.argsort(times)
        masks = bad_points(self.problem.d, d1v[order], d2v[order])
        result = intervals_of(times[order], masks)
        if not result.ok:
            msg = (
                f"ill-posed coefficients met during the run: {result.describe()}; pass "
                "allow_illposed=True to integrate anyway"
            )
            raise IllPosedError(msg, intervals=list(result.intervals), t_safe=result.t_safe)

    def _explicit(
        self,
        vh: np.ndarray,
        remainder: Remainder,
        n: np.ndarray | None = None,
        overwrite: bool = False,
    ) -> Any:
        """F(v̂) = N̂(v) (+ (L(τ) − L̄) v̂); ``n`` is N̂(v) when already known (not modified).
        ``overwrite``: v̂ is not needed afterwards; without a remainder N̂(v) is then formed in
        its memory."""
        if n is None:
            self.statistics.rhs += 1
            in_place = overwrite and remainder is None
            n = self.problem.nonlinear_spectral(vh, overwrite=in_place)
        elif remainder is not None:
            n = n.copy()
        if remainder is not None:
            self._add_remainder(n, vh, remainder)
        return n

    def _add_remainder(self, n: np.ndarray, vh: np.ndarray, remainder: tuple[Any, Any]) -> None:
        """n += (L(τ) − L̄)·v̂ in place, the remainder given by its coefficients (c1, c2)."""
        p = self.problem
        remainder_kernel(n, vh, p.s_xx, p.s_xz, complex(remainder[0]), complex(remainder[1]))

    # spare arrays ----------------------------------------------------------------------------
    def _take(self, like: np.ndarray) -> np.ndarray:
        """An array of the shape and dtype of ``like``: a spare one if there is one."""
        spare = self._spare.get((like.shape, like.dtype))
        return spare.pop() if spare else np.empty_like(like)

    def _release(self, *arrays: np.ndarray | None) -> None:
        """Keep dead arrays (not referenced anywhere else) for :meth:`_take`, a few per kind."""
        for a in arrays:
            if a is not None:
                spare = self._spare.setdefault((a.shape, a.dtype), [])
                if len(spare) < SPARE:
                    spare.append(a)
