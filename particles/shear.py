r"""Uniform shear of frictionless inelastic disks in a Lees–Edwards box, run by LAMMPS.

:class:`UniformShear` sets up N disks of diameter d = 1 and mass m = 1 at area fraction ν0 in
a periodic box of L_x × L_y, sheared at the rate γ̇ by ``fix deform xy erate γ̇ remap v``
(Lees–Edwards: the images above and below move at ±γ̇L_y, and a disk crossing the top or
bottom has its velocity shifted by the same), with frictionless Hookean contacts of
restitution e (:mod:`particles.contact`). The run goes in blocks of a fixed strain; each block
yields its means of T, P_xx, P_yy, P_xy (``compute temp/deform`` with no degrees of freedom
removed, so T = m⟨|C|²⟩/2 per disk, and ``compute pressure`` with that temperature), the pair
correlation near contact, and the state's departure from uniformity (:class:`Uniformity`).

The shear rate of the simulation is a choice of time unit: for hard disks every quantity
scales with γ̇, and T, P are reported in m γ̇² d² (:mod:`particles.units`). The run takes
γ̇ = (T_s/m)^{1/2}/d with T_s = 1, where T_s is a temperature scale set to the prediction of
:data:`SCALE_CLOSURE` (Garzó–Dufty transport, Henderson's g): with it, the spring constant
``stiffness`` k_n d²/T_s fixes the overlaps to δ/d ~ (stiffness)^{−1/2} at every point,
and the velocities start at that temperature, near the stationary one. The prediction sets
numbers of the method only; the results do not depend on it (the hard-disk limit is tested
by changing the stiffness).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from coefficients.closure import Closure
from foundation.checks import check_range, integer_at_least, real_scalar

from .contact import HookeanContact
from .engine import lammps_instance
from .units import predict

SCALE_CLOSURE = Closure(g="henderson", transport="garzo-dufty")
"""The closure whose predicted temperature sets the run's time unit and spring constant."""
SAMPLE_EVERY = 10
"""Steps between the samples of T and P that a block averages."""
RDF_EVERY = 100
"""Steps between the samples of the pair correlation."""
RDF_BINS = 300
"""Bins of the pair correlation on [0, :data:`RDF_CUTOFF`]: width 0.004 d."""
RDF_CUTOFF = 1.2
"""Largest separation of the pair correlation, in d."""
CONTACT_FIT = 0.06
"""g(d⁺) is the quadratic fit to g(r) over d ≤ r < d + CONTACT_FIT, taken at r = d."""
PROFILE_BINS = 16
"""Layers along y of the mean velocity profile."""
MODES = 4
"""Fourier modes along x and along y of the density watched for clustering and bands."""
BLOCK_STRAIN = 0.5
"""The default strain of one block."""
LATTICE_SLACK = 1.25
"""The initial disks sit on randomly chosen sites of a triangular lattice with this many
times as many sites as disks (no overlaps at any ν0 below 0.72)."""


@dataclass(frozen=True)
class Uniformity:
    """How far a state is from uniform shear.

    Attributes:
        density_modes: z_k = |Σ_j exp(2πi(m s_x + n s_y))|²/N of the lowest modes (m, n)
            along x and along y, in the box's fractional coordinates (s_x, s_y); order one for
            a uniform state, of order N (contrast)² for a band or a cluster. Shape
            (2, :data:`MODES`): row 0 along x (n = 0), row 1 along y (m = 0).
        velocity_profile: the mean u_x − γ̇(y − y_lo) in :data:`PROFILE_BINS` layers of y,
            in γ̇ d.
    """

    density_modes: np.ndarray
    velocity_profile: np.ndarray


