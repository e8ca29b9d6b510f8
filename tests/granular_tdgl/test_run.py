"""The main job: end-to-end runs in quick mode, the file against the solver, interruption and
resume, refusing to overwrite."""

from __future__ import annotations

import dataclasses
import itertools
import signal
import subprocess
import sys

import h5py
import numpy as np
import pde
import pytest

import tdgl
import tdgl.core.stepping.controller
from coefficients import GranularShear
from granular_tdgl import cli, run
from granular_tdgl.runfile import RunFile
from granular_tdgl.scene import default_scene, load_scene, quick
from tests.support import ROOT

EXAMPLES = [p for p in sorted((ROOT / "examples").glob("*.toml")) if not load_scene(p).is_box]
SCENES = [("builtin-default", None), *((p.stem, p) for p in EXAMPLES)]


def quick_scene(path):
    return quick(default_scene() if path is None else load_scene(path))


def read(path):
    storage = pde.FileStorage(path, write_mode="readonly")
    times, data = np.array(storage.times), np.array(storage.data[: len(storage)])
    storage.close()
    return times, data


@pytest.mark.parametrize(("name", "path"), SCENES, ids=[s[0] for s in SCENES])
def test_scene_runs_and_the_file_holds_the_solver_result(tmp_path, name, path):
    scene = quick_scene(path)
    result = run.run(scene, out=tmp_path, progress=False, plots=name == "builtin-default")
    assert result.status in ("complete", "stopped")
    times, data = read(tmp_path / run.FILENAME)
    p = result.problem
    assert times[0] == p.t_start and len(times) == len(data) >= 2
    # one direct solver call over the whole span, from the stored initial state
    initial = pde.ScalarField(p.state.grid, data[0], dtype=complex)
    np.testing.assert_array_equal(data[0], p.state.data)
    try:
        reference = tdgl.solve(p.eq, initial, (times[0], times[-1]), **p.options).data
    except (tdgl.AmplitudeStop, tdgl.BlowUpError) as err:
        reference = np.asarray(err.state.data)
    scale = np.abs(reference).max()
    np.testing.assert_allclose(data[-1], reference, rtol=0, atol=1e-4 * scale)
    if name == "builtin-default":
        for plot in run.PLOTS:
            assert (tmp_path / plot).stat().st_size > 0
        assert f"ξ-terms dropped from τ = {p.t_start:.6g} on" in run.summary(result)


def segmented_reference(problem):
    """The same segments as the runner, by direct solver calls carrying the step size from one
    segment to the next as the runner does: equal to round-off."""
    state, t, dt = problem.state, problem.t_start, problem.scene.time.dt
    for t_next in problem.output_times()[1:]:
        options = {**problem.options, "dt": dt}
        try:
            state, info = tdgl.solve(problem.eq, state, (t, t_next), ret_info=True, **options)
        except tdgl.AmplitudeStop as err:
            # the runner repeats the crossing step, from the last state within the bound,
            # with steps ≤ (τ_stop − t)/100
            cap = (err.t - t) / 100.0
            options = {**options, "dt": min(dt, cap), "dt_max": cap}
            t_before, before = err.before
            assert t <= t_before < err.t and np.abs(before.data).max() < err.bound
            with pytest.raises(tdgl.AmplitudeStop) as closer:
                tdgl.solve(problem.eq, before, (t_before, err.t), **options)
            return np.asarray(closer.value.state.data)
        t, dt = t_next, info["solver"]["dt_next"]
    return state.data


def breakdown_scene():
    """Granular layering 1D with a larger seed amplitude: reaches the validity bound fast."""
    scene = quick(load_scene(EXAMPLES[[p.stem for p in EXAMPLES].index("granular_layering_1d")]))
    initial = dataclasses.replace(scene.initial, amplitude=0.1)
    time = dataclasses.replace(scene.time, end=5.0e4, interval=2.5e3)
    return dataclasses.replace(scene, initial=initial, time=time)


