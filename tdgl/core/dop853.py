r"""DOP853 on the Fourier-space TDGL system: the explicit alternative to ETDRK4 for non-stiff runs.

Design note
-----------
*Method.* ``∂τ Â = L(τ) Â + N̂(A)`` (:mod:`tdgl.core.spectral`, the same semi-discrete system
ETDRK4 advances: same symbols, same FFTs, same real or complex arithmetic) is handed to scipy's
``DOP853`` (Dormand–Prince 8(5,3), 12 function evaluations per step, two FFTs each) and stepped
one step at a time, so that every accepted step is checked like an ETDRK4 step
(``amplitude_bound``, ``stop_amplitude``, non-finite values, ``max_steps``, step collapse).

*Error control.* scipy's norm is the RMS over the Fourier coefficients of
``err / (atol + rtol |Â|)``. With ``rtol`` at its floor (100 ε) and
``atol = tolerance · max|A| · √M`` (M grid points; Parseval: the RMS of the unnormalised
coefficients is √M times the RMS in physical space) a step is accepted when its estimated
local error is below ``tolerance · max|A|`` in the RMS over the grid: the same relative scale
as ETDRK4's max-norm test, and ``atol`` follows max|A| step by step.

*Stability.* An explicit method is stable on ``∂τÂ = LÂ`` while every ``hλ`` (λ the entries of
L with Re λ < 0) lies in its stability region. :func:`stability_radius` is the distance from 0
to the boundary of DOP853's region along the rays of the left half-plane (its minimum, 5.96,
on the imaginary axis; 6.39 on the negative real axis), computed from scipy's Butcher tableau;
:func:`stable_step` = that radius over max|λ|. Beyond it DOP853 takes steps at the stability
limit however loose the tolerance: the problem is stiff, and ETDRK4 (exact on L) is the method.

*References.* E. Hairer, S. P. Nørsett and G. Wanner, Solving Ordinary Differential Equations I
(Springer, 1993), Section II.10 (DOP853); scipy.integrate.DOP853.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.integrate import DOP853

from .errors import BlowUpError
from .etdrk4 import StepControl, check_amplitude
from .kernels import max_abs
from .spectral import SpectralProblem
from .wellposedness import evaluate

FUNCTION_EVALUATIONS = DOP853.n_stages
"""Right-hand sides per DOP853 step (first same as last): two FFTs each."""
_RTOL = 100 * np.finfo(float).eps
"""scipy's floor of rtol: the control is by atol (see the design note)."""


@functools.cache
def stability_radius() -> float:
    """The smallest distance from 0 to the boundary of DOP853's stability region along the rays
    of the closed left half-plane (from the stability polynomial of scipy's tableau)."""
    s = DOP853.n_stages
    a, b = DOP853.A[:s, :s], DOP853.B[:s]
    ones = np.ones(s)

    def amplification(z: complex) -> float:
        return abs(1 + z * b @ np.linalg.solve(np.eye(s) - z * a, ones))

    radii = []
    for angle in np.linspace(0.5 * math.pi, math.pi, 33):
        ray = np.exp(1j * angle)
        r = np.linspace(1e-3, 12.0, 2400)
        inside = np.array([amplification(x * ray) <= 1 + 1e-12 for x in r])
        lo = r[np.argmin(inside) - 1]  # the last point inside before the first exit
        hi = lo + (r[1] - r[0])
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if amplification(mid * ray) <= 1 + 1e-12 else (lo, mid)
        radii.append(lo)
    return float(min(radii))


def stable_step(linear: np.ndarray) -> float:
    """The largest DOP853 step that is stable on ``∂τÂ = LÂ`` (entries of L with Re < 0 only;
    ``inf`` if there are none)."""
    damped = np.abs(linear[np.real(linear) < 0])
    if damped.size == 0:
        return math.inf
    return stability_radius() / float(damped.max())


