"""The command line's closure options, ``--g`` and ``--transport`` (docs/hydro.md, "Closures").

``coefficients``, ``bifurcation`` (both models) and ``hydro-check`` take them; a scene names the
closure as ``model.g`` and ``model.transport`` instead (:mod:`granular_tdgl.scene`). Building the
parser imports nothing (the command line starts fast); :func:`closure_from` imports
:mod:`coefficients`. :func:`dissipation_line` says in every summary where e and ε are both
inputs how they enter (:mod:`coefficients.dissipation`).
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from coefficients.closure import Closure


def closure_from(args: argparse.Namespace) -> Closure:
    """The :class:`coefficients.Closure` of ``--g``, ``--transport`` (and ``--kappa``);
    ValueError naming the flag."""
    from coefficients.closure import TRANSPORTS, Closure
    from coefficients.radial import RADIAL_DISTRIBUTIONS

    for flag, value, names in (
        ("--g", args.g, RADIAL_DISTRIBUTIONS),
        ("--transport", args.transport, TRANSPORTS),
    ):
        if value not in names:
            msg = f"{flag} {value!r}: give one of {', '.join(names)}"
            raise ValueError(msg)
    kappa = getattr(args, "kappa", "table")
    if kappa != "table" and args.transport != "paper":
        msg = f"--kappa {kappa}: applies to --transport paper (Table 1's two printed κ*)"
        raise ValueError(msg)
    return Closure(args.g, args.transport, kappa)


def closure_options(parser: argparse.ArgumentParser) -> None:
    """``--g`` and ``--transport``: the constitutive closure (docs/hydro.md, "Closures")."""
    parser.add_argument(
        "--g",
        default="henderson",
        help="radial distribution function at contact: henderson (eq:radial, default, "
        "nu < 0.7), scaled-particle (nu < 0.7), torquato (pole at random close packing "
        "0.82) or luding (Luding's global EOS, pole at hexagonal packing 0.9069)",
    )
    parser.add_argument(
        "--transport",
        default="paper",
        help="transport functions and dissipation: paper (Table 1 and eq:chi, default) or "
        "garzo-dufty (Garzo & Dufty 1999 for disks, their cooling rate in place of chi)",
    )


def dissipation_line(e: float, eps: float, dissipation: str = "paper") -> str:
    """How e and ε enter the dissipation D_χ of eq:chi (:mod:`coefficients.dissipation`): the
    paper's hydrodynamic limit 1 − e² = ε², or 1 − e² itself for ``"literal"``."""
    if dissipation == "literal":
        return (
            f"e and eps: the dissipation is D_chi = 1-e^2 = {1 - e * e:.3g} (dissipation = "
            f"'literal', e and eps independent), not the paper's eps^2 = {eps * eps:.3g} with "
            "which its theta0 and TDGL are written"
        )
    return (
        f"e and eps: theta0, the linear operator and the TDGL take the dissipation D_chi = "
        f"eps^2 = {eps * eps:.3g} (the paper's limit 1-e^2 = eps^2), not 1-e^2 = {1 - e * e:.3g};"
        " e enters the transport functions alone. The literal reading D_chi = 1-e^2 is another"
        ' model: dissipation = "literal" of hydro (LayeringDNS, Setting), of a shearing-box '
        "scene's box.dissipation and of coefficients.hydrodynamics"
    )
