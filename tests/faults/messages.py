"""Bad inputs that must end in one clear line naming the key, option, value or file (never a
traceback), with nothing written."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .harness import SMALL, STABLE, Outcome, cli, judged, refused, scene


def output_directory_faults(tmp: Path) -> Outcome:
    """--out is a file, or lies under a file: one line naming the directory, in the words of
    one owner (granular_tdgl.lock.prepare_directory) for every command that writes into --out."""
    (tmp / "afile").write_text("x")
    path = scene(tmp)
    sweep_file = tmp / "one.toml"
    sweep_file.write_text('scene = "scene.toml"\n[axes]\n"model.sigma" = [1.0]\n')
    commands = {
        "run": ("run", str(path)),
        "sweep": ("sweep", str(sweep_file)),
        "hydro-check": ("hydro-check",),
        "bifurcation": ("bifurcation", "--nu0", "0.35:0.6:5"),
    }
    details, ok = [], True
    for name, args in commands.items():
        for out, needle in ((tmp / "afile", "is a file"), (tmp / "afile" / "sub", "under a file")):
            target = f"{out}/" if name == "bifurcation" else str(out)
            case_ok, detail = refused(cli(*args, "--out", target, cwd=tmp), needle, str(out))
            ok &= case_ok
            details.append(f"{name} {out.name}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok and (tmp / "afile").read_text() == "x", "; ".join(details))


def sizes(tmp: Path) -> Outcome:
    """Grids, frame counts and refinements far too large: refused before any work, and the
    output directory the refused run would have made is not left behind."""
    details, ok = [], True
    for label, edits, needle in [
        ("100000x100000 grid", {"points": "[100000, 100000]", "length": "[1e5, 1e5]"}, "memory"),
        ("time.interval = 1e-300", {"interval": "1e-300"}, "frames"),
        ("time.end = 1e308", {"end": "1e308"}, "frames"),
        ("points_per_wavelength = 1e9", {"ppw": "1000000000"}, "memory"),
    ]:
        text = SMALL
        if "points" in edits:
            text = text.replace('kind = "layering"', 'kind = "hybrid"').replace(
                "length = [8.0]\npoints = [64]",
                f"length = {edits['length']}\npoints = {edits['points']}",
            )
        if "interval" in edits:
            text = text.replace("interval = 1.0", f"interval = {edits['interval']}")
        if "end" in edits:
            text = text.replace("end = 4.0", f"end = {edits['end']}")
        if "ppw" in edits:
            text = text.replace("eps = 1.0", "eps = 0.01\nq_c = 1.0\nnu_q = 0.05\nnu0 = 0.4")
            text += f"[output]\npoints_per_wavelength = {edits['ppw']}\n"
        path = scene(tmp, text, f"{len(details)}.toml")
        begun = time.monotonic()
        out = tmp / f"o{len(details)}"
        proc = cli("run", str(path), "--out", str(out), cwd=tmp)
        seconds = time.monotonic() - begun
        case_ok, detail = refused(proc, needle)
        case_ok = case_ok and not out.exists()  # refused before any work: nothing left behind
        ok &= case_ok
        details.append(
            f"{label}: {'ok' if case_ok else 'FAIL'} ({seconds:.1f} s incl. start-up) {detail}"
        )
    return judged(ok, "; ".join(details))


def hydro_and_sweep_sizes(tmp: Path) -> Outcome:
    """hydro-check grids and sweep axes far too large: refused from the counts in seconds,
    naming the option or key, the estimate and the limit, with no output folder left."""
    from foundation.memory import memory_limit
    from hydro.integrate import run_memory

    sweep = 'name = "big"\n{}[scene]\nname = "x"\n[axes]\n"model.nu0" = {{ start = 0.34, ' \
        "stop = 0.6, count = 1000000000 }}\n"  # fmt: skip
    (tmp / "big.toml").write_text(sweep.format(""))
    (tmp / "bigger.toml").write_text(sweep.format("max_points = 1000000000000\n"))
    cases = [
        ("hydro-check --points 1e9", ["hydro-check", "--points", "1000000000"],
         ["--points = 1000000000", "MiB", "limit"]),
        ("sweep count = 1e9", ["sweep", "big.toml"], ["1000000000 points", "max_points"]),
        ("sweep count = 1e9, max_points = 1e12", ["sweep", "bigger.toml"],
         ["sweep points = 1000000000", "MiB", "limit"]),
    ]  # fmt: skip
    if run_memory(20000, 401) > memory_limit():  # 20000 points, where they cannot fit
        cases.insert(1, ("hydro-check --points 20000", ["hydro-check", "--points", "20000"],
                         ["--points = 20000", "MiB", "limit"]))  # fmt: skip
    details, ok = [], True
    for i, (label, args, needles) in enumerate(cases):
        out = tmp / f"o{i}"
        begun = time.monotonic()
        case_ok, detail = refused(cli(*args, "--out", str(out), cwd=tmp), *needles)
        seconds = time.monotonic() - begun
        case_ok = case_ok and seconds < 30 and not out.exists()
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL'} ({seconds:.1f} s) {detail}")
    return judged(ok, "; ".join(details))


def coefficient_domain(tmp: Path) -> Outcome:
    """Parameters and wave numbers where the theory's numbers are not finite or not resolved
    (tiny ν0, ε, q; εq ≥ π): one line naming the option and the range, never a table of
    inf/nan; hydro-check and coefficients share the wave-number rule."""
    details, ok = [], True
    for args, needles in [
        (["coefficients", "--nu0", "1e-300"], ["nu0 = 1e-300", "[1e-12, 0.7)"]),
        (["coefficients", "--eps", "1e-13"], ["eps = 1e-13", "[1e-06, 1]"]),
        (["coefficients", "--q", "1e9"], ["--q = 1000000000.0", "π/ε = 314.159", "diameters"]),
        (["coefficients", "--q", "1e-300"], ["--q = 1e-300", "[1e-06, π/ε"]),
        (["hydro-check", "--q", "1e9", "--out", str(tmp / "h")], ["--q = 1000000000.0", "π/ε"]),
    ]:
        proc = cli(*args, cwd=tmp)
        case_ok, detail = refused(proc, *needles)
        case_ok = case_ok and "nan" not in proc.stdout and "inf" not in proc.stdout
        ok &= case_ok
        details.append(f"{' '.join(args[:3])}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok and not (tmp / "h").exists(), "; ".join(details))


def scene_values(tmp: Path) -> Outcome:
    """Bad values in a scene: the message names the key."""
    details, ok = [], True
    granular = 'name = "g"\n[model]\nkind = "granular"\nnu0 = 0.4\ne = 0.99\neps = 1e308\n'
    for label, text, needle in [
        ("model.eps = 1e308 (granular)", granular, "model.eps"),
        ("model.q_c = 0", SMALL.replace("eps = 1.0", "eps = 1.0\nq_c = 0.0"), "model.q_c"),
        (
            "initial.seed = -1",
            SMALL.replace('kind = "plane_wave"', 'kind = "noise"\nseed = -1'),
            "initial.seed",
        ),
        ("time.start = -1", SMALL.replace("end = 4.0", "start = -1.0\nend = 4.0"), "time.start"),
    ]:
        path = scene(tmp, text, f"s{len(details)}.toml")
        case_ok, detail = refused(cli("run", str(path), "--out", str(tmp / "o"), cwd=tmp), needle)
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok, "; ".join(details))


def closure_options(tmp: Path) -> Outcome:
    """Unknown --g / --transport / model.g, a ν0 beyond the chosen g's range, a κ* form that
    belongs to another transport: one line naming the option, the value and the choices or
    the range of that g; nothing written."""
    details, ok = [], True
    luding = 'name = "l"\n[model]\nkind = "granular"\ng = "luding"\nnu0 = 0.95\n'
    for label, args, needles in [
        ("--g carnahan", ["coefficients", "--g", "carnahan"], ["--g 'carnahan'", "luding"]),
        ("--transport lun", ["coefficients", "--transport", "lun"], ["garzo-dufty"]),
        (
            "--kappa appendix --transport garzo-dufty",
            ["coefficients", "--kappa", "appendix", "--transport", "garzo-dufty"],
            ["--kappa appendix", "--transport paper"],
        ),
        ("--nu0 0.8", ["coefficients", "--nu0", "0.8"], ["nu0 = 0.8", "g = henderson"]),
        (
            "bifurcation --g torquato --nu0 0.3:0.9:5",
            ["bifurcation", "--g", "torquato", "--nu0", "0.3:0.9:5", "--out", str(tmp / "b")],
            ["--nu0", "0.82) for g = torquato"],
        ),
        (
            "hydro-check --g luding --nu0 0.95",
            ["hydro-check", "--g", "luding", "--nu0", "0.95", "--out", str(tmp / "h")],
            ["nu0 = 0.95", "g = luding"],
        ),
        (
            "scene model.g = luding, nu0 = 0.95",
            ["run", str(scene(tmp, luding, "l.toml")), "--out", str(tmp / "o")],
            ["model.nu0", "model.g = 'luding'"],
        ),
    ]:
        case_ok, detail = refused(cli(*args, cwd=tmp), *needles)
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL ' + detail}")
    written = any((tmp / d).exists() for d in ("b", "h", "o"))
    return judged(ok and not written, "; ".join(details))


def scene_files(tmp: Path) -> Outcome:
    """A scene path that is a directory, a binary scene, an initial .npy of strings or cut."""
    (tmp / "dir.toml").mkdir()
    (tmp / "binary.toml").write_bytes(b"\xff\xfe\x00\x81 not text")
    np.save(tmp / "strings.npy", np.array(["a"] * 64))
    np.save(tmp / "whole.npy", np.zeros(64, dtype=complex))
    (tmp / "cut.npy").write_bytes((tmp / "whole.npy").read_bytes()[:100])
    details, ok = [], True
    checks = [
        ("directory", tmp / "dir.toml", "is a directory"),
        ("binary", tmp / "binary.toml", "not UTF-8"),
    ]
    for name in ("strings", "cut"):
        text = SMALL.replace('kind = "plane_wave"', f'kind = "file"\npath = "{name}.npy"')
        checks.append((f"initial {name}.npy", scene(tmp, text, f"{name}.toml"), f"{name}.npy"))
    for label, path, needle in checks:
        case_ok, detail = refused(cli("run", str(path), "--out", str(tmp / "o"), cwd=tmp), needle)
        ok &= case_ok
        details.append(f"{label}: {'ok' if case_ok else 'FAIL ' + detail}")
    return judged(ok, "; ".join(details))


def coefficients_at_stable_point(tmp: Path) -> Outcome:
    """coefficients --q Q where the layering mode is stable: the table, exit 0."""
    proc = cli(
        "coefficients", "--e", "0.9", "--nu0", "0.2", "--eps", "0.05", "--q", "0.1", cwd=tmp
    )
    ok = proc.returncode == 0 and "beta_bar" in proc.stdout and "Traceback" not in proc.stderr
    return judged(ok, f"exit {proc.returncode}")


def library_types(tmp: Path) -> Outcome:
    """Strings, booleans and None are not numbers in the library API."""
    from coefficients import GranularShear, TDGLCoefficients

    failures = []
    for kwargs in ({"e": "0.99"}, {"e": True}, {"e": None}):
        try:
            GranularShear(**{"e": 0.99, "nu0": 0.4, "eps": 0.01, **kwargs})
            failures.append(f"{kwargs} accepted")
        except (TypeError, ValueError) as err:
            if "e = " not in str(err) or "nan" in str(err):
                failures.append(f"{kwargs}: {err}")
    try:
        TDGLCoefficients(sigma_c=1.0, d="x", beta=1.0)
        failures.append("d='x' accepted")
    except (TypeError, ValueError) as err:
        if "TDGLCoefficients.d" not in str(err):
            failures.append(f"d='x': {err}")
    return judged(not failures, "; ".join(failures) or "4 refused, each naming the parameter")


def sweep_axis_values(tmp: Path) -> Outcome:
    """A sweep axis value the scene schema refuses (a string, a boolean for a number) is
    refused before any point runs, naming the axis and the value; no DIR is made."""
    scene(tmp)
    details, ok = [], True
    for values in ('["0.5"]', "[true]"):
        path = tmp / "bad.toml"
        path.write_text(f'scene = "scene.toml"\n[axes]\n"model.sigma" = {values}\n')
        proc = cli("sweep", str(path), "--out", str(tmp / "o"), cwd=tmp)
        case_ok, detail = refused(proc, "axis 'model.sigma', value 0", "must be a number")
        case_ok &= not (tmp / "o").exists()
        ok &= case_ok
        details.append(f"{values}: {'ok' if case_ok else 'FAIL'} {detail}")
    return judged(ok, "; ".join(details))


def bifurcation_out_and_numbers(tmp: Path) -> Outcome:
    """bifurcation --out DIR/ makes DIR; --beta abc says that the flag wants a number."""
    made = cli("bifurcation", "--nu0", "0.35:0.6:5", "--out", f"{tmp / 'new'}/", cwd=tmp)
    ok1 = made.returncode == 0 and (tmp / "new" / "diagram.png").is_file()
    beta = cli("bifurcation", "--sigma=-1:1:5", "--beta", "abc", "--out", "x", cwd=tmp)
    ok2, detail = refused(beta, "--beta 'abc': not a number: give a number, e.g. --beta 0.5")
    return judged(ok1 and ok2, f"--out DIR/ made: {ok1}; {detail}")


def hydro_check_tau_end(tmp: Path) -> Outcome:
    """hydro-check --tau-end 1e30: the outputs are too sparse for the fit; the message names
    --tau-end and an option that helps (not "output more often", which no option does)."""
    proc = cli("hydro-check", "--tau-end", "1e30", "--points", "16", "--out", str(tmp / "o"),
               cwd=tmp)  # fmt: skip
    ok, detail = refused(proc, "--tau-end 1e+30", "choose a shorter --tau-end")
    return judged(ok and "more often" not in proc.stderr, detail)


def stable_point_advice(tmp: Path) -> Outcome:
    """Where the layering mode is stable the advice is in the caller's terms: --q Q on the
    command line, model.q in a scene (which takes it), never Python's q=...."""
    coefficients = cli("coefficients", "--nu0", "0.3", cwd=tmp)
    ok1 = coefficients.returncode == 0 and "Pass --q Q" in coefficients.stdout
    ok1 &= "q=..." not in coefficients.stdout

    ran = cli("run", str(scene(tmp, STABLE, "stable.toml")), "--out", str(tmp / "o"), cwd=tmp)
    ok2, detail = refused(ran, "set model.q")
    ok2 &= "q=..." not in ran.stderr
    given = scene(tmp, STABLE.replace("nu0 = 0.3", "nu0 = 0.3\nq = 0.0585"), "given.toml")
    ran = cli("run", str(given), "--out", str(tmp / "q"), "--no-plots", "--no-progress", cwd=tmp)
    ok3 = ran.returncode == 0 and "at q = model.q = 0.0585" in ran.stdout
    return judged(ok1 and ok2 and ok3, f"coefficients: {ok1}; run: {detail}; model.q: {ok3}")
