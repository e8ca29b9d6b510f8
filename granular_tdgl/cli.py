"""granular-tdgl: the weakly nonlinear theory of sheared granular flow (Saitoh & Hayakawa
2011), its TDGL amplitude equations, and runs of them.

Sub-commands import only what they need: ``coefficients`` touches neither py-pde nor numba;
``bifurcation`` needs only the coefficients and the analysis layer (matplotlib, no py-pde);
``run`` runs a scene (docs/scenes.md). Every error ends in one line on stderr and exit code 2
(130 for Ctrl-C); no traceback reaches the user unless GRANULAR_TDGL_DEBUG=1 is set.
"""

from __future__ import annotations

import time

_STARTED = time.perf_counter()

import argparse  # noqa: E402 - the clock starts first
import os  # noqa: E402
import signal  # noqa: E402
import sys  # noqa: E402
import threading  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

from .closure_args import closure_from, closure_options  # noqa: E402
from .console import _exit_on_interrupt  # noqa: E402


def _coefficients(args: argparse.Namespace) -> int:
    import numpy as np

    from coefficients import GranularShear, NoCriticalWavenumberError
    from coefficients.domain import check_wavenumber
    from granular_tdgl.scene import Time
    from tdgl.core.wellposedness import negative_d1

    closure = closure_from(args)
    flow = GranularShear(
        e=args.e,
        nu0=args.nu0,
        eps=args.eps,
        g=closure.g,
        transport=closure.transport,
        kappa_form=closure.kappa_form,
    )
    if args.q is not None:
        check_wavenumber("--q", args.q, args.eps)
    rows: list[tuple[str, str]] = [
        ("e, nu0, eps", f"{args.e:g}, {args.nu0:g}, {args.eps:g}"),
        ("closure", closure.label),
        (f"theta0 ({closure.theta0_rule}, 1-e^2 = eps^2)", f"{float(flow.theta0):.6g}"),
    ]
    t = flow.taylor
    for name in ("g0", "p0", "dp0", "xi0", "eta0", "deta0", "kappa0", "lambda0"):
        rows.append((f"  {name}", f"{float(getattr(t, name)):.6g}"))
    for name in ("c1", "c2", "c3", "J", "r_a", "r_b", "r_c", "r2", "r4"):
        rows.append((name, f"{float(getattr(flow, name)):.6g}"))
    try:
        q_c = f"{float(flow.q_c):.6g} / {float(flow.q_c_numeric):.6g}"
    except NoCriticalWavenumberError as err:
        if args.q is None:
            print("\n".join(f"{k:<36} {v}" for k, v in rows))
            print(f"\n{err.reason}. Pass --q Q for the TDGL coefficients at a chosen wave number.")
            return 0
        q_c = "none (the layering mode is stable here)"
    rows.append(("q_c closed form / LAPACK", q_c))
    q = float(flow.q_c) if args.q is None else args.q
    rows.append(("coefficients evaluated at q", f"{q:.6g}"))
    methods = _methods(args.method)
    routes = {m: _route(flow, m, q) for m in methods}
    titles = {"analytic": "closed form", "numeric": "LAPACK route", "dns": "hydrodynamics"}
    both = "analytic" in routes and "numeric" in routes
    header = f"{'TDGL coefficient':<36}" + "".join(f" {titles[m]:>14}" for m in routes)
    header += f" {'rel. diff':>10}" if both else ""
    table = []
    for label, name in (
        ("sigma_c", "sigma_c"),
        ("d_bar", "d"),
        ("beta_bar", "beta"),
        ("gamma_bar", "gamma"),
    ):
        line = f"{label:<36}" + "".join(f" {getattr(c, name):>14.6e}" for c in routes.values())
        if both:
            a, n = getattr(routes["analytic"], name), getattr(routes["numeric"], name)
            line += f" {abs(a - n) / abs(n):>10.2e}"
        table.append(line)
    tau = np.array([0.0, 0.01, 0.1, 1.0])
    for label, fn in (("d1_bar", "d1"), ("d2_bar", "d2")):
        for i, ti in enumerate(tau):
            cells = [
                f" {'—':>14}" if m == "dns" else f" {getattr(c, fn)(tau)[i]:>14.6e}"
                for m, c in routes.items()
            ]
            table.append(f"{label + f'(tau={ti:g})':<36}" + "".join(cells))
    print("\n".join(f"{k:<36} {v}" for k, v in rows))
    print()
    print(header)
    print("\n".join(table))
    analytic = routes["analytic"] if "analytic" in routes else flow.tdgl("analytic", q=q)
    sign = negative_d1(analytic, (0.0, Time().end)).describe()
    print(f"\nsign of d1_bar (closed form, the run's check; docs/scenes.md): {sign}")
    print(
        "\neq:GL5_red: ∂τA = sigma_c*A + d_bar*∂ζ²A + beta_bar*A*|A|² + eps*gamma_bar*A*|A|⁴:"
        f" the quintic coefficient is eps*gamma_bar = {float(flow.eps) * analytic.gamma:.6e}"
        " (closed form)"
    )
    print(f"(qx of the non-layering mode = q = {q:.6g}; see docs/errata.md)")
    from .compare.verdict import point_line

    print(point_line(flow, q))
    return 0


