"""Where dask.distributed's own log goes during a sweep on a local cluster: files in ``DIR/logs``.

distributed logs to the terminal by default, and its workers' shutdown is racy: a worker busy
with a point when Ctrl-C closes the cluster can log "Failed to communicate with scheduler
during heartbeat" with a traceback, which would bury the sweep's one-line message. Nothing is
dropped: for the cluster the sweep owns, the records of the client process (scheduler,
nannies) go to ``DIR/logs/client.log`` and each worker's to ``DIR/logs/worker-NAME.log``, one
file per process. Workers of a cluster given by ``--scheduler`` belong to whoever started it
and keep their logging. :func:`worker_address` names the worker a row comes from.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from distributed import WorkerPlugin

ROOT = "distributed"
FORMAT = "%(asctime)s %(process)d %(name)s %(levelname)s: %(message)s"


def _file_handler(path: Path) -> logging.Handler:
    path.parent.mkdir(parents=True, exist_ok=True)
    handler = logging.FileHandler(path, mode="a", encoding="utf-8")
    handler.setFormatter(logging.Formatter(FORMAT))
    return handler


@contextmanager
def client_log(folder: Path) -> Iterator[Path]:
    """Send this process's ``distributed`` records to ``folder/client.log`` for the block."""
    path = folder / "client.log"
    logger = logging.getLogger(ROOT)
    previous = list(logger.handlers)
    handler = _file_handler(path)
    for old in previous:
        logger.removeHandler(old)
    logger.addHandler(handler)
    try:
        yield path
    finally:
        logger.removeHandler(handler)
        handler.close()
        for old in previous:
            logger.addHandler(old)


class WorkerLog(WorkerPlugin):
    """Send a worker process's ``distributed`` records to ``folder/worker-NAME.log``."""

    name = "tdgl-sweep-log"

    def __init__(self, folder: str):
        self.folder = folder

    def setup(self, worker: Any) -> None:
        logger = logging.getLogger(ROOT)
        for old in list(logger.handlers):
            logger.removeHandler(old)
        logger.addHandler(_file_handler(Path(self.folder) / f"worker-{worker.name}.log"))


def worker_address() -> str:
    """The address of the Dask worker running this task ("local" outside a worker)."""
    from distributed import get_worker

    try:
        return str(get_worker().address)
    except ValueError:
        return "local"
