"""Benchmark: travelling loads on any structure, accuracy of the maxima, threads, cost in modes.

Bridge of the paper's Fig. 1 (L 25 m, m 22 000 kg/m, n0 6 Hz, zeta 1 %), the ten HSLM-A
trains, 100-420 km/h. Every ratio is measured in the same process:

* accuracy: max |w| and |w''| at midspan of the sine fast path, of the general path (the same
  sines given as plain numpy functions, ``sine_span`` None) and of the previous fast path
  (commit 720383b, read from git) against the closed form sampled every 20 us around every
  candidate peak of a 16-per-period scan and at the axle events there, over whole envelopes
  (``--every 1``) for 1, 3, 10 modes;
* cost in modes: CPU time per passage of the sine path, of the one-pass exact-maxima kernel
  (6f512ae) and of the previous path for 1, 3, 10, 25 modes, and of the general path before its
  coarse grid (c571fce);
* torsion: the deck twist's cost (2 bending + 2 torsion modes against four bending modes, and
  four bending modes read at 5 more points), against the kernel before the lazy twist rows (7f0d435);
* threads: wall time of 25- and 321-speed sweeps on one thread, on all threads, and as chosen;
* any structure: a two-span deck (2 x 15 m, exact Euler-Bernoulli modes, 4 modes) against
  scipy ``solve_ivp`` (DOP853, rtol 1e-11) on the same modal equations: time and maxima.

Usage: ``python benchmarks/bench_moving_loads.py [--every 1] [--modes 1 3 10] [--skip-accuracy] [--reference-dir DIR]``
(``--before-after COMMIT``: only the library's kernels against those of ``COMMIT``, time and maxima).
"""

from __future__ import annotations

import argparse
import importlib.util
import inspect
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from trainbridge import Bridge
from trainbridge.solvers import moving_loads as ml
from trainbridge.trains.library import hslm_a

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests"))
from _modal_reference import modal_ivp  # noqa: E402
from test_moving_loads_general import SineShapes, TwoSpans  # noqa: E402

OLD_COMMIT = "720383b"
"""The fast path the issue measured (maxima read on the grid, biased low)."""
OLD_GENERAL_COMMIT = "c571fce"
"""The general path before its coarse grid (every sample on the highest mode's grid)."""
PREVIOUS_GENERAL_COMMIT = "7f0d435"
"""The general path with cubic Hermite forcing on the highest mode's wavenumber (before the quintic forcing)."""
ONE_PASS_COMMIT = "6f512ae"
"""The exact-maxima kernel read in one pass (candidates within a margin of the estimates)."""
BEFORE_NEST_COMMIT = "7f0d435"
"""The two-pass sine kernel before the lazy twist rows and the nested refinement."""


SINE_KERNELS = {"_sine_load_kernels": "_moving_loads_kernels"}
"""Kernel modules under their names before a rename (tried when the new name is not in a commit)."""


def _git_source(commit, name):
    """``solvers/<name>.py`` at ``commit`` (its name before a rename if needed), or None."""
    for n in (name, SINE_KERNELS.get(name)):
        if n is None:
            continue
        try:
            return subprocess.run(
                ["git", "-C", HERE, "show", f"{commit}:src/trainbridge/solvers/{n}.py"],
                capture_output=True, check=True, text=True).stdout
        except (OSError, subprocess.CalledProcessError):
            continue
    return None


