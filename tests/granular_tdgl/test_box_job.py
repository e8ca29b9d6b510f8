"""The shearing-box job (granular_tdgl.box_job through ``granular-tdgl run``): the file against the
library's integration, the initial state against the scene's amplitude, interruption and
resume, the stops, the guard, the lock and the scene's rules."""

from __future__ import annotations

import signal

import h5py
import numpy as np
import pde
import pytest

from coefficients import GranularShear
from granular_tdgl import cli, run
from granular_tdgl.lock import OutputLockedError, output_lock
from granular_tdgl.problem import noise
from granular_tdgl.resources import ResourceError
from granular_tdgl.runfile import RunFile
from granular_tdgl.scene import SceneError, load_scene, quick, scene_from_dict
from hydro import LayeringDNS, ShearingBoxDNS
from hydro.box_amplitude import envelope
from hydro.box_integrate import BoxStepper
from hydro.box_integrate import run as box_run
from tests.support import ROOT

SMALL = {
    "equation": {"kind": "shearing-box"},
    "domain": {"length": [2.0, 4.0], "points": [8, 32]},  # remap period ε·2/4 = 0.005
    "initial": {"amplitude": 1e-2, "correlation": [0.3, 1.0], "seed": 3},
    "time": {"end": 0.02, "interval": 0.005, "dt": 1e-4},
    "solver": {"tolerance": 1e-5},
}


def small(**changes):
    data = {key: dict(value) for key, value in SMALL.items()}
    for key, value in changes.items():
        section, name = key.split(".")
        data.setdefault(section, {})[name] = value
    return scene_from_dict(data)


def frames(path):
    with h5py.File(path, "r") as f:
        n = int(f.attrs["data_length"])
        return {name: np.array(f[name][:n]) for name in f}


def test_frames_are_the_library_integration_and_start_from_the_scene_amplitude(tmp_path):
    scene = small()
    result = run.run(scene, out=tmp_path, progress=False, plots=False)
    assert result.status == "complete"
    stored = frames(tmp_path / run.FILENAME)
    np.testing.assert_allclose(stored["times"], [0.0, 0.005, 0.01, 0.015, 0.02], atol=1e-15)
    # the initial Ā: the scene's noise, in the band |n_ζ| < M/2 = 2 and the de-aliased n_ξ
    flow = GranularShear(0.99, 0.4, 0.01)
    unit = 2 * np.pi / float(flow.q_c)
    grid = pde.CartesianGrid([(0, 2 * unit), (0, 4 * unit)], [8, 32], periodic=True)
    a0 = noise(grid, 1e-2, 3, (0.3 * unit, 1.0 * unit))
    spectrum = np.fft.fft2(a0)
    nx, ny = np.meshgrid(np.fft.fftfreq(8, 1 / 8), np.fft.fftfreq(32, 1 / 32), indexing="ij")
    spectrum[(np.abs(ny) >= 2) | (np.abs(nx) > 8 / 3)] = 0.0
    np.testing.assert_allclose(stored["data"][0], np.fft.ifft2(spectrum), rtol=0, atol=1e-12)
    # the frames: the library's run from the same fields, at the same outputs
    box = ShearingBoxDNS(flow, (2 * unit / 0.01, 4 * unit / 0.01), (8, 32))
    fields0 = dict(zip(("nu", "u", "w", "theta"), stored["fields"][0], strict=True))
    ref = box_run(box, fields0, 0.02, stored["times"], rtol=1e-5, h0=1e-4)
    for i, name in enumerate(("nu", "u", "w", "theta")):
        expected = getattr(ref, name)
        scale = np.abs(expected).max()
        np.testing.assert_allclose(stored["fields"][:, i], expected, rtol=0, atol=1e-10 * scale)
    # Ā of every frame is the projection of its fields (the laboratory grid is the sheared one)
    last = dict(zip(("nu", "u", "w", "theta"), stored["fields"][-1], strict=True))
    np.testing.assert_allclose(
        stored["data"][-1], envelope(box, last, float(flow.q_c)), atol=1e-14
    )
    assert abs(stored["strain"]).max() < 1e-12
    # and py-pde reads the file as a run of Ā over (ξ, ζ)
    storage = pde.FileStorage(tmp_path / run.FILENAME, write_mode="readonly")
    assert len(storage) == 5 and storage[0].grid.shape == (8, 32)
    storage.close()


