"""The parameter and wave-number domain (coefficients.domain): where its ends come from,
that it is one rule everywhere, and the shared memory guard."""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
import pytest

from coefficients import GranularShear, NoCriticalWavenumberError
from coefficients.domain import EPS_MIN, NU_MIN, Q_MIN, check_wavenumber
from foundation.memory import available_memory, check_memory, memory_limit


def table(flow: GranularShear, q: float) -> dict[str, np.ndarray]:
    """Every number ``granular-tdgl coefficients`` prints at one point and wave number."""
    t = flow.taylor
    values = {"theta0": flow.theta0}
    for name in ("g0", "p0", "dp0", "xi0", "eta0", "deta0", "kappa0", "lambda0"):
        values[name] = getattr(t, name)
    for name in ("c1", "c2", "c3", "J", "r_a", "r_b", "r_c", "r2", "r4"):
        values[name] = getattr(flow, name)
    try:
        values["q_c"], values["q_c_numeric"] = flow.q_c, flow.q_c_numeric
    except NoCriticalWavenumberError:
        pass
    tau = np.array([0.0, 0.01, 0.1, 1.0])
    for route in ("analytic", "numeric"):
        c = flow.tdgl(route, q=q)
        for name in ("sigma_c", "d", "beta", "gamma"):
            values[f"{route} {name}"] = getattr(c, name)
        values[f"{route} d1"], values[f"{route} d2"] = c.d1(tau), c.d2(tau)
    return values


@pytest.mark.parametrize(
    ("e", "eps", "q_end"),
    list(itertools.product((1e-6, 0.3, 0.99, 1.0), (EPS_MIN, 1e-3, 1.0), ("low", "high"))),
)
def test_every_number_is_finite_at_the_lower_end_of_nu0(e, eps, q_end):
    """At ν0 = NU_MIN, ε from EPS_MIN to 1, q at both ends of its domain: every number of the
    coefficient table is finite and no floating-point warning is raised."""
    q = Q_MIN if q_end == "low" else 0.999 * math.pi / eps
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = table(GranularShear(e=e, nu0=NU_MIN, eps=eps), q)
    bad = [k for k, v in values.items() if not np.all(np.isfinite(v))]
    assert not bad


def test_the_routes_agree_at_the_lower_ends_of_eps_and_q():
    """The LAPACK route still resolves the closed forms at Q_MIN and q_c at EPS_MIN (the reason
    for the bounds), and no longer does a little below Q_MIN."""
    flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
    for q in (Q_MIN, 0.05):
        a, n = flow.amplitude("analytic", q=q), flow.amplitude("numeric", q=q)
        for name in ("d", "beta", "gamma"):
            assert abs(getattr(a, name) / getattr(n, name) - 1) < 1e-3
    outside = GranularShear(e=0.99, nu0=0.4, eps=0.01)
    outside._q = lambda q: np.asarray(q, dtype=float)  # evaluate below the bound on purpose
    a, n = (
        outside.amplitude("analytic", q=Q_MIN / 100),
        outside.amplitude("numeric", q=Q_MIN / 100),
    )
    assert abs(float(a.beta) / float(n.beta) - 1) > 1e-3
    reference = float(GranularShear(e=0.99, nu0=0.4, eps=1e-3).q_c_numeric)
    assert float(GranularShear(e=0.99, nu0=0.4, eps=EPS_MIN).q_c_numeric) == pytest.approx(
        reference, rel=1e-3
    )


@pytest.mark.parametrize(
    ("kwargs", "name", "shown"),
    [
        ({"nu0": 1e-300}, "nu0", "[1e-12, 0.7)"),
        ({"nu0": NU_MIN / 2}, "nu0", "[1e-12, 0.7)"),
        ({"eps": 1e-13}, "eps", "[1e-06, 1]"),
        ({"eps": EPS_MIN / 2}, "eps", "[1e-06, 1]"),
    ],
)
def test_below_the_lower_ends_is_refused(kwargs, name, shown):
    with pytest.raises(ValueError, match=rf"{name} = .* outside the valid range") as err:
        GranularShear(**{"e": 0.99, "nu0": 0.4, "eps": 0.01, **kwargs})
    assert shown in str(err.value)


def test_the_lower_ends_themselves_are_valid():
    flow = GranularShear(e=0.99, nu0=NU_MIN, eps=EPS_MIN)
    assert float(flow.nu0) == NU_MIN and float(flow.eps) == EPS_MIN


def test_the_wave_number_domain_is_one_rule():
    """q at π/ε or below Q_MIN: the same message from every q= of GranularShear and from
    check_wavenumber itself (LayeringDNS: tests/hydro/test_guards.py); just inside, accepted."""
    flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
    top = math.pi / 0.01
    for bad in (top, 1e9, Q_MIN / 2, 0.0, -1.0, float("nan")):
        with pytest.raises(ValueError) as expected:
            check_wavenumber("q", bad, 0.01)
        message = str(expected.value)
        assert message.startswith(f"q = {bad!r}") and "[1e-06, π/ε = 314.159)" in message
        for call in (
            lambda q: flow.growth_rate(q),
            lambda q: flow.eigenvectors(q),
            lambda q: flow.amplitude("numeric", q=q),
            lambda q: flow.tdgl("analytic", q=q),
        ):
            with pytest.raises(ValueError) as got:
                call(bad)
            assert str(got.value) == message
    assert np.isfinite(flow.growth_rate(0.999 * top)) and np.isfinite(flow.growth_rate(Q_MIN))
    with pytest.raises(ValueError, match=r"q = 400\.0 \(first bad element of 2\)"):
        flow.growth_rate([0.05, 400.0])


def test_memory_limit_is_half_of_what_is_available_or_the_given_bytes():
    available = available_memory()
    assert 0.4 * available < memory_limit() < 0.6 * available
    assert memory_limit(5e7) == 5e7
    for bad in (0.0, -1.0, float("inf")):
        with pytest.raises(ValueError, match="max_memory"):
            memory_limit(bad)


def test_check_memory_names_the_size_the_estimate_and_the_limit():
    check_memory("points", 10, 10 * 2**20, 20 * 2**20)  # fits: silent
    with pytest.raises(ValueError, match=r"^points = 30: needs about 30 MiB, more than the "):
        check_memory("points", 30, 30 * 2**20, 20 * 2**20)
    with pytest.raises(ValueError, match=r"about 1\.5e\+15 MiB.*limit of 20 MiB; use less"):
        check_memory("points", 10**9, 1.5e15 * 2**20, 20 * 2**20, advice="use less")
