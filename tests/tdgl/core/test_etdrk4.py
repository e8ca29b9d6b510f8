"""ETDRK4 solver against exact solutions: Landau ODE, plane waves, linear modes, order."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pde
import pytest

import tdgl
from tdgl.core.phi_functions import phi_functions


def landau_exact(sigma, beta, quintic, a0, t):
    """Closed form of A' = σA + βA|A|² + qA|A|⁴ for q ≠ 0 with real roots of a + bρ + cρ².

    With ρ = |A|², ρ' = 2ρ(a + bρ + cρ²) (real parts); t(ρ) and the phase θ(ρ) follow by
    partial fractions, and ρ(t) is found by bisection on t(ρ).
    """
    a, b, c = sigma.real, beta.real, quintic.real
    s, p, q = sigma.imag, beta.imag, quintic.imag
    r1, r2 = np.roots([c, b, a]).real
    rho0 = abs(a0) ** 2

    def integral(rho, num):
        """∫_{ρ0}^{ρ} num(ρ') / (2ρ' (a + bρ' + cρ'^2)) dρ' by partial fractions."""
        res0 = num(0.0) / (2 * a)
        res1 = num(r1) / (2 * c * r1 * (r1 - r2))
        res2 = num(r2) / (2 * c * r2 * (r2 - r1))
        return (
            res0 * mpmath.log(rho / rho0)
            + res1 * mpmath.log((rho - r1) / (rho0 - r1))
            + res2 * mpmath.log((rho - r2) / (rho0 - r2))
        )

    with mpmath.workdps(40):
        rho_inf = max(r1, r2)
        rho = mpmath.findroot(
            lambda r: integral(r, lambda _: 1) - t,
            (mpmath.mpf(rho0), rho_inf * (1 - mpmath.mpf(10) ** -30)),
            solver="anderson",
        )
        theta = integral(rho, lambda r: s + p * r + q * r * r)
    return complex(mpmath.sqrt(rho) * mpmath.expjpi(theta / mpmath.pi)) * a0 / abs(a0)


def cubic_exact(sigma, beta, a0, t):
    """Closed form of A' = σA + βA|A|² (amplitude and phase)."""
    a, b = sigma.real, beta.real
    rho0 = abs(a0) ** 2
    denominator = a + b * rho0 * (1 - np.exp(2 * a * t))
    rho = a * rho0 * np.exp(2 * a * t) / denominator
    phase = sigma.imag * t - beta.imag / (2 * b) * np.log(denominator / a)
    return np.sqrt(rho) * np.exp(1j * phase) * a0 / abs(a0)


def field_1d(values, n=8, length=2 * np.pi):
    grid = pde.CartesianGrid([[0, length]], [n], periodic=True)
    data = values(grid.axes_coords[0]) if callable(values) else np.full(n, values)
    return pde.ScalarField(grid, data, dtype=complex)


def test_phi_functions_match_high_precision():
    """Both branches, complex arguments, including |z| near the switch and tiny |z|."""
    zs = np.array([1e-12, 1e-6j, 0.3 + 0.4j, -0.99, 1.01j, -5 + 20j, -300.0, 2.5, 1e-3 - 0.9j])
    phis = phi_functions(zs)
    with mpmath.workdps(50):
        for i, z in enumerate(zs):
            zm = mpmath.mpc(z)
            exact = mpmath.exp(zm)
            for k in range(4):
                value = complex(exact)
                assert abs(phis[k][i] - value) <= 1e-14 * abs(value)
                exact = (exact - 1 / mpmath.factorial(k)) / zm


def exact_weights(z: complex, h: float) -> list[complex]:
    """E, E2, Q, b1, b2, b4 of Cox–Matthews ETDRK4 at z = hL̄, in 50-digit arithmetic."""
    with mpmath.workdps(50):
        zm = mpmath.mpc(z)

        def phi(k, x):
            value = mpmath.exp(x)
            for j in range(k):
                value = (value - 1 / mpmath.factorial(j)) / x
            return value

        p1, p2, p3 = phi(1, zm), phi(2, zm), phi(3, zm)
        return [
            complex(v)
            for v in (
                phi(0, zm),
                phi(0, zm / 2),
                h / 2 * phi(1, zm / 2),
                h * (p1 - 3 * p2 + 4 * p3),
                h * (2 * p2 - 4 * p3),
                h * (4 * p3 - p2),
            )
        ]