def _kernels_from_git(commit, name, cache=True):
    """The kernel module ``solvers/<name>.py`` of ``commit``, compiled from git with the modules it
    imports from ``solvers/`` at the same commit (a package of its own in a temporary folder; None
    when git or the commit is missing); ``cache=False`` compiles it without numba's on-disk cache."""
    import re

    src = _git_source(commit, name)
    if src is None:
        return None
    pkg = f"kernels_{commit}_{name.strip('_')}"
    folder = os.path.join(tempfile.mkdtemp(), pkg)
    os.makedirs(folder)
    open(os.path.join(folder, "__init__.py"), "w").close()
    todo, done = [(name, src)], set()
    while todo:
        mod, text = todo.pop()
        done.add(mod)
        for dep in re.findall(r"^from \.(\w+) import", text, flags=re.M):
            if dep not in done:
                dep_src = _git_source(commit, dep)
                if dep_src is not None:
                    todo.append((dep, dep_src))
        if not cache:
            text = text.replace("cache=True", "cache=False")
        with open(os.path.join(folder, f"{mod}.py"), "w") as fh:
            fh.write(text)
    sys.path.insert(0, os.path.dirname(folder))
    try:
        return importlib.import_module(f"{pkg}.{name}")
    finally:
        sys.path.pop(0)


def old_kernels(commit=OLD_COMMIT):
    """The sine kernels of ``commit``, compiled from git (None when unavailable)."""
    return _kernels_from_git(commit, "_sine_load_kernels")


def old_general_kernels(commit=OLD_GENERAL_COMMIT):
    """The general path at ``commit``, compiled from git (None when unavailable)."""
    return _kernels_from_git(commit, "_general_load_kernels", cache=False)


def general_kernel_sweep(kernels, speeds, positions, loads, omegas, zetas, R, n_out, *rest):
    """The general path's sweep on one thread with the arguments of ``general_sweep_serial``
    (``..., *table arrays, tail, mode_steps, f_free, spp, out``): that kernel in a commit that has
    it, else the train's table and one passage kernel per speed (as ``moving_loads`` calls them)."""
    if hasattr(kernels, "general_sweep_serial"):
        return kernels.general_sweep_serial(speeds, positions, loads, omegas, zetas, R, n_out, *rest)
    *arrays, tail, mode_steps, _f_free, spp, out = rest
    tr = kernels.train_table(positions, loads, *arrays)
    extent = positions[-1] + arrays[1][-1]  # the last axle's distance plus the structure's length
    for i, V in enumerate(speeds.tolist()):
        kernels.general_passage_maxima(V, omegas, zetas, R, n_out, *tr, extent / V + tail, mode_steps,
                                       spp, out[i])


def general_sweep_with(kernels, structure, train, speeds):
    """``sweep_maxima`` of the general path run by the kernel module ``kernels`` (max |w|, |w''|)."""
    rows = ml._output_shape(structure, None)[None, :]
    keep = ml._active(rows)
    table = ml.shape_table(structure, keep)
    arrays, step = table.arrays(), table.mode_steps
    old_sweep = getattr(kernels, "general_sweep_serial", None)
    if old_sweep is not None and "tab_ddphi" not in inspect.signature(old_sweep.py_func).parameters:
        # a kernel of cubic Hermite forcing: its own table (values and slopes, k dx = 0.02) and step
        saved, ml.TABLE_RESOLUTION = ml.TABLE_RESOLUTION, 0.02
        try:
            table = ml.shape_table(structure, keep)
        finally:
            ml.TABLE_RESOLUTION = saved
        arrays, step = table.arrays()[:7], (384.0 * ml.FORCING_TOLERANCE) ** 0.25 / table.wavenumber
    omegas = np.ascontiguousarray(np.asarray(structure.omegas, float)[keep])
    out = np.zeros((speeds.size, 5))
    general_kernel_sweep(
        kernels, np.ascontiguousarray(speeds, float), np.ascontiguousarray(train.positions, float),
        np.ascontiguousarray(train.loads, float), omegas,
        np.ascontiguousarray(np.asarray(structure.dampings, float)[keep]),
        np.ascontiguousarray(rows[:, keep]), 1, *arrays, 2.0 / structure.first_frequency,
        step, float(omegas.max() / (2 * math.pi)), 6, out)
    return out[:, 0], out[:, 1]


