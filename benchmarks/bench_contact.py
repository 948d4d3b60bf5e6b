"""Benchmark: unilateral (Hertzian) contact against permanent contact, same run.

Case: the paper's Fig. 1 bridge (L 25 m, 22 000 kg/m, n0 6 Hz, zeta 1 %, 1 mode),
Eurostar SIM and DIM, 380-440 km/h every 2 km/h (31 passages, around the
417 km/h resonance), smooth rails. The baseline is H2's permanent-contact
solver with the exact convective kinematics (`trainbridge.solvers.coupled`),
which is what unilateral contact agrees with when the wheels never lift.
Then one passage on an irregular rail (German low-level spectrum) and ten
realizations of it.

Run: python benchmarks/bench_contact.py   (numba caches warm after a first call)
"""

from __future__ import annotations

import time

import numpy as np

from trainbridge import Bridge
from trainbridge.analysis.realizations import realization_statistics
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import coupled
from trainbridge.solvers import unilateral as U
from trainbridge.track import random_profile
from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim


def best(f, repeat=2):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    speeds = np.arange(380.0, 440.0 + 1e-9, 2.0) / 3.6
    perm = AnalysisOptions(kinematics="exact")
    uni = AnalysisOptions(contact="unilateral")
    print(f"{len(speeds)} passages, 380-440 km/h, Fig. 1 bridge, 1 mode\n")
    for name, veh in (("SIM", eurostar_sim()), ("DIM", eurostar_dim())):
        dt20 = U.default_time_step(bridge, veh, speeds[0])
        coarse = AnalysisOptions(contact="unilateral", time_step=2.0 * dt20)
        # warm-up (numba caches)
        coupled.sweep_rows(bridge, veh, speeds[:1], perm)
        U.sweep_rows(bridge, veh, speeds[:1], uni)
        # interleaved repeats, best of three each (the machine is shared: timings fluctuate)
        runs = {
            "perm": (lambda: coupled.sweep_rows(bridge, veh, speeds, perm)),
            "uni": (lambda: U.sweep_rows(bridge, veh, speeds, uni)),
            "uni1": (lambda: U.sweep_rows(bridge, veh, speeds, uni, workers=1)),
            "coarse": (lambda: U.sweep_rows(bridge, veh, speeds, coarse)),
        }
        times = {key: [] for key in runs}
        out = {}
        for _ in range(3):
            for key, f in runs.items():
                t, out[key] = best(f, repeat=1)
                times[key].append(t)
        tp, tu, tu1, tc = (min(times[k]) for k in ("perm", "uni", "uni1", "coarse"))
        rp, ru, rc = out["perm"], out["uni"], out["coarse"]
        n = len(speeds)
        lift = max(r["lift_off_duration"] for r in ru)
        d_f = max(
            abs(a["min_contact_force_ratio_filtered"] - b["min_contact_force_ratio"])
            for a, b in zip(ru, rp)
        )
        d_w = max(abs(a["max_displacement"] / b["max_displacement"] - 1) for a, b in zip(ru, rp))
        d_c = max(
            abs(a["min_contact_force_ratio_filtered"] - b["min_contact_force_ratio_filtered"])
            for a, b in zip(rc, ru)
        )
        d_r = max(
            abs(a["min_contact_force_ratio"] - b["min_contact_force_ratio"]) for a, b in zip(rc, ru)
        )
        print(
            f"{name}: {veh.n_dofs} DOFs, {veh.n_axles} axles; unilateral step {dt20 * 1e3:.3f} ms "
            f"(20 per Hertz period), permanent step {coupled.default_time_step(bridge, veh, speeds[0]) * 1e3:.3f} ms"
        )
        print(f"  permanent (exact kinematics) : {tp / n * 1e3:8.1f} ms/passage   (baseline)")
        print(
            f"  unilateral, default step     : {tu / n * 1e3:8.1f} ms/passage   ratio {tu / tp:5.1f}x"
            f"   (1 thread: {tu1 / n * 1e3:.1f} ms)"
        )
        print(
            f"  unilateral, 10 per period    : {tc / n * 1e3:8.1f} ms/passage   ratio {tc / tp:5.1f}x"
        )
        print(
            f"  longest lift-off {lift:.3g} s; |filtered min F/P - permanent min F/P| <= {d_f:.4f};"
            f" |max w ratio - 1| <= {d_w:.2e}"
        )
        print(
            f"  coarse vs default step: filtered min F/P within {d_c:.4f}, raw min F/P within {d_r:.4f}"
        )
        st = U.simulate(bridge, veh, 415.0 / 3.6, uni).stats  # solver statistics, one passage
        print(
            f"  415 km/h: {st['newton_iterations'] / st['steps']:.2f} Newton iterations per step, "
            f"{st['jacobian_refreshes']} Jacobian refreshes, {st['coupling_refreshes']} refreshes of"
            f" the lagged wheel coupling in {st['steps']} steps\n"
        )

    veh = eurostar_dim()
    v = 415.0 / 3.6
    prof = random_profile("german-low", seed=1)  # default band 3-80 m
    tp, rp = best(
        lambda: coupled.sweep_rows(
            bridge, veh, [v], AnalysisOptions(kinematics="exact", track=prof)
        ),
        3,
    )
    tu, ru = best(
        lambda: U.sweep_rows(bridge, veh, [v], AnalysisOptions(contact="unilateral", track=prof)), 3
    )
    print(
        f"DIM at 415 km/h on a German low-level rail (3-80 m): permanent {tp * 1e3:.0f} ms, "
        f"unilateral {tu * 1e3:.0f} ms (ratio {tu / tp:.1f}x)"
    )
    print(
        f"  min F/P permanent {rp[0]['min_contact_force_ratio']:.3f}, unilateral filtered "
        f"{ru[0]['min_contact_force_ratio_filtered']:.3f}, raw {ru[0]['min_contact_force_ratio']:.3f}"
    )
    t, (summary, _) = best(
        lambda: realization_statistics(
            bridge, veh, [v], AnalysisOptions(contact="unilateral", track=prof), n=10
        ),
        repeat=1,
    )
    s = summary[0]
    print(
        f"  10 realizations (unilateral): {t:.1f} s; max acceleration {s['max_acceleration_mean']:.2f}"
        f" +- {s['max_acceleration_std']:.2f} m/s2, filtered min F/P {s['min_contact_force_ratio_filtered_mean']:.3f}"
        f" (p5 {s['min_contact_force_ratio_filtered_p5']:.3f})"
    )


if __name__ == "__main__":
    main()
