"""The commands of ``granular-tdgl``, one module each: ``coefficients``, ``bifurcation`` (the
TDGL's diagram; ``hydro_bifurcation`` for its ``--model hydro``), ``run``, ``sweep`` and
``hydro_check``. Each has ``add_parser(subparsers)`` and ``main(args) -> int``; building a
parser imports nothing heavy (the command line starts fast), ``main`` imports what it needs.
Shared parts: ``routes`` (the coefficient route option, ``--route``), ``coefficient_table``
(the table of ``coefficients``), ``diagram_outputs`` (``bifurcation``'s ``--out``) and
``extras`` (the one line naming a missing optional extra).
"""
