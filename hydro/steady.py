"""Steady layered states of eq:hy1–eq:hy4 (∂x = 0) as a continuation problem.

A steady state of :class:`~hydro.dns.LayeringDNS` solves F(z) = 0 for the flat conservative
state z = (ν, m, n, E). That system is degenerate, and each degeneracy is removed by an
unknown that borders it (the unfolding-parameter technique of
:mod:`tdgl.analysis.continuation`):

* **Conserved means.** Mean ν, mean n and mean m are conserved (the mean of ∂_y of a periodic
  field is zero; mean ṁ = −ε·mean n): their rows of the Jacobian vanish. On the even grid the
  Nyquist coefficients of ν, n and m are conserved as well (the Nyquist mode's derivative is
  zero, :mod:`hydro.grid`). The six functionals c_j(z) — mean and Nyquist coefficient of ν, m,
  n — are fixed, c_j(z) = κ_j with κ = (ν0, 0, 0, 0, 0, 0): the values a run from the uniform
  state or the slow manifold keeps (:mod:`hydro.reduction`), and each gets an unknown μ_j
  times a unit vector on its mode in the equations.
* **Translation.** F commutes with y → y + ℓ, so ∂_y z is a null vector at every non-uniform
  steady state. The phase condition ⟨t̂, z − z_ref⟩ = 0 with t̂ = ∂_y z_ref/‖∂_y z_ref‖ of a
  reference state pins the layer's position, and the unknown μ_T borders t̂. A solution with
  μ_T ≠ 0 would be a travelling wave, ∂_t z = −μ_T t̂; every μ is zero at a steady state.

The equations are F/ε² (the slow time τ = ε²t of the TDGL), so the spectrum is in the units of
σ_c. The parameter p is one of :data:`PARAMETERS`: ν0 enters only through κ (F itself does not
depend on ν0), e, ε and the box length L through F.

Stability (:meth:`SteadyLayers.spectrum`): the eigenvalues of the Jacobian of F/ε² on the
invariant subspace where the six conserved functionals are unchanged (Q^T J Q, Q an
orthonormal basis of it), the translation mode removed by its eigenvector (the one closest to
∂_y z; its eigenvalue is zero only to round-off). This is stability in the layering geometry:
it says nothing about perturbations along x.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import scipy.linalg

from coefficients import Closure, GranularShear
from continuation import Problem

from .dns import LayeringDNS
from .layering_discretisation import dense_memory

PARAMETERS: dict[str, str] = {"nu0": "ν0", "e": "e", "eps": "ε", "box": "L"}
"""The continuation parameters and their symbols (the box length L in particle diameters)."""
BORDER = 7
"""Bordering unknowns: the six conserved functionals and the translation."""
STEADY_BYTES = 160
"""Peak bytes per (4N)² entry of a continuation step (measured with tracemalloc: 131 at N = 32,
125 at N = 64 and 128): the complex-step Jacobian's batch, the kept Jacobian, the bordered
matrix and its LU, the invariant basis, the reduced matrix and its eigenvectors."""


@dataclass(frozen=True)
class Setting:
    """The physical setting of a branch: the parameter point, the box and its discretisation.

    Args:
        e: restitution coefficient.
        nu0: mean area fraction.
        eps: shear rate ε.
        box: the box length L in particle diameters.
        points: grid points N (even).
        mode: the box's Fourier mode m whose layers are followed (m layers, k = 2πm/L).
        g: radial distribution function (a name of
            :data:`~coefficients.radial.RADIAL_DISTRIBUTIONS`).
        kappa_form: "table" or "appendix".
        transport: "paper" (default) or "garzo-dufty" (:class:`~coefficients.Closure`).
        dissipation: "paper" (default) or "literal" (:mod:`hydro.layering_discretisation`).
    """

    e: float
    nu0: float
    eps: float
    box: float
    points: int = 64
    mode: int = 1
    g: str = "henderson"
    kappa_form: str = "table"
    dissipation: str = "paper"
    transport: str = "paper"

    def at(self, parameter: str, value: float) -> Setting:
        """The same setting with ``parameter`` set to ``value``."""
        if parameter not in PARAMETERS:
            msg = f"parameter = {parameter!r} is not one of {tuple(PARAMETERS)}"
            raise ValueError(msg)
        return replace(self, **{parameter: float(value)})

    @property
    def closure(self) -> Closure:
        """The closure of this setting (g, transport functions, dissipation)."""
        return Closure(self.g, self.transport, self.kappa_form)

    @property
    def q(self) -> float:
        """The scaled wave number of the box's mode m, q = 2πm/(εL)."""
        return 2.0 * np.pi * self.mode / (self.eps * self.box)

    def dns(self) -> LayeringDNS:
        """The discretisation of this setting (box mode m as its critical mode)."""
        flow = GranularShear(
            e=self.e,
            nu0=self.nu0,
            eps=self.eps,
            g=self.g,
            transport=self.transport,
            kappa_form=self.kappa_form,
        )
        return LayeringDNS(flow, self.mode, self.points, q=self.q, dissipation=self.dissipation)


