"""Rosenbrock–W methods: a tableau and one step, for y' = F(t, y) with a matrix W ≈ ∂F/∂y.

One step of an s-stage method (Hairer & Wanner, *Solving ODEs II*, IV.7, the W-method form):

    (I − γhW) k_i = F(t + α_i h, y + h Σ_{j<i} α_ij k_j) + hW Σ_{j<i} γ_ij k_j,
    y_new = y + h Σ b_i k_i,      error estimate h Σ (b_i − b̂_i) k_i,

with α_i = Σ_j α_ij. A W-method keeps its order for any W; W = ∂F/∂y makes it a Rosenbrock
method (all three here are L-stable: |R(z)| ≤ 1 for Re z ≤ 0, R(∞) = 0). The caller
supplies the solve with I − γhW and the product with W (for the shearing box both are
per-mode 4×4 operations).

* :data:`ROS2` — order 2, embedded order 1, two stages (Verwer, Spee, Blom & Hundsdorfer,
  SIAM J. Sci. Comput. 20, 1456, 1999; γ = 1 + 1/√2), written in the form above: α21 = 1,
  γ21 = −2γ, b = (1/2, 1/2), b̂ = (1, 0).
* :data:`ROS34PW2` — order 3, embedded order 2, four stages, stiffly accurate, a W-method
  (Rang & Angermann, BIT 45, 761, 2005); on the Prothero–Robinson problem its order drops to
  2 in the stiff limit.
* :data:`ROS34PRW` — ROS34PRw: order 3, embedded order 2, four stages, stiffly accurate,
  satisfying the Prothero–Robinson conditions to order 3 (Rang, JCAM 286, 128, 2015, Table
  3). Measured, it is a Rosenbrock method: order 3 with W = ∂F/∂y and ∂F/∂t supplied, no
  order with W ≠ ∂F/∂y.

The measured orders, with W the Jacobian and with W perturbed, on autonomous and
non-autonomous problems, are in tests/hydro/test_rosenbrock.py.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tableau:
    """A Rosenbrock–W method.

    Attributes:
        name: its name.
        gamma: the diagonal γ.
        alpha: α_ij (lower triangular, s × s).
        gammas: γ_ij (lower triangular, s × s, zero diagonal).
        b: weights of the solution.
        b_hat: weights of the embedded solution.
        order: the order of the solution (the embedded one is order − 1).
        w_method: whether the order holds for any W (else W must be ∂F/∂y and ∂F/∂t be
            supplied: a Rosenbrock method).
    """

    name: str
    gamma: float
    alpha: np.ndarray
    gammas: np.ndarray
    b: np.ndarray
    b_hat: np.ndarray
    order: int
    w_method: bool = True

    @property
    def stages(self) -> int:
        """s."""
        return self.b.size

    @property
    def gamma_sums(self) -> np.ndarray:
        """γ_i = γ + Σ_j γ_ij, the weights of ∂F/∂t in the stages."""
        return self.gamma + self.gammas.sum(axis=1)

    @property
    def times(self) -> np.ndarray:
        """α_i = Σ_j α_ij, the stage times in units of h."""
        return self.alpha.sum(axis=1)


_G2 = 1.0 + 1.0 / np.sqrt(2.0)
ROS2 = Tableau(
    "ROS2",
    _G2,
    np.array([[0.0, 0.0], [1.0, 0.0]]),
    np.array([[0.0, 0.0], [-2.0 * _G2, 0.0]]),
    np.array([0.5, 0.5]),
    np.array([1.0, 0.0]),
    2,
)

ROS34PW2 = Tableau(
    "ROS34PW2",
    0.435866521508459,
    np.array(
        [
            [0.0, 0.0, 0.0, 0.0],
            [0.87173304301691801, 0.0, 0.0, 0.0],
            [0.84457060015369423, -0.11299064236484185, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ]
    ),
    np.array(
        [
            [0.0, 0.0, 0.0, 0.0],
            [-0.87173304301691801, 0.0, 0.0, 0.0],
            [-0.90338057013044082, 0.054180672388095326, 0.0, 0.0],
            [0.24212380706095346, -1.2232505839045147, 0.54526025533510214, 0.0],
        ]
    ),
    np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, 0.435866521508459]),
    np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295]),
    3,
)

ROS34PRW = Tableau(
    "ROS34PRw",
    0.435866521508459,
    np.array(
        [
            [0.0, 0.0, 0.0, 0.0],
            [1.3075995645253771, 0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0, 0.0],
            [0.5, 0.5, 0.0, 0.0],
        ]
    ),
    np.array(
        [
            [0.0, 0.0, 0.0, 0.0],
            [-1.3075995645253771, 0.0, 0.0, 0.0],
            [-0.7098857586097217, -0.55996735960277766, 0.0, 0.0],
            [-0.15550856807552085, -0.95388516575112225, 0.67352721231818413, 0.0],
        ]
    ),
    np.array([0.34449143192447917, -0.45388516575112231, 0.67352721231818413, 0.435866521508459]),
    np.array([0.5, -0.25738812086522078, 0.43542008724775044, 0.32196803361747034]),
    3,
    w_method=False,
)

TABLEAUS = {t.name: t for t in (ROS2, ROS34PW2, ROS34PRW)}
"""The methods by name."""


def step(
    tableau: Tableau,
    rhs: Callable[[float, np.ndarray], np.ndarray],
    t: float,
    y: np.ndarray,
    h: float,
    solve: Callable[[np.ndarray], np.ndarray],
    multiply: Callable[[np.ndarray], np.ndarray],
    first: np.ndarray | None = None,
    time_derivative: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One step from (t, y) of length h.

    Args:
        tableau: the method.
        rhs: F(t, y).
        t, y, h: time, state, step.
        solve: v ↦ (I − γhW)⁻¹ v.
        multiply: v ↦ W v.
        first: F(t, y) if already known (the first stage's right-hand side).
        time_derivative: ∂F/∂t at (t, y), or an approximation of it (None: zero); stage i
            adds hγ_i ∂F/∂t, γ_i = γ + Σ_j γ_ij. A Rosenbrock method needs it on a
            non-autonomous problem; a W-method keeps its order with any approximation.

    Returns:
        (y_new, error estimate).
    """
    ks: list[np.ndarray] = []
    for i in range(tableau.stages):
        if i == 0:
            value = rhs(t, y) if first is None else first
        else:
            shift = sum(tableau.alpha[i, j] * ks[j] for j in range(i) if tableau.alpha[i, j])
            value = rhs(t + tableau.times[i] * h, y + h * shift if i else y)
            coupling = sum(tableau.gammas[i, j] * ks[j] for j in range(i) if tableau.gammas[i, j])
            if not np.isscalar(coupling):
                value = value + h * multiply(coupling)
        if time_derivative is not None and tableau.gamma_sums[i]:
            value = value + (h * tableau.gamma_sums[i]) * time_derivative
        ks.append(solve(value))
    new = y + h * sum(b * k for b, k in zip(tableau.b, ks, strict=True))
    error = h * sum((b - c) * k for b, c, k in zip(tableau.b, tableau.b_hat, ks, strict=True))
    return new, error
