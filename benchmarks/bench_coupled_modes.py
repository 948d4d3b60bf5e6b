"""Cost in modes of the coupled solver (SIM, DIM) and accuracy of its exact modal step (issue 10).

Cost: one passage (``sweep_rows``, one speed, 300 km/h), best of 5 interleaved repeats, of
HSLM-A1 as a SIM (the quarter-car train of ``bench_interaction``) and of the Eurostar DIM on the
paper's Fig. 1 deck (L 25 m, 22 t/m, n0 6 Hz, zeta 1 %) with 1, 3 and 6 modes: the default (exact
modal step) and the Newmark bridge step (the previous default), in one process.

Accuracy: every row of a small envelope (trains x speeds x decks) with the default step against
the Newmark bridge step at 1/8 of its default step (an independent integrator, converged to about
1e-5 there), and the exact step at h/2, h/4 against the same reference (convergence).
Decks: the Fig. 1 span with 1, 3, 6 modes and a two-span continuous deck 2 x 20 m (15 t/m,
EI 3e10 N m^2, 3 exact modes, read at the middle of the first span).

Run: ``python benchmarks/bench_coupled_modes.py [--quick]`` (a few minutes; --quick: cost only).
"""

from __future__ import annotations

import argparse
import math
import time

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import coupled
from trainbridge.structures import ContinuousBeam
from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim
from trainbridge.trains.library import hslm_a
from trainbridge.trains.sim import sim_train

FIG1 = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)
SPEEDS_KMH = (250.0, 300.0, 360.0, 406.0, 415.0, 489.0)
KEYS = ("max_acceleration", "max_displacement", "min_contact_force_ratio", "max_contact_force_ratio")


def hslm_a1_sim():
    a1 = hslm_a(1)
    return sim_train("hslm-a1", a1.positions, a1.loads, 1900.0, 1450.0, 2.0e6, 1.2e4)


def cost_in_modes(repeats=5):
    """ms per passage, best of ``repeats`` interleaved: {(train, modes, path): ms}."""
    trains = {"HSLM-A1 SIM": hslm_a1_sim(), "Eurostar DIM": eurostar_dim()}
    cases = [(t, m, ex) for t in trains for m in (1, 3, 6) for ex in (True, False)]
    v = 300 / 3.6
    for t, m, ex in cases:  # compile / load the numba cache
        coupled._sweep_rows(FIG1.replace(modes=m), trains[t], [v], exact=ex)
    best = {c: math.inf for c in cases}
    for _ in range(repeats):
        for t, m, ex in cases:
            t0 = time.perf_counter()
            coupled._sweep_rows(FIG1.replace(modes=m), trains[t], [v], exact=ex)
            best[(t, m, ex)] = min(best[(t, m, ex)], time.perf_counter() - t0)
    return {c: b * 1e3 for c, b in best.items()}


def _err(row, ref, key):
    if "ratio" in key:
        return row[key] - ref[key]
    return row[key] / ref[key] - 1.0


def accuracy():
    """Largest and smallest error of every row field over the envelope, per deck; default step and h/2, h/4."""
    two_span = ContinuousBeam([20.0, 20.0], 15000.0, 3.0e10, damping=0.02, modes=3)
    decks = {"Fig. 1, 1 mode": (FIG1, 0.5), "Fig. 1, 3 modes": (FIG1.replace(modes=3), 0.5),
             "Fig. 1, 6 modes": (FIG1.replace(modes=6), 0.5), "two-span 2x20 m, 3 modes": (two_span, 0.25)}
    trains = {"HSLM-A1 SIM": hslm_a1_sim(), "Eurostar SIM": eurostar_sim(), "Eurostar DIM": eurostar_dim()}
    out = {}
    for dname, (deck, pos) in decks.items():
        errs = {f: {k: [] for k in KEYS} for f in (1, 2, 4)}
        newmark = {k: [] for k in KEYS}
        for veh in trains.values():
            for kmh in SPEEDS_KMH:
                v = kmh / 3.6
                h_n = coupled.default_time_step(deck, veh, v, exact=False)
                ref = coupled._sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h_n / 8, position=pos),
                                          exact=False)[0]
                old = coupled._sweep_rows(deck, veh, [v], AnalysisOptions(position=pos), exact=False)[0]
                h = coupled.default_time_step(deck, veh, v)
                for f in (1, 2, 4):
                    row = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h / f, position=pos))[0]
                    for k in KEYS:
                        errs[f][k].append(_err(row, ref, k))
                for k in KEYS:
                    newmark[k].append(_err(old, ref, k))
        out[dname] = (errs, newmark)
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    cost = cost_in_modes()
    print("cost per passage [ms], 300 km/h (exact modal step | Newmark bridge step)")
    for t in ("HSLM-A1 SIM", "Eurostar DIM"):
        one = cost[(t, 1, True)]
        for m in (1, 3, 6):
            print(f"  {t}, {m} modes: {cost[(t, m, True)]:.3g} ({cost[(t, m, True)] / one:.2f}x 1 mode) | "
                  f"{cost[(t, m, False)]:.3g} ({cost[(t, m, False)] / cost[(t, 1, False)]:.2f}x)")
    if args.quick:
        return
    print("errors against the Newmark bridge step at h/8 (relative for maxima, absolute for F/P): min..max")
    for dname, (errs, newmark) in accuracy().items():
        print(f"== {dname}")
        for k in KEYS:
            parts = [f"h/{f}: {min(errs[f][k]):+.2e}..{max(errs[f][k]):+.2e}" for f in (1, 2, 4)]
            parts.append(f"Newmark default: {min(newmark[k]):+.2e}..{max(newmark[k]):+.2e}")
            print(f"  {k}: " + "; ".join(parts))


if __name__ == "__main__":
    main()
