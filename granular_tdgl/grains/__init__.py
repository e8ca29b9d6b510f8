"""The grains held against the kinetic theory: particle runs (:mod:`particles`) beside every
closure's prediction, as the ``granular-tdgl particles`` command writes them (:mod:`.check`,
:mod:`.tables`, the sweep point :mod:`.point`), and the layering instability of a sheared
column beside the hydrodynamics' growth rates (:mod:`.column_files`, :mod:`.layering`)."""
