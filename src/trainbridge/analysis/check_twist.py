"""Deck twist in the Eurocode check (EN 1990 A2.4.4.2.2) on a deck with torsion modes.

Two load cases, each on the loaded track (the case's ``[train] eccentricity``, the line the
deck is seen from):

* **LM71 x Phi** (the load case the clause names): Load Model 71 (EN 1991-2 6.3.2, alpha = 1 as
  in the rest of the check) on that track, static, exact for uniform torsion with fork supports
  (:func:`trainbridge.solvers.static.lm71_max_twist`), times the dynamic factor ``Phi_2`` or
  ``Phi_3`` of the check (EN 1991-2 6.4.5.2);
* **the governing passages**: for every train of the check, the passages at the speeds of its
  largest deck acceleration and of its largest dynamic ratio in the envelope, their twist from
  the exact modal history (:mod:`trainbridge.solvers.two_trains`, travelling loads, the modes of
  the check), and the ``max_twist`` of the envelope rows when the sweep model reports one.

The larger of the two is compared with the limit for the line speed (A2.4.4.2.2(2)P: 4.5, 3.0,
1.5 mm over 3 m for V <= 120, <= 200, > 200 km/h). The track's own twist is not included, so the
total-twist limit of A2.4.4.2.2(3) (7.5 mm over 3 m) is not checked.

Double track: the check loads one track at a time (EN 1991-2 6.4.6.1.1(6): a dynamic analysis
with both tracks loaded is generally not required for the deck acceleration; for the twist a
second train on the other track applies the opposite torque and reduces it). Two trains at
once are available in ``trainbridge run`` with ``[train.second]``.

Conventions: SI units (twist in m over 3 m of track, speeds in m/s except ``*_kmh``).
"""

from __future__ import annotations

from ..codes import deformation
from ..units import kmh_to_ms, ms_to_kmh
from .check_result import Check

CLAUSE = "EN 1990 A2.4.4.2.2(2)P: deck twist over 3 m of track, recommended limit for the line speed"


def has_torsion(structure) -> bool:
    """True for a deck with torsion modes whose twist the sweeps read."""
    return structure.torsion and structure.reads_twist


def governing_passages(rows) -> list[tuple[str, float]]:
    """``(train, speed_kmh)`` of each train's largest acceleration and largest dynamic ratio."""
    out = []
    for name in dict.fromkeys(r["train"] for r in rows):
        mine = [r for r in rows if r["train"] == name]
        for key in ("max_acceleration", "dynamic_ratio"):
            top = max(mine, key=lambda r: r.get(key) or 0.0)
            pair = (name, float(top["speed_kmh"]))
            if pair not in out:
                out.append(pair)
    return out


def twist_verification(structure, rows, trains, line_speed: float, phi: float, phi_name: str):
    """The ``deck_twist`` Check and its informative data, or ``(None, None)`` without torsion.

    Parameters
    ----------
    structure : DeckLine
        The deck of the check seen from the loaded track.
    rows : list of dict
        The envelope rows (train, speed_kmh, max_acceleration, dynamic_ratio, maybe max_twist).
    trains : list of AxleTrain
        The trains of the envelope.
    line_speed : float
        [m/s].
    phi : float
        Dynamic factor (Phi_2 or Phi_3) of the check; ``phi_name`` its name.
    """
    if not has_torsion(structure):
        return None, None
    from ..options import AnalysisOptions
    from ..solvers import two_trains as two_tracks
    from ..solvers.static import lm71_max_twist

    e = float(structure.eccentricity)
    lim = deformation.twist_limit(ms_to_kmh(line_speed))
    t_lm71, x_lm71, c_lm71 = lm71_max_twist(structure, e)
    by_name = {t.name: t for t in trains}
    passages = []
    row_tw = [(r["max_twist"], r["train"], r["speed_kmh"]) for r in rows if r.get("max_twist") is not None]
    from_rows = bool(rows) and len(row_tw) == len(rows)
    for name, kmh in governing_passages(rows):
        if from_rows:  # the envelope's own passages carry their twist: no second computation
            tw = next(t for t, n, v in row_tw if n == name and v == kmh)
        elif name in by_name:
            h = two_tracks.history(structure, by_name[name], None, kmh_to_ms(kmh))
            tw = two_tracks.maxima(h, AnalysisOptions())["max_twist"]
        else:
            continue
        passages.append({"train": name, "speed_kmh": kmh, "max_twist": tw})
    dyn = max(passages, key=lambda p: p["max_twist"]) if passages else None
    dyn_value, dyn_where = (dyn["max_twist"], f"{dyn['train']} at {dyn['speed_kmh']:.6g} km/h") if dyn else (0.0, "")
    if row_tw:
        top = max(row_tw)
        if top[0] > dyn_value:
            dyn_value, dyn_where = float(top[0]), f"{top[1]} at {top[2]:.6g} km/h"
    static = phi * t_lm71
    governs = "LM71" if static >= dyn_value else "passages"
    value = max(static, dyn_value)
    note = (f"LM71 x {phi_name} {1e3 * static:.4g} mm (at x = {x_lm71:.4g} m), passages "
            f"{1e3 * dyn_value:.4g} mm ({dyn_where}); governs: "
            + ("LM71 x " + phi_name if governs == "LM71" else dyn_where)
            + f"; track on the line e = {e:g} m; the track's own twist is not included")
    check = Check("deck_twist", value, lim, value <= lim, CLAUSE, note=note)
    info = {
        "eccentricity": e,
        "limit": lim,
        "lm71": t_lm71,
        "lm71_phi": static,
        "phi": phi,
        "phi_name": phi_name,
        "lm71_read_at_m": x_lm71,
        "lm71_point_loads_centre_m": c_lm71,
        "passages": passages,
        "dynamic": dyn_value,
        "dynamic_where": dyn_where,
        "governs": governs,
        "total_twist_note": ("the track's own twist is not included: the total twist limit "
                             f"{1e3 * deformation.TOTAL_TWIST_LIMIT:g} mm over 3 m of EN 1990 "
                             "A2.4.4.2.2(3) is not checked"),
        "double_track_note": ("one track loaded at a time: EN 1991-2 6.4.6.1.1 does not generally "
                              "require a dynamic analysis with both tracks loaded, and a train on "
                              "the other track applies the opposite torque"),
        "sampling": ("the twist of every passage of the envelope, its maximum located on the exact "
                     "solution" if from_rows else
                     "the twist of the governing passages, its maximum located on the exact solution "
                     f"between samples {two_tracks.SAMPLES_PER_PERIOD} times per period of the "
                     "fastest component"),
    }
    return check, info
