"""The default solver of two source trees side by side on the work-precision scenes.

Run: ``python -m benchmarks.tree_compare [--quick] [--old REF] [--repeats N]``.

The question: does a change lose speed on any existing benchmark row? The generated tables
come from runs on a shared machine, whose load moves by up to 2× between runs, so that their
absolute times cannot be compared; this script measures the old against the new
code in one session instead: ``git archive REF`` (default ``main``) into a temporary folder,
one persistent worker process per tree (``PYTHONPATH=<tree>``, its ``tdgl.__file__`` checked),
each asked in turn for the same run, a discarded warm-up first, median of the repeats.

The run: comparison (1) of ``benchmarks/work_precision/``, the default method at tolerance
1e-6 on py-pde's stencil system (``symbols="stencil"``), each scene of that script, its
initial state handed to both workers; each worker rebuilds the equation from its coefficients
(a constant d1, d2 by value, scene (b) from ``GranularShear``), and the driver checks that
both trees' equations agree with the scene's own (σ, d, β, γ, ε, d1 and d2 on the span). Prints
a table: wall time per tree, steps, the new/old speed-up, and the relative L2 difference of
the two final states (both trees step the same system at the same tolerance; their FFT
backends differ, so the states agree to the tolerance, not bitwise).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

RESULT = "RESULT "
"""Prefix of a worker's answer line."""
GRANULAR = {"e": 0.99, "nu0": 0.4, "eps": 0.01}
"""Scene (b)'s granular parameters (``benchmarks.work_precision.scenes.granular_eq``; checked)."""


# the worker: runs in either tree --------------------------------------------------------------
def _equation(spec: dict[str, Any]) -> Any:
    import tdgl

    if spec["kind"] == "granular":
        from coefficients import GranularShear

        return tdgl.HybridTDGL.from_coefficients(GranularShear(**GRANULAR).tdgl())
    c = [complex(*spec[k]) for k in ("sigma", "d", "beta", "gamma", "eps")]
    if spec["kind"] == "layering":
        return tdgl.LayeringTDGL(c[0], c[1], c[2], gamma=c[3], eps=c[4])
    d1, d2 = spec["d1"], spec["d2"]
    return tdgl.HybridTDGL(c[0], c[1], c[2], gamma=c[3], eps=c[4],
                           d1=lambda t: np.full(np.shape(t), d1),
                           d2=lambda t: np.full(np.shape(t), d2))  # fmt: skip


def fingerprint(eq: Any, t_range: tuple[float, float]) -> list[float]:
    """The equation's coefficients and d1, d2 on the span, as floats (the driver's check)."""
    values = [eq.sigma, eq.d, eq.beta, eq.gamma, eq.eps]
    if getattr(eq, "d1", None) is not None:
        t = np.linspace(*t_range, 7)
        values += [*np.asarray(eq.d1(t), dtype=complex), *np.asarray(eq.d2(t), dtype=complex)]
    return [float(x) for v in values for x in (complex(v).real, complex(v).imag)]


def worker() -> None:
    """Answer run requests (one JSON line each on stdin) until stdin closes."""
    import pde

    import tdgl
    from tdgl.core import solver as module

    cls = getattr(module, "SpectralSolver", None) or module.ETDRK4Solver  # older trees' name
    print(RESULT + json.dumps({"tdgl": tdgl.__file__}), flush=True)
    for line in sys.stdin:
        job = json.loads(line)
        t_range = tuple(job["t_range"])
        eq = _equation(job["spec"])
        grid = pde.CartesianGrid([[0, L] for L in job["length"]], job["shape"], periodic=True)
        state = pde.ScalarField(grid, np.load(job["state"]), dtype=complex)
        times, data, steps = [], None, 0
        for _ in range(job["repeats"]):
            solver = cls(eq, tolerance=job["tol"], symbols="stencil", t_span=t_range)
            stepper = solver.make_stepper(state, dt=None)
            s = state.copy()
            t0 = time.perf_counter()
            stepper(s, *t_range)
            times.append(time.perf_counter() - t0)
            data, steps = s.data, solver.info["steps"]
        np.save(job["out"], data)
        answer = {"wall": float(np.median(times)), "steps": steps,
                  "fingerprint": fingerprint(eq, t_range)}  # fmt: skip
        print(RESULT + json.dumps(answer), flush=True)


