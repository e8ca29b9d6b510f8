"""
Coefficients and TDGL runs
==========================

From the restitution coefficient e, the area fraction ν0 and the shear rate ε to the
coefficients of the paper's TDGL equations, each closed form beside its numerical route, the
paper's Figs. ``fig:dispersion`` and ``fig:diffusion`` redrawn from them, and two runs of the
1D layering equation ``eq:GL5_red``: a hand-made saturating one and the granular one, which
blows up.

Small on purpose: few wave numbers, a 1D grid of 128 points. The full figures are
``examples/fig_dispersion.py`` and ``examples/fig_diffusion.py`` (see the gallery).
"""

# %%
# The parameter point
# -------------------
# ``GranularShear`` computes every quantity of the paper's Sections 2–4 lazily. At the paper's
# point e = 0.99, ν0 = 0.4, ε = 0.01 the layering mode is unstable, and its critical wave number
# q_c = √(−r2/(2r4)) (``eq:dispersion``) has a closed form and a LAPACK twin:
import matplotlib.pyplot as plt
import numpy as np
import pde

import tdgl
from coefficients import GranularShear, TDGLCoefficients

flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
print(f"q_c = {flow.q_c:.4f} (closed form), {flow.q_c_numeric:.4f} (LAPACK)")

# %%
# The TDGL coefficients (Table ``tab:TDGL_constants``) by the closed forms and by the LAPACK
# eigenvectors; ``route="integrated"`` also integrates the Kelvin mode of Appendix C:
for route in ("analytic", "numeric"):
    c = flow.tdgl(route)
    print(f"{route:9s} σ_c = {c.sigma_c:.4e}  d̄ = {c.d:.4f}  β̄ = {c.beta:.4e}  γ̄ = {c.gamma:.4e}")

# %%
# The dispersion relation (Fig. ``fig:dispersion``)
# --------------------------------------------------
# The growth rate of the layering mode: r2 q² + r4 q⁴ against the largest real eigenvalue of
# 𝓛0(0, εq) by LAPACK (``eq:eigen_pb``), both over ε².
q = np.linspace(0.0, 0.1, 200)
q_markers = np.linspace(0.005, 0.1, 12)
fig, ax = plt.subplots(layout="constrained")
ax.plot(q, flow.r2 * q**2 + flow.r4 * q**4, "k-", label="closed form r2 q² + r4 q⁴")
ax.plot(q_markers, flow.growth_rate(q_markers, "numeric"), "C0o", label="LAPACK eigenvalue / ε²")
ax.axvline(flow.q_c, color="0.6", ls=":", label=f"q_c = {flow.q_c:.4f}")
ax.set(xlabel="q (wave number along y, scaled by ε)", ylabel="σ(q) / ε²")
ax.set_title("layering mode, e = 0.99, ν0 = 0.4, ε = 0.01", fontsize=10)
ax.ticklabel_format(useOffset=False)
ax.legend()

# %%
# The diffusion coefficients along the flow (Fig. ``fig:diffusion``)
# -------------------------------------------------------------------
# d̄1(τ) and d̄2(τ) of the hybrid equation decay as the shear tilts the non-layering modes;
# they have poles near τ ≈ 0.37, where d̄1 < 0 makes the hybrid equation ill posed (the
# solver refuses to run through them; docs/validation.md).
c = flow.tdgl("analytic")
tau = np.linspace(0.0, 0.35, 400)
fig, ax = plt.subplots(layout="constrained")
ax.plot(tau, c.d1(tau), label="d̄1(τ)")
ax.plot(tau, c.d2(tau), label="d̄2(τ)")
ax.set(xlabel="τ (slow time, ε²t)", ylabel="coefficient (scaled units)")
ax.set_title("Table 2, before the first pole; e = 0.99, ν0 = 0.4, ε = 0.01", fontsize=10)
ax.legend()

# %%
# A saturating TDGL run
# ---------------------
# Any model can supply its own σ, d, β, γ. With β = 1 > 0 and εγ = −1 < 0 the cubic term
# destabilises and the quintic saturates; the run from small noise ends on the stable steady
# amplitude that :func:`tdgl.steady_states` gives in closed form.
hand = TDGLCoefficients(sigma_c=1.0, d=1.0, beta=1.0, gamma=-1.0)
grid = pde.CartesianGrid([[0, 40]], [128], periodic=True)
noise = np.random.default_rng(0).normal(scale=0.01, size=128)
final = tdgl.solve(
    tdgl.LayeringTDGL.from_coefficients(hand), pde.ScalarField(grid, 0.1 + noise + 0j), t_range=30
)
steady = tdgl.steady_states(hand.sigma_c, hand.beta, hand.gamma, hand.eps).amplitude2[1] ** 0.5
print(f"mean |A| at τ = 30: {abs(final.data).mean():.4f}; stable steady |A|: {steady:.4f}")

# %%
# The granular run blows up
# -------------------------
# With the granular coefficients both β̄ > 0 and γ̄ > 0: nothing saturates. The solver stops
# with :class:`tdgl.BlowUpError` and keeps the last valid state. The domain holds 4 critical
# envelope lengths 2π/k_max, k_max = √(σ_c/d̄), on 128 points.
k_max = np.sqrt(c.sigma_c / c.d)
grid = pde.CartesianGrid([[0, 4 * 2 * np.pi / k_max]], [128], periodic=True)
start = 1e-3 * np.random.default_rng(1).normal(size=128) + 0j
eq = tdgl.LayeringTDGL.from_coefficients(c)
try:
    last = tdgl.solve(eq, pde.ScalarField(grid, start), t_range=3e5).data
    print("no blow-up by τ = 3e5")
except tdgl.BlowUpError as err:
    print(f"blow-up at τ = {err.t:.4g}: {err.cause}")
    last = np.asarray(getattr(err.state, "data", err.state))
fig, ax = plt.subplots(layout="constrained")
ax.semilogy(grid.axes_coords[0], abs(last))
ax.set(xlabel="ζ (scaled length across the flow)", ylabel="|A| (last valid state)")
ax.set_title("granular layering TDGL, e = 0.99, ν0 = 0.4, ε = 0.01: before blow-up", fontsize=10)
