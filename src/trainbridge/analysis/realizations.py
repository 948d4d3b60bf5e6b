"""Statistics of results over realizations of a random rail profile.

A generated profile (``[track] spectrum = ...``, :class:`trainbridge.track.RailProfile`
with a recipe) is one realization of a random process; a single passage over it
is one sample. :func:`realization_statistics` runs the passages of ``n``
independent realizations (same spectrum, band and extent, seeds spawned from the
profile's) and :func:`summarize_rows` reduces the result rows to mean,
sample standard deviation, extremes and percentiles per train and speed.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import InputError
from ..track import RailProfile

STAT_FIELDS = (
    "max_displacement",
    "max_acceleration",
    "min_contact_force_ratio",
    "max_contact_force_ratio",
    "min_contact_force_ratio_filtered",
    "lift_off_duration",
)


def summarize_rows(row_sets, percentiles=(5.0, 50.0, 95.0)) -> list[dict]:
    """Statistics over realizations of result rows.

    Parameters
    ----------
    row_sets : list of list of dict
        ``row_sets[i]`` = rows of realization ``i``; every
        realization has the same trains and speeds in the same order.
    percentiles : sequence of float
        Percentiles [%] to report.

    Returns
    -------
    list of dict
        One dict per row position: ``train``, ``speed_kmh``, ``n`` and, for
        each numeric field of :data:`STAT_FIELDS` present,
        ``<field>_mean``, ``<field>_std`` (sample, ddof=1; 0 for n=1),
        ``<field>_min``, ``<field>_max``, ``<field>_p<q>``.
    """
    if not row_sets:
        raise InputError("track.realizations", "no realizations to summarize")
    n_rows = len(row_sets[0])
    out = []
    for j in range(n_rows):
        rows = [rs[j] for rs in row_sets]
        s = {"train": rows[0].get("train"), "speed_kmh": rows[0].get("speed_kmh"), "n": len(rows)}
        for f in STAT_FIELDS:
            if f not in rows[0]:
                continue
            v = np.array([float(r[f]) for r in rows])
            s[f"{f}_mean"] = float(v.mean())
            s[f"{f}_std"] = float(v.std(ddof=1)) if v.size > 1 else 0.0
            s[f"{f}_min"] = float(v.min())
            s[f"{f}_max"] = float(v.max())
            for q in percentiles:
                s[f"{f}_p{q:g}"] = float(np.percentile(v, q))
        out.append(s)
    return out


def realization_statistics(
    bridge,
    vehicle,
    speeds,
    options,
    n: int = 10,
    seed: int | None = None,
    runner=None,
    percentiles=(5.0, 50.0, 95.0),
    progress=None,
):
    """Run the passages of ``n`` profile realizations and summarize the result rows.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
        Interaction model of the train.
    speeds : sequence of float
        Speeds [m/s].
    options : AnalysisOptions
        Its ``track`` must be a generated (spectral) :class:`RailProfile`.
    n : int
        Number of realizations.
    seed : int, optional
        Base seed of the realizations (default the profile's seed).
    runner : callable, optional
        ``(bridge, vehicle, speeds, options, progress) -> rows``; default
        :func:`trainbridge.solvers.unilateral.sweep_rows` for unilateral
        contact, :func:`trainbridge.solvers.coupled.sweep_rows` otherwise.
    percentiles : sequence of float
        Percentiles [%] reported.
    progress : callable, optional
        ``progress(done, total)`` after each realization.

    Returns
    -------
    (summary, row_sets)
        ``summary`` from :func:`summarize_rows`; ``row_sets`` the raw rows per realization.
    """
    prof = options.track
    if not isinstance(prof, RailProfile) or prof.recipe is None:
        raise InputError("track.spectrum", "realization statistics need [track] spectrum = ...")
    if runner is None:
        if options.contact == "unilateral":
            from ..solvers.unilateral import sweep_rows as runner
        else:
            from ..solvers.coupled import sweep_rows as runner
    row_sets = []
    profiles = prof.realizations(n, seed)
    for i, p in enumerate(profiles):
        opt = dataclasses.replace(options, track=p)
        row_sets.append(runner(bridge, vehicle, speeds, opt, None))
        if progress is not None:
            progress(i + 1, n)
    return summarize_rows(row_sets, percentiles), row_sets
