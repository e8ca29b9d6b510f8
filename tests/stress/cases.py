"""The stress cases: each pushes a solver to a limit (stiffness, blow-up, poles and negative
stretches of d̄1(τ), very long runs, tiny and large ε, random coefficients) and says whether
it ended correctly. py-pde's own solvers are run on some cases too, not judged (they are not
ours): what they do is recorded."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np

import tdgl

from .harness import field, finite, granular, grid_1d, grid_2d, landau_ode


def case_stiff_grid(n: int, t_end: float = 0.2) -> Callable[[], tuple[bool, str]]:
    """2D generic saturating equation at n² (spectral stiffness ~ n²): the n² result must
    agree with the (n/2)² one on the common Fourier modes (the solution is resolved)."""

    def fn():
        eq = tdgl.HybridTDGL(
            1.0,
            1.0,
            1.0,
            gamma=-1.0,
            d1=lambda t: np.full(np.shape(t), 0.8),
            d2=lambda t: np.full(np.shape(t), 0.3),
        )
        out = []
        for m in (n // 2, n):
            g = grid_2d(m, 32.0)
            x, z = g.cell_coords[..., 0], g.cell_coords[..., 1]
            a0 = 0.5 + 0.2 * np.cos(2 * np.pi * x / 32) * np.sin(4 * np.pi * z / 32) + 0.1j
            res, info = tdgl.solve(eq, field(g, a0), t_end, tolerance=1e-8, ret_info=True)
            out.append(res.data)
        if not finite(out[1]):
            return False, "non-finite result"
        # the common Fourier modes (cell centres differ between the grids: phase-shift)
        m = n // 2
        k = np.fft.fftfreq(m, d=1.0 / m)
        fine = np.fft.fft2(out[1]) / n**2
        idx = np.ix_(k.astype(int) % n, k.astype(int) % n)
        shift = np.exp(1j * np.pi * (k / m - k / n))
        fine_common = fine[idx] * shift[:, None] * shift[None, :]
        coarse = np.fft.fft2(out[0]) / m**2
        keep = np.abs(k) < m // 2
        diff = np.abs(fine_common - coarse)[np.ix_(keep, keep)].max()
        steps = info["solver"]["steps"]
        return diff < 1e-7, f"{n}²: {steps} steps, common Fourier modes vs {m}²: {diff:.1e}"

    return fn


def case_large_d(d: float) -> Callable[[], tuple[bool, str]]:
    """d = 1e6 (stiffness 1e6·k²): the modulation decays at once, the mean follows the ODE."""

    def fn():
        eq = tdgl.LayeringTDGL(1.0, d, -1.0)
        g = grid_1d(256, 2 * np.pi)
        z = g.axes_coords[0]
        a0 = 0.3 + 0.1 * np.cos(z) + 0.05j * np.sin(3 * z)
        res, info = tdgl.solve(eq, field(g, a0), 2.0, tolerance=1e-8, ret_info=True)
        exact = landau_ode(eq, 0.3 + 0j, (0, 2.0))
        err = np.abs(res.data - exact).max()
        return (
            err < 1e-6,
            f"d = {d:g}: max error vs uniform ODE {err:.1e}, {info['solver']['steps']} steps",
        )

    return fn


def case_pypde_unstable_euler() -> Callable[[], tuple[bool, str]]:
    """py-pde explicit Euler beyond its stability limit (what it does, recorded)."""

    def fn():
        eq = tdgl.LayeringTDGL(1.0, 1.0, -1.0)
        g = grid_1d(256, 10.0)
        z = g.axes_coords[0]
        res = eq.solve(
            field(g, 0.3 + 0.1 * np.cos(2 * np.pi * z / 10)),
            t_range=1.0,
            dt=0.01,
            solver="euler",
            tracker=None,
            backend="numba",
        )
        return finite(
            res.data
        ), f"finite: {finite(res.data)}, max|A| = {np.nanmax(np.abs(res.data)):.3g}"

    return fn


def case_blow_up_approach(beta: float, quintic: bool) -> Callable[[], tuple[bool, str]]:
    """Uniform cubic (or quintic) blow-up: up to 0.999 t* the amplitude (≈30× the start)
    matches the ODE; past t* the run ends in a BlowUpError at t ≈ t*."""

    def fn():
        sigma, a0 = 1.0, 0.1
        eq = (
            tdgl.LayeringTDGL(sigma, 0.1, -0.5, gamma=1.0, eps=beta)
            if quintic
            else tdgl.LayeringTDGL(sigma, 0.1, beta)
        )
        if quintic:
            t_star = _blow_up_time_numeric(eq, a0)
        else:
            t_star = math.log(1 + sigma / (beta * a0**2)) / (2 * sigma)
        g = grid_1d(16, 10.0)
        t_near = 0.999 * t_star
        res = tdgl.solve(
            eq, field(g, np.full(16, a0)), t_near, tolerance=1e-10, amplitude_bound=1e8
        )
        exact = landau_ode(eq, a0 + 0j, (0, t_near), rtol=1e-13)
        rel = np.abs(res.data - exact).max() / abs(exact)
        try:
            tdgl.solve(
                eq, field(g, np.full(16, a0)), 2 * t_star, tolerance=1e-8, amplitude_bound=1e4
            )
        except tdgl.BlowUpError as err:
            off = abs(err.t - t_star) / t_star
            ok = rel < 1e-6 and off < 0.01 and finite(err.state.data)
            return ok, (
                f"|A(0.999t*)| = {abs(exact):.3g}, rel. error {rel:.1e}; BlowUpError at "
                f"t = {err.t:.5g} (t* = {t_star:.5g}, {off:.1e} off)"
            )
        return False, "no BlowUpError past t*"

    return fn


def _blow_up_time_numeric(eq, a0: float) -> float:
    """t* = ∫ dρ / (2ρ(a + bρ + cρ²)) from ρ0 to ∞ (real coefficients)."""
    from scipy.integrate import quad

    a, b, c = eq.sigma.real, eq.beta.real, eq.quintic.real
    val, _ = quad(lambda r: 1 / (2 * r * (a + b * r + c * r * r)), a0**2, np.inf, limit=200)
    return val


def case_granular_from_zero() -> Callable[[], tuple[bool, str]]:
    """The granular hybrid run from τ = 0: d̄1 < 0 on [0.35, t_safe] → IllPosedError, whose
    t_safe must let the run from there succeed."""

    def fn():
        c = granular()
        eq = tdgl.HybridTDGL.from_coefficients(c)
        g = grid_2d(32, 50.0)
        x = g.cell_coords[..., 0]
        st = field(g, 0.5 + 0.1 * np.cos(2 * np.pi * x / 50))
        try:
            tdgl.solve(eq, st, (0.0, 5.0))
        except tdgl.IllPosedError as err:
            t_safe = err.t_safe
            res = tdgl.solve(eq, st, (t_safe, 5.0))
            return finite(
                res.data
            ), f"IllPosedError, t_safe = {t_safe:.4g}; run from t_safe: finite"
        return False, "no IllPosedError"

    return fn


def case_granular_allow_illposed(t_range) -> Callable[[], tuple[bool, str]]:
    """allow_illposed=True through the negative stretch and the poles of d̄1, d̄2 on a coarse
    grid: a finite result (anti-diffusion is mild on 16²) or a BlowUpError, never NaN."""

    def fn():
        c = granular()
        eq = tdgl.HybridTDGL.from_coefficients(c)
        g = grid_2d(16, 50.0)
        x = g.cell_coords[..., 0]
        st = field(g, 0.5 + 0.1 * np.cos(2 * np.pi * x / 50))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res, info = tdgl.solve(eq, st, t_range, allow_illposed=True, ret_info=True)
        ok = finite(res.data)
        return (
            ok,
            f"finite: {ok}, max|A| = {np.abs(res.data).max():.4g}, "
            f"{info['solver']['steps']} steps",
        )

    return fn


def case_pypde_through_poles() -> Callable[[], tuple[bool, str]]:
    """py-pde Runge–Kutta through the poles of d̄1 (recorded)."""

    def fn():
        c = granular()
        eq = tdgl.HybridTDGL.from_coefficients(c)
        g = grid_2d(16, 50.0)
        x = g.cell_coords[..., 0]
        st = field(g, 0.5 + 0.1 * np.cos(2 * np.pi * x / 50))
        res = eq.solve(
            st,
            t_range=(0.3, 0.45),
            solver="runge-kutta",
            adaptive=True,
            tolerance=1e-6,
            tracker=None,
            backend="numba",
        )
        return finite(res.data), f"finite: {finite(res.data)}"

    return fn


def case_long_run(saturating: bool, t_end: float = 1e6) -> Callable[[], tuple[bool, str]]:
    """τ = 1e6 with the granular σ_c (growth time 1e4): saturating (β → −β̄) the amplitude
    reaches √(σ_c/β̄) exactly; with the granular β̄ > 0 a BlowUpError at the ODE's t*."""

    def fn():
        c = granular()
        beta = -c.beta if saturating else c.beta
        eq = tdgl.LayeringTDGL(c.sigma_c, c.d, beta)
        g = grid_1d(64, 200.0)
        z = g.axes_coords[0]
        a0 = 1e-3 * (1 + 0.1 * np.cos(2 * np.pi * z / 200))
        if saturating:
            res, info = tdgl.solve(eq, field(g, a0), t_end, ret_info=True)
            target = math.sqrt(c.sigma_c / c.beta)
            err = np.abs(np.abs(res.data) - target).max() / target
            steps = info["solver"]["steps"]
            return err < 1e-6, f"|A| → √(σ/|β|): rel. error {err:.1e}, {steps} steps"
        t_star = math.log(1 + c.sigma_c / (c.beta * 1.1e-3**2)) / (2 * c.sigma_c)
        try:
            tdgl.solve(eq, field(g, a0), t_end, amplitude_bound=1e3)
        except tdgl.BlowUpError as err:
            # the largest amplitude 1.1e-3 blows up first (diffusion is slow on L = 200)
            return err.t < t_end and finite(err.state.data), (
                f"BlowUpError at τ = {err.t:.5g} (uniform 1.1e-3: t* = {t_star:.5g}): "
                f"{str(err)[:60]}"
            )
        return False, "no BlowUpError"

    return fn


