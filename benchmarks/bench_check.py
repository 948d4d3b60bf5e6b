"""Benchmark: Eurocode check of a 3-mode deck over the ten HSLM-A trains; DER/LIR vs the TLM sweep.

Run once (not in a loop; the machine is shared):  python benchmarks/bench_check.py

Measures, in the same run:
1. ``trainbridge check CASE.toml --json`` as a whole process (start-up, case parsing,
   10 HSLM-A x 277 speeds from 144 to 420 km/h, static crawls, LM71), best of 3;
2. :func:`trainbridge.analysis.check.check` in process (after a warm-up);
3. the HSLM-A sweep on the same grid with the travelling-loads model (H1's closed form,
   the baseline) and with the ERRI D214 DER and LIR estimates: time ratios and the
   accuracy of the estimated envelope maximum;
4. the whole verification by part, in process, one run each after a warm-up: HSLM-A alone,
   HSLM-B on a 5 m span, HSLM-A + the four real trains (ice2, talgo350, ave-s103, eurostar),
   HSLM-A + the comfort DIM passages of the Eurostar (40 m/s to the line speed every 5 km/h);
5. the comfort car-body acceleration on the check's structure (three modes up to 36 Hz):
   every speed with every mode (the sweep of the DIM) against the screened search of
   :func:`trainbridge.analysis.check.comfort_carbody`, same speeds, same process: time ratio
   and the two values;
6. ``trainbridge check --json`` on a deck with torsion (docs/torsion.md: 25 m, 2 + 2 modes raised
   to 3 + 2 by the check, track at e = 2.2 m, three reading points), whole process. Alone:
   ``python benchmarks/bench_check.py --torsion [OLD_SRC]``; with ``OLD_SRC`` (the ``src`` folder
   of another version) the two run alternately, back to back, and the ratio is printed.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

CASE = """
[bridge]
span = 20.0
mass_per_length = 12000.0
frequency = 4.0

[check]
line_speed_kmh = 350.0
deck = "prestressed-concrete"
track = "ballasted"
"""


TORSION_CASE = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
modes = 2
torsional_stiffness = 1.46e10
polar_mass_moment = 112500.0
torsion_modes = 2

[train]
name = "hslm-a"
eccentricity = 2.2

[check]
line_speed_kmh = 300.0
deck = "prestressed-concrete"
track = "ballasted"
positions = [0.25, 0.5, 0.75]
"""


def best_of(fn, n=3):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    from trainbridge.analysis.check import check
    from trainbridge.analysis.sweep import sweep
    from trainbridge.codes.en1991_2 import check_speeds
    from trainbridge.io.case import load_case

    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "case.toml"
        p.write_text(CASE)
        cmd = [sys.executable, "-m", "trainbridge", "check", str(p), "--json"]
        subprocess.run(cmd, capture_output=True, check=True)  # warm the numba cache
        t_cli, _ = best_of(lambda: subprocess.run(cmd, capture_output=True, check=True))
        case = load_case(p, command="check")
        check(case)
        t_check, res = best_of(lambda: check(case))

    print(f"deck: L 20 m, n0 4 Hz, {res.modes} modes, damping {res.damping:.4f}; "
          f"{res.info['n_passages']} passages "
          f"({res.info['speed_range_kmh'][0]:g}-{res.info['speed_range_kmh'][1]:g} km/h)")
    print(f"trainbridge check --json, whole process (best of 3): {t_cli:.2f} s")
    print(f"check() in process (best of 3):                     {t_check:.2f} s")

    b = case.bridge_with_damping(res.damping).replace(modes=res.modes)
    speeds = check_speeds(350 / 3.6)
    out = {}
    for m in ("moving-loads", "der", "lir"):
        sweep(b, "hslm-a", speeds, m, progress=False)  # warm-up
        out[m] = best_of(lambda m=m: sweep(b, "hslm-a", speeds, m, progress=False))
    t0, tlm = out["moving-loads"]
    print(f"HSLM-A sweep, travelling loads (baseline): {t0:.3f} s")
    for m in ("der", "lir"):
        t, est = out[m]
        acc = est.max_acceleration.max() / tlm.max_acceleration.max()
        disp = est.max_displacement.max() / tlm.max_displacement.max()
        per_train = est.max_acceleration.max(axis=1) / tlm.max_acceleration.max(axis=1)
        print(f"{m.upper()}: {t:.3f} s, {t0 / t:.1f}x faster than TLM; envelope max acceleration "
              f"ratio {acc:.3f}, displacement {disp:.3f}; per-train peak ratio "
              f"{per_train.min():.3f}-{per_train.max():.3f}")
    whole_verification()
    comfort_screening()
    return 0


