"""What ``granular-tdgl bifurcation --model hydro`` computes: the request and the diagram.

A :class:`Request` names the continued parameter, its range and the fixed setting of eq:hy1–eq:hy4
in a box of length L; a :class:`Diagram` holds the rows computed for it
(:mod:`granular_tdgl.compare.diagram`), read by the summary
(:mod:`granular_tdgl.compare.diagram_summary`) and the figure
(:mod:`granular_tdgl.compare.diagram_plot`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from coefficients import Closure
from hydro.steady import Setting

FIXED = ("e", "nu0", "eps", "box")
"""The setting's parameters, one of which is continued."""
MODES_MAX = 4
"""Box modes tried by default (those with an onset in the range are followed)."""
SAMPLES = 61
"""Parameter values at which the uniform state and the TDGL branches are evaluated."""
COEFFICIENTS = ("sigma_c", "beta", "gamma")
"""The Landau coefficients of the paper's route (σ, β̄, γ̄; the quintic term is εγ̄Ā|Ā|⁴); the
reduced route's are the DNS's growth rate and :func:`hydro.normal_form`'s β, γ (the ones
:func:`hydro.tdgl_coefficients` returns, without its d)."""

MADE_BY = ("route", "g", "transport", "version")
"""The last columns, how a row was made: the coefficient route of a TDGL row (``analytic`` for
the paper's, ``hydro-reduction`` for the reduced; empty for the hydrodynamics), the closure and
the version of granular-tdgl."""
ROUTES = {"hydro": "", "tdgl-paper": "analytic", "tdgl-dns": "hydro-reduction"}
"""The coefficient route of each model's rows."""


@dataclass(frozen=True)
class Request:
    """What the command was asked for.

    Args:
        parameter: the continued parameter (one of :data:`hydro.steady.PARAMETERS`).
        bounds: its range.
        setting: the setting with the other parameters (its value of ``parameter`` is the
            range's midpoint, replaced along the branch).
        modes: the box modes to follow (None: those with an onset in the range).
        samples: parameter values of the uniform and TDGL branches.
    """

    parameter: str
    bounds: tuple[float, float]
    setting: Setting
    modes: tuple[int, ...] | None = None
    samples: int = SAMPLES

    def columns(self) -> list[str]:
        """The CSV columns: the continued parameter first, the fixed ones at the end."""
        fixed = [name for name in FIXED if name != self.parameter]
        return [
            "model",
            "branch",
            "mode",
            self.parameter,
            "amplitude",
            "nu_max",
            "nu_min",
            "theta_min",
            "shear_min",
            "shear_max",
            "stable",
            "leading_eigenvalue",
            "event",
            "outside_closure",
            "unphysical",
            "spectral_tail",
            "resolved",
            *fixed,
            "points",
            *MADE_BY,
        ]


@dataclass
class Diagram:
    """What was computed, for the summary and the figure.

    Attributes:
        request: the request.
        rows: every CSV row, as dicts, in the order written.
        messages: per hydrodynamic branch, why its continuation ended.
        stats: per hydrodynamic branch, its continuation statistics.
        onsets: per hydrodynamic branch, its :class:`hydro.branches.Onset`.
        interrupted: Ctrl-C ended the computation.
    """

    request: Request
    rows: list[dict] = field(default_factory=list)
    messages: dict[str, str] = field(default_factory=dict)
    stats: dict[str, object] = field(default_factory=dict)
    onsets: dict[str, object] = field(default_factory=dict)
    interrupted: bool = False

    def of(self, model: str, branch: str | None = None) -> list[dict]:
        """The rows of one model (and branch)."""
        return [
            r
            for r in self.rows
            if r["model"] == model and (branch is None or r["branch"] == branch)
        ]


def request_from(
    values: dict[str, object],
    points: int,
    modes: tuple[int, ...] | None,
    closure: Closure | None = None,
) -> Request:
    """The :class:`Request` of parsed options: exactly one of e, nu0, eps, box is a range
    (low, high, samples); the others are numbers; the closure (default the paper's)."""
    closure = Closure() if closure is None else closure
    ranges = [n for n in FIXED if isinstance(values[n], tuple)]
    if len(ranges) != 1:
        got = ", ".join(f"--{n}" for n in ranges) or "none"
        msg = (
            "with --model hydro exactly one of --nu0, --e, --eps, --box must be a range "
            f"START:STOP[:COUNT] (got {got})"
        )
        raise ValueError(msg)
    parameter = ranges[0]
    low, high, samples = values[parameter]
    middle = {n: values[n] for n in FIXED if n != parameter}
    setting = Setting(
        **middle,
        **{parameter: 0.5 * (low + high)},
        points=points,
        mode=1,
        g=closure.g_name,
        transport=closure.transport,
    )
    return Request(parameter, (low, high), setting, modes, samples)
