"""Property tests over the valid domain, and input validation."""

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coefficients import GranularShear

e_values = st.floats(0.5, 1.0)
nu_values = st.floats(0.34, 0.69)  # where the layering mode is unstable for e near 1
eps_values = st.floats(1e-3, 0.05)


@settings(max_examples=40, deadline=None)
@given(e=e_values, nu0=st.floats(0.01, 0.69), eps=eps_values, q=st.floats(1e-3, 0.5))
def test_outputs_finite_and_normalised(e, nu0, eps, q):
    f = GranularShear(e=e, nu0=nu0, eps=eps)
    for route in ("analytic", "numeric"):
        v = f.eigenvectors(q, route)
        assert np.all(np.isfinite(v.right)) and np.all(np.isfinite(v.left))
        assert np.isclose(v.left @ v.right, 1.0, rtol=1e-10)
        a = f.amplitude(route, q)
        assert all(np.isfinite(x) for x in (a.sigma_c, a.d, a.beta, a.gamma))
    assert np.isfinite(f.growth_rate(q, "reduced"))


@settings(max_examples=15, deadline=None)
@given(e=st.floats(0.9, 1.0), nu0=nu_values, eps=eps_values)
def test_tdgl_finite_where_unstable(e, nu0, eps):
    f = GranularShear(e=e, nu0=nu0, eps=eps)
    if not f.layering_unstable:
        return
    c = f.tdgl("numeric")
    tau = np.linspace(0, 1, 11)
    assert np.all(np.isfinite(c.d1(tau))) and np.all(np.isfinite(c.d2(tau)))
    assert c.sigma_c > 0 and c.d > 0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"e": 0.0}, r"e = 0\.0 is outside the valid range \(0, 1\]"),
        ({"e": 1.2}, r"e = 1\.2 .*\(0, 1\]"),
        ({"nu0": 0.7}, r"nu0 = 0\.7 .*\[1e-12, 0\.7\)"),
        ({"nu0": 1e-300}, r"nu0 = 1e-300 .*\[1e-12, 0\.7\)"),
        ({"nu0": -0.1}, r"nu0"),
        ({"eps": 0.0}, r"eps = 0\.0 .*\[1e-06, 1\]"),
        ({"eps": 1e-13}, r"eps = 1e-13 .*\[1e-06, 1\]"),
        ({"eps": 3.0}, r"eps = 3\.0 .*\[1e-06, 1\]"),
        ({"eps": 1e308}, r"eps = 1e\+308 .*\[1e-06, 1\]"),
        ({"e": True}, r"e = True is not a real number"),
        ({"e": None}, r"e = None is not a real number"),
        ({"eps": np.nan}, r"eps = nan"),
        ({"nu0": [0.3, np.inf]}, r"nu0 = inf \(first bad element of 2\)"),
        ({"e": "x"}, r"e = 'x' is not a real number"),
    ],
)
def test_bad_parameters(kwargs, match):
    args = {"e": 0.99, "nu0": 0.4, "eps": 0.01} | kwargs
    with pytest.raises(ValueError, match=match):
        GranularShear(**args)


def test_bad_wavenumbers(paper_flow):
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(ValueError, match=r"q = .* valid range"):
            paper_flow.growth_rate(bad)
    with pytest.raises(ValueError, match="qx"):
        paper_flow.nonlayering(1.0, 0.0)
    with pytest.raises(ValueError, match="route"):
        paper_flow.growth_rate(0.05, "lapack")
    with pytest.raises(ValueError, match="g = 'carnahan'"):
        GranularShear(e=0.9, nu0=0.4, eps=0.01, g="carnahan")


def test_vectorised_sweep_matches_pointwise():
    nu = np.linspace(0.35, 0.65, 7)
    sweep = GranularShear(e=0.99, nu0=nu, eps=0.01)
    for i, n in enumerate(nu):
        point = GranularShear(e=0.99, nu0=n, eps=0.01)
        assert np.isclose(sweep.amplitude().beta[i], point.amplitude().beta, rtol=1e-13)
        assert np.isclose(sweep.q_c_numeric[i], point.q_c_numeric, rtol=1e-9)


def test_import_does_not_pull_pde_or_numba():
    code = (
        "import sys, coefficients; coefficients.GranularShear(0.99, 0.4, 0.01).tdgl();"
        "print('pde' in sys.modules, 'numba' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_cli_coefficient_table():
    from granular_tdgl.cli import main

    assert main(["coefficients"]) == 0
    assert main(["coefficients", "--nu0", "0.9"]) == 2
