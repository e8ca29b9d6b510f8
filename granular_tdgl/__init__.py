"""The application layer: scenes, the ``run`` job and its files, sweeps of runs, the checks
against the hydrodynamics, and the command line.

``scene`` (the TOML schema, docs/scenes.md) → ``resources`` (memory, disk and frames, refused
before any work) → ``problem`` (coefficients, equation, grid, initial state, stop rule) →
``run`` (segments, frames, resume) with ``runfile`` (the one owner of ``run.h5``) and ``lock``
(one writer per directory) → ``reconstruct`` (ν(x, y) from Ā) and ``plots``; ``sweep_schema``,
``sweep_kinds``, ``sweep_point``, ``sweep_table``, ``sweep_plot``, ``sweep`` (runs or particle
checks over parameters and seeds on dask.distributed, docs/sweeps.md); ``grains`` (the
particle check, :mod:`particles` against the closures); ``compare`` (the TDGL held against
:mod:`hydro`);
``cli``, ``console``, ``startup`` and ``commands`` (the ``granular-tdgl`` command, one module
per sub-command). Imports :mod:`tdgl.core`, :mod:`tdgl.analysis`, :mod:`hydro` and
:mod:`coefficients`, never the reverse.
"""
