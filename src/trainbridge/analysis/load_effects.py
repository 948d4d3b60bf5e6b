"""Bending moments and shear forces of passages and sweeps (``[output] forces``).

Every model with time histories (travelling loads, SIM, DIM) gives the forces
the axles put on the deck; the moments and shears at the output points follow
from them by the mode-acceleration method (:mod:`trainbridge.solvers.forces`):
the exact static load effect from the deck's influence line plus the dynamic
part of the modes. Rows gain ``max_bending_moment`` and ``min_bending_moment``
[N m, sagging positive] and ``max_shear_force`` [N, absolute], over the output
points; histories gain ``bending_moment_Nm`` and ``shear_force_N`` at the first.

A case of ``trainbridge run`` computes them by default wherever they exist (a beam deck or a
deck from a mode file with ``bridge.moment_file``, a model with time histories, one train);
``[output] forces = false`` leaves them out (they make a travelling-load sweep of a simply
supported span about five times slower, ``benchmarks/bench_forces.py``). A case that asks for
them where they do not exist is told why. The Python API computes them with
``AnalysisOptions(forces=True)``. Structures without a beam model (modes from a file
without a moment file, decks with torsion) and models without histories give no load effects:
the row keys are absent and :func:`unavailable` says why.

Accuracy: in sweeps of constant loads (travelling loads) the extrema are located on the exact
solution (:func:`~trainbridge.solvers.forces.passage_extrema`); the interaction models (SIM,
DIM) give their contact forces at the passage's time steps, and their load effects are sampled
there (modal part exact for a modal force linear between the steps; the static part's peaks, when an
axle stands on a reading point, fall between steps: below the exact peaks by at most
``sum P |dI/dx| V dt``, first order in the step ``dt``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..solvers.forces import load_effects, unavailable, unavailable_reason
from ..trains.axles import AxleTrain


def note(case, model) -> str | None:
    """The one line of ``run`` about missing load effects of a deck from a mode file (whose
    moments need ``bridge.moment_file``); else ``None``. (``[output] forces = true`` where they
    cannot be computed is refused when the case is read.)"""
    raw = getattr(case, "raw", None)
    out = raw.get("output") if isinstance(raw, dict) else None
    from_file = hasattr(case.bridge, "table") and hasattr(case.bridge, "positions")
    if not from_file or (isinstance(out, dict) and out.get("forces") is False):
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
    pts = reading_points(bridge, options)
    effects = sweep_effects(bridge, train, speeds, model, options, pts, extrema_plan(bridge, model, pts))
    return [{**row, **eff.row_fields()} for row, eff in zip(rows, effects)]


def rows_from_passages(bridge, train, speeds, options, model, progress=None) -> list[dict] | None:
    """Rows (one per speed [m/s]) with their load effects from one passage per speed, its row and
    its contact forces, on numba's threads, where the model's passages give its sweep's rows to
    the last bit under this contact law (the registry's ``rows_from_passages``: the interaction
    models in permanent contact); ``None`` where the sweep's own rows are needed (then
    :func:`add_to_rows`)."""
    if options.contact not in model.rows_from_passages or unavailable(bridge, model) is not None:
        return None
    from ..solvers._compile import in_threads

    pts = reading_points(bridge, options)
    simulate = model.load_passage("model")
    opts = dataclasses.replace(options, forces=False)
    rows = [None] * len(speeds)

    def one(j):
        result = simulate(bridge, train, float(speeds[j]), opts)
        rows[j] = {**result.row(), **passage_effects(bridge, result, pts).row_fields()}

    in_threads(one, len(speeds), progress=progress)
    return rows


def sweep_effects(bridge, train, speeds, model, options, points_m, plan=None) -> list:
    """:func:`speed_effects` at every speed [m/s] (constant loads: one
    :meth:`~trainbridge.solvers.forces.ExtremaPlan.sweep`)."""
    if plan is not None and isinstance(train, AxleTrain):
        return plan.sweep(train, speeds)
    from ..solvers._compile import in_threads

    out = [None] * len(speeds)

    def one(j):  # a passage with its histories (its kernel releases the GIL), then its effects
        out[j] = speed_effects(bridge, train, float(speeds[j]), model, options, points_m)

    in_threads(one, len(speeds))
    return out


def extrema_plan(bridge, model, points_m):
    """The :class:`~trainbridge.solvers.forces.ExtremaPlan` of the exact extrema of constant loads
    at ``points_m`` [m], or ``None`` where the model's passages give the load effects."""
    from ..structures.influence import BeamInfluence

    if not model.constant_loads or BeamInfluence.of(bridge) is None:
        return None
    from ..solvers.forces import ExtremaPlan

    return ExtremaPlan.of(bridge, points_m)


