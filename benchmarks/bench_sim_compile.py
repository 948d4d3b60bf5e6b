"""Benchmark: CPU seconds to compile the coupled (SIM/DIM) passage kernels with an empty cache,
old source against new, alternated (issue 24, "the largest function").

Each measurement is a child process with ``NUMBA_CACHE_DIR`` set to a new empty folder that
imports trainbridge from a given source folder and times with ``time.process_time`` (the
process's CPU, every thread):

1. the first ``coupled.sweep_rows`` of the Eurostar DIM on the Fig. 1 deck (two speeds) and the
   first ``coupled.simulate`` (histories): what a first SIM/DIM command compiles (the passage,
   the time grid, the shapes, the modal propagator);
2. the same calls again (compiled): the second run, subtracted to leave the compile.

Run:  python benchmarks/bench_sim_compile.py --old SRC [--rounds 2]
(``SRC`` the ``src`` folder of the older commit, e.g. ``git archive COMMIT src | tar -x -C /tmp/x``).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src"


def _child() -> None:
    import time

    from trainbridge import Bridge
    from trainbridge.solvers import coupled
    from trainbridge.trains.eurostar import eurostar_dim

    deck = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)
    train = eurostar_dim()
    out = {}
    for label in ("first", "second"):
        t0 = time.process_time()
        coupled.sweep_rows(deck, train, [300 / 3.6, 415 / 3.6])
        coupled.simulate(deck, train, 415 / 3.6)
        out[label] = time.process_time() - t0
    print(json.dumps(out))


def _run(src: str) -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, PYTHONPATH=src, NUMBA_CACHE_DIR=cache, NUMBA_NUM_THREADS="1")
        res = subprocess.run([sys.executable, __file__, "--child"], env=env, capture_output=True, text=True,
                             check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", help="source folder of the older commit (holding trainbridge/)")
    ap.add_argument("--new", default=str(SRC))
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--child", action="store_true")
    args = ap.parse_args()
    if args.child:
        _child()
        return
    if args.old is None:
        ap.error("--old is required")
    comp = {"old": [], "new": []}
    for r in range(args.rounds):
        for s, src in (("old", args.old), ("new", args.new)):
            load = os.getloadavg()[0]
            res = _run(src)
            comp[s].append(res["first"] - res["second"])
            print(f"round {r + 1} {s}: first {res['first']:.1f} s CPU, second {res['second']:.2f} s, "
                  f"compile {comp[s][-1]:.1f} s CPU (load {load:.1f} -> {os.getloadavg()[0]:.1f})", flush=True)
    print("compile CPU new / old per round: " + ", ".join(f"{n / o:.3f}" for n, o in zip(comp["new"], comp["old"])))


if __name__ == "__main__":
    main()
