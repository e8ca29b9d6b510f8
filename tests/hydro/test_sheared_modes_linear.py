"""The linear fate of the envelope's ξ-structure in the shearing box (docs/hydro.md, "The 2D
question"), from an integration of our own: each sheared mode's dφ̄/dτ = 𝓛(τ)φ̄,
𝓛(τ) = 𝓛0(k_x, k_y0 − τk_x/ε)/ε² assembled from :func:`coefficients.hydrodynamics.
jacobian_blocks` (not the box's jets), by DOP853 at rtol 10⁻¹⁰. The box is the answer's,
8λ × 4λ at e = 0.99, ν0 = 0.4, ε = 0.01: a mode (m_x, m_y0) has k_x = m_x k/8 and
k_y(τ) = k(m_y0/4 − 12.5 m_x τ), k = εq_c = 2π/λ. The carrier's band is
|k_y| ∈ (k/2, 3k/2) (:func:`hydro.box_amplitude.envelope`: on the stored half-plane k_x > 0
the window k_y ∈ (−3k/2, −k/2) is the band of the modes −k_x)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp

from coefficients import GranularShear
from coefficients.hydrodynamics import jacobian_blocks
from hydro import ShearingBoxDNS
from hydro.sheared_grid import ShearedGrid

E, NU0, EPS = 0.99, 0.4, 0.01
FLOW = GranularShear(e=E, nu0=NU0, eps=EPS)
K = EPS * float(FLOW.q_c)  # the carrier k = 2π/λ
LAM = 2.0 * np.pi / K
LX, LY = 8.0 * LAM, 4.0 * LAM
T = np.array([1.0, 1j, 1j, 1.0])
DENSITY = np.array([1.0, 0.0, 0.0, 0.0])


@lru_cache(maxsize=1)
def _blocks() -> dict[str, np.ndarray]:
    return jacobian_blocks(e=E, nu0=NU0, eps=EPS)


def _operator(kx: float, ky: float) -> np.ndarray:
    """𝓛0(k_x, k_y) per unit τ, real (eq:linearized with T = diag(1, i, i, 1))."""
    b = _blocks()
    jac = (
        b["0"]
        + 1j * (kx * b["x"] + ky * b["y"])
        - (kx**2 * b["xx"] + kx * ky * b["xy"] + ky**2 * b["yy"])
    )
    return (jac * T[None, :] / T[:, None]).real / EPS**2


def _leading(kx: float, ky: float) -> tuple[complex, np.ndarray]:
    """The frozen block's eigenvalue of largest real part and its vector (unit density)."""
    lam, vectors = np.linalg.eig(_operator(kx, ky))
    i = int(np.argmax(lam.real))
    return lam[i], vectors[:, i] / vectors[0, i]


def _start(name: str, mx: int, my0: int) -> np.ndarray:
    kx, ky0 = 2 * np.pi * mx / LX, 2 * np.pi * my0 / LY
    if name == "density":
        return DENSITY
    if name == "kx0":  # the TDGL's carrier: the k_x = 0 layering vector at the same k_y
        return _leading(0.0, ky0)[1]
    return _leading(kx, ky0)[1]  # "frozen": the frozen block's leading vector


def _propagate(kx: float, ky0: float, start: np.ndarray, taus: np.ndarray, method: str):
    """φ̄(τ) at ``taus`` (4, n) of the mode sheared from (k_x, k_y0), from ``start``."""
    a, plus, minus = (_operator(kx, ky0 + s * kx / EPS) for s in (0.0, -1.0, 1.0))
    b1, b2 = 0.5 * (plus - minus), 0.5 * (plus + minus) - a  # 𝓛 is quadratic in τ

    def operator(t: float, _p: np.ndarray | None = None) -> np.ndarray:
        return a + t * (b1 + t * b2)

    sol = solve_ivp(
        lambda t, p: operator(t) @ p,
        (0.0, taus[-1]),
        start,
        method=method,
        rtol=1e-10,
        atol=1e-14,
        t_eval=taus,
        **({"jac": operator} if method == "Radau" else {}),
    )
    assert sol.success
    return sol.y


