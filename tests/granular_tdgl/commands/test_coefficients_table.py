"""``granular-tdgl coefficients``: how e and ε enter, the two σ_c, Torquato's g below freezing."""

from __future__ import annotations

import re

import numpy as np
from scipy.optimize import minimize_scalar

from coefficients import GranularShear
from granular_tdgl import cli


def table(capsys, *args: str) -> str:
    assert cli.main(["coefficients", "--route", "analytic,numeric", *args]) == 0
    return capsys.readouterr().out


def value(text: str, label: str) -> str:
    rows = [r for r in text.splitlines() if r.startswith(label + " ")]
    assert len(rows) == 1, (label, rows)
    return rows[0][len(label) :].strip()


def test_the_table_says_e_and_eps_enter_as_the_paper_limit_and_gives_the_literal_theta0(capsys):
    text = table(capsys, "--e", "0.5")
    lines = [r for r in text.splitlines() if r.startswith("e and eps:")]
    assert len(lines) == 1
    assert "D_chi = eps^2 = 0.0001" in lines[0] and "not 1-e^2 = 0.75" in lines[0]
    assert 'dissipation = "literal"' in lines[0]
    # the paper's θ0 balances heating against ε² dissipation; read literally, against 1 − e²:
    # θ0 ∝ 1/D_χ, so the literal θ0 is ε²/(1 − e²) times the paper's
    paper = float(GranularShear(e=0.5, nu0=0.4, eps=0.01).theta0)
    assert float(value(text, "theta0 (eq:theta0, 1-e^2 = eps^2)")) == float(f"{paper:.6g}")
    literal = float(value(text, "theta0 literal (1-e^2, not used)"))
    assert np.isclose(literal, paper * 1e-4 / 0.75, rtol=1e-5)
    assert value(table(capsys, "--e", "1"), "theta0 literal (1-e^2, not used)") == "none (e = 1)"


def test_sigma_c_is_labelled_by_the_q_it_is_taken_at(capsys):
    text = table(capsys)
    flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
    q_c = float(flow.q_c)
    best = minimize_scalar(
        lambda q: -float(flow.growth_rate(q, "numeric")),
        bounds=(0.5 * q_c, 2 * q_c),
        method="bounded",
        options={"xatol": 1e-10},
    )
    closed, lapack = re.fullmatch(
        r"(\S+) at q_c / (\S+) at its own q_c", value(text, "sigma_c closed form / LAPACK")
    ).groups()
    assert np.isclose(float(closed), float(flow.sigma_c), rtol=1e-5)
    assert np.isclose(float(lapack), -best.fun, rtol=1e-5)
    at_q = value(text, "sigma_c at q").split()  # both routes at the q the table names
    assert np.isclose(float(at_q[1]), float(flow.growth_rate(q_c, "numeric")), rtol=1e-6)
    assert not np.isclose(float(at_q[1]), -best.fun, rtol=1e-5)


def test_torquato_below_freezing_says_it_is_henderson(capsys):
    def numbers(text: str) -> list[str]:
        return [r for r in text.splitlines() if not r.startswith(("closure", "g = "))]

    torquato = table(capsys, "--g", "torquato")
    assert numbers(torquato) == numbers(table(capsys, "--g", "henderson"))
    notes = [r for r in torquato.splitlines() if r.startswith("g = torquato")]
    assert len(notes) == 1 and "numbers of --g henderson" in notes[0]
    dense = table(capsys, "--g", "torquato", "--nu0", "0.75")
    assert not [r for r in dense.splitlines() if r.startswith("g = torquato")]
