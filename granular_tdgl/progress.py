"""The progress bar of ``run``: τ on stderr, saying when it compiles and why it stopped early.

* The solver's numba kernels are compiled on their first use and cached on disk
  (:mod:`tdgl.core.kernels`): the first run after an install spends seconds compiling in its
  first steps. Numba announces each compilation (its event API, ``numba:compile``); while one
  runs the bar's description says so, and the time it takes is left out of the bar's elapsed
  time and rate, so that the estimate of the remaining time is that of the stepping (it was
  14 min for a 3 s run). The compile time is shown in the postfix instead.
* A run that ends early (at the validity bound of the weakly nonlinear expansion, or a
  blow-up) ends its bar full, at the τ where it stopped, with the reason as its description:
  not at 35 % of a span it was never meant to finish.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

from numba.core import event
from tqdm import tqdm

COMPILING = "compiling numba kernels (first run only; cached on disk)"
"""The bar's description while numba compiles."""


def run_bar(
    name: str, start: float, end: float, now: float, enabled: bool, file: TextIO | None = None
) -> tqdm:
    """The bar of a run from τ = ``start`` to ``end``, at ``now`` (a resumed run), on
    ``file`` (default stderr)."""
    return tqdm(
        total=end - start,
        file=file,
        initial=now - start,
        unit="τ",
        disable=not enabled,
        desc=name,
        bar_format="{l_bar}{bar}| τ {n:.4g}/{total:.4g} [{elapsed}<{remaining}{postfix}]",
    )


class _CompileListener(event.Listener):
    """Numba's compile events on the bar (module docstring); nested compilations count once."""

    def __init__(self, bar: tqdm, name: str) -> None:
        self.bar, self.name = bar, name
        self.depth, self.began, self.seconds, self.showing = 0, 0.0, 0.0, False

    def on_start(self, _event: event.Event) -> None:
        if self.depth == 0:
            self.began = time.perf_counter()
            if not self.showing:
                self.bar.set_description(f"{self.name}: {COMPILING}")
                self.showing = True
        self.depth += 1

    def on_end(self, _event: event.Event) -> None:
        self.depth -= 1
        if self.depth == 0:
            spent = time.perf_counter() - self.began
            self.seconds += spent
            if not self.bar.disable:  # tqdm's own unpause(), for this span only
                self.bar.start_t += spent
                self.bar.last_print_t += spent

    def settle(self) -> None:
        """After a bar update: the plain description again, the compile time in the postfix."""
        if self.showing and self.depth == 0:
            self.showing = False
            self.bar.set_description(self.name, refresh=False)
            self.bar.set_postfix_str(f"compiled in {self.seconds:.1f} s")


@contextmanager
def compile_status(bar: tqdm, name: str) -> Iterator[_CompileListener]:
    """Within the block, numba's compilations show on ``bar`` (described ``name``); call
    ``settle()`` on the yielded listener after each update of the bar."""
    listener = _CompileListener(bar, name)
    with event.install_listener("numba:compile", listener):
        yield listener


def stopped(bar: tqdm, name: str, why: str) -> None:
    """End the bar full at the τ where the run stopped early, described ``name: why``."""
    bar.total = bar.n
    bar.set_description(f"{name}: {why}")