def _interrupt_at(monkeypatch, call):
    original, calls = BoxStepper.advance, []

    def advance(self, target, progress=None):
        calls.append(target)
        if len(calls) == call:
            signal.raise_signal(signal.SIGINT)
        return original(self, target, progress)

    monkeypatch.setattr(BoxStepper, "advance", advance)


def test_interrupted_run_leaves_a_readable_file_and_resume_matches(tmp_path, monkeypatch):
    scene = small()
    complete = run.run(scene, out=tmp_path / "full", progress=False, plots=False)
    with monkeypatch.context() as m:
        _interrupt_at(m, 3)
        handler = signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            part = run.run(scene, out=tmp_path / "part", progress=False, plots=False)
        finally:
            signal.signal(signal.SIGINT, handler)
    assert part.status == "interrupted"
    stored = frames(tmp_path / "part" / run.FILENAME)
    assert len(stored["times"]) == 3 and RunFile(tmp_path / "part" / run.FILENAME).frames == 3
    assert RunFile(tmp_path / "part" / run.FILENAME).attributes()["status"] == "interrupted"
    resumed = run.run(scene, out=tmp_path / "part", resume=True, progress=False, plots=False)
    assert resumed.status == "complete" and resumed.resumed_at == stored["times"][-1]
    full, again = (
        frames(tmp_path / "full" / run.FILENAME),
        frames(tmp_path / "part" / run.FILENAME),
    )
    np.testing.assert_array_equal(again["times"], full["times"])
    assert part.steps + resumed.steps == complete.steps  # the same steps, to round-off:
    scale = np.abs(full["spectra"][-1]).max()
    np.testing.assert_allclose(again["spectra"][-1], full["spectra"][-1], atol=1e-13 * scale)
    np.testing.assert_allclose(again["dt_next"], full["dt_next"], rtol=1e-10)