def speed_effects(bridge, train, speed, model, options, points_m, plan=None):
    """Load effects at ``points_m`` [m] of one passage, for their extrema: constant loads by
    :func:`~trainbridge.solvers.forces.passage_extrema` (exact extrema, no history built; ``plan``
    from :func:`extrema_plan` for the same points), else from the model's passage and its contact
    forces (their histories on the passage's time grid)."""
    from ..options import AnalysisOptions

    if plan is None and isinstance(train, AxleTrain):
        plan = extrema_plan(bridge, model, points_m)
    if plan is not None and isinstance(train, AxleTrain):
        return plan.extrema(train, speed)
    simulate = model.load_passage("model")
    opts = dataclasses.replace(options or AnalysisOptions(), forces=False)
    return passage_effects(bridge, simulate(bridge, train, speed, opts), points_m)


LOAD_EFFECT_STEP_KMH = 5.0
"""Speed step [km/h] of the load-effect sweep of the check (at least the check's own step)."""


def check_points(bridge) -> dict:
    """Reading points [m] of the check's load effects: ``{"midspan": [...], "support": [...]}``
    (the middle of every span, every interior support)."""
    from ..structures.influence import BeamInfluence

    nodes = BeamInfluence.of(bridge).nodes
    return {"midspan": [float(x) for x in 0.5 * (nodes[1:] + nodes[:-1])],
            "support": [float(x) for x in nodes[1:-1]]}


def check_load_effects(bridge, trains, speeds, model, options, phi_static,
                       phi_irregularity, step_kmh: float = LOAD_EFFECT_STEP_KMH) -> dict | None:
    """phi'dyn of the bending moments and the design load effect of EN 1991-2 6.4.6.5(3).

    For every train and speed (the check's speeds, thinned to ``step_kmh``): the passage's
    moment history at the midspans (largest sagging) and over the interior supports (most
    hogging), divided by the same train's static crawl; ``phi'dyn = max ratio - 1``.
    Design load effect ``max(Phi x LM71, (1 + phi'dyn + phi''/2) x the train's static effect)``
    (``phi_irregularity`` = ``phi''/2`` or ``phi''`` by the maintenance), per point kind, with
    the largest static effect of the trains.
    ``None`` when the structure has no beam model.
    """
    from ..models import get_model
    from ..solvers.forces import lm71_moment, static_crawl
    from ..structures.influence import BeamInfluence

    if unavailable(bridge, get_model(model)) is not None or BeamInfluence.of(bridge) is None:
        return None  # the check's load effects need the static influence lines (LM71, crawl)
    pts = check_points(bridge)
    kinds = [k for k in ("midspan", "support") if pts[k]]
    allx = [x for k in kinds for x in pts[k]]
    v = np.asarray(speeds, float)
    dv_kmh = 3.6 * float(np.median(np.diff(v))) if v.size > 1 else step_kmh  # the last step may be short
    every = max(1, round(step_kmh / dv_kmh))
    v = np.unique(np.concatenate([v[::every], v[-1:]]))
    opts = dataclasses.replace(options, forces=False) if options is not None else None
    out = {"step_kmh": float(3.6 * np.median(np.diff(v))) if v.size > 1 else None, "speeds": int(v.size)}
    for kind in kinds:
        out[kind] = {"positions": pts[kind], "phi_dyn": 0.0, "governing_train": None,
                     "governing_speed_kmh": None, "static": 0.0}
    static = {}
    plan = extrema_plan(bridge, get_model(model), allx)
    for tr in trains:
        st = static_crawl(bridge, tr, allx)
        static[tr.name] = st
        for speed, eff in zip(v, sweep_effects(bridge, tr, v, get_model(model), opts, allx, plan)):
            col = 0
            for kind in kinds:
                n = len(pts[kind])
                sl = slice(col, col + n)
                col += n
                sign = 1.0 if kind == "midspan" else -1.0
                m_dyn = sign * eff.moment[:, sl]
                m_st = sign * st.moment[:, sl]
                ratio = float(np.max(m_dyn.max(axis=0) / np.maximum(m_st.max(axis=0), 1e-12)))
                if ratio - 1.0 > out[kind]["phi_dyn"] or out[kind]["governing_train"] is None:
                    out[kind].update(phi_dyn=max(ratio - 1.0, 0.0), governing_train=tr.name,
                                     governing_speed_kmh=float(speed * 3.6))
    for kind in kinds:
        sign = 1 if kind == "midspan" else -1
        sl = [allx.index(x) for x in pts[kind]]
        y_train = max(float(np.max(sign * static[t.name].moment[:, sl])) for t in trains)
        y_lm71 = max(sign * lm71_moment(bridge, x, sign) for x in pts[kind])
        dyn = (1.0 + out[kind]["phi_dyn"] + phi_irregularity) * y_train
        out[kind].update(static=sign * y_train, lm71=sign * y_lm71, lm71_design=sign * phi_static * y_lm71,
                         dynamic_design=sign * dyn, design=sign * max(phi_static * y_lm71, dyn),
                         governs="dynamic analysis" if dyn > phi_static * y_lm71 else "Phi x LM71")
    return out
