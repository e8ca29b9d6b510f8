"""The dissipation convention of eq:chi and the base temperature θ0 it sets (eq:theta0).

The paper's θ0 (eq:theta0), 𝓛0 (c1, c2, c3 below eq:L2) and TDGL are written in the
hydrodynamic limit 1 − e² = ε²: the prefactor of χ (eq:chi) is ε² there, while e still enters
Table tab:subfunctions. ``dissipation="paper"`` uses that prefactor and the θ0 of
:func:`coefficients.transport.theta0`; ``dissipation="literal"`` keeps 1 − e² with e and ε
independent (θ0 = 0.0135 at e = 0.99, ε = 0.01, a different model). Both the independent
linearisation :mod:`coefficients.hydrodynamics` and the direct simulation :mod:`hydro` default
to ``"paper"``; the self-checks of the literal model
(tests/coefficients/test_hydrodynamics_selfcheck.py, test_linear_operator.py) ask for
``"literal"`` by name. :func:`dissipation_prefactor` is the single place where the choice is
made.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from .closure import DEFAULT, Closure

#: Which prefactor the dissipation rate eq:chi carries: "paper" — ε², the hydrodynamic limit
#: 1 − e² = ε² in which the paper's θ0 (eq:theta0), 𝓛0 (c1, c2, c3) and TDGL are written;
#: "literal" — 1 − e² as printed in eq:chi, with e and ε independent.
Dissipation = Literal["paper", "literal"]
DISSIPATIONS: tuple[str, ...] = ("paper", "literal")


def dissipation_prefactor(
    e: np.ndarray | float, eps: np.ndarray | float | None, dissipation: str
) -> np.ndarray | float:
    """The prefactor of eq:chi: ε² for ``"paper"``, 1 − e² for ``"literal"``.

    Args:
        e: restitution coefficient.
        eps: shear rate ε (needed for ``"paper"``).
        dissipation: one of :data:`DISSIPATIONS`.

    Raises:
        ValueError: for an unknown convention, or ``"paper"`` without ε.
    """
    if dissipation == "literal":
        return 1.0 - e * e
    if dissipation == "paper":
        if eps is None:
            msg = "dissipation = 'paper' needs eps (its prefactor is eps**2, 1 - e**2 = eps**2)"
            raise ValueError(msg)
        return eps * eps
    msg = f"dissipation = {dissipation!r} is not one of {DISSIPATIONS}"
    raise ValueError(msg)


def base_temperature(
    nu0: np.ndarray | float,
    e: float,
    eps: float,
    closure: Closure = DEFAULT,
    dissipation: Dissipation = "paper",
) -> np.ndarray | float:
    """Mean granular temperature θ0 of eq:theta0 for either dissipation convention.

    ``"literal"`` reads eq:theta0 with e and ε independent; ``"paper"`` is its hydrodynamic
    limit 1 − e² = ε² (:meth:`Closure.theta0`, independent of ε). Below, for the paper's
    closure; another closure balances the same heating against its own χ.

    θ0 = √(π/2) ε² η*(ν0)/((1 − e²) ν0² g(ν0)): the viscous heating −P:∇v = η*θ0^{1/2}ε²/2
    balances the dissipation χ = (1 − e²) ν0² g θ0^{3/2}/√(2π) of eq:chi (the self-check
    test verifies that the base state is stationary with it). It equals the hydrodynamic-limit
    value √(π/2) η*/(ν0² g) when 1 − e² = ε².

    Args:
        nu0: mean area fraction ν0.
        e: restitution coefficient (e < 1).
        eps: shear rate ε.
        closure: g(ν), transport functions and dissipation (:class:`Closure`).
        dissipation: the prefactor of χ (:func:`dissipation_prefactor`).

    Returns:
        θ0.
    """
    if dissipation == "paper":
        return closure.theta0(nu0, e)
    dissipation_prefactor(e, eps, dissipation)  # validates the name
    return closure.theta0_literal(nu0, e, eps)