def case_eps(eps: float) -> Callable[[], tuple[bool, str]]:
    """Tiny or large ε in εγA|A|⁴ (saturating γ < 0, β > 0): uniform state against the ODE
    and a modulated state finite."""

    def fn():
        eq = tdgl.LayeringTDGL(0.5 + 0.2j, 1.0, 1.0 + 0.3j, gamma=-1.0 + 0.1j, eps=eps)
        g = grid_1d(64, 20.0)
        t_end = 20.0
        a0 = 0.1 + 0.05j
        # with tiny ε the cubic blows up (saturation |A|² ~ 1/ε) – stop at a bound
        bound = 1e6
        try:
            res = tdgl.solve(
                eq,
                field(g, np.full(64, a0)),
                t_end,
                tolerance=1e-10,
                amplitude_bound=bound,
                max_steps=20_000,
            )
        except tdgl.BlowUpError as err:
            return finite(err.state.data), (
                f"ε = {eps:g}: BlowUpError at t = {err.t:.4g} ({str(err)[10:90]}…)"
            )
        exact = landau_ode(eq, a0, (0, t_end), rtol=1e-13)
        rel = np.abs(res.data - exact).max() / abs(exact)
        return rel < 1e-7, f"ε = {eps:g}: |A| = {abs(exact):.3g}, rel. error {rel:.1e}"

    return fn