def test_breakdown_is_reported_and_stored(tmp_path):
    result = run.run(breakdown_scene(), out=tmp_path, progress=False, plots=False)
    assert result.status == "stopped"
    times, data = read(tmp_path / run.FILENAME)
    b = result.breakdown
    assert b["tau"] == times[-1] and b["max_amplitude"] == pytest.approx(np.abs(data[-1]).max())
    assert result.problem.bound[0] <= b["max_amplitude"] <= 1.05 * result.problem.bound[0]
    assert max(v for k, v in b.items() if k not in ("tau", "max_amplitude")) >= 0.1
    np.testing.assert_array_equal(data[-1], segmented_reference(result.problem))
    text = run.summary(result)
    e_and_eps = [r for r in text.splitlines() if r.startswith("  e and eps: ")]
    assert len(e_and_eps) == 1 and "D_chi = eps^2 = 0.0001" in e_and_eps[0]
    assert f"not 1-e^2 = {1 - 0.99**2:.3g}" in e_and_eps[0]
    assert "validity bound (a field 10 % off its base value; not hydro-check's nonlinear " in text
    assert f"departure, the growth rate 10 % off σ): τ = {b['tau']:.6g}" in text
    assert "weak nonlinearity" not in text
    # the equation with its coefficients' names: γ̄ is not printed as the quintic coefficient
    c = GranularShear(e=0.99, nu0=0.4, eps=0.01).tdgl()
    assert (
        f"∂τA = σ*A + d*∂ζ²A + β*A*|A|² + εγ*A*|A|⁴ with σ = {c.sigma_c:g}, d = {c.d:g}, "
        f"β = {c.beta:g}, εγ = {0.01 * c.gamma:g} (ε = 0.01, γ = {c.gamma:g})\n"
    ) in text
    assert "granular coefficients (analytic): σ = σ_c, d = d̄, β = β̄, γ = γ̄ at q_c" in text


def interrupt_on_append(monkeypatch, at, hard):
    """Interrupt the ``at``-th frame write: a real SIGINT, or a KeyboardInterrupt raised after
    the data row and before its time is written (``hard``), as a kill would leave it."""
    original = RunFile.append
    calls = []

    def append(self, data, time, dt_next):
        calls.append(time)
        if len(calls) != at:
            return original(self, data, time, dt_next)
        if hard:
            n = self.frames
            with h5py.File(self.path, "a") as f:
                f["data"].resize((n + 1, *f["data"].shape[1:]))
                f["data"][n] = data
            raise KeyboardInterrupt
        signal.raise_signal(signal.SIGINT)
        return original(self, data, time, dt_next)

    monkeypatch.setattr(RunFile, "append", append)


def interrupt_while_stepping(monkeypatch, at):
    """A real SIGINT inside the ``at``-th solver call (py-pde's controller catches it)."""
    original = tdgl.core.stepping.controller.Controller.advance
    calls = []

    def advance(self, *args):
        calls.append(1)
        if len(calls) == at:
            signal.raise_signal(signal.SIGINT)
        return original(self, *args)

    monkeypatch.setattr(tdgl.core.stepping.controller.Controller, "advance", advance)


@pytest.mark.parametrize("how", ["sigint-write", "mid-write", "sigint-step"])
def test_interrupted_run_leaves_a_readable_file_and_resume_matches(tmp_path, monkeypatch, how):
    scene = breakdown_scene()
    full = run.run(scene, out=tmp_path / "full", progress=False, plots=False)
    _, expected = read(tmp_path / "full" / run.FILENAME)
    with monkeypatch.context() as m:
        if how == "sigint-step":
            interrupt_while_stepping(m, at=3)
        else:
            interrupt_on_append(m, at=3, hard=how == "mid-write")
        handler = signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a fresh process
        try:
            part = run.run(scene, out=tmp_path / "part", progress=False, plots=False)
        finally:
            signal.signal(signal.SIGINT, handler)
    assert part.status == "interrupted", (part.stop, handler)  # the handler found, if it fails
    times, data = read(tmp_path / "part" / run.FILENAME)
    assert len(times) == (2 if how == "mid-write" else 3) and np.all(np.isfinite(data))
    resumed = run.run(scene, out=tmp_path / "part", resume=True, progress=False, plots=False)
    assert resumed.status == full.status and resumed.resumed_at == times[-1]
    times2, data2 = read(tmp_path / "part" / run.FILENAME)
    np.testing.assert_array_equal(times2, read(tmp_path / "full" / run.FILENAME)[0])
    np.testing.assert_allclose(data2[-1], expected[-1], rtol=1e-13, atol=0)


