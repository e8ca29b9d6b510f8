"""The ranges of ``granular-tdgl bifurcation`` (both models): one syntax, one meaning.

A value is a number or ``START:STOP[:COUNT]``: COUNT evenly spaced values from START to STOP,
both ends included (default :data:`COUNT`), at which the TDGL is evaluated. With
``--model tdgl`` they are the points of the sweep; with ``--model hydro`` they are the points
of the uniform state and of the TDGL branches, while the hydrodynamic branches are followed by
continuation with steps of their own, whatever COUNT is. A negative START needs the ``=``
form (``--sigma=-0.5:0.5:201``), else it reads as an option.
"""

from __future__ import annotations

from dataclasses import dataclass

COUNT = 61
"""The number of values of a range without COUNT."""
HELP = (
    "A range is START:STOP:COUNT, or START:STOP for COUNT = 61: COUNT evenly spaced values, "
    "both ends included, at which the TDGL is evaluated (--model hydro: the points of the "
    "uniform state and of the TDGL curves; the hydrodynamic branches are continued with steps "
    "of their own). A negative START needs the = form, e.g. --sigma=-0.5:0.5:201."
)
"""What ``--help`` says of the ranges."""


@dataclass(frozen=True)
class Range:
    """``START:STOP:COUNT`` read: start < stop, count ≥ 2."""

    start: float
    stop: float
    count: int


def count_text(text: str) -> str | None:
    """The COUNT of a range as written (None without one), for checks made before parsing."""
    parts = text.split(":")
    return parts[2].strip() if len(parts) == 3 else None


def parse(name: str, text: str, example: str, number: str = "0.5") -> float | Range:
    """A number or a :class:`Range`; ValueError naming ``--name`` and the text.

    Args:
        name: the option without its dashes.
        text: what was given.
        example: a valid range of this option, for the messages (``"0.35:0.6:20"``).
        number: a valid number of this option, for the messages.
    """
    parts = text.split(":")
    if len(parts) > 3:
        msg = f"--{name} {text!r}: give a number or START:STOP[:COUNT], e.g. --{name} {example}"
        raise ValueError(msg)
    try:
        numbers = [float(p) for p in parts[:2]]
    except ValueError:
        what = (
            f"START and STOP must be numbers, e.g. --{name} {example}"
            if len(parts) > 1
            else f"not a number: give a number, e.g. --{name} {number}"
        )
        msg = f"--{name} {text!r}: {what}"
        raise ValueError(msg) from None
    if len(parts) == 1:
        return numbers[0]
    count = COUNT
    if len(parts) == 3:
        try:
            count = int(parts[2])
        except ValueError:
            count = 0
        if count < 2:
            msg = f"--{name} {text!r}: COUNT must be an integer >= 2, got {parts[2]!r}"
            raise ValueError(msg)
    if not numbers[0] < numbers[1]:
        msg = f"--{name} {text!r}: START must be < STOP"
        raise ValueError(msg)
    return Range(numbers[0], numbers[1], count)


def values(value: float | Range) -> list[float]:
    """The numbers of a parsed value (START and STOP of a range), for range checks."""
    return [value.start, value.stop] if isinstance(value, Range) else [value]
