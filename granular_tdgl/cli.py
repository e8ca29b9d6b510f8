"""granular-tdgl: the weakly nonlinear theory of sheared granular flow (Saitoh & Hayakawa
2011), its TDGL amplitude equations, and runs of them.

The parser is built from the command modules of :mod:`granular_tdgl.commands`; each command
imports only what it needs: ``coefficients`` touches neither py-pde nor numba;
``bifurcation`` needs only the coefficients and the analysis layer (matplotlib, no py-pde);
``run`` runs a scene (docs/scenes.md). Every error ends in one line on stderr and exit code 2
(130 for Ctrl-C); no traceback reaches the user unless GRANULAR_TDGL_DEBUG=1 is set. An old
spelling of an option or value works and prints one line, ``granular-tdgl: notice: …``.
"""

from __future__ import annotations

from .startup import exit_on_interrupt  # first: the clock starts with its import

# isort: split
import argparse
import os
import signal
import sys
import threading
import warnings
from collections.abc import Sequence

from foundation.renames import RenamedWarning, one_line_notices

from .commands import bifurcation, coefficients, hydro_check, particles, run, sweep
from .commands.extras import missing_extra

COMMANDS = (coefficients, bifurcation, run, sweep, hydro_check, particles)
"""The command modules, in the order of the help."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``granular-tdgl``."""
    parser = argparse.ArgumentParser(
        prog="granular-tdgl",
        description="The weakly nonlinear theory of sheared granular flow (Saitoh & Hayakawa "
        "2011): coefficients, bifurcation diagrams and runs of the TDGL amplitude equations.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.add_parser(subparsers)
    return parser


def _version() -> str:
    """The installed distribution's version."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("granular-tdgl")
    except PackageNotFoundError:
        return "unknown (not installed)"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``granular-tdgl``: every failure is one line on stderr, never a traceback.

    Exit codes: 0 done, 2 refused or failed (the message says why), 130 interrupted (Ctrl-C).
    """
    command = "granular-tdgl"
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, exit_on_interrupt) if main_thread else None
    try:
        args = build_parser().parse_args(argv)
        command = f"granular-tdgl {args.command}"
        with warnings.catch_warnings():
            warnings.simplefilter("always", RenamedWarning)  # every run names its old spellings
            with one_line_notices("granular-tdgl"):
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
        missing = missing_extra(err)
        if missing:
            print(f"{command}: error: {missing}", file=sys.stderr)
            return 2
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
