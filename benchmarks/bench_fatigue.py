"""Benchmark: fatigue verification of a 25 m deck under the standard traffic, one process.

Run once (not in a loop; the machine is shared):  python benchmarks/bench_fatigue.py

Measures, in the same process, after a warm-up passage (numba compilation, imports):
1. :func:`trainbridge.analysis.fatigue.fatigue` of a 25 m simply supported deck (3 modes,
   n0 = 5.3 Hz) with every EN 1991-2 Annex D type once (``fatigue-1`` .. ``fatigue-12``,
   each at its Annex D speed, 1 per day): the whole verification and the time per passage
   (passage + mode-acceleration moment history + static crawl + two rainflow counts);
2. a plain travelling-loads passage of the same trains at the same speeds
   (:func:`trainbridge.passage`, no load effects): the baseline per passage.
Prints wall and CPU (process) time (the CPU time is the steadier on a shared machine),
their ratios and the damage numbers.
"""

from __future__ import annotations

import time

from trainbridge.analysis.fatigue import FatigueSpec, Traffic, fatigue
from trainbridge.analysis.passage import passage
from trainbridge.bridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.trains.fatigue_trains import NAMES, speed_kmh


def main() -> None:
    deck = Bridge(25.0, 15000.0, bending_stiffness=3.0e10, damping=0.01, modes=3)
    traffic = tuple(Traffic(n, 1.0, speed_kmh(n)) for n in NAMES)
    spec = FatigueSpec(traffic, 100.0, 0.08, 71.0)
    opts = AnalysisOptions(position=0.5)
    passage(deck, "fatigue-1", 200 / 3.6, "moving-loads", opts)  # warm-up
    fatigue(deck, FatigueSpec(traffic[:1], 100.0, 0.08, 71.0), "moving-loads", opts)

    t0, c0 = time.perf_counter(), time.process_time()
    for t in traffic:
        passage(deck, t.train, t.speed_kmh / 3.6, "moving-loads", opts)
    plain, plain_cpu = time.perf_counter() - t0, time.process_time() - c0

    t0, c0 = time.perf_counter(), time.process_time()
    res = fatigue(deck, spec, "moving-loads", opts)
    whole, whole_cpu = time.perf_counter() - t0, time.process_time() - c0

    n = len(traffic)
    print(f"deck 25 m, n0 = {deck.first_frequency:.3f} Hz, 3 modes; {n} train types once")
    print(f"plain moving-load passage: {1e3 * plain / n:8.1f} ms per passage wall, "
          f"{1e3 * plain_cpu / n:8.1f} ms CPU")
    print(f"fatigue verification:      {1e3 * whole / n:8.1f} ms per passage wall, "
          f"{1e3 * whole_cpu / n:8.1f} ms CPU; ratio {whole / plain:.2f} wall, {whole_cpu / plain_cpu:.2f} CPU")
    print(f"damage over 100 years at 1 train/day of each type: {res.damage:.4e}; "
          f"static route {res.lambda_method['damage']:.4e}; governing {res.governing_train}")
    for t in res.trains:
        print(f"  {t.name:<10} {t.speed_kmh:5.0f} km/h  max range {t.max_stress_range:7.2f} N/mm2  "
              f"damage/passage {t.damage_per_passage:.3e}  static {t.static_damage_per_passage:.3e}")


if __name__ == "__main__":
    main()
