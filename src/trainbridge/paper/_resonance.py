"""Figs 10-11: Eurostar (DIM, SIM) on 25 bridges of L = 17.5 m around V = n0 d (paper §4)."""

from __future__ import annotations

import numpy as np

from ._common import (
    EUROSTAR_MT,
    EUROSTAR_NT,
    EUROSTAR_SPACING,
    FIG10_AXLE,
    FIG10_FREQUENCIES,
    FIG10_MASSES,
    FIG10_SPAN,
    Context,
    run_cases,
)

COARSE = tuple(float(x) for x in np.arange(0.94, 1.10 + 1e-9, 0.02))
"""Stage 1: speed factors f (V = f n0 d) scanned for the resonance peak."""
FINE = tuple(float(x) for x in np.arange(-0.02, 0.02 + 1e-9, 0.004))
"""Stage 2: offsets of f around the best coarse factor (resolution 0.4 %)."""


def _case(m, n0, factor, model):
    v = round(factor * n0 * EUROSTAR_SPACING * 3.6, 6)
    return {
        "bridge.span": FIG10_SPAN,
        "bridge.mass_per_length": float(m),
        "bridge.frequency": float(n0),
        "bridge.damping": 0.01,
        "bridge.modes": 1,
        "train.name": "eurostar",
        "train.model": model,
        "speed_kmh": v,
        "axles": [FIG10_AXLE],
    }


def eurostar_at_resonance(
    ctx: Context, model: str, masses=FIG10_MASSES, frequencies=FIG10_FREQUENCIES
) -> list[dict]:
    """For every (m, n0): the speed of the largest midspan acceleration around ``V = n0 d``
    (the resonance peak; a coarse scan, then a fine one around its best speed) and the
    minimum F/P of wheel 44 there and over every speed evaluated."""
    bridges = [(float(m), float(n0)) for m in masses for n0 in frequencies]
    coarse = [_case(m, n0, f, model) for m, n0 in bridges for f in COARSE]
    res = run_cases(ctx, f"paper-fig10-{model}-coarse", "passage", coarse)
    nc = len(COARSE)
    best = [
        COARSE[int(np.argmax([r["max_acceleration"] for r in res[i * nc : (i + 1) * nc]]))]
        for i in range(len(bridges))
    ]
    fine = [_case(m, n0, b + df, model) for (m, n0), b in zip(bridges, best) for df in FINE]
    res_f = run_cases(ctx, f"paper-fig10-{model}-fine", "passage", fine)
    nf = len(FINE)
    key = f"min_contact_force_ratio_axle_{FIG10_AXLE}"
    out = []
    for i, (m, n0) in enumerate(bridges):
        rs = res[i * nc : (i + 1) * nc] + res_f[i * nf : (i + 1) * nf]
        j = int(np.argmax([r["max_acceleration"] for r in rs]))
        out.append(
            {
                "mass_per_length": m,
                "frequency": n0,
                "eta": EUROSTAR_NT / n0,
                "mu": EUROSTAR_MT / (m * FIG10_SPAN),
                "model": model,
                "speed_kmh": rs[j]["speed_kmh"],
                "speed_factor": rs[j]["speed_kmh"] / (3.6 * n0 * EUROSTAR_SPACING),
                "max_acceleration": rs[j]["max_acceleration"],
                "min_contact_force_ratio_axle_44": rs[j][key],
                "window_min_contact_force_ratio_axle_44": min(r[key] for r in rs),
                "peak_at_window_edge": abs(best[i] - COARSE[0]) < 1e-9
                or abs(best[i] - COARSE[-1]) < 1e-9,
            }
        )
    return out
