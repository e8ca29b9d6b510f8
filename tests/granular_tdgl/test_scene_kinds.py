"""Scene kinds chosen by ``equation.kind``, old spellings of keys and values, and the one
driver's resume check for every kind of job."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from foundation.renames import RenamedWarning
from granular_tdgl import run
from granular_tdgl.jobs.driver import OutputExistsError
from granular_tdgl.jobs.job import Job
from granular_tdgl.scene import BoxScene, SceneError, TDGLScene, default_scene, scene_from_dict
from granular_tdgl.sweep_schema import sweep_from_dict
from tests.granular_tdgl.test_box_job import SMALL

LAYERING = {
    "equation": {"kind": "layering"},
    "domain": {"length": [4.0], "points": [32]},
    "time": {"end": 40.0, "interval": 20.0},
}


def test_the_kind_of_scene_follows_equation_kind():
    assert isinstance(default_scene(), TDGLScene)
    assert isinstance(scene_from_dict(LAYERING), TDGLScene)
    box = scene_from_dict(SMALL)
    assert isinstance(box, BoxScene) and box.is_box
    assert "box" in box.to_dict() and "scheme" not in box.to_dict()["solver"]
    assert "box" not in default_scene().to_dict()


def test_a_stored_scene_listing_every_key_of_both_kinds_at_its_default_loads():
    """A scene that lists the other kind's keys at their defaults is the same scene."""
    box = scene_from_dict(SMALL)
    tdgl = default_scene().to_dict()
    listed = {**box.to_dict(), "solver": {**tdgl["solver"], **box.to_dict()["solver"]}}
    listed["output"] = {**tdgl["output"], **box.to_dict()["output"]}
    assert scene_from_dict(listed) == box
    assert scene_from_dict({**tdgl, "box": box.to_dict()["box"]}) == default_scene()


@pytest.mark.parametrize(
    ("old", "new", "base"),
    [
        ({"model": {"method": "numeric"}}, {"model": {"route": "numeric"}}, LAYERING),
        ({"model": {"method": "dns"}}, {"model": {"route": "hydro-reduction"}}, LAYERING),
        ({"model": {"route": "dns"}}, {"model": {"route": "hydro-reduction"}}, LAYERING),
        ({"solver": {"method": "etd35"}}, {"solver": {"scheme": "etd35"}}, LAYERING),
        ({"box": {"method": "ROS2"}}, {"box": {"scheme": "ROS2"}}, SMALL),
    ],
)
def test_an_old_spelling_gives_a_notice_and_the_same_scene(old, new, base):
    def merged(changes):
        data = {key: dict(value) for key, value in base.items()}
        for section, table in changes.items():
            data[section] = {**data.get(section, {}), **table}
        return data

    with pytest.warns(RenamedWarning, match=" is now "):
        spelled = scene_from_dict(merged(old))
    assert spelled == scene_from_dict(merged(new))


def test_an_old_and_a_new_spelling_together_are_refused():
    with (
        pytest.warns(RenamedWarning),
        pytest.raises(SceneError, match=r"solver\.method and solver\.scheme are both given"),
    ):
        scene_from_dict({"solver": {"method": "etd35", "scheme": "etdrk4"}})


def test_an_old_spelled_scene_runs_to_the_same_state(tmp_path):
    old = {**LAYERING, "solver": {"method": "etd35"}, "model": {"method": "numeric"}}
    new = {**LAYERING, "solver": {"scheme": "etd35"}, "model": {"route": "numeric"}}
    with pytest.warns(RenamedWarning):
        spelled = scene_from_dict(old)
    finals = []
    for name, scene in (("old", spelled), ("new", scene_from_dict(new))):
        result = run.run(scene, out=tmp_path / name, progress=False, plots=False)
        assert result.status == "complete"
        with h5py.File(result.path, "r") as f:
            finals.append(np.array(f["data"][int(f.attrs["data_length"]) - 1]))
    np.testing.assert_array_equal(finals[0], finals[1])


def test_sweep_axes_naming_old_keys_and_values_are_translated():
    with pytest.warns(RenamedWarning) as notices:
        sweep = sweep_from_dict({"scene": LAYERING, "axes": {"model.method": ["analytic", "dns"]}})
    assert sweep.axes == {"model.route": ["analytic", "hydro-reduction"]}
    assert {str(n.message) for n in notices} == {
        "'model.method' is now 'model.route'",
        "'dns' is now 'hydro-reduction'",
    }


@pytest.mark.parametrize("base", [LAYERING, SMALL], ids=["tdgl", "shearing-box"])
def test_resume_refuses_a_last_frame_off_the_output_times_for_every_kind(tmp_path, base):
    """One resume check: a stored run whose last τ is not an output time is not continued."""
    scene = scene_from_dict(base)
    run.run(scene, out=tmp_path, progress=False, plots=False)
    with h5py.File(tmp_path / run.FILENAME, "a") as f:
        n = int(f.attrs["data_length"])
        f["times"][n - 1] = f["times"][n - 1] - 0.5 * scene.time.interval
        f.attrs["status"] = '"interrupted"'
    with pytest.raises(OutputExistsError, match="is not an output time of the scene"):
        run.run(scene, out=tmp_path, resume=True, progress=False, plots=False)


def test_both_jobs_keep_the_contract():
    from granular_tdgl.box_job import BoxJob

    assert issubclass(run.TDGLJob, Job) and issubclass(BoxJob, Job)
    assert not BoxJob.__abstractmethods__ and not run.TDGLJob.__abstractmethods__
