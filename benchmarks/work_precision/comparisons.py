"""One scene's comparisons (1) and (2): the references, then every solver's points."""

from __future__ import annotations

import itertools
import time
from typing import Any

import numpy as np

from .dedalus import bench_dedalus
from .reference import reference, rel_l2, sample_fourier
from .runs import Point, PyPDERun, fft_time_ratio, probe_cost, run_etdrk4, stable_dt
from .scenes import OURS, Scene


def bench_scene(
    scene: Scene, quick: bool, log, dedalus_cap: float | None = None
) -> dict[str, Any]:
    points: list[Point] = []
    rep = 1 if quick else 3
    cap = 8.0 if quick else 45.0  # largest estimated wall time of one py-pde run (s)
    state = scene.state()
    T = scene.t_range[1] - scene.t_range[0]

    # references -------------------------------------------------------------------------------
    ref_steps = 400 if quick else 1600
    if len(scene.length) == 1:  # 1D steps are cheap: 16x more (the Lawson reference's
        ref_steps *= 16  # stiff-mode error needs it; 1600 steps left 4e-5 on (a))
    ref1, bound1, tref1 = reference(scene.eq, state, scene.t_range, ref_steps, "stencil")
    log(f"[{scene.key}] stencil reference: bound {bound1:.1e} ({tref1:.1f}s)")
    ref_state = scene.state(scene.ref_n)
    ref2, bound2, tref2 = reference(scene.eq, ref_state, scene.t_range, ref_steps, "spectral")
    ref2_n = sample_fourier(ref2, scene.length, scene.n)
    log(f"[{scene.key}] spectral reference on {scene.ref_n}: bound {bound2:.1e} ({tref2:.1f}s)")
    # the spatial error of the reference: the same on 2/3 of the points
    ref2b, _, _ = reference(
        scene.eq, scene.state(scene.ref_n * 2 // 3), scene.t_range, ref_steps, "spectral"
    )
    spatial = rel_l2(sample_fourier(ref2b, scene.length, scene.n), ref2_n)
    log(
        f"[{scene.key}] spectral reference: grid {scene.ref_n} vs {scene.ref_n * 2 // 3}: "
        f"{spatial:.1e}"
    )

    def both_errors(data):
        return rel_l2(data, ref1), rel_l2(data, ref2_n)

    # comparison (1): our schemes on the stencil system ---------------------------------------
    tols = (1e-4, 1e-6, 1e-8) if quick else (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)
    etd_first = None
    for method, tol in itertools.product(OURS[scene.key], tols):
        if etd_first is None:
            start = time.perf_counter()
            run_etdrk4(scene, state, tol, "stencil", 1)
            etd_first = time.perf_counter() - start
        sec, data, info = run_etdrk4(scene, state, tol, "stencil", rep, method=method)
        e1, e2 = both_errors(data)
        points.append(
            Point(
                scene.key,
                1,
                f"{method} (stencil)",
                f"tol={tol:.0e}",
                scene.n,
                sec,
                0.0,
                e1,
                info.get("steps"),
                f"{info['transforms'] / max(1, info['steps']):.1f} FFTs per step",
            )
        )
        points.append(
            Point(
                scene.key,
                2,
                f"{method} (stencil)",
                f"tol={tol:.0e}",
                scene.n,
                sec,
                0.0,
                e2,
                info.get("steps"),
            )
        )
        log(f"[{scene.key}] {method} stencil tol={tol:.0e}: {sec:.3f}s err {e1:.2e}")

    # comparison (1): py-pde solvers on the same grid ------------------------------------------
    dts = stable_dt(scene, scene.n)
    configs: list[tuple[str, str, dict[str, Any]]] = []
    rk_tols = (1e-5, 1e-7) if quick else (1e-4, 1e-6, 1e-8)
    for tol in rk_tols:
        configs.append(
            ("runge-kutta", f"tol={tol:.0e}", dict(adaptive=True, tolerance=tol, dt=1e-3))
        )
    for f in (0.8,) if quick else (0.8, 0.2):
        configs.append(("euler", f"dt={f * dts:.2g}", dict(adaptive=False, dt=f * dts)))
    for f in (0.4,):
        configs.append(("implicit", f"dt={f * dts:.2g}", dict(dt=f * dts, maxerror=1e-10)))
        configs.append(("crank-nicolson", f"dt={f * dts:.2g}", dict(dt=f * dts, maxerror=1e-10)))
    for name, setting, kwargs in configs:
        try:
            run = PyPDERun(scene, state, name, **kwargs)
            if not kwargs.get("adaptive", False):
                est = probe_cost(run, 0.02)
                if est > cap:
                    points.append(
                        Point(
                            scene.key,
                            1,
                            name,
                            setting,
                            scene.n,
                            None,
                            run.compile_s,
                            None,
                            None,
                            f"skipped: estimated {est:.0f}s > cap {cap:.0f}s",
                        )
                    )
                    log(f"[{scene.key}] {name} {setting}: skipped (est. {est:.0f}s)")
                    continue
            sec, data, steps = run.run(rep if kwargs.get("adaptive") else 1)
            if not np.all(np.isfinite(data)):
                raise FloatingPointError("non-finite result")
            e1, e2 = both_errors(data)
            points.append(
                Point(scene.key, 1, name, setting, scene.n, sec, run.compile_s, e1, steps)
            )
            points.append(
                Point(scene.key, 2, name, setting, scene.n, sec, run.compile_s, e2, steps)
            )
            log(
                f"[{scene.key}] {name} {setting}: {sec:.3f}s (compile {run.compile_s:.1f}s) "
                f"err {e1:.2e}"
            )
        except Exception as err:
            points.append(
                Point(
                    scene.key,
                    1,
                    name,
                    setting,
                    scene.n,
                    None,
                    0.0,
                    None,
                    None,
                    f"failed: {type(err).__name__}: {str(err)[:80]}",
                )
            )
            log(f"[{scene.key}] {name} {setting}: failed {type(err).__name__}: {err}")

    # scipy: one compiled rhs, all tolerances
    try:
        run = PyPDERun(scene, state, "scipy", method="DOP853", rtol=1e-3, atol=1e-6, dt=None)
        for rtol in (1e-5, 1e-8) if quick else (1e-4, 1e-7, 1e-10):
            run.solver.solver_params.update(rtol=rtol, atol=rtol * 1e-2)
            start = time.perf_counter()
            sec, data, steps = run.run(1)
            e1, e2 = both_errors(data)
            points.append(
                Point(
                    scene.key,
                    1,
                    "scipy DOP853",
                    f"rtol={rtol:.0e}",
                    scene.n,
                    sec,
                    run.compile_s,
                    e1,
                    steps,
                    "steps = rhs evaluations",
                )
            )
            points.append(
                Point(
                    scene.key,
                    2,
                    "scipy DOP853",
                    f"rtol={rtol:.0e}",
                    scene.n,
                    sec,
                    run.compile_s,
                    e2,
                    steps,
                )
            )
            log(f"[{scene.key}] scipy rtol={rtol:.0e}: {sec:.3f}s err {e1:.2e}")
            if sec > cap:
                break
    except Exception as err:
        points.append(
            Point(
                scene.key,
                1,
                "scipy DOP853",
                "",
                scene.n,
                None,
                0.0,
                None,
                None,
                f"failed: {type(err).__name__}: {str(err)[:80]}",
            )
        )

    # comparison (2): frontier over grid sizes ----------------------------------------------
    for n in scene.grids:
        st = scene.state(n)
        ref_n = sample_fourier(ref2, scene.length, n)
        for tol in (1e-5, 1e-8) if quick else (1e-4, 1e-6, 1e-8):
            sec, data, info = run_etdrk4(scene, st, tol, "spectral", rep)
            err = rel_l2(data, ref_n)
            points.append(
                Point(
                    scene.key,
                    2,
                    "etdrk4 (spectral, default)",
                    f"tol={tol:.0e}",
                    n,
                    sec,
                    0.0,
                    err,
                    info.get("steps"),
                )
            )
            log(f"[{scene.key}] etdrk4 spectral n={n} tol={tol:.0e}: {sec:.3f}s err {err:.2e}")
        if n == scene.n:
            continue
        for tol in (1e-6,):
            try:
                run = PyPDERun(scene, st, "runge-kutta", adaptive=True, tolerance=tol, dt=1e-3)
                sec, data, steps = run.run(1)
                err = rel_l2(data, ref_n)
                points.append(
                    Point(
                        scene.key,
                        2,
                        "runge-kutta",
                        f"tol={tol:.0e}",
                        n,
                        sec,
                        run.compile_s,
                        err,
                        steps,
                    )
                )
                log(f"[{scene.key}] runge-kutta n={n} tol={tol:.0e}: {sec:.3f}s err {err:.2e}")
            except Exception as err:
                points.append(
                    Point(
                        scene.key,
                        2,
                        "runge-kutta",
                        f"tol={tol:.0e}",
                        n,
                        None,
                        0.0,
                        None,
                        None,
                        f"failed: {type(err).__name__}",
                    )
                )

    points += bench_dedalus(scene, ref2, quick, log, dedalus_cap)

    # each scheme (spectral) on the scene grid: its step against its FFTs
    fft_ratio = {method: fft_time_ratio(scene, state, rep, method) for method in OURS[scene.key]}
    log(f"[{scene.key}] FFT ratio {fft_ratio}")
    return {
        "points": points,
        "ref_bound_stencil": bound1,
        "ref_bound_spectral": bound2,
        "ref_spatial": spatial,
        "ref_seconds": tref1 + tref2,
        "etd_first_call": etd_first,
        "fft": fft_ratio,
        "t_range": scene.t_range,
        "T": T,
    }