def old_sweep(old, bridge, train, speeds):
    v = np.ascontiguousarray(speeds, dtype=float)
    d, a = np.empty(v.size), np.empty(v.size)
    phi = np.ascontiguousarray(bridge.shapes(np.array([bridge.span / 2]))[0])
    old.sweep_maxima(v, np.ascontiguousarray(train.positions, float),
                     np.ascontiguousarray(train.loads, float), bridge.span, bridge.mass_per_length,
                     bridge.omegas, bridge.dampings, phi, 2.0 / bridge.first_frequency, 6, d, a)
    return d, a


def exact_maxima(b, train, V, dt=20e-6):
    """Closed form sampled every ``dt`` around each sample within 3 % of a 16-per-period scan's
    maximum (the scan loses at most 1 - cos(pi/16) = 1.9 %), and at every axle entry and exit
    in those windows (the jerk jumps there: a peak of the acceleration at an event is a kink,
    which a sampling every ``dt`` misses by up to its slope times ``dt / 2``)."""
    t_end = ml.analysis_duration(b, train, V)
    step = 1.0 / (16 * ml.highest_frequency(b, V))
    tc = np.linspace(0.0, t_end, int(math.ceil(t_end / step)) + 1)
    coarse = [np.abs(y) for y in ml.response(b, train, V, tc)]
    out = []
    for kind, y in enumerate(coarse):
        near = np.flatnonzero(y >= 0.97 * y.max())
        events = np.concatenate([train.positions / V, (train.positions + b.span) / V])
        times = np.unique(np.concatenate(
            [np.arange(tc[max(p - 1, 0)], tc[min(p + 1, tc.size - 1)], dt) for p in near]
            + [events[(events >= tc[max(p - 1, 0)]) & (events <= tc[min(p + 1, tc.size - 1)])]
               for p in near]))
        out.append(max(np.abs(ml.response(b, train, V, times)[kind]).max(), y.max()))
    return out


def fig1(modes):
    return Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=modes)


def stored_reference(args, modes, compute):
    """The envelope's reference maxima, read from ``--reference-dir`` when stored there (they do
    not depend on the kernels: one computation serves every version compared), else computed
    (and stored when the folder is given)."""
    folder = getattr(args, "reference_dir", None)
    if not folder:
        return compute()
    path = os.path.join(folder, f"reference_{modes}modes_every{args.every:g}kmh.npy")
    if os.path.exists(path):
        return np.load(path)
    ref = compute()
    os.makedirs(folder, exist_ok=True)
    np.save(path, ref)
    return ref


def accuracy(args, old, old_general=None):
    print("\n## accuracy of the maxima against the closed form sampled every 20 us around each peak")
    print(f"10 HSLM-A trains x 100-420 km/h every {args.every:g} km/h, midspan; relative error "
          "(got/exact - 1): most negative / most positive")
    print("| modes | path | passages | displacement | acceleration |")
    print("|---|---|---|---|---|")
    kmh = np.arange(100.0, 420.0 + 1e-9, args.every)
    v = kmh / 3.6
    for M in args.modes:
        b = fig1(M)
        g = SineShapes(b)
        ref = stored_reference(args, M, lambda: np.array(
            [[exact_maxima(b, hslm_a(n), V) for V in v] for n in range(1, 11)]))
        paths = {"sine fast path": lambda tr: ml.sweep_maxima(b, tr, v),
                 "general path (numpy sines)": lambda tr: ml.sweep_maxima(g, tr, v)}
        if old is not None:
            paths[f"previous fast path ({OLD_COMMIT})"] = lambda tr: old_sweep(old, b, tr, v)
        if old_general is not None:
            paths[f"previous general path ({OLD_GENERAL_COMMIT})"] = (
                lambda tr: general_sweep_with(old_general, g, tr, v))
        for name, run in paths.items():
            got = np.array([np.array(run(hslm_a(n))).T for n in range(1, 11)])
            err = got / ref - 1.0
            cells = [f"{100 * err[..., k].min():+.5f} % / {100 * err[..., k].max():+.5f} %" for k in (0, 1)]
            print(f"| {M} | {name} | {err[..., 0].size} | {cells[0]} | {cells[1]} |")
        sys.stdout.flush()