METHODS = ("analytic", "numeric", "dns")
"""The coefficient routes: Table 2's closed forms, the LAPACK route of the paper's definitions,
and the hydrodynamics' own numerical reduction (hydro.tdgl_coefficients)."""


def _methods(text: str) -> list[str]:
    """A comma list of coefficient routes; ValueError naming --method."""
    methods = [m.strip() for m in text.split(",")]
    bad = [m for m in methods if m not in METHODS]
    if bad or not methods:
        msg = f"--method {text!r}: give one or more of {', '.join(METHODS)}, comma-separated"
        raise ValueError(msg)
    return list(dict.fromkeys(methods))


def _route(flow: Any, method: str, q: float) -> Any:
    """The TDGL coefficients of one route at q."""
    if method == "dns":
        from hydro import tdgl_coefficients

        return tdgl_coefficients(flow, q=q)
    return flow.tdgl(method, q=q)


def _dns_route(progress: bool, closure: Any) -> Any:
    """The hydrodynamic coefficients at one point (``granular_sweep``'s route), with a bar."""
    from coefficients import GranularShear
    from hydro import tdgl_coefficients

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(desc="hydrodynamic coefficients", unit=" points", file=sys.stderr)

    def route(e: float, nu0: float, eps: float, q: float) -> tuple[float, ...]:
        flow = GranularShear(e=e, nu0=nu0, eps=eps, g=closure.g, transport=closure.transport)
        c = tdgl_coefficients(flow, q=q)
        if bar is not None:
            bar.update()
        return c.sigma_c, c.d, c.beta, c.gamma

    route.name = "dns"
    return route


def _parse_value(name: str, text: str, closure: Any) -> Any:
    """A number, or START:STOP:COUNT as an ascending linspace; ValueError naming --name (a
    granular parameter within its domain under the closure, :meth:`Closure.interval`)."""
    import numpy as np

    parts = text.split(":")
    if len(parts) not in (1, 3):
        msg = f"--{name} {text!r}: give a number or START:STOP:COUNT"
        raise ValueError(msg)
    try:
        numbers = [float(p) for p in parts[:2]] if len(parts) == 3 else [float(parts[0])]
    except ValueError:
        what = (
            f"START and STOP must be numbers, e.g. --{name} 0.35:0.6:20"
            if len(parts) == 3
            else f"not a number: give a number, e.g. --{name} 0.5"
        )
        msg = f"--{name} {text!r}: {what}"
        raise ValueError(msg) from None
    granular = name in ("e", "nu0", "eps")
    for v in numbers:
        if not np.isfinite(v) or (granular and not closure.interval(name).contains(v)):
            limit = (
                f"{name} must lie in {closure.interval(name)}"
                + (f" for g = {closure.g_name}" if name == "nu0" else "")
                if granular
                else f"{name} must be finite"
            )
            msg = f"--{name} {text!r}: {v:g} is out of range ({limit})"
            raise ValueError(msg)
    if len(parts) == 1:
        return numbers[0]
    try:
        count = int(parts[2])
    except ValueError:
        msg = f"--{name} {text!r}: COUNT must be an integer >= 2"
        raise ValueError(msg) from None
    if count < 2:
        msg = f"--{name} {text!r}: COUNT must be an integer >= 2, got {count}"
        raise ValueError(msg)
    if not numbers[0] < numbers[1]:
        msg = f"--{name} {text!r}: START must be < STOP"
        raise ValueError(msg)
    return np.linspace(numbers[0], numbers[1], count)


