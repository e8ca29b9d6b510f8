r"""The layering instability in grains: a sheared column, tall along the gradient.

:class:`ShearedColumn` is a :class:`~particles.shear.UniformShear` run in a box of width L_x
(along the flow) and height L_y (along the gradient, several critical wavelengths of the
layering instability), started uniform. The hydrodynamics' layering mode is x-independent
(eq:hy1–eq:hy4 with ∂x = 0, :mod:`hydro.dns`), and so is what this run watches: after each
block it samples the density's Fourier amplitudes along y,

    n_m = (1/N) Σ_j exp(−2πi m y_j / L_y),   m = 1 … M,

the amplitude of δν/ν0 in ν(y) = ν0[1 + Σ_m (n_m e^{2πimy/L_y} + c.c.)] (order N^{−1/2} in a
uniform state, |n_m|² growing as e^{2σ_m γ} where the mode k_m = 2πm/L_y is unstable, γ the
strain), and the area-fraction profile ν(y) in layers, from which a band's ν_max, ν_min and
width are read (:func:`band_shape`). Positions are those of the disks' centres, so the profile
is that of the centres' number density times the disk area.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from foundation.checks import integer_at_least, real_scalar

from .shear import UniformShear, layer_mean

MODES = 8
"""Fourier modes n_1 … n_M of the density along y sampled after each block."""
LAYERS = 120
"""Layers of the area-fraction profile ν(y)."""


@dataclass(frozen=True)
class ColumnSample:
    """The column at the end of one block.

    Attributes:
        strain: γ̇t at the end of the block.
        temperature: the block's mean T* = T/(m γ̇² d²) (over the whole column).
        modes: n_1 … n_M (complex, module docstring).
        profile: ν in :data:`LAYERS` layers of equal height from the bottom of the box.
        flow: the mean u_x − γ̇(y − y_lo) in those layers, in γ̇d (the departure from the
            imposed shear; zero in uniform shear).
    """

    strain: float
    temperature: float
    modes: np.ndarray
    profile: np.ndarray
    flow: np.ndarray


class ShearedColumn:
    """Frictionless inelastic disks in a tall Lees–Edwards column (module docstring).

    Args:
        e: normal restitution, 0 < e ≤ 1.
        nu0: mean area fraction, 0 < ν0 ≤ 0.72.
        height: L_y in d, the box along the velocity gradient (≥ 10).
        width: L_x in d, the box along the flow (≥ 4).
        seed: seeds the initial positions and velocities.
        stiffness: k_n d²/T_s (:mod:`particles.contact`).
        block_strain: the strain between two samples (> 0).
        modes: M, the Fourier modes sampled (≥ 1).
        layers: the layers of the profile (≥ 2).
        threads: OpenMP threads of LAMMPS.

    The number of disks is N = round(4ν0 L_x L_y/π); the box is then resized to hold them at
    ν0 exactly, with the given aspect L_y/L_x.
    """

    def __init__(
        self,
        e: float,
        nu0: float,
        *,
        height: float,
        width: float = 10.0,
        seed: int = 0,
        stiffness: float = 1e5,
        block_strain: float = 5.0,
        modes: int = MODES,
        layers: int = LAYERS,
        threads: int = 1,
    ) -> None:
        height = real_scalar("height", height, positive=True)
        width = real_scalar("width", width, positive=True)
        if height < 10.0:
            msg = f"height = {height:g}: at least 10 particle diameters"
            raise ValueError(msg)
        if width < 4.0:
            msg = f"width = {width:g}: at least 4 particle diameters"
            raise ValueError(msg)
        self.modes = integer_at_least("modes", modes, 1)
        self.layers = integer_at_least("layers", layers, 2)
        nu0 = real_scalar("nu0", nu0, positive=True)
        particles = max(16, round(4.0 * nu0 * width * height / math.pi))
        self.shear = UniformShear(
            e,
            nu0,
            particles=particles,
            seed=seed,
            stiffness=stiffness,
            aspect=height / width,
            block_strain=block_strain,
            threads=threads,
        )

    @property
    def height(self) -> float:
        """L_y of the box holding the N disks at ν0."""
        return self.shear.ly

    @property
    def width(self) -> float:
        """L_x of the box."""
        return self.shear.lx

    @property
    def particles(self) -> int:
        """N."""
        return self.shear.particles

    def wavelengths(self) -> np.ndarray:
        """λ_m = L_y/m of the sampled modes, in d."""
        return self.height / np.arange(1, self.modes + 1)

    def samples(self, strain: float) -> Iterator[ColumnSample]:
        """Run on to a total strain of ``strain``, yielding each block's sample as it ends;
        a later call continues the same run."""
        for block in self.shear.blocks(strain):
            yield self.sample(block.strain, block.temperature)

    def sample(self, strain: float, temperature: float) -> ColumnSample:
        """The column's density modes and profile now (the run must have started)."""
        sy = self.shear.fractional_positions()[:, 1]
        m = np.arange(1, self.modes + 1)[:, None]
        counts = np.bincount(
            np.minimum((sy * self.layers).astype(int), self.layers - 1), minlength=self.layers
        )
        return ColumnSample(
            strain=strain,
            temperature=temperature,
            modes=np.exp(-2j * np.pi * m * sy).mean(axis=1),
            profile=counts * (math.pi / 4.0) / (self.width * self.height / self.layers),
            flow=layer_mean(sy, self.shear.peculiar_velocities()[:, 0], self.layers),
        )

    def close(self) -> None:
        """End the LAMMPS instance."""
        self.shear.close()


@dataclass(frozen=True)
class BandShape:
    """A dense band in a profile ν(y).

    Attributes:
        nu_max, nu_min: the largest and smallest ν of the profile smoothed over
            ``smoothing`` layers (the layers' counting noise removed).
        width: the height over which ν > (ν_max + ν_min)/2, in d.
        centre: the band's centre (the circular mean of y weighted by ν − ν0), in d.
    """

    nu_max: float
    nu_min: float
    width: float
    centre: float


def band_shape(profile: np.ndarray, height: float, smoothing: int = 3) -> BandShape:
    """ν_max, ν_min, width and centre of the band in ``profile`` (periodic layers of
    height/len(profile)), smoothed by a running mean over ``smoothing`` layers."""
    profile = np.asarray(profile, dtype=float)
    smoothing = integer_at_least("smoothing", smoothing, 1)
    kernel = np.ones(smoothing) / smoothing
    wrapped = np.concatenate((profile[-smoothing:], profile, profile[:smoothing]))
    smooth = np.convolve(wrapped, kernel, mode="same")[smoothing:-smoothing]
    dy = height / profile.size
    y = (np.arange(profile.size) + 0.5) * dy
    nu_max, nu_min = float(smooth.max()), float(smooth.min())
    width = float(np.count_nonzero(smooth > 0.5 * (nu_max + nu_min)) * dy)
    phase = np.angle(np.sum((profile - profile.mean()) * np.exp(2j * np.pi * y / height)))
    return BandShape(nu_max, nu_min, width, float(phase % (2 * np.pi) * height / (2 * np.pi)))
