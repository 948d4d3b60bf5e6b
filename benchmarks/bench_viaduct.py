"""Benchmark: long viaducts on the general path (travelling loads, exact modes of a continuous deck).

Deck: equal spans of 24 m, continuous over pinned supports, m 15 000 kg/m, EI 3.0e10 N m^2,
zeta 1 % (n0 3.86 Hz on eight spans), every mode below 30 Hz kept (8, 16 and 24 modes on 4, 8
and 12 spans: the deck's modes come in bands of one mode per span, the third band starts at
34.7 Hz). The HSLM-A envelope (10 trains, 100-420 km/h every 1 km/h) read at the midspan of the
first span. Every number of one table is measured in the same process:

* cost: CPU time per passage on one thread (``time.process_time``), the whole envelope, of the
  library and of the kernels of an older commit (``--before``, compiled from git without cache),
  with the work the physics asks for: ``mode-samples``, the sum over the modes of
  ``spp n_i t_end`` (6 samples per period of each mode over the passage; the mean per passage);
* accuracy and speed against scipy: ``solve_ivp`` (DOP853, rtol 1e-10, atol 1e-16) on the same
  modal equations ``q_i'' + 2 zeta_i w_i q_i' + w_i^2 q_i = sum_k P_k phi_i(V t - d_k) / M_i``
  (the deck's exact shapes, restarted at every axle crossing of every support, where the
  forcing has kinks), on a sample of passages (``--pairs`` drawn at random plus the passages of
  the envelope's two maxima); maxima read from its dense output every ``1 / (16 n_max)`` and
  every 20 us around every sample within 3 % of the largest and at every event there (the scan
  loses at most 1.9 %). The time of ``solve_ivp`` is the integration only;
* several reading points in the same passages (what the check of a viaduct reads): the envelope
  over every midspan, and over every midspan and quarter point, against one point.

Usage: ``python benchmarks/bench_viaduct.py [--pairs 4] [--spans 4 8 12] [--before COMMIT ...]``
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from trainbridge.solvers import moving_loads as ml
from trainbridge.structures import ContinuousBeam
from trainbridge.trains.library import hslm_a

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench_moving_loads import _kernels_from_git, general_kernel_sweep  # noqa: E402 (found through the sys.path line above)

SPAN = 24.0
MASS = 15000.0
STIFFNESS = 3.0e10
DAMPING = 0.01
F_CUT = 30.0
SPP = 6


def viaduct(n_spans: int) -> ContinuousBeam:
    """The deck of ``n_spans`` spans with every mode below :data:`F_CUT`."""
    probe = ContinuousBeam(spans=[SPAN] * n_spans, mass_per_length=MASS,
                           bending_stiffness=STIFFNESS, damping=DAMPING, modes=3 * n_spans)
    modes = int(np.sum(probe.frequencies < F_CUT))
    return ContinuousBeam(spans=[SPAN] * n_spans, mass_per_length=MASS,
                          bending_stiffness=STIFFNESS, damping=DAMPING, modes=modes)


def sweep_with(kernels, deck, train, speeds, x_out):
    """Passage maxima ``(n_speeds, 5)`` over the points ``x_out`` [m] (one or several) of the general
    path run by ``kernels`` on one thread (the library's own arguments: ``sweep_outputs`` without
    its dispatch)."""
    rows = deck.shapes(np.atleast_1d(np.asarray(x_out, float)))
    keep = ml._active(rows)
    table = ml.shape_table(deck, keep)
    omegas = np.ascontiguousarray(np.asarray(deck.omegas, float)[keep])
    out = np.zeros((speeds.size, 5))
    general_kernel_sweep(
        kernels, np.ascontiguousarray(speeds, float), np.ascontiguousarray(train.positions, float),
        np.ascontiguousarray(train.loads, float), omegas,
        np.ascontiguousarray(np.asarray(deck.dampings, float)[keep]),
        np.ascontiguousarray(rows[:, keep]), rows.shape[0], *table.arrays(), 2.0 / deck.first_frequency,
        table.mode_steps, float(omegas.max() / (2 * math.pi)), SPP, out)
    return out


def mode_samples(deck, train, speed) -> float:
    """The samples the modes' frequencies ask for over one passage: ``sum_i spp n_i t_end``."""
    return float(SPP * np.sum(deck.frequencies) * ml.analysis_duration(deck, train, speed))


