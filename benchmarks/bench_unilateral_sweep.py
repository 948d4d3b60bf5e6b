"""Benchmark: the second run of a unilateral-contact sweep against an older commit (issue 21: the
kernel's compile was cut; its run time must not move).

Case: the paper's Fig. 1 deck (L 25 m, 22 t/m, n0 6 Hz, zeta 1 %, 1 mode), Eurostar SIM and DIM with
unilateral (Hertzian) contact, 380-440 km/h every 2 km/h (31 passages around the 417 km/h
resonance), smooth rails; and the 15 m, 8 t/m, 5 Hz, 0.5 % deck on which the Eurostar DIM loses
contact, 300-420 km/h every 15 km/h.

Each measurement is a child process on one numba thread (``NUMBA_NUM_THREADS=1``) that imports
trainbridge from a given source folder, loads the kernels (a one-speed warm-up, cache warm), then
times each sweep ``--repeats`` times with ``time.process_time`` and keeps the best. Children of the
old and the new source alternate, so that both see the same load, and their rows are compared.

Run:  python benchmarks/bench_unilateral_sweep.py --old /tmp/f755781/src [--rounds 3] [--repeats 3]
(``git worktree add /tmp/f755781 f755781``).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src"
CASES = {
    "SIM 25 m": ("sim", (25.0, 22000.0, 6.0, 0.01), [380.0 + 2.0 * i for i in range(31)]),
    "DIM 25 m": ("dim", (25.0, 22000.0, 6.0, 0.01), [380.0 + 2.0 * i for i in range(31)]),
    "DIM 15 m, lift-off": ("dim", (15.0, 8000.0, 5.0, 0.005), [300.0 + 15.0 * i for i in range(9)]),
}
KEYS = ("max_displacement", "max_acceleration", "min_contact_force_ratio", "max_contact_force_ratio")


def _child(repeats: int) -> None:
    import time

    from trainbridge import Bridge
    from trainbridge.options import AnalysisOptions
    from trainbridge.solvers import unilateral
    from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim

    options = AnalysisOptions(contact="unilateral")
    out = {}
    for name, (model, (span, mass, n0, zeta), kmh) in CASES.items():
        deck = Bridge(span=span, mass_per_length=mass, frequency=n0, damping=zeta, modes=1)
        train = eurostar_sim() if model == "sim" else eurostar_dim()
        speeds = [v / 3.6 for v in kmh]
        unilateral.sweep_rows(deck, train, speeds[:1], options)  # load the compiled kernels
        best = float("inf")
        for _ in range(repeats):
            t0 = time.process_time()
            rows = unilateral.sweep_rows(deck, train, speeds, options)
            best = min(best, time.process_time() - t0)
        out[name] = {"cpu_s": best, "n": len(speeds), "rows": [[r[k] for k in KEYS] for r in rows]}
    print(json.dumps(out))


def _run(src: str, repeats: int) -> dict:
    env = dict(os.environ, PYTHONPATH=src, NUMBA_NUM_THREADS="1")
    res = subprocess.run([sys.executable, __file__, "--child", "--repeats", str(repeats)], env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", help="source folder of the older commit (holding trainbridge/); required")
    ap.add_argument("--new", default=str(SRC), help="source folder of the new code (default: this checkout)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--child", action="store_true")
    args = ap.parse_args()
    if args.child:
        _child(args.repeats)
        return
    if args.old is None:
        ap.error("--old SRC is required")
    sources = {"old": args.old, "new": args.new}
    times = {s: {c: [] for c in CASES} for s in sources}
    rows = {}
    print("load:", os.getloadavg())
    for r in range(args.rounds):
        for s, src in sources.items():
            res = _run(src, args.repeats)
            for c in CASES:
                times[s][c].append(res[c]["cpu_s"] / res[c]["n"])
            rows.setdefault(s, res)
            print(f"  round {r + 1} {s}: " + ", ".join(
                f"{c} {times[s][c][-1] * 1e3:.2f} ms/passage" for c in CASES) + f"  (load {os.getloadavg()[0]:.2f})")
    for c in CASES:
        per_round = [n / o for o, n in zip(times["old"][c], times["new"][c])]
        same = rows["old"][c]["rows"] == rows["new"][c]["rows"]
        print(f"{c}: best {min(times['old'][c]) * 1e3:.2f} -> {min(times['new'][c]) * 1e3:.2f} ms/passage, "
              f"new / old per round " + ", ".join(f"{x:.3f}" for x in per_round)
              + f", best / best {min(times['new'][c]) / min(times['old'][c]):.3f}; rows "
              + ("identical" if same else "DIFFER"))


if __name__ == "__main__":
    main()
