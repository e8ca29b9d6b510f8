"""hydro's BLAS thread limit (:mod:`hydro.blas`) measured both ways, side by side.

    .venv/bin/python -m benchmarks.blas_threads [--repeat 3]

Each measurement is a fresh process whose environment has no ``OPENBLAS_NUM_THREADS``,
``OMP_NUM_THREADS`` or ``MKL_NUM_THREADS`` (so the BLAS starts with its default: one thread
per core), once as shipped (the limit of :mod:`hydro.blas`, one thread) and once with the
limit switched off (``hydro.blas.BLAS_THREADS = None``), alternating:

* ``granular-tdgl hydro-check`` on its defaults (wall time of the whole command);
* ``LayeringDNS(flow, points=64).run()`` from Ā(0) = 0.01 at e = 0.99, ν0 = 0.4, ε = 0.01 (the
  DNS of hydro-check, wall time of the call), with its final |Ā|, which must not change.

Prints the minimum and median of ``--repeat`` runs and the load average before and after (the
machine is shared: the numbers depend on what else runs).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SWITCH = "import hydro.blas as b; b.BLAS_THREADS = {threads}; "
CHECK = SWITCH + "from granular_tdgl.cli import main; main({argv!r})"
RUN = SWITCH + (
    "import time; from coefficients import GranularShear; from hydro import LayeringDNS; "
    "dns = LayeringDNS(GranularShear(e=0.99, nu0=0.4, eps=0.01), points=64); "
    "lc = dns.landau(); t = time.perf_counter(); r = dns.run(tau_end=12 / abs(lc.sigma)); "
    "print(time.perf_counter() - t, abs(r.amplitude[-1]))"
)


def _environment() -> dict[str, str]:
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.pop(name, None)
    return env


def _python(code: str, cwd: Path) -> str:
    done = subprocess.run(
        [sys.executable, "-c", code],
        cwd=cwd,
        env=_environment(),
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout


def measure(repeat: int) -> dict[str, dict[str, list[float]]]:
    """Wall seconds (and final |Ā|) of both commands with and without the limit."""
    times: dict[str, dict[str, list[float]]] = {
        "hydro-check": {"1": [], "None": []},
        "LayeringDNS.run": {"1": [], "None": []},
        "final |A|": {"1": [], "None": []},
    }
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeat):
            for threads in ("1", "None"):
                out = Path(tmp) / f"check{i}{threads}"
                argv = ["hydro-check", "--no-progress", "--out", str(out)]
                begun = time.perf_counter()
                _python(CHECK.format(threads=threads, argv=argv), Path(tmp))
                times["hydro-check"][threads].append(time.perf_counter() - begun)
                wall, amplitude = _python(RUN.format(threads=threads), Path(tmp)).split()
                times["LayeringDNS.run"][threads].append(float(wall))
                times["final |A|"][threads].append(float(amplitude))
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs of each (default 3)")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    times = measure(args.repeat)
    print(
        f"load average {load:.2f} before, {os.getloadavg()[0]:.2f} after; {os.cpu_count()} cores"
    )
    print("| what | one BLAS thread (shipped) | default BLAS threads |")
    print("|---|---|---|")
    for name in ("hydro-check", "LayeringDNS.run"):
        cells = [
            f"min {min(v):.2f} s, median {statistics.median(v):.2f} s"
            for v in (times[name]["1"], times[name]["None"])
        ]
        print(f"| {name} | {cells[0]} | {cells[1]} |")
    amplitudes = times["final |A|"]
    spread = max(amplitudes["1"] + amplitudes["None"]) / min(amplitudes["1"] + amplitudes["None"])
    print(f"final |Ā| of every run within a factor 1 + {spread - 1:.1e}")


if __name__ == "__main__":
    main()
