"""Benchmark: two trains at once (``[train.second]``), exact maxima against sampled ones.

Cases (travelling loads, the rows of ``trainbridge run``):

* ``torsion``: the 25 m deck of docs/torsion.md (22 t/m, n0 6 Hz, 3 bending + 2 torsion modes,
  GJ 1.46e10 N m^2, Ip 112 500 kg m, zeta 2 %), HSLM-A3 on the track e = +2.2 m and HSLM-A5
  crossing it on e = -2.2 m (offset 12 m), read at midspan on the other track, with the twist;
* ``three-span``: a continuous deck 20 + 25 + 20 m (15 t/m, EI 3e10 N m^2, zeta 1 %, 4 modes),
  HSLM-A1 and HSLM-A4 crossing (offset 0), read at 0.25, 0.5 and 0.75 of the length.

Per case, the speeds of ``--kmh`` (default 150-400 every 10 km/h) swept in the same process,
alternately, ``--repeats`` times, by

* ``one train``: the one-train solver (``moving_loads.sweep_rows``) for the first train alone on
  its track: the baseline of the ratios;
* ``sampled N``: the summed histories at ``N`` samples per period of the fastest component and
  their largest samples (the rows of before, N = 100);
* ``exact N``: the summed histories at ``N`` samples per period and the exact maxima between the
  samples (``two_trains.sweep_rows``).

CPU time per passage (``time.process_time``, mean over the repeats; run it with
``NUMBA_NUM_THREADS=1``) and its ratio against one train; the
accuracy as the relative difference to a reference over all speeds (most negative, most
positive): on the sine deck the closed form of the tests (``tests/_two_trains_closed_form.py``,
sampled in levels to 20 000 per period near the peaks, at most 1.2e-8 low) for every
``--every``-th speed; on the three-span deck the exact rows at the densest grid of ``--spp``.

``--random N`` instead: N random crossings (span 10-40 m, n0 3-12 Hz, zeta 0, 0.5 or 2 %, 1-3
bending modes and half the time 1-2 torsion modes, two HSLM-A trains, either direction, speeds
100-420 km/h, offsets within 50 m, 10 or 20 samples per period) against the closed form.

Usage: ``python benchmarks/bench_two_trains.py [--case torsion three-span] [--spp 10 25 100]``
or ``python benchmarks/bench_two_trains.py --random 24``
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import moving_loads as ml
from trainbridge.solvers import two_trains as tt
from trainbridge.solvers.shapes import output_matrix, twist_rows
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck, twist_matrix
from trainbridge.trains.library import axle_train

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests"))
from _two_trains_closed_form import closed_form_maxima  # noqa: E402 (the tests' reference)

KEYS = ("max_displacement", "max_acceleration", "max_twist")


def case(name):
    """``(structure, first, second, options, closed form?)``."""
    if name == "torsion":
        b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.02, modes=3)
        line = TorsionalDeck(b, 1.46e10, 112500.0, 2, torsion_damping=0.02).on_line(2.2)
        second = tt.SecondTrain(axle_train("hslm-a5"), -2.2, "opposite", 12.0)
        return line, axle_train("hslm-a3"), second, AnalysisOptions(output_eccentricity=-2.2), True
    beam = ContinuousBeam(spans=(20.0, 25.0, 20.0), mass_per_length=15000.0, bending_stiffness=3.0e10,
                          damping=0.01, modes=4)
    second = tt.SecondTrain(axle_train("hslm-a4"), 0.0, "opposite", 0.0)
    return beam, axle_train("hslm-a1"), second, AnalysisOptions(positions=(0.25, 0.5, 0.75)), False


def sampled(structure, first, second, speed, options, spp):
    """The rows of before: the largest samples of the summed histories."""
    h = tt.history(structure, first, second, speed, spp)
    phi = output_matrix(structure, options)
    out = {"max_displacement": float(np.abs(h.q @ phi.T).max()),
           "max_acceleration": float(np.abs(h.qddot @ phi.T).max())}
    tw = twist_rows(structure)
    if tw.shape[0]:
        out["max_twist"] = float(np.abs(h.q @ tw.T).max())
    return out


def timed(f):
    t0 = time.process_time()
    r = f()
    return time.process_time() - t0, r


def run(name, kmh, spps, every, repeats):
    structure, first, second, opts, closed = case(name)
    v = np.asarray(kmh, float) / 3.6
    methods = [("one train", lambda v: ml.sweep_rows(structure, first, v, opts))]
    methods += [("sampled 100", lambda v: [sampled(structure, first, second, float(s), opts, 100) for s in v])]
    methods += [(f"exact {n}", lambda v, n=n: tt.sweep_rows(structure, first, second, v, opts, None, n))
                for n in spps]
    for _, f in methods:  # compile and warm up
        f(v[:1])
    cpu = {m: 0.0 for m, _ in methods}
    rows = {}
    for _ in range(repeats):  # every method sweeps all speeds, in turn
        for m, f in methods:
            dt, rows[m] = timed(lambda f=f: f(v))
            cpu[m] += dt / repeats
    refs = {}
    if closed:
        tw = twist_matrix(structure)
        for j in range(0, v.size, every):
            ref = closed_form_maxima(structure, first, second, float(v[j]), output_matrix(structure, opts),
                                     tw if tw.shape[0] else None)
            refs[j] = dict(zip(KEYS, (r[0] for r in ref)))
    else:
        refs = {j: rows[f"exact {max(spps)}"][j] for j in range(v.size)}
    print(f"\n{name}: {v.size} speeds {kmh[0]:g}-{kmh[-1]:g} km/h; reference "
          + ("closed form" if closed else f"exact {max(spps)}") + f" at {len(refs)} speeds; "
          f"load {os.getloadavg()[0]:.2f}")
    keys = [k for k in KEYS if k in rows["one train"][0] or k in rows[f"exact {max(spps)}"][0]]
    print("| method | ms per passage | x one train | " + " | ".join(keys) + " |")
    print("|---|---:|---:|" + "---|" * len(keys))
    base = cpu["one train"]
    for m, _ in methods:
        errs = []
        for k in keys:
            if m == "one train":
                errs.append("-")
                continue
            e = [rows[m][j][k] / ref[k] - 1.0 for j, ref in refs.items()]
            errs.append(f"{min(e):+.1e} / {max(e):+.1e}")
        print(f"| {m} | {1e3 * cpu[m] / v.size:.1f} | {cpu[m] / base:.2f} | " + " | ".join(errs) + " |")


def random_cases(count, seed=7):
    """Rows of random crossings against the closed form (module docstring)."""
    rng = np.random.default_rng(seed)
    worst = 0.0
    for j in range(count):
        zeta = float(rng.choice([0.0, 0.005, 0.02]))
        b = Bridge(span=rng.uniform(10, 40), mass_per_length=15000.0, frequency=rng.uniform(3, 12),
                   damping=zeta, modes=int(rng.integers(1, 4)))
        tors = rng.random() < 0.5
        s = (TorsionalDeck(b, 1.46e10, 112500.0, int(rng.integers(1, 3)), torsion_damping=zeta).on_line(2.2)
             if tors else b)
        t1, t2 = (axle_train(f"hslm-a{rng.integers(1, 11)}") for _ in range(2))
        direction, V = str(rng.choice(["same", "opposite"])), rng.uniform(100, 420) / 3.6
        v2 = None if rng.random() < 0.5 else rng.uniform(100, 420) / 3.6
        if direction == "same" and v2 is None:
            v2 = 0.9 * V  # the same speed and direction would take the one-train solver
        sec = tt.SecondTrain(t2, -2.2 if tors else 0.0, direction, rng.uniform(-50, 50), v2)
        opts = AnalysisOptions(positions=(0.25, 0.5), output_eccentricity=-2.2 if tors else None)
        spp = int(rng.choice([10, 20]))
        m = tt.maxima(tt.history(s, t1, sec, V, spp), opts)
        tw = twist_matrix(s)
        ref = closed_form_maxima(s, t1, sec, V, output_matrix(s, opts), tw if tw.shape[0] else None)
        err = {k: m[k] / r[0] - 1.0 for k, r in zip(KEYS, ref)}
        worst = max(worst, max(abs(e) for e in err.values()))
        print(f"{j:3d} {t1.name} x {t2.name} {direction:8s} {3.6 * V:5.0f} km/h spp {spp:3d} "
              + " ".join(f"{k[4:]} {e:+.1e}" for k, e in err.items()))
    print(f"largest |relative error| over {count} cases: {worst:.1e}; load {os.getloadavg()[0]:.2f}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", nargs="+", default=["torsion", "three-span"], choices=["torsion", "three-span"])
    p.add_argument("--spp", nargs="+", type=int, default=[10, 25, 100])
    p.add_argument("--kmh", nargs="+", type=float, default=list(np.arange(150.0, 401.0, 10.0)))
    p.add_argument("--every", type=int, default=5, help="closed-form reference every this many speeds")
    p.add_argument("--repeats", type=int, default=3, help="sweeps per method, alternated")
    p.add_argument("--random", type=int, default=0, help="only this many random cases against the closed form")
    a = p.parse_args(argv)
    if a.random:
        random_cases(a.random)
        return
    for name in a.case:
        run(name, a.kmh, a.spp, a.every, a.repeats)


if __name__ == "__main__":
    main()
