"""Benchmark: the cost of the load effects in the rows of a travelling-loads sweep, one process.

Run once (not in a loop; the machine is shared):  python benchmarks/bench_forces.py [--repeats 3]

The README's envelope (25 m span, 22 t/m, n0 = 6 Hz, 1 % damping, 3 modes; the ten HSLM-A
trains every 1 km/h from 100 to 420 km/h: 3 210 passages) by :func:`trainbridge.sweep`, with
``AnalysisOptions(forces=False)`` and ``forces=True`` alternated ``--repeats`` times after a
warm-up (numba compilation or cache load); best CPU (process) time of each, their ratio, and the
time per passage of the load effects alone (moments and shears at midspan: exact extrema of
:func:`trainbridge.solvers.forces.passage_extrema`).

``--old REV`` also runs the ``passage_extrema`` of ``src/trainbridge/solvers/forces.py`` at the git
revision ``REV`` (read with ``git show``; the sampled extrema before the exact ones) against the
current one, alternated in this process, on every tenth speed: CPU time per passage of each and
how far the old extrema fall below the exact ones.

Then the Eurostar DIM (31 speeds) without load effects, with them by the sweep's rows plus a
passage per speed, and with rows and load effects from one passage per speed (wall time).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
import types

import numpy as np

import trainbridge as tb
from trainbridge.options import AnalysisOptions


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--old", metavar="REV", help="also time the passage_extrema of this git revision")
    args = ap.parse_args()
    bridge = tb.Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)
    speeds = np.arange(100, 421) / 3.6
    off, on = AnalysisOptions(forces=False), AnalysisOptions(forces=True)
    tb.sweep(bridge, "hslm-a1", speeds[:3], options=on)  # warm-up: compile or load the kernels
    best = {"off": np.inf, "on": np.inf}
    rows = None
    for _ in range(args.repeats):
        for key, opts in (("off", off), ("on", on)):
            c0 = time.process_time()
            env = tb.sweep(bridge, "hslm-a", speeds, options=opts)
            best[key] = min(best[key], time.process_time() - c0)
            if key == "on":
                rows = env.rows
    n = len(rows)
    print(f"load average {os.getloadavg()[0]:.2f}; {n} passages, best of {args.repeats} (CPU time)")
    print(f"  without load effects {best['off']:.3f} s ({1e3 * best['off'] / n:.3f} ms a passage)")
    print(f"  with load effects    {best['on']:.3f} s ({1e3 * best['on'] / n:.3f} ms a passage)")
    print(f"  ratio {best['on'] / best['off']:.2f}; load effects alone {1e3 * (best['on'] - best['off']) / n:.3f} "
          "ms a passage")
    top = max(rows, key=lambda r: r["max_bending_moment"])
    print(f"  largest midspan moment {top['max_bending_moment'] / 1e6:.3f} MN m ({top['train']}, "
          f"{top['speed_kmh']:.0f} km/h); largest |V| {max(r['max_shear_force'] for r in rows) / 1e3:.1f} kN")
    interaction(args.repeats)
    if args.old:
        old_against_new(bridge, speeds[::10], args.old)


def interaction(repeats: int) -> None:
    """Eurostar DIM, Fig. 1 deck (1 mode), 31 speeds 250-400 km/h, wall time (the passages run on
    numba's threads): no load effects; load effects by the sweep's rows plus a passage per speed
    (the path of unilateral contact); rows and load effects from one passage per speed (permanent
    contact, what ``sweep`` does). Best of ``repeats``, alternated, in this process."""
    from trainbridge.analysis.load_effects import add_to_rows, rows_from_passages
    from trainbridge.models import get_model
    from trainbridge.trains.resolve import resolve_train

    m = get_model("dim")
    bridge = tb.Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)
    train = resolve_train("eurostar", m.train_kind)
    v = np.arange(250.0, 400.0 + 1e-9, 5.0) / 3.6
    off, on = AnalysisOptions(forces=False), AnalysisOptions(forces=True)
    sweep = m.load_sweep()
    paths = {
        "no load effects": lambda: sweep(bridge, train, v, off, None),
        "sweep + a passage per speed": lambda: add_to_rows(bridge, train, v, on, m, sweep(bridge, train, v, on, None)),
        "one passage per speed": lambda: rows_from_passages(bridge, train, v, on, m),
    }
    paths["one passage per speed"]()  # warm-up
    best = dict.fromkeys(paths, np.inf)
    rows = {}
    for _ in range(repeats):
        for key, run in paths.items():
            t0 = time.perf_counter()
            rows[key] = run()
            best[key] = min(best[key], time.perf_counter() - t0)
    same = rows["sweep + a passage per speed"] == rows["one passage per speed"]
    print(f"Eurostar DIM, 31 speeds, best of {repeats} (wall), load average {os.getloadavg()[0]:.2f}:")
    for key, t in best.items():
        print(f"  {key:30s} {t:.3f} s ({t / best['no load effects']:.2f}x no load effects)")
    print(f"  one passage / sweep + passage {best['one passage per speed'] / best['sweep + a passage per speed']:.2f}x;"
          f" rows identical: {same}")


def old_against_new(bridge, speeds, rev) -> None:
    """CPU time per passage and the shortfall of the old ``passage_extrema`` against the new one."""
    from trainbridge.solvers import forces
    from trainbridge.trains.library import axle_train

    src = subprocess.run(["git", "show", f"{rev}:src/trainbridge/solvers/forces.py"], check=True,
                         capture_output=True, text=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout
    old = types.ModuleType("trainbridge.solvers._forces_old")
    old.__package__ = "trainbridge.solvers"
    sys.modules[old.__name__] = old  # the dataclasses of the old module look themselves up there
    exec(compile(src, f"{rev}:forces.py", "exec"), old.__dict__)
    trains = [axle_train(f"hslm-a{i}") for i in range(1, 11)]
    plan = forces.ExtremaPlan.of(bridge, [12.5])
    cpu = {"old": 0.0, "new": 0.0}
    worst = {"max M": 0.0, "min M": 0.0, "max |V|": 0.0}
    n = 0
    for tr in trains:
        for v in speeds:
            c0 = time.process_time()
            a = old.passage_extrema(bridge, tr, float(v), [12.5])
            cpu["old"] += time.process_time() - c0
            c0 = time.process_time()
            b = plan.extrema(tr, float(v))
            cpu["new"] += time.process_time() - c0
            n += 1
            for key, x, y in (("max M", a.moment.max(), b.moment.max()), ("min M", -a.moment.min(), -b.moment.min()),
                              ("max |V|", np.abs(a.shear).max(), np.abs(b.shear).max())):
                worst[key] = min(worst[key], x / y - 1.0)
    print(f"old ({rev}) against new passage_extrema, {n} passages, load average {os.getloadavg()[0]:.2f}:")
    print(f"  CPU per passage: old {1e3 * cpu['old'] / n:.3f} ms, new {1e3 * cpu['new'] / n:.3f} ms "
          f"(ratio {cpu['old'] / cpu['new']:.0f})")
    print("  old below the exact extrema by at most: " + ", ".join(f"{k} {-100 * w:.3f} %" for k, w in worst.items()))


if __name__ == "__main__":
    main()
