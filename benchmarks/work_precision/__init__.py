"""Work-precision benchmarks of the TDGL solvers.

Run: ``python -m benchmarks.work_precision [--quick] [--scenes abc] [--no-docs]``.

Modules: :mod:`.scenes` (the problems), :mod:`.reference`, :mod:`.runs` (timed runs of each
solver), :mod:`.dedalus`, :mod:`.comparisons` (one scene's points), :mod:`.side_measurements`,
:mod:`.summary`, :mod:`.page` and :mod:`.figure` (the outputs), ``__main__`` (the command line).

Scenes
    (a) 1D layering, cubic-quintic, saturating generic real coefficients, complex noise,
        2048 points (stiff: the stencils' |λ|max ≈ 1700), T = 200 (200 growth times).
    (b) 2D hybrid with the granular d̄1(τ), d̄2(τ) (e = 0.99, ν0 = 0.4, ε = 0.01), 256×256,
        from the first well-posed time t_safe (the run from τ = 0 raises IllPosedError: d̄1 < 0
        on τ ∈ [0.35, t_safe]) to τ = 150, through the d̄1, d̄2 transient and far beyond it,
        short of the finite-time blow-up (β̄, γ̄ > 0; |A| grows from 0.8 to about 1.3).
    (c) 2D, generic saturating coefficients with constant anisotropic d1, d2, 256×256, from
        small noise to a saturated pattern of domains and phase defects, T = 20.
    (d) 2D, complex coefficients, constant anisotropic d1, d2, mildly stiff (grid spacing 1/2:
        the stencils' |λ|max ≈ 30, DOP853's stable step ≈ 0.2), 256×256, T = 20 (the mildly
        stiff 2D complex problem of an independent harness).

Comparisons
    (1) time integrators alone, on the semi-discrete system of py-pde's stencils: each of our
        schemes (ETDRK4, ETD(3,5)) with ``symbols="stencil"`` against py-pde's solvers, error
        against a tight reference of that system;
    (2) the continuous problem: error against a spectral reference on a finer grid, each
        solver on a range of grids (the frontier over grid size and tolerance). Dedalus 3, where
        it is installed, is run here on (a) and (c) (IMEX RK443, fixed steps, dealias 3/2).

The references are computed by a *different* method: a Lawson (integrating-factor) classical
RK4 with fixed steps h and h/2, Richardson-extrapolated; |u_h − u_h/2| gives its error bound.

Timing: wall time, median of repeats, of a warm stepper (py-pde's compilation done once per
stepper and reported separately; a stepper is reused for all repeats, and the scipy solver's
stepper for all tolerances; Dedalus's build and its factorisation for each step size likewise).
All numbers of one run are measured side by side, so ratios are meaningful even on a shared
machine; absolute times are not.
"""

import warnings

warnings.filterwarnings("ignore", category=DeprecationWarning)
warnings.filterwarnings("ignore", category=UserWarning)
