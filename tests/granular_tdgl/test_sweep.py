"""Sweeps on dask.distributed: determinism, single-run equality, faults, resume, lock, errors.

Every point is a small 1D layering scene (32 points, a few output intervals), so that the
whole module stays within about a minute on two cores.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from granular_tdgl import cli
from granular_tdgl import sweep as sweeps
from granular_tdgl.lock import output_lock
from granular_tdgl.runfile import RunFile
from granular_tdgl.sweep import sweep
from granular_tdgl.sweep_schema import VOLATILE, SweepError, load_sweep, sweep_from_dict

SCENE = """
[model]
kind = "granular"
e = 0.99
nu0 = {nu0}
eps = 0.01
[equation]
kind = "layering"
order = "cubic-quintic"
[domain]
unit = "critical_wavelength"
length = [5.0]
points = [32]
[initial]
kind = "noise"
amplitude = 1e-3
seed = {seed}
[time]
end = {end}
interval = 2.0e3
[output]
plots = false
"""
TIMEOUT = 120


def write_scene(path: Path, nu0: float = 0.4, seed: int = 7, end: float = 6.0e3) -> Path:
    """A small scene file."""
    path.write_text(SCENE.format(nu0=nu0, seed=seed, end=end))
    return path


def write_sweep(directory: Path, axes: str, name: str = "sweep.toml", **scene: float) -> Path:
    """A minimal sweep file: ``scene = "scene.toml"`` and the ``[axes]`` lines given."""
    write_scene(directory / "scene.toml", **scene)
    path = directory / name
    path.write_text(f'scene = "scene.toml"\n[axes]\n{axes}\n')
    return path


def stable(table: pd.DataFrame) -> pd.DataFrame:
    """The table without the columns that depend on where and how fast points ran."""
    return table.drop(columns=list(VOLATILE))


def command(*args: str) -> list[str]:
    """The ``granular-tdgl`` command line in a subprocess."""
    return [sys.executable, "-m", "granular_tdgl.cli", *args]


def contents(directory: Path) -> dict[str, bytes | None]:
    """Every entry below ``directory`` with its bytes (None for a folder): what "as found" is."""
    return {
        str(p.relative_to(directory)): None if p.is_dir() else p.read_bytes()
        for p in sorted(directory.rglob("*"))
    }


def rows(path: Path) -> int:
    """Data rows in a CSV (0 if it does not exist yet)."""
    if not path.is_file():
        return 0
    return max(0, len(path.read_text().splitlines()) - 1)


@pytest.mark.slow
def test_two_workers_equal_one_worker_and_each_row_equals_a_single_run(tmp_path: Path) -> None:
    path = write_sweep(tmp_path, '"model.nu0" = [0.4, 0.5, 0.6]', end=2.0e4)
    spec = load_sweep(path)
    one = sweep(spec, tmp_path / "one", workers=1, progress=False)
    two = sweep(spec, tmp_path / "two", workers=2, progress=False)
    pd.testing.assert_frame_equal(stable(one), stable(two))
    assert list(one["index"]) == [0, 1, 2]
    assert len(set(one["seed"])) == 3  # derived, distinct seeds
    assert set(one["status"]) <= {"complete", "stopped"}
    for _, row in one.iterrows():
        scene = write_scene(
            tmp_path / f"single{row['index']}.toml", nu0=row["model.nu0"], seed=row["seed"],
            end=2.0e4,
        )  # fmt: skip
        out = tmp_path / f"single{row['index']}"
        code = cli.main(["run", str(scene), "--out", str(out), "--no-plots", "--no-progress"])
        assert code == 0
        times, peaks, last = RunFile(out / "run.h5").history()
        attributes = RunFile(out / "run.h5").attributes()
        assert row["status"] == attributes["status"]
        assert row["tau_end"] == times[-1]
        assert row["max_amplitude"] == peaks[-1]
        assert row["mean_amplitude"] == pytest.approx(np.abs(last).mean(), rel=1e-12)


@pytest.mark.slow
def test_seed_axis_sets_the_seed_and_bad_points_are_error_rows(tmp_path: Path) -> None:
    path = write_sweep(tmp_path, '"model.nu0" = [0.4, 0.75]\n"initial.seed" = [3, 4]')
    table = sweep(load_sweep(path), tmp_path / "out", workers=1, progress=False)
    assert "seed" not in table  # the axis is the seed column
    assert list(table["initial.seed"]) == [3, 4, 3, 4]
    good, bad = table[table["model.nu0"] == 0.4], table[table["model.nu0"] == 0.75]
    assert set(good["status"]) == {"complete"}
    assert set(bad["status"]) == {"error"}
    assert all("model.nu0" in m and "0.75" in m and "[1e-12, 0.7)" in m for m in bad["error"])
    assert (tmp_path / "out" / "sweep.png").is_file()

    # resume: drop two rows as an interruption would have left them; only those run again
    csv = tmp_path / "out" / "sweep.csv"
    kept = pd.read_csv(csv).drop(index=[1, 2])
    kept.to_csv(csv, index=False)
    again = sweep(load_sweep(path), tmp_path / "out", workers=1, resume=True, progress=False)
    assert again.attrs["ran"] == 2
    pd.testing.assert_frame_equal(stable(again), stable(table))

    # a second sweep on the same directory is refused, and so is resuming a different one
    code = cli.main(["sweep", str(path), "--out", str(tmp_path / "out"), "--no-progress"])
    assert code == 2
    other = write_sweep(tmp_path, '"model.nu0" = [0.45]', name="other.toml")
    with pytest.raises(SweepError, match="differs"):
        sweep(load_sweep(other), tmp_path / "out", resume=True, progress=False)


def test_a_sweep_directory_in_use_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_sweep(tmp_path, '"model.nu0" = [0.4]')
    with output_lock(tmp_path / "out"):
        code = cli.main(["sweep", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2
    assert "in use by another granular-tdgl process" in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    ("axes", "message"),
    [
        ('"model.nu" = [0.4]', "axis 'model.nu': not a scene key"),
        ('"nu0" = [0.4]', "axis 'nu0': not a scene key"),
        ('"model.nu0" = []', "axis 'model.nu0' is empty"),
        ('"model.nu0" = {start = 0.3, stop = 0.5, count = 0}', "count = 0 must be an integer"),
        ('"model.nu0" = {start = 0, stop = 0.5, count = 3, spacing = "log"}', "log spacing"),
        ('"model.nu0" = {start = 0.3, count = 3}', "'stop' is missing"),
        # every value is checked against the scene schema before any point runs
        ('"model.nu0" = ["0.5"]', "axis 'model.nu0', value 0 ('0.5'): model.nu0 must be a number"),
        ('"model.nu0" = [true]', "axis 'model.nu0', value 0 (True): model.nu0 must be a number"),
        ('"time.dt" = [0.001, -1.0]', "axis 'time.dt', value 1 (-1.0): time.dt must be > 0"),
        ('"equation.kind" = ["2d"]', "equation.kind = '2d' is not one of 'layering', 'hybrid'"),
        ('"domain.points" = [[64], [64.5]]', "domain.points[0] must be an integer, got 64.5"),
    ],
)
def test_bad_axes_are_refused_naming_the_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], axes: str, message: str
) -> None:
    path = write_sweep(tmp_path, axes)
    with pytest.raises(SweepError, match=re.escape(message)):
        load_sweep(path)
    assert cli.main(["sweep", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("plot", ["tau_edn", "status", 3])
def test_a_plot_that_is_not_a_numeric_result_is_refused_before_the_run(
    tmp_path: Path, plot: object
) -> None:
    """Known before any point runs: refused at load, not a silently missing sweep.png."""
    path = write_sweep(tmp_path, '"model.nu0" = [0.4]')
    path.write_text(f"plot = {plot!r}\n".replace("'", '"') + path.read_text())
    with pytest.raises(SweepError, match=re.escape(f"plot = {plot!r}: not a numeric result")):
        load_sweep(path)


def test_a_product_too_large_is_refused_with_the_estimate(tmp_path: Path) -> None:
    write_scene(tmp_path / "scene.toml")
    data = {
        "scene": "scene.toml",
        "axes": {
            "model.nu0": {"start": 0.3, "stop": 0.6, "count": 1000},
            "initial.seed": list(range(1000)),
        },
    }
    with pytest.raises(SweepError, match=r"1000000 points .*1000 × 1000.*max_points = 100000"):
        sweep_from_dict(data, tmp_path)
    data["keep"] = "all"
    data["max_points"] = 10**6
    spec = sweep_from_dict({**data, "scene": {"domain": {"points": [4096, 4096]}}}, tmp_path)
    with pytest.raises(SweepError, match=r"keep = 'all' needs about .* GB for 1000000 points"):
        sweep(spec, tmp_path / "out", workers=1, progress=False)
    assert not (tmp_path / "out").exists()  # refused before any point: no trace


def test_a_huge_count_is_refused_from_the_counts_before_any_axis_is_built(
    tmp_path: Path,
) -> None:
    """count = 10⁹ (8 GB as a list): refused at once by max_points, and, with max_points
    raised, by the memory the list of points would take."""
    write_scene(tmp_path / "scene.toml")
    axis = {"start": 0.34, "stop": 0.6, "count": 10**9}
    data = {"scene": "scene.toml", "axes": {"model.nu0": axis, "initial.seed": [0, 1]}}
    for extra, match in [
        ({}, r"2000000000 points .*1000000000 × 2\), more than max_points = 100000"),
        ({"max_points": 10**12}, r"sweep points = 2000000000: needs about .* MiB, more than"),
        ({"combine": "zip", "axes": {"model.nu0": axis}}, r"zipped axes of length 1000000000"),
    ]:
        started = time.perf_counter()
        with pytest.raises(SweepError, match=match):
            sweep_from_dict({**data, **extra}, tmp_path)
        assert time.perf_counter() - started < 1.0


@pytest.mark.slow
def test_ctrl_c_exits_130_and_resume_runs_only_the_missing_points(tmp_path: Path) -> None:
    path = write_sweep(tmp_path, '"initial.seed" = ' + str(list(range(16))), end=4.0e4)
    out, table = tmp_path / "out", tmp_path / "out" / "sweep.csv"
    args = [str(path), "--out", str(out), "--workers", "1", "--no-progress"]
    process = subprocess.Popen(
        command("sweep", *args), stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    try:
        deadline = time.monotonic() + TIMEOUT
        while rows(table) < 1 and time.monotonic() < deadline and process.poll() is None:
            time.sleep(0.05)
        os.killpg(process.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
        _, err = process.communicate(timeout=TIMEOUT)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=TIMEOUT)
    assert process.returncode == 130, err
    assert "continue with --resume" in err and "Traceback" not in err
    finished = rows(table)
    assert 1 <= finished < 16
    assert (out / "sweep.json").is_file()  # points ran: the sweep stays resumable
    again = sweep(load_sweep(path), out, workers=1, resume=True, progress=False)
    assert again.attrs["ran"] == 16 - finished
    assert sorted(again["index"]) == list(range(16))


GUARDED = """
from granular_tdgl.sweep import sweep
from granular_tdgl.sweep_schema import load_sweep

