"""Old spellings that still work: one owner for the one-line notice that names the new one.

A renamed keyword, scene key, command-line option or value keeps working for now. Its use
calls :func:`renamed`, which issues a :class:`RenamedWarning` (a :class:`FutureWarning`) whose
message is one line: ``'model.method' is now 'model.route'``. The command line shows it as
``granular-tdgl: notice: …`` (:func:`one_line_notices`), a library user sees Python's warning.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Iterator
from contextlib import contextmanager


class RenamedWarning(FutureWarning):
    """An old name was used; the message names the new spelling."""


def renamed(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Say once per call site that ``old`` is now spelled ``new``.

    Args:
        old: the old spelling, as the user wrote it (e.g. ``"model.method"``).
        new: the new spelling (e.g. ``"model.route"``).
        stacklevel: passed to :func:`warnings.warn` (the default points at the caller's caller).
    """
    warnings.warn(f"{old!r} is now {new!r}", RenamedWarning, stacklevel=stacklevel)


@contextmanager
def one_line_notices(program: str) -> Iterator[None]:
    """Within the block, a :class:`RenamedWarning` prints ``PROGRAM: notice: …`` to stderr."""
    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        if issubclass(category, RenamedWarning):
            print(f"{program}: notice: {message}", file=sys.stderr)
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = shown