def _bifurcation(args: argparse.Namespace) -> int:

    import numpy as np

    from foundation.memory import check_memory
    from tdgl.analysis import report, sweep, table

    closure = closure_from(args)
    if args.model == "hydro":
        return _hydro_bifurcation(args, closure)
    if args.sigma is not None and args.method is not None:
        msg = "--method (the granular coefficient route) does not apply to the generic --sigma"
        raise ValueError(msg)
    if args.box is not None or args.points is not None or args.modes is not None:
        msg = "--box, --points and --modes belong to --model hydro"
        raise ValueError(msg)
    generic = args.sigma is not None
    if generic and closure != type(closure)():
        msg = "--g and --transport belong to the granular model, not the generic --sigma"
        raise ValueError(msg)
    names = ("sigma", "beta", "gamma", "eps") if generic else ("nu0", "e", "eps")
    if generic and (args.nu0 is not None or args.e is not None):
        msg = "--sigma (generic model) cannot be combined with --nu0 or --e"
        raise ValueError(msg)
    if not generic and (args.beta is not None or args.gamma is not None):
        msg = "--beta and --gamma need --sigma START:STOP:COUNT (generic model)"
        raise ValueError(msg)
    defaults = {
        "nu0": "0.4",
        "e": "0.99",
        "eps": "0.01" if not generic else "1",
        "beta": None,
        "gamma": "0",
    }
    values: dict[str, float | np.ndarray] = {}
    for name in names:
        text = getattr(args, name)
        text = defaults[name] if text is None else text
        if text is None:
            msg = f"--{name} is required with --sigma"
            raise ValueError(msg)
        count = text.split(":")[2].strip() if text.count(":") == 2 else ""
        if count.isdigit():  # refused before the range is built
            n = int(count)
            check_memory(f"--{name} COUNT", n, sweep.memory_estimate(n), sweep.memory_limit())
        values[name] = _parse_value(name, text, closure)
    swept = [n for n, v in values.items() if np.ndim(v) == 1]
    if generic and swept != ["sigma"]:
        msg = "with --sigma only σ is swept: --beta, --gamma and --eps must be single numbers"
        if np.ndim(values["sigma"]) == 0:
            msg = "--sigma must be a range START:STOP:COUNT"
        raise ValueError(msg)
    if len(swept) != 1:
        flags = ", ".join(f"--{n}" for n in names)
        got = ", ".join(f"--{n}" for n in swept) or "none"
        msg = f"exactly one of {flags} must be a range START:STOP:COUNT (got {got})"
        raise ValueError(msg)
    png, csv = _diagram_outputs(args)
    if generic:
        result = sweep.generic_sweep(
            values["sigma"], values["beta"], values["gamma"], values["eps"]
        )
    else:
        fixed = {n: float(v) for n, v in values.items() if n != swept[0]}
        methods = _methods(args.method or "analytic")
        if len(methods) != 1:
            msg = f"--method {args.method!r}: a sweep takes one route, not a list"
            raise ValueError(msg)
        route = _dns_route(not args.no_progress, closure) if methods[0] == "dns" else methods[0]
        result = sweep.granular_sweep(
            swept[0],
            values[swept[0]],
            **fixed,
            g=closure.g,
            transport=closure.transport,
            method=route,
        )
    from tdgl.analysis.plot import plot_sweep

    table.write_csv(result, csv)
    plot_sweep(result, png)
    print(report.summary(result))
    if not generic:
        from .compare.verdict import sweep_line

        x = np.asarray(values[swept[0]])
        print(sweep_line(swept[0], x[np.asarray(result.unstable)], fixed, closure))
    print(f"wrote {png} and {csv}")
    return 0


