"""The TDGL held against the hydrodynamics it was derived from (eq:hy1–eq:hy4, :mod:`hydro`).

``check`` (``granular-tdgl hydro-check``: a direct simulation of the layering beside the uniform
TDGL), ``diagram_request``, ``diagram``, ``diagram_summary`` and ``diagram_plot``
(``granular-tdgl bifurcation --model hydro``: the steady layered branches beside the TDGL's),
``verdict`` (what the hydrodynamics says at a point or along a sweep, one line beside the
paper's, in every granular summary).
"""
