"""The default ``granular-tdgl run``'s stepping at equal final-state error: old against new.

Run: ``python -m benchmarks.default_run [--quick] [--no-docs] [--out DIR] [--old-tree DIR]``.

The target: the default run's stepping ≥ 5× faster than that of commit 7dcda73 *at the same
final-state error*. There each output segment is one solver call restarted from ``time.dt`` =
1e-3, with step-doubling ETDRK4 and a tolerance absolute below |A| = 1; in this tree
``dt_next`` is carried across segments, the error estimate is embedded and the tolerance is
relative to max|A|.

What is timed
    The run job's stepping exactly as ``granular-tdgl run`` does it, through each code's own
    ``granular_tdgl.run._segment`` (one solver call per output interval, the stop amplitude, the
    bound located again with capped steps), with the frame storage replaced by an in-memory
    stand-in: no HDF5, no plots, no progress bar, no start-up (build of the problem). Two
    times per run: to τ_c, the last output time before the validity stop (the state compared),
    and the whole stepping to the stop (what the run's "stepping" reports, minus I/O).

The scene
    :func:`granular_tdgl.scene.default_scene` with ``solver.tolerance`` swept.
    ``solver.hybrid_tol`` is fixed at its default-tolerance value 1e-7 for every tolerance: by
    default it is 0.1·tolerance, and it moves the start t_safe (0.55 at 1e-3, 0.80 at 1e-6,
    1.08 at 1e-12), so a tolerance sweep would otherwise compare different problems. Both codes
    build the same problem from it (coefficients, grid, initial noise, t_safe and the ξ-term
    drop time are checked equal, and the spectral symbols and nonlinearity are the same code).

Error
    Relative L2 of the state at τ_c against one reference: this tree's ETDRK4 at tolerance
    1e-12 in one call, checked against scipy's DOP853 (rtol 1e-13) on a right-hand side written
    here with numpy FFTs (and against the old code at a tight tolerance).

Timing: each code runs in its own persistent subprocess (:mod:`.worker`, the old one with
``PYTHONPATH=<old tree>``, its ``tdgl.__file__`` checked); the two are asked in turn, one at a
time, tolerance by tolerance, after a discarded warm-up run each; median of the repeats.

Modules: :mod:`.worker` (the timed stepping, run as a script in either tree), :mod:`.driver`
(the workers, the reference and the sweep), :mod:`.frontier` (costs at equal error),
:mod:`.page` (the generated page), ``__main__`` (the command line).
"""

import os

WORKER_ENV = dict(os.environ)
"""The environment of the timed workers: as given, without the driver's BLAS pinning below."""
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # the driver's DOP853: threaded BLAS is 20x slower here
