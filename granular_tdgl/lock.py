"""One writer per output directory: an exclusive lock held for the whole run.

``with output_lock(directory):`` makes the directory (:func:`prepare_directory`: one clear
sentence if it cannot be a directory) and takes ``DIRECTORY/.granular-tdgl.lock`` with
``fcntl.flock``
(released by the kernel when the process ends, even by ``kill -9``: no stale locks) and writes
the holder's PID, host and command into it. A second process fails at once with
:class:`OutputLockedError` naming the holder; it never waits and never touches the directory.

On release the holder empties the file and removes it while it still holds the lock, so that
a finished run leaves no lock file behind. A process that took the lock of a file removed in
between (it opened the file before the removal) sees that the path no longer names its file
and takes the lock again on the new one, so that two processes never hold the directory. A
file left by a process that was killed stays (with its line) and is reused.
"""

from __future__ import annotations

import fcntl
import os
import socket
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

LOCKFILE = ".granular-tdgl.lock"


class OutputLockedError(ValueError):
    """Another process writes into the output directory."""


class OutputDirectoryError(ValueError):
    """The output directory is a file, lies under one, cannot be made or is not writable."""


def prepare_directory(directory: Path) -> None:
    """Make ``directory`` (and its parents) if missing and check that it is writable.

    The one owner of these messages, for every command that writes into ``--out`` (``run``,
    ``sweep``, ``hydro-check``, ``bifurcation``).

    Raises:
        OutputDirectoryError: one sentence naming the directory and what is wrong.
    """
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        msg = (
            f"output directory {str(directory)!r} is a file, not a directory: choose another --out"
        )
        raise OutputDirectoryError(msg) from None
    except NotADirectoryError:
        msg = f"output directory {str(directory)!r} lies under a file, not a directory"
        raise OutputDirectoryError(msg) from None
    except OSError as err:
        msg = f"output directory {str(directory)!r} cannot be created: {err.strerror or err}"
        raise OutputDirectoryError(msg) from None
    if not os.access(directory, os.W_OK | os.X_OK):
        msg = f"output directory {str(directory)!r} is not writable: choose another --out"
        raise OutputDirectoryError(msg)


@contextmanager
def output_lock(directory: Path) -> Iterator[None]:
    """Hold the exclusive lock of ``directory`` (created if missing) while the block runs.

    Args:
        directory: the output directory.

    Raises:
        OutputDirectoryError: the directory cannot be made or written (:func:`prepare_directory`).
        OutputLockedError: another process holds the lock (its PID and command are named).
    """
    directory = Path(directory)
    prepare_directory(directory)
    path = directory / LOCKFILE
    fd = _locked(path, directory)
    try:
        os.ftruncate(fd, 0)
        command = " ".join(sys.argv) or "python"
        os.pwrite(fd, f"pid {os.getpid()} on {socket.gethostname()}: {command}\n".encode(), 0)
        try:
            yield
        finally:
            os.ftruncate(fd, 0)
            if _names(path, fd):
                path.unlink()  # still locked: nobody can hold this file now
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def _names(path: Path, fd: int) -> bool:
    """Whether ``path`` is the file open as ``fd`` (not removed, not replaced)."""
    try:
        return os.path.samestat(os.stat(path), os.fstat(fd))
    except FileNotFoundError:
        return False


def _locked(path: Path, directory: Path) -> int:
    """A descriptor of the lock file at ``path``, exclusively locked (opened again while the
    holder that removed it had it open, :func:`output_lock`'s docstring)."""
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 4096, 0).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            msg = (
                f"{str(directory)!r} is in use by another granular-tdgl process ({holder}); "
                "wait for it to finish or choose another output directory"
            )
            raise OutputLockedError(msg) from None
        except BaseException:
            os.close(fd)
            raise
        if _names(path, fd):
            return fd
        os.close(fd)  # the previous holder removed this file: lock the new one