def cost_in_modes(old, one_pass, old_general=None, every=10.0, prev_general=None, before=None):
    import numba

    print("\n## cost in modes (one thread, CPU time per passage, best of 3 interleaved; 10 HSLM-A x "
          f"100-420 km/h every {every:g} km/h, midspan)")
    print(f"| modes | fine steps per passage (mean) | sine path | one-pass kernel ({ONE_PASS_COMMIT}) | "
          f"previous path ({OLD_COMMIT}) | general path | general path ({OLD_GENERAL_COMMIT}) | sine/one-pass | "
          "sine/previous | sine/(1 mode) | general/previous general | "
          f"general path ({PREVIOUS_GENERAL_COMMIT}) | general/{PREVIOUS_GENERAL_COMMIT} | general/(1 mode) | "
          f"{PREVIOUS_GENERAL_COMMIT}/(1 mode) | sine path ({BEFORE_NEST_COMMIT}) | "
          f"sine/({BEFORE_NEST_COMMIT}) | ({BEFORE_NEST_COMMIT})/(1 mode) | max rel. diff of the maxima |")
    print("|" + "---|" * 19)
    v = np.arange(100.0, 420.1, every) / 3.6
    trains = [hslm_a(n) for n in range(1, 11)]
    k = ml._get_kernels()
    available = numba.get_num_threads()
    numba.set_num_threads(1)
    base = math.nan
    base_g = (math.nan, math.nan)
    base_b = math.nan
    for M in (1, 3, 10, 25):
        b = fig1(M)
        g = SineShapes(b)
        phi = b.shapes(np.array([12.5]))[0]
        keep = ml._active(phi)
        nums = np.arange(1, M + 1, dtype=float)[keep]
        steps = np.mean([k.sine_steps(s, tr.positions.astype(float), 25.0, nums, b.omegas[keep],
                                      1 / 3, 6) for tr in trains for s in v])
        runs = {"new": lambda tr: ml.sweep_maxima(b, tr, v),
                "general": lambda tr: ml.sweep_maxima(g, tr, v)}
        if old is not None:
            runs["old"] = lambda tr: old_sweep(old, b, tr, v)
        if one_pass is not None:
            runs["one"] = lambda tr: kernel_sweep(one_pass, b, tr, v)
        if old_general is not None:
            runs["old general"] = lambda tr: general_sweep_with(old_general, g, tr, v)
        if prev_general is not None:
            runs["prev general"] = lambda tr: general_sweep_with(prev_general, g, tr, v)
        if before is not None:
            runs["before"] = lambda tr: kernel_sweep(before, b, tr, v)
        times = {}
        for name, run in runs.items():
            run(trains[0])  # compile / load the cache
        for _ in range(1 if M == 25 else 3):
            for name, run in runs.items():
                t0 = time.process_time()
                for tr in trains:
                    run(tr)
                t = (time.process_time() - t0) / (len(trains) * v.size)
                times[name] = min(times.get(name, math.inf), t)
        base = base if M > 1 else times["new"]
        pg = times.get("prev general", math.nan)
        base_g = base_g if M > 1 else (times["general"], pg)
        base_b = base_b if M > 1 else times.get("before", math.nan)
        diff = math.nan
        if before is not None:
            got = np.array([ml.sweep_maxima(b, tr, v) for tr in trains])
            ref = np.array([kernel_sweep(before, b, tr, v) for tr in trains])
            diff = float(np.max(np.abs(got / ref - 1.0)))
        tb = times.get("before", math.nan)
        o = times.get("old", math.nan)
        p = times.get("one", math.nan)
        og = times.get("old general", math.nan)
        print(f"| {M} | {steps:.0f} | {1e3 * times['new']:.3f} ms | {1e3 * p:.3f} ms | {1e3 * o:.3f} ms | "
              f"{1e3 * times['general']:.3f} ms | {1e3 * og:.3f} ms | {times['new'] / p:.2f} | "
              f"{times['new'] / o:.2f} | {times['new'] / base:.2f} | {times['general'] / og:.2f} | "
              f"{1e3 * pg:.3f} ms | {times['general'] / pg:.2f} | {times['general'] / base_g[0]:.2f} | "
              f"{pg / base_g[1]:.2f} | "
              f"{1e3 * tb:.3f} ms | {times['new'] / tb:.2f} | {tb / base_b:.2f} | {diff:.1e} |")
        sys.stdout.flush()
    numba.set_num_threads(available)