def test_command_line_resume_exit_codes_and_summary(tmp_path, capsys, monkeypatch):
    scene = tmp_path / "box.toml"
    scene.write_text(
        '[equation]\nkind = "shearing-box"\n[domain]\nlength = [2.0, 4.0]\npoints = [8, 32]\n'
        "[time]\nend = 0.01\ninterval = 0.005\n"
    )
    out = tmp_path / "out"
    with monkeypatch.context() as m:
        _interrupt_at(m, 2)
        code = cli.main(["run", str(scene), "--out", str(out), "--no-progress", "--no-plots"])
    assert code == 130
    assert "interrupted (SIGINT)" in capsys.readouterr().err
    assert cli.main(["run", "--resume", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "status: complete" in text and "resumed at τ = 0.005" in text
    assert "  e and eps: theta0, the linear operator and the TDGL take the dissipation D_chi = " \
        "eps^2 = 0.0001" in text  # fmt: skip
    for line in ("paper (hybrid TDGL", "this DNS:", "hydrodynamics (its reduction"):
        assert sum(row.startswith(line) for row in text.splitlines()) == 1, line
    for plot in run.PLOTS:
        assert (out / plot).stat().st_size > 0
    assert cli.main(["run", str(scene), "--out", str(out), "--no-progress"]) == 2
    assert "--overwrite" in capsys.readouterr().err


def test_the_last_frame_is_at_time_end_also_for_an_interval_longer_than_the_run(tmp_path):
    # the frames of a run with a frame at every remap (period 0.005), the reference
    fine = run.run(small(**{"time.end": 0.025}), out=tmp_path / "fine", progress=False,
                   plots=False)  # fmt: skip
    reference = frames(fine.path)
    np.testing.assert_allclose(reference["times"], np.arange(6) * 0.005, atol=1e-15)
    for end, interval, kept in ((0.005, 0.01, [0, 1]), (0.025, 0.01, [0, 2, 4, 5])):
        scene = small(**{"time.end": end, "time.interval": interval})
        result = run.run(scene, out=tmp_path / f"{end}-{interval}", progress=False, plots=False)
        stored = frames(result.path)
        assert result.status == "complete" and result.steps > 0
        np.testing.assert_allclose(stored["times"], reference["times"][kept], atol=1e-15)
        expected = reference["fields"][kept]
        scale = np.abs(expected).max()
        np.testing.assert_allclose(stored["fields"], expected, rtol=0, atol=1e-4 * scale)


def test_stop_at_max_amplitude_is_the_first_frame_beyond_it(tmp_path):
    free = run.run(small(), out=tmp_path / "free", progress=False, plots=False)
    peaks = np.abs(frames(free.path)["data"]).max(axis=(1, 2))
    for bound in (0.5 * (peaks[0] + peaks[1]), 0.9 * peaks[1]):  # the first never reached
        scene = small(**{"stop.max_amplitude": float(bound)})
        result = run.run(scene, out=tmp_path / f"{bound:.6f}", progress=False, plots=False)
        stored = np.abs(frames(result.path)["data"]).max(axis=(1, 2))
        beyond = np.flatnonzero(peaks[1:] >= bound)  # checked at every frame after the first
        if beyond.size == 0:
            assert result.status == "complete" and len(stored) == len(peaks)
            continue
        first = 1 + int(beyond[0])
        assert result.status == "stopped" and len(stored) == first + 1
        assert result.breakdown["max_amplitude"] == pytest.approx(peaks[first], rel=1e-12)
        assert "stop.max_amplitude" in result.stop
        assert RunFile(result.path).attributes()["status"] == "stopped"


def test_stop_at_the_validity_bound_of_the_dns_fields(tmp_path):
    result = run.run(small(**{"stop.validity": 1e-4}), out=tmp_path, progress=False, plots=False)
    relative = result.breakdown
    assert result.status == "stopped" and "stop.validity" in result.stop
    status = [line for line in run.summary(result).splitlines() if line.startswith("status:")]
    assert status == [f"status: {result.stop}"] and result.stop.startswith("stopped at τ = ")
    assert max(relative[n] for n in ("nu", "u", "w", "theta")) >= 1e-4
    fields = frames(result.path)["fields"][-1]
    assert relative["nu"] == pytest.approx(np.abs(fields[0]).max() / 0.4, rel=1e-12)


def test_a_layer_plus_a_perturbation(tmp_path):
    flow = GranularShear(0.99, 0.4, 0.01)
    layer = LayeringDNS(flow, 4, 32)
    wave = np.cos(2 * np.pi * 4 * layer.y / layer.grid.length)  # four wavelengths: the carrier
    z = layer.uniform_state() + 0.02 * layer.scales.repeat(32) * np.tile(wave, 4)
    np.save(tmp_path / "layer.npy", layer.primitive(z))
    scene = small(**{"initial.kind": "layer", "initial.path": str(tmp_path / "layer.npy"),
                     "initial.amplitude": 0.0})  # fmt: skip
    result = run.run(scene, out=tmp_path / "out", progress=False, plots=False)
    fields = frames(result.path)["fields"][0]
    expected = layer.primitive(z) - np.array([0.4, 0, 0, layer.theta0])[:, None]
    np.testing.assert_allclose(fields, np.broadcast_to(expected[:, None, :], fields.shape),
                               atol=1e-14)  # fmt: skip
    np.save(tmp_path / "bad.npy", np.zeros((4, 16)))
    with pytest.raises(SceneError, match=r"shape \(4, 32\)"):
        run.run(small(**{"initial.kind": "layer", "initial.path": str(tmp_path / "bad.npy")}),
                out=tmp_path / "bad", progress=False, plots=False)  # fmt: skip
    holed = layer.primitive(z)
    holed[3, 5] = np.nan
    np.save(tmp_path / "nan.npy", holed)
    with pytest.raises(
        SceneError, match=r"1 non-finite values \(the first nan, theta at y index 5\)"
    ):
        run.run(small(**{"initial.kind": "layer", "initial.path": str(tmp_path / "nan.npy")}),
                out=tmp_path / "nan", progress=False, plots=False)  # fmt: skip


def test_guard_and_lock_refuse_before_any_work(tmp_path):
    with pytest.raises(ResourceError, match="memory") as refused:
        run.run(small(), out=tmp_path / "big", progress=False, max_memory=1e5)
    assert "use fewer domain.points, or" in str(refused.value)  # the keys the box has
    with pytest.raises(SceneError, match=r"output\.points_per_wavelength"):  # which it refuses
        scene_from_dict({**SMALL, "output": {"points_per_wavelength": 8}})
    assert not (tmp_path / "big").exists()
    with output_lock(tmp_path / "held"), pytest.raises(OutputLockedError):
        run.run(small(), out=tmp_path / "held", progress=False)
    assert not (tmp_path / "held" / run.FILENAME).exists()


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"time.interval": 0.003}, r"whole multiple of the remap period .* = 0\.005"),
        ({"time.end": 0.0125}, r"time.end - time.start = 0\.0125 must be a whole multiple"),
        ({"domain.length": [2.0, 4.5]}, "whole number of critical wavelengths"),
        ({"domain.points": [8, 24]}, "6 points per critical wavelength; .* at least 8"),
        ({"domain.points": [7, 32]}, r"domain.points\[0\] = 7 must be even"),
        ({"solver.scheme": "dop853"}, "solver.scheme = 'dop853' applies to the TDGL"),
        ({"equation.order": "cubic"}, "equation.order = 'cubic' applies to the TDGL"),
        ({"model.kind": "coefficients", "model.q_c": 1.0}, "needs model.kind = 'granular'"),
        ({"box.scheme": "RK4"}, "box.scheme = 'RK4' is not one of"),
    ],
)
def test_scene_rules_of_the_shearing_box(changes, message):
    with pytest.raises(SceneError, match=message):
        small(**changes)