def _diagram_outputs(args: argparse.Namespace) -> tuple[Path, Path]:
    """The figure and table ``--out`` names: DIR/diagram.{png,csv} for a directory (an existing
    one, or a path ending in /), else PREFIX.png and PREFIX.csv; the folder is made if missing
    (:func:`granular_tdgl.lock.prepare_directory`); refused if they exist without --force."""
    into_directory = args.out.endswith(("/", os.sep)) or Path(args.out).is_dir()
    if into_directory:
        directory = Path(args.out)
        png, csv = directory / "diagram.png", directory / "diagram.csv"
    else:
        prefix = Path(args.out)
        directory = prefix.parent
        png, csv = (prefix.with_name(prefix.name + suffix) for suffix in (".png", ".csv"))
    from granular_tdgl.lock import prepare_directory

    prepare_directory(directory)  # made if missing, like run's --out
    existing = [str(p) for p in (png, csv) if p.exists()]
    if existing and not args.force:
        msg = f"--out {args.out!r}: {', '.join(existing)} exists; pass --force to overwrite"
        raise ValueError(msg)
    return png, csv


def _hydro_range(
    name: str, text: str | None, default: float | None, closure: Any
) -> float | tuple:
    """A number, or START:STOP[:COUNT] as (start, stop, count); ValueError naming --name."""
    if text is None:
        if default is None:
            msg = (
                f"--{name} is required with --model hydro: the box length in particle "
                "diameters (e.g. --box 10732.5, one critical wavelength at nu0 = 0.4, "
                "e = 0.99, eps = 0.01)"
            )
            raise ValueError(msg)
        return default
    parts = text.split(":")
    if len(parts) not in (1, 2, 3):
        msg = f"--{name} {text!r}: give a number or START:STOP (or START:STOP:COUNT)"
        raise ValueError(msg)
    try:
        numbers = [float(p) for p in parts[:2]]
    except ValueError:
        msg = f"--{name} {text!r}: expected a number or START:STOP of numbers"
        raise ValueError(msg) from None
    domain = closure.interval(name) if name in ("e", "nu0", "eps") else None
    for v in numbers:
        ok = bool(domain.contains(v)) if domain is not None else (v > 2.0 and v < float("inf"))
        if not ok:
            where = str(domain) if domain is not None else "(2, inf) particle diameters"
            msg = f"--{name} {text!r}: {v:g} is out of range ({name} must lie in {where})"
            raise ValueError(msg)
    if len(parts) == 1:
        return numbers[0]
    if not numbers[0] < numbers[1]:
        msg = f"--{name} {text!r}: START must be < STOP"
        raise ValueError(msg)
    count = 61
    if len(parts) == 3:
        try:
            count = int(parts[2])
        except ValueError:
            count = 0
        if not 2 <= count <= 10_000:
            msg = f"--{name} {text!r}: COUNT (samples of the TDGL curves) must be in [2, 10000]"
            raise ValueError(msg)
    return (numbers[0], numbers[1], count)


def _hydro_bifurcation(args: argparse.Namespace, closure: Any) -> int:
    """``bifurcation --model hydro`` (:mod:`granular_tdgl.compare.diagram`)."""
    if args.sigma is not None or args.beta is not None or args.gamma is not None:
        msg = "--sigma, --beta and --gamma belong to the generic TDGL model, not --model hydro"
        raise ValueError(msg)
    values = {
        name: _hydro_range(name, getattr(args, name), default, closure)
        for name, default in (("nu0", 0.4), ("e", 0.99), ("eps", 0.01), ("box", None))
    }
    points = 64 if args.points is None else args.points
    if points < 8 or points % 2 or points > 1024:
        msg = f"--points {points}: must be an even integer in [8, 1024]"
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
    from .compare.diagram import main
    from .compare.diagram_request import request_from

    _interrupts_raise()
    request = request_from(values, points, modes, closure)
    png, csv = _diagram_outputs(args)
    return main(request, png, csv, progress=not args.no_progress)


