"""Benchmark: travelling-load sweeps on threads over one passage kernel against the serial/parallel
twins of an earlier commit (second run: both compiled before timing), in one process.

Run:  python benchmarks/bench_sweep_threads.py [COMMIT] [--repeat N]

``COMMIT`` (default :data:`BEFORE`) is the last commit with the twins
(``sine_sweep_serial/_parallel``, ``general_sweep_serial/_parallel``): its ``moving_loads.py``
and kernel modules are loaded from git (the rest of the package is this checkout's). Two
cases, as a user runs them: the HSLM-A envelope of the README deck (3 modes, 100-420 km/h
every 1 km/h, ten trains: the sine path) and ``examples/three_span.toml`` (6 modes of a
continuous deck, 150-420 km/h every 5 km/h: the general path). Old and new alternate
``--repeat`` times; printed: the best and median CPU seconds (``time.process_time``, all
threads) and wall seconds of each, their ratios, and whether every row is bit-identical.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from bench_moving_loads import _kernels_from_git  # noqa: E402 (found through the sys.path line above)

from trainbridge.bridge import Bridge  # noqa: E402
from trainbridge.io.case import load_case  # noqa: E402
from trainbridge.options import AnalysisOptions  # noqa: E402
from trainbridge.solvers import moving_loads as ml  # noqa: E402
from trainbridge.trains.library import hslm_a  # noqa: E402

BEFORE = "bd8d3a4"
"""The last commit whose sweeps ran as serial/parallel twins of the sweep kernels."""


def _old_moving_loads(commit: str):
    """``solvers/moving_loads.py`` of ``commit`` as a module of this package, on its own kernels."""
    src = subprocess.run(["git", "-C", str(HERE), "show", f"{commit}:src/trainbridge/solvers/moving_loads.py"],
                         capture_output=True, check=True, text=True).stdout
    spec = importlib.util.spec_from_loader("trainbridge.solvers._moving_loads_before", loader=None)
    mod = importlib.util.module_from_spec(spec)
    mod.__package__ = "trainbridge.solvers"
    sys.modules[spec.name] = mod  # (its dataclasses look their module up there)
    exec(compile(src, f"{commit}:moving_loads.py", "exec"), mod.__dict__)
    sine, general = _kernels_from_git(commit, "_sine_load_kernels"), _kernels_from_git(commit, "_general_load_kernels")
    mod._get_kernels = lambda: sine
    mod._get_general_kernels = lambda: general
    return mod


def _cases():
    deck = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)
    envelope = (deck, [hslm_a(n) for n in range(1, 11)], np.arange(100.0, 420.0 + 0.5, 1.0) / 3.6,
                AnalysisOptions())
    case = load_case(HERE.parent / "examples" / "three_span.toml")
    return {"HSLM-A envelope, README deck (3 210 passages)": envelope,
            "examples/three_span.toml (550 passages)": (case.bridge, case.trains, case.speeds, case.options)}


def _run(module, case):
    bridge, trains, speeds, opts = case
    c0, t0 = time.process_time(), time.perf_counter()
    rows = [module.sweep_rows(bridge, tr, speeds, opts) for tr in trains]
    return time.process_time() - c0, time.perf_counter() - t0, rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("commit", nargs="?", default=BEFORE)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    import numba

    old = _old_moving_loads(a.commit)
    print(f"# old = {a.commit} (twins), new = this checkout (threads); {numba.get_num_threads()} threads; "
          f"load {os.getloadavg()[0]:.1f} (uptime 1-min)\n")
    print("| case | old CPU best / median [s] | new CPU best / median [s] | new/old CPU (median) | "
          "old wall median [s] | new wall median [s] | new/old wall | rows identical |")
    print("|---|---:|---:|---:|---:|---:|---:|:-:|")
    for name, case in _cases().items():
        ref, got = _run(old, case)[2], _run(ml, case)[2]  # compile (or load) both first
        same = ref == got
        cpu = {"old": [], "new": []}
        wall = {"old": [], "new": []}
        for _ in range(a.repeat):
            for label, module in (("old", old), ("new", ml)):
                c, w, rows = _run(module, case)
                same = same and rows == ref
                cpu[label].append(c)
                wall[label].append(w)
        mo, mn = statistics.median(cpu["old"]), statistics.median(cpu["new"])
        wo, wn = statistics.median(wall["old"]), statistics.median(wall["new"])
        print(f"| {name} | {min(cpu['old']):.3f} / {mo:.3f} | {min(cpu['new']):.3f} / {mn:.3f} | {mn / mo:.3f} | "
              f"{wo:.3f} | {wn:.3f} | {wn / wo:.3f} | {'yes' if same else 'NO'} |")
        sys.stdout.flush()
    print(f"\nload after: {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
