"""The measured uniform shear state: T, p, −P_xy and g(d⁺) with error bars, or why not.

A run's blocks (:class:`~particles.shear.ShearBlock`) are cut where the temperature became
stationary (:func:`~particles.sampling.equilibrated`), and each quantity is block-averaged
(:func:`~particles.sampling.block_mean`). The averages mean something only if the state is
uniform shear: :func:`measure` flags a state whose density has a Fourier mode along x or y
above :data:`MODE_LIMIT` (a cluster or a band) or whose mean velocity profile departs from
the imposed one, averaged over the stationary blocks, by more than :data:`FLOW_LIMIT` of the
temperature (the departure counts as heat in ``compute temp/deform``); a flagged state is
reported, never averaged into a table as if it were uniform.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .sampling import Estimate, block_mean, equilibrated
from .shear import ShearBlock

MODE_LIMIT = 20.0
"""Largest z_k = |Σ exp(ik·r)|²/N of a uniform state (order one for a uniform fluid, N·c²
for a density contrast c: 20 is a contrast of 10 % among 2000 disks)."""
FLOW_LIMIT = 0.05
"""Largest kinetic energy of the mean flow's departure from uniform shear, per disk, as a
fraction of T."""
MIN_STATIONARY = 16
"""The fewest stationary blocks a measurement rests on."""


@dataclass(frozen=True)
class Measurement:
    """A uniform shear state measured in grains (units of m γ̇² d², d = 1).

    Attributes:
        e, nu0, particles, seed: the run.
        strain: the total strain run.
        start_strain: where the stationary part begins.
        temperature, pressure, shear_stress, g_contact: means with standard errors of T*,
            p = (P_xx + P_yy)/2, −P_xy and g(d⁺).
        uniform: whether the state is uniform shear (module docstring).
        verdict: one line: "uniform", or what is not.
    """

    e: float
    nu0: float
    particles: int
    seed: int
    strain: float
    start_strain: float
    temperature: Estimate
    pressure: Estimate
    shear_stress: Estimate
    g_contact: Estimate
    uniform: bool
    verdict: str


def measure(
    blocks: list[ShearBlock], *, e: float, nu0: float, particles: int, seed: int
) -> Measurement:
    """The stationary means of ``blocks`` and whether they describe uniform shear."""
    if not blocks:
        msg = "blocks: none were run"
        raise ValueError(msg)
    t = np.array([b.temperature for b in blocks])
    cut = equilibrated(t)
    rest = blocks[cut:]
    if len(rest) < MIN_STATIONARY:
        msg = (
            f"strain = {blocks[-1].strain:g}: only {len(rest)} stationary blocks "
            f"(at least {MIN_STATIONARY}); run longer"
        )
        raise ValueError(msg)
    temperature = block_mean(t[cut:])
    modes = np.mean([b.uniformity.density_modes for b in rest], axis=0)
    profile = np.mean([b.uniformity.velocity_profile for b in rest], axis=0)
    flow = 0.5 * np.mean(profile**2)
    worst = np.unravel_index(np.argmax(modes), modes.shape)
    problems = []
    if modes[worst] > MODE_LIMIT:
        axis = "xy"[worst[0]]
        problems.append(
            f"clustered: density mode {worst[1] + 1} along {axis} has z = {modes[worst]:.3g} "
            f"> {MODE_LIMIT:g}"
        )
    if flow > FLOW_LIMIT * temperature.mean:
        problems.append(
            f"sheared unevenly: the mean flow's departure carries {flow / temperature.mean:.1%} "
            f"of T (> {FLOW_LIMIT:.0%})"
        )
    return Measurement(
        e=e,
        nu0=nu0,
        particles=particles,
        seed=seed,
        strain=blocks[-1].strain,
        start_strain=blocks[cut - 1].strain if cut else 0.0,
        temperature=temperature,
        pressure=block_mean(np.array([0.5 * (b.p_xx + b.p_yy) for b in rest])),
        shear_stress=block_mean(np.array([-b.p_xy for b in rest])),
        g_contact=block_mean(np.array([b.g_contact for b in rest])),
        uniform=not problems,
        verdict="uniform" if not problems else "; ".join(problems),
    )