@pytest.mark.parametrize("mode", ["r", "a"])
def test_a_reader_holding_the_file_open_does_not_stop_the_run(tmp_path, monkeypatch, mode):
    """Another process opens run.h5 (read-only, or for appending: HDF5's shared and exclusive
    locks) after the first frame and holds it: the run writes on and ends as the run alone."""
    scene = breakdown_scene()
    alone = run.run(scene, out=tmp_path / "alone", progress=False, plots=False)
    original, readers = RunFile.append, []

    def append(self, *args, **kwargs):
        if self.frames == 1 and not readers:
            hold = f"import h5py, time; f = h5py.File({str(self.path)!r}, {mode!r}); "
            readers.append(subprocess.Popen(
                [sys.executable, "-c", hold + "print('open', flush=True); time.sleep(60)"],
                stdout=subprocess.PIPE, text=True,
            ))  # fmt: skip
            assert readers[0].stdout.readline().strip() == "open"
        return original(self, *args, **kwargs)

    monkeypatch.setattr(RunFile, "append", append)
    try:
        watched = run.run(scene, out=tmp_path / "watched", progress=False, plots=False)
    finally:
        for reader in readers:
            reader.kill()
            reader.wait()
    assert readers and watched.status == alone.status
    times, data = read(tmp_path / "watched" / run.FILENAME)
    expected_times, expected = read(tmp_path / "alone" / run.FILENAME)
    assert len(times) == len(expected_times) > 2
    np.testing.assert_array_equal(data, expected)


def test_nothing_is_overwritten_unless_asked(tmp_path, capsys):
    args = [
        "run",
        str(EXAMPLES[0].parent / "plane_wave_1d.toml"),
        "--quick",
        "--out",
        str(tmp_path),
        "--no-progress",
        "--no-plots",
    ]
    assert cli.main(args) == 0
    with h5py.File(tmp_path / run.FILENAME, "r") as f:
        first = f["times"][:]
    (tmp_path / run.FILENAME).touch()
    stamp = (tmp_path / run.FILENAME).stat().st_mtime_ns
    assert cli.main(args) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (tmp_path / run.FILENAME).stat().st_mtime_ns == stamp
    assert cli.main([*args, "--overwrite"]) == 0
    assert cli.main([*args, "--resume"]) == 0
    assert "already finished" in capsys.readouterr().out
    np.testing.assert_array_equal(read(tmp_path / run.FILENAME)[0], first)


def test_bad_scene_on_the_command_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[domain]\npoints = [-3]\n[equation]\nkind = 'layering'\n")
    assert cli.main(["run", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "domain.points[0]" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_segments_carry_the_step_size_and_match_one_call(tmp_path):
    """Issue 12: the segmented run continues with the last step size; it agrees with one solver
    call over the same span to the tolerance, and takes no more steps than that one call plus
    one per segment end (restarting each segment from time.dt takes more)."""
    scene = load_scene(ROOT / "examples" / "cubic_quintic_1d.toml")  # 12 segments, saturating
    result = run.run(scene, out=tmp_path, progress=False, plots=False)
    assert result.status == "complete"
    p = result.problem
    times, data = read(tmp_path / run.FILENAME)
    one, info = tdgl.solve(p.eq, p.state, (times[0], times[-1]), ret_info=True, **p.options)
    one, single = one.data, info["solver"]["steps"]
    scale = np.abs(one).max()
    np.testing.assert_allclose(data[-1], one, rtol=0, atol=20 * p.options["tolerance"] * scale)
    restarted, state = 0, p.state
    for t0, t1 in itertools.pairwise(times):
        state, info = tdgl.solve(p.eq, state, (t0, t1), ret_info=True, **p.options)
        restarted += info["solver"]["steps"]
    assert result.steps <= single + len(times) - 1 < restarted


def test_the_default_scene_by_dop853_agrees_with_etdrk4(tmp_path):
    """solver.scheme = "dop853" runs the same Fourier system with an independent integrator:
    the final frames of the two runs agree to the tolerance's order."""
    base = default_scene()
    scenes = {
        method: dataclasses.replace(
            base,
            time=dataclasses.replace(base.time, end=2.0e4),
            solver=dataclasses.replace(base.solver, scheme=method),
        )
        for method in ("etdrk4", "dop853")
    }
    finals = {}
    for method, scene in scenes.items():
        result = run.run(scene, out=tmp_path / method, progress=False, plots=False)
        assert result.status == "complete"
        assert f"{method.upper()} steps" in run.summary(result)
        finals[method] = read(tmp_path / method / run.FILENAME)[1][-1]
    scale = np.abs(finals["etdrk4"]).max()
    tolerance = base.solver.tolerance
    np.testing.assert_allclose(
        finals["dop853"], finals["etdrk4"], rtol=0, atol=10 * tolerance * scale
    )
