"""Periodic steady solutions of the 1D TDGL equation by Newton–Krylov, and arclength continuation.

Scope: steady fields A(ζ) on a periodic interval, uniform or not, found numerically and
followed in σ, with their spectrum. The closed-form homogeneous states and the classification
are :mod:`tdgl.analysis.steady`.

The equation ∂τA = σA + d∂ζ²A + βA|A|² + εγA|A|⁴ (eq:red_TDGL3_layer; first line of
eq:GL5_red), real coefficients, is discretised pseudo-spectrally on n points of a periodic
interval of length L. The complex field is handled as the real vector U = (Re A, Im A).

Symmetries. The gauge A → A e^{iφ} and the translation ζ → ζ + ℓ have generators iA and
∂ζA; steady states come in orbits, so the Jacobian has them as null vectors. Each
independent generator T_j U (T_j linear and antisymmetric) gets an unfolding unknown μ_j and
a phase condition ⟨T_j U_ref, U⟩ = 0:

    F(U; σ) + Σ_j μ_j T_j U = 0,     ⟨T_j U_ref, U⟩ = 0.

Because the real equation is a gradient flow with an invariant energy, ⟨T_j U, F⟩ = 0, hence
μ_j = 0 at every solution. Which generators are independent is decided once, at the start:
none for A = 0, the gauge for uniform states, the gauge alone for plane waves (there ∂ζA =
iKA), both for other non-uniform states.

Steady states are found by Newton–Krylov (:func:`solve_steady`,
``scipy.optimize.newton_krylov``). Branches are followed by pseudo-arclength continuation in
σ (:func:`continue_branch`) with the project's engine (:mod:`continuation`): a dense Newton
corrector on the exact Jacobian, which is also used for the tangent; the stability is the
spectrum of the Jacobian ∂F/∂U, symmetric (gradient flow), on the complement of the symmetry
generators (:func:`linear_spectrum`). A fold is a sign change of dσ/ds, the σ-component of the
unit tangent, located by bisection in arclength.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg
from scipy.optimize import NoConvergence, newton_krylov

from continuation import Continuation, Point, Problem
from foundation.checks import real_scalar


@dataclass(frozen=True)
class PeriodicProblem:
    """The 1D TDGL equation on a periodic interval, Fourier pseudo-spectral.

    Args:
        beta: cubic coefficient β.
        gamma: quintic coefficient γ (the quintic term is ε γ A|A|⁴).
        eps: ε > 0.
        d: diffusion constant d.
        length: period L > 0 of the interval.
        n: number of grid points (≥ 4).
    """

    beta: float
    gamma: float = 0.0
    eps: float = 1.0
    d: float = 1.0
    length: float = 2.0 * np.pi
    n: int = 64

    def __post_init__(self) -> None:
        for name in ("beta", "gamma", "d"):
            real_scalar(name, getattr(self, name))
        for name in ("eps", "length"):
            real_scalar(name, getattr(self, name), positive=True)
        if not isinstance(self.n, int | np.integer) or self.n < 4:
            msg = f"n = {self.n!r} must be an integer ≥ 4"
            raise ValueError(msg)

    @cached_property
    def grid(self) -> np.ndarray:
        """Grid points ζ_j = j L/n."""
        return np.arange(self.n) * (self.length / self.n)

    @cached_property
    def wavenumbers(self) -> np.ndarray:
        """Fourier wavenumbers of the grid, in numpy FFT order."""
        return 2.0 * np.pi * np.fft.fftfreq(self.n, d=self.length / self.n)

    @cached_property
    def second_derivative(self) -> np.ndarray:
        """Dense real n×n pseudo-spectral matrix of ∂ζ²."""
        eye = np.eye(self.n)
        return np.fft.ifft(
            -(self.wavenumbers[:, None] ** 2) * np.fft.fft(eye, axis=0), axis=0
        ).real

    @cached_property
    def first_derivative(self) -> np.ndarray:
        """Dense real antisymmetric n×n pseudo-spectral matrix of ∂ζ (Nyquist mode dropped)."""
        eye = np.eye(self.n)
        symbol = 1j * self.wavenumbers[:, None]
        return np.fft.ifft(symbol * np.fft.fft(eye, axis=0), axis=0).real

    def rhs(self, values: np.ndarray, sigma: float) -> np.ndarray:
        """The right-hand side σA + d∂ζ²A + βA|A|² + εγA|A|⁴ on the grid (complex)."""
        s = np.abs(values) ** 2
        laplacian = np.fft.ifft(-(self.wavenumbers**2) * np.fft.fft(values))
        return (sigma + self.beta * s + self.eps * self.gamma * s**2) * values + self.d * laplacian

    def jacobian(self, values: np.ndarray, sigma: float) -> np.ndarray:
        """Exact Jacobian ∂F/∂U in U = (Re A, Im A): a symmetric 2n × 2n matrix."""
        u, v = values.real, values.imag
        s = u**2 + v**2
        g = sigma + self.beta * s + self.eps * self.gamma * s**2
        slope = self.beta + 2.0 * self.eps * self.gamma * s
        lap = self.d * self.second_derivative
        cross = np.diag(2.0 * u * v * slope)
        return np.block(
            [
                [lap + np.diag(g + 2.0 * u**2 * slope), cross],
                [cross, lap + np.diag(g + 2.0 * v**2 * slope)],
            ]
        )

    def symmetry_operators(self, values: np.ndarray) -> tuple[np.ndarray, ...]:
        """Real 2n×2n generators (gauge, translation) that act independently on ``values``.

        Args:
            values: complex field on the grid.

        Returns:
            Zero, one or two antisymmetric matrices T_j (gauge first).
        """
        m = self.n
        zero, eye, d1 = np.zeros((m, m)), np.eye(m), self.first_derivative
        gauge = np.block([[zero, -eye], [eye, zero]])
        translation = np.block([[d1, zero], [zero, d1]])
        vector = _to_real(values)
        scale = max(np.linalg.norm(vector), 1.0) * 1e-8 * (2.0 * np.pi / self.length)
        operators: list[np.ndarray] = []
        basis = np.zeros((2 * m, 0))
        for operator in (gauge, translation):
            image = operator @ vector
            residual = image - basis @ (basis.T @ image)
            if np.linalg.norm(residual) > scale:
                operators.append(operator)
                basis = np.column_stack([basis, residual / np.linalg.norm(residual)])
        return tuple(operators)


def _to_real(values: np.ndarray) -> np.ndarray:
    return np.concatenate([values.real, values.imag])


def _to_complex(vector: np.ndarray) -> np.ndarray:
    half = vector.size // 2
    return vector[:half] + 1j * vector[half:]


def linear_spectrum(
    problem: PeriodicProblem,
    values: np.ndarray,
    sigma: float,
    operators: tuple[np.ndarray, ...] | None = None,
) -> np.ndarray:
    """Eigenvalues of the linearisation about a steady state, symmetry modes removed.

    Args:
        problem: the discretised equation.
        values: the steady field (complex, length n).
        sigma: σ.
        operators: the symmetry generators to remove (default: those acting on ``values``).

    Returns:
        The 2n − m real eigenvalues of ∂F/∂U restricted to the complement of the m symmetry
        vectors T_j U, in decreasing order.
    """
    ops = problem.symmetry_operators(values) if operators is None else operators
    vector = _to_real(values)
    jac = problem.jacobian(values, sigma)
    if ops:
        complement = scipy.linalg.null_space(np.column_stack([t @ vector for t in ops]).T)
        jac = complement.T @ jac @ complement
    return np.sort(np.linalg.eigvalsh(jac))[::-1]


@dataclass(frozen=True)
class SteadySolution:
    """Result of :func:`solve_steady`.

    Attributes:
        values: the steady field on the grid (complex).
        sigma: σ.
        residual: max |F(A)| at the returned field.
        success: whether Newton–Krylov converged.
        message: what happened, in words.
    """

    values: np.ndarray
    sigma: float
    residual: float
    success: bool
    message: str


def solve_steady(
    problem: PeriodicProblem,
    sigma: float,
    guess: np.ndarray,
    *,
    tol: float = 1e-10,
    maxiter: int = 200,
) -> SteadySolution:
    """Find a steady state near ``guess`` by Newton–Krylov, with phase conditions.

    Args:
        problem: the discretised equation.
        sigma: σ.
        guess: initial field on the grid (complex or real, length n).
        tol: tolerance on the max-norm of the extended residual.
        maxiter: maximum Newton iterations.

    Returns:
        A :class:`SteadySolution` (``success`` False, with the last iterate, on failure).

    Raises:
        ValueError: ``sigma`` not finite, or ``guess`` of the wrong length or not finite.
    """
    sigma_ = real_scalar("sigma", sigma)
    start = _check_field(problem, guess)
    ops = problem.symmetry_operators(start)
    ref = [t @ _to_real(start) for t in ops]
    m = len(ops)

    def extended(x: np.ndarray) -> np.ndarray:
        u = x[: 2 * problem.n]
        residual = _to_real(problem.rhs(_to_complex(u), sigma_))
        for mu, t in zip(x[2 * problem.n :], ops, strict=True):
            residual = residual + mu * (t @ u)
        return np.concatenate([residual, [r @ u for r in ref]])

    x0 = np.concatenate([_to_real(start), np.zeros(m)])
    try:
        x = newton_krylov(extended, x0, f_tol=tol, maxiter=maxiter)
        success, message = True, "converged"
    except NoConvergence as exc:
        x = np.asarray(exc.args[0])
        success, message = False, f"Newton–Krylov did not converge in {maxiter} iterations"
    values = _to_complex(x[: 2 * problem.n])
    residual = float(np.max(np.abs(problem.rhs(values, sigma_))))
    return SteadySolution(values, sigma_, residual, success, message)


def _check_field(problem: PeriodicProblem, values: np.ndarray) -> np.ndarray:
    field_ = np.asarray(values, dtype=complex)
    if field_.shape != (problem.n,) or not np.all(np.isfinite(field_)):
        msg = f"field of shape {field_.shape} must be finite with shape ({problem.n},)"
        raise ValueError(msg)
    return field_


@dataclass(frozen=True)
class BranchFold:
    """A saddle-node point located on a branch of periodic fields followed in σ.

    Not :class:`tdgl.analysis.sweep.Fold`: that one is a point (x, |A|²) of a sweep of
    homogeneous states over any parameter, from the closed-form discriminant; this one is
    found by bisection in arclength and carries the field and its place on the branch.

    Attributes:
        sigma: σ at the fold.
        amplitude2: spatial mean of |A|² there.
        values: the field there.
        index: the fold lies between branch points ``index − 1`` and ``index``.
    """

    sigma: float
    amplitude2: float
    values: np.ndarray = field(repr=False)
    index: int


@dataclass(frozen=True)
class Branch:
    """A branch of steady states followed in σ by :func:`continue_branch`.

    Attributes:
        sigma: σ at each point, shape (npoints,).
        values: the fields, shape (npoints, n), complex.
        amplitude2: spatial mean of |A|² at each point.
        leading_eigenvalue: largest eigenvalue of the linearisation, symmetry modes removed.
        stable: ``leading_eigenvalue < 0``.
        folds: the folds found along the branch, in order.
        symmetries: names of the symmetries pinned by phase conditions.
        message: why the continuation stopped.
    """

    sigma: np.ndarray
    values: np.ndarray = field(repr=False)
    amplitude2: np.ndarray
    leading_eigenvalue: np.ndarray
    stable: np.ndarray
    folds: tuple[BranchFold, ...]
    symmetries: tuple[str, ...]
    message: str


class _Steady(Problem):
    """The extended system H(U, μ; σ) = 0 of the module docstring, for the engine.

    Unknowns (U, μ), parameter σ; the phase conditions are taken at the last accepted point
    (:meth:`accept`). The metric weights make the arclength the Euclidean norm of (U, μ, σ).
    """

    name = "sigma"

    def __init__(
        self, problem: PeriodicProblem, operators: tuple[np.ndarray, ...], ref: np.ndarray
    ):
        self.problem, self.operators, self.ref = problem, operators, ref
        size = 2 * problem.n + len(operators)
        self.weights = np.full(size, 1.0 / np.sqrt(size))

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        size = 2 * self.problem.n
        return x[:size], x[size:]

    def residual(self, x: np.ndarray, sigma: float) -> np.ndarray:
        u, mu = self.split(x)
        values = _to_real(self.problem.rhs(_to_complex(u), sigma))
        for coefficient, t in zip(mu, self.operators, strict=True):
            values = values + coefficient * (t @ u)
        return np.concatenate([values, [(t @ self.ref) @ u for t in self.operators]])

    def jacobian(self, x: np.ndarray, sigma: float) -> np.ndarray:
        u, mu = self.split(x)
        top = self.problem.jacobian(_to_complex(u), sigma)
        for coefficient, t in zip(mu, self.operators, strict=True):
            top = top + coefficient * t
        top = np.column_stack([top, *[t @ u for t in self.operators]])
        rows = [
            np.concatenate([t @ self.ref, np.zeros(len(self.operators))]) for t in self.operators
        ]
        return np.vstack([top, *rows]) if rows else top

    def parameter_derivative(self, x: np.ndarray, sigma: float) -> np.ndarray:
        """∂H/∂σ = (U, 0): σ multiplies A."""
        return np.concatenate([self.split(x)[0], np.zeros(len(self.operators))])

    def spectrum(self, x: np.ndarray, sigma: float) -> np.ndarray:
        return linear_spectrum(self.problem, _to_complex(self.split(x)[0]), sigma, self.operators)

    def accept(self, x: np.ndarray, sigma: float) -> bool:
        self.ref = self.split(x)[0].copy()
        return True

    def terminal(
        self, x: np.ndarray, sigma: float, old: np.ndarray, sigma_old: float
    ) -> str | None:
        if self.split(x)[0] @ self.split(old)[0] <= 0:
            return f"branch reached A = 0 (bifurcation from A = 0) near sigma = {sigma:.6g}"
        return None


def continue_branch(
    problem: PeriodicProblem,
    values: np.ndarray,
    sigma: float,
    *,
    sigma_bounds: tuple[float, float],
    direction: int = -1,
    ds: float = 0.05,
    ds_max: float = 0.2,
    max_steps: int = 500,
    tol: float = 1e-11,
) -> Branch:
    """Pseudo-arclength continuation in σ of the steady state near ``values`` at ``sigma``.

    The project's engine (:mod:`continuation`) follows the extended system: the start is
    first corrected at fixed σ, the step adapts, folds (sign changes of dσ/ds) are located by
    bisection in arclength to round-off. The continuation stops where the branch reaches
    A = 0 (a step with ⟨U_new, U_old⟩ ≤ 0), its bifurcation from the trivial state, or where σ
    reaches a bound (that last point solved at the bound).

    Args:
        problem: the discretised equation.
        values: a field near a steady state at ``sigma``.
        sigma: σ of the starting point.
        sigma_bounds: stop when σ reaches lo or hi.
        direction: initial direction of σ, +1 or −1.
        ds: initial arclength step (in the norm of X = (U, μ, σ)).
        ds_max: largest arclength step.
        max_steps: maximum number of continuation steps.
        tol: Newton tolerance (max-norm of the extended residual).

    Returns:
        The :class:`Branch`.

    Raises:
        ValueError: bad arguments, or the start does not converge to a steady state.
    """
    sigma_ = real_scalar("sigma", sigma)
    lo, hi = (real_scalar("sigma_bounds", b) for b in sigma_bounds)
    if direction not in (-1, 1):
        msg = f"direction = {direction!r} must be +1 or -1"
        raise ValueError(msg)
    start = _check_field(problem, values)
    operators = problem.symmetry_operators(start)
    names = ("gauge", "translation")[: len(operators)]
    system = _Steady(problem, operators, _to_real(start))
    u0 = np.concatenate([_to_real(start), np.zeros(len(operators))])
    run = Continuation(
        system,
        u0,
        sigma_,
        bounds=(min(lo, sigma_), max(hi, sigma_)),
        direction=direction,
        ds=ds,
        ds_max=ds_max,
        max_steps=max_steps,
        tol=tol,
    )
    points: list[Point] = []
    folds: list[BranchFold] = []
    try:
        for point in run:
            if point.event == "fold":
                values_ = _to_complex(system.split(point.u)[0])
                amplitude2 = float(np.mean(np.abs(values_) ** 2))
                folds.append(BranchFold(point.p, amplitude2, values_, len(points)))
            elif not point.event:
                points.append(point)
    except ValueError as err:
        msg = f"the start at sigma = {sigma_!r} did not converge to a steady state"
        raise ValueError(msg) from err
    values_ = np.array([_to_complex(system.split(pt.u)[0]) for pt in points])
    leading = np.array([pt.eigenvalues[0].real for pt in points])
    return Branch(
        sigma=np.array([pt.p for pt in points]),
        values=values_,
        amplitude2=np.mean(np.abs(values_) ** 2, axis=1),
        leading_eigenvalue=leading,
        stable=leading < 0,
        folds=tuple(folds),
        symmetries=names,
        message=run.message,
    )