@lru_cache(maxsize=32)
def _sheared(mx: int, my0: int, start: str, tau_end: float, n: int = 3001):
    """τ, φ̄(τ) (4, n) and k_y(τ)/k of the sheared mode (m_x, m_y0) from ``start``."""
    kx, ky0 = 2 * np.pi * mx / LX, 2 * np.pi * my0 / LY
    taus = np.linspace(0.0, tau_end, n)
    phi = _propagate(kx, ky0, np.asarray(_start(start, mx, my0), complex), taus, "DOP853")
    return taus, phi, (ky0 - taus * kx / EPS) / K


def _in_band(ky: np.ndarray) -> np.ndarray:
    return (np.abs(ky) > 0.5) & (np.abs(ky) < 1.5)


def test_the_band_peak_is_in_the_opposite_window_not_at_ky_zero():
    """The envelope's transient peak (τ ≈ 0.15–0.18) is carried by m_x = 1 modes that crossed
    k_y = 0 at τ = 0.08 and are near k_y ≈ −k: their density there exceeds its value at the
    crossing, and keeps growing after the band (sheared compressive waves, peak at
    k_y ≈ −6.5k, τ ≈ 0.6) — not an Orr amplification peaking at k_y = 0."""
    for start in ("frozen", "kx0"):
        for my0 in (3, 4, 5):
            tau, phi, ky = _sheared(1, my0, start, 1.0)
            nu = np.abs(phi[0])
            band = _in_band(ky)
            peak = np.argmax(np.where(band, nu, 0.0))
            assert -1.5 < ky[peak] < -0.5  # the opposite window, k_y < 0
            assert 0.1 < tau[peak] < 0.2
            at_zero = np.interp(0.0, -ky, nu)  # k_y(τ) decreases
            assert nu[peak] > 1.3 * at_zero
            assert nu.max() > 1.4 * nu[peak]  # growth goes on outside the band
            assert ky[np.argmax(nu)] < -5.0


def test_not_every_component_is_amplified_while_in_the_band():
    """From a pure density start the modes sheared straight away from the band (k_x k_y0 < 0)
    and the short ones (m_x = 8) never exceed their initial density while they are in it;
    outside the band every mode's density exceeds its initial value for a while."""
    for mx, my0 in ((1, -4), (1, -3), (2, -5), (8, 3), (8, 4), (8, 5)):
        _, phi, ky = _sheared(mx, my0, "density", 0.6 / mx + 0.1)
        nu = np.abs(phi[0])
        assert nu[_in_band(ky)].max() <= 1.0 + 1e-9
        assert nu.max() > 1.05


def test_the_x_dependent_density_outlives_the_band_and_the_resolved_range():
    """m_x = 1, m_y0 = 4: out of the band at τ = 0.2; out of the 32 × 64 DNS's de-aliased range
    (|k_y| ≤ 5.33k) at τ ≈ 0.51, where the DNS zeroes it; its density stays above the initial
    one until τ ≈ 1.4 (k_x = 0 vector, density) or 2.0 (frozen vector), and viscosity brings it
    below 10⁻³ of it only at |k_y| ≈ 34–36k (N_y ≈ 400–440 to resolve)."""
    grid = ShearedGrid((LX, LY), (32, 64))
    row, column = 1, 4
    steps = np.linspace(0.0, 1.0, 1001)
    exit_ = steps[np.argmin([grid.mask(t / EPS)[row, column] for t in steps])]
    assert 0.50 < exit_ < 0.52
    for start, last in (("kx0", (1.35, 1.55)), ("density", (1.35, 1.55)), ("frozen", (1.9, 2.1))):
        tau, phi, ky = _sheared(1, 4, start, 3.2)
        nu = np.abs(phi[0])
        assert tau[_in_band(ky)].max() < 0.21
        before = (tau > exit_ - 0.05) & (tau < exit_)  # |ν| oscillates: sound
        assert nu[before].max() > 1.5  # zeroed while well above its initial density
        above = tau[nu > 1.0].max()
        assert last[0] < above < last[1]
        small = np.nonzero(nu > 1e-3)[0].max()
        assert abs(ky[small]) > 33.0
        assert nu[-1] < 2e-3  # and then decays: no growth at late times


