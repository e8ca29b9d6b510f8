"""Pseudo-arclength continuation (Keller) with step control and located special points.

The unknowns and the parameter form x = (u, p). From a point x on the branch with unit tangent
t, a step of length ds predicts x + ds·t and corrects it by Newton's method on the bordered
system

    G(u, p) = 0,        ⟨t, x − (x₀ + ds·t)⟩ = 0,

in the metric ⟨a, b⟩ of :mod:`continuation.problem` (rule 4). The new tangent solves
[∂G/∂u, ∂G/∂p; t_old] t = (0, 1) and is normalised, so that the branch keeps its direction
through folds. Step control: a failed Newton correction, an inadmissible iterate (rule 5) or a
turn of the tangent by more than arccos :data:`MIN_COS` halves ds; a correction in at most
:data:`FAST_NEWTON` iterations lets ds grow by :data:`DS_GROWTH` up to ``ds_max``.

Special points between two accepted points are detected from three test functions and then
located by bisection in arclength (to :data:`LOCATION_TOLERANCE` of the step):

* fold: dp/ds, the parameter component of the tangent, changes sign;
* branch point: the sign of det[∂G/∂u, ∂G/∂p; t] changes (it equals det(∂G/∂u)·dp/ds up to a
  positive factor, so it keeps its sign through a fold and changes it where a simple real
  eigenvalue crosses zero away from one);
* Hopf point: the number of unstable eigenvalues of the problem's spectrum (rule 6) changes
  and the eigenvalues that crossed form a complex pair (a change by a real pair without a
  determinant sign change, as at a double eigenvalue of a symmetric state, is a branch point).

A branch ends where the parameter reaches one of its bounds (the last point is solved at the
bound exactly), where the problem says so (rule 8; that point is not part of the branch),
after ``max_steps`` steps, or when the step underflows ``ds_min``.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import replace

import numpy as np
import scipy.linalg

from foundation.checks import integer_at_least, real_scalar

from .branch import Branch, Point, Statistics
from .problem import Problem

DS_GROWTH = 1.3
"""Factor by which the step grows after a fast Newton correction."""
DS_SHRINK = 0.5
"""Factor by which the step shrinks after a rejected trial step."""
FAST_NEWTON = 4
"""A correction in at most this many Newton iterations lets the step grow."""
MIN_COS = 0.9
"""Smallest cosine between successive tangents (a sharper turn is a rejected step)."""
ZERO_TOLERANCE = 1e-12
"""Eigenvalues with |Re λ| ≤ ZERO_TOLERANCE · max|λ| are too close to zero to count as stable
or unstable; a point that has one does not take part in the detection of a change of count."""
LOCATION_TOLERANCE = 1e-10
"""A special point is located to this fraction of the step that contains it."""
START_NEWTON = 50
"""Newton iterations allowed to correct the starting guess."""


class Continuation:
    """Follow the branch of G(u, p) = 0 through (u0, p0): an iterator over its points.

    Iterating yields the corrected start, then every accepted point and every located special
    point in order of arclength; afterwards :attr:`message` says why it ended and
    :attr:`stats` what it cost. Interrupting the iteration (Ctrl-C) leaves every point yielded
    so far with the caller.

    Args:
        problem: the :class:`~continuation.problem.Problem`.
        u0: a guess of the unknowns at ``p0`` (corrected at fixed p first).
        p0: the starting parameter.
        bounds: the branch ends where p leaves (low, high).
        direction: initial direction, +1 or −1 (of p), or a vector (n + 1,) the first tangent
            is to point along.
        ds: first arclength step.
        ds_min: smallest step before the continuation gives up.
        ds_max: largest step.
        max_steps: most accepted steps.
        tol: Newton converges when the max-norm of the bordered residual is below ``tol``.
        max_newton: Newton iterations per correction.

    Raises:
        ValueError: bad arguments, or a start that does not converge.
    """

    def __init__(
        self,
        problem: Problem,
        u0: np.ndarray,
        p0: float,
        *,
        bounds: tuple[float, float],
        direction: int | np.ndarray = 1,
        ds: float = 0.01,
        ds_min: float = 1e-9,
        ds_max: float = 0.1,
        max_steps: int = 500,
        tol: float = 1e-10,
        max_newton: int = 12,
    ) -> None:
        self.problem = problem
        self.p0 = real_scalar("p0", p0)
        low, high = (real_scalar("bounds", b) for b in bounds)
        if not low < high:
            msg = f"bounds = {bounds!r} must be (low, high) with low < high"
            raise ValueError(msg)
        if not low <= self.p0 <= high:
            msg = f"p0 = {p0!r} must lie within bounds = {bounds!r}"
            raise ValueError(msg)
        self.bounds = (low, high)
        self.ds = real_scalar("ds", ds, positive=True)
        self.ds_min = real_scalar("ds_min", ds_min, positive=True)
        self.ds_max = real_scalar("ds_max", ds_max, positive=True)
        self.max_steps = integer_at_least("max_steps", max_steps, 0)
        self.tol = real_scalar("tol", tol, positive=True)
        self.max_newton = integer_at_least("max_newton", max_newton, 1)
        self.u0 = np.asarray(u0, dtype=float)
        weights = np.asarray(problem.weights, dtype=float)
        if self.u0.ndim != 1 or weights.shape != self.u0.shape or not np.all(weights > 0):
            msg = (
                f"u0 must be a vector and problem.weights positive of the same length; got "
                f"{self.u0.shape} and {weights.shape}"
            )
            raise ValueError(msg)
        n = self.u0.size
        self._metric = np.concatenate([1.0 / (n * weights**2), [1.0 / problem.p_scale**2]])
        if isinstance(direction, int | np.integer) and direction in (-1, 1):
            seed = np.zeros(n + 1)
            seed[-1] = float(direction)
        else:
            seed = np.asarray(direction, dtype=float)
            if seed.shape != (n + 1,) or not np.all(np.isfinite(seed)) or not np.any(seed):
                msg = f"direction must be +1, -1 or a finite nonzero vector of length {n + 1}"
                raise ValueError(msg)
        self._seed = seed
        self.stats = Statistics()
        self.message = "not started"
        self.rejection = ""

    # --- linear algebra of the bordered system ---------------------------------------------
    def inner(self, a: np.ndarray, b: np.ndarray) -> float:
        """The arclength metric ⟨a, b⟩ on vectors (u, p)."""
        return float(np.sum(self._metric * a * b))

    def _bordered(self, x: np.ndarray, row: np.ndarray) -> np.ndarray:
        u, p = x[:-1], float(x[-1])
        self.stats.jacobians += 1
        jac, dp = self.problem.jacobian(u, p), self.problem.parameter_derivative(u, p)
        top = np.column_stack([jac, dp])
        return np.vstack([top, self._metric * row])

    def _correct(
        self, predictor: np.ndarray, direction: np.ndarray, max_iter: int | None = None
    ) -> tuple[np.ndarray, int] | None:
        """Newton on G = 0, ⟨direction, x − predictor⟩ = 0; (x, iterations) or None."""
        x = predictor.copy()
        iterations = max_iter or self.max_newton
        for iteration in range(iterations + 1):
            u, p = x[:-1], float(x[-1])
            reason = self.problem.inadmissible(u, p)
            if reason is not None:
                self.rejection = f"a Newton iterate is inadmissible ({reason})"
                return None
            residual = np.append(self.problem.residual(u, p), self.inner(direction, x - predictor))
            if not np.all(np.isfinite(residual)):
                self.rejection = "the residual is not finite"
                return None
            if np.max(np.abs(residual)) <= self.tol:
                return x, iteration
            if iteration == iterations:
                break
            self.stats.newton_iterations += 1
            try:
                with warnings.catch_warnings():  # near a singular point; the residual decides
                    warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                    x = x - scipy.linalg.solve(self._bordered(x, direction), residual)
            except (np.linalg.LinAlgError, ValueError):
                self.rejection = "the bordered Jacobian is singular"
                return None
        self.rejection = f"Newton did not converge in {iterations} iterations"
        return None

    def _tangent(self, x: np.ndarray, seed: np.ndarray) -> tuple[np.ndarray, int]:
        """Unit tangent at x oriented along ``seed``, and the sign of the bordered determinant."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            lu, piv = scipy.linalg.lu_factor(self._bordered(x, seed), check_finite=False)
        rhs = np.zeros(x.size)
        rhs[-1] = 1.0
        t = scipy.linalg.lu_solve((lu, piv), rhs)
        swaps = int(np.sum(piv != np.arange(piv.size)))
        sign = int(np.prod(np.sign(np.diag(lu)))) * (-1) ** swaps
        return t / np.sqrt(self.inner(t, t)), sign

    def _spectrum(self, x: np.ndarray) -> tuple[np.ndarray | None, int | None]:
        eig = self.problem.spectrum(x[:-1], float(x[-1]))
        if eig is None:
            return None, None
        self.stats.spectra += 1
        eig = np.asarray(eig)
        return eig, _unstable(eig)

    # --- the iteration ----------------------------------------------------------------------
    def __iter__(self) -> Iterator[Point]:
        started = time.perf_counter()
        try:
            yield from self._run()
        finally:
            self.stats.wall_s += time.perf_counter() - started

    def _run(self) -> Iterator[Point]:
        n = self.u0.size
        pin = np.zeros(n + 1)
        pin[-1] = 1.0
        start = self._correct(np.append(self.u0, self.p0), pin, START_NEWTON)
        if start is None:
            msg = f"the start at {self.problem.name} = {self.p0!r} did not converge to a solution"
            raise ValueError(msg)
        x = start[0]
        self.problem.accept(x[:-1], float(x[-1]))
        t, det = self._tangent(x, self._seed)
        eig, count = self._spectrum(x)
        s, ds = 0.0, min(self.ds, self.ds_max)
        yield Point(x[:-1].copy(), float(x[-1]), t, s, eig, count)
        self.message = f"reached max_steps = {self.max_steps}"
        while self.stats.steps < self.max_steps:
            trial = self._step(x, t, ds)
            if trial is None:
                self.stats.rejected += 1
                ds *= DS_SHRINK
                if ds < self.ds_min:
                    self.message = (
                        f"step size underflow (ds < {self.ds_min:g}) at "
                        f"{self.problem.name} = {x[-1]:.8g}: {self.rejection}"
                    )
                    return
                continue
            x1, iterations, t1, det1 = trial
            reason = self.problem.terminal(x1[:-1], float(x1[-1]), x[:-1], float(x[-1]))
            if reason is not None:
                self.message = reason
                return
            eig1, count1 = self._spectrum(x1)
            events = self._events(x, t, ds, (t1, det1, count1), (det, count, eig, eig1), s)
            low, high = self.bounds
            outside = not low <= x1[-1] <= high
            if outside:
                bound = high if x1[-1] > high else low
                x1 = self._at_bound(x, x1, bound)
                if x1 is None:
                    self.message = f"could not solve at the bound {self.problem.name} = {bound:g}"
                    yield from (e for e in events if low <= e.p <= high)
                    return
                t1, det1 = self._tangent(x1, t)
                eig1, count1 = self._spectrum(x1)
                events = [e for e in events if low <= e.p <= high]
            yield from events
            s += ds
            if self.problem.accept(x1[:-1], float(x1[-1])):
                t1, det1 = self._tangent(x1, t1)
            self.stats.steps += 1
            yield Point(x1[:-1].copy(), float(x1[-1]), t1, s, eig1, count1)
            if outside:
                self.message = f"reached the bound {self.problem.name} = {x1[-1]:.8g}"
                return
            x, t, det, count, eig = x1, t1, det1, count1, eig1
            if iterations <= FAST_NEWTON:
                ds = min(ds * DS_GROWTH, self.ds_max)

    def _step(self, x: np.ndarray, t: np.ndarray, ds: float) -> tuple | None:
        """One trial step: (x1, iterations, tangent, determinant sign) or None if rejected."""
        corrected = self._correct(x + ds * t, t)
        if corrected is None:
            return None
        x1, iterations = corrected
        try:
            t1, det1 = self._tangent(x1, t)
        except (np.linalg.LinAlgError, ValueError):
            return None
        if not np.all(np.isfinite(t1)) or self.inner(t, t1) < MIN_COS:
            self.rejection = "the tangent turned too sharply"
            return None
        return x1, iterations, t1, det1

    def _at_bound(self, x: np.ndarray, x1: np.ndarray, bound: float) -> np.ndarray | None:
        """The point of the branch at p = bound, between x and x1 (natural-parameter Newton)."""
        fraction = (bound - x[-1]) / (x1[-1] - x[-1])
        predictor = x + fraction * (x1 - x)
        predictor[-1] = bound
        pin = np.zeros(x.size)
        pin[-1] = 1.0
        corrected = self._correct(predictor, pin)
        return None if corrected is None else corrected[0]

    # --- special points -----------------------------------------------------------------------
    def _events(
        self,
        x: np.ndarray,
        t: np.ndarray,
        ds: float,
        new: tuple[np.ndarray, int, int | None],
        old: tuple[int, int | None, np.ndarray | None, np.ndarray | None],
        s: float,
    ) -> list[Point]:
        """The special points between x and the new point, located, in order of arclength."""
        t1, det1, count1 = new
        det, count, eig, eig1 = old
        found: list[tuple[str, Callable[[np.ndarray], bool]]] = []
        fold = np.sign(t1[-1]) != np.sign(t[-1]) and t[-1] != 0 and t1[-1] != 0
        if fold:
            found.append(("fold", lambda y: np.sign(self._tangent(y, t)[0][-1]) != np.sign(t[-1])))
        if det1 != det:
            found.append(("branch_point", lambda y: self._tangent(y, t)[1] != det))
        decided = count is not None and count1 is not None and not _undecided(eig, eig1)
        if decided and count1 != count and not found:
            kind = "hopf" if _complex_crossing(eig, eig1, count, count1) else "branch_point"
            found.append((kind, lambda y: self._spectrum(y)[1] != count))
        points = []
        for kind, happened in found:
            located = self._locate(x, t, ds, happened)
            if located is None:
                continue
            y, offset = located
            ty, _ = self._tangent(y, t)
            eig_y, count_y = self._spectrum(y)
            points.append(Point(y[:-1].copy(), float(y[-1]), ty, s + offset, eig_y, count_y, kind))
        return sorted(points, key=lambda pt: pt.s)

    def _locate(
        self, x: np.ndarray, t: np.ndarray, ds: float, happened: Callable[[np.ndarray], bool]
    ) -> tuple[np.ndarray, float] | None:
        """Bisect the step (0, ds) from x for where ``happened`` turns True."""
        low, high = 0.0, ds
        point = None
        while high - low > LOCATION_TOLERANCE * ds:
            middle = 0.5 * (low + high)
            corrected = self._correct(x + middle * t, t)
            if corrected is None:
                break
            point = (corrected[0], middle)
            if happened(corrected[0]):
                high = middle
            else:
                low = middle
        return point


