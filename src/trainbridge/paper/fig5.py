"""Fig. 5 of the paper: normalized contact forces of several wheelsets at resonance (paper §3.2).

The Fig. 1 bridge (25 m, 22 000 kg/m, 6 Hz, 1 %, one mode) crossed by the Eurostar
DIM at 415 km/h. Paper: the oscillation grows towards the rear of the train
(about +/-8 % for the last wheelsets).
"""

from __future__ import annotations

import numpy as np

from ._common import FIG1_BRIDGE, Context, FigureOutput, write_csv

ID = "fig5"
TITLE = "Normalized contact forces at resonance, L = 25 m, Eurostar DIM at 415 km/h (paper Fig. 5)"
SPEED_KMH = 415.0
AXLES = (1, 5, 13, 25, 37, 44, 48)


def run(ctx: Context) -> FigureOutput:
    """Write fig5.csv (F/P of every axle against time, empty off the bridge) and fig5.png."""
    from ..analysis.passage import passage
    from ..bridge import Bridge
    from ..options import AnalysisOptions
    from ..plotting import paper as P
    from ..units import kmh_to_ms

    bridge = Bridge(**FIG1_BRIDGE)
    res = passage(bridge, "eurostar", kmh_to_ms(SPEED_KMH), "dim", AnalysisOptions())
    ratios = np.where(res.on_bridge, res.contact_force_ratios, np.nan)
    n = ratios.shape[1]
    rows = [(float(t), *map(float, r)) for t, r in zip(res.time, ratios)]
    csv = write_csv(
        ctx.path("fig5.csv"), ["time_s"] + [f"ratio_axle_{k + 1}" for k in range(n)], rows
    )
    png = P.contact_histories(
        ctx.path("fig5.png"),
        res.time,
        {f"wheelset {k}": ratios[:, k - 1] for k in AXLES},
        title=TITLE,
    )
    dev = np.nanmax(np.abs(ratios - 1.0), axis=0)
    return FigureOutput(
        ID,
        (csv, png),
        f"max |F/P - 1|: axle 1 {dev[0]:.3f}, axle 24 {dev[23]:.3f}, axle 48 {dev[-1]:.3f}; "
        f"largest {dev.max():.3f} at axle {int(np.argmax(dev)) + 1}",
    )
