"""The restitution of binary collisions in LAMMPS is the e the contact was built for."""

from __future__ import annotations

import math

import numpy as np
import pytest

from particles.contact import PHASES, HookeanContact, restitutions

OTHER_PHASES = (np.arange(2 * PHASES) + 0.5) / (2 * PHASES)
"""Impact phases between those the damping was set on."""


@pytest.fixture(scope="module", params=[0.99, 0.9, 0.7])
def contact(request: pytest.FixtureRequest) -> HookeanContact:
    return HookeanContact.for_restitution(request.param, k_n=1e5)


@pytest.mark.parametrize("speed", [0.1, 3.0])
def test_binary_collisions_restore_the_requested_e(contact: HookeanContact, speed: float) -> None:
    """At impact speeds and phases other than those of the calibration, within 1e-3."""
    measured = restitutions(contact, OTHER_PHASES, speed)
    assert measured.mean() == pytest.approx(contact.e, abs=1e-3)
    assert np.sqrt((measured**2).mean()) == pytest.approx(contact.e, abs=1e-3)


def test_closed_form_damping_is_the_continuous_collision() -> None:
    """The closed form is what the calibration corrects, by less than the step's size:
    γ_n of the calibrated contact within γ_n Δt·(a few) of it, and its e off by more at
    e = 0.7 than the calibrated one (so the test above can fail)."""
    exact = HookeanContact.closed_form(0.7, k_n=1e5)
    tuned = HookeanContact.for_restitution(0.7, k_n=1e5)
    assert tuned.gamma_n == pytest.approx(exact.gamma_n, rel=0.02)
    off = abs(restitutions(exact, OTHER_PHASES).mean() - 0.7)
    on = abs(restitutions(tuned, OTHER_PHASES).mean() - 0.7)
    assert off > 5e-4 > on


def test_contact_time_is_half_a_damped_period() -> None:
    """t_c = π/ω_d with ω_d² = 2k_n/m − γ_n²/4, and exp(−γ_n t_c/2) = e (closed form)."""
    c = HookeanContact.closed_form(0.7, k_n=2e4, mass=2.0)
    omega_d = math.sqrt(2.0 * c.k_n / c.mass - c.gamma_n**2 / 4.0)
    assert c.contact_time == pytest.approx(math.pi / omega_d, rel=1e-12)
    assert math.exp(-c.gamma_n * c.contact_time / 2.0) == pytest.approx(0.7, rel=1e-12)
    assert c.time_step == pytest.approx(c.contact_time / 25, rel=1e-12)


@pytest.mark.parametrize(("name", "kwargs"), [("e", {"e": 0.0}), ("k_n", {"k_n": -1.0})])
def test_bad_contact_is_refused_naming_the_argument(name: str, kwargs: dict) -> None:
    args = {"e": 0.9, "k_n": 1e5} | kwargs
    with pytest.raises(ValueError, match=name):
        HookeanContact.closed_form(**args)