def ivp_passage(deck, train, V, x_out, rtol=1e-10):
    """``(max |w|, max |w''|, seconds of integration)`` of one passage by DOP853 (module docstring)."""
    L = deck.length
    w, z = deck.omegas, deck.dampings
    m = np.asarray(deck.modal_masses, float)
    d = np.asarray(train.positions, float)
    P = np.asarray(train.loads, float)
    M = deck.modes
    phi = deck.shapes(np.array([x_out]))[0]
    t_end = ml.analysis_duration(deck, train, V)
    sup = np.unique(np.concatenate([[0.0, L], np.asarray(deck.support_positions, float)]))
    ev = (d[:, None] + sup[None, :]).ravel() / V
    events = np.unique(np.concatenate([[0.0, t_end], ev[(ev > 0.0) & (ev < t_end)]]))

    def force(t):
        t = np.atleast_1d(t)
        x = V * t[:, None] - d[None, :]
        on = (x >= 0.0) & (x <= L)
        shapes = deck.shapes(np.where(on, x, 0.0).ravel()).reshape(t.size, d.size, M)
        return np.einsum("tk,tki->ti", np.where(on, P, 0.0), shapes) / m

    def rhs(t, y):
        q, qd = y[:M], y[M:]
        return np.concatenate([qd, force(t)[0] - 2 * z * w * qd - w**2 * q])

    y = np.zeros(2 * M)
    pieces = []
    t0 = time.process_time()
    for a, b in itertools.pairwise(events):
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=1e-16, dense_output=True)
        pieces.append((a, b, sol.sol))
        y = sol.y[:, -1]
    t_ivp = time.process_time() - t0

    def outputs(ts):
        """``|w|``, ``|w''|`` at the sorted times ``ts``, each read on the piece holding it."""
        wv = np.empty(ts.size)
        av = np.empty(ts.size)
        for a, b, s in pieces:
            sel = (ts >= a) & (ts <= b)
            if not sel.any():
                continue
            Y = s(ts[sel])
            q, qd = Y[:M].T, Y[M:].T
            acc = force(ts[sel]) - 2 * z * w * qd - w**2 * q
            wv[sel] = np.abs(q @ phi)
            av[sel] = np.abs(acc @ phi)
        return wv, av

    step = 1.0 / (16 * deck.frequencies.max())
    tc = np.linspace(0.0, t_end, math.ceil(t_end / step) + 1)
    coarse = outputs(tc)
    best = []
    for kind, yk in enumerate(coarse):
        near = np.flatnonzero(yk >= 0.97 * yk.max())
        fine = []
        for p in near:
            lo, hi = tc[max(p - 1, 0)], tc[min(p + 1, tc.size - 1)]
            fine.append(np.arange(lo, hi, 20e-6))
            fine.append(events[(events >= lo) & (events <= hi)])
        ts = np.unique(np.concatenate(fine))
        best.append(max(outputs(ts)[kind].max(), yk.max()))
    return best[0], best[1], t_ivp