class _SineEntry:
    """A sine kernel module of an earlier commit seen through the entry ``sine_passages`` that
    ``moving_loads`` calls now (its serial sweep on the chunk of speeds)."""

    def __init__(self, mod):
        self._mod = mod

    def __getattr__(self, name):
        return getattr(self._mod, name)

    def sine_passages(self, speeds, first, stop, *args):
        *rest, out = args
        self._mod.sine_sweep_serial(speeds[first:stop], *rest, out[first:stop])


def _sine_entry(mod):
    return mod if hasattr(mod, "sine_passages") else _SineEntry(mod)


def kernel_sweep(mod, structure, train, speeds, rows=None, twist=None):
    """Passage maxima through the sine kernels of module ``mod`` (a version compiled from git)."""
    saved = ml._get_kernels
    ml._get_kernels = lambda: _sine_entry(mod)
    try:
        if rows is None:
            rows = structure.shapes(np.array([0.5 * structure.length]))
        out = ml.sweep_outputs(structure, train, speeds, rows, twist)
    finally:
        ml._get_kernels = saved
    return out[:, 0], out[:, 1]


def torsion(one_pass, before=None):
    """Cost of the deck twist: 2 bending + 2 torsion modes against four bending modes, and four
    bending modes read at 5 more points (what an extra output costs on a bending-only deck)."""
    import numba

    from trainbridge.io.case import parse_case
    from trainbridge.solvers.shapes import output_matrix, twist_rows
    from trainbridge.structures.torsion import twist_matrix

    print("\n## torsion (one thread, CPU time per passage, best of 3 interleaved; 10 HSLM-A x 100-420 km/h "
          "every 10 km/h; 25 m deck of docs/torsion.md, e = 2.2 m, read at midspan of the loaded track)")
    c = parse_case({"bridge": {"span": 25.0, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01,
                               "modes": 2, "torsional_stiffness": 1.46e10, "polar_mass_moment": 112500.0,
                               "torsion_modes": 2},
                    "train": {"name": "hslm-a1", "model": "moving-loads", "eccentricity": 2.2},
                    "speeds": {"values": [250.0]}})
    deck = c.bridge
    rows = output_matrix(deck, c.options)
    every, governing = twist_matrix(deck), twist_rows(deck)
    bending = fig1(4)
    six = bending.shapes(np.array([12.5, 9.0, 10.0, 11.0, 14.0, 15.0]))
    v = np.arange(100.0, 420.1, 10.0) / 3.6
    trains = [hslm_a(n) for n in range(1, 11)]
    k = ml._get_kernels()
    runs = {
        "four bending modes": lambda tr: kernel_sweep(k, bending, tr, v),
        "four bending modes, 5 more points (6 rows)": lambda tr: kernel_sweep(k, bending, tr, v, six),
        "2 + 2 modes, no twist read": lambda tr: kernel_sweep(k, deck, tr, v, rows),
        f"2 + 2 modes, twist: the {governing.shape[0]} governing rows":
            lambda tr: kernel_sweep(k, deck, tr, v, rows, governing),
        f"2 + 2 modes, twist: all {every.shape[0]} rows": lambda tr: kernel_sweep(k, deck, tr, v, rows, every),
    }
    if before is not None:
        tag = f"before ({BEFORE_NEST_COMMIT})"
        runs[f"{tag}: four bending modes"] = lambda tr: kernel_sweep(before, bending, tr, v)
        runs[f"{tag}: four bending modes, 5 more points"] = lambda tr: kernel_sweep(before, bending, tr, v, six)
        runs[f"{tag}: 2 + 2 modes, no twist read"] = lambda tr: kernel_sweep(before, deck, tr, v, rows)
        runs[f"{tag}: 2 + 2 modes, twist: the {governing.shape[0]} governing rows"] = (
            lambda tr: kernel_sweep(before, deck, tr, v, rows, governing))
        runs[f"{tag}: 2 + 2 modes, twist: all {every.shape[0]} rows"] = (
            lambda tr: kernel_sweep(before, deck, tr, v, rows, every))
    if one_pass is not None:
        runs[f"one-pass kernel ({ONE_PASS_COMMIT}), all {every.shape[0]} rows"] = (
            lambda tr: kernel_sweep(one_pass, deck, tr, v, rows, every))
    available = numba.get_num_threads()
    numba.set_num_threads(1)
    times = {}
    for run in runs.values():
        run(trains[0])
    for _ in range(3):
        for name, run in runs.items():
            t0 = time.process_time()
            for tr in trains:
                run(tr)
            times[name] = min(times.get(name, math.inf), (time.process_time() - t0) / (len(trains) * v.size))
    numba.set_num_threads(available)
    base = times["four bending modes"]
    base_b = times.get(f"before ({BEFORE_NEST_COMMIT}): four bending modes", math.nan)
    print("| case | per passage | / four bending modes (same kernel) |")
    print("|---|---|---|")
    for name, t in times.items():
        ref = base_b if name.startswith("before") else base
        print(f"| {name} | {1e3 * t:.3f} ms | {t / ref:.2f} |")
    if before is not None:
        def three(kern, tw):
            saved = ml._get_kernels
            ml._get_kernels = lambda: _sine_entry(kern)
            try:
                return np.array([ml.sweep_outputs(deck, tr, v, rows, tw)[:, :3] for tr in trains])
            finally:
                ml._get_kernels = saved
        for label, tw in (("governing rows", governing), ("all rows", every)):
            got, ref = three(k, tw), three(before, tw)
            diff = np.max(np.abs(got - ref) / np.maximum(np.abs(ref), 1e-300), axis=(0, 1))
            print(f"max rel. diff against {BEFORE_NEST_COMMIT} ({label}, {got.shape[0] * got.shape[1]} "
                  f"passages): w {diff[0]:.1e}, w'' {diff[1]:.1e}, twist {diff[2]:.1e}")
    sys.stdout.flush()


