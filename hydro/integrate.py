"""Time integration of the layering DNS from the slow manifold (Radau IIA, exact Jacobian).

The unknown is the deviation δ = c − c0 from the uniform state in the slow time τ = ε²t, so that
the relative tolerance acts on the perturbation, not on the O(1) base fields, and the absolute
tolerance scales with the initial amplitude and each field's natural size (ν0, ν0θ0^{1/2},
ν0θ0/2). The stiff sound waves (|λ| ≈ 0.1 per unit t at the highest modes against a growth
rate ~1e-8) call for an L-stable implicit method: scipy's Radau, stepped by
:class:`hydro.radau.RadauStepper` (the project's stepper contract; the steps, outputs and stops
of ``solve_ivp``), with the complex-step Jacobian of :meth:`LayeringDNS.jacobian` (exact to
round-off; scipy's finite-difference Jacobian with increments ∝ |δ| makes Radau crawl).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from foundation.stepper import Status

from .blas import one_blas_thread
from .layering_discretisation import LayeringDiscretisation, dense_memory
from .radau import RadauStepper, Stop
from .reduction import LandauCoefficients, landau, slow_manifold

_DEFAULT = object()
RUN_BYTES = 144
"""Peak bytes per entry of the (4N)² Jacobian during a run (134–142 measured with tracemalloc
at N = 64 … 256): the Jacobian, scipy's identity, the real and complex LU factors of Radau and
their temporaries."""
OUTPUT_BYTES = 40
"""Bytes per state entry (4N) and output time (37 measured): the solution, the states and
their primitive fields."""


def run_memory(points: int, outputs: int) -> float:
    """Bytes a run on N = ``points`` with ``outputs`` output times holds at once, at most (the
    dense part and the trajectory added, though the largest dense temporaries are gone
    when the trajectory is converted: 1.45 times the peak measured at N = 64)."""
    return dense_memory(points, RUN_BYTES) + OUTPUT_BYTES * 4.0 * points * outputs


@dataclass(frozen=True)
class DNSRun:
    """A DNS trajectory and its end state.

    Attributes:
        tau: output times τ = ε²t.
        amplitude: Ā(τ), the TDGL's amplitude (:meth:`LayeringDNS.amplitude`).
        growth: d ln|Ā|/dτ at the outputs, exact from the right-hand side.
        nu_max, nu_min, theta_min: extrema of ν and θ at the outputs.
        y: grid (particle diameters).
        nu, u, w, theta: final fields; u is the deviation u − εy from the uniform shear.
        shear_rate: final local shear rate ∂_y u (same unit as ε).
        status: "steady" (end state reached), "tau_end", "nu_max" (max ν crossed the bound,
            stopped there with the state kept) or "failed" (integrator failure, message).
        message: one line saying what happened, including whether ν left g's validity.
        outside_validity: max ν exceeded the top of g(ν)'s range (the closure's
            :attr:`~coefficients.closure.Closure.nu_max`; 0.7 for eq:radial) at some output.
        stats: integrator counters and wall time.
    """

    tau: np.ndarray
    amplitude: np.ndarray
    growth: np.ndarray
    nu_max: np.ndarray
    nu_min: np.ndarray
    theta_min: np.ndarray
    y: np.ndarray
    nu: np.ndarray
    u: np.ndarray
    w: np.ndarray
    theta: np.ndarray
    shear_rate: np.ndarray
    status: str
    message: str
    outside_validity: bool
    stats: dict = field(default_factory=dict)


def _check_positive(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        msg = f"{name} = {value!r} must be a number > 0"
        raise TypeError(msg)
    if not np.isfinite(value) or value <= 0:
        msg = f"{name} = {value!r} must be a finite number > 0"
        raise ValueError(msg)
    return float(value)


@one_blas_thread()
def run(
    dns: LayeringDiscretisation,
    amplitude: float = 0.01,
    tau_end: float = 1.2e5,
    *,
    nu_max: float | object | None = _DEFAULT,
    rtol: float = 1e-7,
    outputs: int = 401,
    steady_tol: float = 1e-3,
    state: np.ndarray | None = None,
    progress: Callable[[float], None] | None = None,
    reduction: Callable[[LayeringDiscretisation], LandauCoefficients] = landau,
) -> DNSRun:
    """Integrate eq:hy1–eq:hy4 from the slow manifold at TDGL amplitude Ā(0) = ``amplitude``.

    Args:
        dns: the discretisation.
        amplitude: Ā(0) > 0 (the slaved quadratic part of :func:`hydro.reduction.slow_manifold`
            is added, so no fast sound wave is excited).
        tau_end: final slow time τ > 0.
        nu_max: stop (status "nu_max", state kept) when max ν reaches it; default the top of
            g(ν)'s range (``dns.closure.nu_max``: 0.7 for eq:radial, the pole for Torquato's
            and Luding's g); ``None`` goes on and flags the result as outside validity.
        rtol: relative tolerance of Radau on the deviation δ (absolute tolerance scaled to the
            initial amplitude).
        outputs: number of equispaced output times.
        steady_tol: stop (status "steady") once the relative rate of change |dδ/dτ|/|δ|
            (weighted by the natural scales) falls below steady_tol × |σ|; on the slow
            manifold near the uniform state it is ≈ |σ|.
        state: start from this flat conservative state instead (amplitude then only scales
            the tolerances).
        progress: called, as the run goes, with the τ where its latest accepted step began,
            and last with the τ the run ends at (for a progress bar: increasing, never
            beyond that end, even where a step overshoots a stopping event).
        reduction: computes the weakly nonlinear reduction of ``dns`` the run starts from
            (its σ and slow manifold), after the checks; default :func:`hydro.reduction.landau`
            (:meth:`hydro.dns.LayeringDNS.run` passes its cached ``LayeringDNS.landau``).

    Returns:
        :class:`DNSRun`.

    Raises:
        ValueError: naming the argument, for bad values, and for a run needing more than
            ``dns.max_memory`` (:func:`run_memory`: ``points`` for the dense part,
            ``outputs`` for the stored trajectory), before anything is allocated.

    The dense linear algebra runs on one BLAS thread (:mod:`hydro.blas`).
    """
    amplitude = _check_positive("amplitude", amplitude)
    tau_end = _check_positive("tau_end", tau_end)
    rtol = _check_positive("rtol", rtol)
    top = dns.closure.nu_max
    if nu_max is _DEFAULT:
        nu_max = top
    if nu_max is not None:
        nu_max = _check_positive("nu_max", nu_max)
        if nu_max <= dns.nu0:
            msg = f"nu_max = {nu_max!r} must exceed nu0 = {dns.nu0!r}"
            raise ValueError(msg)
    if not isinstance(outputs, int) or outputs < 2:
        msg = f"outputs = {outputs!r} must be an integer ≥ 2"
        raise ValueError(msg)
    dns.check_memory(dense_memory(dns.points, RUN_BYTES))
    dns.check_memory(run_memory(dns.points, outputs), "outputs", outputs, "use fewer outputs")
    lc = reduction(dns)
    z0 = dns.uniform_state()
    z_start = slow_manifold(dns, lc, amplitude) if state is None else np.asarray(state, float)
    prim0 = dns.primitive(z_start)
    if np.any(prim0[0] <= 0) or np.any(prim0[3] <= 0):
        msg = f"amplitude = {amplitude!r} makes ν or θ non-positive; use a smaller amplitude"
        raise ValueError(msg)
    eps2 = dns.eps**2
    sigma = abs(lc.sigma)
    weights = 1.0 / np.repeat(dns.scales, dns.points)
    atol = rtol * np.sqrt(dns.eps) * amplitude / weights

    def fun(_tau: float, delta: np.ndarray) -> np.ndarray:
        return dns.rhs(z0 + delta) / eps2

    def jac(_tau: float, delta: np.ndarray) -> np.ndarray:
        return dns.jacobian(z0 + delta) / eps2

    def hit_nu_max(_tau: float, delta: np.ndarray) -> float:
        return float(np.max(z0[: dns.points] + delta[: dns.points]) - nu_max)

    def steady(_tau: float, delta: np.ndarray) -> float:
        rate = np.linalg.norm(fun(0.0, delta) * weights) / np.linalg.norm(delta * weights)
        return float(rate - steady_tol * sigma)

    stops = [Stop("steady", steady, -1.0)]
    if nu_max is not None:
        stops.insert(0, Stop("nu_max", hit_nu_max, 1.0))
    stepper = RadauStepper(fun, jac, 0.0, z_start - z0, tau_end, rtol=rtol, atol=atol, stops=stops)
    taus: list[float] = []
    states: list[np.ndarray] = []
    start = time.perf_counter()
    for target in np.linspace(0.0, tau_end, outputs):
        outcome = stepper.advance(float(target), progress)
        if outcome.status is Status.FAILED:
            break
        taus.append(stepper.t)  # an output time, or where the run stopped (state kept)
        states.append(z0 + stepper.y)
        if outcome.status is Status.STOPPED:
            break
    wall = time.perf_counter() - start
    if progress is not None:
        progress(taus[-1])
    prims = np.array([dns.primitive(z) for z in states])
    amps = np.array([dns.amplitude(z) for z in states])
    rates = [dns.amplitude_rate(z) / a for z, a in zip(states, amps, strict=True)]
    growth = np.real(rates)
    nu_hi = prims[:, 0].max(axis=1)
    outside = bool(np.any(nu_hi > top))
    if outcome.status is Status.FAILED:
        status, message = "failed", f"Radau failed at τ = {taus[-1]:.6g}: {outcome.message}"
    elif outcome.status is Status.STOPPED:
        status = outcome.message
        message = (
            f"max ν reached nu_max = {nu_max:.6g} at τ = {taus[-1]:.6g}: beyond it g(ν) "
            f"({dns.closure.g_name}) is outside its range; state kept"
            if status == "nu_max"
            else f"steady end state at τ = {taus[-1]:.6g} (relative rate < {steady_tol}·|σ|)"
        )
    else:
        status, message = "tau_end", f"reached τ = {tau_end:.6g}"
    if outside:
        message += (
            f"; max ν = {nu_hi.max():.4f} > {top:.4g}: outside the closure's validity "
            f"({dns.closure.label})"
        )
    final = prims[-1]
    return DNSRun(
        tau=np.array(taus),
        amplitude=amps,
        growth=growth,
        nu_max=nu_hi,
        nu_min=prims[:, 0].min(axis=1),
        theta_min=prims[:, 3].min(axis=1),
        y=dns.y.copy(),
        nu=final[0],
        u=final[1],
        w=final[2],
        theta=final[3],
        shear_rate=dns.eps + dns.grid.derivative(final[1]),
        status=status,
        message=message,
        outside_validity=outside,
        stats={
            "nfev": stepper.statistics.rhs,
            "njev": stepper.statistics.jacobians,
            "nlu": stepper.statistics.factorizations,
            "wall_s": wall,
        },
    )
