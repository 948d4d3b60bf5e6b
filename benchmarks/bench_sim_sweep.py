"""Benchmark: the second run of a SIM sweep against an older commit (issue 21, "the second run of the
interaction models").

Case: the paper's Fig. 1 deck (L 25 m, 22 t/m, n0 6 Hz, zeta 1 %) with 1 and 3 modes, HSLM-A1 as a
SIM (the quarter-car train of ``bench_coupled_modes``: unsprung 1 900 kg, sprung 1 450 kg,
2e6 N/m, 1.2e4 N s/m), 121 speeds 200-500 km/h every 2.5 km/h, ``coupled.sweep_rows``; alongside,
the Eurostar DIM on the 1-mode deck, 31 speeds 250-400 km/h (the heavier vehicle).

Each measurement is a child process on one numba thread (``NUMBA_NUM_THREADS=1``: the CPU time
of the passages, not the machine's share of two cores) that imports trainbridge from a given
source folder, loads the kernels (a warm-up sweep of two speeds, cache warm), then times the
121-speed sweep ``--repeats`` times with ``time.process_time`` and keeps the best. Children of
the old and the new source alternate, so that both see the same load; the rows of every child are
compared with those of the first child of the same source (they must be identical run to run).

Run:  python benchmarks/bench_sim_sweep.py --old /tmp/d1600d7/src [--also NAME=SRC ...] [--rounds 3] [--repeats 3]
(``git worktree add /tmp/d1600d7 d1600d7``; without ``--old`` only this checkout is timed; ``--also``
adds more source folders to the alternation, e.g. an earlier commit of this branch).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src"
SPEEDS_KMH = [200.0 + 2.5 * i for i in range(121)]
MODES = (1, 3)
DIM_KMH = [250.0 + 5.0 * i for i in range(31)]
"""Speeds of the Eurostar DIM sweep timed alongside (1 mode; the heavier vehicle: 31 speeds)."""


def _child(repeats: int) -> None:
    import time

    from trainbridge import Bridge
    from trainbridge.solvers import coupled
    from trainbridge.trains.library import hslm_a
    from trainbridge.trains.sim import sim_train

    a1 = hslm_a(1)
    train = sim_train("hslm-a1", a1.positions, a1.loads, 1900.0, 1450.0, 2.0e6, 1.2e4)
    speeds = [v / 3.6 for v in SPEEDS_KMH]
    out = {}
    for m in MODES:
        deck = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=m)
        coupled.sweep_rows(deck, train, speeds[:2])  # load the compiled kernels
        best = float("inf")
        for _ in range(repeats):
            t0 = time.process_time()
            rows = coupled.sweep_rows(deck, train, speeds)
            best = min(best, time.process_time() - t0)
        keys = ("max_displacement", "max_acceleration", "min_contact_force_ratio", "max_contact_force_ratio")
        out[str(m)] = {"cpu_s": best, "rows": [[r[k] for k in keys] for r in rows]}
    from trainbridge.trains.eurostar import eurostar_dim

    deck = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)
    dim, speeds = eurostar_dim(), [v / 3.6 for v in DIM_KMH]
    coupled.sweep_rows(deck, dim, speeds[:2])
    best = float("inf")
    for _ in range(repeats):
        t0 = time.process_time()
        coupled.sweep_rows(deck, dim, speeds)
        best = min(best, time.process_time() - t0)
    out["dim"] = {"cpu_s": best}
    print(json.dumps(out))


def _run(src: str, repeats: int) -> dict:
    env = dict(os.environ, PYTHONPATH=src, NUMBA_NUM_THREADS="1")
    res = subprocess.run([sys.executable, __file__, "--child", "--repeats", str(repeats)], env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", help="source folder of the older commit (holding trainbridge/)")
    ap.add_argument("--new", default=str(SRC), help="source folder of the new code (default: this checkout)")
    ap.add_argument("--also", action="append", default=[], help="NAME=SRC: another source folder to time")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--child", action="store_true")
    args = ap.parse_args()
    if args.child:
        _child(args.repeats)
        return
    sources = {"new": args.new} if args.old is None else {"old": args.old, "new": args.new}
    sources.update(dict(a.split("=", 1) for a in args.also))
    times = {s: {m: [] for m in MODES} for s in sources}
    dim = {s: [] for s in sources}
    first = {}
    print("load:", os.getloadavg())
    for r in range(args.rounds):
        for s, src in sources.items():
            res = _run(src, args.repeats)
            for m in MODES:
                times[s][m].append(res[str(m)]["cpu_s"])
            dim[s].append(res["dim"]["cpu_s"] / len(DIM_KMH))
            if s not in first:
                first[s] = res
            elif any(res[str(m)]["rows"] != first[s][str(m)]["rows"] for m in MODES):
                print(f"  {s}: rows differ between runs")
            print(f"  round {r + 1} {s}: " + ", ".join(
                f"{m} mode(s) {res[str(m)]['cpu_s'] / len(SPEEDS_KMH) * 1e3:.3f} ms/passage" for m in MODES)
                + f", Eurostar DIM {dim[s][-1] * 1e3:.3f} ms/passage  (load {os.getloadavg()[0]:.2f})")
    n = len(SPEEDS_KMH)
    for s in sources:
        b = {m: min(times[s][m]) for m in MODES}
        print(f"{s}: best ms/passage " + ", ".join(f"{m} mode(s) {b[m] / n * 1e3:.3f}" for m in MODES)
              + f"; 3 modes / 1 mode {b[3] / b[1]:.3f} (per round "
              + ", ".join(f"{t3 / t1:.3f}" for t1, t3 in zip(times[s][1], times[s][3]))
              + f"); Eurostar DIM {min(dim[s]) * 1e3:.3f}")
    for s in sources:
        if s in ("old", "new") or "old" not in sources:
            continue
        for m in MODES:
            ratios = [t_s / t_old for t_s, t_old in zip(times[s][m], times["old"][m])]
            print(f"{s} / old, {m} mode(s): per round " + ", ".join(f"{x:.3f}" for x in ratios))
        print(f"{s} / old, Eurostar DIM: per round " + ", ".join(f"{a / b:.3f}" for a, b in zip(dim[s], dim["old"])))
    if "old" in sources:
        for m in MODES:
            ratios = [t_new / t_old for t_new, t_old in zip(times["new"][m], times["old"][m])]
            print(f"new / old, {m} mode(s): per round " + ", ".join(f"{x:.3f}" for x in ratios)
                  + f"; best / best {min(times['new'][m]) / min(times['old'][m]):.3f}")
        print("new / old, Eurostar DIM: per round " + ", ".join(f"{a / b:.3f}" for a, b in zip(dim["new"], dim["old"]))
              + f"; best / best {min(dim['new']) / min(dim['old']):.3f}")
        for m in MODES:
            worst = {}
            for i, (a, b) in enumerate(zip(first["new"][str(m)]["rows"], first["old"][str(m)]["rows"])):
                for k, (x, y) in enumerate(zip(a, b)):
                    d = abs(x - y) if k >= 2 else abs(x / y - 1.0)
                    worst[k] = max(worst.get(k, 0.0), d)
            print(f"rows new vs old, {m} mode(s): |rel| w {worst[0]:.2e}, a {worst[1]:.2e}; "
                  f"|abs| min F/P {worst[2]:.2e}, max F/P {worst[3]:.2e}")


if __name__ == "__main__":
    main()
