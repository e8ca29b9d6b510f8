"""The ``granular-tdgl`` console entry point.

It installs the start-up SIGINT handler (:func:`granular_tdgl.startup.exit_on_interrupt`)
before the command line is even imported, then runs it (:func:`granular_tdgl.cli.main`).
"""

from __future__ import annotations

import signal
import sys

from .startup import exit_on_interrupt


def main() -> int:
    """Install the start-up SIGINT handler, then run the command line."""
    signal.signal(signal.SIGINT, exit_on_interrupt)
    from .cli import main as cli_main

    return cli_main()


if __name__ == "__main__":
    sys.exit(main())