if __name__ == "__main__":
    table = sweep(load_sweep("sweep.toml"), "out/sweep", workers=1, progress=False)
    print(table.attrs["ran"], len(table))
"""


@pytest.mark.slow
def test_a_script_without_the_main_guard_fails_clearly_and_leaves_no_sweep(
    tmp_path: Path,
) -> None:
    """The workers import the script: unguarded, each one calls sweep() again. The error says
    so, the folder is left as it was, and the guarded script then runs in the same place."""
    write_sweep(tmp_path, '"model.nu0" = [0.4, 0.5]')
    unguarded = GUARDED.replace('if __name__ == "__main__":\n    ', "").replace("\n    ", "\n")
    assert "__main__" not in unguarded
    script = tmp_path / "script.py"
    script.write_text(unguarded)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    run = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
        timeout=TIMEOUT, env=env, check=False,
    )  # fmt: skip
    assert run.returncode != 0
    last = run.stderr.strip().splitlines()[-1]
    assert last.startswith(
        "granular_tdgl.sweep_schema.SweepError: the local cluster did not start"
    )
    assert 'under `if __name__ == "__main__":`' in last
    assert "OutputLockedError" not in run.stderr  # the workers say why, not "in use"
    assert not (tmp_path / "out").exists()
    script.write_text(GUARDED)
    again = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
        timeout=TIMEOUT, env=env, check=False,
    )  # fmt: skip
    assert again.returncode == 0, again.stderr
    assert again.stdout.split() == ["2", "2"]


def test_a_parent_whose_main_was_replaced_is_not_taken_for_a_worker(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A notebook or a documentation build replaces ``__main__`` after multiprocessing has
    recorded it as ``__mp_main__``; that process started no one and is not a worker."""
    import types

    monkeypatch.setitem(sys.modules, "__mp_main__", sys.modules["__main__"])
    monkeypatch.setitem(sys.modules, "__main__", types.ModuleType("__main__"))
    assert not sweeps._importing_main_in_a_worker()