class DOP853Stepper:
    """scipy's DOP853 on one spectral problem, with the checks of the ETDRK4 driver.

    Args:
        problem: the Fourier-space equation.
        control: step-size options (tolerance relative to max|A|, bounds, max_steps; adaptive).
        info: a dictionary that receives counters (steps, rejected steps, evaluations).
        drop_time: from this time on the ξ-terms are left out.
        describe_cause: a function of nothing returning the blow-up cause as text.
    """

    description = "DOP853 (scipy.integrate, explicit eighth order) on the Fourier system"

    def __init__(
        self,
        problem: SpectralProblem,
        control: StepControl,
        info: dict[str, Any],
        drop_time: float,
        describe_cause: Callable[[], str],
    ):
        self.problem = problem
        self.control = control
        self.info = info
        self.drop_time = drop_time if problem.has_hybrid_terms else -math.inf
        self.describe_cause = describe_cause
        self.spectral_shape = problem.linear0.shape
        self._amplitude = math.nan
        """max|A| of the last right-hand side's argument (the accepted state, after a step)"""
        for key in ("steps", "steps_rejected", "nonlinear_evaluations"):
            info.setdefault(key, 0)

    def _rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """L(τ)Â + N̂(A), recording max|A|."""
        p = self.problem
        vh = y.reshape(self.spectral_shape)
        out, self._amplitude = p.nonlinear_and_max(p.backward(vh))
        self.info["nonlinear_evaluations"] += 1
        linear = p.linear0
        if p.has_hybrid_terms and t < self.drop_time:
            d1, d2 = evaluate(p.d1, np.array([t]))[0], evaluate(p.d2, np.array([t]))[0]
            linear = linear + d1 * p.s_xx + d2 * p.s_xz
        out += linear * vh
        return out.reshape(-1)

    def advance(
        self, u: np.ndarray, t: float, t_end: float, dt: float
    ) -> tuple[np.ndarray, float, float]:
        """Advance the physical field ``u`` from t to t_end (reached exactly).

        Args:
            u: the field A at t (physical space).
            t: the start time.
            t_end: the end time.
            dt: the first trial step.

        Returns:
            (A at t_end, t_end, the step size to try next).
        """
        control, p = self.control, self.problem
        scale = math.sqrt(u.size)
        amplitude = max_abs(u)
        solver = DOP853(
            self._rhs,
            t,
            p.forward(u).reshape(-1),
            t_end,
            first_step=min(dt, t_end - t, control.dt_max),
            max_step=control.dt_max,
            rtol=_RTOL,
            atol=self._atol(amplitude, scale),
        )
        calls, steps, rejected = (
            self.info["nonlinear_evaluations"],  # after the solver's first evaluation
            self.info["steps"],
            self.info["steps_rejected"],
        )
        t_old, proposed = t, solver.h_abs
        while solver.status == "running":
            t_old, proposed = solver.t, solver.h_abs
            solver.atol = self._atol(amplitude, scale)  # the scale follows max|A| (read per step)
            message = solver.step()
            tries = (self.info["nonlinear_evaluations"] - calls) // FUNCTION_EVALUATIONS
            if solver.status == "failed":
                what = f"the step size collapsed ({message}) at t = {t_old:.6g}"
                self._blow_up(what, t_old, self._physical(solver.y))
            amplitude = self._accept(solver.t, t_old, solver)
            self.info["steps_rejected"] = rejected + tries - (self.info["steps"] - steps)
            done = self.info["steps"] + self.info["steps_rejected"]
            if solver.t < t_end and done >= control.max_steps:
                self._blow_up(
                    f"max_steps = {control.max_steps} steps done by t = {solver.t:.6g} with step "
                    f"size {solver.h_abs:.3g}; raise max_steps or the tolerance",
                    solver.t,
                    self._physical(solver.y),
                )
        u_end = self._physical(solver.y)
        clipped = t_end - t_old < proposed  # a last step cut short to end the segment
        return u_end, t_end, max(solver.h_abs, proposed) if clipped else solver.h_abs

    def _physical(self, y: np.ndarray) -> np.ndarray:
        """A of the solver's flat Fourier vector."""
        return self.problem.backward(y.reshape(self.spectral_shape))

    def _atol(self, amplitude: float, scale: float) -> float:
        return max(1e-300, self.control.tolerance * amplitude * scale)

    def _accept(self, t_new: float, t_old: float, solver: Any) -> float:
        """Check an accepted step (finite, bounds); return max|A| after it."""
        amplitude = self._amplitude
        if not np.isfinite(amplitude) or not np.all(np.isfinite(solver.y)):
            self._blow_up(
                f"non-finite values after a DOP853 step at t = {t_old:.6g}",
                t_old,
                self._physical(solver.y_old),
            )
        self.info["steps"] += 1
        stats = self.info.get("dt_statistics")
        if stats is not None:
            stats.add(t_new - t_old)
        beyond = check_amplitude(
            self.control,
            amplitude,
            t_new,
            lambda: self._physical(solver.y),
            (t_old, lambda: self._physical(solver.y_old)),
        )
        if beyond is not None:
            self._blow_up(beyond, t_new, self._physical(solver.y))
        return amplitude

    def _blow_up(self, what: str, t: float, u: np.ndarray) -> None:
        cause = self.describe_cause()
        raise BlowUpError(f"blow-up: {what}; cause: {cause}", t=t, state=u, cause=cause)
