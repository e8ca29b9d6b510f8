"""The ``granular-tdgl`` console entry point.

SIGINT during start-up (the imports of numpy, scipy, py-pde, numba take about a second) exits
at once with code 130 and one line: nothing has been written yet, and a KeyboardInterrupt
raised inside the import machinery could otherwise be swallowed or end in a traceback. Once
a command is ready to work, :func:`granular_tdgl.cli._interrupts_raise` restores Python's
KeyboardInterrupt, so that a run saves its state and says so.
"""

from __future__ import annotations

import os
import signal
import sys


def _exit_on_interrupt(signum: int, frame: object) -> None:
    os.write(2, b"granular-tdgl: interrupted (Ctrl-C)\n")
    os._exit(130)


def main() -> int:
    """Install the start-up SIGINT handler, then run the command line."""
    signal.signal(signal.SIGINT, _exit_on_interrupt)
    from .cli import main as cli_main

    return cli_main()


if __name__ == "__main__":
    sys.exit(main())