@pytest.mark.parametrize("where", ["new/out", "existing"])
@pytest.mark.slow
def test_a_failed_scheduler_connection_leaves_the_folder_as_found(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    where: str,
) -> None:
    path = write_sweep(tmp_path, '"model.nu0" = [0.4]')
    out = tmp_path / where
    if where == "existing":
        out.mkdir()
        (out / "notes.txt").write_text("not a sweep")
    before = contents(tmp_path)
    monkeypatch.setattr(sweeps, "CONNECT_TIMEOUT", "1s")
    address = "tcp://127.0.0.1:1"  # nothing listens there
    code = cli.main(["sweep", str(path), "--out", str(out), "--scheduler", address])
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert f"--scheduler '{address}': cannot connect" in err
    assert contents(tmp_path) == before
    table = sweep(load_sweep(path), out, workers=1, progress=False)  # the next try starts
    assert list(table["index"]) == [0] and table.attrs["ran"] == 1


def test_ctrl_c_before_the_first_row_leaves_the_folder_as_found(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = write_sweep(tmp_path, '"model.nu0" = [0.4]')
    out = tmp_path / "out"

    def interrupted(spec: object, out: Path, *args: object) -> int:
        (out / sweeps.LOGS).mkdir()  # what a started cluster leaves
        raise KeyboardInterrupt

    monkeypatch.setattr(sweeps, "_run", interrupted)
    with pytest.raises(KeyboardInterrupt) as caught:
        sweep(load_sweep(path), out, workers=1, progress=False)
    assert not isinstance(caught.value, sweeps.SweepInterrupted)  # nothing to resume
    assert not out.exists()


def test_a_sweep_json_without_a_table_is_no_sweep(tmp_path: Path) -> None:
    """What a start killed before its first row (kill -9) leaves does not block the next."""
    path = write_sweep(tmp_path, '"model.nu0" = [0.4]')
    out = tmp_path / "out"
    out.mkdir()
    (out / sweeps.SPEC).write_text('{"identity": "another sweep"}')
    table = sweep(load_sweep(path), out, workers=1, progress=False)
    assert table.attrs["ran"] == 1
    assert json.loads((out / sweeps.SPEC).read_text())["identity"] == load_sweep(path).identity


@pytest.mark.slow
def test_a_worker_killed_mid_sweep_loses_and_duplicates_nothing(tmp_path: Path) -> None:
    path = write_sweep(
        tmp_path, '"model.nu0" = [0.4, 0.45, 0.5]\n"initial.seed" = ' + str(list(range(12))),
        end=4.0e4,
    )  # fmt: skip
    dask = str(Path(sys.executable).parent / "dask")
    scheduler_file = tmp_path / "scheduler.json"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    processes: list[subprocess.Popen[str]] = []
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env}
    try:
        processes.append(
            subprocess.Popen(
                [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                 "--scheduler-file", str(scheduler_file)],
                **quiet,
            )
        )  # fmt: skip
        deadline = time.monotonic() + TIMEOUT
        while not scheduler_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.2)
        address = json.loads(scheduler_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            processes.append(
                subprocess.Popen(
                    [dask, "worker", "--scheduler-file", str(scheduler_file), "--nthreads", "1",
                     "--no-nanny", "--host", "127.0.0.1", "--no-dashboard"],
                    **quiet,
                )
            )  # fmt: skip
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=TIMEOUT)
        out, table = tmp_path / "out", tmp_path / "out" / "sweep.csv"
        run = subprocess.Popen(
            command("sweep", str(path), "--out", str(out), "--scheduler", address,
                    "--no-progress"),
            stderr=subprocess.PIPE, text=True,
        )  # fmt: skip
        processes.append(run)
        while rows(table) < 1 and time.monotonic() < deadline and run.poll() is None:
            time.sleep(0.02)
        killed_at = rows(table)
        processes[1].send_signal(signal.SIGKILL)
        _, err = run.communicate(timeout=TIMEOUT)
        assert run.returncode == 0, err
    finally:
        for process in reversed(processes):
            process.kill()
            process.wait(timeout=TIMEOUT)
    assert killed_at < 36  # the worker died mid-sweep
    result = pd.read_csv(table)
    assert sorted(result["index"]) == list(range(36))  # every point exactly once
    assert set(result["status"]) <= {"complete", "stopped"}


