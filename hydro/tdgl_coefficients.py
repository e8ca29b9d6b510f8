"""The TDGL coefficients implied by the hydrodynamics (route "hydro-reduction", scene
``model.route = "hydro-reduction"``).

σ_c is the growth rate of the DNS's own linearisation (= LAPACK), d the curvature of that
growth rate, d = −(1/2) d²σ/dq² at q (the diffusion constant of any amplitude equation of a
real dispersion relation, here by Richardson-extrapolated central differences of the DNS's
growth rate), β and γ the numerical centre-manifold reduction of the discretised equations to
fifth order (:func:`hydro.normal_form.normal_form`, harmonics slaved to the growing mode, the
TDGL's amplitude Ā; the quintic term is εγĀ|Ā|⁴ as in eq:GL5_red). With ``slaving="static"``
β is the static-slaving value of :func:`hydro.reduction.landau` and γ is set to 0 (the fifth
order is only built for the growing-mode slaving).
"""

from __future__ import annotations

from coefficients import GranularShear, TDGLCoefficients

from .dns import LayeringDNS
from .normal_form import normal_form

SLAVINGS = ("dynamic", "static")


def _growth(flow: GranularShear, q: float, dissipation: str) -> float:
    return LayeringDNS(flow, points=8, q=q, dissipation=dissipation).growth_rate()


def diffusion(flow: GranularShear, q: float, dissipation: str = "paper") -> float:
    """d = −σ''(q)/2 of the DNS growth rate (τ and ζ units), Richardson on steps q/50, q/25."""
    s0 = _growth(flow, q, dissipation)

    def second(h: float) -> float:
        return (_growth(flow, q + h, dissipation) + _growth(flow, q - h, dissipation) - 2 * s0) / (
            h * h
        )

    h = q / 50.0
    return float(-0.5 * (4.0 * second(h) - second(2.0 * h)) / 3.0)


def tdgl_coefficients(
    flow: GranularShear,
    *,
    q: float | None = None,
    slaving: str = "dynamic",
    dissipation: str = "paper",
    points: int = 16,
) -> TDGLCoefficients:
    """TDGL coefficients from the hydrodynamics (costs ~0.1 s).

    Args:
        flow: one parameter point.
        q: layering wave number (default ``flow.q_c``, the TDGL's).
        slaving: "dynamic" (harmonics slaved to the growing mode, default) or "static".
        dissipation: "paper" (χ ∝ ε², default) or "literal" (χ ∝ 1 − e²).
        points: grid of the reduction (its result does not depend on it for points ≥ 10).

    Returns:
        :class:`~coefficients.TDGLCoefficients` with route "hydro-reduction" or
        "hydro-reduction-static" (d̄1 = d̄2 = 0: the layering geometry has no ξ).

    Raises:
        ValueError: where d = −σ''(q)/2 ≤ 0, naming q, the dissipation and d. This is an
            error, not a warning: σ(q) is convex there, so q is not near a maximum of this
            model's growth rate and no amplitude equation about it exists — a TDGL with
            d < 0 is ill posed (every short envelope wave grows without bound; the hybrid
            run refuses Re d < 0, a layering run would amplify the grid noise), so returning
            it would only hand an ill-posed equation on. It happens with
            ``dissipation="literal"`` at the default q: the paper's q_c maximises σ(q) of the
            "paper" dissipation, while the literal one's σ(q) still rises with positive
            curvature there (its maximum lies near q ≈ 1 at e = 0.99, ν0 = 0.4, ε = 0.01), and
            with either dissipation at q well below q_c (q < q_c/√3 for the closed form). β and
            γ at such a q stay available from :func:`hydro.normal_form` of the
            :class:`~hydro.LayeringDNS`.
    """
    if slaving not in SLAVINGS:
        msg = f"slaving = {slaving!r} is not one of {SLAVINGS}"
        raise ValueError(msg)
    dns = LayeringDNS(flow, points=points, q=q, dissipation=dissipation)
    if slaving == "dynamic":
        nf = normal_form(dns)
        beta, gamma = nf.beta, nf.gamma
    else:
        beta, gamma = dns.landau().beta_static, 0.0
    d = diffusion(flow, dns.q, dissipation)
    if not d > 0:
        msg = (
            f"d = −σ''(q)/2 = {d:.4g} ≤ 0 at q = {dns.q:.6g} (dissipation = {dissipation!r}): "
            "σ(q) of this model is convex there, so q is not near its maximum and a TDGL about "
            "q would be anti-diffusive (ill posed); choose q near the maximum of "
            f"LayeringDNS(flow, q=..., dissipation={dissipation!r}).growth_rate()"
        )
        raise ValueError(msg)
    return TDGLCoefficients(
        sigma_c=dns.growth_rate(),
        d=d,
        beta=beta,
        gamma=gamma,
        eps=dns.eps,
        q_c=dns.q,
        route="hydro-reduction" if slaving == "dynamic" else "hydro-reduction-static",
    )


__all__ = ["SLAVINGS", "diffusion", "tdgl_coefficients"]