def test_at_the_xi_scale_a_mode_is_damped_not_sheared():
    """x ~ 100 diameters (the hybrid TDGL's ξ ~ 1): |k| ≥ k_x = 107k at every time, far from
    the layering band, where every eigenvalue of the block is damped (Re < −60 per unit τ);
    the density falls below 1/e by τ ≈ 10⁻³ while the shear has changed |k| by under 2 %."""
    kx = 2.0 * np.pi / 100.0
    assert kx / K > 100.0
    assert np.linalg.eigvals(_operator(kx, K)).real.max() < -60.0
    carrier = _leading(0.0, K)[1]
    assert np.abs(carrier.imag).max() == 0.0
    for start in (DENSITY, carrier.real):
        taus = np.linspace(0.0, 2e-3, 2001)
        phi = _propagate(kx, K, start, taus, "Radau")  # stiff
        nu = np.abs(phi[0])
        gone = taus[np.argmax(nu < np.exp(-1.0))]
        assert 0.0 < gone < 1.5e-3
        ky = K - gone * kx / EPS
        assert np.hypot(kx, ky) < 1.02 * np.hypot(kx, K)


def test_the_frozen_leading_eigenvector_is_an_artefact_of_freezing():
    """The frozen block of every k_x ≠ 0 mode the 32 × 64 grid keeps in the band has a leading
    eigenvalue of +4 to +33 per unit τ (σ_c ≈ 10⁻⁴; complex pairs for k_x k_y < 0); its
    eigenvector makes the (1, 4) transient ×34, against ×3 from the k_x = 0 vector or a
    density. Every start decays at late times."""
    sigma_c = _leading(0.0, K)[0].real
    assert 0.0 < sigma_c < 2e-4
    for mx in range(1, 11):
        for my in (-5, -4, -3, 3, 4, 5):
            lam, _ = _leading(2 * np.pi * mx / LX, 2 * np.pi * my / LY)
            assert 4.0 < lam.real < 33.0
            assert (abs(lam.imag) > 0.0) == (my < 0)
    peaks = {s: np.abs(_sheared(1, 4, s, 3.2)[1][0]).max() for s in ("frozen", "kx0", "density")}
    assert 30.0 < peaks["frozen"] < 36.0
    assert 2.5 < peaks["kx0"] < 4.0 and 2.5 < peaks["density"] < 4.0
    for s in peaks:
        assert np.abs(_sheared(1, 4, s, 3.2)[1][0, -1]) < 2e-3


def test_fields_from_amplitude_gives_a_sheared_mode_the_kx0_layering_vector():
    """The box's initial state of an envelope modulated along the flow: its (m_x, m_y) = (1, 4)
    mode is the k_x = 0 layering eigenvector at k_y = k of the independent linearisation."""
    from hydro.box_amplitude import fields_from_amplitude

    box = ShearingBoxDNS(FLOW, (2 * LAM, 4 * LAM), (8, 32))
    x, _ = box.grid()
    a = 1e-6 * np.exp(2j * np.pi * x / (2 * LAM))
    fields = fields_from_amplitude(box, a, float(FLOW.q_c))
    mode = np.array([np.fft.fft2(fields[n])[1, 4] for n in ("nu", "u", "w", "theta")])
    expected = T * _leading(0.0, K)[1]
    np.testing.assert_allclose(mode / mode[0], expected, rtol=1e-5, atol=1e-8)