def threads():
    import numba

    print(f"\n## threads (wall time of one sweep call, best of 5; {numba.get_num_threads()} threads available)")
    print("| modes | speeds | one thread | all threads | as chosen | chosen/one |")
    print("|---|---|---|---|---|---|")
    tr = hslm_a(1)
    for M in (1, 3, 10):
        b = fig1(M)
        for n in (25, 321):
            v = np.linspace(100.0, 420.0, n) / 3.6
            phi = b.shapes(np.array([12.5]))[0]
            keep = ml._active(phi)
            nums = np.arange(1, M + 1, dtype=float)[keep]
            out = np.zeros((n, 5))
            args = (v, tr.positions.astype(float), tr.loads.astype(float), 25.0, nums,
                    1 / b.modal_masses[keep], b.omegas[keep], b.dampings[keep],
                    np.ascontiguousarray(phi[keep][None, :]), 1, 1 / 3, 6, out)
            res = []
            n_threads = numba.get_num_threads()
            for f in (lambda *a: ml._sine_sweep(*a, 1), lambda *a: ml._sine_sweep(*a, n_threads),
                      lambda *_: ml.sweep_maxima(b, tr, v)):
                f(*args)
                best = math.inf
                for _ in range(5):
                    t0 = time.perf_counter()
                    f(*args)
                    best = min(best, time.perf_counter() - t0)
                res.append(best)
            print(f"| {M} | {n} | {1e3 * res[0]:.2f} ms | {1e3 * res[1]:.2f} ms | {1e3 * res[2]:.2f} ms | "
                  f"{res[2] / res[0]:.2f} |")
            sys.stdout.flush()