def _unstable(eig: np.ndarray) -> int:
    """Eigenvalues with Re λ > ZERO_TOLERANCE · max|λ|."""
    if eig.size == 0:
        return 0
    return int(np.sum(eig.real > ZERO_TOLERANCE * np.max(np.abs(eig))))


def _undecided(*spectra: np.ndarray | None) -> bool:
    """Whether a spectrum has an eigenvalue with |Re λ| ≤ ZERO_TOLERANCE · max|λ|."""
    for eig in spectra:
        if eig is not None and eig.size:
            if np.any(np.abs(eig.real) <= ZERO_TOLERANCE * np.max(np.abs(eig))):
                return True
    return False


def _complex_crossing(
    eig: np.ndarray | None, eig1: np.ndarray | None, count: int, count1: int
) -> bool:
    """Whether the eigenvalues that crossed the imaginary axis between two points are complex:
    the |count − count1| least unstable eigenvalues on the side with more unstable ones."""
    more = eig1 if count1 > count else eig
    if more is None:
        return False
    unstable = more[more.real > ZERO_TOLERANCE * np.max(np.abs(more))]
    crossed = unstable[np.argsort(unstable.real)[: abs(count1 - count)]]
    return bool(np.all(np.abs(crossed.imag) > 1e-6 * np.abs(crossed)))


def follow(problem: Problem, u0: np.ndarray, p0: float, **options: object) -> Branch:
    """Follow a branch to its end (:class:`Continuation`; ``options`` are its keywords).

    Returns:
        The :class:`~continuation.branch.Branch`.
    """
    run = Continuation(problem, u0, p0, **options)
    points = tuple(run)
    return Branch(points, run.message, replace(run.stats))
