"""
Closures and the particle check
===============================

The coefficients rest on a constitutive closure: the radial distribution g(ν) at contact
(``eq:radial`` and three others) and the transport functions (Table ``tab:subfunctions`` or
Garzó & Dufty's). Each closure predicts the uniform shear state — temperature, pressure, shear
stress — with no free parameter, and grains (frictionless inelastic disks in LAMMPS, the
optional ``[particles]`` extra) measure it.

The predictions need no LAMMPS and are shown always. The particle run below is tiny (N = 64
disks to a strain of 8) and is made only where LAMMPS imports; ``granular-tdgl particles``
(N = 2000, strain 40) is the real check, and docs/particles.md holds its verdict over 40
points.
"""

# %%
# Every closure at one point, e = 0.9 and ν0 = 0.4
# ------------------------------------------------
# In grains' units (m γ̇² d²): T the temperature, p the pressure, −P_xy the shear stress, and
# g(ν0). In grains the paper's θ0 is twice the measured temperature (docs/particles.md).
import importlib.util

import matplotlib.pyplot as plt
import numpy as np

from coefficients import RADIAL_DISTRIBUTIONS, TRANSPORTS, Closure
from particles import predict

E, NU0 = 0.9, 0.4
predictions = [predict(Closure(g=g, transport=t), E, NU0) for g in RADIAL_DISTRIBUTIONS
               for t in TRANSPORTS]  # fmt: skip
print(f"{'g':16s} {'transport':12s} {'T':>8s} {'p':>8s} {'-P_xy':>8s} {'g(nu0)':>7s}")
for p in predictions:
    print(
        f"{p.g:16s} {p.transport:12s} {p.temperature:8.4f} {p.pressure:8.4f} "
        f"{p.shear_stress:8.4f} {p.g_contact:7.4f}"
    )

# %%
# The closures part where the disks are dense: the temperature each predicts against ν0.
nu = np.linspace(0.05, 0.6, 23)
fig, ax = plt.subplots(layout="constrained")
for g in RADIAL_DISTRIBUTIONS:
    for t, style in zip(TRANSPORTS, ("-", "--"), strict=True):
        temperature = [predict(Closure(g=g, transport=t), E, n).temperature for n in nu]
        ax.semilogy(nu, temperature, style, label=f"g = {g}, {t}")
ax.set(xlabel="ν0 (area fraction)", ylabel="T / (m γ̇² d²)")
ax.set_title("uniform shear of disks, e = 0.9: each closure's temperature", fontsize=10)
ax.legend(fontsize=7, ncols=2)

# %%
# A tiny particle run
# -------------------
# :class:`particles.UniformShear` runs the Lees–Edwards shear in blocks of strain 0.5; each
# block reports its mean temperature. 64 disks and 16 blocks are far too few for a
# measurement (the check wants 2000 disks and at least 16 stationary blocks): this shows the
# machinery and the order of magnitude, not a verdict.
if importlib.util.find_spec("lammps") is None:
    print("LAMMPS is not installed (pip install -e '.[particles]'): no particle run here")
else:
    from particles import UniformShear

    shear = UniformShear(E, NU0, particles=64, seed=0)
    try:
        blocks = list(shear.blocks(8.0))
    finally:
        shear.close()
    strain = [b.strain for b in blocks]
    measured = [b.temperature for b in blocks]
    print(f"{len(blocks)} blocks; T of the last 8: {np.mean(measured[-8:]):.4f}")
    fig, ax = plt.subplots(layout="constrained")
    ax.plot(strain, measured, "ko-", label="64 disks (LAMMPS), block means")
    for p in predictions:
        if p.transport == "paper":
            ax.axhline(p.temperature, ls=":", color="C0", lw=1)
    henderson = predictions[0]
    ax.axhline(henderson.temperature, color="C0", label="predictions (transport = paper)")
    ax.set(xlabel="strain γ̇t", ylabel="T / (m γ̇² d²)")
    ax.set_title(f"uniform shear, e = {E}, ν0 = {NU0}: a 64-disk run", fontsize=10)
    ax.legend(fontsize=8)