def case_random(examples: int, seed: int = 0) -> Callable[[], tuple[bool, str]]:
    """Random complex coefficients drawn by hypothesis (1D uniform and modulated states):
    every draw must give a result matching the ODE (uniform part) or a clear own error."""

    def fn():
        from hypothesis import HealthCheck, given, settings
        from hypothesis import strategies as st

        tally: dict[str, int] = {}
        problems: list[str] = []
        num = st.floats(-3, 3, allow_nan=False)
        pos = st.floats(1e-3, 10, allow_nan=False)

        @settings(
            max_examples=examples,
            deadline=None,
            database=None,
            derandomize=True,
            suppress_health_check=list(HealthCheck),
        )
        @given(
            sr=num,
            si=num,
            dr=pos,
            di=num,
            br=num,
            bi=num,
            gr=num,
            gi=num,
            eps=st.sampled_from([0.0, 1e-6, 0.01, 1.0, 100.0]),
            a0=st.floats(1e-3, 2.0),
            mod=st.floats(0, 0.5),
        )
        def draw(sr, si, dr, di, br, bi, gr, gi, eps, a0, mod):
            eq = tdgl.LayeringTDGL(
                sr + 1j * si, dr + 1j * di, br + 1j * bi, gamma=gr + 1j * gi, eps=eps
            )
            g = grid_1d(32, 10.0)
            z = g.axes_coords[0]
            data = a0 * (1 + mod * np.cos(2 * np.pi * z / 10)) + 0j
            try:
                # a step budget: a draw whose dynamics needs more steps (fast nonlinear phase
                # rotation, e.g. ε|γ||A|⁴ ≫ 1) must end in the solver's own error, not run on
                res = tdgl.solve(
                    eq, field(g, data), 2.0, tolerance=1e-7, amplitude_bound=1e4, max_steps=20_000
                )
                if not finite(res.data):
                    problems.append(f"NaN for {eq.expression}")
                    key = "NaN"
                elif mod == 0:
                    exact = landau_ode(eq, complex(a0), (0, 2.0))
                    rel = abs(res.data[0] - exact) / max(abs(exact), 1e-12)
                    key = "matches ODE" if rel < 1e-4 else "MISMATCH"
                    if rel >= 1e-4:
                        problems.append(f"ODE mismatch {rel:.1e} for {eq.expression}")
                else:
                    key = "finite result"
            except tdgl.BlowUpError:
                key = "BlowUpError"
            except tdgl.IllPosedError:
                key = "IllPosedError"
            except Exception as err:
                key = f"{type(err).__name__}"
                problems.append(f"{type(err).__name__}: {err} for {eq.expression}")
            tally[key] = tally.get(key, 0) + 1

        draw()
        detail = ", ".join(f"{k}: {v}" for k, v in sorted(tally.items()))
        if problems:
            detail += " | " + problems[0][:100]
        return not problems, detail

    return fn


