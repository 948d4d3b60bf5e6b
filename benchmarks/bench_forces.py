"""Benchmark: the cost of the load effects in the rows of a travelling-loads sweep, one process.

Run once (not in a loop; the machine is shared):  python benchmarks/bench_forces.py [--repeats 3]

The README's envelope (25 m span, 22 t/m, n0 = 6 Hz, 1 % damping, 3 modes; the ten HSLM-A
trains every 1 km/h from 100 to 420 km/h: 3 210 passages) by :func:`trainbridge.sweep`, with
``AnalysisOptions(forces=False)`` and ``forces=True`` alternated ``--repeats`` times after a
warm-up (numba compilation or cache load); best CPU (process) time of each, their ratio, and the
time per passage of the load effects alone (moments and shears at midspan: exact extrema of
:func:`trainbridge.solvers.forces.passage_extrema`).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import trainbridge as tb
from trainbridge.options import AnalysisOptions


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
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


if __name__ == "__main__":
    main()
