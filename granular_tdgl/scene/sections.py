"""The sections every scene has, whatever its job: model, equation, domain, initial, time,
solver, stop and output (:mod:`.tdgl` and :mod:`.box` add what only their kind uses)."""

from __future__ import annotations

from dataclasses import dataclass

from coefficients.closure import Closure


class SceneError(ValueError):
    """A scene value is missing, unknown or out of range; the message names the key."""


@dataclass(frozen=True)
class Model:
    """The model: granular parameters (eq:theta0, Table 1) or explicit TDGL coefficients.

    Args:
        kind: "granular" (coefficients from :class:`~coefficients.GranularShear`) or
            "coefficients" (the numbers below).
        e: restitution coefficient (granular).
        nu0: mean area fraction ν0 (granular; for "coefficients" only used, if given, to
            reconstruct ν).
        eps: ε, the shear rate; multiplies the quintic term (eq:GL5_red).
        route: route of the granular coefficients: "analytic", "numeric", "integrated"
            (the paper's definitions, docs/errata.md), or "hydro-reduction" (those the
            hydrodynamics implies, from its numerical weakly nonlinear reduction:
            :func:`hydro.tdgl_coefficients`).
        q: layering wave number at which the granular coefficients are evaluated (default
            q_c; needed where the layering mode is stable and there is no q_c); the carrier
            is then e^{i q ζ} and the critical wavelength unit 2π/q.
        sigma, d, beta, gamma: σ_c, d̄, β̄, γ̄ ("coefficients").
        d1, d2: constant d̄1, d̄2 of the hybrid equation ("coefficients").
        q_c, nu_q: carrier wave number and density component of φ^L_qc, to reconstruct ν
            for "coefficients" (with nu0).
        g: the contact value g(ν) of the granular model ("henderson", eq:radial, default;
            "scaled-particle", "torquato", "luding"); ν0 lies below the top of its range.
        transport: its transport functions and dissipation ("paper", Table 1 and eq:chi,
            default; "garzo-dufty"), :class:`coefficients.Closure`.
    """

    kind: str = "granular"
    e: float = 0.99
    nu0: float | None = 0.4
    eps: float = 0.01
    route: str = "analytic"
    q: float | None = None
    sigma: float = 1.0
    d: float = 1.0
    beta: float = -1.0
    gamma: float = 0.0
    d1: float = 0.0
    d2: float = 0.0
    q_c: float | None = None
    nu_q: float | None = None
    g: str = "henderson"
    transport: str = "paper"

    @property
    def closure(self) -> Closure:
        """The constitutive closure of the granular model."""
        return Closure(self.g, self.transport)


@dataclass(frozen=True)
class Equation:
    """What is solved.

    Args:
        kind: "layering" (1D, eq:red_TDGL3_layer / eq:GL5_red), "hybrid" (2D,
            eq:hybrid_GL3_red / eq:hybrid_GL5_red) or "shearing-box" (no TDGL: the
            hydrodynamics eq:hy1–eq:hy4 themselves in a 2D Lees–Edwards box,
            :class:`hydro.ShearingBoxDNS`; docs/scenes.md).
    """

    kind: str = "hybrid"


@dataclass(frozen=True)
class Domain:
    """The periodic domain in the slow variables (ξ, ζ) = ε(x, y) (1D: ζ only).

    Args:
        length: the lengths, one per axis (2D: [L_ξ, L_ζ]).
        points: grid points, one per axis.
        unit: "zeta" (lengths in ζ) or "critical_wavelength" (in units of 2π/q_c, so that
            the carrier e^{i q_c ζ} is periodic when the length is an integer).
    """

    length: tuple[float, ...] = (10.0, 20.0)
    points: tuple[int, ...] = (64, 128)
    unit: str = "critical_wavelength"


@dataclass(frozen=True)
class Initial:
    """The initial amplitude Ā(ξ, ζ, τ_start); lengths are in ``domain.unit``.

    Args:
        kind: "noise" (seeded complex Gaussian noise), "plane_wave" (a e^{i 2π m ζ/L_ζ}),
            "bump" (a exp(−|z − z0|²/(2w²)) + background), "file", or (shearing box only)
            "layer": the x-independent state (ν, u − εy, w, θ) of a ``.npy`` array of shape
            (4, N_y) at ``path`` (a :class:`hydro.LayeringDNS` state) plus the noise.
        amplitude: a, the rms of the noise or the peak of the wave and the bump.
        seed: seed of numpy's default generator (noise).
        correlation: Gaussian correlation lengths of the noise per axis (0: white).
        mode: m, periods of the plane wave along ζ (an integer, so it is periodic).
        center: z0 of the bump per axis (default: the domain centre).
        width: w of the bump.
        background: constant added to the bump.
        path: a ``.npy`` array or an HDF5 file of a previous run (relative to the scene).
        frame: which frame of an HDF5 file (default: the last).
    """

    kind: str = "noise"
    amplitude: float = 1e-3
    seed: int = 1
    correlation: tuple[float, ...] = ()
    mode: int = 1
    center: tuple[float, ...] = ()
    width: float = 1.0
    background: float = 0.0
    path: str = ""
    frame: int = -1


@dataclass(frozen=True)
class Time:
    """The time span in τ = ε²t and the output interval.

    Args:
        start: τ at the initial state (``illposed = "start-after"`` may move it later).
        end: τ at which the run ends (unless stopped earlier, see :class:`Stop`).
        interval: τ between stored frames; every segment is one solver call.
        dt: the first trial step of the run; each later segment starts with the step the
            previous one ended with (stored with its frame, so that a resumed run takes the
            same steps as an uninterrupted one).
    """

    start: float = 0.0
    end: float = 2.0e5
    interval: float = 2.0e3
    dt: float = 1e-3


@dataclass(frozen=True)
class Solver:
    """Options of the integrator.

    Args:
        tolerance: local (relative) error tolerance.
    """

    tolerance: float = 1e-6


@dataclass(frozen=True)
class Stop:
    """When the run stops before ``time.end`` (docs/scenes.md, "The validity bound").

    Args:
        validity: f of the validity bound, the largest relative perturbation of the base
            state allowed: max(|δν|/ν0, |δu|/√θ0, |δw|/√θ0, |δθ|/θ0) ≤ f with the
            perturbation reconstructed from Ā (eq:neutral, eq:A_bar); 0 switches the check
            off. Needs the granular model (or a carrier).
        max_amplitude: stop at max|Ā| ≥ this instead (any model; 0: off).
        steady: stop on a steady state (shearing-box scenes; 0: off): where the relative rate
            of change of the state in the sheared frame, ‖∂_τ(c − c0)‖/‖c − c0‖ (fields
            weighted by their natural scales), falls below this fraction of |σ_c|, the growth
            rate of the carrier (the criterion of :func:`hydro.integrate.run`).
    """

    validity: float = 0.1
    max_amplitude: float = 0.0
    steady: float = 0.0


@dataclass(frozen=True)
class Output:
    """What is written.

    Args:
        directory: the output directory (``run.h5`` and the PNG plots).
        plots: write the PNG plots.
    """

    directory: str = "granular-tdgl-out"
    plots: bool = True
