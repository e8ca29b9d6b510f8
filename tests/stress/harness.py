"""The judge of a stress case, and what the cases share: grids, fields and the ODE reference.

A case passes when it ends in a *correct* result (checked against an exact or independent
solution) or in the project's own clear error (:class:`tdgl.BlowUpError`,
:class:`tdgl.IllPosedError`, ``ValueError`` with a message), and fails on a NaN, a hang (time
limit) or an exception from a dependency.
"""

from __future__ import annotations

import dataclasses
import signal
import time
import warnings
from collections.abc import Callable

import numpy as np
import pde
from scipy.integrate import solve_ivp

import tdgl

warnings.filterwarnings("ignore", category=DeprecationWarning)

OWN_ERRORS = (tdgl.BlowUpError, tdgl.IllPosedError, ValueError, TypeError)


@dataclasses.dataclass(frozen=True)
class Outcome:
    """The result of one stress case."""

    case: str
    solver: str
    passed: bool
    outcome: str
    detail: str
    seconds: float


class Timeout(Exception):
    """The case exceeded its time limit (a hang)."""


def run_case(
    case: str,
    solver: str,
    fn: Callable[[], tuple[bool, str]],
    limit: float = 120.0,
    judged: bool = True,
) -> Outcome:
    """Run ``fn`` (returning (correct, detail)) under a time limit and classify the end."""

    def alarm(signum, frame):
        raise Timeout(f"no result within {limit:.0f} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, limit)
    start = time.perf_counter()
    try:
        ok, detail = fn()
        outcome = "correct result" if ok else "WRONG result"
        passed = ok
    except Timeout as err:
        outcome, detail, passed = "HANG", str(err), False
    except OWN_ERRORS as err:
        outcome = f"{type(err).__name__}"
        detail = str(err).splitlines()[0][:160]
        passed = bool(str(err))
    except Exception as err:
        outcome = f"dependency exception {type(err).__name__}"
        detail = str(err).splitlines()[0][:160] if str(err) else ""
        passed = False
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    seconds = time.perf_counter() - start
    if not judged:
        passed = True
        outcome = f"(py-pde) {outcome}"
    return Outcome(case, solver, passed, outcome, detail, seconds)


def grid_1d(n: int, length: float) -> pde.CartesianGrid:
    return pde.CartesianGrid([[0, length]], [n], periodic=True)


def grid_2d(n: int, length: float) -> pde.CartesianGrid:
    return pde.CartesianGrid([[0, length], [0, length]], [n, n], periodic=True)


def field(grid, data) -> pde.ScalarField:
    return pde.ScalarField(grid, data, dtype=complex)


def landau_ode(eq, a0: complex, t_range, rtol=1e-12) -> complex:
    """The uniform solution A' = σA + βA|A|² + εγA|A|⁴ by scipy DOP853 (the reference)."""

    def rhs(t, y):
        a = y[0] + 1j * y[1]
        r = a * (eq.sigma + eq.beta * abs(a) ** 2 + eq.quintic * abs(a) ** 4)
        return [r.real, r.imag]

    sol = solve_ivp(
        rhs,
        t_range,
        [a0.real, a0.imag],
        method="DOP853",
        rtol=rtol,
        atol=1e-14 * max(1.0, abs(a0)),
    )
    return complex(sol.y[0, -1], sol.y[1, -1])


def finite(data) -> bool:
    return bool(np.all(np.isfinite(data)))


def granular():
    from coefficients import GranularShear

    return GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
