"""Fig. 10 of the paper: min F/P of wheel 44, Eurostar DIM, 25 bridges of 17.5 m (paper §4).

n0 in {4.5, 6.125, 7.75, 9.375, 11} Hz (eta = 5.84/n0 = 1.30 ... 0.53), m in
{8, 11, 14, 17, 20} t/m (mu = 2900/(m L) = 0.021 ... 0.008), zeta = 1 %, one mode.
Speeds V = f n0 d, d = 18.7 m: f from 0.94 to 1.10 by 0.02, then by 0.004 within
+/-0.02 of the best; at each bridge the speed of the largest midspan acceleration
(the resonance peak, paper: "to detect the maximum response of the bridge") is kept, and the
minimum F/P of wheel 44 (the last wheel of a passenger car) at that speed is plotted against
eta, one curve per mass.
"""

from __future__ import annotations

from ._common import Context, FigureOutput, write_csv
from ._resonance import eurostar_at_resonance

ID = "fig10"
TITLE = "Min. F/P of wheel 44, 25 bridges L = 17.5 m, Eurostar DIM at resonance (paper Fig. 10)"
COLUMNS = [
    "mass_per_length",
    "frequency",
    "eta",
    "mu",
    "model",
    "speed_kmh",
    "speed_factor",
    "max_acceleration",
    "min_contact_force_ratio_axle_44",
    "window_min_contact_force_ratio_axle_44",
    "peak_at_window_edge",
]


def run(ctx: Context) -> FigureOutput:
    """Write fig10.csv and fig10.png."""
    from ..plotting import paper as P

    rows = eurostar_at_resonance(ctx, "dim")
    csv = write_csv(ctx.path("fig10.csv"), COLUMNS, [[r[c] for c in COLUMNS] for r in rows])
    curves = {}
    for r in rows:
        lab = f"m = {r['mass_per_length']:.0f} kg/m"
        x, y = curves.get(lab, ([], []))
        curves[lab] = (x + [r["eta"]], y + [r["min_contact_force_ratio_axle_44"]])
    curves = {k: (list(reversed(x)), list(reversed(y))) for k, (x, y) in curves.items()}
    png = P.min_contact_vs_eta(
        ctx.path("fig10.png"), None, curves, title=TITLE, legend_title="bridge"
    )
    vals = [r["min_contact_force_ratio_axle_44"] for r in rows]
    light = [r["min_contact_force_ratio_axle_44"] for r in rows if r["mass_per_length"] == 8000.0]
    heavy = [r["min_contact_force_ratio_axle_44"] for r in rows if r["mass_per_length"] == 20000.0]
    return FigureOutput(
        ID,
        (csv, png),
        f"min F/P of wheel 44 from {min(vals):.3f} to {max(vals):.3f}; "
        f"mean {sum(light) / len(light):.3f} at 8 t/m vs {sum(heavy) / len(heavy):.3f} at 20 t/m",
    )
