"""Shared machinery of the TDGL equations: coefficients, argument checks, right-hand sides.

Both equations are ∂τA = σA + d1(τ)∂ξ²A + d2(τ)∂ξ∂ζA + d∂ζ²A + βA|A|² + εγA|A|⁴
(eq:hybrid_GL5_red; eq:red_TDGL3_layer and the first line of eq:GL5_red without the
ξ-terms), for a complex amplitude A on a periodic Cartesian grid.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numba
import numpy as np
from pde import CartesianGrid, PDEBase, ScalarField

from foundation.checks import complex_scalar

from . import operators
from .solver import ETDRK4Name, SpectralSolver
from .timespan import check_dt, check_t_range

if TYPE_CHECKING:
    from pde.backends.base import BackendBase

CoefficientFunction = Callable[[Any], Any]


def check_function(name: str, value: Any) -> CoefficientFunction | None:
    """Return ``value`` if it is ``None`` or callable, or fail naming the argument."""
    if value is not None and not callable(value):
        msg = f"{name} must be None or a callable of τ, got {value!r}"
        raise TypeError(msg)
    return value


def coefficient(f: CoefficientFunction | None, t: float) -> complex:
    """The value of a coefficient function at time ``t`` (zero for ``None``)."""
    return 0j if f is None else complex(f(t))


def _objmode_wrapper(f: CoefficientFunction | None) -> Callable[[float], complex]:
    """A numba-callable wrapper evaluating the python callable ``f`` in object mode."""
    if f is None:

        @numba.njit
        def zero(t: float) -> complex:
            return 0j

        return zero

    @numba.njit
    def wrapped(t: float) -> complex:
        with numba.objmode(value="complex128"):
            value = complex(f(t))
        return value

    return wrapped


class TDGLBase(PDEBase):
    """Base of :class:`~tdgl.LayeringTDGL` and :class:`~tdgl.HybridTDGL`.

    Subclasses set :attr:`dim` and :attr:`equation_label`; the hybrid one also sets
    :attr:`d1` and :attr:`d2`.
    """

    dim: int = 1
    """int: spatial dimension of the grid the equation lives on"""
    equation_label: str = ""
    """str: the paper's label of the equation"""
    complex_valued = True
    explicit_time_dependence = False

    d1: CoefficientFunction | None = None
    d2: CoefficientFunction | None = None

    def __init__(
        self, sigma: complex, d: complex, beta: complex, gamma: complex = 0.0, eps: complex = 1.0
    ):
        super().__init__()
        self.sigma = complex_scalar("sigma", sigma)
        self.d = complex_scalar("d", d)
        self.beta = complex_scalar("beta", beta)
        self.gamma = complex_scalar("gamma", gamma)
        self.eps = complex_scalar("eps", eps)

    @property
    def quintic(self) -> complex:
        """complex: the coefficient εγ of the quintic term A|A|⁴"""
        return self.eps * self.gamma

    @property
    def has_hybrid_terms(self) -> bool:
        """bool: whether d1 or d2 was supplied"""
        return self.d1 is not None or self.d2 is not None

    def _expression_terms(self) -> list[str]:
        """Terms of the right-hand side other than the linear σA + d∂ζ²A."""
        return []

    @property
    def expression(self) -> str:
        """str: the right-hand side as text, the terms with their coefficients' names and then
        the values, ``σ*A + d*∂ζ²A + β*A*|A|² + εγ*A*|A|⁴ with σ = …, d = …, β = …, εγ = …
        (ε = …, γ = …)``: the quintic coefficient is the product εγ (eq:GL5_red), so γ alone
        is never printed as if it multiplied A|A|⁴."""
        terms = ["σ*A", "d*∂ζ²A", *self._expression_terms(), "β*A*|A|²"]
        values = [f"σ = {_fmt(self.sigma)}", f"d = {_fmt(self.d)}", f"β = {_fmt(self.beta)}"]
        if self.quintic != 0:
            terms.append("εγ*A*|A|⁴")
            values.append(
                f"εγ = {_fmt(self.quintic)} (ε = {_fmt(self.eps)}, γ = {_fmt(self.gamma)})"
            )
        return f"{' + '.join(terms)} with {', '.join(values)}"

    def check_state(self, state: Any) -> ScalarField:
        """Validate that ``state`` is a complex field on a periodic grid of the right dimension.

        Args:
            state: the candidate state.

        Returns:
            The state, unchanged.
        """
        name = type(self).__name__
        if not isinstance(state, ScalarField):
            msg = f"state must be a pde.ScalarField for {name}, got {type(state).__name__}"
            raise TypeError(msg)
        if not np.iscomplexobj(state.data):
            msg = (
                f"state must be complex-valued for {name} (got dtype {state.data.dtype}); "
                "create it with dtype=complex"
            )
            raise TypeError(msg)
        grid = state.grid
        if not isinstance(grid, CartesianGrid):
            msg = f"state.grid must be a CartesianGrid for {name}, got {type(grid).__name__}"
            raise ValueError(msg)
        if grid.dim != self.dim:
            axes = "(ζ,)" if self.dim == 1 else "(ξ, ζ)"
            msg = (
                f"state.grid must be {self.dim}-dimensional {axes} for {name}, "
                f"got a {grid.dim}-dimensional grid"
            )
            raise ValueError(msg)
        if not all(grid.periodic):
            msg = f"state.grid must be periodic along every axis for {name}, got {grid.periodic}"
            raise ValueError(msg)
        return state

    def linear_rate(self, data: np.ndarray, spacing: tuple[float, ...], t: float) -> np.ndarray:
        """σA + d∂ζ²A (+ the ξ-terms of the hybrid equation), finite differences."""
        return self.sigma * data + self.d * operators.second_derivative(data, -1, spacing[-1])

    def evolution_rate(self, state: ScalarField, t: float = 0) -> ScalarField:
        """Evaluate the right-hand side (numpy version, second-order stencils).

        Args:
            state: the complex amplitude A.
            t: the time τ.

        Returns:
            The field ∂τA.
        """
        self.check_state(state)
        a = state.data
        a2 = a.real**2 + a.imag**2
        rate = self.linear_rate(a, state.grid.discretization, t) + self.beta * a * a2
        if self.quintic != 0:
            rate = rate + self.quintic * a * a2 * a2
        return ScalarField(state.grid, rate, label="evolution rate", dtype=complex)

    def make_evolution_rate(
        self, state: ScalarField, backend: BackendBase
    ) -> Callable[[np.ndarray, float], np.ndarray]:
        """Create the numba right-hand side (hand-written periodic stencil, no py-pde operators).

        Args:
            state: an example of the state, defining the grid.
            backend: the py-pde backend; only "numba" is supported.

        Returns:
            A function ``pde_rhs(state_data, t)`` returning the evolution rate.
        """
        if getattr(backend, "name", backend) != "numba":
            msg = f"{type(self).__name__} implements the numba backend only, not {backend}"
            raise NotImplementedError(msg)
        self.check_state(state)
        sigma, d, beta, quintic = self.sigma, self.d, self.beta, self.quintic
        has_quintic = quintic != 0
        spacing = state.grid.discretization
        inv_dz2 = 1.0 / spacing[-1] ** 2
        if self.dim == 1:
            kernel_1d = operators.tdgl_rhs_1d

            def pde_rhs_1d(state_data: np.ndarray, t: float = 0.0) -> np.ndarray:
                out = np.empty_like(state_data)
                kernel_1d(state_data, sigma, d, beta, quintic, has_quintic, inv_dz2, out)
                return out

            return pde_rhs_1d

        kernel_2d = operators.tdgl_rhs_2d
        d1, d2 = _objmode_wrapper(self.d1), _objmode_wrapper(self.d2)
        inv_dx2 = 1.0 / spacing[0] ** 2
        inv_4dxdz = 1.0 / (4.0 * spacing[0] * spacing[1])

        def pde_rhs_2d(state_data: np.ndarray, t: float = 0.0) -> np.ndarray:
            out = np.empty_like(state_data)
            kernel_2d(
                state_data,
                sigma,
                d,
                d1(t),
                d2(t),
                beta,
                quintic,
                has_quintic,
                inv_dx2,
                inv_dz2,
                inv_4dxdz,
                out,
            )
            return out

        return pde_rhs_2d

    def solve(
        self,
        state: ScalarField,
        t_range: Any,
        dt: float | None = None,
        tracker: Any = "auto",
        *,
        solver: Any = "euler",
        **kwargs: Any,
    ) -> Any:
        """py-pde's :meth:`~pde.pdes.base.PDEBase.solve`, with its arguments checked first.

        The state must be a finite complex field (py-pde would silently convert a real one),
        ``t_range`` finite with end > start, ``dt`` (if given) finite and > 0; a ``dt``
        longer than the span is shortened to the span (py-pde's controller would otherwise
        take no step at all and report success). The linear rate |σ| + |d| k_max² on the grid
        must be representable. The spectral solver (``"spectral"``, registered with py-pde when
        this module is imported) receives ``t_range`` as ``t_span`` (it decides
        well-posedness and the ξ-term drop time over the whole run); other solvers are
        unaffected.
        """
        self.check_state(state)
        if not np.all(np.isfinite(state.data)):
            bad = int(np.count_nonzero(~np.isfinite(state.data)))
            msg = f"state has {bad} non-finite value(s) (NaN or inf): the initial A must be finite"
            raise ValueError(msg)
        t_start, t_end = check_t_range(t_range)
        if dt is not None:
            dt = min(check_dt(dt), t_end - t_start)
        self._check_representable(state)
        ours = solver in (SpectralSolver.name, ETDRK4Name.name) or (
            isinstance(solver, type) and issubclass(solver, SpectralSolver)
        )
        if ours:
            kwargs.setdefault("t_span", (t_start, t_end))
        return super().solve(state, (t_start, t_end), dt, tracker, solver=solver, **kwargs)

    def _check_representable(self, state: ScalarField) -> None:
        """Refuse coefficients whose linear rate overflows on this grid (e.g. d = 1e308)."""
        k_max = float(np.pi / min(state.grid.discretization))
        with np.errstate(all="ignore"):
            rate = abs(self.sigma) + abs(self.d) * k_max**2
        if not rate < 1e300:
            msg = (
                f"the linear rate |σ| + |d| k_max² = {rate:.3g} overflows on this grid "
                f"(σ = {_fmt(self.sigma)}, d = {_fmt(self.d)}, k_max = π/Δ = {k_max:.3g}): "
                "the coefficients or the resolution are out of any useful range"
            )
            raise ValueError(msg)


def _fmt(value: complex) -> str:
    """A coefficient as short text: real numbers without an imaginary part."""
    if value.imag == 0:
        return f"{value.real:g}"
    return f"({value.real:g}{value.imag:+g}j)"


def coefficient_arguments(c: Any) -> dict[str, Any]:
    """The constructor arguments σ, d, β, γ, ε read from a coefficients object."""
    sigma = getattr(c, "sigma_c", getattr(c, "sigma", None))
    if sigma is None:
        msg = f"coefficients {c!r} have neither sigma_c nor sigma"
        raise TypeError(msg)
    for name in ("d", "beta"):
        if not hasattr(c, name):
            msg = f"coefficients {c!r} have no attribute {name!r}"
            raise TypeError(msg)
    return {
        "sigma": sigma,
        "d": c.d,
        "beta": c.beta,
        "gamma": getattr(c, "gamma", 0.0),
        "eps": getattr(c, "eps", 1.0),
    }
