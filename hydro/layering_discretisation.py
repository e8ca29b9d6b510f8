"""`LayeringDiscretisation`: eq:hy1–eq:hy4 discretised for the layering geometry.

The box holds ``wavelengths`` wavelengths 2π/(εq) of the layering mode (q = q_c by default),
L = wavelengths · 2π/(εq) particle diameters; the critical mode is the Fourier mode
m_c = ``wavelengths``. Times are reported in the TDGL's slow time τ = ε²t (eq:long_scales_d),
growth rates as σ/ε², and amplitudes in the TDGL's normalisation (eq:neutral, eq:A_bar):

    (ν, u − εy, w, θ) − (ν0, 0, 0, θ0) = ε^{1/2} [Ā T φ̄ e^{iεqy} + c.c.] + other modes,

T = diag(1, i, i, 1), φ̄ the unit right eigenvector of 𝓛0(0, εq) (ν-component > 0),
Ā = ε^{-1/2} φ̃·T⁻¹ φ̂_{m_c} with φ̃·φ̄ = 1 (the projection of the primitive fields).
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from coefficients import GranularShear
from coefficients.dissipation import DISSIPATIONS, base_temperature, dissipation_prefactor
from coefficients.domain import check_wavenumber
from foundation.checks import integer_at_least
from foundation.memory import check_memory, memory_limit

from .equations import FluxForm
from .grid import PeriodicGrid

T_FACTORS = np.array([1.0, 1j, 1j, 1.0])
JACOBIAN_BYTES = 100
"""Peak bytes per entry of the (4N)² Jacobian while :meth:`LayeringDiscretisation.jacobian`
builds it (measured with tracemalloc: 96.6 at N = 32, 92 at N = 64 … 256): the (4N, 4N)
complex batch of the complex step, the temporaries of the right-hand side evaluated on it,
their stack and the result."""


def dense_memory(points: int, bytes_per_entry: float) -> float:
    """Bytes of dense work on the (4N)² Jacobian of N = ``points``: bytes_per_entry × (4N)².

    The memory estimate of every dense operation of the 1D hydrodynamics (the Jacobian here,
    :data:`hydro.integrate.RUN_BYTES` for a Radau run), for
    :func:`foundation.memory.check_memory`.
    """
    return float(bytes_per_entry) * (4.0 * points) ** 2


class LayeringDiscretisation:
    """Pseudo-spectral flux-form discretisation of eq:hy1–eq:hy4 at ∂x = 0 (its right-hand
    side, Jacobian, linearisation and amplitude; :class:`hydro.dns.LayeringDNS` adds the
    weakly nonlinear reduction and the time integration).

    Args:
        flow: the parameter point (a scalar :class:`~coefficients.GranularShear`); its e, ν0,
            ε and closure (``flow.closure``: g, transport functions, dissipation) are used.
        wavelengths: number of layering wavelengths in the box (≥ 1).
        points: number of grid points N (even, ≥ 8·wavelengths so that the cubic
            interactions of the critical mode are resolved). The dense Jacobian has (4N)²
            entries (:func:`dense_memory`): a grid whose Jacobian needs more than
            ``max_memory`` is refused here, before anything is allocated.
        q: scaled layering wave number (k = εq), 1e-6 ≤ q < π/ε
            (:func:`~coefficients.domain.check_wavenumber`); default ``flow.q_c``
            (closed form).
        dissipation: prefactor of eq:chi, ``"paper"`` (ε², default) or ``"literal"`` (1 − e²).
        max_memory: bytes the dense operations may hold (default
            :func:`~foundation.memory.memory_limit`: half of the memory available when
            each is checked).

    Raises:
        TypeError, ValueError: naming the parameter, its value and the valid range (for
        ``points``: the memory estimate and the limit);
        :class:`~coefficients.NoCriticalWavenumberError` if q is omitted where the layering
        mode is stable.
    """

    def __init__(
        self,
        flow: GranularShear,
        wavelengths: int = 1,
        points: int = 64,
        *,
        q: float | None = None,
        dissipation: str = "paper",
        max_memory: float | None = None,
    ) -> None:
        if not isinstance(flow, GranularShear):
            msg = f"flow = {flow!r} must be a coefficients.GranularShear"
            raise TypeError(msg)
        if flow.shape != ():
            msg = f"flow must be one parameter point; it has shape {flow.shape}"
            raise ValueError(msg)
        self.wavelengths = integer_at_least("wavelengths", wavelengths, 1)
        self.points = integer_at_least("points", points, 8 * self.wavelengths)
        if self.points % 2:
            msg = f"points = {points!r} must be even"
            raise ValueError(msg)
        self.max_memory = None if max_memory is None else memory_limit(max_memory)
        self.check_memory(dense_memory(self.points, JACOBIAN_BYTES))
        if dissipation not in DISSIPATIONS:
            msg = f"dissipation = {dissipation!r} is not one of {DISSIPATIONS}"
            raise ValueError(msg)
        if np.ndim(q) != 0:
            msg = f"q = {q!r} must be a single number"
            raise ValueError(msg)
        q = float(flow.q_c) if q is None else float(check_wavenumber("q", q, flow.eps))
        self.flow = flow
        self.q = q
        self.dissipation = dissipation
        self.e, self.nu0, self.eps = float(flow.e), float(flow.nu0), float(flow.eps)
        self.closure = flow.closure
        self.theta0 = float(
            base_temperature(self.nu0, self.e, self.eps, self.closure, dissipation)
        )
        self.grid = PeriodicGrid(self.points, self.wavelengths * 2.0 * np.pi / (self.eps * q))
        self.equations = FluxForm(
            self.grid,
            self.e,
            self.eps,
            float(dissipation_prefactor(self.e, self.eps, dissipation)),
            self.closure,
        )

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}({self.flow!r}, wavelengths={self.wavelengths}, "
            f"points={self.points}, q={self.q:.6g}, dissipation={self.dissipation!r})"
        )

    def check_memory(
        self,
        needed: float,
        name: str = "points",
        count: int | None = None,
        advice: str = "ask for fewer points",
    ) -> None:
        """Refuse dense work of ``needed`` bytes beyond ``max_memory``, before it is allocated;
        the message names ``name`` = ``count`` (default: points = N), the estimate and the
        limit (:func:`foundation.memory.check_memory`)."""
        count = self.points if count is None else count
        check_memory(name, count, needed, memory_limit(self.max_memory), advice)

    # --- state -----------------------------------------------------------------------------
    @property
    def y(self) -> np.ndarray:
        """Grid points (particle diameters)."""
        return self.grid.y

    @property
    def critical_mode(self) -> int:
        """Index m_c of the layering mode k = εq in the box."""
        return self.wavelengths

    @cached_property
    def scales(self) -> np.ndarray:
        """Natural size of each conservative field: ν0, ν0θ0^{1/2} (m, n), ν0θ0/2 (E)."""
        s = np.sqrt(self.theta0)
        return np.array([self.nu0, self.nu0 * s, self.nu0 * s, 0.5 * self.nu0 * self.theta0])

    def uniform_state(self) -> np.ndarray:
        """The uniform shear state (ν0, 0, 0, ν0θ0/2) as a flat conservative state (4N,)."""
        base = np.array([self.nu0, 0.0, 0.0, 0.5 * self.nu0 * self.theta0])
        return np.repeat(base, self.points)

    def _fields(self, z: np.ndarray) -> list[np.ndarray]:
        z = np.asarray(z)
        if z.shape[-1] != 4 * self.points:
            msg = f"state has length {z.shape[-1]}, expected 4*points = {4 * self.points}"
            raise ValueError(msg)
        zz = z.reshape(*z.shape[:-1], 4, self.points)
        return [zz[..., a, :] for a in range(4)]

    def primitive(self, z: np.ndarray) -> np.ndarray:
        """(ν, u − εy, w, θ), shape (4, N), from a flat conservative state."""
        return np.stack(self.equations.primitive(self._fields(z)), axis=-2)

    # --- the discretised equations ---------------------------------------------------------
    def rhs(self, z: np.ndarray) -> np.ndarray:
        """∂_t z of eq:hy1–eq:hy4 (flux form, :mod:`hydro.equations`), t in unit 2d/U."""
        f = self.equations.rhs(self._fields(z))
        return (
            np.concatenate(f, axis=-1) if np.ndim(z) == 1 else np.stack(f, -2).reshape(np.shape(z))
        )

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """∂(rhs)/∂z, (4N, 4N), by complex-step differentiation (exact to round-off)."""
        z = np.asarray(z, dtype=float)
        n = z.size
        h = 1e-30 * np.repeat(self.scales, self.points)
        batch = z[None, :] + 1j * np.diag(h)
        f = self.equations.rhs(self._fields(batch))
        return (np.stack(f, axis=-2).reshape(n, n).imag / h[:, None]).T

    # --- linearisation about the uniform state ---------------------------------------------
    @cached_property
    def _jacobian0(self) -> np.ndarray:
        return self.jacobian(self.uniform_state())

    @cached_property
    def _s_matrix(self) -> np.ndarray:
        """δc = S δφ at the uniform state (conservative from primitive)."""
        s = np.diag([1.0, self.nu0, self.nu0, 0.5 * self.nu0])
        s[3, 0] = 0.5 * self.theta0
        return s

    def fourier_block(self, m: int) -> np.ndarray:
        """The 4×4 block of the Jacobian at the uniform state on the Fourier mode m (complex,
        conservative variables): J(v e^{ik_m y}) = (B v) e^{ik_m y}, 0 ≤ m ≤ N/2 (at the
        Nyquist mode N/2 the derivative is zero, so only the local terms remain)."""
        m = integer_at_least("m", m, 0)
        if 2 * m > self.points:
            msg = f"m = {m} must be ≤ points/2 = {self.points // 2}"
            raise ValueError(msg)
        wave = self.grid.wave(m)
        jac = self._jacobian0.reshape(4, self.points, 4, self.points)
        applied = np.einsum("aibj,j->abi", jac, wave)
        return applied @ np.conj(wave) / self.points

    def linear_operator(self, m: int) -> np.ndarray:
        """The block in the paper's variables φ̄ = (ν, u, w, θ), φ̂ = Tφ̄: compare 𝓛0(0, k_m)."""
        b = self.fourier_block(m)
        st = self._s_matrix * T_FACTORS[None, :]
        op = np.linalg.solve(st, b @ st)
        return op.real

    def growth_rate(self, m: int | None = None) -> float:
        """σ/ε² of the layering mode on Fourier mode m (default m_c), from the DNS Jacobian:
        the largest real eigenvalue of its 4×4 block (eq:eigen_pb)."""
        lam = np.linalg.eigvals(self.linear_operator(self.critical_mode if m is None else m))
        return float(_layering_eigenvalue(lam) / self.eps**2)

    @cached_property
    def eigenvectors(self) -> tuple[np.ndarray, np.ndarray]:
        """(φ̄, φ̃) at m_c from the DNS block: unit right vector (ν > 0), left with φ̃·φ̄ = 1."""
        lam, vec = np.linalg.eig(self.linear_operator(self.critical_mode))
        i = int(np.argmin(np.abs(lam - _layering_eigenvalue(lam))))
        right = vec[:, i].real
        right = np.sign(right[0]) * right / np.linalg.norm(right)
        left = np.linalg.inv(vec)[i].real
        return right, left / (left @ right)

    @cached_property
    def conservative_eigenvectors(self) -> tuple[np.ndarray, np.ndarray]:
        """(v, ṽ) at m_c in the conservative variables: v = S T φ̄ (complex), ṽ = φ̃ T⁻¹ S⁻¹,
        so that J(v e^{iky}) = λ v e^{iky}, ṽ·v = 1 and ṽ·δc_k is the amplitude a = ε^{1/2}Ā
        to linear order."""
        right, left = self.eigenvectors
        st = self._s_matrix * T_FACTORS[None, :]
        return st @ right, left @ np.linalg.inv(st)

    # --- amplitude ---------------------------------------------------------------------------
    def amplitude(self, z: np.ndarray) -> complex | np.ndarray:
        """Ā of the module docstring: ε^{-1/2} φ̃·T⁻¹ (mode m_c of the primitive deviation)."""
        prim = self.primitive(z)
        base = np.array([self.nu0, 0.0, 0.0, self.theta0])[:, None]
        coeff = self.grid.mode(prim - base, self.critical_mode)
        _, left = self.eigenvectors
        return np.einsum("a,...a->...", left / T_FACTORS, coeff) / np.sqrt(self.eps)

    def amplitude_rate(self, z: np.ndarray) -> complex:
        """dĀ/dτ at the state z, exactly from the right-hand side (τ = ε²t)."""
        fields = self._fields(z)
        nu, _, _, _ = fields
        prim = self.equations.primitive(fields)
        f = self.equations.rhs(fields)
        dprim = np.stack(
            [
                f[0],
                (f[1] - prim[1] * f[0]) / nu,
                (f[2] - prim[2] * f[0]) / nu,
                (2.0 * f[3] - prim[3] * f[0]) / nu,
            ]
        )
        _, left = self.eigenvectors
        coeff = self.grid.mode(dprim, self.critical_mode)
        return complex((left / T_FACTORS) @ coeff / np.sqrt(self.eps) / self.eps**2)


def _layering_eigenvalue(lam: np.ndarray) -> complex:
    """The layering eigenvalue: the largest real one (|Im| at round-off)."""
    scale = np.max(np.abs(lam))
    real = lam[np.abs(lam.imag) <= 1e-9 * scale]
    return real.real.max() if real.size else lam[np.argmax(lam.real)]
