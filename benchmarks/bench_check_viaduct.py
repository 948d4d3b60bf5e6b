"""Benchmark: the whole Eurocode check of an eight-span 24 m viaduct against one HSLM-A envelope.

Run once (the machine is shared):  python benchmarks/bench_check_viaduct.py [STEP_KMH]

The viaduct: 8 x 24 m continuous deck, 15 000 kg/m, EI 3.2e10 N m2, damping 1 %: its 16 modes
below 30 Hz (3.98 to 24.4 Hz, all the check keeps: max(30 Hz, 1.5 n0, n3) = 30 Hz). Measured in
the same process, after a warm-up that compiles the kernels:

1. one HSLM-A envelope at one point (midspan of the first span): the ten trains at the check's
   speeds (40 m/s to 1.2 x 300 km/h every STEP_KMH, default 1), one sweep;
2. the whole check (no report): HSLM-A and three real trains (ice2, talgo350, eurostar), every
   midspan and quarter point (24 points, read in one passage per train and speed), the static
   crawls, LM71, the verdicts.

Prints both times and their ratio (the check's target: at most about 3).

Measured (2026-12-23, two cores shared by about eight jobs, step 1 km/h, 217 speeds):
one HSLM-A envelope at one point 2170 passages in 43.7 s (20.2 ms a passage); the whole check
2821 passages at 24 points in 217.2 s (77.0 ms a passage): ratio 4.97. Before reading every point
in one passage and placing LM71 at once the same run took 9.7x with every point in one passage
but LM71 placed one at a time (651 s); one sweep per point (24 sweeps, as before) not measured. Of the
217 s: about 19 s the static crawls of the 13 trains at the 24 points, 5 s LM71, the rest the
passages, each reading 24 deflection and acceleration rows and 24 ratio rows (about 3.3x the
cost of one row on the general path).

Re-measured (2026-12-24, load 5.5-5.8 on 2 cores, step 1 km/h) after the static influence line read
by reciprocity (one beam solution per reading point), LM71's distributed load integrated at once,
and the rows of the general kernel reading only the derivatives their maxima use: one envelope
2170 passages in 14.8 s (6.8 ms a passage); the whole check 2821 passages at 24 points in 42.5 s
(15.1 ms a passage): ratio 2.87.
"""

from __future__ import annotations

import sys
import time


def main(step_kmh: float = 1.0) -> None:
    from trainbridge.analysis.check import check
    from trainbridge.analysis.sweep import sweep
    from trainbridge.codes.en1991_2 import check_speeds
    from trainbridge.options import AnalysisOptions
    from trainbridge.structures import ContinuousBeam

    deck = ContinuousBeam(spans=[24.0] * 8, mass_per_length=15000.0, bending_stiffness=3.2e10,
                          damping=0.01, modes=16)
    kw = dict(bridge=deck, line_speed=300 / 3.6, deck="prestressed-concrete", track="ballasted",
              damping=0.01, history=False)
    speeds = check_speeds(300 / 3.6, step_kmh)
    one = AnalysisOptions(position=12.0 / deck.length)
    # warm-up: compile (or load) every kernel both paths use
    sweep(deck, "hslm-a1", speeds[:2], options=one, progress=False)
    check(**kw, speed_step_kmh=100.0, real_trains=["ice2"])

    t = time.perf_counter()
    env = sweep(deck, "hslm-a", speeds, options=one, progress=False)
    t_env = time.perf_counter() - t
    t = time.perf_counter()
    r = check(**kw, speed_step_kmh=step_kmh, real_trains=["ice2", "talgo350", "eurostar"])
    t_check = time.perf_counter() - t
    print(f"modes {r.modes} ({r.bridge.frequencies[0]:.3g}-{r.bridge.frequencies[-1]:.3g} Hz), "
          f"{speeds.size} speeds every {step_kmh:g} km/h")
    print(f"HSLM-A envelope at one point: {len(env.rows)} passages, {t_env:.1f} s "
          f"({1e3 * t_env / len(env.rows):.1f} ms a passage), max a {max(env.max_acceleration.ravel()):.4g} m/s2")
    print(f"whole check: {len(r.rows)} passages at {len(r.info['positions'])} points, {t_check:.1f} s "
          f"({1e3 * t_check / len(r.rows):.1f} ms a passage), max a {r.max_acceleration:.4g} m/s2 "
          f"by {r.governing_train} at x = {r.info['governing_position']:.4g} m")
    print(f"ratio whole check / one envelope at one point: {t_check / t_env:.2f}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1.0)