def cases(quick: bool) -> list[tuple[str, str, Callable[[], tuple[bool, str]], bool, bool]]:
    """(case, solver, function, judged, fast) for every case."""
    big = (256,) if quick else (256, 512, 1024)
    out = [
        (
            f"stiffness: grid {n}² (2D, spectral |L|max ≈ {2 * (np.pi * n / 32) ** 2:.0e})",
            "etdrk4",
            case_stiff_grid(n),
            True,
            n <= 256,
        )
        for n in big
    ]
    out += [
        ("stiffness: d = 1e6", "etdrk4", case_large_d(1e6), True, True),
        (
            "stiffness: explicit Euler at dt = 0.01 > 2Δ²/4d",
            "py-pde euler",
            case_pypde_unstable_euler(),
            False,
            False,
        ),
        (
            "blow-up: cubic β = 2, to 0.999 t* then past it",
            "etdrk4",
            case_blow_up_approach(2.0, False),
            True,
            True,
        ),
        ("blow-up: quintic εγ = 0.5 > 0", "etdrk4", case_blow_up_approach(0.5, True), True, True),
        (
            "d̄1 < 0 on [0.35, t_safe]: run from τ = 0",
            "etdrk4",
            case_granular_from_zero(),
            True,
            True,
        ),
        (
            "d̄1, d̄2 poles + negative stretch, allow_illposed, τ ∈ [0, 1.2]",
            "etdrk4",
            case_granular_allow_illposed((0.0, 1.2)),
            True,
            True,
        ),
        (
            "d̄1, d̄2 poles only, allow_illposed, τ ∈ [0.355, 0.41]",
            "etdrk4",
            case_granular_allow_illposed((0.355, 0.41)),
            True,
            True,
        ),
        (
            "d̄1, d̄2 poles, τ ∈ [0.3, 0.45]",
            "py-pde runge-kutta",
            case_pypde_through_poles(),
            False,
            False,
        ),
        (
            "long run τ = 1e6, granular σ_c, saturating β = −β̄",
            "etdrk4",
            case_long_run(True),
            True,
            True,
        ),
        (
            "long run τ = 1e6, granular σ_c, β̄ > 0 (blow-up)",
            "etdrk4",
            case_long_run(False),
            True,
            True,
        ),
        ("tiny ε = 1e-12", "etdrk4", case_eps(1e-12), True, True),
        ("tiny ε = 1e-6", "etdrk4", case_eps(1e-6), True, True),
        ("large ε = 1e4", "etdrk4", case_eps(1e4), True, True),
        (
            f"random coefficients (hypothesis, {30 if quick else 200} draws)",
            "etdrk4",
            case_random(30 if quick else 200),
            True,
            quick,
        ),
    ]
    return out