def comfort_screening():
    """Part 5: b_v by the full DIM sweep against the screened search (same speeds, warm)."""
    import numpy as np

    from trainbridge.analysis.check import comfort_carbody
    from trainbridge.analysis.sweep import sweep
    from trainbridge.bridge import Bridge
    from trainbridge.options import AnalysisOptions

    b = Bridge(span=20.0, mass_per_length=12000.0, frequency=4.0, modes=3, damping=0.015)
    kmh = np.append(np.arange(144.0, 350.0, 5.0), 350.0)
    v = kmh / 3.6
    opt = AnalysisOptions()
    comfort_carbody(b, v[:2], opt)  # warm-up
    t = time.perf_counter()
    full = sweep(b, ["eurostar"], v, "dim", opt, progress=False)
    t_full = time.perf_counter() - t
    bv_full = max(r["max_carbody_acceleration"] for r in full.rows)
    t = time.perf_counter()
    got = comfort_carbody(b, v, opt)
    t_screen = time.perf_counter() - t
    print(f"comfort b_v, {kmh.size} speeds, 3 modes: full sweep {t_full:.2f} s (b_v {bv_full:.6f}), "
          f"screened {t_screen:.2f} s (b_v {got['carbody_acceleration']:.6f}, {got['full_passages']} "
          f"full passages, screening difference {got['screen_difference']:.2e}): "
          f"{t_full / t_screen:.1f}x faster")


def whole_verification():
    """Part 4: the cost of each part of the whole verification (one run each, warm)."""
    from trainbridge.analysis.check import check
    from trainbridge.bridge import Bridge

    b20 = Bridge(span=20.0, mass_per_length=12000.0, frequency=4.0, modes=1)
    b5 = Bridge(span=5.0, mass_per_length=8000.0, frequency=20.0, modes=1)
    kw = dict(line_speed=350 / 3.6, deck="prestressed-concrete", track="ballasted", history=False)
    check(bridge=b20, comfort=True, speed_step_kmh=20.0, **kw)  # warm-up (numba caches, DIM)
    parts = [
        ("HSLM-A, 20 m span", dict(bridge=b20)),
        ("HSLM-B (N = 10, d = 3 m; user values), 5 m span", dict(bridge=b5, hslm_b=(10, 3.0))),
        ("HSLM-A + ice2, talgo350, ave-s103, eurostar",
         dict(bridge=b20, real_trains=["ice2", "talgo350", "ave-s103", "eurostar"])),
        ("HSLM-A + comfort (eurostar DIM every 5 km/h)", dict(bridge=b20, comfort=True)),
        ("all of it (HSLM-A, 4 real trains, comfort)",
         dict(bridge=b20, comfort=True, real_trains=["ice2", "talgo350", "ave-s103", "eurostar"])),
    ]
    for label, extra in parts:
        t = time.perf_counter()
        r = check(**kw, **extra)
        print(f"{label:50s} {time.perf_counter() - t:7.2f} s  {len(r.rows):5d} rows, {len(r.checks)} checks")


def torsion_check(old_src=None, repeats=2):
    """Part 6: whole ``trainbridge check`` processes on the torsional deck, this version and
    ``old_src`` alternately (each warmed once for the numba caches); best of ``repeats``."""
    import json
    import os
    import resource

    here = str(Path(__file__).resolve().parents[1] / "src")
    versions = [("this version", here)] + ([("old", str(Path(old_src).resolve()))] if old_src else [])
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "torsion.toml"
        p.write_text(TORSION_CASE)
        cmd = [sys.executable, "-m", "trainbridge", "check", str(p), "--json"]

        def run(src):
            """Wall time [s], CPU time of the process [s] (user + system, every thread), result."""
            env = dict(os.environ, PYTHONPATH=src)
            c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            out = subprocess.run(cmd, capture_output=True, check=False, env=env, text=True)
            wall = time.perf_counter() - t
            c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
            return (wall, cpu), json.loads(out.stdout)

        for _, src in versions:
            run(src)  # warm-up
        times = {name: [] for name, _ in versions}
        results = {}
        for _ in range(repeats):
            for name, src in versions:
                t, res = run(src)
                times[name].append(t)
                results[name] = res
    for name, ts in times.items():
        r = results[name]
        print(f"torsional deck check, {name}: wall {', '.join(f'{w:.1f}' for w, _ in ts)} s, CPU "
              f"{', '.join(f'{c:.1f}' for _, c in ts)} s (max acceleration {r['max_acceleration']:.9g} m/s2)")
    if old_src:
        same = results["this version"] == results["old"]
        for k, label in ((0, "wall"), (1, "CPU")):
            new = min(t[k] for t in times["this version"])
            old = min(t[k] for t in times["old"])
            print(f"ratio old / this version, {label} time, best of {repeats}: {old / new:.2f}")
        print(f"whole JSON result identical: {same}")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--torsion":
        torsion_check(sys.argv[2] if len(sys.argv) > 2 else None, repeats=3)
        sys.exit(0)
    sys.exit(main())
