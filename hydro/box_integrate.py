"""Time integration of the shearing box: Rosenbrock–W methods with per-mode 4×4 solves.

A W-method (:mod:`hydro.rosenbrock`) is linearly implicit and keeps its order for any matrix
W. Here W is the exact Jacobian of the uniform state, block diagonal in the sheared Fourier
modes: the 4×4 block of each mode at the middle of the step (:meth:`hydro.box_discretisation.
BoxDiscretisation.blocks`, 𝓛0 at the Kelvin wavevector), so that the stiff linear dynamics —
sound, diffusion, the shear of every mode — is implicit and each stage costs one batched 4×4
product (the inverses of I − γhW are formed once per step). The embedded solution gives the
error estimate, measured against ``rtol`` times the size of the deviation from the uniform
state (fields weighted by their natural scales) plus ``atol`` per mode
(:attr:`BoxStepper.error_norm`); the step is controlled by the project's one rule for a pair
of orders (p, p − 1), :func:`foundation.stepper.step_factor` with its constants.
:data:`SCHEME` (ROS34PW2, order 3) is the default, chosen by the measurements in
docs/hydro.md; ROS2 (order 2) and ROS34PRw (order 3, built for the Prothero–Robinson test) are
the alternatives. ROS34PRw is a Rosenbrock method, not a W-method: its order needs W = ∂F/∂y
and ∂F/∂τ, which the box supplies for the linear part at the uniform state
(:meth:`~hydro.box_discretisation.BoxDiscretisation.block_rate`; exact on the k_x = 0 row and
near the uniform state, not for the k_x ≠ 0 rows about a layer).

Which modes a step integrates (docs/hydro.md, "Benchmark"):

* those in the band (the 2/3 rule on the physical wavevector, which the shear moves) at its
  start and at its end, hence throughout, for all of its stages; the modes that leave the band
  within the step are held and zeroed after it. So each step integrates one smooth system, and
  a mode leaving the band is not a discontinuity within a step (which the error estimate
  resolved by rejecting steps at every crossing: 306 of 1243 trial steps in the 32 × 64
  transient to τ = 2; 5 of 770 now);
* of those, the modes whose block changes by at most :data:`SWEEP` over the step,
  h·max|B_k(S_end) − B_k(S_start)| ≤ 1. A mode sheared further within one step is held for
  that step, and the change it did not make, h·F_k, is added to the error estimate: W (the
  block at the middle of the step) is no Jacobian for such a mode, the W-method's explicit
  part h(B_k(S_i) − W) is not small, and the step amplified even round-off (×10¹⁹ at 128²,
  τ = 8, h = 0.1: 600 trial steps, 80 % rejected, for τ ∈ [8, 30]; 50 now). Where such a mode
  carries something the error estimate shrinks the step until it is integrated again.

After every accepted step the strain is brought back to |S| ≤ L_x/(2L_y)
by a remap by the nearest whole number of box lengths (exact); steps end on the requested
output times.
:class:`BoxStepper` is the box's :class:`foundation.stepper.Stepper`; each method of
:data:`hydro.rosenbrock.TABLEAUS` is registered in :data:`foundation.stepper.STEPPERS`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from foundation.checks import real_scalar
from foundation.renames import renamed
from foundation.stepper import REACHED, Outcome, Statistics, Status, Stepper, register, step_factor

from .box_discretisation import FIELDS, BoxDiscretisation
from .rosenbrock import TABLEAUS, step

SCHEME = "ROS34PW2"
"""The default Rosenbrock–W scheme (:data:`hydro.rosenbrock.TABLEAUS`)."""
SWEEP = 1.0
"""A mode whose block changes by more than this over a step, h·max|B_k(S_end) − B_k(S_start)|,
is frozen in that step (module docstring)."""
STEP_FLOOR = 1e-12
"""A step below this fraction of max(1, |target|) ends the advance as failed (the step
collapsed)."""
LAYER = 1e-2
"""Relative departure of the x-averaged ν or θ from ν0, θ0 above which the k_x = 0 row of W is
the column's exact dense Jacobian (:class:`_MeanColumn`); below it the uniform-state blocks
are that Jacobian to this accuracy, and the dense one (most of a step's cost at 128²:
benchmarks/shearing_box.py) is skipped."""


@dataclass(frozen=True)
class BoxRun:
    """A shearing-box run.

    Attributes:
        tau: the output times τ = ε²t.
        nu, u, w, theta: the primitive deviations (ν − ν0, u − εy, w, θ − θ0) in the
            laboratory frame on :meth:`BoxDiscretisation.grid`, shape (len(tau), N_x, N_y).
        status: "tau_end", "failed" (a non-physical state, or the step collapsed) or
            "interrupted" (Ctrl-C: the outputs reached so far).
        message: one line saying what happened.
        stats: steps, rejected steps, right-hand sides, block evaluations, remaps, wall time.
    """

    tau: np.ndarray
    nu: np.ndarray
    u: np.ndarray
    w: np.ndarray
    theta: np.ndarray
    status: str
    message: str
    stats: dict = field(default_factory=dict)


def _apply(inverse: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """The per-mode 4×4 matrices (kx, ky, 4, 4) applied to a state (4, kx, ky)."""
    return np.einsum("xyab,bxy->axy", inverse, vector)


@dataclass
class BoxStatistics(Statistics):
    """The contract's counters and the box's own."""

    blocks: int = 0
    """evaluations of the per-mode 4×4 blocks of W (one per trial step)"""
    remaps: int = 0
    """remaps of the strain by whole box lengths"""
    dense: int = 0
    """trial steps with the dense column of :class:`_MeanColumn`"""


class BoxStepper(Stepper):
    """The adaptive integration of one box, advanced to one target time after another.

    Its state — τ, the spectra of c − c0, the strain S since the last remap and the next trial
    step h — is all the integration depends on: a stepper rebuilt from a stored state
    (:meth:`state`) takes exactly the steps the original would have taken (the right-hand side
    at the state and W are recomputed from it), which is what makes a stored run resumable.

    Args:
        box: the discretisation.
        spectra: the spectra of c − c0 (:meth:`BoxDiscretisation.conservative`) at τ.
        tau: the time τ = ε²t of ``spectra``.
        strain: S at τ (0 where the laboratory and sheared grids coincide).
        h: the first trial step (> 0).
        rtol: relative tolerance (of the deviation from uniform shear).
        atol: absolute tolerance (in units of the fields' natural scales, per mode).
        scheme: the Rosenbrock–W scheme, a name of :data:`hydro.rosenbrock.TABLEAUS`.

    Attributes:
        statistics: steps, rejected steps, right-hand sides, block evaluations, remaps, steps
            with the dense column of :class:`_MeanColumn` and wall time so far.
    """

    error_norm = (
        "weighted RMS over the modes, rtol·‖y‖ + atol·√M (fields scaled by their natural "
        "sizes; the estimate filtered by (I − γhW)⁻¹)"
    )

    def __init__(
        self,
        box: BoxDiscretisation,
        spectra: np.ndarray,
        *,
        tau: float = 0.0,
        strain: float = 0.0,
        h: float,
        rtol: float = 1e-6,
        atol: float = 1e-12,
        scheme: str = SCHEME,
    ) -> None:
        if scheme not in TABLEAUS:
            msg = f"scheme = {scheme!r} is not one of {tuple(TABLEAUS)}"
            raise ValueError(msg)
        self.box, self.tableau, self.name = box, TABLEAUS[scheme], scheme
        self.rtol = real_scalar("rtol", rtol, positive=True)
        self.atol = real_scalar("atol", atol, positive=True)
        self.tau = real_scalar("tau", tau)
        self.strain = real_scalar("strain", strain)
        self.h = real_scalar("h", h, positive=True)
        self.spectra = np.array(spectra, dtype=complex)
        self.statistics = BoxStatistics()
        self._f0: np.ndarray | None = None

    @property
    def t(self) -> float:
        """τ of the current state."""
        return self.tau

    @property
    def y(self) -> np.ndarray:
        """The spectra of c − c0 of the current state (on the sheared grid of :attr:`strain`)."""
        return self.spectra

    @property
    def dt_next(self) -> float:
        return self.h

    @property
    def stats(self) -> dict[str, int]:
        """The counters of :attr:`statistics` but the wall time, by name (the application's
        reading)."""
        counts = self.statistics.as_dict()
        del counts["wall"]
        return counts

    def state(self) -> tuple[float, np.ndarray, float, float]:
        """(τ, spectra, S, next trial step h): what a resumed stepper starts from."""
        return self.tau, self.spectra, self.strain, self.h

    def relative_rate(self) -> float:
        """‖d(c − c0)/dτ‖/‖c − c0‖ of the current state in the sheared frame (the spectra's own
        rate of change; fields weighted by their natural scales; 0 at the uniform state): what
        a steady-state criterion compares with a rate."""
        if self._f0 is None:
            self._f0 = self.box.rhs(self.spectra, self.strain)
            self.statistics.rhs += 1
        weights = 1.0 / self.box.scales[:, None, None]
        size = np.sqrt(np.sum(np.abs(self.spectra * weights) ** 2))
        rate = np.sqrt(np.sum(np.abs(self._f0 * weights) ** 2))
        return float(rate / size) if size > 0 else 0.0

    def primitive(self) -> dict[str, np.ndarray]:
        """The primitive deviations of the current state on the laboratory grid."""
        return self.box.primitive(self.spectra, self.strain)

    def advance(self, t_target: float, progress: Callable[[float], None] | None = None) -> Outcome:
        """Step until τ = ``t_target`` (the last step ends on it).

        Args:
            t_target: the time to reach (≥ τ).
            progress: called with τ after every accepted step.

        Returns:
            :data:`~foundation.stepper.REACHED`, or ``(FAILED, why)``: a non-physical state or
            a step collapsed below :data:`STEP_FLOOR` of the time; the state is then the last
            accepted one. A KeyboardInterrupt leaves the state of the last accepted step.
        """
        started = time.perf_counter()
        try:
            return self._advance(t_target, progress)
        finally:
            self.statistics.wall += time.perf_counter() - started

    def _advance(self, target: float, progress: Callable[[float], None] | None) -> Outcome:
        box, tableau, grid, stats = self.box, self.tableau, self.box.grid_, self.statistics
        weights = 1.0 / box.scales[:, None, None]
        count = float(np.sqrt(self.spectra[0].size))
        eye = np.eye(4)
        floor = STEP_FLOOR * max(abs(target), 1.0)
        if self._f0 is None:
            self._f0 = box.rhs(self.spectra, self.strain)
            stats.rhs += 1
        while self.tau < target - 1e-14 * max(abs(target), 1.0):
            tau, y, strain = self.tau, self.spectra, self.strain
            h = min(self.h, target - tau)
            end_strain = strain + h / box.eps
            w = box.blocks(strain + 0.5 * h / box.eps)
            inverse = np.linalg.inv(eye - tableau.gamma * h * w)
            column = _MeanColumn.where_needed(box, y, tableau.gamma * h)
            stats.blocks += 1
            stats.dense += isinstance(column, _MeanColumn)

            band = grid.mask(strain) & grid.mask(end_strain)  # in the band all the step
            sweep = h * np.abs(box.blocks(end_strain) - box.blocks(strain)).max(axis=(-2, -1))
            keep = band & (sweep <= SWEEP)
            frozen = band & ~keep

            def rhs(
                t: float, state: np.ndarray, s0: float = strain, t0: float = tau, m=keep
            ) -> np.ndarray:
                return box.rhs(state, s0 + (t - t0) / box.eps, mask=m)

            with np.errstate(all="ignore"):  # a non-finite stage is a rejected step (below)
                new, error = step(
                    tableau, rhs, tau, y, h,
                    lambda v, m=inverse, c=column: c.solve(v, _apply(m, v)),
                    lambda v, m=w, c=column: c.multiply(v, _apply(m, v)),
                    first=self._f0 * keep,
                    time_derivative=None if tableau.w_method else _apply(
                        box.block_rate(strain), y
                    ),
                )  # fmt: skip
            stats.rhs += tableau.stages - 1
            new = new * grid.mask(end_strain)
            error = column.solve(error, _apply(inverse, error))  # stiff parts filtered out
            error = error + h * self._f0 * frozen  # the change the frozen modes did not make
            size = np.sqrt(np.sum(np.abs(y * weights) ** 2))
            norm = np.sqrt(np.sum(np.abs(error * weights) ** 2)) / (
                self.rtol * size + self.atol * count
            )
            reason = None if norm <= 1.0 else "the step collapsed"
            if reason is None:
                reason = _unphysical(box, new)
            if reason is not None:
                stats.rejected += 1
                self.h = h * step_factor(norm, tableau.order, accepted=False)
                if self.h < floor:
                    return Outcome(Status.FAILED, f"{reason} at τ = {tau:.6g}")
                continue
            lengths = int(np.rint(end_strain / grid.remap_strain))
            if lengths:
                new = grid.remap(new, lengths)
                end_strain -= lengths * grid.remap_strain
                stats.remaps += 1
            grown = step_factor(norm, tableau.order, accepted=True)
            self.tau, self.spectra, self.strain, self.h = tau + h, new, end_strain, h * grown
            self._f0 = None  # the state changed: its right-hand side is stale until computed
            stats.steps += 1
            if progress is not None:
                progress(self.tau)
            self._f0 = box.rhs(self.spectra, self.strain)
            stats.rhs += 1
        return REACHED


for _name in TABLEAUS:
    register(_name, BoxStepper)


def run(
    box: BoxDiscretisation,
    initial: dict[str, np.ndarray],
    tau_end: float,
    outputs: list[float] | np.ndarray,
    *,
    rtol: float = 1e-6,
    atol: float = 1e-12,
    h0: float | None = None,
    scheme: str = SCHEME,
    progress: Callable[[float], None] | None = None,
    method: str | None = None,
) -> BoxRun:
    """Integrate from the primitive deviations ``initial`` (laboratory frame, τ = 0) to
    ``tau_end``, storing the fields at ``outputs`` (ascending, in [0, tau_end]); the steps
    are those of one :class:`BoxStepper` advanced to each output time in turn.

    Args:
        box: the discretisation.
        initial: deviations by name (:data:`hydro.box_discretisation.FIELDS`; missing ones zero).
        tau_end: the final τ > 0.
        outputs: the output times.
        rtol: relative tolerance (of the deviation from uniform shear).
        atol: absolute tolerance (in units of the fields' natural scales, per mode).
        h0: the first step (default 1e-4 of the span).
        scheme: the Rosenbrock–W scheme, a name of :data:`hydro.rosenbrock.TABLEAUS`.
        progress: called with τ after every accepted step.
        method: the old spelling of ``scheme`` (a :class:`~foundation.renames.RenamedWarning`).

    Returns:
        :class:`BoxRun`.
    """
    if method is not None:
        renamed("method=", "scheme=")
        scheme = method
    tau_end = real_scalar("tau_end", tau_end, positive=True)
    times = np.asarray(outputs, dtype=float)
    if times.ndim != 1 or times.size == 0 or np.any(np.diff(times) < 0):
        msg = f"outputs must be an ascending 1-D list of times, got {outputs!r}"
        raise ValueError(msg)
    if times[0] < 0 or times[-1] > tau_end or not np.all(np.isfinite(times)):
        msg = (
            f"outputs must lie in [0, tau_end = {tau_end:g}], got {times.min():g} … "
            f"{times.max():g}"
        )
        raise ValueError(msg)
    h = real_scalar("h0", h0, positive=True) if h0 is not None else 1e-4 * tau_end
    stepper = BoxStepper(box, box.conservative(initial), h=h, rtol=rtol, atol=atol, scheme=scheme)
    frames: list[dict[str, np.ndarray]] = []
    status, message = "tau_end", f"reached τ = {tau_end:.6g}"
    started = time.perf_counter()
    try:
        for target in [*times, tau_end]:
            outcome = stepper.advance(float(target), progress)
            if not outcome.reached:
                status, message = outcome.status.value, outcome.message
                break
            if len(frames) < times.size:
                frames.append(stepper.primitive())
    except KeyboardInterrupt:
        status, message = "interrupted", f"interrupted (Ctrl-C) at τ = {stepper.tau:.6g}"
    stats = {**stepper.stats, "wall_s": time.perf_counter() - started}
    fields = {n: np.array([f[n] for f in frames]) for n in FIELDS}
    tau = times[: len(frames)]
    return BoxRun(tau, **fields, status=status, message=message, stats=stats)


class _MeanColumn:
    """W on the k_x = 0 row: the exact Jacobian of the x-averaged state (the layering
    geometry's, :meth:`LayeringDNS.jacobian`, dense in y; the row keeps every k_y, so this
    is the Jacobian of the system the box integrates, :mod:`hydro.sheared_grid`), so that a
    layer's own stiffness (sound and diffusion where ν and θ differ by O(1) from ν0, θ0) is
    implicit too; the other rows keep the uniform-state blocks."""

    def __init__(self, box: BoxDiscretisation, mean: np.ndarray, gamma_h: float) -> None:
        self.box = box
        self.jacobian = box.column.jacobian(mean) / box.eps**2
        size = self.jacobian.shape[0]
        self.lu = scipy.linalg.lu_factor(np.eye(size) - gamma_h * self.jacobian)

    @classmethod
    def where_needed(
        cls, box: BoxDiscretisation, spectra: np.ndarray, gamma_h: float
    ) -> _MeanColumn | _UniformColumn:
        """The dense column where the x-mean state departs from uniform by more than
        :data:`LAYER`, else the blocks alone."""
        mean = box.mean_state(spectra)
        nu, _, _, energy = mean.reshape(4, -1)
        theta = 2.0 * energy / nu
        departure = max(np.abs(nu / box.nu0 - 1).max(), np.abs(theta / box.theta0 - 1).max())
        return cls(box, mean, gamma_h) if departure > LAYER else _UniformColumn()

    def _physical(self, row: np.ndarray) -> np.ndarray:
        return np.fft.ifft(row, axis=-1).reshape(-1)

    def _spectral(self, values: np.ndarray) -> np.ndarray:
        return np.fft.fft(values.reshape(4, -1), axis=-1)

    def solve(self, v: np.ndarray, others: np.ndarray) -> np.ndarray:
        """(I − γhW)⁻¹ v: the dense solve on the k_x = 0 row, ``others`` elsewhere."""
        row = self._physical(v[:, 0, :])
        solved = scipy.linalg.lu_solve(
            self.lu, row.real, check_finite=False
        ) + 1j * scipy.linalg.lu_solve(self.lu, row.imag, check_finite=False)
        others[:, 0, :] = self._spectral(solved)
        return others

    def multiply(self, v: np.ndarray, others: np.ndarray) -> np.ndarray:
        """W v: the Jacobian on the k_x = 0 row, ``others`` elsewhere."""
        row = self._physical(v[:, 0, :])
        others[:, 0, :] = self._spectral(self.jacobian @ row)
        return others


class _UniformColumn:
    """W on the k_x = 0 row: the uniform-state blocks, as on every other row."""

    @staticmethod
    def solve(_v: np.ndarray, others: np.ndarray) -> np.ndarray:
        return others

    @staticmethod
    def multiply(_v: np.ndarray, others: np.ndarray) -> np.ndarray:
        return others


def _unphysical(box: BoxDiscretisation, spectra: np.ndarray) -> str | None:
    """Why the state is not physical (ν outside (0, pole of g), θ ≤ 0), or None."""
    c = box.grid_.inverse(spectra) + box.base[:, None, None]
    if not np.all(np.isfinite(c)):
        return "a non-finite state"
    pole = box.flow.closure.pole
    if np.any(c[0] <= 0.0) or np.any(c[0] >= pole):
        return f"ν left (0, {pole:.6g}), the pole of g = {box.flow.closure.g_name}"
    if np.any(c[3] <= 0.0):
        return "θ ≤ 0"
    return None
