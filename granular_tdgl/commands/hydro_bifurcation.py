"""``granular-tdgl bifurcation --model hydro``: its options and their checks; the diagram is
:mod:`granular_tdgl.compare.diagram`."""

from __future__ import annotations

import argparse
from typing import Any

from ..closure_args import closure_from
from ..startup import interrupts_raise
from . import ranges
from .diagram_outputs import diagram_outputs


def add_options(parser: argparse.ArgumentParser) -> None:
    """``--box``, ``--points`` and ``--modes``, the options of ``--model hydro`` alone."""
    parser.add_argument(
        "--box",
        default=None,
        help="--model hydro: the box length L in particle diameters (a number, or a range "
        "START:STOP[:COUNT])",
    )
    parser.add_argument(
        "--points",
        type=int,
        default=None,
        help="--model hydro: grid points of the hydrodynamics (even, default 64); a state "
        "whose Fourier spectrum has not decayed on them (spectral tail > 1e-3) is flagged "
        "under-resolved in the table, the figure and the summary: raise --points",
    )
    parser.add_argument(
        "--modes",
        default=None,
        help="--model hydro: the box modes m (m layers) to follow, e.g. 1,2 (default: every "
        "m <= 4 whose onset lies in the range)",
    )


SAMPLES_MAX = 10_000
"""The largest COUNT of a --model hydro range (each value costs a hydrodynamic reduction)."""


def hydro_range(name: str, text: str | None, default: float | None, closure: Any) -> float | tuple:
    """A number, or a range (:mod:`granular_tdgl.commands.ranges`) as (start, stop, count);
    ValueError naming --name."""
    if text is None:
        if default is None:
            msg = (
                f"--{name} is required with --model hydro: the box length in particle "
                "diameters (e.g. --box 10732.5, one critical wavelength at nu0 = 0.4, "
                "e = 0.99, eps = 0.01)"
            )
            raise ValueError(msg)
        return default
    box = name == "box"
    value = ranges.parse(
        name, text, "1e4:2e4" if box else "0.35:0.38", "10732.5" if box else "0.5"
    )
    domain = closure.interval(name) if name in ("e", "nu0", "eps") else None
    for v in ranges.values(value):
        ok = bool(domain.contains(v)) if domain is not None else (v > 2.0 and v < float("inf"))
        if not ok:
            where = str(domain) if domain is not None else "(2, inf) particle diameters"
            msg = f"--{name} {text!r}: {v:g} is out of range ({name} must lie in {where})"
            raise ValueError(msg)
    if not isinstance(value, ranges.Range):
        return value
    if value.count > SAMPLES_MAX:
        msg = (
            f"--{name} {text!r}: COUNT (points of the uniform state and the TDGL curves) "
            f"must be in [2, {SAMPLES_MAX}]"
        )
        raise ValueError(msg)
    return (value.start, value.stop, value.count)


def main(args: argparse.Namespace) -> int:
    """Check the options, then compute, write and summarise the diagram (0, 130 on Ctrl-C)."""
    closure = closure_from(args)
    if args.sigma is not None or args.beta is not None or args.gamma is not None:
        msg = "--sigma, --beta and --gamma belong to the generic TDGL model, not --model hydro"
        raise ValueError(msg)
    values = {
        name: hydro_range(name, getattr(args, name), default, closure)
        for name, default in (("nu0", 0.4), ("e", 0.99), ("eps", 0.01), ("box", None))
    }
    points = 64 if args.points is None else args.points
    if points < 8 or points % 2 or points > 1024:
        msg = f"--points {points}: must be an even integer in [8, 1024]"
        raise ValueError(msg)
    box = values["box"]
    if (box[0] if isinstance(box, tuple) else box) <= points - 2:  # εq = 2πm/L < π, m < N/2
        msg = (
            f"--box {args.box}: with --points {points} the box carries the modes m <= "
            f"{points // 2 - 1}, whose wavelengths L/m must exceed 2 particle diameters: --box "
            f"must exceed {points - 2} (or lower --points)"
        )
        raise ValueError(msg)
    modes = None
    if args.modes is not None:
        try:
            modes = tuple(int(m) for m in args.modes.split(","))
        except ValueError:
            modes = ()
        if not modes or any(m < 1 or 8 * m > points for m in modes):
            msg = f"--modes {args.modes!r}: a comma list of integers m with 1 <= m <= points/8"
            raise ValueError(msg)
    from ..compare.diagram import main as diagram
    from ..compare.diagram_request import request_from

    interrupts_raise()
    request = request_from(values, points, modes, closure)
    png, csv = diagram_outputs(args)
    return diagram(request, png, csv, progress=not args.no_progress)