def any_structure():
    print("\n## any structure: two-span deck 2 x 15 m (exact modes, 4 modes, zeta 2 %), x = 0.4 L")
    s = TwoSpans(15.0, 12000.0, 1.2e10, 4, 0.02)
    x = 0.4 * s.length
    trains = [hslm_a(n) for n in (1, 5, 10)]
    v = np.array([150.0, 250.0, 350.0]) / 3.6
    ml.sweep_maxima(s, trains[0], v[:1], position_m=x)
    t0 = time.process_time()
    fast = [ml.sweep_maxima(s, tr, v, position_m=x) for tr in trains]
    per_fast = (time.process_time() - t0) / (len(trains) * v.size)
    errs, t_ivp = [], 0.0
    phi = s.shapes(np.array([x]))[0]
    for tr, (d, a) in zip(trains, fast):
        for k, V in enumerate(v):
            t = np.arange(0.0, ml.analysis_duration(s, tr, V), 2e-5)
            t0 = time.process_time()
            q, _, qdd = modal_ivp(s, tr, V, t)
            t_ivp += time.process_time() - t0
            errs += [d[k] / np.abs(q @ phi).max() - 1, a[k] / np.abs(qdd @ phi).max() - 1]
    per_ivp = t_ivp / (len(trains) * v.size)
    print(f"general path {1e3 * per_fast:.2f} ms per passage; solve_ivp DOP853 (rtol 1e-11, sampled every "
          f"20 us) {per_ivp:.2f} s per passage: ratio {per_ivp / per_fast:.0f}x")
    print(f"maxima against solve_ivp (9 passages): {100 * min(errs):+.5f} % to {100 * max(errs):+.5f} %")


def _sweep_through(sine, general, structure, train, speeds, rows, twist):
    """``sweep_outputs`` with the kernel modules ``sine`` and ``general`` in place of the library's."""
    saved = ml._get_kernels, ml._get_general_kernels
    ml._get_kernels, ml._get_general_kernels = (lambda: _sine_entry(sine)), (lambda: general)
    try:
        return ml.sweep_outputs(structure, train, speeds, rows, twist)
    finally:
        ml._get_kernels, ml._get_general_kernels = saved


