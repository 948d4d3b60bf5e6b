"""Shared pieces of the figure modules: context, CSV writing, study helpers, paper data."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# ---------------------------------------------------------------------------
# data of the paper
# ---------------------------------------------------------------------------
FIG1_BRIDGE = dict(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)
"""Fig. 1 / Fig. 5: 25 m double-track PC box girder, 22 000 kg/m, 6 Hz, 1 %, one mode (paper §1)."""
FIG2_BRIDGE = dict(span=18.7, mass_per_length=11500.0, frequency=7.0, damping=0.01, modes=1)
"""Fig. 2: 18.7 m single-track PC box girder, 11 500 kg/m, 7 Hz, 1 %, one mode (paper §1)."""

EUROSTAR_NT = 5.84
"""Eurostar SIM suspension frequency n_t [Hz] (paper §3.2)."""
EUROSTAR_MT = 2900.0
"""Eurostar SIM semi-sprung mass m_t [kg] (a whole bogie; paper §3.2)."""
TALGO_NT = 9.64
"""Talgo suspension frequency n_t [Hz] (paper §3.2)."""
TALGO_MT = 1406.0
"""Talgo semi-sprung mass m_t [kg] (paper §3.2)."""
EUROSTAR_SPACING = 18.7
"""Characteristic distance d of the Eurostar [m]: bogie centres of the articulated cars
(8.926 + 9.774 = 18.7 m, Table 1); the paper says "close to 19 m" (§4)."""

FIG10_SPAN = 17.5
FIG10_FREQUENCIES = (4.5, 6.125, 7.75, 9.375, 11.0)
FIG10_MASSES = (8000.0, 11000.0, 14000.0, 17000.0, 20000.0)
FIG10_AXLE = 44
"""Paper §4: 25 bridges of 17.5 m, n0 equally spaced in [4.5, 11] Hz, five masses; wheel 44."""
TABLE2_SPANS = (10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0)
TABLE2 = {
    "Composite": (
        (9435, 9561, 9680, 9805, 9939, 10093, 10241, 10395, 10555),
        (8.86, 6.75, 5.54, 4.79, 4.27, 4.02, 3.84, 3.68, 3.54),
    ),
    "Box girder": (
        (11046, 11263, 11784, 12304, 12825, 13346, 13866, 14388, 15096),
        (15.60, 8.29, 6.52, 5.36, 4.55, 3.95, 3.49, 3.13, 2.83),
    ),
    "Concrete slab": (
        (17664, 18373, 16312, 18337, 20505, 22455, 25132, 27180, 29227),
        (14.32, 6.95, 5.49, 4.49, 3.82, 3.31, 2.95, 2.64, 2.39),
    ),
}
"""Table 2 of the paper (single track reference bridges, zeta = 1 %): type -> (m [kg/m], n0 [Hz])
for spans 10, 15, ..., 50 m."""


def line_train(m_t: float) -> float:
    """Suspension frequency n_t [Hz] of a train of semi-sprung mass ``m_t`` [kg] on the
    straight Talgo-Eurostar line (paper §3.2: 2000 kg -> 8.13 Hz)."""
    return TALGO_NT + (m_t - TALGO_MT) * (EUROSTAR_NT - TALGO_NT) / (EUROSTAR_MT - TALGO_MT)


# ---------------------------------------------------------------------------
# context and outputs
# ---------------------------------------------------------------------------
@dataclass
class Context:
    """Where a reproduction writes and stores: output dir, study store, workers."""

    out: Path
    db: Path
    workers: int | None = None
    progress: bool = True
    _store: object = field(default=None, repr=False)

    @property
    def store(self):
        """The open :class:`~trainbridge.io.store.Store` (opened on first use)."""
        if self._store is None:
            from ..io.store import Store

            self._store = Store(self.db)
        return self._store

    def close(self):
        if self._store is not None:
            self._store.close()
            self._store = None

    def path(self, name: str) -> Path:
        return self.out / name


@dataclass(frozen=True)
class FigureOutput:
    """Files written for one figure and a one-line summary of what it shows."""

    id: str
    paths: tuple
    summary: str = ""
    seconds: float = 0.0


def write_csv(path, header, rows) -> Path:
    """Write a CSV with a header row; floats with full precision."""
    path = Path(path)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([("" if (isinstance(v, float) and math.isnan(v)) else v) for v in r])
    return path


def run_cases(ctx: Context, name: str, kind: str, cases: list, *, workers=None) -> list[dict]:
    """Run (or fetch from the store) ``cases`` as a study; results in case order."""
    from ..analysis.study import Study, run_study
    from ..io.store import case_key

    study = Study(
        name,
        kind,
        cases,
        definition={"study": {"name": name, "kind": kind}, "generated_by": "trainbridge.paper"},
    )
    w = workers if workers is not None else ctx.workers
    # the same name may hold other cases for another figure (fig10 / fig11): not an edit
    res = run_study(study, ctx.store, workers=w, progress=ctx.progress, replace=True)
    if res.failed:
        fails = ctx.store.failures(name)
        raise RuntimeError(f"{res.failed} case(s) of {name} failed, e.g. {fails[0]['error']}")
    keys = [case_key(kind, c) for c in cases]
    stored = ctx.store.results(keys)
    return [stored[k] for k in keys]


RESONANCE_SEARCH = 0.15
"""Relative half-width of the window of alpha searched around d/L for the resonance peak."""

RESONANCE_POINTS = 31
"""Speeds tried in that window (a step of 1 % of d/L)."""


def dimensionless_grid(ctx: Context, ld: float, eta=None, mu=None) -> np.ndarray:
    """Min F/P of axle 15 at first resonance (paper §3: zeta 1 %, zeta_t 15 %, mu1 4/3,
    N = 15) on the paper's (mu x eta) grid; array of shape (len(mu), len(eta)).

    "First resonance" is taken as the speed of the largest bridge response in a
    window of alpha = d/L -/+ 15 % (31 speeds), not alpha = d/L exactly: the
    vehicles' mass lowers the coupled frequency, so for large mu the nominal
    resonance speed V = n0 d is off the peak. With the exact alpha = d/L the
    paper's findings (monotone in mu, least oscillation at eta 0.5-1) fail for the
    heavier trains; with the searched peak they all hold (docs/paper-reproduction.md).
    """
    from ..analysis import dimensionless as D

    eta = D.PAPER_ETA if eta is None else eta
    mu = D.PAPER_MU if mu is None else mu
    cases = [
        {
            "ld": float(ld),
            "eta": float(e),
            "mu": float(m),
            "mu1": D.PAPER_MU1,
            "zeta": D.PAPER_ZETA,
            "zeta_t": D.PAPER_ZETA_T,
            "axles": D.PAPER_AXLES,
            "axle": 15,
            "search": RESONANCE_SEARCH,
            "search_points": RESONANCE_POINTS,
            "search_target": "response",
        }
        for m in mu
        for e in eta
    ]
    res = run_cases(ctx, f"paper-dimensionless-ld{ld:g}", "dimensionless", cases, workers=1)
    return np.array([r["min_contact_force_ratio"] for r in res]).reshape(len(mu), len(eta))


def dimensionless_alphas(ctx: Context, ld: float, eta=None, mu=None) -> np.ndarray:
    """The alpha of the resonance peak found by :func:`dimensionless_grid` for each case
    (same shape; read back from the study store, nothing is recomputed)."""
    from ..analysis import dimensionless as D

    eta = D.PAPER_ETA if eta is None else eta
    mu = D.PAPER_MU if mu is None else mu
    cases = [
        {
            "ld": float(ld), "eta": float(e), "mu": float(m), "mu1": D.PAPER_MU1,
            "zeta": D.PAPER_ZETA, "zeta_t": D.PAPER_ZETA_T, "axles": D.PAPER_AXLES, "axle": 15,
            "search": RESONANCE_SEARCH, "search_points": RESONANCE_POINTS,
            "search_target": "response",
        }
        for m in mu
        for e in eta
    ]
    res = run_cases(ctx, f"paper-dimensionless-ld{ld:g}", "dimensionless", cases, workers=1)
    return np.array([r["alpha"] for r in res]).reshape(len(mu), len(eta))
