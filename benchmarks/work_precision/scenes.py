"""The four benchmark scenes (a)–(d), their initial data, and our schemes run on each."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pde

import tdgl
from tdgl.core.solver import SpectralSolver


@dataclasses.dataclass
class Scene:
    """One benchmark problem."""

    key: str
    title: str
    eq: Any
    length: tuple[float, ...]
    n: int
    t_range: tuple[float, float]
    initial: Any  # function(grid) -> complex data
    grids: tuple[int, ...]  # grid sizes of comparison (2)
    ref_n: int  # grid of the continuous reference

    def grid(self, n: int | None = None) -> pde.CartesianGrid:
        n = self.n if n is None else n
        return pde.CartesianGrid(
            [[0, L] for L in self.length], [n] * len(self.length), periodic=True
        )

    def state(self, n: int | None = None) -> pde.ScalarField:
        grid = self.grid(n)
        return pde.ScalarField(grid, self.initial(grid), dtype=complex)


def smooth_noise(grid: pde.CartesianGrid, amplitude: float, kmax_modes: int, seed: int):
    """A band-limited random complex field (modes |m| ≤ kmax_modes), grid independent.

    The samples on ``grid`` of one function: it is scaled by its max-norm on a fixed grid of
    8(2·kmax_modes + 1) points per axis, not on ``grid``, so that the initial states of
    comparison (2) on every grid and the reference's are the same initial condition (scaled by
    each grid's own max, they differed by up to 3e-2 on the coarse grids and 1e-4 on (c)'s
    256², which set the error floors of comparison (2)).
    """
    rng = np.random.default_rng(seed)
    dim = grid.dim
    m = np.arange(-kmax_modes, kmax_modes + 1)
    coeff = rng.standard_normal((m.size,) * dim) + 1j * rng.standard_normal((m.size,) * dim)
    x = [grid.cell_coords[..., i] for i in range(dim)] if dim > 1 else [grid.axes_coords[0]]
    bounds = grid.axes_bounds
    fine = 8 * m.size
    x_fine = np.meshgrid(
        *[lo + (np.arange(fine) + 0.5) * (hi - lo) / fine for lo, hi in bounds], indexing="ij"
    )
    scale = np.abs(_fourier_sum(coeff, m, x_fine, bounds)).max()
    return amplitude * _fourier_sum(coeff, m, x, bounds) / scale


def _fourier_sum(coeff: np.ndarray, m: np.ndarray, x: list[np.ndarray], bounds) -> np.ndarray:
    """Σ coeff[i, j, …] exp(2πi (m_i x_0 / L_0 + m_j x_1 / L_1 + …)) at the points ``x``."""
    L = [hi - lo for lo, hi in bounds]
    data = np.zeros(x[0].shape, dtype=complex)
    for idx in np.ndindex(coeff.shape):
        phase = sum(2 * np.pi * m[i] * x[d] / L[d] for d, i in enumerate(idx))
        data += coeff[idx] * np.exp(1j * phase)
    return data


def granular_eq():
    from coefficients import GranularShear

    c = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
    return tdgl.HybridTDGL.from_coefficients(c), c


def granular_t_safe(eq, state, t_end: float) -> float:
    """The first well-posed time of the granular run (from the IllPosedError from τ = 0).

    d̄1 < 0 persists, tiny (|d̄1| ≲ 1e-8), past the first t_safe; how far the check looks
    depends on when the ξ-terms are dropped, hence on the tolerance: the tightest one used
    (1e-10) gives the latest t_safe, valid for every run of the sweep.
    """
    t0 = 0.0
    for _ in range(6):
        try:
            solver = SpectralSolver(eq, tolerance=1e-10, t_span=(t0, t_end))
            solver.make_stepper(state.copy())(state.copy(), t0, t0 + 1e-6)
            return t0
        except tdgl.IllPosedError as err:
            t0 = float(err.t_safe)
    return t0


def make_scenes(quick: bool) -> dict[str, Scene]:
    # real saturating coefficients: relaxational dynamics (fronts, coarsening), so that the
    # final state is well conditioned; a complex (Benjamin-Feir unstable) choice is chaotic
    # over 200 growth times and no reference reaches 1e-6 (first full run: all solvers and the
    # reference's own bound stalled at ~1.5e-5)
    eq_a = tdgl.LayeringTDGL(1.0, 1.0, 1.0, gamma=-1.0, eps=1.0)
    eq_b, _ = granular_eq()

    def const(v):
        return lambda t: np.full(np.shape(t), v)

    eq_c = tdgl.HybridTDGL(1.0 + 0.3j, 1.0, 1.0, gamma=-1.0, eps=1.0, d1=const(0.8), d2=const(0.3))
    # complex, Benjamin-Feir stable (d real): saturation and slow coarsening of phase defects
    eq_d = tdgl.HybridTDGL(
        1.0 + 0.3j, 1.0, -1.0 + 0.6j, gamma=-0.1, eps=1.0, d1=const(0.8), d2=const(0.3)
    )
    scenes = {
        "a": Scene(
            "a",
            "1D layering, cubic-quintic, generic saturating real coefficients",
            eq_a,
            (100.0,),
            256 if quick else 2048,
            (0.0, 50.0 if quick else 200.0),
            lambda g: smooth_noise(g, 0.05, 24, 1),
            (128, 256) if quick else (128, 256, 512, 1024),
            512 if quick else 2048,
        ),
        "b": Scene(
            "b",
            "2D hybrid, granular d1(τ), d2(τ) (e=0.99, ν0=0.4, ε=0.01)",
            eq_b,
            (50.0, 50.0),
            64 if quick else 256,
            (0.0, 150.0),
            lambda g: 0.6 + smooth_noise(g, 0.2, 4, 2),
            (32, 64) if quick else (64, 128, 256),
            96 if quick else 320,
        ),
        "c": Scene(
            "c",
            "2D generic saturating, constant anisotropic d1, d2, pattern",
            eq_c,
            (64.0, 64.0),
            64 if quick else 256,
            (0.0, 10.0 if quick else 20.0),
            lambda g: smooth_noise(g, 0.01, 12, 3),
            (32, 64) if quick else (64, 128, 256),
            96 if quick else 320,
        ),
        "d": Scene(
            "d",
            "2D complex coefficients, constant anisotropic d1, d2, mildly stiff (Δ = 1/2)",
            eq_d,
            (32.0, 32.0) if quick else (128.0, 128.0),
            64 if quick else 256,
            (0.0, 10.0 if quick else 20.0),
            lambda g: smooth_noise(g, 0.1, 24, 5),
            (64,) if quick else (256,),
            96 if quick else 320,
        ),
    }
    sb = scenes["b"]
    t_end = 150.0 if not quick else 40.0
    t_safe = granular_t_safe(eq_b, sb.state(), t_end)
    sb.t_range = (t_safe, t_end)
    return scenes


OURS = {
    "a": ("auto", "etdrk4", "etd35"),
    "b": ("auto", "etdrk4", "etd35"),
    "c": ("auto", "etdrk4", "etd35", "lawson8"),
    "d": ("auto", "etdrk4", "etd35", "dop853", "lawson8"),
}
"""Our schemes in comparison (1), per scene: the default "auto" first, the explicit ones only
where the problem is mildly stiff (DOP853 needs 30 s per run at (a)'s 2048 points:
benchmarks/method_choice.py)."""