@pytest.mark.parametrize("shape", [(8, 12), (7, 9)])
def test_weights_match_high_precision_in_every_layout(shape):
    """The φ-weights of the stepper against 50-digit values at every mode of the spectrum
    (|hL̄| from 0.04 to about 11: both branches of the φ-functions; complex σ), read by the
    layout rule of :mod:`tdgl.core.kernels`: one row shared by all rows (no ξ-terms), rows
    0…n//2 of a point-symmetric operator (row r > n//2 reads row n − r at column −c), one row
    per row (real arithmetic, half spectrum)."""
    from tdgl.core.spectral import SpectralProblem
    from tdgl.core.stepping import StepControl, integrator

    eq = tdgl.HybridTDGL(0.3 + 0.2j, 1.0, -1.0, d1=lambda t: 0.5 + 0 * t, d2=lambda t: 0 * t)
    h, means = 0.1, (0.7 - 0.1j, 0.4)
    n = shape[0]
    for real, layout in ((False, "shared"), (False, "point"), (True, "full")):
        problem = SpectralProblem(eq, shape, (0.5, 0.4), "spectral", real=real)
        stepper = integrator("etdrk4", problem, StepControl(), -math.inf).scheme
        if layout == "shared":
            weights, linear = stepper._weights(h), problem.linear0
        else:
            weights = stepper._weights(h, *means)
            linear = problem.linear0 + means[0] * problem.s_xx + means[1] * problem.s_xz
        expected_rows = {"shared": 1, "point": n // 2 + 1, "full": n}[layout]
        assert weights[0].shape == (expected_rows, linear.shape[1])
        for r, c in np.ndindex(linear.shape):
            if layout == "shared":
                at = (0, c)
            elif layout == "point" and r > n // 2:
                at = (n - r, (-c) % linear.shape[1])
            else:
                at = (r, c)
            exact = exact_weights(h * linear[r, c], h)
            for w, value in zip(weights, exact, strict=True):
                # relative, with a floor of round-off on the scale h of the weights (the
                # combinations b1, b2, b4 of large |z| are small differences of φ's)
                assert abs(w[at] - value) <= 1e-13 * abs(value) + 1e-15 * h, (layout, r, c)


def test_spectral_symbols_are_even_in_the_wave_vector():
    """s(−k) = s(k) for every symbol on even and odd grids (the point symmetry the compact
    weights use): the first-derivative factors of s_ξζ vanish at an even grid's Nyquist
    wave number, where the mirror of the mode is the mode itself."""
    from tdgl.core import operators

    for shape in ((8, 12), (7, 9), (6, 5)):
        for kind in ("spectral", "stencil"):
            s_xx, s_xz = operators.hybrid_symbols(shape, (0.5, 0.4), kind)
            mirror = np.roll(s_xz[::-1, ::-1], 1, axis=(0, 1))
            assert np.array_equal(s_xz, mirror), (shape, kind)
            assert np.array_equal(s_xx[:, 0], np.roll(s_xx[::-1, 0], 1)), (shape, kind)
        k = operators.wavenumbers(shape[0], 0.5)
        symbol = operators.first_derivative_symbol(k, 0.5, "spectral")
        assert np.array_equal(symbol[k > 0], k[k > 0])  # exact elsewhere


@pytest.mark.parametrize("gamma", [0.0, -2 + 0.6j])
def test_homogeneous_landau_ode(gamma):
    """Amplitude and phase of the homogeneous solution, to 1e-9 relative."""
    sigma, beta, eps = 1 + 0.5j, (1 - 0.7j) if gamma else (-1 - 0.7j), 0.5
    a0, t_end = 0.1 * np.exp(0.3j), 5.0
    eq = tdgl.LayeringTDGL(sigma, 0.2, beta, gamma=gamma, eps=eps)
    result = tdgl.solve(eq, field_1d(a0), t_end, tolerance=1e-12)
    if gamma:
        exact = landau_exact(sigma, beta, eps * gamma, a0, t_end)
    else:
        exact = cubic_exact(sigma, beta, a0, t_end)
    np.testing.assert_allclose(result.data, exact, rtol=1e-9, atol=0)
    assert abs(np.angle(result.data[0] / a0)) > 0.1  # the phase did rotate


@pytest.mark.parametrize("symbols", ["spectral", "stencil"])
def test_plane_wave(symbols):
    """A = a e^{iKζ} stays a plane wave whose amplitude obeys the Landau ODE with σ − dK²."""
    n, length, mode = 16, 4 * np.pi, 3
    k = 2 * np.pi * mode / length
    spacing = length / n
    symbol = k**2 if symbols == "spectral" else 4 / spacing**2 * np.sin(k * spacing / 2) ** 2
    sigma, d, beta = 1.0 + 0.2j, 0.05 + 0.02j, -1 + 0.4j
    a0, t_end = 0.2 + 0.1j, 3.0
    state = field_1d(lambda z: a0 * np.exp(1j * k * z), n=n, length=length)
    eq = tdgl.LayeringTDGL(sigma, d, beta)
    result = tdgl.solve(eq, state, t_end, tolerance=1e-12, symbols=symbols)
    amplitude = cubic_exact(sigma - d * symbol, beta, a0, t_end)
    np.testing.assert_allclose(
        result.data, amplitude * np.exp(1j * k * state.grid.axes_coords[0]), rtol=1e-9
    )


def _exp_integral(lam, t):
    """∫_0^t e^{λs} ds."""
    return t if lam == 0 else (np.exp(lam * t) - 1) / lam


def test_linear_modes_with_time_dependent_hybrid_terms():
    """Every Fourier mode against exp(σt − kξ²∫d1 − kξkζ∫d2 − d kζ² t)."""
    lam, a1, b2 = -1.0 + 3j, 0.3 + 0.1j, 0.2

    def d1(t):
        return a1 * np.exp(-np.asarray(t)) * (1 + 0.5 * np.cos(3 * np.asarray(t)))

    def d2(t):
        return b2 * np.exp(-np.asarray(t)) * np.sin(3 * np.asarray(t))

    def int_d1(t):
        return a1 * (_exp_integral(-1, t) + 0.5 * _exp_integral(lam, t).real)

    def int_d2(t):
        return b2 * _exp_integral(lam, t).imag

    sigma, d, t_end = 0.2 + 0.3j, 0.1, 1.5
    grid = pde.CartesianGrid([[0, 2 * np.pi], [0, 2 * np.pi]], [8, 8], periodic=True)
    rng = np.random.default_rng(1)
    spectrum = rng.normal(size=(8, 8)) + 1j * rng.normal(size=(8, 8))
    state = pde.ScalarField(grid, np.fft.ifft2(spectrum), dtype=complex)
    eq = tdgl.HybridTDGL(sigma, d, 0.0, d1=d1, d2=d2)
    result = tdgl.solve(eq, state, t_end, tolerance=1e-12, hybrid_cutoff=math.inf)
    kx = np.fft.fftfreq(8, 1 / 8)[:, None]
    kz = np.fft.fftfreq(8, 1 / 8)[None, :]
    odd = np.where(np.abs(np.fft.fftfreq(8, 1 / 8)) == 4, 0.0, np.fft.fftfreq(8, 1 / 8))
    # ∂ξ∂ζ's first-derivative factors vanish at the Nyquist wave number (operators)
    exact = spectrum * np.exp(
        sigma * t_end
        - kx**2 * int_d1(t_end)
        - odd[:, None] * odd[None, :] * int_d2(t_end)
        - d * kz**2 * t_end
    )
    np.testing.assert_allclose(np.fft.fft2(result.data), exact, rtol=1e-8, atol=1e-10)


def _order_problem():
    """A smooth nonlinear 2D problem with time-dependent, complex d1 and d2."""
    grid = pde.CartesianGrid([[0, 2 * np.pi], [0, 2 * np.pi]], [16, 16], periodic=True)
    x, z = grid.cell_coords[..., 0], grid.cell_coords[..., 1]
    data = 0.5 * (1 + 0.4 * np.cos(x) * np.sin(z) + 0.3j * np.sin(x + 2 * z))
    state = pde.ScalarField(grid, data, dtype=complex)
    eq = tdgl.HybridTDGL(
        0.5 + 0.2j,
        0.1,
        -1 + 0.5j,
        gamma=-0.5,
        eps=1.0,
        d1=lambda t: (0.3 + 0.05j) * np.exp(-t) * (1 + 0.5 * np.cos(4 * t)),
        d2=lambda t: 0.1 * np.exp(-t) * np.sin(4 * t),
    )
    return eq, state


def test_temporal_order_is_four():
    """Fixed steps h = 1/4 ... 1/32 against h = 1/1024: fitted order ≥ 3.8."""
    eq, state = _order_problem()
    t_end = 1.0

    def run(h):
        return tdgl.solve(eq, state, t_end, dt=h, hybrid_cutoff=math.inf).data

    reference = run(1 / 1024)
    steps = np.array([1 / 4, 1 / 8, 1 / 16, 1 / 32])
    errors = np.array([np.abs(run(h) - reference).max() for h in steps])
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert order >= 3.8, (order, errors)


def test_adaptive_meets_tolerance_and_reports():
    """The adaptive solution is within a few tolerances of a fine fixed-step reference."""
    eq, state = _order_problem()
    reference = tdgl.solve(eq, state, 2.0, dt=1 / 512, hybrid_cutoff=math.inf).data
    result, info = tdgl.solve(eq, state, 2.0, tolerance=1e-8, ret_info=True)
    assert np.abs(result.data - reference).max() < 1e-6
    solver_info = info["solver"]
    assert solver_info["steps"] > 0 and solver_info["dt_adaptive"]
    assert solver_info["wellposedness"] == "well posed"
    assert solver_info["trial_steps_with_xi_terms"] > 0