def test_box_keys_and_the_layer_need_a_box_scene():
    with pytest.raises(SceneError, match=r"box\.scheme = 'ROS2' applies to equation\.kind"):
        scene_from_dict({"box": {"scheme": "ROS2"}})
    with pytest.raises(SceneError, match="needs a shearing-box scene"):
        scene_from_dict({"initial": {"kind": "layer", "path": "x.npy"}})
    with pytest.raises(SceneError, match=r"stop\.steady = 0\.001 applies to equation\.kind"):
        scene_from_dict({"stop": {"steady": 1e-3}})


@pytest.mark.parametrize("name", ["shearing_box", "shearing_box_growth"])
def test_example_scenes_in_quick_mode_keep_the_box_and_its_remaps(tmp_path, name):
    scene = load_scene(ROOT / "examples" / f"{name}.toml")
    fast = quick(scene)
    assert fast.domain.length == scene.domain.length and fast.domain.points == (16, 32)
    assert fast.time.end == pytest.approx(2 * scene.time.interval)
    result = run.run(fast, out=tmp_path, progress=False, plots=False)
    assert result.status == "complete" and RunFile(result.path).frames == 3


def test_a_steady_band_stops_the_run_on_stop_steady_and_the_steps_grow(tmp_path):
    """The steady band of the 1D DNS (run to a relative rate of 10⁻⁴|σ|), x-independent in a
    box of one wavelength across at 16 points: the box stops at its first frame on
    stop.steady, in a few steps growing geometrically, the band unchanged; from noise it
    does not stop."""
    flow = GranularShear(0.99, 0.4, 0.01)
    layer = LayeringDNS(flow, 1, 16)
    band = layer.run(amplitude=0.01, tau_end=2e5, nu_max=None, steady_tol=1e-4)
    assert band.status == "steady" and band.nu.max() > 0.8  # the dense band
    np.save(tmp_path / "band.npy", np.stack([band.nu, band.u, band.w, band.theta]))
    scene = small(**{
        "domain.length": [2.0, 1.0], "domain.points": [2, 16], "initial.kind": "layer",
        "initial.path": str(tmp_path / "band.npy"), "initial.amplitude": 0.0,
        "time.end": 4000.0, "time.interval": 2000.0, "stop.validity": 0.0,
        "stop.steady": 1e-3,
    })  # fmt: skip
    result = run.run(scene, out=tmp_path / "out", progress=False, plots=False)
    assert result.status == "stopped" and "a steady state (stop.steady)" in result.stop
    assert result.stop.startswith("stopped at τ = 2000:")
    assert "status: stopped at τ = 2000: a steady state" in run.summary(result)
    assert result.steps <= 14 and result.rejected == 0  # from h = 10⁻⁴: ×4 per step
    fields = frames(result.path)["fields"][-1]
    assert np.abs(fields[0] + 0.4 - band.nu[None, :]).max() < 1e-3 * (band.nu.max() - 0.4)
    moving = run.run(small(**{"stop.steady": 1e-3}), out=tmp_path / "noise", progress=False,
                     plots=False)  # fmt: skip
    assert moving.status == "complete"
