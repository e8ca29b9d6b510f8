"""Analysis of the TDGL equations: steady states, plane waves, continuation, bifurcation sweeps.

Modules, one idea each:

* :mod:`~tdgl.analysis.steady` — homogeneous steady states, their stability, the class;
* :mod:`~tdgl.analysis.planewaves` — plane waves, the Bloch spectrum, the Eckhaus band;
* :mod:`~tdgl.analysis.continuation` — periodic steady solutions by Newton–Krylov and their
  pseudo-arclength continuation in σ;
* :mod:`~tdgl.analysis.sweep` — bifurcation sweeps over ν0, e, ε (granular) or σ (generic),
  the memory a sweep needs;
* :mod:`~tdgl.analysis.classification` — the (e, ν0) plane classified at fixed ε;
* :mod:`~tdgl.analysis.roots` — sign changes and runs along a grid;
* :mod:`~tdgl.analysis.table` — the CSV schema of a sweep, its writer and reader;
* :mod:`~tdgl.analysis.report` — the text summary of a sweep;
* :mod:`~tdgl.analysis.plot` — its figures (matplotlib, imported inside the functions).

Layer rule: this package imports :mod:`tdgl.core` and :mod:`coefficients` at most, never
:mod:`granular_tdgl`; importing any module here costs neither matplotlib nor py-pde.
"""
