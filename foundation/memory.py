"""The memory guard of every solver: a size whose memory need exceeds the limit is refused
before anything is allocated."""

from __future__ import annotations

import os

from .checks import real_scalar

MEMORY_FRACTION = 0.5
"""The default memory limit of every size check: this fraction of the memory available now."""


def available_memory() -> int:
    """Bytes of memory free now (``SC_AVPHYS_PAGES × SC_PAGE_SIZE``): the base of every
    memory limit (scenes, bifurcation sweeps, run sweeps, the hydrodynamic solvers)."""
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def memory_limit(max_memory: float | None = None) -> float:
    """The bytes a computation may hold: ``max_memory`` if given (> 0), else
    :data:`MEMORY_FRACTION` of :func:`available_memory`."""
    if max_memory is None:
        return MEMORY_FRACTION * available_memory()
    return real_scalar("max_memory", max_memory, positive=True)


def check_memory(
    name: str,
    count: int,
    needed: float,
    limit: float | None = None,
    advice: str = "ask for fewer points",
) -> None:
    """Refuse a size whose memory need exceeds a limit, before any of it is allocated.

    Every solver estimates what a size costs it (e.g.
    :func:`hydro.layering_discretisation.dense_memory`) and calls this with the argument that
    sets the size, so that the refusal names it.

    Args:
        name: what sets the size (an option or argument), for the message.
        count: the size asked for.
        needed: the estimated bytes that size needs.
        limit: the bytes allowed (default :func:`memory_limit`).
        advice: what to do instead, the end of the message.

    Raises:
        ValueError: naming ``name``, ``count``, the estimate and the limit (in MiB).
    """
    limit = memory_limit() if limit is None else limit
    if needed > limit:
        msg = (
            f"{name} = {count}: needs about {_mib(needed)}, more than the limit of "
            f"{_mib(limit)}; {advice}"
        )
        raise ValueError(msg)


def _mib(value: float) -> str:
    """Bytes as MiB, with thousands separators (in powers of ten beyond 10⁹ MiB)."""
    mib = value / 2**20
    return f"{mib:,.0f} MiB" if mib < 1e9 else f"{mib:.3g} MiB"