def _run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from granular_tdgl import run as runner
    from granular_tdgl import scene as scenes
    from granular_tdgl.runfile import RunFile, RunFileError

    _interrupts_raise()

    if args.resume and args.scene is None:
        out = Path(args.out or scenes.Output().directory)
        try:
            scene = runner.stored_scene(RunFile.existing(out / runner.FILENAME).path)
        except RunFileError as err:
            msg = f"--resume: {err}"
            raise ValueError(msg) from None
    else:
        scene = scenes.default_scene() if args.scene is None else scenes.load_scene(args.scene)
    if args.quick:
        scene = scenes.quick(scene)
    if args.max_memory is not None:  # NaN would disable the guard, a negative refuse all
        from foundation.checks import real_scalar

        real_scalar("--max-memory (GB)", args.max_memory, positive=True)
    result = runner.run(
        scene,
        out=None if args.out is None else Path(args.out),
        overwrite=args.overwrite,
        resume=args.resume,
        progress=not args.no_progress,
        plots=False if args.no_plots else None,
        started=_STARTED,
        max_memory=None if args.max_memory is None else args.max_memory * 1e9,
    )
    print(runner.summary(result))
    if result.status == "interrupted":
        print(f"granular-tdgl run: {result.stop}", file=sys.stderr)
        return 130
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``granular-tdgl``."""
    parser = argparse.ArgumentParser(
        prog="granular-tdgl",
        description="The weakly nonlinear theory of sheared granular flow (Saitoh & Hayakawa "
        "2011): coefficients, bifurcation diagrams and runs of the TDGL amplitude equations.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    coeff = sub.add_parser(
        "coefficients",
        help="print the coefficient table of one parameter point",
        description="Print the theory's numbers at one point (e, nu0, eps): the base "
        "temperature, the Taylor coefficients, the linear operator's constants, q_c, and the "
        "TDGL coefficients by the closed forms beside the LAPACK route.",
    )
    coeff.add_argument(
        "--e", type=float, default=0.99, help="restitution coefficient, in (0, 1] (default 0.99)"
    )
    coeff.add_argument(
        "--nu0",
        type=float,
        default=0.4,
        help="mean area fraction, in [1e-12, top of g's range: 0.7 for henderson) (default 0.4)",
    )
    coeff.add_argument(
        "--eps",
        type=float,
        default=0.01,
        help="dimensionless shear rate, in [1e-6, 1] (default 0.01)",
    )
    coeff.add_argument(
        "--q",
        type=float,
        default=None,
        help="wave number to evaluate the TDGL coefficients at, in [1e-6, pi/eps) (default: "
        "the critical q_c; needed where the layering mode is stable and there is no q_c)",
    )
    coeff.add_argument(
        "--method",
        default="analytic,numeric",
        help="the coefficient routes to tabulate, comma-separated: analytic (Table 2's closed "
        "forms), numeric (the paper's definitions with LAPACK eigenvectors), dns (the "
        "hydrodynamics' own reduction, docs/hydro.md); default analytic,numeric",
    )
    closure_options(coeff)
    coeff.add_argument(
        "--kappa",
        default="table",
        choices=("table", "appendix"),
        help="form of the heat conductivity: the paper's Table 1 (default) or its appendix",
    )
    coeff.set_defaults(run=_coefficients)
    bif = sub.add_parser(
        "bifurcation",
        help="steady states and their stability along a parameter sweep: a figure and a table",
        description="Follow the homogeneous steady states of the TDGL amplitude equation "
        "(A = 0 and the finite-amplitude branches), their stability and the kind of "
        "bifurcation, along a sweep of one parameter. Granular model: sweep exactly one of "
        "--nu0, --e, --eps; the TDGL coefficients come from the granular hydrodynamics. "
        "Generic cubic-quintic model: sweep --sigma with fixed --beta, --gamma, --eps. A sweep "
        "is written START:STOP:COUNT (COUNT evenly spaced values, both ends included). Writes "
        "a PNG figure and a CSV table (one row per value) and prints a summary. A COUNT so "
        "large that the sweep would need more than half of the memory available now is "
        "refused before any work.",
    )
    bif.add_argument(
        "--nu0",
        default=None,
        help="area fraction of the grains, between 0 and the top of g's range (0.7 for "
        "henderson; default 0.4)",
    )
    bif.add_argument(
        "--e",
        default=None,
        help="restitution coefficient of a collision, above 0 and at most 1 (default 0.99)",
    )
    bif.add_argument(
        "--eps",
        default=None,
        help="the small parameter epsilon > 0: shear rate of the granular model (default "
        "0.01), or the factor of the quintic term of the generic model (default 1)",
    )
    bif.add_argument(
        "--sigma",
        default=None,
        help="generic model: range of the linear growth rate sigma; a negative START needs "
        "the = form, e.g. --sigma=-0.5:0.5:201",
    )
    bif.add_argument(
        "--beta", default=None, help="generic model: cubic coefficient beta (required)"
    )
    bif.add_argument(
        "--gamma", default=None, help="generic model: quintic coefficient gamma (default 0)"
    )
    bif.add_argument(
        "--out",
        required=True,
        help="where to write: a directory (an existing one, or a path ending in /, made if "
        "missing) gets diagram.png and diagram.csv; anything else is a prefix, PREFIX.png and "
        "PREFIX.csv (its folder made if missing)",
    )
    bif.add_argument(
        "--force", action="store_true", help="overwrite the figure and table if they exist"
    )
    bif.add_argument(
        "--model",
        choices=("tdgl", "hydro"),
        default="tdgl",
        help="tdgl (default): the homogeneous steady states of the TDGL amplitude equation; "
        "hydro: the steady layered states of the hydrodynamics (eqs. hy1-hy4) by continuation "
        "in a box of fixed length, beside the TDGL's for the same box mode (docs/hydro.md). "
        "With hydro, exactly one of --nu0, --e, --eps, --box is a range START:STOP",
    )
    bif.add_argument(
        "--box",
        default=None,
        help="--model hydro: the box length L in particle diameters (a number, or START:STOP)",
    )
    bif.add_argument(
        "--points",
        type=int,
        default=None,
        help="--model hydro: grid points of the hydrodynamics (even, default 64)",
    )
    bif.add_argument(
        "--modes",
        default=None,
        help="--model hydro: the box modes m (m layers) to follow, e.g. 1,2 (default: every "
        "m <= 4 whose onset lies in the range)",
    )
    bif.add_argument(
        "--method",
        default=None,
        help="--model tdgl, granular: the coefficient route, analytic (Table 2's closed forms, "
        "default), numeric (the paper's definitions, LAPACK) or dns (the hydrodynamics' own "
        "reduction, tens of ms per point)",
    )
    closure_options(bif)
    bif.add_argument("--no-progress", action="store_true", help="no progress bar")
    bif.set_defaults(run=_bifurcation)
    run = sub.add_parser(
        "run",
        help="run a scene (default: the built-in granular hybrid scene); writes run.h5 + PNGs",
        description="Run a TDGL scene with a progress bar, writing OUT/run.h5 (readable with "
        "py-pde's FileStorage) frame by frame and PNG plots at the end. One process writes "
        "into OUT at a time; Ctrl-C leaves a readable file and --resume continues it. See "
        "docs/scenes.md.",
    )
    run.add_argument(
        "scene", nargs="?", default=None, help="a TOML scene file (default: the built-in scene)"
    )
    run.add_argument(
        "--out",
        default=None,
        help="output directory (default: the scene's output.directory, ./granular-tdgl-out)",
    )
    run.add_argument(
        "--overwrite",
        "--force",
        action="store_true",
        help="replace an existing run in the output directory",
    )
    run.add_argument(
        "--resume", action="store_true", help="continue the run stored in the output directory"
    )
    run.add_argument(
        "--quick",
        action="store_true",
        help="quick mode: at most 32 points per axis, two output intervals",
    )
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.add_argument("--no-plots", action="store_true", help="do not write the PNG plots")
    run.add_argument(
        "--max-memory",
        type=float,
        default=None,
        metavar="GB",
        help="refuse a run needing more memory than this (default: half of the memory "
        "available now)",
    )
    run.set_defaults(run=_run)
    sweep = sub.add_parser(
        "sweep",
        help="run every point of a sweep file on Dask; writes DIR/sweep.csv + sweep.png",
        description="Run the points of a sweep file (docs/sweeps.md) on a local Dask cluster "
        "or a running one (--scheduler), appending one row per point to DIR/sweep.csv.",
    )
    sweep.add_argument("sweep", help="a TOML sweep file")
    sweep.add_argument(
        "--out",
        default=None,
        help="sweep directory (default: ./NAME-out in the working directory, NAME the sweep "
        "file's name without .toml)",
    )
    sweep.add_argument(
        "--scheduler", default=None, help="address of a running Dask scheduler (tcp://HOST:PORT)"
    )
    sweep.add_argument(
        "--workers", type=int, default=None, help="local cluster processes (default: cores)"
    )
    sweep.add_argument(
        "--resume", action="store_true", help="run only the points missing from the table"
    )
    sweep.add_argument("--overwrite", action="store_true", help="replace an existing sweep")
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    sweep.set_defaults(run=_sweep)
    check = sub.add_parser(
        "hydro-check",
        help="hold the TDGL against a direct simulation of the hydrodynamics (1D layering)",
        description="Run the granular hydrodynamics (eqs. hy1-hy4, variation along y only, "
        "in the frame of the uniform shear) from a small layering amplitude, beside the "
        "uniform TDGL with the paper's coefficients and with the coefficients the "
        "hydrodynamics implies; write a table (growth rates, cubic and quintic coefficients, "
        "blow-up against the simulated amplitude, the validity bound where `run` stops and the "
        "nonlinear departure of the growth rate, end state) and "
        "three figures into --out. See docs/hydro.md.",
    )
    check.add_argument("--e", type=float, default=0.99, help="restitution coefficient, in (0, 1]")
    check.add_argument(
        "--nu0", type=float, default=0.4, help="area fraction, in [1e-12, top of g's range)"
    )
    check.add_argument("--eps", type=float, default=0.01, help="shear rate, in [1e-6, 1]")
    check.add_argument(
        "--amplitude", type=float, default=0.01, help="initial layering amplitude |A| (TDGL units)"
    )
    check.add_argument(
        "--points",
        type=int,
        default=64,
        help="grid points of the simulation (even, >= 8; refused if its dense Jacobian would "
        "need more than half of the memory available)",
    )
    check.add_argument(
        "--q",
        type=float,
        default=None,
        help="layering wave number, in [1e-6, pi/eps) (default: the critical q_c, or q_c at "
        "nu0 = 0.4 where the mode is stable)",
    )
    check.add_argument(
        "--tau-end",
        type=float,
        default=None,
        help="final tau (default: 12 e-folding times of the growth rate)",
    )
    check.add_argument(
        "--nu-max",
        type=float,
        default=None,
        help="stop the simulation when the largest area fraction reaches this (default: the "
        "top of the radial distribution function's range, 0.7 for henderson; 0: never)",
    )
    check.add_argument(
        "--out", type=Path, default=Path("hydro_check"), help="output folder (default hydro_check)"
    )
    check.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the table and figures of an earlier check",
    )
    closure_options(check)
    check.add_argument("--no-progress", action="store_true", help="no progress bar")
    check.set_defaults(run=_hydro_check)
    return parser


def _hydro_check(args: argparse.Namespace) -> int:
    """``granular-tdgl hydro-check`` (:mod:`granular_tdgl.compare.check`)."""
    from .compare.check import main as hydro_check

    _interrupts_raise()
    return hydro_check(args)


def _sweep(args: argparse.Namespace) -> int:
    """``granular-tdgl sweep``: every point of a sweep file on Dask; one-line errors, 130 on
    Ctrl-C."""
    from pathlib import Path

    from granular_tdgl import sweep as sweeps
    from granular_tdgl.sweep_schema import load_sweep

    _interrupts_raise()

    try:
        spec = load_sweep(args.sweep)
        out = Path(args.out) if args.out is not None else default_out(args.sweep)
        table = sweeps.sweep(
            spec,
            out,
            scheduler=args.scheduler,
            workers=args.workers,
            resume=args.resume,
            overwrite=args.overwrite,
            progress=not args.no_progress,
        )
    except sweeps.SweepInterrupted as stop:
        print(f"granular-tdgl sweep: {stop}; continue with --resume", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("granular-tdgl sweep: interrupted before any point ran", file=sys.stderr)
        return 130
    except (ValueError, OSError) as err:
        print(f"granular-tdgl sweep: error: {err}", file=sys.stderr)
        return 2
    except Exception as err:  # one line, never a traceback (the table holds what finished)
        print(f"granular-tdgl sweep: unexpected {type(err).__name__}: {err}", file=sys.stderr)
        return 2
    errors = int((table["status"] == "error").sum())
    print(
        f"sweep {spec.name!r}: ran {table.attrs['ran']} of {len(table)} points "
        f"({errors} errors); wrote {out / 'sweep.csv'}"
    )
    if errors:
        print(
            f"granular-tdgl sweep: error: {errors} of {len(table)} points failed (status "
            f"'error'; the message is in the error column of {out / 'sweep.csv'})",
            file=sys.stderr,
        )
        return 2
    return 0


def default_out(sweep_file: str) -> Path:
    """The default sweep directory: ./NAME-out in the working directory (like run's
    ./granular-tdgl-out), never beside the sweep file (which may lie in the repository)."""
    return Path(f"{Path(sweep_file).stem}-out")


def _version() -> str:
    """The installed distribution's version."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("granular-tdgl")
    except PackageNotFoundError:
        return "unknown (not installed)"


