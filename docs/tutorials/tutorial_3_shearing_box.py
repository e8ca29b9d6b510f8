"""
The 2D shearing box
===================

The hybrid TDGL lets the amplitude Ā vary along the flow (ξ) as well as across it (ζ). The
2D hydrodynamics in a Lees–Edwards box (:class:`hydro.ShearingBoxDNS`, ``eq:hy1``–``eq:hy4``
in sheared coordinates, remapped whenever the box has been sheared by a whole length) tells
what becomes of such structure: here an amplitude modulated along the flow, started on the
layering carrier and projected back onto the layering mode at the outputs.

Small on purpose: a box of 2 × 4 critical wavelengths on 16 × 32 modes, to τ = 0.2. The full
comparison with the hybrid TDGL is ``examples/shearing_box_2d.py`` (the gallery), and the
shearing-box scene is ``granular-tdgl run examples/shearing_box.toml``.
"""

# %%
# The box and the initial amplitude: Ā = 0.01 (1 + ½ cos(2πx/L_x)), real and modulated along x.
import matplotlib.pyplot as plt
import numpy as np

from coefficients import GranularShear
from hydro import LayeringDNS, ShearingBoxDNS
from hydro.box_amplitude import envelope, fields_from_amplitude

flow = GranularShear(e=0.99, nu0=0.4, eps=0.01)
lam = LayeringDNS(flow, points=8).grid.length  # one critical wavelength, particle diameters
box = ShearingBoxDNS(flow, box=(2 * lam, 4 * lam), points=(16, 32))
x, y = box.grid()
a = 0.01 * (1 + 0.5 * np.cos(2 * np.pi * x / (2 * lam)))
initial = fields_from_amplitude(box, a, flow.q_c)
res = box.run(initial, tau_end=0.2, outputs=[0.0, 0.1, 0.2], rtol=1e-5)
print(res.status, res.nu.shape, "remaps:", res.stats["remaps"])

# %%
# The amplitude at the outputs: the modulation along the flow is sheared away by τ = 0.1;
# what is left is its mean along the flow.
fields = [{n: getattr(res, n)[i] for n in ("nu", "u", "w", "theta")} for i in range(3)]
amplitude = [abs(envelope(box, f, flow.q_c)) for f in fields]
for t, amp in zip((0.0, 0.1, 0.2), amplitude, strict=True):
    print(f"τ = {t:.1f}: spread of |Ā| {np.ptp(amp):.4f}, mean {amp.mean():.4f}")

# %%
# The area fraction ν − ν0 at the start and at τ = 0.2 (laboratory coordinates at τ = 0,
# the layers run along the flow x):
fig, axes = plt.subplots(1, 2, layout="constrained", figsize=(8, 3.6), sharey=True)
scaled = 1e4 * res.nu  # ν − ν0 in units of 10⁻⁴, one colour scale for both panels
top = abs(scaled[[0, 2]]).max()
for ax, i, t in zip(axes, (0, 2), (0.0, 0.2), strict=True):
    image = ax.pcolormesh(
        x / lam, y / lam, scaled[i], shading="auto", cmap="RdBu_r", vmin=-top, vmax=top
    )
    ax.set(xlabel="x / λ (along the flow)", title=f"τ = {t:.1f}")
axes[0].set_ylabel("y / λ (across the flow)")
fig.colorbar(image, ax=axes, label="(ν − ν0) × 10⁴")
fig.suptitle("shearing-box DNS, e = 0.99, ν0 = 0.4, ε = 0.01, 16 × 32 modes", fontsize=10)
