"""Case kind ``"passage"``: one train at one speed over one bridge, parameters named as in
a case file (``bridge.<key>``, ``train.name`` or ``train.file``, ``train.model``,
``analysis.<key>``, ``output.position`` or ``output.positions``, ``track.<key>``) plus ``speed_kmh`` [km/h] and
optionally ``axles`` (axle numbers whose own minimum ``F/P`` is added to the results)."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from ...errors import InputError, check_positive

TABLES = ("bridge", "train", "analysis", "output", "track")
"""Case-file tables a passage parameter may belong to (``<table>.<key>``)."""
SCALARS = ("speed_kmh", "axles")
"""Passage parameters outside the tables."""


def _split(params: dict) -> dict:
    tables: dict[str, dict] = {t: {} for t in TABLES}
    top = {}
    for name, value in params.items():
        head, _, rest = name.partition(".")
        if rest and head in tables:
            tables[head][rest] = value
        elif not rest and name in SCALARS:
            top[name] = value
        else:
            raise InputError(
                name,
                "unknown parameter of a passage case (use bridge.*, train.*, "
                "analysis.*, output.*, track.*, speed_kmh, axles)",
            )
    if "speed_kmh" not in top:
        raise InputError("speed_kmh", "missing (needed by every passage case)")
    return {**tables, **top}


@functools.lru_cache(maxsize=64)
def _train(spec: str, is_file: bool, model: str):
    """Resolved train, cached per process: building the Eurostar DIM costs more than a
    passage, and every case of a study would otherwise rebuild it. Trains are immutable."""
    from ...trains.resolve import resolve_train

    return resolve_train(Path(spec) if is_file else spec, model)


def _resolve_train(t: dict, model: str, base_dir):
    unknown = sorted(set(t) - {"name", "file", "model"})
    if unknown:
        raise InputError(f"train.{unknown[0]}", "unknown key (expected name, file, model)")
    if ("name" in t) == ("file" in t):
        raise InputError("train.name", "give exactly one of train.name and train.file")
    for k in ("name", "file"):
        if isinstance(t.get(k), list):
            raise InputError(f"train.{k}", "one train per case: put several trains in [grid]")
        if k in t and not isinstance(t[k], str):
            raise InputError(f"train.{k}", f"expected a string, got {t[k]!r}")
    if "file" in t:
        f = Path(t["file"])
        return _train(str(f if f.is_absolute() else Path(base_dir) / f), True, model)
    if t["name"].strip().lower() == "hslm-a":
        raise InputError("train.name", "one train per case: list hslm-a1 .. hslm-a10 in [grid]")
    return _train(t["name"], False, model)


def _axles(value, train) -> list[int]:
    from ..dimensionless import _is_integer

    axles = [value] if isinstance(value, (int, float)) else value
    if not isinstance(axles, list):
        raise InputError("axles", f"expected a list of axle numbers, got {value!r}")
    n = int(np.asarray(train.positions).size)
    for a in axles:
        if not _is_integer(a) or not 1 <= int(a) <= n:
            raise InputError("axles", f"axle {a!r} is not one of the train's axles 1..{n}")
    return [int(a) for a in axles]


def _check_time_step(bridge, train, speed: float, model: str, options) -> None:
    """The solvers' checks of the time step, made here before any case runs.

    A step given in ``analysis.time_step`` is refused when the passage would
    need more time steps than the solvers accept (``trainbridge.solvers.coupled.MAX_STEPS``,
    over the window ``t_end = (d_N + L)/V + 2/n0``); for the coupled models with
    permanent contact the solver's own step rules (too large a step) apply too.
    """
    from ...models import get_model
    from ...solvers import coupled
    from ...solvers.moving_loads import analysis_duration

    m = get_model(model)
    h = options.time_step
    if h is not None and m.histories:
        n = analysis_duration(bridge, train, speed) / h
        if n > coupled.MAX_STEPS:
            raise InputError(
                "analysis.time_step",
                f"{h:g} s would need {n:.3g} time steps at {speed * 3.6:.6g} km/h "
                f"(limit {coupled.MAX_STEPS:g}); use a larger step",
            )
    if m.train_kind in ("sim", "dim") and options.contact == "permanent":
        step = coupled._time_step(bridge, train, speed, options)
        coupled._check_steps(bridge, train, speed, step)


def objects(params: dict, base_dir="."):
    """Objects of one passage case: ``(bridge, train, speed [m/s], model, options, axles)``.

    Validated by the case-file parser; the ``[train]`` table is checked
    here and resolved through a per-process cache; the time step is checked as
    the solver will check it.
    """
    from ...io.case import parse_case
    from ...trains.resolve import canonical_model

    c = _split(params)
    data = {t: dict(c[t]) for t in TABLES if c[t] and t != "train"}
    if "bridge" in data and isinstance(data["bridge"].get("damping"), tuple):
        data["bridge"]["damping"] = list(data["bridge"]["damping"])
    data["speeds"] = {"values": [check_positive("speed_kmh", c["speed_kmh"])]}
    case = parse_case(data, base_dir, command="check")  # [train] handled below
    if case.bridge is None:
        raise InputError("bridge.damping", "missing")
    model = canonical_model(c["train"].get("model", "moving-loads"), "train.model")
    train = _resolve_train(c["train"], model, base_dir)
    axles = _axles(c.get("axles", []), train)
    speed = float(case.speeds[0])
    _check_time_step(case.bridge, train, speed, model, case.options)
    return case.bridge, train, speed, model, case.options, axles


def _check_cost(bridge, train, speed, model, options, limits) -> None:
    """The cost estimate of the passage within ``limits``, as ``passage()`` (a model with
    time histories) or ``sweep()`` (one without) checks it."""
    from ...models import get_model
    from ..cost import check_limits

    check_limits(bridge, [train], [speed], model, options, history=get_model(model).histories,
                 **(limits or {}))


def validate(params: dict, limits: dict | None = None) -> None:
    """Build the case's objects and check them and their cost, without running the passage."""
    bridge, train, speed, model, options, _ = objects(params)
    _check_cost(bridge, train, speed, model, options, limits)


def run(params: dict, limits: dict | None = None) -> dict:
    """The result row of the passage (docs/results.md), plus ``min_contact_force_ratio_axle_<k>``."""
    from ...models import get_model
    from ..passage import passage

    bridge, train, speed, model, options, axles = objects(params)
    several = options.positions is not None and len(options.positions) > 1
    if not get_model(model).histories or several:
        # one sweep row: envelope estimates (no time history), or the maxima over several
        # output points (a passage's histories, hence its row, are those of the first point)
        _check_cost(bridge, train, speed, model, options, limits)
        sweep = get_model(model).load_sweep()
        row = dict(sweep(bridge, train, np.array([speed]), options, None)[0])
        if axles and get_model(model).histories:
            res = passage(bridge, train, speed, model, options, **(limits or {}))
            for a in axles:  # contact forces do not depend on where the deck is read
                row[f"min_contact_force_ratio_axle_{a}"] = res.axle_min_contact_force_ratio(a)
        for a in axles:
            row.setdefault(f"min_contact_force_ratio_axle_{a}", 1.0)
    else:
        res = passage(bridge, train, speed, model, options, **(limits or {}))
        row = res.row()
        for a in axles:
            row[f"min_contact_force_ratio_axle_{a}"] = res.axle_min_contact_force_ratio(a)
    return {k: (v.item() if hasattr(v, "item") else v) for k, v in row.items()}