def growth_rate(setting: Setting) -> float:
    """σ/ε² of the uniform state's box mode m, from the DNS's own 4×4 block (= 𝓛0(0, k))."""
    return replace(setting, points=8 * setting.mode).dns().growth_rate()


class SteadyLayers(Problem):
    """F(z)/ε² = 0 with the conserved functionals and the phase fixed (module docstring).

    Unknowns u = (z, μ_1 … μ_7), n = 4N + 7; parameter p = ``setting.<parameter>``.

    Args:
        setting: the setting; its value of ``parameter`` is replaced by p.
        parameter: one of :data:`PARAMETERS`.
        reference: a non-uniform state z_ref (flat, 4N) fixing the phase condition.
        stop_at_uniform: end the branch where it reaches the uniform state (its deviation from
            uniform shear changes sign: the branch passed its onset).
    """

    def __init__(
        self,
        setting: Setting,
        parameter: str,
        reference: np.ndarray,
        *,
        stop_at_uniform: bool = True,
    ) -> None:
        if parameter not in PARAMETERS:
            msg = f"parameter = {parameter!r} is not one of {tuple(PARAMETERS)}"
            raise ValueError(msg)
        self.setting = setting
        self.parameter = parameter
        self.stop_at_uniform = stop_at_uniform
        dns = setting.dns()
        dns.check_memory(dense_memory(dns.points, STEADY_BYTES))
        self.points = dns.points
        reference = np.asarray(reference, dtype=float)
        if reference.shape != (4 * self.points,):
            msg = f"reference has shape {reference.shape}, expected ({4 * self.points},)"
            raise ValueError(msg)
        slope = self._derivative(dns, reference)
        size = np.linalg.norm(slope)
        if not size > 1e-12 * np.linalg.norm(reference) / dns.grid.length:
            msg = "the reference state is uniform: a phase condition needs a layered state"
            raise ValueError(msg)
        self.reference = reference
        self.phase = slope / size
        self.weights = np.concatenate([np.repeat(dns.scales, self.points), np.ones(BORDER)])
        self.p_scale = abs(float(getattr(setting, parameter)))
        self.name = PARAMETERS[parameter]
        self._cache: dict[float, LayeringDNS] = {}
        self._jacobian: tuple[float, bytes, np.ndarray] | None = None

    # --- the bordered system ---------------------------------------------------------------
    @cached_property
    def functionals(self) -> np.ndarray:
        """(6, 4N): mean and Nyquist coefficient of ν, m and n (rows)."""
        n = self.points
        alternating = (-1.0) ** np.arange(n)
        rows = np.zeros((6, 4 * n))
        for i, field in enumerate((0, 1, 2)):
            rows[2 * i, field * n : (field + 1) * n] = 1.0 / n
            rows[2 * i + 1, field * n : (field + 1) * n] = alternating / n
        return rows

    @cached_property
    def invariant_basis(self) -> np.ndarray:
        """Orthonormal basis Q (4N, 4N − 6) of the states that keep the functionals."""
        return scipy.linalg.null_space(self.functionals)

    def dns(self, p: float) -> LayeringDNS:
        """The discretisation at parameter value p (a few kept)."""
        p = float(p)
        if p not in self._cache:
            if len(self._cache) >= 8:
                self._cache.pop(next(iter(self._cache)))
            self._cache[p] = self.setting.at(self.parameter, p).dns()
        return self._cache[p]

    def _targets(self, p: float) -> np.ndarray:
        nu0 = p if self.parameter == "nu0" else self.setting.nu0
        return np.array([nu0, 0.0, 0.0, 0.0, 0.0, 0.0])

    @staticmethod
    def _derivative(dns: LayeringDNS, z: np.ndarray) -> np.ndarray:
        return dns.grid.derivative(z.reshape(4, dns.points)).reshape(-1)

    def split(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(z, μ) from the unknowns."""
        return u[: 4 * self.points], u[4 * self.points :]

    def residual(self, u: np.ndarray, p: float) -> np.ndarray:
        """(F(z)/ε² + Σ μ_j b_j + μ_T t̂, c(z) − κ, ⟨t̂, z − z_ref⟩)."""
        z, mu = self.split(u)
        dns = self.dns(p)
        top = dns.rhs(z) / dns.eps**2 + self._columns @ mu
        return np.concatenate(
            [top, self.functionals @ z - self._targets(p), [self.phase @ (z - self.reference)]]
        )

    @cached_property
    def _columns(self) -> np.ndarray:
        """(4N, 7): unit vectors on the six conserved modes, then t̂."""
        rows = self.functionals
        units = rows.T / np.linalg.norm(rows, axis=1)
        return np.column_stack([units, self.phase])

    def flux_jacobian(self, z: np.ndarray, p: float) -> np.ndarray:
        """∂(F/ε²)/∂z at z (the last one is kept: the step's tangent and spectrum share it)."""
        key = z.tobytes()
        if self._jacobian is not None and self._jacobian[:2] == (float(p), key):
            return self._jacobian[2]
        dns = self.dns(p)
        jac = dns.jacobian(z) / dns.eps**2
        self._jacobian = (float(p), key, jac)
        return jac

    def jacobian(self, u: np.ndarray, p: float) -> np.ndarray:
        """The bordered Jacobian [[J, B], [C, 0]] of :meth:`residual`."""
        z, _ = self.split(u)
        top = np.column_stack([self.flux_jacobian(z, p), self._columns])
        bottom = np.column_stack([np.vstack([self.functionals, self.phase]), np.zeros((7, 7))])
        return np.vstack([top, bottom])

    def parameter_derivative(self, u: np.ndarray, p: float) -> np.ndarray:
        """∂G/∂p: exact for ν0 (only κ depends on it), a central difference otherwise."""
        if self.parameter != "nu0":
            return super().parameter_derivative(u, p)
        out = np.zeros(u.size)
        out[4 * self.points] = -1.0
        return out

    # --- admissibility, stability, end --------------------------------------------------------
    def inadmissible(self, u: np.ndarray, p: float) -> str | None:
        """A state with ν outside (0, pole of g), θ ≤ 0 or non-finite entries."""
        z, _ = self.split(u)
        if not np.all(np.isfinite(u)):
            return "non-finite state"
        nu, _, _, energy = z.reshape(4, self.points)
        pole = self.setting.closure.pole
        if np.any(nu <= 0.0) or np.any(nu >= pole):
            return f"area fraction outside (0, {pole:.6g}), the pole of g"
        if np.any(energy <= 0.0):
            return "non-positive temperature"
        return None

    def spectrum(self, u: np.ndarray, p: float) -> np.ndarray:
        """Eigenvalues (τ units) with the conserved modes and the translation removed,
        in decreasing order of their real parts (module docstring)."""
        z, _ = self.split(u)
        q = self.invariant_basis
        reduced = q.T @ self.flux_jacobian(z, p) @ q
        lam, vec = np.linalg.eig(reduced)
        slope = q.T @ self._derivative(self.dns(p), z)
        if np.linalg.norm(slope) > 1e-9 * np.linalg.norm(z) / self.dns(p).grid.length:
            overlap = np.abs(vec.conj().T @ slope) / np.linalg.norm(vec, axis=0)
            lam = np.delete(lam, np.argmax(overlap))
        return lam[np.argsort(-lam.real)]

    def deviation(self, z: np.ndarray, p: float) -> np.ndarray:
        """z minus the uniform state at p."""
        return z - self.dns(p).uniform_state()

    def terminal(self, u: np.ndarray, p: float, u_old: np.ndarray, p_old: float) -> str | None:
        """The branch passed through the uniform state (``stop_at_uniform``)."""
        if not self.stop_at_uniform:
            return None
        new = self.deviation(self.split(u)[0], p)
        old = self.deviation(self.split(u_old)[0], p_old)
        if new @ old <= 0.0:
            symbol = PARAMETERS[self.parameter]
            return f"the branch reached the uniform state (its onset) near {symbol} = {p:.6g}"
        return None


@dataclass(frozen=True)
class StateSummary:
    """What a steady layered state looks like.

    Attributes:
        amplitude: |Ā| on the box's mode m (:meth:`LayeringDNS.amplitude`, TDGL units).
        nu_max, nu_min: extrema of the area fraction.
        theta_min: smallest temperature over θ0.
        shear_min, shear_max: extrema of the local shear rate ∂_y u over ε.
        outside_validity: ν_max above the top of g(ν)'s range (the closure's
            :attr:`~coefficients.closure.Closure.nu_max`; eq:radial: ν < 0.7).
    """

    amplitude: float
    nu_max: float
    nu_min: float
    theta_min: float
    shear_min: float
    shear_max: float
    outside_validity: bool


def summarize(dns: LayeringDNS, z: np.ndarray) -> StateSummary:
    """The :class:`StateSummary` of a state z of ``dns``."""
    nu, u, _, theta = dns.primitive(z)
    shear = (dns.eps + dns.grid.derivative(u)) / dns.eps
    return StateSummary(
        amplitude=float(abs(dns.amplitude(z))),
        nu_max=float(nu.max()),
        nu_min=float(nu.min()),
        theta_min=float(theta.min() / dns.theta0),
        shear_min=float(shear.min()),
        shear_max=float(shear.max()),
        outside_validity=bool(nu.max() > dns.closure.nu_max),
    )
