"""The 2D shearing-box DNS (hydro.shearing_box, hydro.box_integrate) against independent routes:
the paper's printed 𝓛0 at the Kelvin wavevector, the 1D layering DNS, an independent
integration of a linear shearing wave, and the conservation laws."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from coefficients import GranularShear
from hydro import LayeringDNS
from hydro.box_integrate import run
from hydro.reduction import slow_manifold
from hydro.shearing_box import ShearingBoxDNS

FLOW = GranularShear(e=0.99, nu0=0.4, eps=0.01)
EPS = 0.01
L = LayeringDNS(FLOW, points=8).grid.length  # one closed-form critical wavelength
T = np.array([1.0, 1j, 1j, 1.0])


def _s_matrix(box: ShearingBoxDNS) -> np.ndarray:
    """δc = S δφ at the uniform state (conservative from primitive)."""
    s = np.diag([1.0, box.nu0, box.nu0, 0.5 * box.nu0])
    s[3, 0] = 0.5 * box.theta0
    return s


def test_uniform_shear_is_steady():
    box = ShearingBoxDNS(FLOW, (L, L), (8, 16))
    zero = np.zeros((4, 5, 16), complex)
    assert np.abs(box.rhs(zero, 0.37)).max() == 0.0
    res = run(box, {}, 1.0, [1.0])
    assert all(np.abs(getattr(res, n)).max() == 0.0 for n in ("nu", "u", "w", "theta"))


@pytest.mark.parametrize("strain", [0.0, 0.3, -0.45])
def test_blocks_are_the_printed_L0_at_the_kelvin_wavevector(strain):
    box = ShearingBoxDNS(FLOW, (2 * L, L), (8, 16))
    blocks = box.blocks(strain)
    st = _s_matrix(box) * T[None, :]
    ky = box.grid_.ky(strain)
    for i, j in [(0, 1), (1, 3), (2, 5), (3, -2)]:
        kx = box.grid_.kx[i, 0]
        paper = FLOW.L0(kx, ky[i, j])
        ours = np.linalg.solve(st, blocks[i, j] @ st) * EPS**2
        assert np.abs(ours - paper).max() <= 1e-12 * np.abs(paper).max()


def _x_independent(dns: LayeringDNS, z: np.ndarray, nx: int, box: ShearingBoxDNS) -> dict:
    prim = dns.primitive(z)
    values = (prim[0] - FLOW.nu0, prim[1], prim[2], prim[3] - box.theta0)
    return {k: np.broadcast_to(v, (nx, dns.points)).copy() for k, v in zip(
        ("nu", "u", "w", "theta"), values, strict=True)}  # fmt: skip


@pytest.mark.slow
def test_x_independent_data_is_the_layering_dns_through_the_dense_layer():
    n = 24
    dns = LayeringDNS(FLOW, points=n)
    box = ShearingBoxDNS(FLOW, (L, L), (2, n))  # the k_x = 0 row is not de-aliased
    lc = dns.landau()
    big = slow_manifold(dns, lc, 5.0)  # the right-hand sides, equal to round-off
    c = np.broadcast_to(big.reshape(4, n)[:, None, :], (4, 2, n))
    rhs = box.grid_.inverse(box.rhs(box.grid_.forward(c - box.base[:, None, None]), 0.0))
    exact = dns.rhs(big).reshape(4, n) / EPS**2
    assert np.abs(rhs - exact[:, None, :]).max() <= 1e-11 * np.abs(exact).max()
    z = slow_manifold(dns, lc, 0.01)
    outputs = np.linspace(0.0, 1.2e5, 13)  # weakly nonlinear, the layer forming, dense
    res = run(box, _x_independent(dns, z, 2, box), 1.2e5, outputs, rtol=1e-6)
    ref = dns.run(amplitude=0.01, tau_end=1.2e5, nu_max=None, outputs=13, rtol=1e-9,
                  steady_tol=1e-300)  # fmt: skip
    assert res.status == "tau_end" and ref.status == "tau_end"
    np.testing.assert_allclose(ref.tau, res.tau)
    nu_max = (res.nu + FLOW.nu0).max(axis=(1, 2))
    np.testing.assert_allclose(nu_max - FLOW.nu0, ref.nu_max - FLOW.nu0, rtol=1e-4)
    assert np.abs(res.nu[-1] + FLOW.nu0 - ref.nu[None, :]).max() < 1e-5 * (ref.nu_max[-1] - 0.4)
    assert ref.nu_max[-1] > 0.8  # the dense layer


def test_a_linear_shearing_wave_follows_L0_at_the_kelvin_wavevector_across_remaps():
    nx, ny = 8, 24
    box = ShearingBoxDNS(FLOW, (L, L), (nx, ny))
    x, y = box.grid()
    kx, ky0 = 2 * np.pi / L, 2 * 2 * np.pi / L
    amplitude = 1e-7
    vector = np.array([1.0, 0.5j, 0.3j, 0.8]) * np.array([box.nu0, 1.0, 1.0, box.theta0])
    phase = np.exp(1j * (kx * x + ky0 * y))
    names = ("nu", "u", "w", "theta")
    initial = {n: (amplitude * v * phase).real for n, v in zip(names, vector, strict=True)}
    remaps = 4  # the wave's k_y index goes 2 → −2; the box is sheared by one length per 0.01 τ
    times = EPS * np.arange(1, remaps + 1) * box.grid_.remap_strain
    res = run(box, initial, times[-1], times, rtol=1e-8, atol=1e-20)
    assert res.stats["remaps"] >= remaps
    phi0 = vector / T  # the paper's variables, φ = T⁻¹ (ν̂, û, ŵ, θ̂)

    def rhs(t: float, phi: np.ndarray) -> np.ndarray:
        return FLOW.L0(kx, ky0 - EPS * t * kx) @ phi

    ref = solve_ivp(rhs, (0, times[-1] / EPS**2), phi0.astype(complex), method="DOP853",
                    rtol=1e-12, atol=1e-14, t_eval=times / EPS**2)  # fmt: skip
    for i, n_remap in enumerate(range(1, remaps + 1)):
        ours = np.array([np.fft.fft2(getattr(res, n)[i])[1, 2 - n_remap] for n in names])
        ours *= 2.0 / (nx * ny * amplitude)  # the coefficient of e^{ik·x} in Re(·)
        expected = T * ref.y[:, i]
        assert np.abs(ours - expected).max() <= 1e-6 * np.abs(expected).max()


def test_mass_and_momentum_are_conserved_and_the_remap_is_the_same_box():
    box = ShearingBoxDNS(FLOW, (2 * L, L), (16, 16))
    x, y = box.grid()
    k = 2 * np.pi / L
    initial = {
        "nu": 0.02 * np.cos(0.5 * k * x + k * y) + 0.01 * np.sin(k * x),
        "u": 0.03 * np.sin(k * y + 0.5 * k * x),
        "w": 0.02 * np.cos(k * x - 2 * k * y),
        "theta": 0.05 * np.cos(k * y),
    }
    spectra = box.conservative(initial)
    res = run(box, initial, 0.045, [0.045], rtol=1e-4)  # exact whatever the tolerance
    assert res.status == "tau_end" and res.stats["remaps"] >= 2
    nu = res.nu[-1] + box.nu0
    mass, momentum = nu.mean(), np.array([(nu * res.u[-1]).mean(), (nu * res.w[-1]).mean()])
    before = box.means(spectra)
    assert abs(mass - box.nu0 - before[0]) < 1e-15
    assert np.abs(momentum - before[1:3]).max() < 1e-15
    # a box sheared by one length is the same box: the laboratory fields do not change
    strain = 1.3 * box.grid_.remap_strain
    lab = box.primitive(spectra, strain)
    remapped = box.primitive(box.grid_.remap(spectra, 1), strain - box.grid_.remap_strain)
    for name in lab:  # to round-off of the fields themselves (θ ≈ θ0 + 0.05)
        assert np.abs(lab[name] - remapped[name]).max() <= 1e-14 * (1.0 + box.theta0)


@pytest.mark.parametrize("lengths", [1, 7, -50])
def test_a_remap_keeps_the_whole_kx0_row_nyquist_included(lengths):
    box = ShearingBoxDNS(FLOW, (2 * L, L), (8, 16))
    rng = np.random.default_rng(3)
    field = rng.normal(size=(4, 8, 16))
    field[:, 1:] = 0.0  # x-independent: only the k_x = 0 row
    field[:] = field[:, :1]
    spectra = box.grid_.forward(field)
    assert np.abs(spectra[:, 0, 8]).min() > 0  # the Nyquist column carries something
    remapped = box.grid_.remap(spectra, lengths)
    assert np.array_equal(remapped[:, 0], spectra[:, 0])


def test_right_hand_side_converges_spectrally():
    def rhs_at(n: int) -> np.ndarray:
        box = ShearingBoxDNS(FLOW, (L, L), (n, n), dealias=None)
        x, y = box.grid()
        k = 2 * np.pi / L
        initial = {"nu": 0.03 * np.exp(np.cos(k * x) * np.sin(k * y)) - 0.03,
                   "theta": 0.2 * np.cos(k * (x + y))}  # fmt: skip
        out = box.grid_.inverse(box.rhs(box.conservative(initial), 0.2))
        return out[:, :: n // 8, :: n // 8]  # the 8 × 8 points all grids share

    reference = rhs_at(64)
    errors = [np.abs(rhs_at(n) - reference).max() for n in (8, 16, 32)]
    assert errors[1] < 1e-2 * errors[0] and errors[2] < 1e-4 * errors[1]


def test_bad_inputs_name_the_parameter():
    with pytest.raises(ValueError, match="even"):
        ShearingBoxDNS(FLOW, (L, L), (8, 15))
    with pytest.raises(ValueError, match="points"):
        ShearingBoxDNS(FLOW, (L, L), (100_000, 100_000))
    with pytest.raises(ValueError, match="box"):
        ShearingBoxDNS(FLOW, (L, -1.0), (8, 16))
    box = ShearingBoxDNS(FLOW, (L, L), (8, 16))
    with pytest.raises(ValueError, match="unknown fields"):
        run(box, {"rho": np.zeros((8, 16))}, 1.0, [1.0])
    with pytest.raises(ValueError, match="shape"):
        run(box, {"nu": np.zeros((8, 8))}, 1.0, [1.0])
    with pytest.raises(ValueError, match="outputs"):
        run(box, {}, 1.0, [2.0])
    with pytest.raises(ValueError, match="scheme"):
        run(box, {}, 1.0, [1.0], scheme="euler")


def test_an_initial_area_fraction_at_the_pole_of_g_is_refused():
    """Torquato's g diverges at random close packing, ν = 0.82: a field reaching 0.85 is
    refused there, and accepted under eq:radial, whose pole is at 1."""
    flow = GranularShear(e=0.99, nu0=0.4, eps=0.01, g="torquato")
    box = ShearingBoxDNS(flow, (L, L), (8, 16))
    dense = np.zeros((8, 16))
    dense[0, 0] = 0.85 - 0.4
    with pytest.raises(ValueError, match=r"ν ∉ \(0, 0\.82\) \(the pole of g = torquato\)"):
        run(box, {"nu": dense}, 1.0, [1.0])
    assert run(ShearingBoxDNS(FLOW, (L, L), (8, 16)), {"nu": dense}, 1e-3, [1e-3]).tau[-1] == 1e-3


def test_the_envelope_of_an_x_independent_layer_is_the_layering_dns_amplitude():
    from hydro.box_amplitude import envelope, fields_from_amplitude

    n = 32
    dns = LayeringDNS(FLOW, wavelengths=4, points=n)
    z = slow_manifold(dns, dns.landau(), 0.05)
    box = ShearingBoxDNS(FLOW, (2 * L, 4 * L), (8, n))
    a = envelope(box, _x_independent(dns, z, 8, box), float(FLOW.q_c))
    expected = dns.amplitude(z)  # the 1D route: φ̃·T⁻¹ of the mode m_c
    assert np.abs(a - expected).max() <= 1e-3 * abs(expected)
    # and back: a band-limited Ā(x, y) is recovered to second order in its size
    x, y = box.grid()
    k = 2 * np.pi / L
    field = 0.02 * np.exp(1j * 0.5 * k * x) * (1 + 0.5 * np.cos(0.25 * k * y))
    again = envelope(box, fields_from_amplitude(box, field, float(FLOW.q_c)), float(FLOW.q_c))
    assert np.abs(again - field).max() <= 1e-2 * 0.02


def test_a_non_finite_stage_is_a_rejected_step_not_an_error(monkeypatch):
    box = ShearingBoxDNS(FLOW, (L, L), (8, 16))
    _, y = box.grid()
    initial = {"nu": 0.01 * np.cos(2 * np.pi * y / L)}
    clean = run(box, initial, 0.02, [0.02], rtol=1e-6)
    calls, rhs = [0], box.rhs

    def poisoned(spectra: np.ndarray, strain: float, **kwargs: float) -> np.ndarray:
        calls[0] += 1
        return rhs(spectra, strain, **kwargs) * (np.nan if calls[0] == 4 else 1.0)  # step 1

    monkeypatch.setattr(box, "rhs", poisoned)
    res = run(box, initial, 0.02, [0.02], rtol=1e-6)
    assert res.status == "tau_end" and res.stats["rejected"] >= 1
    assert np.abs(res.nu - clean.nu).max() <= 1e-5 * np.abs(clean.nu).max()