def _interrupts_raise() -> None:
    """From here on SIGINT raises KeyboardInterrupt (the run saves its state and says so)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``granular-tdgl``: every failure is one line on stderr, never a traceback.

    Exit codes: 0 done, 2 refused or failed (the message says why), 130 interrupted (Ctrl-C).
    """
    command = "granular-tdgl"
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, _exit_on_interrupt) if main_thread else None
    try:
        args = build_parser().parse_args(argv)
        command = f"granular-tdgl {args.command}"
        return args.run(args)
    except KeyboardInterrupt:
        print(f"{command}: interrupted (Ctrl-C)", file=sys.stderr)
        return 130
    except (ValueError, TypeError, OSError, MemoryError) as err:
        if os.environ.get("GRANULAR_TDGL_DEBUG"):
            raise
        print(f"{command}: error: {_one_line(err)}", file=sys.stderr)
        return 2
    except Exception as err:
        if os.environ.get("GRANULAR_TDGL_DEBUG"):
            raise
        print(
            f"{command}: internal error ({type(err).__name__}): {_one_line(err)} — please report "
            "it, with the traceback from GRANULAR_TDGL_DEBUG=1",
            file=sys.stderr,
        )
        return 2
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)


def _one_line(err: BaseException) -> str:
    """An exception as one line (OSError: its file and reason)."""
    if isinstance(err, OSError) and err.strerror:
        where = f" ({err.filename})" if err.filename else ""
        return f"{err.strerror}{where}"
    text = " ".join(str(err).split())
    return text or type(err).__name__


if __name__ == "__main__":
    sys.exit(main())
