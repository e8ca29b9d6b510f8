r"""Frictionless Hookean contacts whose normal restitution is a given e.

LAMMPS's ``pair gran/hooke`` pushes two overlapping disks apart with k_n δ − m_eff γ_n v_n
(overlap δ, normal approach speed v_n, m_eff = m/2 for equal masses). The overlap of a binary
collision is then a damped oscillator, δ'' + γ_n δ' + ω0² δ = 0 with ω0² = k_n/m_eff; it ends
after half a period of ω_d = (ω0² − γ_n²/4)^{1/2}, the contact time t_c = π/ω_d, with the
normal speed reduced by

    e = exp(−γ_n t_c / 2) = exp(−π γ_n / (2 ω_d)),

so that, with a = −ln(e)/π, ω_d = ω0/(1 + a²)^{1/2} and γ_n = 2aω_d (:func:`damping`).

Integrated with a time step t_c/:data:`STEPS_PER_CONTACT`, a collision does not quite give that
e: the dashpot's force jumps by m_eff γ_n v_n where the contact starts and ends, so the e of one
collision depends on where these fall between two steps, by up to ±γ_n Δt (±1 % at e = 0.7).
A gas samples those phases uniformly. :meth:`HookeanContact.for_restitution` therefore sets
γ_n so that the mean e over :data:`PHASES` evenly spaced impact phases of binary collisions
integrated by LAMMPS itself, at the run's time step, is the requested e (Brent's method from the
closed form); the collision is linear, so this holds at every impact speed
(tests/particles/test_contact.py measures it at other speeds and phases).

The hard-disk limit is reached when the overlaps are small: the stiffness is given as
k_n d²/T_s, the spring energy at an overlap of one diameter over the temperature scale T_s of
the run (:mod:`particles.shear`), so that δ/d ~ (T_s/(k_n d²))^{1/2} whatever the point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from foundation.checks import check_range, real_scalar

from .engine import lammps_instance

STEPS_PER_CONTACT = 25
"""Time steps per contact time t_c."""
PHASES = 32
"""Impact phases (fractions of a time step) over which the restitution is averaged."""
GAP = 0.2
"""The distance between two disks before a test collision, in d."""


def damping(e: float, k_n: float, mass: float = 1.0) -> tuple[float, float]:
    """(γ_n, t_c) of the closed form for restitution e (module docstring)."""
    a = -math.log(e) / math.pi
    omega_d = math.sqrt(2.0 * k_n / mass) / math.sqrt(1.0 + a * a)
    return 2.0 * a * omega_d, math.pi / omega_d


@dataclass(frozen=True)
class HookeanContact:
    """Spring and dashpot of a frictionless contact between disks of mass ``mass``.

    Args:
        e: the normal restitution coefficient the contact stands for, 0 < e ≤ 1.
        k_n: spring constant (force per overlap), > 0.
        gamma_n: the dashpot's damping rate, ≥ 0 (:func:`damping` gives the closed form;
            :meth:`for_restitution` the one whose integrated collisions give e).
        time_step: the integration time step, > 0.
        mass: the mass of one disk (both equal), > 0.
    """

    e: float
    k_n: float
    gamma_n: float
    time_step: float
    mass: float = 1.0

    def __post_init__(self) -> None:
        check_range("e", self.e, 0.0, 1.0, closed_high=True)
        real_scalar("k_n", self.k_n, positive=True)
        check_range("gamma_n", self.gamma_n, 0.0, math.inf, closed_low=True)
        real_scalar("time_step", self.time_step, positive=True)
        real_scalar("mass", self.mass, positive=True)

    @classmethod
    def closed_form(cls, e: float, k_n: float, mass: float = 1.0) -> HookeanContact:
        """γ_n of the continuous-time collision, time step t_c/:data:`STEPS_PER_CONTACT`."""
        check_range("e", e, 0.0, 1.0, closed_high=True)
        real_scalar("k_n", k_n, positive=True)
        gamma_n, t_c = damping(e, k_n, mass)
        return cls(e, k_n, gamma_n, t_c / STEPS_PER_CONTACT, mass)

    @classmethod
    def for_restitution(cls, e: float, k_n: float, mass: float = 1.0) -> HookeanContact:
        """The contact whose integrated binary collisions have mean restitution e."""
        start = cls.closed_form(e, k_n, mass)
        if e == 1.0:
            return start

        def excess(gamma_n: float) -> float:
            trial = cls(e, k_n, gamma_n, start.time_step, mass)
            return float(np.mean(restitutions(trial, np.arange(PHASES) / PHASES))) - e

        gamma_n = brentq(excess, 0.8 * start.gamma_n, 1.25 * start.gamma_n, xtol=1e-9)
        return cls(e, k_n, gamma_n, start.time_step, mass)

    @property
    def contact_time(self) -> float:
        """t_c = π/ω_d, ω_d² = 2k_n/m − γ_n²/4."""
        return math.pi / math.sqrt(2.0 * self.k_n / self.mass - 0.25 * self.gamma_n**2)

    def pair_style(self) -> str:
        """The LAMMPS ``pair_style`` line: normal spring and dashpot, no tangential force."""
        return f"pair_style gran/hooke {self.k_n!r} 0.0 {self.gamma_n!r} 0.0 0.0 0"


def restitutions(contact: HookeanContact, phases: np.ndarray, speed: float = 1.0) -> np.ndarray:
    """The restitution of head-on binary collisions integrated by LAMMPS, one pair per impact
    phase (the fraction of a time step at which the disks first touch), all in one run."""
    phases = np.asarray(phases, dtype=float)
    count, spacing = phases.size, 4.0
    lmp = lammps_instance()
    lmp.commands_string(
        "dimension 2\nunits lj\natom_style sphere\nboundary p p p\n"
        f"region box block 0 10 0 {spacing * count!r} -0.5 0.5\ncreate_box 1 box\n"
    )
    step = 2.0 * speed * contact.time_step
    gaps = GAP + phases * step
    y = spacing * (np.arange(count) + 0.5)
    x = np.zeros((2 * count, 3))
    x[0::2, 0], x[1::2, 0] = 4.0, 5.0 + gaps
    x[0::2, 1] = x[1::2, 1] = y
    lmp.create_atoms(2 * count, None, [1] * (2 * count), x.ravel().tolist())
    lmp.commands_string(
        f"set atom * diameter 1.0\nset atom * mass {contact.mass!r}\nvelocity all set 0 0 0\n"
        f"{contact.pair_style()}\npair_coeff * *\nneighbor 0.3 bin\ncomm_modify vel yes\n"
        "fix 1 all nve/sphere disc\nfix 2 all enforce2d\n"
        f"timestep {contact.time_step!r}\n"
    )
    ids = np.asarray(lmp.numpy.extract_atom("id")[: 2 * count])
    v = lmp.numpy.extract_atom("v")
    v[:, 0] = np.where(ids % 2 == 1, speed, -speed)  # ids 1, 3, … on the left
    steps = math.ceil(
        (gaps.max() / (2.0 * speed) + 2.0 * contact.contact_time) / contact.time_step
    )
    lmp.command(f"run {steps}")
    ids = np.asarray(lmp.numpy.extract_atom("id")[: 2 * count])
    vx = np.asarray(lmp.numpy.extract_atom("v")[: 2 * count, 0])[np.argsort(ids)]
    lmp.close()
    return (vx[1::2] - vx[0::2]) / (2.0 * speed)
