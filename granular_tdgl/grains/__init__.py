"""The grains held against the kinetic theory: particle runs (:mod:`particles`) beside every
closure's prediction, as the ``granular-tdgl particles`` command writes them."""
