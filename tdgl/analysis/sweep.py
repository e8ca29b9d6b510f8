"""Bifurcation sweeps of the layering TDGL equation: the sweep types and their computation.

For every point of a sweep over ν0, e or ε the layering TDGL equation (eq:red_TDGL3_layer;
first line of eq:GL5_red)

    ∂τA = σ_c A + d̄ ∂ζ²A + β̄ A|A|² + ε γ̄ A|A|⁴

gets its coefficients from :class:`coefficients.GranularShear` (closed forms, vectorised), and
its homogeneous steady states, their stability and its class from :mod:`tdgl.analysis.steady`.
A generic cubic-quintic model with given (β, γ, ε) can be swept in σ (:func:`generic_sweep`);
the (e, ν0) plane at fixed ε is :mod:`tdgl.analysis.classification`. The CSV form of a sweep is
:mod:`tdgl.analysis.table`, its text summary :mod:`tdgl.analysis.report`, its figure
:mod:`tdgl.analysis.plot`.

Where no critical wave number exists. σ_c = σ(q_c) is defined only where the closed-form
dispersion σ(q) = r2 q² + r4 q⁴ has a growing interior maximum (r2 > 0, r4 < 0; the
property ``GranularShear.layering_unstable``). Elsewhere there is no q_c and hence no
σ_c, d̄, β̄, γ̄: they are reported as NaN (empty cells in the CSV), never as a made-up number.
Where r2 ≤ 0 < −r4 (the usual stable case), sup_{q>0} σ(q) = 0 is approached only as q → 0
and not attained; every mode decays, A = 0 is the only state, and the class is
``"trivial-stable"``. The boundary r2 = 0 itself counts as stable (σ(q) = r4 q⁴ < 0).
Where r4 ≥ 0 the quartic has no maximum at all (σ(q) → +∞ or grows at large q); the class is
then :data:`NO_CRITICAL_WAVENUMBER` (not met for the Henderson g on a 200 × 300 grid of
e ∈ [0.05, 1], ν0 ∈ (0, 0.7) at ε = 0.01 and 0.3).
The sign of r2 (fields and CSV columns ``r2``, ``r4``) tells stable from unstable in every case.

Elsewhere the class is :func:`tdgl.analysis.steady.classify` applied to (σ_c, β̄, γ̄, ε) pointwise.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from coefficients.closure import Closure
from foundation.checks import positive_array, real_array
from foundation.memory import MEMORY_FRACTION, available_memory
from foundation.renames import renamed

from .roots import crossings, runs, sign_changes
from .steady import CLASSES, classify, steady_states

#: Class of points where the dispersion r2 q² + r4 q⁴ has no maximum (r4 ≥ 0).
NO_CRITICAL_WAVENUMBER = "no-critical-wavenumber"
#: Every label a granular sweep can carry.
GRANULAR_CLASSES = (*CLASSES, NO_CRITICAL_WAVENUMBER)

Parameter = Literal["nu0", "e", "eps"]
PARAMETERS: tuple[str, ...] = ("nu0", "e", "eps")
Route = Callable[[float, float, float, float], tuple[float, float, float, float]]
"""A coefficient route: (e, ν0, ε, q_c) → (σ_c, d, β, γ) at one point."""
#: The symbol of each swept parameter (granular ν0, e, ε; generic σ), for text and figures.
SYMBOLS = {"nu0": "ν0", "e": "e", "eps": "ε", "sigma": "σ"}

#: Upper bound of the memory one sweep point costs, in bytes, from computing the sweep to
#: writing its CSV and figure. Measured with tracemalloc: a granular sweep peaks at about
#: 850 bytes per point (its coefficient temporaries), a generic one at about 430; the CSV
#: writer and the figure stay below that peak (tests/tdgl/analysis/test_sweep.py checks it).
BYTES_PER_POINT = 1024


def memory_estimate(count: int) -> int:
    """Bytes needed to compute, write and draw a sweep of ``count`` points.

    Args:
        count: number of sweep points.

    Returns:
        ``count`` × :data:`BYTES_PER_POINT`.
    """
    return int(count) * BYTES_PER_POINT


def memory_limit(fraction: float = MEMORY_FRACTION) -> int:
    """A fraction of the memory the machine has available now, in bytes.

    Args:
        fraction: the share of ``SC_AVPHYS_PAGES × SC_PAGE_SIZE`` a sweep may take.

    Returns:
        The limit in bytes.
    """
    return int(fraction * available_memory())


@dataclass(frozen=True)
class Fold:
    """A saddle-node point of a sweep of homogeneous states, where node and saddle meet (Δ = 0).

    Not :class:`tdgl.analysis.continuation.BranchFold`: that one is a fold of a branch of
    periodic fields followed in σ (it carries the field and its place on the branch); this one
    is a point (x, |A|²) of a sweep over any parameter, located from the closed-form Δ.

    Attributes:
        x: value of the swept parameter at the fold (linear interpolation of Δ between grid
            points for granular sweeps, exact σ = β²/(4εγ) for generic sweeps).
        amplitude2: |A|² = −β/(2εγ) there.
    """

    x: float
    amplitude2: float


@dataclass(frozen=True)
class GranularSweep:
    """A sweep of the granular layering TDGL over ν0, e or ε; every array has shape (n,).

    Attributes:
        parameter: the swept parameter, one of ``"nu0"``, ``"e"``, ``"eps"``.
        nu0: area fraction ν0 at each point.
        e: restitution coefficient e.
        eps: shear rate ε.
        r2: r2 of the closed-form dispersion σ(q) = r2 q² + r4 q⁴.
        r4: r4 of it.
        unstable: the layering mode grows (r2 > 0, r4 < 0): q_c and σ_c > 0 exist.
        q_c: √(−r2/(2r4)) where ``unstable``, NaN elsewhere.
        sigma_c: σ(q_c) = −r2²/(4r4) > 0 where ``unstable``, NaN elsewhere (see the module
            docstring: no q_c, no σ_c).
        d: d̄ at q_c, NaN where stable.
        beta: β̄ at q_c, NaN where stable.
        gamma: γ̄ at q_c, NaN where stable.
        classes: one of :data:`GRANULAR_CLASSES` per point.
        amplitude2: |A|² of the trivial, node and saddle branches, shape (n, 3) (order of
            :data:`tdgl.analysis.steady.BRANCHES`); NaN where absent. The trivial branch is 0
            everywhere (A = 0 is always steady).
        stable: stability of each branch to homogeneous perturbations, shape (n, 3) (the
            notion :func:`tdgl.analysis.steady.classify` uses); False where absent.
        stable_fourier: stability to every Fourier mode e^{ikζ} as well, shape (n, 3);
            differs from ``stable`` only where d̄ < 0 (anti-diffusion, ill-posed TDGL).
        folds: the saddle-nodes met along the sweep.
        route: the coefficient route ("analytic", "numeric", or the ``name`` of a callable
            route, e.g. "hydro-reduction": then d, beta, gamma are the hydrodynamics' d, β,
            γ).
        closure: the constitutive closure (:class:`coefficients.Closure`; the paper's by
            default).
    """

    parameter: str
    nu0: np.ndarray
    e: np.ndarray
    eps: np.ndarray
    r2: np.ndarray
    r4: np.ndarray
    unstable: np.ndarray
    q_c: np.ndarray
    sigma_c: np.ndarray
    d: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    classes: np.ndarray
    amplitude2: np.ndarray
    stable: np.ndarray
    stable_fourier: np.ndarray
    folds: tuple[Fold, ...]
    route: str = "analytic"
    closure: Closure = field(default_factory=Closure)

    @property
    def x(self) -> np.ndarray:
        """Values of the swept parameter."""
        return getattr(self, self.parameter)

    @property
    def has_finite_amplitude(self) -> bool:
        """Whether a nonzero steady |A|² (node or saddle) exists anywhere in the sweep."""
        return bool(np.any(np.isfinite(self.amplitude2[:, 1:])))

    def onset(self) -> np.ndarray:
        """Where σ_c = 0 along the sweep (r2 changes sign), refined by root bracketing.

        Returns:
            The values of the swept parameter at the onset(s), ascending.
        """
        return sign_changes(self.x, self.r2, self._r2_of)

    def _r2_of(self, value: float) -> float:
        from coefficients import GranularShear

        point = {"nu0": self.nu0[0], "e": self.e[0], "eps": self.eps[0], self.parameter: value}
        c = self.closure
        return float(
            GranularShear(**point, g=c.g, transport=c.transport, kappa_form=c.kappa_form).r2
        )

    def class_intervals(self) -> list[tuple[str, float, float]]:
        """Contiguous runs of one class along the sweep.

        Returns:
            ``(class, first x, last x)`` for each run, in sweep order.
        """
        return runs(self.x, self.classes)


@dataclass(frozen=True)
class GenericSweep:
    """A sweep in σ of ∂τA = σA + d∂ζ²A + βA|A|² + εγA|A|⁴ at fixed (β, γ, ε).

    Attributes:
        sigma: σ at each point, shape (n,).
        beta: β.
        gamma: γ.
        eps: ε.
        classes: :func:`tdgl.analysis.steady.classify` at each point, shape (n,).
        amplitude2: |A|² of the trivial, node and saddle branches, shape (n, 3).
        stable: their stability to homogeneous perturbations, shape (n, 3).
        stable_fourier: their stability to every Fourier mode (equal to ``stable`` for d ≥ 0).
        bistable: A = 0 and a finite branch both stable (the hysteresis interval), (n,).
        fold_sigma: σ = β²/(4εγ) of the saddle-node where it has |A|² > 0, else NaN (it
            need not lie inside the swept range).
        fold_amplitude2: |A|² = −β/(2εγ) there, else NaN.
        folds: the folds inside the swept range (at most one).
    """

    sigma: np.ndarray
    beta: float
    gamma: float
    eps: float
    classes: np.ndarray
    amplitude2: np.ndarray
    stable: np.ndarray
    stable_fourier: np.ndarray
    bistable: np.ndarray
    fold_sigma: float
    fold_amplitude2: float
    folds: tuple[Fold, ...]

    parameter = "sigma"

    @property
    def x(self) -> np.ndarray:
        """Values of the swept parameter σ."""
        return self.sigma

    @property
    def has_finite_amplitude(self) -> bool:
        """Whether a nonzero steady |A|² exists anywhere in the sweep."""
        return bool(np.any(np.isfinite(self.amplitude2[:, 1:])))

    @property
    def hysteresis(self) -> tuple[float, float] | None:
        """The σ interval (σ_fold, 0) of bistability for β > 0 > γ, else None."""
        if self.beta > 0 > self.gamma:
            return (self.fold_sigma, 0.0)
        return None

    def class_intervals(self) -> list[tuple[str, float, float]]:
        """Contiguous runs of one class along the sweep, as ``(class, first σ, last σ)``."""
        return runs(self.sigma, self.classes)


def evaluate(
    parameter: str,
    nu0: np.ndarray,
    e: np.ndarray,
    eps: np.ndarray,
    closure: Closure,
    route: str | Route = "analytic",
) -> GranularSweep:
    """Coefficients, classes and branches at the 1-D parameter points (nu0[i], e[i], eps[i])."""
    from coefficients import GranularShear

    c = closure
    flow = GranularShear(
        e=e, nu0=nu0, eps=eps, g=c.g, transport=c.transport, kappa_form=c.kappa_form
    )
    shape = nu0.shape
    r2 = np.broadcast_to(flow.r2, shape).astype(float)
    r4 = np.broadcast_to(flow.r4, shape).astype(float)
    unstable = np.broadcast_to(flow.layering_unstable, shape).copy()
    q_c = np.broadcast_to(flow.q_c_where_unstable, shape).astype(float)
    # amplitude() needs a finite q > 0 everywhere: any placeholder where stable, masked below.
    names = ("sigma_c", "d", "beta", "gamma")
    if callable(route):
        values = np.full((4, *shape), np.nan)
        for i in np.flatnonzero(unstable):
            values[:, i] = route(float(e[i]), float(nu0[i]), float(eps[i]), float(q_c[i]))
        sigma_c, d, beta, gamma = values
    else:
        coeffs = flow.amplitude(route, np.where(unstable, q_c, 1.0))
        sigma_c, d, beta, gamma = (
            np.where(unstable, np.broadcast_to(getattr(coeffs, n), shape), np.nan) for n in names
        )
    classes = np.full(shape, CLASSES[0], dtype=object)
    classes[r4 >= 0] = NO_CRITICAL_WAVENUMBER
    amplitude2 = np.full((*shape, 3), np.nan)
    amplitude2[:, 0] = 0.0
    stable = np.zeros((*shape, 3), dtype=bool)
    stable[:, 0] = (r2 <= 0) & (r4 < 0)
    stable_fourier = stable.copy()
    if np.any(unstable):
        u = unstable
        classes[u] = classify(sigma_c[u], beta[u], gamma[u], eps[u])
        states = steady_states(sigma_c[u], beta[u], gamma[u], eps[u], d=d[u])
        amplitude2[u] = states.amplitude2
        stable[u] = states.stable
        stable_fourier[u] = states.stable_fourier
    disc = beta**2 - 4.0 * eps * gamma * sigma_c
    with np.errstate(divide="ignore", invalid="ignore"):
        s_fold = -beta / (2.0 * eps * gamma)
    x = {"nu0": nu0, "e": e, "eps": eps}[parameter]
    return GranularSweep(
        parameter=parameter,
        nu0=nu0,
        e=e,
        eps=eps,
        r2=r2,
        r4=r4,
        unstable=unstable,
        q_c=q_c,
        sigma_c=sigma_c,
        d=d,
        beta=beta,
        gamma=gamma,
        classes=classes.astype(str),
        amplitude2=amplitude2,
        stable=stable,
        stable_fourier=stable_fourier,
        folds=_folds(x, disc, s_fold),
        route=getattr(route, "name", "custom") if callable(route) else route,
        closure=closure,
    )


def granular_sweep(
    parameter: Parameter,
    values: Sequence[float] | np.ndarray,
    *,
    nu0: float = 0.4,
    e: float = 0.99,
    eps: float = 0.01,
    g: str | Callable[..., object] = "henderson",
    kappa_form: str = "table",
    route: str | Route = "analytic",
    transport: str = "paper",
    method: str | Route | None = None,
) -> GranularSweep:
    """Sweep one granular parameter with the others fixed, fully vectorised.

    Args:
        parameter: ``"nu0"``, ``"e"`` or ``"eps"``: which one ``values`` gives.
        values: the values of the swept parameter (1-D, ascending for :meth:`onset`).
        nu0: fixed area fraction ν0 (ignored if swept).
        e: fixed restitution coefficient e (ignored if swept).
        eps: fixed shear rate ε (ignored if swept).
        g: radial distribution function, as for :class:`coefficients.GranularShear`.
        kappa_form: ``"table"`` or ``"appendix"``, as for :class:`~coefficients.GranularShear`.
        transport: ``"paper"`` or ``"garzo-dufty"``, as for :class:`~coefficients.GranularShear`.
        route: the coefficient route: ``"analytic"`` (Table 2's closed forms, default),
            ``"numeric"`` (the definitions with LAPACK eigenvectors), or a :data:`Route`
            called at every point where the layering mode is unstable (the hydrodynamics' own
            coefficients come from the application layer this way: this layer does not
            import :mod:`hydro`).
        method: the old spelling of ``route`` (a :class:`~foundation.renames.RenamedWarning`).

    Returns:
        A :class:`GranularSweep`.

    Raises:
        ValueError: unknown ``parameter``, ``values`` not 1-D with at least one point, or a
            parameter outside its domain (:data:`coefficients.domain.GRANULAR_DOMAIN`).
    """
    if parameter not in PARAMETERS:
        msg = f"parameter = {parameter!r} is not one of {PARAMETERS}"
        raise ValueError(msg)
    x = real_array(parameter, values)
    if x.ndim != 1 or x.size == 0:
        msg = f"{parameter} values must be a non-empty 1-D array, got shape {x.shape}"
        raise ValueError(msg)
    point = {"nu0": nu0, "e": e, "eps": eps, parameter: x}
    full = {k: np.broadcast_to(real_array(k, v), x.shape).copy() for k, v in point.items()}
    if method is not None:
        renamed("granular_sweep(method=)", "granular_sweep(route=)")
        route = method
    if not callable(route) and route not in ("analytic", "numeric"):
        msg = f"route = {route!r} is not 'analytic', 'numeric' or a callable route"
        raise ValueError(msg)
    closure = Closure(g, transport, kappa_form)
    return evaluate(parameter, full["nu0"], full["e"], full["eps"], closure, route)


def generic_sweep(
    sigma_values: Sequence[float] | np.ndarray,
    beta: float,
    gamma: float = 0.0,
    eps: float = 1.0,
    *,
    d: float = 1.0,
) -> GenericSweep:
    """Sweep σ for a generic cubic-quintic equation with fixed β, γ, ε.

    For β > 0 > γ (saturating subcritical) the diagram has a fold at σ = β²/(4εγ) < 0 with
    |A|² = −β/(2εγ), and hysteresis between it and σ = 0.

    Args:
        sigma_values: the values of σ (1-D).
        beta: cubic coefficient β.
        gamma: quintic coefficient γ (the quintic term is εγA|A|⁴).
        eps: ε > 0.
        d: diffusion constant (Fourier stability only).

    Returns:
        A :class:`GenericSweep`.

    Raises:
        ValueError: non-finite values, σ not 1-D and non-empty, or eps ≤ 0.
    """
    sigma = real_array("sigma", sigma_values)
    if sigma.ndim != 1 or sigma.size == 0:
        msg = f"sigma values must be a non-empty 1-D array, got shape {sigma.shape}"
        raise ValueError(msg)
    b, gm = (float(real_array(n, v)) for n, v in (("beta", beta), ("gamma", gamma)))
    ep = float(positive_array("eps", eps))
    states = steady_states(sigma, b, gm, ep, d=d)
    labels = np.asarray(classify(sigma, b, gm, ep)).astype(str).reshape(sigma.shape)
    fold_sigma = float(np.asarray(states.fold_sigma).ravel()[0])
    fold_amp = float(np.asarray(states.fold_amplitude2).ravel()[0])
    folds: tuple[Fold, ...] = ()
    if math.isfinite(fold_sigma) and sigma.min() <= fold_sigma <= sigma.max():
        folds = (Fold(fold_sigma, fold_amp),)
    bistable = states.stable[:, 0] & states.stable[:, 1]
    return GenericSweep(
        sigma=sigma,
        beta=b,
        gamma=gm,
        eps=ep,
        classes=labels,
        amplitude2=states.amplitude2,
        stable=states.stable,
        stable_fourier=states.stable_fourier,
        bistable=bistable,
        fold_sigma=fold_sigma,
        fold_amplitude2=fold_amp,
        folds=folds,
    )


Sweep = GranularSweep | GenericSweep


def _folds(x: np.ndarray, disc: np.ndarray, s_fold: np.ndarray) -> tuple[Fold, ...]:
    """Saddle-nodes along a sweep: Δ changes sign where the fold amplitude is positive."""
    i = crossings(disc)
    with np.errstate(invalid="ignore"):
        i = i[(s_fold[i] > 0) & (s_fold[i + 1] > 0)]
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(disc[i] == 0, 0.0, disc[i] / (disc[i] - disc[i + 1]))
    xs = x[i] + w * (x[i + 1] - x[i])
    ss = s_fold[i] + w * (s_fold[i + 1] - s_fold[i])
    return tuple(Fold(float(a), float(b)) for a, b in zip(xs, ss, strict=True))
