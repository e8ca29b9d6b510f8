"""
The bifurcation diagram of the hydrodynamics
=============================================

The paper's TDGL predicts, at e = 0.99 and ε = 0.01, a layering instability past an onset in
ν0. The hydrodynamics it was derived from (``eq:hy1``–``eq:hy4``) answers directly: its steady
layered states, followed by pseudo-arclength continuation (:class:`hydro.LayerBranch`) from the
onset where the uniform shear loses stability, with their stability and the folds located on
the way.

Small on purpose: 24 grid points across one wavelength and the branch up to ν0 = 0.4; the
command ``granular-tdgl bifurcation --model hydro`` draws the full diagram (docs/hydro.md).
"""

# %%
# The setting: the box is one closed-form critical wavelength at ν0 = 0.4, in particle
# diameters.
import matplotlib.pyplot as plt
import numpy as np

from coefficients import GranularShear
from hydro import LayerBranch, LayeringDNS, Setting

box = LayeringDNS(GranularShear(e=0.99, nu0=0.4, eps=0.01), points=8).grid.length
setting = Setting(e=0.99, nu0=0.4, eps=0.01, box=box, points=24)
points = list(LayerBranch(setting, "nu0", (0.3, 0.4)))
print(f"box L = {box:.1f} particle diameters; {len(points)} points on the branch")
for p in points:
    if p.event:
        print(f"{p.event:6s} at ν0 = {p.value:.6f}, |Ā| = {p.summary.amplitude:.2f}")

# %%
# The branch leaves the onset towards smaller ν0 (subcritical), turns at a fold and comes back
# stable: between the fold and the onset a stable uniform shear and a stable band coexist.
nu0 = np.array([p.value for p in points])
amplitude = np.array([p.summary.amplitude for p in points])
stable = np.array([bool(p.stable) for p in points])
fig, ax = plt.subplots(layout="constrained")
ax.plot(nu0, np.where(stable, amplitude, np.nan), "C0-", label="steady band, stable")
ax.plot(nu0, np.where(stable, np.nan, amplitude), "C3--", label="steady band, unstable")
onset = points[0].value
ax.plot([0.3, onset], [0, 0], "k-", lw=2, label="uniform shear, stable")
ax.plot([onset, 0.4], [0, 0], "k:", lw=2, label="uniform shear, unstable")
for p in points:
    if p.event == "fold":
        ax.plot(p.value, p.summary.amplitude, "ks", ms=6, label=f"fold, ν0 = {p.value:.4f}")
ax.set(xlabel="ν0 (mean area fraction)", ylabel="|Ā| (layering amplitude)", xlim=(0.35, 0.4))
ax.set_title(f"hydrodynamics, e = 0.99, ε = 0.01, box {box:.0f} d, N = 24", fontsize=10)
ax.legend(fontsize=8)

# %%
# On the stable upper branch at ν0 = 0.4 the band is dense: its densest point lies beyond
# the range of the closure's g(ν), where the hydrodynamics itself stops being trustworthy.
s = points[-1].summary
print(f"ν0 = {points[-1].value:.2f}: |Ā| = {s.amplitude:.2f}, ν_max = {s.nu_max:.4f}")
print(f"beyond the range of g(ν) (ν < 0.7): {s.outside_validity}")
