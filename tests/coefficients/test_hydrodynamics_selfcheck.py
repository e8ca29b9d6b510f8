"""Self-checks of the independent numerical linearisation in coefficients/hydrodynamics.py
(and of the point equations of coefficients/field_equations.py it linearises).

None of these tests uses the paper's printed matrices (eq:L0–eq:L2, M1, M2): they check the
base state, the structure and reality of 𝓛, the numerical differentiation, the assembly of
the Fourier factors, the dual-number divergences, and the three hydrodynamic modes (sound,
shear, heat) of the nearly elastic, weakly sheared gas against hand-derived thermodynamics.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pytest

from coefficients import Closure, dissipation, field_equations, hydrodynamics
from coefficients.field_equations import transport_with_derivatives
from coefficients.transport import g_henderson, g_scaled_particle

# These are checks of the literal model (χ ∝ 1 − e², e and ε independent), which the module was
# written for; the convention is named here once (a call may still ask for "paper").
base_temperature, constitutive, jacobian_blocks, linearized_operator, rhs, uniform_shear_state = (
    partial(f, dissipation="literal")
    for f in (
        dissipation.base_temperature,
        field_equations.constitutive,
        hydrodynamics.jacobian_blocks,
        hydrodynamics.linearized_operator,
        field_equations.rhs,
        field_equations.uniform_shear_state,
    )
)
sound_speed_squared = partial(hydrodynamics.sound_speed_squared, dissipation="literal")

PAPER = {"e": 0.99, "nu0": 0.4, "eps": 0.01}
# nearly elastic, weakly sheared: 1 − e² = ε² keeps θ0 = O(1) (eq:theta0)
EPS_SMALL = 1e-6
ELASTIC = {"e": float(np.sqrt(1.0 - EPS_SMALL**2)), "nu0": 0.3, "eps": EPS_SMALL}


def _heating_scale(e: float, nu0: float, eps: float) -> float:
    """Size of the viscous-heating term (2/ν0) η* θ0^{1/2} ε²/2 of the θ-equation."""
    th0 = float(base_temperature(nu0, e, eps))
    eta = float(transport_with_derivatives(nu0, e)["eta"][0])
    return eta * np.sqrt(th0) * eps**2 / nu0


# (a) ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("g", [g_henderson, g_scaled_particle])
@pytest.mark.parametrize("kappa_form", ["table", "appendix"])
@pytest.mark.parametrize(
    ("e", "nu0", "eps"), [(0.99, 0.4, 0.01), (0.9, 0.2, 0.05), (0.7, 0.6, 0.3)]
)
def test_base_state_is_stationary(e, nu0, eps, g, kappa_form):
    scale = _heating_scale(e, nu0, eps)
    for y in (0.0, 3.7):
        closure = Closure(g, kappa_form=kappa_form)
        phi, grad, hess = uniform_shear_state(e=e, nu0=nu0, eps=eps, closure=closure, y=y)
        f = rhs(phi, grad, hess, e=e, closure=closure)
        assert np.max(np.abs(f)) < 1e-13 * scale


def test_base_state_residual_detects_wrong_temperature():
    """Negative control: a 1 % error in θ0 leaves an O(1 %) energy imbalance."""
    e, nu0, eps = PAPER["e"], PAPER["nu0"], PAPER["eps"]
    phi, grad, hess = uniform_shear_state(e=e, nu0=nu0, eps=eps)
    phi[3] *= 1.01
    f = rhs(phi, grad, hess, e=e)
    assert abs(f[3]) > 5e-3 * _heating_scale(e, nu0, eps)
    assert np.all(f[:3] == 0.0)


# (b) ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("params", [PAPER, ELASTIC, {"e": 0.8, "nu0": 0.5, "eps": 0.2}])
def test_operator_is_real(params):
    kx, ky = np.meshgrid(np.linspace(-2.0, 2.0, 9), np.linspace(-3.0, 3.0, 7))
    # imag_tol = 0 would raise on any non-zero imaginary part; round-off level is allowed
    op = linearized_operator(kx, ky, imag_tol=1e-13, **params)
    assert op.shape == (*kx.shape, 4, 4)
    assert op.dtype == float


def test_complex_jacobian_has_expected_phase_pattern():
    """Before T⁻¹·T: J_ab is real where a, b are both scalar or both vector, imaginary else."""
    b = jacobian_blocks(**PAPER)
    scalar, vector = [0, 3], [1, 2]
    for name in ("0", "xx", "xy", "yy"):  # multiplied by real factors
        assert np.all(b[name][np.ix_(scalar, vector)] == 0.0)
        assert np.all(b[name][np.ix_(vector, scalar)] == 0.0)
    for name in ("x", "y"):  # multiplied by i k
        assert np.all(b[name][np.ix_(scalar, scalar)] == 0.0)
        assert np.all(b[name][np.ix_(vector, vector)] == 0.0)


# (c) ----------------------------------------------------------------------------------------
def test_k_zero_structure():
    e, nu0, eps = PAPER["e"], PAPER["nu0"], PAPER["eps"]
    op = linearized_operator(0.0, 0.0, **PAPER)
    th0 = float(base_temperature(nu0, e, eps))
    tr = transport_with_derivatives(nu0, e)
    eta, deta = tr["eta"]
    nu2g, dnu2g = tr["nu2g"]
    expected = np.zeros((4, 4))
    expected[1, 2] = -eps  # −w ∂_y u0: the only k = 0 coupling in momentum
    # homogeneous energy balance dθ/dt = (2/ν)[η* θ^{1/2} ε²/2 − (1−e²) ν²g θ^{3/2}/√(2π)]
    expected[3, 3] = -eta * eps**2 / (nu0 * np.sqrt(th0))
    expected[3, 0] = (2.0 / nu0) * (
        0.5 * deta * eps**2 * np.sqrt(th0) - (1.0 - e**2) * dnu2g * th0**1.5 / np.sqrt(2.0 * np.pi)
    )
    np.testing.assert_allclose(op, expected, rtol=1e-9, atol=1e-14)
    assert nu2g > 0.0


def test_mass_row_is_continuity():
    nu0 = PAPER["nu0"]
    kx, ky = np.array([0.3, -1.2, 0.0]), np.array([0.7, 0.4, 2.0])
    op = linearized_operator(kx, ky, **PAPER)
    expected = np.stack([np.zeros(3), nu0 * kx, nu0 * ky, np.zeros(3)], axis=-1)
    np.testing.assert_allclose(op[:, 0, :], expected, rtol=1e-12, atol=1e-15)


# (d) ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("params", [PAPER, ELASTIC])
def test_step_size_independence(params):
    ops = [linearized_operator(0.3, 0.7, rel_step=h, **params) for h in (3e-3, 1e-3, 3e-4)]
    scale = np.max(np.abs(ops[1]))
    for other in (ops[0], ops[2]):
        assert np.max(np.abs(other - ops[1])) < 1e-8 * scale
        big = np.abs(ops[1]) > 1e-6 * scale
        np.testing.assert_allclose(other[big], ops[1][big], rtol=1e-8)


def test_vectorised_matches_scalar():
    kx, ky = np.array([[0.3, -0.5], [1.1, 0.0]]), np.array([[0.7, 0.2], [-0.9, 1.3]])
    op = linearized_operator(kx, ky, **PAPER)
    for idx in np.ndindex(kx.shape):
        np.testing.assert_array_equal(op[idx], linearized_operator(kx[idx], ky[idx], **PAPER))


# Kelvin-mode / Galilean bookkeeping -----------------------------------------------------------
def test_advection_removal_is_galilean():
    """After removing −u0∂_x the blocks do not depend on y; before, ∂F/∂(∂_xφ) has −εy𝟙."""
    y = 2.5
    b0 = jacobian_blocks(**PAPER)
    by = jacobian_blocks(y=y, **PAPER)
    raw = jacobian_blocks(y=y, remove_advection=False, **PAPER)
    for name in b0:
        np.testing.assert_allclose(by[name], b0[name], rtol=1e-9, atol=1e-13)
    np.testing.assert_allclose(
        raw["x"] - b0["x"], -PAPER["eps"] * y * np.eye(4), rtol=1e-9, atol=1e-13
    )


def test_plane_wave_consistency():
    """F(φ0 + δ Re[Tφ̄ e^{ik·x}]) − F(φ0 − …) = 2δ Re[T 𝓛 φ̄ e^{ik·x}] + O(δ³)."""
    rng = np.random.default_rng(1)
    e, nu0, eps = PAPER["e"], PAPER["nu0"], PAPER["eps"]
    kx, ky = 0.3, 0.7
    k = np.array([kx, ky])
    op = linearized_operator(kx, ky, **PAPER)
    phi0, grad0, hess0 = uniform_shear_state(e=e, nu0=nu0, eps=eps)
    t = np.array([1.0, 1j, 1j, 1.0])
    scales = np.array([nu0, np.sqrt(phi0[3]), np.sqrt(phi0[3]), phi0[3]])
    for _ in range(3):
        bar = rng.normal(size=4) * scales
        x = np.array([rng.uniform(0.0, 10.0), 0.0])  # y = 0: u0 = 0, no advection to cancel
        amp = t * bar * np.exp(1j * k @ x)
        kk = np.array([kx * kx, kx * ky, ky * ky])
        delta = 1e-6

        def f(s: float, amp=amp, kk=kk) -> np.ndarray:
            phi = phi0 + s * np.real(amp)
            grad = grad0 + s * np.real(1j * k[:, None] * amp[None, :])
            hess = hess0 + s * np.real(-kk[:, None] * amp[None, :])
            return rhs(phi, grad, hess, e=e)

        lhs = (f(delta) - f(-delta)) / (2.0 * delta)
        rhs_lin = np.real(t * (op @ bar) * np.exp(1j * k @ x))
        np.testing.assert_allclose(lhs, rhs_lin, rtol=1e-6, atol=1e-9 * np.max(np.abs(rhs_lin)))


# dual-number divergences versus finite differences of the fluxes ----------------------------
def test_divergences_against_finite_differences():
    """∇·P and ∇·q inside :func:`rhs` equal finite differences of eq:stress, eq:heat."""
    rng = np.random.default_rng(7)
    e = 0.9
    c = np.array([0.35, 0.2, -0.1, 0.8])  # values at the origin
    b = rng.normal(scale=0.1, size=(2, 4))  # gradients
    hs = rng.normal(scale=0.1, size=(3, 4))  # ∂xx, ∂xy, ∂yy

    def fields(x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        phi = c + b[0] * x + b[1] * y + 0.5 * (hs[0] * x * x + 2 * hs[1] * x * y + hs[2] * y * y)
        grad = np.stack([b[0] + hs[0] * x + hs[1] * y, b[1] + hs[1] * x + hs[2] * y])
        return phi, grad

    def fluxes(x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        phi, grad = fields(x, y)
        p, q, _ = constitutive(phi[0], phi[3], grad[:, 0], grad[:, 1], grad[:, 2], grad[:, 3], e=e)
        return np.array([[float(p[i][j]) for j in range(2)] for i in range(2)]), np.array(
            [float(q[0]), float(q[1])]
        )

    def divergence(h: float) -> tuple[np.ndarray, float]:
        pxp, qxp = fluxes(h, 0.0)
        pxm, qxm = fluxes(-h, 0.0)
        pyp, qyp = fluxes(0.0, h)
        pym, qym = fluxes(0.0, -h)
        dpx, dpy = (pxp - pxm) / (2 * h), (pyp - pym) / (2 * h)
        div_p = dpx[0] + dpy[1]  # ∂_j P_ji
        div_q = (qxp[0] - qxm[0]) / (2 * h) + (qyp[1] - qym[1]) / (2 * h)
        return div_p, div_q

    h = 1e-3
    (dp1, dq1), (dp2, dq2) = divergence(h), divergence(2 * h)
    div_p, div_q = (4 * dp1 - dp2) / 3, (4 * dq1 - dq2) / 3
    phi, grad = fields(0.0, 0.0)
    p0, _, chi = constitutive(phi[0], phi[3], grad[:, 0], grad[:, 1], grad[:, 2], grad[:, 3], e=e)
    nu, u, w, _ = phi
    p_grad_v = sum(float(p0[i][j]) * grad[j, 1 + i] for i in range(2) for j in range(2))
    advect = u * grad[0] + w * grad[1]
    expected = np.array(
        [
            -advect[0] - nu * (grad[0, 1] + grad[1, 2]),
            -advect[1] - div_p[0] / nu,
            -advect[2] - div_p[1] / nu,
            -advect[3] - 2.0 * (p_grad_v + div_q + float(chi)) / nu,
        ]
    )
    np.testing.assert_allclose(rhs(phi, grad, hs, e=e), expected, rtol=1e-9, atol=1e-12)


# (e) hydrodynamic modes of the nearly elastic, weakly sheared gas -----------------------------
def _modes(k: float) -> tuple[np.ndarray, float, float]:
    op = linearized_operator(k, 0.0, **ELASTIC)
    lam = np.linalg.eigvals(op)
    return (
        lam,
        float(base_temperature(ELASTIC["nu0"], ELASTIC["e"], ELASTIC["eps"])),
        op,
    )


@pytest.mark.parametrize("k", [1e-2, 3e-3])
def test_long_wave_sound_speed(k):
    lam, _, _ = _modes(k)
    c = np.sqrt(sound_speed_squared(**ELASTIC))
    sound = lam[np.argsort(-np.abs(lam.imag))[:2]]
    np.testing.assert_allclose(np.sort(sound.imag), [-c * k, c * k], rtol=1e-4)
    assert np.all(sound.real < 0.0)  # damped
    assert np.all(np.abs(sound.real) < 10 * k * np.abs(sound.imag))  # weakly: Γk² ≪ ck


def test_shear_and_heat_modes():
    k = 1e-2
    lam, th0, _ = _modes(k)
    nu0, e = ELASTIC["nu0"], ELASTIC["e"]
    tr = transport_with_derivatives(nu0, e)
    eta, kappa, lam_star = tr["eta"][0], tr["kappa"][0], tr["lambda"][0]
    p, dp = tr["p"]
    # transverse momentum ∂_t w = (η* θ0^{1/2}/(2ν0)) ∂_x² w
    shear_rate = -eta * np.sqrt(th0) * k**2 / (2.0 * nu0)
    # isobaric entropy mode: (ν0/2 + p²/(ν0 p')) ∂_t θ = (κ θ0^{1/2} − λ θ0^{1/2} p/p') ∇²θ
    heat_rate = (
        -(kappa * np.sqrt(th0) - lam_star * np.sqrt(th0) * p / dp)
        * k**2
        / (0.5 * nu0 + p * p / (nu0 * dp))
    )
    slow = np.sort(lam[np.argsort(np.abs(lam.imag))[:2]].real)
    np.testing.assert_allclose(slow, np.sort([shear_rate, heat_rate]), rtol=1e-4)


def test_sound_speed_check_can_fail():
    """Negative control: the isothermal speed √(p*'θ0) is excluded by the same tolerance."""
    k = 1e-2
    lam, th0, _ = _modes(k)
    dp = transport_with_derivatives(ELASTIC["nu0"], ELASTIC["e"])["p"][1]
    assert abs(np.max(lam.imag) / (np.sqrt(dp * th0) * k) - 1.0) > 1e-2


def test_isotropy_without_shear():
    """For ε → 0 (with 1 − e² = ε²) the spectrum depends on |k| only."""
    kmag = 0.5
    ref = np.sort_complex(np.linalg.eigvals(linearized_operator(kmag, 0.0, **ELASTIC)))
    scale = np.max(np.abs(ref))
    for angle in (0.4, 1.0, np.pi / 2, 2.5):
        op = linearized_operator(kmag * np.cos(angle), kmag * np.sin(angle), **ELASTIC)
        lam = np.sort_complex(np.linalg.eigvals(op))
        np.testing.assert_allclose(lam, ref, atol=1e-5 * scale)


# transcription of eq:stress, eq:heat, eq:chi on simple flows ---------------------------------
def test_constitutive_on_elementary_flows():
    e, nu, theta, a = 0.85, 0.45, 0.7, 0.3
    tr = {name: f for name, (f, _) in transport_with_derivatives(nu, e).items()}
    st = np.sqrt(theta)
    zero = (0.0, 0.0)

    def run(grad_u, grad_w, grad_nu=zero, grad_theta=zero):
        p, q, chi = constitutive(
            np.float64(nu), np.float64(theta), grad_nu, grad_u, grad_w, grad_theta, e=e
        )
        return np.array([[p[0][0], p[0][1]], [p[1][0], p[1][1]]], dtype=float), q, chi

    static = tr["p"] * theta
    chi_rest = (1 - e * e) / np.sqrt(2 * np.pi) * tr["nu2g"] * theta**1.5
    # simple shear u = a y: D'_xy = a/2, no dilation
    p, q, chi = run((0.0, a), zero)
    shear = -tr["eta"] * st * a / 2
    np.testing.assert_allclose(p, [[static, shear], [shear, static]])
    np.testing.assert_allclose(chi, chi_rest)
    # isotropic dilation u = a x, w = a y: D' = 0, ∇·v = 2a
    p, q, chi = run((a, 0.0), (0.0, a))
    np.testing.assert_allclose(
        p, np.diag([1.0, 1.0]) * (static - 2 * a * tr["xi"] * st), atol=1e-15
    )
    np.testing.assert_allclose(
        chi,
        chi_rest
        - (1 - e * e)
        / (4 * np.sqrt(2 * np.pi))
        * tr["nu2g"]
        * theta
        * 3
        * np.sqrt(np.pi / 2)
        * 2
        * a,
    )
    # uniaxial compression u = a x: D'_xx = a/2 = −D'_yy
    p, q, chi = run((a, 0.0), zero)
    iso = static - a * tr["xi"] * st
    np.testing.assert_allclose(
        p, np.diag([iso - tr["eta"] * st * a / 2, iso + tr["eta"] * st * a / 2])
    )
    # heat flux: q = −κ θ^{1/2} ∇θ − λ θ^{3/2} ∇ν
    _, q, _ = run(zero, zero, grad_nu=(0.2, -0.1), grad_theta=(0.05, 0.3))
    expected = -tr["kappa"] * st * np.array([0.05, 0.3]) - tr["lambda"] * theta**1.5 * np.array(
        [0.2, -0.1]
    )
    np.testing.assert_allclose(np.array(q, dtype=float), expected)
    assert tr["lambda"] != 0.0


# an analytic linearisation, derived by hand from the same equations ---------------------------
def _hand_operator(kx, ky, e, nu0, eps, kappa_form="table"):
    """𝓛 derived by hand (see the docstring of test_hand_linearisation)."""
    th = float(base_temperature(nu0, e, eps))
    s = np.sqrt(th)
    tr = transport_with_derivatives(nu0, e, Closure(kappa_form=kappa_form))
    p, dp = tr["p"]
    eta, deta = tr["eta"]
    xi = tr["xi"][0]
    kappa = tr["kappa"][0]
    lam = tr["lambda"][0]
    nu2g, dnu2g = tr["nu2g"]
    k2 = kx * kx + ky * ky
    rest = 1.0 - e * e
    # homogeneous energy balance, see test_k_zero_structure
    h_nu = (2 / nu0) * (0.5 * deta * eps**2 * s - rest * dnu2g * th**1.5 / np.sqrt(2 * np.pi))
    h_th = -eta * eps**2 / (nu0 * s)
    compress = p * th - 3.0 / 8.0 * rest * nu2g * th  # P0:∇δv and δχ ∝ ∇·δv
    return np.array(
        [
            [0.0, nu0 * kx, nu0 * ky, 0.0],
            [
                -(kx * dp * th - ky * deta * s * eps / 2) / nu0,
                -(xi * s * kx * kx + eta * s * k2 / 2) / nu0,
                -eps - xi * s * kx * ky / nu0,
                -(kx * p - ky * eta * eps / (4 * s)) / nu0,
            ],
            [
                -(ky * dp * th - kx * deta * s * eps / 2) / nu0,
                -xi * s * kx * ky / nu0,
                -(xi * s * ky * ky + eta * s * k2 / 2) / nu0,
                -(ky * p - kx * eta * eps / (4 * s)) / nu0,
            ],
            [
                h_nu - (2 / nu0) * lam * th**1.5 * k2,
                (2 / nu0) * (compress * kx - eta * s * eps * ky),
                (2 / nu0) * (compress * ky - eta * s * eps * kx),
                h_th - (2 / nu0) * kappa * s * k2,
            ],
        ]
    )


@pytest.mark.parametrize("kappa_form", ["table", "appendix"])
@pytest.mark.parametrize(
    ("e", "nu0", "eps"),
    [(0.99, 0.4, 0.01), (float(np.sqrt(1 - 1e-4)), 0.4, 0.01), (0.8, 0.55, 0.2)],
)
def test_hand_linearisation(e, nu0, eps, kappa_form):
    """Numerical 𝓛 equals a hand linearisation of eq:hy1–eq:hy4.

    By hand, with δv = i(u_k, w_k)e^{ik·x}: δP_xx = p*'θ0δν + p*δθ − ξ*θ0^{1/2}∇·δv
    − η*θ0^{1/2}δD'_xx, δP_xy = −(η*'θ0^{1/2}δν + η*δθ/(2θ0^{1/2}))ε/2 − η*θ0^{1/2}δD'_xy,
    ∂_jδD'_ij = ∇²δv_i/2; δ(P:∇v) = p*θ0∇·δv − η*θ0^{1/2}ε(∂_yδu + ∂_xδw) + (k = 0 part);
    δχ ⊃ −(3/8)(1 − e²)ν0²gθ0∇·δv; ∇·δq = −κ*θ0^{1/2}∇²δθ − λ*θ0^{3/2}∇²δν; plus −εδw in
    the u-equation.
    """
    for kx, ky in [(0.3, 0.7), (-1.1, 0.4), (0.0, 2.0), (0.5, -3.0)]:
        closure = Closure(kappa_form=kappa_form)
        num = linearized_operator(kx, ky, e=e, nu0=nu0, eps=eps, closure=closure)
        hand = _hand_operator(kx, ky, e, nu0, eps, kappa_form)
        np.testing.assert_allclose(num, hand, rtol=1e-9, atol=1e-12 * np.max(np.abs(hand)))


# the dissipation convention ------------------------------------------------------------------
def test_paper_dissipation_gives_the_printed_L0_off_the_hydrodynamic_line(paper_flow):
    """With χ ∝ ε² (``dissipation="paper"``) the numerical 𝓛 is the printed 𝓛0 at e = 0.99."""
    for kx, ky in [(0.3, 0.7), (0.0, 0.05), (-0.2, 0.01)]:
        numeric = linearized_operator(kx, ky, dissipation="paper", **PAPER)
        printed = paper_flow.L0(kx, ky)
        np.testing.assert_allclose(printed, numeric, rtol=1e-8, atol=1e-9 * np.abs(printed).max())
    literal = linearized_operator(0.0, 0.05, dissipation="literal", **PAPER)
    assert np.abs(literal - paper_flow.L0(0.0, 0.05)).max() > 1e-2 * np.abs(literal).max()


def test_paper_dissipation_base_state_is_stationary():
    e, nu0, eps = PAPER["e"], PAPER["nu0"], PAPER["eps"]
    phi, grad, hess = uniform_shear_state(e=e, nu0=nu0, eps=eps, dissipation="paper")
    th_paper = float(base_temperature(nu0, e, eps, dissipation="paper"))
    th_literal = float(base_temperature(nu0, e, eps))
    assert phi[3] == th_paper and abs(th_literal / th_paper - 1.0) > 0.5
    f = rhs(phi, grad, hess, e=e, dissipation="paper", eps=eps)
    assert np.max(np.abs(f)) < 1e-13 * _heating_scale(e, nu0, eps)


@pytest.mark.parametrize(("dissipation", "eps"), [("ideal", 0.01), ("paper", None)])
def test_dissipation_convention_errors(dissipation, eps):
    with pytest.raises(ValueError, match="dissipation"):
        constitutive(
            np.float64(0.4),
            np.float64(1.0),
            (0.0, 0.0),
            (0.0, 0.01),
            (0.0, 0.0),
            (0.0, 0.0),
            e=0.99,
            dissipation=dissipation,
            eps=eps,
        )
