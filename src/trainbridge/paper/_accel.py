"""Figs 1-2: maximum midspan acceleration against speed, TLM / DIM / SIM, Eurostar (paper §1)."""

from __future__ import annotations

import numpy as np

from ..codes.en1990_a2 import BALLASTED_LIMIT as ACCELERATION_LIMIT  # paper §1
from ._common import Context, FigureOutput, run_cases, write_csv

MODELS = (
    ("moving-loads", "Travelling Loads Model"),
    ("dim", "Detailed Interaction Model"),
    ("sim", "Simplified Interaction Model"),
)


def run_sweep(ctx: Context, fig_id: str, bridge: dict, speeds_kmh, title: str) -> FigureOutput:
    """Sweep the Eurostar over ``bridge`` with the three models; write CSV and PNG."""
    from ..plotting import paper as P

    speeds = [float(v) for v in speeds_kmh]
    base = {f"bridge.{k}": v for k, v in bridge.items()}
    base["train.name"] = "eurostar"
    cases = [{**base, "train.model": m, "speed_kmh": v} for m, _ in MODELS for v in speeds]
    res = run_cases(ctx, f"paper-{fig_id}", "passage", cases)
    n = len(speeds)
    acc = {
        m: np.array([r["max_acceleration"] for r in res[i * n : (i + 1) * n]])
        for i, (m, _) in enumerate(MODELS)
    }
    fmin = {
        m: np.array([r["min_contact_force_ratio"] for r in res[i * n : (i + 1) * n]])
        for i, (m, _) in enumerate(MODELS)
    }
    rows = [
        (v, acc["moving-loads"][j], acc["dim"][j], acc["sim"][j], fmin["dim"][j], fmin["sim"][j])
        for j, v in enumerate(speeds)
    ]
    csv = write_csv(
        ctx.path(f"{fig_id}.csv"),
        [
            "speed_kmh",
            "max_acceleration_tlm",
            "max_acceleration_dim",
            "max_acceleration_sim",
            "min_contact_force_ratio_dim",
            "min_contact_force_ratio_sim",
        ],
        rows,
    )
    png = P.speed_sweep(
        ctx.path(f"{fig_id}.png"),
        speeds,
        {lab: acc[m] for m, lab in MODELS},
        limit=ACCELERATION_LIMIT,
        title=title,
    )
    parts = []
    for m, short in (("moving-loads", "TLM"), ("dim", "DIM"), ("sim", "SIM")):
        j = int(np.argmax(acc[m]))
        parts.append(f"{short} {acc[m][j]:.2f} m/s² at {speeds[j]:g} km/h")
    return FigureOutput(fig_id, (csv, png), "peaks: " + "; ".join(parts))
