"""
Sweeps on Dask
==============

A sweep runs one scene over a product (or zip) of values of its keys, each point a task on a
Dask cluster, and collects one row per point in ``sweep.csv``. The same call runs on a laptop
(a local cluster of processes, the default) and on a cluster (the address of its scheduler,
``scheduler=``): only the address changes.

Small on purpose: 2 × 2 points of a 1D layering run on 64 grid points, on an in-process
cluster of two single-threaded workers (threads, so that the page builds without starting
processes). ``granular-tdgl sweep examples/sweeps/layering_nu0.toml`` is the full sweep of
the gallery's ``sweep_layering_nu0`` figure (112 points; docs/sweeps.md).
"""

# %%
# The sweep: the granular 1D layering equation at e = 0.99, ε = 0.01, over two ν0 and two
# seeds of the initial noise, each run to the validity bound (a reconstructed field 10 % off
# its base value), which gives ``breakdown_tau``.
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
from distributed import LocalCluster

from granular_tdgl.sweep import sweep
from granular_tdgl.sweep_schema import sweep_from_dict

scene = {
    "model": {"kind": "granular", "e": 0.99, "nu0": 0.4, "eps": 0.01},
    "equation": {"kind": "layering", "order": "cubic-quintic"},
    "domain": {"unit": "critical_wavelength", "length": [10.0], "points": [64]},
    "initial": {"kind": "noise", "amplitude": 1e-3, "seed": 7},
    "time": {"end": 2.0e5, "interval": 2.0e4},
}
axes = {"model.nu0": [0.4, 0.5], "initial.seed": [0, 1]}
spec = sweep_from_dict({"scene": scene, "axes": axes, "plot": "breakdown_tau"})

# %%
# A laptop and a cluster differ by where the scheduler is. Here it is an in-process
# ``LocalCluster``; on a cluster it would be, for example, ``SLURMCluster(...)`` of
# dask-jobqueue or a ``dask scheduler`` started by hand, and ``sweep(spec, out,
# scheduler=ADDRESS)`` the same. Without ``scheduler=`` the sweep starts its own local cluster
# of processes, one per core (``workers=`` sets how many).
out = Path(tempfile.mkdtemp()) / "sweep"
cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=":0")
with cluster:
    table = sweep(spec, out, scheduler=cluster.scheduler_address, progress=False)
print(f"{table.attrs['ran']} points run; files: {sorted(p.name for p in out.iterdir())}")
print(table[["model.nu0", "initial.seed", "status", "breakdown_tau"]].to_string(index=False))

# %%
# The table is a pandas DataFrame (and ``sweep.csv``); the weakly nonlinear expansion breaks
# down sooner at the larger ν0:
fig, ax = plt.subplots(layout="constrained")
for seed, rows in table.groupby("initial.seed"):
    ax.plot(rows["model.nu0"], rows["breakdown_tau"], "o-", label=f"seed {seed}")
ax.set(xlabel="ν0 (mean area fraction)", ylabel="τ at the validity bound (slow time)")
ax.set_title("granular layering TDGL, e = 0.99, ε = 0.01, 64 points: 4-point sweep", fontsize=10)
ax.ticklabel_format(useOffset=False)
ax.legend()
