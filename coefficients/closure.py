"""The constitutive closure: g(ν), the transport functions and the dissipation, as one choice.

A :class:`Closure` is what the field equations eq:hy1–eq:hy4 need besides the fields: the
contact value g(ν) (:mod:`coefficients.radial`), the static pressure p*, the transport
functions ξ*, η*, κ*, λ* of eq:stress, eq:heat and the dissipation rate χ of eq:chi. It is
owned here; :class:`~coefficients.GranularShear` holds one (``flow.closure``), the
independent linearisation :mod:`coefficients.hydrodynamics`, the direct simulation
:mod:`hydro` and the scenes take it from there.

* ``transport="paper"`` (default): Table tab:subfunctions (:mod:`coefficients.transport`)
  and eq:chi as printed, χ = D_χ ν²g θ^{1/2}[4θ − 3√(π/2)θ^{1/2}∇·v]/(4√(2π)); θ0 of
  eq:theta0 and c1, c2, c3 of eq:L0 in their printed closed forms. Bit-identical to the
  code before closures were a choice.
* ``transport="garzo-dufty"``: the inelastic Enskog coefficients of Garzó & Dufty (1999) for
  disks with their cooling rate in place of χ (:mod:`coefficients.garzo_dufty`):
  χ = D_χ[χ0*(ν)θ^{3/2} − χ1*(ν)θ∇·v]; θ0 = η*/(2χ0*) balances the viscous heating
  η*θ0^{1/2}ε²/2 against D_χχ0*θ0^{3/2} with D_χ = ε² (eq:theta0's scaling); c1, c2, c3 are
  the same linearisation computed from Taylor jets: c1 = η1 − 2θ0^{3/2}X1, c3 = η0/(2θ0) −
  3θ0^{1/2}X0, c2 = 2p0 − 2ε²θ0 Y0 with X = χ0*/ν = X0 + X1ν̂ + …, Y0 = χ1*(ν0)/ν0 (for the
  paper's χ these are the printed c1, c2, c3: tested).

The dissipation prefactor D_χ (ε² or 1 − e²) is :func:`coefficients.dissipation.
dissipation_prefactor`'s; :meth:`Closure.cooling` is χ per unit of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from coefficients.domain import GRANULAR_DOMAIN, NU_MAX, NU_MIN
from foundation.checks import Interval, check_interval
from foundation.jets import Jet

from . import garzo_dufty, transport
from .radial import POLES, RADIAL_DISTRIBUTIONS, VALIDITY, RadialDistribution

TRANSPORTS: tuple[str, ...] = ("paper", "garzo-dufty")
"""The transport choices: Table tab:subfunctions with eq:chi, or Garzó & Dufty (1999)."""
KAPPA_FORMS: tuple[str, ...] = ("table", "appendix")
"""The two printed forms of the paper's κ* (docs/errata.md item 2)."""

Number = np.ndarray | float


