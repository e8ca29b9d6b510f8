"""Branches of steady layered states: their onset from uniform shear, and their continuation.

The uniform shear state is a solution for every parameter value. It loses stability to the
box's Fourier mode m (m layers, k = 2πm/L) where the growth rate σ(k) of 𝓛0(0, k) (the DNS's
own 4×4 block, :func:`hydro.steady.growth_rate`) crosses zero: :func:`onsets` finds those
parameter values by bracketing and Brent's method. There a branch of m-layer states bifurcates.
:class:`LayerBranch` starts it a little off the onset, on the side where the numerical reduction
(:func:`hydro.reduction.landau`, static slaving: the right one for a steady amplitude) predicts
a steady amplitude |Ā|² = −σ/β, from the slow manifold of that amplitude, and follows it with
the project's continuation engine (:mod:`continuation`) on :class:`hydro.steady.SteadyLayers`;
or it follows the branch through a given state (a DNS end state, say). Every point is reported
as a :class:`SteadyPoint` with its amplitude, extrema and stability.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from continuation import Continuation, Statistics

from .blas import one_blas_thread
from .reduction import slow_manifold
from .steady import PARAMETERS, Setting, StateSummary, SteadyLayers, growth_rate, summarize

ONSET_SAMPLES = 41
"""Parameter values at which the growth rate is sampled to bracket its zeros."""
CLOSE_TO_POLE = 1e-3
"""A branch whose layer comes this close to the pole of g(ν) (ν = 1 for eq:radial) has run
into it."""


@dataclass(frozen=True)
class Onset:
    """Where the uniform state loses (or regains) stability to the box's mode m.

    Attributes:
        parameter: the continued parameter.
        value: its value at σ(k_m) = 0.
        mode: m.
        slope: dσ/dp there (σ in τ units); > 0 means unstable above ``value``.
    """

    parameter: str
    value: float
    mode: int
    slope: float


def onsets(setting: Setting, parameter: str, bounds: tuple[float, float]) -> list[Onset]:
    """The zeros of σ(k_m) in ``bounds`` for the setting's mode m, in increasing order.

    Args:
        setting: the setting (its mode m).
        parameter: one of :data:`hydro.steady.PARAMETERS`.
        bounds: the parameter interval (low, high).

    Returns:
        Every :class:`Onset` found (sign changes on :data:`ONSET_SAMPLES` samples, refined to
        machine precision).
    """

    def sigma(p: float) -> float:
        return growth_rate(setting.at(parameter, p))

    grid = np.linspace(bounds[0], bounds[1], ONSET_SAMPLES)
    values = np.array([sigma(p) for p in grid])
    found = []
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0):
        root = brentq(sigma, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15, maxiter=200)
        h = 1e-6 * max(abs(root), 1e-12)
        slope = (sigma(root + h) - sigma(root - h)) / (2.0 * h)
        found.append(Onset(parameter, float(root), setting.mode, float(slope)))
    return found


@dataclass(frozen=True)
class SteadyPoint:
    """One point of a branch of steady layered states.

    Attributes:
        parameter: the continued parameter's name.
        value: its value.
        mode: the box mode m the branch bifurcates from.
        z: the state (flat conservative fields, 4N).
        summary: amplitude and extrema (:class:`hydro.steady.StateSummary`).
        stable: no unstable eigenvalue in the layering geometry (None where undecided).
        leading: the eigenvalue of largest real part (τ units, translation removed).
        event: "", "onset", "fold", "branch_point" or "hopf".
    """

    parameter: str
    value: float
    mode: int
    z: np.ndarray
    summary: StateSummary
    stable: bool | None
    leading: complex | None
    event: str = ""


class LayerBranch:
    """The branch of m-layer steady states, as an iterator over :class:`SteadyPoint`.

    Without ``start`` it begins at the onset of the setting's mode m inside ``bounds`` (the
    uniform state there, event "onset"), then the state of amplitude ``amplitude`` a little
    off it, and follows the branch away from the onset. With ``start`` (a state at the
    setting's parameter value) it follows the branch through it in ``direction``.
    Afterwards :attr:`message` says why it ended and :attr:`stats` what it cost.

    Args:
        setting: the setting (e, ν0, ε, box, points, mode, closure).
        parameter: the continued parameter, one of :data:`hydro.steady.PARAMETERS`.
        bounds: the parameter interval.
        start: a state z (flat, 4N) near a steady state, or None (from the onset).
        direction: +1 or −1, the initial direction of the parameter (with ``start``).
        amplitude: |Ā| of the first state off the onset (without ``start``).
        **options: keywords of :class:`continuation.Continuation` (ds, ds_max, max_steps, tol).

    Raises:
        ValueError: no onset of mode m in ``bounds`` (without ``start``), or the start does
            not converge.
    """

    def __init__(
        self,
        setting: Setting,
        parameter: str,
        bounds: tuple[float, float],
        *,
        start: np.ndarray | None = None,
        direction: int = -1,
        amplitude: float = 0.5,
        **options: object,
    ) -> None:
        if parameter not in PARAMETERS:
            msg = f"parameter = {parameter!r} is not one of {tuple(PARAMETERS)}"
            raise ValueError(msg)
        self.parameter, self.bounds = parameter, (float(bounds[0]), float(bounds[1]))
        self.onset: Onset | None = None
        if start is None:
            found = onsets(setting, parameter, self.bounds)
            if not found:
                symbol = PARAMETERS[parameter]
                msg = (
                    f"the uniform state does not change stability to mode m = {setting.mode} "
                    f"for {symbol} in [{bounds[0]:g}, {bounds[1]:g}]: no onset to start from"
                )
                raise ValueError(msg)
            self.onset = found[0]
            value, start, direction = _off_onset(setting, self.onset, amplitude, self.bounds)
            setting = setting.at(parameter, value)
        self.setting = setting
        self.problem = SteadyLayers(setting, parameter, start)
        self._last: SteadyPoint | None = None
        p0 = float(getattr(setting, parameter))
        self._run = Continuation(
            self.problem,
            np.concatenate([start, np.zeros(7)]),
            p0,
            bounds=self.bounds,
            direction=direction,
            **{"ds": 0.01, "ds_max": 0.05, **options},
        )

    @property
    def message(self) -> str:
        """Why the continuation ended (and, where the layer approached the pole of g(ν), that
        g's divergence there is what ended it)."""
        last, closure = self._last, self.setting.closure
        if (
            last is not None
            and last.summary.nu_max > closure.pole - CLOSE_TO_POLE
            and "underflow" in self._run.message
        ):
            return (
                f"{self._run.message}; there ν_max = {last.summary.nu_max:.6f} and θ_min/θ0 = "
                f"{last.summary.theta_min:.2g}: the layer approaches ν = {closure.pole:.4g}, "
                f"where g(ν) ({closure.g_name}) diverges, so the closure ends the branch"
            )
        return self._run.message

    @property
    def stats(self) -> Statistics:
        """Steps, Newton iterations, Jacobians, spectra and wall time."""
        return self._run.stats

    def __iter__(self) -> Iterator[SteadyPoint]:
        mode = self.setting.mode
        if self.onset is not None:
            at = self.setting.at(self.parameter, self.onset.value)
            dns = at.dns()
            z = dns.uniform_state()
            others = [dns.growth_rate(k) for k in range(1, dns.points // 2) if k != mode]
            stable = max(others, default=-np.inf) < 0.0
            yield SteadyPoint(
                self.parameter, self.onset.value, mode, z, summarize(dns, z), stable, 0.0, "onset"
            )
        n = 4 * self.problem.points
        with one_blas_thread():  # dense LU and eigenvalues of (4N)² matrices (hydro.blas)
            yield from self._points(mode, n)

    def _points(self, mode: int, n: int) -> Iterator[SteadyPoint]:
        for point in self._run:
            z = point.u[:n]
            dns = self.problem.dns(point.p)
            self._last = SteadyPoint(
                self.parameter,
                point.p,
                mode,
                z,
                summarize(dns, z),
                point.stable,
                point.leading_eigenvalue,
                point.event,
            )
            yield self._last


def _off_onset(
    setting: Setting, onset: Onset, amplitude: float, bounds: tuple[float, float]
) -> tuple[float, np.ndarray, int]:
    """The parameter value, guess and direction of the first state off the onset.

    Near the onset σ ≈ σ'·(p − p_c), and the steady amplitude of the reduction is
    |Ā|² = −σ/β_static, so the state of amplitude Ā lies at p = p_c − β Ā²/σ'.
    """
    at = setting.at(onset.parameter, onset.value).dns()
    beta = at.landau().beta_static
    shift = -beta * amplitude**2 / onset.slope
    value = onset.value + shift
    if not bounds[0] <= value <= bounds[1]:
        symbol = PARAMETERS[onset.parameter]
        msg = (
            f"the branch of mode m = {setting.mode} starts at {symbol} = {onset.value:.6g} "
            f"towards {value:.6g}, outside [{bounds[0]:g}, {bounds[1]:g}]: widen the range"
        )
        raise ValueError(msg)
    dns = setting.at(onset.parameter, value).dns()
    guess = slow_manifold(dns, dns.landau(), amplitude)
    return value, guess, 1 if shift > 0 else -1
