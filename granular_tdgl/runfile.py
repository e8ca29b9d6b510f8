"""The run file ``run.h5``: the one place that writes it (h5py), in py-pde's storage layout.

Layout (readable by ``pde.FileStorage(path, write_mode="readonly")``): datasets ``times``
(N,) and ``data`` (N, *grid shape), complex, and ``dt_next`` (N,), the step size the solver
would try next from each frame (so that a resumed run takes the steps of the uninterrupted
one); attributes, each JSON as py-pde writes them:
``field_attributes`` (the py-pde field of every frame), ``scene``, ``t_start``, ``status``,
``stop``, ``breakdown`` and ``data_length``, the number of complete frames. A run may store
more per frame (the shearing box: its spectra, strain and laboratory fields) in further
datasets of N rows, declared when the file is created (``extras``) and written with each frame.

A frame is written data row first (and its extra rows), then its time, then ``data_length``;
the file is closed after every frame. A process stopped during a write (even ``kill -9``)
therefore leaves at worst a row beyond ``data_length``, which every reader ignores (py-pde
reads ``min(len(times), data_length)`` frames) and the next append overwrites: nothing is
repaired.

Every open here is without HDF5's file locks (``locking=False``): one writer per folder is
the output lock's guarantee (:mod:`granular_tdgl.lock`), and with HDF5's locks a reader that holds
``run.h5`` open while the run goes (h5py, ``pde.FileStorage``, a notebook) made the next
frame's write fail with "unable to lock file" and ended the run. A reader sees the frames
complete when it opened the file; it reopens it to see later ones.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import pde

FRAMES = "data_length"
"""The attribute counting the complete frames (py-pde's name)."""
STEPS = "dt_next"
"""The dataset of the solver's next step size at each frame."""


def _open(path: Path, mode: str) -> h5py.File:
    """``path`` opened in ``mode`` without HDF5's file locks (module docstring)."""
    return h5py.File(path, mode, locking=False)


class RunFileError(ValueError):
    """The file is not a readable run of this program."""


class RunFile:
    """Frames of one run, appended one at a time.

    Args:
        path: the HDF5 file.
    """

    def __init__(self, path: Path):
        self.path = Path(path)

    @classmethod
    def create(
        cls,
        path: Path,
        state: pde.ScalarField,
        info: dict[str, Any],
        extras: dict[str, tuple[tuple[int, ...], type]] | None = None,
    ) -> RunFile:
        """A new file (replacing any) for frames like ``state``, with the attributes ``info``
        and, per frame, a row of shape and dtype ``extras[name]`` in dataset ``name``."""
        with _open(path, "w") as f:
            rows = {"times": ((), float), STEPS: ((), float), "data": (state.data.shape, complex)}
            for name, (shape, dtype) in {**rows, **(extras or {})}.items():
                f.create_dataset(
                    name, shape=(0, *shape), maxshape=(None, *shape), dtype=dtype,
                    chunks=(1, *shape),
                )  # fmt: skip
            f.attrs["field_attributes"] = json.dumps(state.attributes_serialized)
            for key, value in {**info, FRAMES: 0}.items():
                f.attrs[key] = json.dumps(value)
        return cls(path)

    @classmethod
    def existing(cls, path: Path, shape: tuple[int, ...] | None = None) -> RunFile:
        """An existing run file, checked read-only to be a readable run of this program.

        Args:
            path: the file.
            shape: the grid shape its frames must have (None: any).

        Raises:
            RunFileError: saying what is wrong (the file is not touched).
        """
        advice = "start afresh with --overwrite (this replaces it)"
        path = Path(path)
        if not path.is_file():
            msg = f"{str(path)!r} does not exist: there is no run to resume"
            raise RunFileError(msg)
        if path.stat().st_size == 0 or not h5py.is_hdf5(path):
            msg = f"{str(path)!r} is empty or not an HDF5 file (garbage or truncated); {advice}"
            raise RunFileError(msg)
        try:
            with _open(path, "r") as f:
                missing = [k for k in ("times", "data") if k not in f]
                missing += [k for k in ("scene", "field_attributes") if k not in f.attrs]
                if missing:
                    msg = (
                        f"{str(path)!r} is an HDF5 file but not a granular-tdgl run "
                        f"(no {', '.join(missing)}); {advice}"
                    )
                    raise RunFileError(msg)
                frames = _frames(f)
                stored = f["data"].shape[1:]
                json.loads(f.attrs["scene"])
                if frames > 0:
                    np.asarray(f["data"][frames - 1])
        except (OSError, KeyError, ValueError) as err:
            if isinstance(err, RunFileError):
                raise
            msg = f"{str(path)!r} cannot be read as a run (truncated or damaged: {err}); {advice}"
            raise RunFileError(msg) from None
        if frames == 0:
            msg = f"{str(path)!r} holds no complete frame; {advice}"
            raise RunFileError(msg)
        if shape is not None and tuple(stored) != tuple(shape):
            msg = f"{str(path)!r} has frames of shape {tuple(stored)}, the scene {tuple(shape)}"
            raise RunFileError(msg)
        return cls(path)

    @property
    def frames(self) -> int:
        """int: the number of complete frames"""
        with _open(self.path, "r") as f:
            return _frames(f)

    def append(self, data: np.ndarray, t: float, dt_next: float, **extras: np.ndarray) -> None:
        """Write one frame: data row, the extra rows, the next step size, the time, then the
        frame count."""
        with _open(self.path, "a") as f:
            n = _frames(f)
            rows = [("data", data), *extras.items(), (STEPS, dt_next), ("times", t)]
            for name, value in rows:
                dataset = f[name]
                if len(dataset) <= n:
                    dataset.resize((n + 1, *dataset.shape[1:]))
                dataset[n] = value
            f.flush()
            f.attrs[FRAMES] = json.dumps(n + 1)

    def last(self) -> tuple[float, np.ndarray, float | None]:
        """The time, data and next step size (None in files without it) of the last frame."""
        with _open(self.path, "r") as f:
            n = _frames(f)
            dt_next = float(f[STEPS][n - 1]) if STEPS in f and len(f[STEPS]) >= n else None
            return float(f["times"][n - 1]), np.array(f["data"][n - 1]), dt_next

    def row(self, name: str, index: int = -1) -> np.ndarray:
        """Row ``index`` of the per-frame dataset ``name`` (default: the last complete frame)."""
        with _open(self.path, "r") as f:
            n = _frames(f)
            return np.array(f[name][range(n)[index]])

    def history(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(times, max|Ā| of every frame, the last frame's data)."""
        with _open(self.path, "r") as f:
            n = _frames(f)
            data = f["data"]
            peaks = np.array([np.abs(data[i]).max() for i in range(n)])
            return np.array(f["times"][:n]), peaks, np.array(data[n - 1])

    def attributes(self) -> dict[str, Any]:
        """Every attribute, decoded."""
        with _open(self.path, "r") as f:
            return {key: json.loads(value) for key, value in f.attrs.items()}

    def set_attributes(self, **values: Any) -> None:
        """Set attributes (JSON, as py-pde's storage writes its ``info``)."""
        with _open(self.path, "a") as f:
            for key, value in values.items():
                f.attrs[key] = json.dumps(value)


def _frames(f: h5py.File) -> int:
    """The complete frames of an open file."""
    count = json.loads(f.attrs.get(FRAMES, "null"))
    n = min(len(f["times"]), len(f["data"]))
    return n if count is None else min(n, int(count))