@dataclass(frozen=True)
class Closure:
    """One choice of g(ν), transport functions and dissipation (module docstring).

    Args:
        g: a name of :data:`~coefficients.radial.RADIAL_DISTRIBUTIONS` ("henderson",
            eq:radial, the default; "scaled-particle", "torquato", "luding") or a callable
            g(ν) written with arithmetic operators (its range is taken as ν < 0.7).
        transport: "paper" (Table tab:subfunctions and eq:chi, default) or "garzo-dufty".
        kappa_form: the paper's κ*, "table" (default) or "appendix" (eq:kappa); only with
            ``transport="paper"``.

    Raises:
        ValueError, TypeError: naming the argument, its value and the choices.
    """

    g: str | RadialDistribution = "henderson"
    transport: str = "paper"
    kappa_form: str = "table"

    def __post_init__(self) -> None:
        if isinstance(self.g, str):
            if self.g not in RADIAL_DISTRIBUTIONS:
                msg = f"g = {self.g!r} is not one of {sorted(RADIAL_DISTRIBUTIONS)} or a callable"
                raise ValueError(msg)
        elif not callable(self.g):
            msg = f"g = {self.g!r} must be a name or a callable g(nu)"
            raise TypeError(msg)
        else:  # a named g passed as its function is that name
            for name, function in RADIAL_DISTRIBUTIONS.items():
                if self.g is function:
                    object.__setattr__(self, "g", name)
        if self.transport not in TRANSPORTS:
            msg = f"transport = {self.transport!r} is not one of {', '.join(TRANSPORTS)}"
            raise ValueError(msg)
        if self.kappa_form not in KAPPA_FORMS:
            msg = f"kappa_form = {self.kappa_form!r} is not one of 'table', 'appendix'"
            raise ValueError(msg)
        if self.kappa_form != "table" and self.transport != "paper":
            msg = (
                f"kappa_form = {self.kappa_form!r} applies to transport = 'paper' (the two "
                f"printed forms of Table 1's κ*); transport = {self.transport!r} has its own κ*"
            )
            raise ValueError(msg)

    # --- identity and range ----------------------------------------------------------------
    @property
    def g_function(self) -> RadialDistribution:
        """g(ν) as a function."""
        return RADIAL_DISTRIBUTIONS[self.g] if isinstance(self.g, str) else self.g

    @property
    def g_name(self) -> str:
        """The name of g (a callable's ``__name__``)."""
        return self.g if isinstance(self.g, str) else getattr(self.g, "__name__", repr(self.g))

    @property
    def nu_max(self) -> float:
        """Top of g's range (:data:`~coefficients.radial.VALIDITY`; 0.7 for a callable): the
        largest ν0 accepted, where the direct simulation stops and beyond which a state is
        outside the closure."""
        return VALIDITY[self.g] if isinstance(self.g, str) else NU_MAX

    @property
    def pole(self) -> float:
        """Where g diverges (1 for a callable, as eq:radial)."""
        return POLES[self.g] if isinstance(self.g, str) else 1.0

    @property
    def label(self) -> str:
        """The closure in words, for every summary: ``g = henderson, transport = paper``."""
        kappa = "" if self.kappa_form == "table" else f", kappa = {self.kappa_form}"
        return f"g = {self.g_name}, transport = {self.transport}{kappa}"

    def interval(self, name: str) -> Interval:
        """The domain of a granular parameter (``"e"``, ``"nu0"``, ``"eps"``) under this
        closure: :data:`~coefficients.domain.GRANULAR_DOMAIN`, with ν0 below the top of
        g's range."""
        if name == "nu0":
            return Interval(NU_MIN, self.nu_max, closed_low=True)
        return GRANULAR_DOMAIN[name]

    def check_nu0(self, nu0: object) -> np.ndarray:
        """ν0 within [1e-12, top of g's range), as a float array; ValueError naming it."""
        try:
            return check_interval("nu0", nu0, self.interval("nu0"))
        except ValueError as err:
            if isinstance(err, TypeError):
                raise
            msg = f"{err} (the range of g = {self.g_name})"
            raise ValueError(msg) from None

    # --- the functions ---------------------------------------------------------------------
    @cached_property
    def names(self) -> tuple[str, ...]:
        """The keys of :meth:`series` and :meth:`values`: p, xi, eta, kappa, lambda and the
        dissipation's (``nu2g`` for the paper's eq:chi, ``chi0``, ``chi1`` otherwise)."""
        tail = ("nu2g",) if self.transport == "paper" else ("chi0", "chi1")
        return ("p", "xi", "eta", "kappa", "lambda", *tail)

    def series(self, nu: Jet, e: Number) -> dict[str, Jet]:
        """Every function of :attr:`names` on a jet ν (λ* one order shorter: it contains
        d(ν²g)/dν or dg/dν), g evaluated once."""
        g = self.g_function
        gj = g(nu)

        def g_once(x: Jet) -> Jet:
            """g, evaluated once on ν (every transport function asks for it)."""
            return gj if x is nu else g(x)

        if self.transport == "paper":
            return {
                "p": transport.p_star(nu, e, g_once),
                "xi": transport.xi_star(nu, e, g_once),
                "eta": transport.eta_star(nu, e, g_once),
                "kappa": transport.kappa_star(nu, e, g_once, self.kappa_form),
                "lambda": transport.lambda_star(nu, e, g_once),
                "nu2g": nu * nu * gj,
            }
        return {
            "p": transport.p_star(nu, e, g_once),
            "xi": garzo_dufty.xi_star(nu, e, g_once),
            "eta": garzo_dufty.eta_star(nu, e, g_once),
            "kappa": garzo_dufty.kappa_star(nu, e, g_once),
            "lambda": garzo_dufty.lambda_star(nu, e, g_once),
            "chi0": garzo_dufty.chi0_star(nu, e, g_once),
            "chi1": garzo_dufty.chi1_star(nu, e, g_once),
        }

    def values(self, nu: np.ndarray, e: Number) -> dict[str, np.ndarray]:
        """Every function of :attr:`names` on an array ν (real or complex); λ* from a
        first-order jet with array coefficients."""
        g = self.g_function
        lam = (transport if self.transport == "paper" else garzo_dufty).lambda_star(
            Jet([nu, np.ones_like(nu)]), e, g
        )[0]
        if self.transport == "paper":
            return {
                "p": transport.p_star(nu, e, g),
                "xi": transport.xi_star(nu, e, g),
                "eta": transport.eta_star(nu, e, g),
                "kappa": transport.kappa_star(nu, e, g, self.kappa_form),
                "lambda": lam,
                "nu2g": nu * nu * g(nu),
            }
        return {
            "p": transport.p_star(nu, e, g),
            "xi": garzo_dufty.xi_star(nu, e, g),
            "eta": garzo_dufty.eta_star(nu, e, g),
            "kappa": garzo_dufty.kappa_star(nu, e, g),
            "lambda": lam,
            "chi0": garzo_dufty.chi0_star(nu, e, g),
            "chi1": garzo_dufty.chi1_star(nu, e, g),
        }

    def cooling(self, nu: Number | Jet, e: Number) -> tuple:
        """(χ0*, χ1*): χ = D_χ[χ0*θ^{3/2} − χ1*θ∇·v] (eq:chi: ν²g/√(2π) and 3ν²g/8)."""
        g = self.g_function
        if self.transport == "paper":
            nu2g = nu * nu * g(nu)
            return nu2g / transport.SQRT_2PI, 0.375 * nu2g
        return garzo_dufty.chi0_star(nu, e, g), garzo_dufty.chi1_star(nu, e, g)

    def dissipation(self, tr: dict, theta, sqrt_theta, div_v, prefactor):
        """χ from the values ``tr`` of :meth:`values` (or their duals), θ, θ^{1/2}, ∇·v and
        D_χ: eq:chi as printed for the paper, D_χ[χ0*θ^{3/2} − χ1*θ∇·v] otherwise."""
        if self.transport == "paper":
            return (
                prefactor
                / (4.0 * transport.SQRT_2PI)
                * tr["nu2g"]
                * sqrt_theta
                * (4.0 * theta - 3.0 * transport.SQRT_PI_2 * sqrt_theta * div_v)
            )
        return prefactor * (tr["chi0"] * theta * sqrt_theta - tr["chi1"] * theta * div_v)

    # --- base state and linearisation ------------------------------------------------------
    def theta0(self, nu0: Number, e: Number) -> Number:
        """θ0 in the hydrodynamic limit D_χ = ε² (eq:theta0 for the paper; η*/(2χ0*))."""
        if self.transport == "paper":
            return transport.theta0(nu0, e, self.g_function)
        return garzo_dufty.eta_star(nu0, e, self.g_function) / (
            2.0 * garzo_dufty.chi0_star(nu0, e, self.g_function)
        )

    @property
    def theta0_rule(self) -> str:
        """How :meth:`theta0` balances heating against cooling, for a table's label."""
        return "eq:theta0" if self.transport == "paper" else "eta*/(2 chi0*), Garzo-Dufty"

    def theta0_literal(self, nu0: Number, e: Number, eps: Number) -> Number:
        """θ0 for D_χ = 1 − e², e and ε independent (eq:theta0 read literally)."""
        if self.transport == "paper":
            return transport.theta0_unscaled(nu0, e, eps, self.g_function)
        return eps**2 * self.theta0(nu0, e) / (1.0 - e**2)


DEFAULT = Closure()
"""The paper's closure: Henderson's g (eq:radial), Table tab:subfunctions, eq:chi."""
