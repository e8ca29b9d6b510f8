"""`BoxDiscretisation`: eq:hy1–eq:hy4 in a 2D periodic shearing box (Lees–Edwards).

The deviations from uniform shear, c − c0 with c = (ν, m, n, E) (:mod:`hydro.box_equations`),
are periodic in the sheared coordinates (:mod:`hydro.sheared_grid`) and held as their spectra.
The right-hand side is pseudo-spectral: the fields on the sheared grid, their laboratory
derivatives by the Kelvin wavevectors (k_x, k_y(t)), the fluxes, and the divergence taken in
Fourier space; the 2/3 rule on the physical wavevector. Time is the TDGL's slow time τ = ε²t;
the strain S = ε(t − t_r) since the last remap is part of the state of the integration
(:mod:`hydro.box_integrate`), and a remap by j box lengths (exact: a relabelling of the modes)
keeps |S| ≤ L_x/(2L_y).

The linear part of each mode at the uniform state is the 4×4 block 𝓛0(k_x, k_y(t)) of eq:L0 in
the conservative variables, computed from the same right-hand side evaluated on first-order
Taylor jets whose derivatives are the mode's Fourier multipliers
(:meth:`BoxDiscretisation.blocks`): it is exact, not the printed matrix (tests compare the two).

Input and output fields are deviations (ν − ν0, u − εy, w, θ − θ0) in the laboratory frame on
the grid of :meth:`BoxDiscretisation.grid`; at t = n·L_x/(εL_y) that grid and the sheared one
coincide.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from coefficients import GranularShear
from coefficients.dissipation import DISSIPATIONS, base_temperature, dissipation_prefactor
from foundation.checks import integer_at_least, real_scalar
from foundation.jets import Jet
from foundation.memory import check_memory, memory_limit

from .box_equations import BoxFlux
from .dns import LayeringDNS
from .sheared_grid import DEALIAS, ShearedGrid

FIELDS = ("nu", "u", "w", "theta")
"""The names of the primitive deviations (ν − ν0, u − εy, w, θ − θ0)."""
STATE_BYTES = 16 * 4 * 60
"""Bytes per grid point of a run: about sixty complex spectra of the four fields (state,
stages, right-hand sides, the 4×4 blocks and their inverses, transforms) — an upper bound,
measured below it (tests/hydro/test_shearing_box.py)."""


class BoxDiscretisation:
    """Pseudo-spectral discretisation of eq:hy1–eq:hy4 in the sheared box (module docstring;
    :class:`hydro.shearing_box.ShearingBoxDNS` adds the time integration).

    Args:
        flow: the parameter point (a scalar :class:`~coefficients.GranularShear`).
        box: (L_x, L_y) in particle diameters.
        points: (N_x, N_y), even; N_x ≥ 2, N_y ≥ 8.
        dissipation: "paper" (default, D_χ = ε²) or "literal" (1 − e²).
        dealias: the fraction of the largest wave number kept (2/3; None: none).
        max_memory: memory limit in bytes for the resource guard (default half of the
            memory available).

    Raises:
        TypeError, ValueError: naming the parameter, its value and the valid range.
    """

    def __init__(
        self,
        flow: GranularShear,
        box: tuple[float, float],
        points: tuple[int, int],
        *,
        dissipation: str = "paper",
        dealias: float | None = DEALIAS,
        max_memory: float | None = None,
    ) -> None:
        if not isinstance(flow, GranularShear) or flow.shape != ():
            msg = f"flow = {flow!r} must be a coefficients.GranularShear of one point"
            raise TypeError(msg)
        if len(box) != 2 or len(points) != 2:
            msg = f"box = {box!r} and points = {points!r} must be pairs (x, y)"
            raise ValueError(msg)
        lx, ly = (real_scalar(f"box[{i}]", b, positive=True) for i, b in enumerate(box))
        nx = integer_at_least("points[0]", points[0], 2)
        ny = integer_at_least("points[1]", points[1], 8)
        if nx % 2 or ny % 2:
            msg = f"points = {points!r}: both must be even"
            raise ValueError(msg)
        if dissipation not in DISSIPATIONS:
            msg = f"dissipation = {dissipation!r} is not one of {DISSIPATIONS}"
            raise ValueError(msg)
        if dealias is not None and not 0.0 < dealias <= 1.0:
            msg = f"dealias = {dealias!r} must be in (0, 1] or None"
            raise ValueError(msg)
        check_memory(
            "points", nx * ny, STATE_BYTES * nx * ny, memory_limit(max_memory), "use fewer points"
        )
        self.flow = flow
        self.e, self.nu0, self.eps = float(flow.e), float(flow.nu0), float(flow.eps)
        self.dissipation = dissipation
        self.theta0 = float(
            base_temperature(self.nu0, self.e, self.eps, flow.closure, dissipation)
        )
        self.grid_ = ShearedGrid((lx, ly), (nx, ny), dealias)
        self.equations = BoxFlux(
            self.e,
            self.eps,
            float(dissipation_prefactor(self.e, self.eps, dissipation)),
            flow.closure,
        )

    def __repr__(self) -> str:
        (lx, ly), (nx, ny) = self.grid_.lengths, self.grid_.points
        return (
            f"{type(self).__name__}({self.flow!r}, box=({lx:.6g}, {ly:.6g}), points=({nx}, {ny}), "
            f"dissipation={self.dissipation!r})"
        )

    # --- grid and state ----------------------------------------------------------------------
    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """Laboratory coordinates (x, y) at τ = 0, arrays (N_x, N_y), "ij" indexing."""
        return self.grid_.coordinates()

    @cached_property
    def base(self) -> np.ndarray:
        """The uniform state (ν0, 0, 0, ν0θ0/2) of the conservative fields."""
        return np.array([self.nu0, 0.0, 0.0, 0.5 * self.nu0 * self.theta0])

    @cached_property
    def scales(self) -> np.ndarray:
        """Natural size of each conservative field: ν0, ν0θ0^{1/2} (m, n), ν0θ0/2 (E)."""
        s = np.sqrt(self.theta0)
        return np.array([self.nu0, self.nu0 * s, self.nu0 * s, 0.5 * self.nu0 * self.theta0])

    def conservative(self, primitive: dict[str, np.ndarray]) -> np.ndarray:
        """Spectra of c − c0 from the primitive deviations (laboratory = sheared at S = 0)."""
        shape = tuple(self.grid_.points)
        missing = [name for name in primitive if name not in FIELDS]
        if missing:
            msg = f"unknown fields {missing}: give any of {FIELDS}"
            raise ValueError(msg)
        fields = []
        for name in FIELDS:
            value = np.asarray(primitive.get(name, 0.0), dtype=float)
            value = np.broadcast_to(value, shape) if value.ndim == 0 else value
            if value.shape != shape or not np.all(np.isfinite(value)):
                msg = f"{name}: must be finite with shape {shape}, got {value.shape}"
                raise ValueError(msg)
            fields.append(value)
        nu = self.nu0 + fields[0]
        theta = self.theta0 + fields[3]
        pole = self.flow.closure.pole
        if np.any(nu <= 0.0) or np.any(nu >= pole) or np.any(theta <= 0.0):
            msg = (
                f"the initial fields make ν ∉ (0, {pole:.6g}) (the pole of g = "
                f"{self.flow.closure.g_name}) or θ ≤ 0 somewhere"
            )
            raise ValueError(msg)
        c = np.stack([nu, nu * fields[1], nu * fields[2], 0.5 * nu * theta])
        return self.grid_.forward(c - self.base[:, None, None]) * self.grid_.mask(0.0)

    def primitive(self, spectra: np.ndarray, strain: float) -> dict[str, np.ndarray]:
        """The primitive deviations on the laboratory grid, from spectra of c − c0 at S."""
        c = self.grid_.laboratory(spectra, strain) + self.base[:, None, None]
        nu, u, w, theta = self.equations.primitive(list(c))
        return dict(zip(FIELDS, (nu - self.nu0, u, w, theta - self.theta0), strict=True))

    # --- right-hand side -----------------------------------------------------------------------
    def rhs(
        self, spectra: np.ndarray, strain: float, mask: np.ndarray | None = None
    ) -> np.ndarray:
        """d(spectra)/dτ at strain S (τ = ε²t), de-aliased: the fluxes of
        :meth:`BoxFlux.fluxes` from the fields and their gradients (one forward transform
        per field differentiated, however often), their divergence in Fourier space; the
        modes kept are ``mask`` (default: those of the 2/3 rule at S itself)."""
        g = self.grid_
        sx, sy = g.derivative_symbols(strain)
        mask = g.mask(strain) if mask is None else mask
        c = list(g.inverse(spectra) + self.base[:, None, None])
        transforms: dict[int, tuple[np.ndarray, np.ndarray]] = {}

        def forward(f: np.ndarray) -> np.ndarray:
            if id(f) not in transforms:  # the field is kept, so its id is not reused
                transforms[id(f)] = (f, g.forward(f))
            return transforms[id(f)][1]

        def dx(f: np.ndarray) -> np.ndarray:
            return g.inverse(sx * forward(f))

        def dy(f: np.ndarray) -> np.ndarray:
            return g.inverse(sy * forward(f))

        fluxes, rest = self.equations.fluxes(c, dx, dy)
        out = np.empty_like(spectra)
        for a, ((fx, fy), r) in enumerate(zip(fluxes, rest, strict=True)):
            out[a] = -(sx * g.forward(fx) + sy * g.forward(fy))
            if r is not None:
                out[a] += g.forward(r)
        return out * mask / self.eps**2

    def blocks(self, strain: float) -> np.ndarray:
        """The 4×4 linear block of every mode at the uniform state, d(ĉ_k)/dτ = B_k ĉ_k, shape
        (N_x//2 + 1, N_y, 4, 4). The equations have at most second derivatives, so B is a
        quadratic polynomial in k_y(t) = k_y' − S k_x, hence in S (eq:L: 𝓛0 + t𝓛1 + t²𝓛2):
        its three coefficients come from :meth:`jet_blocks` at S = −1, 0, 1, once."""
        b0, b1, b2 = self._block_polynomial
        return b0 + strain * (b1 + strain * b2)

    def block_rate(self, strain: float) -> np.ndarray:
        """dB_k/dτ at strain S (dS/dτ = 1/ε): the explicit time dependence of the linear
        part, ∂F/∂τ = (dB_k/dτ) ĉ_k at the uniform state (zero on the k_x = 0 row)."""
        _, b1, b2 = self._block_polynomial
        return (b1 + 2.0 * strain * b2) / self.eps

    @cached_property
    def _block_polynomial(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        low, middle, high = (self.jet_blocks(s) for s in (-1.0, 0.0, 1.0))
        return middle, 0.5 * (high - low), 0.5 * (high + low) - middle

    def jet_blocks(self, strain: float) -> np.ndarray:
        """:meth:`blocks` at S directly: the right-hand side on first-order jets whose
        derivatives are the mode's multipliers i k_x, i k_y(t)."""
        sx, sy = self.grid_.derivative_symbols(strain)
        unit = np.eye(4)[:, :, None, None] * np.ones(sx.shape)  # (direction, field, kx, ky)
        fields = [Jet([self.base[a], unit[:, a]]) for a in range(4)]

        def multiplier(symbol: np.ndarray):
            def apply(f: Jet | float) -> Jet:
                if not isinstance(f, Jet):
                    return 0.0 * f
                return Jet([0.0 * np.asarray(f.c[0]), symbol * f.c[1]])

            return apply

        out = self.equations.rhs(fields, multiplier(sx), multiplier(sy))
        first = np.stack([np.broadcast_to(f.c[1], unit[:, 0].shape) for f in out], axis=1)
        return np.moveaxis(first, (0, 1), (-1, -2)) / self.eps**2

    @cached_property
    def column(self) -> LayeringDNS:
        """The 1D layering discretisation of the same y grid: the box's equations with ∂_x = 0
        (:class:`hydro.dns.LayeringDNS`, wavelength L_y)."""
        ly, ny = self.grid_.lengths[1], self.grid_.points[1]
        q = 2.0 * np.pi / (self.eps * ly)
        return LayeringDNS(self.flow, 1, ny, q=q, dissipation=self.dissipation)

    def mean_state(self, spectra: np.ndarray) -> np.ndarray:
        """The x-average of c as the flat 1D state (ν, m, n, E) of :attr:`column`, (4N_y,)."""
        nx = self.grid_.points[0]
        row = np.fft.ifft(spectra[:, 0, :], axis=-1).real / nx
        return (row + self.base[:, None]).reshape(-1)

    # --- diagnostics -------------------------------------------------------------------------
    def means(self, spectra: np.ndarray) -> np.ndarray:
        """The means of ν − ν0, m, n, E − E0 (the (0, 0) mode)."""
        nx, ny = self.grid_.points
        return spectra[:, 0, 0].real / (nx * ny)