@dataclass(frozen=True)
class ShearBlock:
    """The means over one block of the run.

    Attributes:
        strain: the strain γ̇t at the end of the block.
        temperature: T* = T/(m γ̇² d²).
        p_xx, p_yy, p_xy: the pressure tensor per unit area, in m γ̇² (d = 1).
        g_contact: g(d⁺) from the block's pair correlation (:data:`CONTACT_FIT`).
        uniformity: the state at the end of the block (:class:`Uniformity`).
    """

    strain: float
    temperature: float
    p_xx: float
    p_yy: float
    p_xy: float
    g_contact: float
    uniformity: Uniformity


class UniformShear:
    """Frictionless inelastic disks in uniform shear (module docstring).

    Args:
        e: normal restitution coefficient, 0 < e ≤ 1.
        nu0: area fraction, 0 < ν0 ≤ 0.72.
        particles: the number of disks N (≥ 16).
        seed: seeds the initial positions and velocities.
        stiffness: the spring constant k_n d²/T_s (≥ 1e3; :mod:`particles.contact`).
        aspect: L_y/L_x, the box's height over its width (> 0).
        block_strain: the strain of one block (> 0).
        threads: OpenMP threads of LAMMPS (≥ 1).

    Raises:
        ValueError, TypeError: naming the argument, its value and the valid range.
    """

    def __init__(
        self,
        e: float,
        nu0: float,
        *,
        particles: int = 2000,
        seed: int = 0,
        stiffness: float = 1e5,
        aspect: float = 1.0,
        block_strain: float = BLOCK_STRAIN,
        threads: int = 1,
    ) -> None:
        self.e = float(check_range("e", e, 0.0, 1.0, closed_high=True))
        self.nu0 = float(check_range("nu0", nu0, 0.0, 0.72, closed_high=True))
        self.particles = integer_at_least("particles", particles, 16)
        self.seed = integer_at_least("seed", seed, 0)
        self.stiffness = float(check_range("stiffness", stiffness, 1e3, math.inf, closed_low=True))
        self.aspect = real_scalar("aspect", aspect, positive=True)
        self.block_strain = real_scalar("block_strain", block_strain, positive=True)
        self.threads = integer_at_least("threads", threads, 1)
        area = self.particles * math.pi / (4.0 * self.nu0)
        self.lx = math.sqrt(area / self.aspect)
        self.ly = self.aspect * self.lx
        scale = predict(SCALE_CLOSURE, min(self.e, 1.0 - 1e-9), min(self.nu0, 0.69)).temperature
        self.shear_rate = 1.0 / math.sqrt(scale)
        self.contact = HookeanContact.for_restitution(self.e, self.stiffness)
        steps = self.block_strain / (self.shear_rate * self.contact.time_step)
        self.steps_per_block = max(RDF_EVERY, RDF_EVERY * round(steps / RDF_EVERY))
        self.dt = self.block_strain / (self.shear_rate * self.steps_per_block)
        self._lmp = None
        self._strain = 0.0

    # --- set-up -----------------------------------------------------------------------------
    def initial_positions(self) -> np.ndarray:
        """N disk centres on randomly chosen sites of a triangular lattice (shape (N, 2))."""
        sites = LATTICE_SLACK * self.particles
        spacing = math.sqrt(2.0 * self.lx * self.ly / (math.sqrt(3.0) * sites))
        nx = max(1, int(self.lx / spacing))
        ny = max(2, int(self.ly / (spacing * math.sqrt(3.0) / 2.0)) // 2 * 2)
        if min(self.lx / nx, self.ly / ny * 2.0 / math.sqrt(3.0)) < 1.0:
            msg = f"nu0 = {self.nu0}: no overlap-free start for {self.particles} disks"
            raise ValueError(msg)
        j, i = np.divmod(np.arange(nx * ny), nx)
        lattice = np.column_stack(
            ((i + 0.5 * (j % 2) + 0.25) * self.lx / nx, (j + 0.5) * self.ly / ny)
        )
        if lattice.shape[0] < self.particles:
            msg = f"particles = {self.particles}: the lattice has only {lattice.shape[0]} sites"
            raise ValueError(msg)
        rng = np.random.default_rng(self.seed)
        return lattice[rng.choice(lattice.shape[0], self.particles, replace=False)]

    def _start(self) -> object:
        lmp = lammps_instance(self.threads)
        lmp.commands_string(
            "dimension 2\nunits lj\natom_style sphere\nboundary p p p\n"
            f"region box prism 0 {self.lx!r} 0 {self.ly!r} -0.5 0.5 0 0 0\n"
            "create_box 1 box\n"
        )
        xy = self.initial_positions()
        x = np.zeros((self.particles, 3))
        x[:, :2] = xy
        lmp.create_atoms(self.particles, None, [1] * self.particles, x.ravel().tolist())
        rate, top = self.shear_rate, self.shear_rate * self.ly
        nrepeat = self.steps_per_block // SAMPLE_EVERY
        nrdf = self.steps_per_block // RDF_EVERY
        lmp.commands_string(
            "set atom * diameter 1.0\nset atom * mass 1.0\n"
            f"velocity all create 1.0 {self.seed + 1} dist gaussian mom yes units box\n"
            f"velocity all ramp vx 0.0 {top!r} y 0.0 {self.ly!r} sum yes units box\n"
            f"{self.contact.pair_style()}\npair_coeff * *\n"
            "neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\n"
            f"comm_modify vel yes cutoff {RDF_CUTOFF + 0.4}\n"
            "fix integrate all nve/sphere disc\nfix plane all enforce2d\n"
            f"fix shear all deform 1 xy erate {rate!r} remap v flip yes\n"
            "compute tdef all temp/deform\ncompute_modify tdef extra/dof 0\n"
            "compute stress all pressure tdef\n"
            f"compute rdf all rdf {RDF_BINS} cutoff {RDF_CUTOFF}\n"
            f"fix means all ave/time {SAMPLE_EVERY} {nrepeat} {self.steps_per_block} "
            "c_tdef c_stress[1] c_stress[2] c_stress[4]\n"
            f"fix pairs all ave/time {RDF_EVERY} {nrdf} {self.steps_per_block} "
            "c_rdf[1] c_rdf[2] mode vector\n"
            f"timestep {self.dt!r}\n"
            "thermo_modify temp tdef\n"
        )
        return lmp

    # --- running ----------------------------------------------------------------------------
    def blocks(self, strain: float) -> Iterator[ShearBlock]:
        """Run on to a total strain of ``strain`` (a whole number of blocks), yielding each
        block as it ends. A later call continues the same run."""
        real_scalar("strain", strain, positive=True)
        if self._lmp is None:
            self._lmp = self._start()
        lmp = self._lmp
        count = max(0, round((strain - self._strain) / self.block_strain))
        first = int(lmp.extract_global("ntimestep"))
        span = f"start {first} stop {first + count * self.steps_per_block}"
        for block in range(count):
            # One run in pieces: a run's set-up computes forces with the ghost images across
            # the Lees–Edwards boundary still lacking their velocity shift γ̇L_y (LAMMPS
            # 2025.7), so only the first piece of a call has a set-up; start/stop keep fix
            # deform's tilt going over the pieces.
            tail = "" if block == 0 else " pre no post no"
            lmp.command(f"run {self.steps_per_block} {span}{tail}")
            self._strain += self.block_strain
            yield self._block(lmp)

    def run(
        self, strain: float, progress: Callable[[float], None] | None = None
    ) -> list[ShearBlock]:
        """All blocks up to ``strain`` (``progress(strain)`` after each)."""
        out = []
        for block in self.blocks(strain):
            out.append(block)
            if progress is not None:
                progress(block.strain)
        return out

    def close(self) -> None:
        """End the LAMMPS instance."""
        if self._lmp is not None:
            self._lmp.close()
            self._lmp = None

    def _block(self, lmp: object) -> ShearBlock:
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

        means = [lmp.extract_fix("means", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, i) for i in range(4)]
        pairs = np.array(
            [
                [lmp.extract_fix("pairs", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, i, j) for j in (0, 1)]
                for i in range(RDF_BINS)
            ]
        )
        scale = 1.0 / self.shear_rate**2
        t, pxx, pyy, pxy = (float(m) * scale for m in means)
        return ShearBlock(
            strain=self._strain,
            temperature=t,
            p_xx=pxx,
            p_yy=pyy,
            p_xy=pxy,
            g_contact=contact_value(pairs[:, 0], pairs[:, 1]),
            uniformity=self._uniformity(lmp),
        )

    def fractional_positions(self) -> np.ndarray:
        """The disks' positions in the box's fractional coordinates (s_x, s_y) ∈ [0, 1)²,
        s_y = (y − y_lo)/L_y along the gradient, s_x along the sheared cell (shape (N, 2))."""
        return self._fractional(self._running())

    def peculiar_velocities(self) -> np.ndarray:
        """The disks' velocities relative to the imposed shear, v − γ̇(y − y_lo)e_x, in units
        of γ̇d (shape (N, 2))."""
        return self._peculiar(self._running())

    def _running(self) -> object:
        if self._lmp is None:
            msg = "the run has not started: call blocks() or run() first"
            raise RuntimeError(msg)
        return self._lmp

    def _fractional(self, lmp: object) -> np.ndarray:
        x = np.array(lmp.numpy.extract_atom("x")[: self.particles, :2])
        (xlo, ylo, _), (xhi, yhi, _), tilt, _, _, _, _ = lmp.extract_box()
        sy = (x[:, 1] - ylo) / (yhi - ylo)
        sx = (x[:, 0] - xlo - tilt * sy) / (xhi - xlo)
        return np.column_stack((sx % 1.0, sy % 1.0))

    def _peculiar(self, lmp: object) -> np.ndarray:
        x = np.array(lmp.numpy.extract_atom("x")[: self.particles, :2])
        v = np.array(lmp.numpy.extract_atom("v")[: self.particles, :2])
        v[:, 0] -= self.shear_rate * (x[:, 1] - lmp.extract_box()[0][1])
        return v / self.shear_rate

    def _uniformity(self, lmp: object) -> Uniformity:
        sx, sy = self._fractional(lmp).T
        m = np.arange(1, MODES + 1)[:, None]
        n = self.particles
        modes = np.array(
            [
                np.abs(np.exp(2j * np.pi * m * sx).sum(axis=1)) ** 2 / n,
                np.abs(np.exp(2j * np.pi * m * sy).sum(axis=1)) ** 2 / n,
            ]
        )
        profile = layer_mean(sy, self._peculiar(lmp)[:, 0], PROFILE_BINS)
        return Uniformity(density_modes=modes, velocity_profile=profile)


def layer_mean(sy: np.ndarray, values: np.ndarray, layers: int) -> np.ndarray:
    """The mean of ``values`` over the disks in each of ``layers`` equal layers of the
    fractional height s_y ∈ [0, 1) (zero in an empty layer)."""
    layer = np.minimum((sy * layers).astype(int), layers - 1)
    counts = np.bincount(layer, minlength=layers)
    sums = np.bincount(layer, weights=values, minlength=layers)
    return np.divide(sums, counts, out=np.zeros(layers), where=counts > 0)


def contact_value(r: np.ndarray, g: np.ndarray) -> float:
    """g(d⁺): the quadratic fit to g(r) over bins d ≤ r < d + :data:`CONTACT_FIT` at r = d
    (bins given by their centres)."""
    width = r[1] - r[0]
    near = (r - 0.5 * width >= 1.0 - 1e-9) & (r < 1.0 + CONTACT_FIT)
    coefficients = np.polyfit(r[near] - 1.0, g[near], 2)
    return float(coefficients[-1])