def before_after(commit, rounds=3):
    """The library's kernels against those of ``commit`` (compiled from git without cache) on the
    same sweeps in this process: CPU time per passage on one thread after a first (compiling) run,
    best of ``rounds`` interleaved, and the largest relative difference of the five outputs."""
    import numba

    from trainbridge.io.case import parse_case
    from trainbridge.solvers.shapes import output_matrix, twist_rows

    sine_old = old_kernels(commit)
    general_old = _kernels_from_git(commit, "_general_load_kernels", cache=False)
    sine_new, general_new = ml._get_kernels(), ml._get_general_kernels()
    print(f"\n## kernels before ({commit}) and after, one thread, CPU time per passage (best of "
          f"{rounds} interleaved, after a first run); 10 HSLM-A x 100-420 km/h every 10 km/h, midspan")
    print("| structure | before | after | after / before | max rel. diff of the maxima | "
          "outputs not bit-identical |")
    print("|---|---|---|---|---|---|")
    c = parse_case({"bridge": {"span": 25.0, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01,
                               "modes": 2, "torsional_stiffness": 1.46e10, "polar_mass_moment": 112500.0,
                               "torsion_modes": 2},
                    "train": {"name": "hslm-a1", "model": "moving-loads", "eccentricity": 2.2},
                    "speeds": {"values": [250.0]}})
    sys.path.insert(0, HERE)
    from bench_viaduct import viaduct  # noqa: E402

    cases = [("25 m span, 1 mode", fig1(1), 12.5), ("25 m span, 10 modes", fig1(10), 12.5),
             ("25 m deck, 2 + 2 modes, twist rows", c.bridge, None),
             ("25 m span, 3 modes as numpy sines (general path)", SineShapes(fig1(3)), 12.5),
             ("2 x 15 m, 4 exact modes (general path)", TwoSpans(15.0, 12000.0, 2.0e10, 4, 0.02), 7.5),
             ("8 x 24 m viaduct, 16 modes (general path), midspan of span 1", viaduct(8), 12.0)]
    v = np.arange(100.0, 420.1, 10.0) / 3.6
    trains = [hslm_a(n) for n in range(1, 11)]
    available = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        for label, st, x in cases:
            rows = output_matrix(st, c.options) if x is None else st.shapes(np.array([x]))
            twist = twist_rows(st) if x is None else None
            runs = {"before": (sine_old, general_old), "after": (sine_new, general_new)}
            got, best = {}, {}
            for name, (ks, kg) in runs.items():
                got[name] = np.array([_sweep_through(ks, kg, st, tr, v, rows, twist) for tr in trains])
            for _ in range(rounds):
                for name, (ks, kg) in runs.items():
                    t0 = time.process_time()
                    for tr in trains:
                        _sweep_through(ks, kg, st, tr, v, rows, twist)
                    t = (time.process_time() - t0) / (len(trains) * v.size)
                    best[name] = min(best.get(name, math.inf), t)
            a, b = got["after"][..., :3], got["before"][..., :3]
            diff = float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))
            differ = int(np.sum(got["after"] != got["before"]))
            print(f"| {label} | {1e3 * best['before']:.3f} ms | {1e3 * best['after']:.3f} ms | "
                  f"{best['after'] / best['before']:.3f} | {diff:.1e} | {differ} of {got['after'].size} |")
            sys.stdout.flush()
    finally:
        numba.set_num_threads(available)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every", type=float, default=1.0, help="km/h between speeds of the accuracy envelope")
    ap.add_argument("--modes", type=int, nargs="+", default=[1, 3, 10])
    ap.add_argument("--skip-accuracy", action="store_true")
    ap.add_argument("--reference-dir", help="folder where the accuracy part stores its reference maxima "
                    "and reads them back (the 1 km/h envelopes take 3 to 20 minutes of one core)")
    ap.add_argument("--only", choices=("cost", "torsion", "accuracy"), help="run one part only")
    ap.add_argument("--cost-every", type=float, default=10.0, help="km/h between speeds of the cost part")
    ap.add_argument("--before-after", metavar="COMMIT", help="only compare the kernels with those of COMMIT")
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f}")
    if args.before_after:
        before_after(args.before_after)
        return
    old = old_kernels()
    one_pass = old_kernels(ONE_PASS_COMMIT)
    before = old_kernels(BEFORE_NEST_COMMIT)
    if old is None or one_pass is None:
        print(f"(kernels of {OLD_COMMIT} / {ONE_PASS_COMMIT} not available from git: their columns are left out)")
    if args.only in (None, "cost"):
        old_general = old_general_kernels()
        cost_in_modes(old, one_pass, old_general, args.cost_every,
                      old_general_kernels(PREVIOUS_GENERAL_COMMIT), before)
    if args.only in (None, "torsion"):
        torsion(one_pass, before)
    if args.only is None:
        threads()
        any_structure()
    if not args.skip_accuracy and args.only in (None, "accuracy"):
        accuracy(args, old, old_general_kernels())


if __name__ == "__main__":
    main()
