"""The sheared column: its box, its density amplitudes and profile, and the band's shape."""

from __future__ import annotations

import math

import numpy as np
import pytest

from particles.column import ShearedColumn, band_shape


def test_band_shape_of_a_known_profile() -> None:
    """A smooth band ν0 + a·(tanh((y − y1)/w) − tanh((y − y2)/w))/2 between y1 and y2: its
    extremes, its width at the half level and its centre are those of the formula."""
    height, layers = 100.0, 2000
    y = (np.arange(layers) + 0.5) * height / layers
    low, high, y1, y2 = 0.45, 0.8, 30.0, 52.0
    profile = low + (high - low) * 0.5 * (np.tanh((y - y1) / 0.5) - np.tanh((y - y2) / 0.5))
    shape = band_shape(profile, height, smoothing=1)
    assert shape.nu_max == pytest.approx(high, abs=1e-6)
    assert shape.nu_min == pytest.approx(low, abs=1e-6)
    assert shape.width == pytest.approx(y2 - y1, abs=2 * height / layers)
    assert shape.centre == pytest.approx(0.5 * (y1 + y2), abs=0.05)


def test_band_shape_sees_a_band_across_the_periodic_boundary() -> None:
    """The same band shifted across y = L: same width, centre wrapped."""
    height, layers = 100.0, 1000
    y = (np.arange(layers) + 0.5) * height / layers
    distance = (y - 95.0 + 50.0) % 100.0 - 50.0  # periodic distance to y = 95
    profile = np.where(np.abs(distance) < 10.0, 0.8, 0.5)
    shape = band_shape(profile, height, smoothing=1)
    assert shape.width == pytest.approx(20.0, abs=0.2)
    assert shape.centre == pytest.approx(95.0, abs=0.1)


@pytest.mark.parametrize(("name", "value"), [("height", 5.0), ("width", 2.0)])
def test_a_box_too_small_is_refused_by_name(name: str, value: float) -> None:
    options = {"height": 40.0, "width": 10.0, name: value}
    with pytest.raises(ValueError, match=rf"{name} = {value:g}: at least"):
        ShearedColumn(0.9, 0.3, **options)


@pytest.mark.slow
def test_a_column_samples_its_density_modes_and_profile() -> None:
    """N = round(4ν0 L_x L_y/π) disks; the profile holds all of them (its mean is ν0); each
    n_m is the Fourier coefficient of the disks' y; and the flow departure of a fresh uniform
    shear state is the thermal noise of a layer's mean velocity, (T*/N_layer)^{1/2} in γ̇d, not
    a fraction of the imposed γ̇L_y."""
    pytest.importorskip("lammps")
    column = ShearedColumn(0.9, 0.3, height=40.0, width=10.0, seed=3, block_strain=0.5, layers=8)
    try:
        assert column.particles == round(4 * 0.3 * 400 / math.pi)
        (sample,) = list(column.samples(0.5))
        sy = column.shear.fractional_positions()[:, 1]
    finally:
        column.close()
    assert column.width * column.height * 0.3 == pytest.approx(column.particles * math.pi / 4)
    assert sample.profile.mean() == pytest.approx(0.3, rel=1e-12)
    histogram, _ = np.histogram(sy, bins=4096, range=(0.0, 1.0))
    spectrum = np.fft.fft(histogram)[1 : column.modes + 1] / column.particles
    np.testing.assert_allclose(sample.modes, spectrum, atol=2e-3)
    noise = np.sqrt(sample.temperature / (column.particles / 8))
    assert np.sqrt(np.mean(sample.flow**2)) < 3.0 * noise < 0.1 * column.height


@pytest.mark.slow
def test_the_shear_goes_on_over_the_pieces_of_a_run() -> None:
    """The blocks of a call are one LAMMPS run in pieces (one set-up): the box's tilt after
    each block is γ̇t·L_y up to the whole multiples of L_x that the flips take off, within
    [−L_x/2, L_x/2], over two calls."""
    pytest.importorskip("lammps")
    from particles import UniformShear

    shear = UniformShear(0.9, 0.3, particles=64, aspect=3.0, block_strain=0.1, seed=2)
    tilts, strains = [], []
    try:
        for target in (0.3, 0.6):
            for block in shear.blocks(target):
                strains.append(block.strain)
                tilts.append(shear._lmp.extract_box()[2])
    finally:
        shear.close()
    np.testing.assert_allclose(strains, np.arange(1, 7) * 0.1)
    flips = (np.array(strains) * shear.ly - np.array(tilts)) / shear.lx
    np.testing.assert_allclose(flips, np.round(flips), atol=1e-9)
    assert np.all(np.abs(tilts) <= shear.lx / 2 * (1 + 1e-12))
