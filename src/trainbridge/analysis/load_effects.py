"""Bending moments and shear forces of passages and sweeps (``[output] forces``).

Every model with time histories (travelling loads, SIM, DIM) gives the forces
the axles put on the deck; the moments and shears at the output points follow
from them by the mode-acceleration method (:mod:`trainbridge.solvers.forces`):
the exact static load effect from the deck's influence line plus the dynamic
part of the modes. Rows gain ``max_bending_moment`` and ``min_bending_moment``
[N m, sagging positive] and ``max_shear_force`` [N, absolute], over the output
points; histories gain ``bending_moment_Nm`` and ``shear_force_N`` at the first.

A case of ``trainbridge run`` computes them by default wherever they exist (a
simply supported or continuous deck, a model with time histories, one train);
``[output] forces = false`` turns them off, ``true`` asks for them (and then a case
where they do not exist says why). Structures without a beam model (modes from a
file, decks with torsion) and models without histories give no load effects: the
row keys are absent and :func:`unavailable` says why.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..solvers.forces import load_effects, unavailable_reason
from ..trains.axles import AxleTrain


def unavailable(bridge, model) -> str | None:
    """Why ``[output] forces`` gives nothing for ``bridge`` under ``model`` (``None``: it works)."""
    if not model.histories:
        return f"model {model.name} gives envelope estimates only, no time history to take forces from"
    return unavailable_reason(bridge)


def run_default(bridge, model, options, output_table, second=None):
    """``options`` of a ``trainbridge run`` case with ``forces`` on where the load effects
    exist, unless ``[output] forces`` is given (then as given)."""
    if isinstance(output_table, dict) and "forces" in output_table:
        return options
    if bridge is None or second is not None or unavailable(bridge, model) is not None:
        return options
    return dataclasses.replace(options, forces=True)


def note(case, model) -> str | None:
    """The one line of ``run`` about missing load effects: asked for and impossible, or a
    deck from a mode file (whose moments need ``bridge.moment_file``); else ``None``."""
    raw = getattr(case, "raw", None)
    out = raw.get("output") if isinstance(raw, dict) else None
    asked = isinstance(out, dict) and out.get("forces") is True
    from_file = hasattr(case.bridge, "table") and hasattr(case.bridge, "positions")
    if not (asked or (from_file and not (isinstance(out, dict) and out.get("forces") is False))):
        return None
    why = unavailable(case.bridge, model) or (
        "two trains give rows of maxima only" if getattr(case, "second", None) is not None else None)
    return f"no bending moments or shear forces in the rows: {why}" if why else None


def reading_points(bridge, options) -> np.ndarray:
    """The output points [m] from the entry."""
    pos = options.positions if options.positions is not None else (options.position,)
    return np.asarray(pos, float) * float(bridge.length)


def passage_effects(bridge, result, points_m=None):
    """The :class:`~trainbridge.solvers.forces.LoadEffects` of a passage result at ``points_m``
    [m] (default its output point), from its contact forces (or static axle loads)."""
    train = AxleTrain(result.train, result.axle_positions, result.axle_loads)
    pts = [result.position_m] if points_m is None else points_m
    return load_effects(bridge, train, result.speed, result.time, pts, result.contact_forces)


def with_load_effects(bridge, result, options):
    """``result`` with the moment and shear history at its output point and the row fields over
    all output points (unchanged when the structure has no beam model)."""
    if unavailable_reason(bridge) is not None:
        return result
    pts = reading_points(bridge, options)
    eff = passage_effects(bridge, result, pts)
    extra = dict(result.extra)
    extra.update(eff.row_fields())
    columns = {"bending_moment_Nm": eff.moment[:, 0], "shear_force_N": eff.shear[:, 0]}
    return dataclasses.replace(result, extra=extra, effects={**result.effects, **columns})


def add_to_rows(bridge, train, speeds, options, model, rows) -> list[dict]:
    """``rows`` (one per speed [m/s]) with the load-effect fields of each speed's passage."""
    if unavailable(bridge, model) is not None:
        return rows
    simulate = model.load_passage("model")
    pts = reading_points(bridge, options)
    out = []
    for speed, row in zip(speeds, rows):
        eff = passage_effects(bridge, simulate(bridge, train, float(speed), options), pts)
        out.append({**row, **eff.row_fields()})
    return out
