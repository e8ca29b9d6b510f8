"""The fault-injection cases and their judges: every bad input and fault ends in a clear error
or a correct result, and no run is lost.

Each case drives the real command line in a subprocess (``python -m granular_tdgl.cli``) where
the command line is the entry point, or the library where the library is, and judges: the exit
code, no "Traceback" on stderr, that the message names the key, parameter or file, and that
nothing on disk was changed or lost (checksums before and after). ``tests/test_faults.py`` runs
the cases as tests; ``python -m benchmarks.faults`` writes their table (docs/faults_generated.md).
"""

from __future__ import annotations

from .harness import Case, Outcome, run_case
from .messages import (
    bifurcation_out_and_numbers,
    closure_options,
    coefficient_domain,
    coefficients_at_stable_point,
    hydro_and_sweep_sizes,
    hydro_check_tau_end,
    library_types,
    output_directory_faults,
    scene_files,
    scene_values,
    sizes,
    stable_point_advice,
    sweep_axis_values,
)
from .runs import (
    ctrl_c_at_start,
    damaged_run_file,
    kill9_then_resume,
    overwrite_replaces_whole_run,
    overwrite_while_running,
    resume_rules,
    second_writer_refused,
)
from .wrong_results import (
    dt_longer_than_span,
    huge_coefficients,
    library_time_arguments,
    max_memory_values,
    nonfinite_initial_state,
    sweep_failed_points,
)

__all__ = ["CASES", "Case", "Outcome", "run_case"]

CASES = [
    Case("silently wrong", "dt larger than the span", dt_longer_than_span, slow=True),
    Case("silently wrong", "bad t_range / dt in tdgl.solve", library_time_arguments),
    Case("silently wrong", "NaN / huge initial state", nonfinite_initial_state, slow=True),
    Case("silently wrong", "d = 1e308, eps = 1e308", huge_coefficients, slow=True),
    Case("concurrency", "--overwrite while a run is going", overwrite_while_running, slow=True),
    Case("concurrency", "second writer on a running directory", second_writer_refused, slow=True),
    Case("lost or damaged output", "kill -9 then --resume", kill9_then_resume, slow=True),
    Case(
        "lost or damaged output",
        "truncated/garbage/empty/foreign run.h5",
        damaged_run_file,
        slow=True,
    ),
    Case(
        "lost or damaged output",
        "--overwrite replaces the run as a whole",
        overwrite_replaces_whole_run,
        slow=True,
    ),
    Case(
        "unclear message",
        "output directory is a file / under a file (run, sweep, hydro-check, bifurcation)",
        output_directory_faults,
        slow=True,
    ),
    Case("unclear message", "sizes far too large (memory guard)", sizes, slow=True),
    Case(
        "unclear message",
        "hydro-check and sweep sizes far too large",
        hydro_and_sweep_sizes,
        slow=True,
    ),
    Case("unclear message", "coefficients outside the domain", coefficient_domain, slow=True),
    Case("unclear message", "bad scene values", scene_values, slow=True),
    Case("unclear message", "closure options and their ranges", closure_options, slow=True),
    Case("unclear message", "scene and initial files", scene_files, slow=True),
    Case("unclear message", "coefficients --q at a stable point", coefficients_at_stable_point),
    Case("interrupt", "Ctrl-C in the first second", ctrl_c_at_start),
    Case("unclear message", "--resume rules", resume_rules, slow=True),
    Case("unclear message", "library types", library_types),
    Case("unclear message", "sweep axis values of the wrong type", sweep_axis_values, slow=True),
    Case(
        "silently wrong",
        "sweep with a failed point; default --out",
        sweep_failed_points,
        slow=True,
    ),
    Case(
        "unclear message",
        "bifurcation --out DIR/, --beta abc",
        bifurcation_out_and_numbers,
        slow=True,
    ),
    Case("unclear message", "hydro-check --tau-end 1e30", hydro_check_tau_end, slow=True),
    Case(
        "unclear message",
        "advice at a stable point (--q, model.q)",
        stable_point_advice,
        slow=True,
    ),
    Case("silently wrong", "run --max-memory nan / -1", max_memory_values),
]