def test_the_plot_draws_numeric_axes_and_skips_text_ones(tmp_path: Path) -> None:
    from granular_tdgl.sweep_plot import plot_table

    write_scene(tmp_path / "scene.toml")
    axes = {"model.nu0": [0.4, 0.5], "model.eps": [0.01, 0.02], "initial.seed": [0, 1]}
    spec = sweep_from_dict({"scene": "scene.toml", "axes": axes}, tmp_path)
    table = pd.DataFrame(
        [{**p.values, "tau_end": 1.0 + p.index} for p in spec.points()]
    )  # fmt: skip
    assert plot_table(table, spec, tmp_path / "a.png") == tmp_path / "a.png"
    text = sweep_from_dict(
        {"scene": "scene.toml", "axes": {"initial.kind": ["noise", "bump"]}}, tmp_path
    )
    kinds = pd.DataFrame({"initial.kind": ["noise", "bump"], "tau_end": [1.0, 2.0]})
    assert plot_table(kinds, text, tmp_path / "b.png") is None


def test_worker_log_records_go_to_the_sweeps_folder_not_the_terminal(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    import logging

    from distributed import Client, LocalCluster

    from granular_tdgl.sweep_logs import WorkerLog

    def probe() -> None:
        logging.getLogger("distributed.worker").error("heartbeat probe\nTraceback (fake)")

    cluster = LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None)
    with cluster, Client(cluster) as client:
        client.register_plugin(WorkerLog(str(tmp_path)))
        client.run(probe)
    assert "heartbeat probe" in (tmp_path / "worker-0.log").read_text()
    assert "heartbeat probe" not in capfd.readouterr().err
