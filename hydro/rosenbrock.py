"""Rosenbrock–W methods: a tableau and one step, for y' = F(t, y) with a matrix W ≈ ∂F/∂y.

One step of an s-stage method (Hairer & Wanner, *Solving ODEs II*, IV.7, the W-method form):

    (I − γhW) k_i = F(t + α_i h, y + h Σ_{j<i} α_ij k_j) + hW Σ_{j<i} γ_ij k_j,
    y_new = y + h Σ b_i k_i,      error estimate h Σ (b_i − b̂_i) k_i,

with α_i = Σ_j α_ij. A W-method keeps its order for any W; W = ∂F/∂y makes it a Rosenbrock
method (L-stable for the two here). The caller supplies the solve with I − γhW and the
product with W (for the shearing box both are per-mode 4×4 operations).

* :data:`ROS2` — order 2, embedded order 1, two stages (Verwer, Spee, Blom & Hundsdorfer,
  SIAM J. Sci. Comput. 20, 1456, 1999; γ = 1 + 1/√2), written in the form above: α21 = 1,
  γ21 = −2γ, b = (1/2, 1/2), b̂ = (1, 0).
* :data:`ROS34PW2` — order 3, embedded order 2, four stages, stiffly accurate, a W-method
  (Rang & Angermann, BIT 45, 761, 2005).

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
    """

    name: str
    gamma: float
    alpha: np.ndarray
    gammas: np.ndarray
    b: np.ndarray
    b_hat: np.ndarray
    order: int

    @property
    def stages(self) -> int:
        """s."""
        return self.b.size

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

TABLEAUS = {t.name: t for t in (ROS2, ROS34PW2)}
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
) -> tuple[np.ndarray, np.ndarray]:
    """One step from (t, y) of length h.

    Args:
        tableau: the method.
        rhs: F(t, y).
        t, y, h: time, state, step.
        solve: v ↦ (I − γhW)⁻¹ v.
        multiply: v ↦ W v.
        first: F(t, y) if already known (the first stage's right-hand side).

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
        ks.append(solve(value))
    new = y + h * sum(b * k for b, k in zip(tableau.b, ks, strict=True))
    error = h * sum((b - c) * k for b, c, k in zip(tableau.b, tableau.b_hat, ks, strict=True))
    return new, error
