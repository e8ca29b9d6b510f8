"""The start of the ``granular-tdgl`` command: its clock, and Ctrl-C while it starts.

The clock starts when this module is imported, first of all (the run reports its start-up
time). SIGINT during start-up (the imports of numpy, scipy, py-pde, numba take about a second)
exits at once with code 130 and one line (:func:`exit_on_interrupt`): nothing has been written
yet, and a KeyboardInterrupt raised inside the import machinery could otherwise be swallowed or
end in a traceback. Once a command is ready to work, :func:`interrupts_raise` restores Python's
KeyboardInterrupt, so that a run saves its state and says so.
"""

from __future__ import annotations

import time

STARTED = time.perf_counter()
"""When the command started (:func:`time.perf_counter`)."""

import os  # noqa: E402 - the clock starts first
import signal  # noqa: E402
import threading  # noqa: E402


def exit_on_interrupt(signum: int, frame: object) -> None:
    """The SIGINT handler of the start-up: one line on stderr, exit code 130, at once."""
    os.write(2, b"granular-tdgl: interrupted (Ctrl-C)\n")
    os._exit(130)


def interrupts_raise() -> None:
    """From here on SIGINT raises KeyboardInterrupt (the run saves its state and says so)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)
