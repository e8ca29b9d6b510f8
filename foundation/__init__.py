"""The ground floor: what every package of the project may import and which imports none of them.

* :mod:`foundation.checks` — input checks that name the parameter, its value and its range;
* :mod:`foundation.memory` — the memory guard of every solver;
* :mod:`foundation.jets` — truncated Taylor jets, the exact derivatives of every closure and of
  the hydrodynamic right-hand sides;
* :mod:`foundation.stepper` — the stepper contract of every time integrator, its registry and
  the one step-size rule.

Pure numpy.
"""