def envelope(run, trains, speeds):
    """``(maxima (trains, speeds, 5), CPU seconds per passage)`` of ``run(train, speeds)``."""
    t0 = time.process_time()
    out = np.array([run(tr, speeds) for tr in trains])
    return out, (time.process_time() - t0) / (len(trains) * speeds.size)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=4)
    ap.add_argument("--spans", type=int, nargs="+", default=[4, 8, 12])
    ap.add_argument("--before", nargs="*", default=[], help="commits whose general kernels to time too")
    ap.add_argument("--every", type=float, default=1.0)
    args = ap.parse_args()
    import numba

    numba.set_num_threads(1)
    k_now = ml._get_general_kernels()
    trains = [hslm_a(n) for n in range(1, 11)]
    speeds = np.arange(100.0, 420.0 + 1e-9, args.every) / 3.6
    x_out = 0.5 * SPAN
    runs = {"library": lambda deck: (lambda tr, v: sweep_with(k_now, deck, tr, v, x_out))}
    for commit in args.before:
        k_old = _kernels_from_git(commit, "_general_load_kernels", cache=False)
        if k_old is not None:
            runs[f"kernels of {commit}"] = (
                lambda deck, k=k_old: (lambda tr, v: sweep_with(k, deck, tr, v, x_out)))
    warm = viaduct(2)
    for make in runs.values():
        make(warm)(trains[0], speeds[:2])  # compile / load the cache
    print(f"## cost in spans (one thread, CPU time per passage, HSLM-A x {speeds.size} speeds, "
          f"midspan of span 1)")
    names = list(runs)
    print("| spans | modes < 30 Hz | n_max [Hz] | mode-samples per passage | "
          + " | ".join(f"{n} [ms]" for n in names)
          + " | library per mode-sample [ns] | library / first row | "
        + " | ".join(f"library / {n}" for n in names[1:])
        + (" | max rel. diff to the others |" if len(names) > 1 else " |"))
    print("|" + "---|" * (6 + 2 * len(names) - 1 + (len(names) > 1)))
    base = None
    kept = {}
    for n_spans in args.spans:
        deck = viaduct(n_spans)
        ms = np.mean([mode_samples(deck, tr, v) for tr in trains for v in speeds])
        res = {name: envelope(make(deck), trains, speeds) for name, make in runs.items()}
        t_lib = res["library"][1]
        base = base or t_lib
        diff = max((float(np.max(np.abs(res["library"][0][..., :2] / res[n][0][..., :2] - 1.0)))
                    for n in names[1:]), default=math.nan)
        print(f"| {n_spans} | {deck.modes} | {deck.frequencies.max():.2f} | {ms:.0f} | "
              + " | ".join(f"{1e3 * res[n][1]:.2f}" for n in names)
              + f" | {1e9 * t_lib / ms:.1f} | {t_lib / base:.2f} | "
              + " | ".join(f"{t_lib / res[n][1]:.3f}" for n in names[1:])
              + (f" | {diff:.1e} |" if len(names) > 1 else " |"))
        sys.stdout.flush()
        kept[n_spans] = (deck, res["library"])
    n_ref = 8 if 8 in kept else args.spans[0]
    deck = kept[n_ref][0]
    print(f"\n## {n_ref} spans, several reading points in the same passages (one thread, CPU time per "
          "passage)")
    print("| reading points | rows | library [ms] | / one point | max of the envelope over them, "
          "acceleration [m/s2] |")
    print("|---|---|---|---|---|")
    quarter = np.concatenate([SPAN * (j + np.array([0.25, 0.5, 0.75])) for j in range(n_ref)])
    t_one = None
    for label, xs in (("midspan of span 1", [x_out]),
                      ("every midspan", SPAN * (np.arange(n_ref) + 0.5)),
                      ("every midspan and quarter point", quarter)):
        res, t = envelope(lambda tr, v, xs=xs: sweep_with(k_now, deck, tr, v, xs), trains, speeds)
        t_one = t_one or t
        print(f"| {label} | {len(xs)} | {1e3 * t:.2f} | {t / t_one:.2f} | {res[..., 1].max():.3f} |")
        sys.stdout.flush()
    deck, (lib, t_lib) = kept[n_ref]
    print(f"\n## {n_ref} spans against solve_ivp (DOP853, rtol 1e-10) on the same modal equations")
    rng = np.random.default_rng(7)
    picks = {tuple(np.unravel_index(np.argmax(lib[..., k]), lib.shape[:2])) for k in (0, 1)}
    while len(picks) < args.pairs + 2:
        picks.add((int(rng.integers(len(trains))), int(rng.integers(speeds.size))))
    print("| train | km/h | max |w| rel. diff | max |w''| rel. diff | solve_ivp [s] |")
    print("|---|---|---|---|---|")
    worst = 0.0
    t_ivp = 0.0
    for it, iv in sorted(picks):
        wm, am, t = ivp_passage(deck, trains[it], speeds[iv], x_out)
        t_ivp += t
        e = (lib[it, iv, 0] / wm - 1.0, lib[it, iv, 1] / am - 1.0)
        worst = max(worst, abs(e[0]), abs(e[1]))
        print(f"| HSLM-A{it + 1} | {3.6 * speeds[iv]:.0f} | {e[0]:+.2e} | {e[1]:+.2e} | {t:.2f} |")
        sys.stdout.flush()
    per = t_ivp / len(picks)
    print(f"\nsolve_ivp {per:.2f} s per passage, library {1e3 * t_lib:.2f} ms per passage: "
          f"{per / t_lib:.0f}x; largest relative difference of the maxima {100 * worst:.4f} %")


if __name__ == "__main__":
    main()