# the driver -----------------------------------------------------------------------------------
class Worker:
    """A persistent worker process importing ``tdgl`` from ``tree``."""

    def __init__(self, tree: Path):
        env = dict(os.environ, PYTHONPATH=str(tree), OPENBLAS_NUM_THREADS="1")
        self.process = subprocess.Popen(
            [sys.executable, "-c", "from benchmarks.tree_compare import worker; worker()"],
            cwd=tree, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
        )  # fmt: skip
        origin = self._answer()["tdgl"]
        if not origin.startswith(str(tree)):
            msg = f"the worker of {tree} imported tdgl from {origin}"
            raise RuntimeError(msg)

    def ask(self, job: dict[str, Any]) -> dict[str, Any]:
        """One run request, its answer."""
        assert self.process.stdin is not None
        self.process.stdin.write(json.dumps(job) + "\n")
        self.process.stdin.flush()
        return self._answer()

    def _answer(self) -> dict[str, Any]:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            if line.startswith(RESULT):
                return json.loads(line[len(RESULT) :])
        msg = "a worker ended without an answer"
        raise RuntimeError(msg)

    def close(self) -> None:
        """End the worker (its stdin closed)."""
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait()


def spec_of(key: str, eq: Any) -> dict[str, Any]:
    """How a worker rebuilds the scene's equation (module docstring)."""
    if key == "b":
        return {"kind": "granular"}
    pairs = {k: [complex(getattr(eq, k)).real, complex(getattr(eq, k)).imag]
             for k in ("sigma", "d", "beta", "gamma", "eps")}  # fmt: skip
    if getattr(eq, "d1", None) is None:
        return {"kind": "layering", **pairs}
    return {"kind": "hybrid", **pairs, "d1": float(eq.d1(0.0)), "d2": float(eq.d2(0.0))}


def export(ref: str, folder: Path) -> Path:
    """The tree of ``ref`` (git archive) in ``folder``; this tree's ``benchmarks`` package
    copied in, so that both workers run this worker."""
    root = Path(__file__).resolve().parents[1]
    archive = folder / "tree.tar"
    subprocess.run(["git", "-C", str(root), "archive", "-o", str(archive), ref], check=True)
    tree = folder / "old"
    with tarfile.open(archive) as tar:
        tar.extractall(tree, filter="data")
    (tree / "benchmarks" / "tree_compare.py").write_text(Path(__file__).read_text())
    return tree


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--old", default="main", help="git ref of the old tree (main)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--scenes", default="abcd")
    args = parser.parse_args()
    from .report import ROOT, machine
    from .work_precision.scenes import make_scenes

    scenes = make_scenes(args.quick)
    print(machine())
    print(f"old: {args.old}; new: this tree; default method, tolerance 1e-6, stencil symbols")
    print("| scene | old [s] | new [s] | steps old / new | speed-up new/old | rel. L2 diff |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        workers = {"old": Worker(export(args.old, folder)), "new": Worker(ROOT)}
        try:
            for key in args.scenes:
                scene = scenes[key]
                np.save(folder / "state.npy", scene.state().data)
                job = {"t_range": list(scene.t_range), "spec": spec_of(key, scene.eq),
                       "length": list(scene.length), "shape": [scene.n] * len(scene.length),
                       "state": str(folder / "state.npy"), "tol": 1e-6}  # fmt: skip
                own = fingerprint(scene.eq, scene.t_range)
                walls: dict[str, list[float]] = {"old": [], "new": []}
                answers: dict[str, dict[str, Any]] = {}
                for r in range(args.rounds + 1):  # round 0: warm-up, discarded
                    for name, w in workers.items():
                        out = str(folder / f"{name}.npy")
                        answer = w.ask({**job, "out": out, "repeats": 1 if r == 0 else
                                        args.repeats})  # fmt: skip
                        if not np.allclose(answer["fingerprint"], own, rtol=1e-14, atol=0):
                            msg = f"scene ({key}): the {name} tree's equation differs"
                            raise RuntimeError(msg)
                        if r > 0:
                            walls[name].append(answer["wall"])
                        answers[name] = answer
                old, new = (np.load(folder / f"{n}.npy") for n in ("old", "new"))
                diff = np.linalg.norm(new - old) / np.linalg.norm(old)
                t_old, t_new = (float(np.median(walls[n])) for n in ("old", "new"))
                print(f"| ({key}) | {t_old:.3g} | {t_new:.3g} | {answers['old']['steps']} / "
                      f"{answers['new']['steps']} | {t_old / t_new:.2f}× | {diff:.1e} |",
                      flush=True)  # fmt: skip
        finally:
            for w in workers.values():
                w.close()


if __name__ == "__main__":
    main()
