"""Fatigue damage of the bending stress at the reading point under a traffic of trains.

For every train type of the traffic (``[fatigue] traffic``): one passage at its
speed with the case's model, the bending moment history at the reading point
(``[output] position``) by the mode-acceleration method
(:mod:`trainbridge.solvers.forces`), the stress ``sigma = M / W`` [N/mm^2] with the
section modulus ``W`` [m^3], the stress ranges by rainflow counting (ASTM E1049-85
four-point rule, ``fatpack.find_rainflow_cycles``; the residue counted as half
cycles, 0.5 each) and the Palmgren-Miner damage on the endurance curve of
EN 1993-1-9 Fig. 7.1 (``fatpack.TriLinearEnduranceCurve``: detail category
``Delta sigma_C`` at 2e6 cycles, slope m = 3 down to the constant-amplitude limit at
5e6 cycles, m = 5 down to the cut-off at 1e8 cycles, no damage below it; partial
factors gamma_Ff = gamma_Mf = 1).

Damage per year ``sum_i n_i D_i x 365`` with ``n_i`` trains per day of type ``i``;
over the life ``x design_life_years``. Equivalent stress range ``Delta sigma_E,2``: the
constant range whose 2e6 cycles give the same damage on the same curve.

Static comparison (``lambda_method``): the same count on the static moment history of
each train (its crawl over the influence line) multiplied by the dynamic factor of
EN 1991-2 Annex D (D.2) for real trains, ``1 + 0.5 (phi' + 0.5 phi'')`` (phi', phi''
of Annex C with the determinant length and the first natural frequency of the deck).
This is the damage-equivalent route of EN 1993-2 9.5 without the lambda tables:
the traffic is the same, only the dynamics are replaced by the factor.

Units: SI inside (moments N m, W m^3); stresses and ranges in N/mm^2 (MPa) at the
interface, as EN 1993-1-9.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

DAYS_PER_YEAR = 365.0
REFERENCE_CYCLES = 2.0e6
"""Cycles of the detail category and of the equivalent stress range (EN 1993-1-9 7.1)."""

TRAFFIC_KEYS = ("train", "per_day", "speed_kmh")
FATIGUE_KEYS = ("traffic", "design_life_years", "section_modulus", "detail_category")


@dataclass(frozen=True)
class Traffic:
    """One train type of the traffic: library name, trains per day, speed [km/h]."""

    train: str
    per_day: float
    speed_kmh: float


@dataclass(frozen=True)
class FatigueSpec:
    """The ``[fatigue]`` table: traffic, design life [years], section modulus [m^3] at the
    reading point, detail category ``Delta sigma_C`` [N/mm^2]."""

    traffic: tuple
    design_life_years: float
    section_modulus: float
    detail_category: float


def _positive(field_: str, value, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(field_, f"expected a number, got {value!r}")
    if value < 0.0 or (value == 0.0 and not allow_zero):
        raise InputError(field_, f"must be {'non-negative' if allow_zero else 'positive'}, got {value!r}")
    return float(value)


def fatigue_spec_from_table(table) -> FatigueSpec:
    """Validate the ``[fatigue]`` table of a case (one line naming the field on bad input)."""
    from ..trains.library import speed_kmh as own_speed

    if not isinstance(table, dict):
        raise InputError("fatigue", "a fatigue case needs a [fatigue] table")
    for k in table:
        if k not in FATIGUE_KEYS:
            raise InputError(f"fatigue.{k}", f"unknown key {k!r} in [fatigue] ({', '.join(FATIGUE_KEYS)})")
    for k in ("section_modulus", "detail_category", "design_life_years", "traffic"):
        if k not in table:
            what = {"section_modulus": "the section modulus W [m3] at the reading point (stress = M / W)",
                    "detail_category": "the detail category of EN 1993-1-9 [N/mm2]",
                    "design_life_years": "the design life [years]",
                    "traffic": "the traffic, a list of {train, per_day, speed_kmh}"}[k]
            raise InputError(f"fatigue.{k}", f"missing: {what}")
    traffic = table["traffic"]
    if not isinstance(traffic, list) or not traffic:
        raise InputError("fatigue.traffic", "expected a non-empty list of {train, per_day, speed_kmh}")
    out = []
    for i, t in enumerate(traffic):
        f = f"fatigue.traffic[{i}]"
        if not isinstance(t, dict):
            raise InputError(f, f"expected a table {{train, per_day, speed_kmh}}, got {t!r}")
        for k in t:
            if k not in TRAFFIC_KEYS:
                raise InputError(f"{f}.{k}", f"unknown key {k!r} ({', '.join(TRAFFIC_KEYS)})")
        if "train" not in t or not isinstance(t["train"], str):
            raise InputError(f"{f}.train", "missing: the name of a train of the library")
        if "per_day" not in t:
            raise InputError(f"{f}.per_day", "missing: the number of these trains per day")
        per_day = _positive(f"{f}.per_day", t["per_day"], allow_zero=True)
        name = t["train"].strip().lower()
        try:
            from ..trains.library import axle_train

            axle_train(name)
        except InputError as exc:
            raise InputError(f"{f}.train", exc.reason) from None
        if "speed_kmh" in t:
            speed = _positive(f"{f}.speed_kmh", t["speed_kmh"])
        else:
            speed = own_speed(name)
            if speed is None:
                raise InputError(f"{f}.speed_kmh",
                                 f"missing: {name} has no speed of its own (only the fatigue trains do)")
        out.append(Traffic(name, per_day, speed))
    return FatigueSpec(
        traffic=tuple(out),
        design_life_years=_positive("fatigue.design_life_years", table["design_life_years"]),
        section_modulus=_positive("fatigue.section_modulus", table["section_modulus"]),
        detail_category=_positive("fatigue.detail_category", table["detail_category"]),
    )


# -- counting and damage ------------------------------------------------------------
def reversals(y) -> np.ndarray:
    """The turning points of ``y`` (first and last sample included, plateaus merged)."""
    y = np.asarray(y, float)
    if y.size < 2:
        return y.copy()
    keep = np.concatenate([[True], np.diff(y) != 0.0])
    y = y[keep]
    if y.size < 3:
        return y
    d = np.diff(y)
    turn = np.sign(d[1:]) != np.sign(d[:-1])
    return np.concatenate([[y[0]], y[1:-1][turn], [y[-1]]])


def rainflow(stress) -> tuple[np.ndarray, np.ndarray]:
    """Stress ranges and their counts: closed cycles 1, residue half cycles 0.5 (ASTM E1049)."""
    import fatpack

    r = reversals(stress)
    if r.size < 2:
        return np.zeros(0), np.zeros(0)
    cycles, residue = fatpack.find_rainflow_cycles(r)
    ranges, counts = [], []
    cycles = np.asarray(cycles, float)
    if cycles.ndim == 2 and cycles.size:
        ranges.append(np.abs(cycles[:, 1] - cycles[:, 0]))
        counts.append(np.ones(cycles.shape[0]))
    residue = np.asarray(residue, float)
    if residue.size >= 2:
        ranges.append(np.abs(np.diff(residue)))
        counts.append(np.full(residue.size - 1, 0.5))
    if not ranges:
        return np.zeros(0), np.zeros(0)
    return np.concatenate(ranges), np.concatenate(counts)


def endurance_curve(detail_category: float):
    """The EN 1993-1-9 curve of ``Delta sigma_C`` [N/mm^2] (fatpack ``TriLinearEnduranceCurve``)."""
    import fatpack

    return fatpack.TriLinearEnduranceCurve(float(detail_category))


def miner_damage(ranges, counts, detail_category: float) -> float:
    """Palmgren-Miner sum ``sum n_i / N(Delta sigma_i)`` on the EN 1993-1-9 curve."""
    ranges = np.asarray(ranges, float)
    if ranges.size == 0:
        return 0.0
    N = endurance_curve(detail_category).get_endurance(ranges)
    return float(np.sum(np.asarray(counts, float) / N))


def equivalent_stress_range(damage: float, detail_category: float, cycles: float = REFERENCE_CYCLES) -> float:
    """The constant range [N/mm^2] of which ``cycles`` cycles give ``damage`` on the same curve."""
    if damage <= 0.0:
        return 0.0
    c = endurance_curve(detail_category)
    n_needed = cycles / damage  # endurance N(S) the range must have
    if n_needed <= c.Nd:
        return float(c.Sc * (c.Nc / n_needed) ** (1.0 / c.m1))
    if n_needed <= c.Nl:
        return float(c.Sd * (c.Nd / n_needed) ** (1.0 / c.m2))
    return float(c.Sl)  # below the cut-off no range gives damage; report the cut-off limit


# -- the verification ---------------------------------------------------------------
@dataclass(frozen=True)
class TrainFatigue:
    """One train type: damage of one passage and the largest stress range [N/mm^2]."""

    name: str
    speed_kmh: float
    per_day: float
    damage_per_passage: float
    max_stress_range: float
    static_damage_per_passage: float = 0.0
    dynamic_factor: float = 1.0
    stress: np.ndarray | None = field(default=None, repr=False, compare=False)
    time: np.ndarray | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        return {"name": self.name, "speed_kmh": self.speed_kmh, "per_day": self.per_day,
                "damage_per_passage": self.damage_per_passage, "max_stress_range": self.max_stress_range}


def _totals(spec: FatigueSpec, per_passage) -> tuple[float, float, float]:
    per_year = DAYS_PER_YEAR * sum(t.per_day * d for t, d in zip(spec.traffic, per_passage))
    life = per_year * spec.design_life_years
    return per_year, life, equivalent_stress_range(life, spec.detail_category)


@dataclass(frozen=True)
class FatigueResult:
    """Damage over the life and per year, ``Delta sigma_E,2`` [N/mm^2], per train, the static route."""

    spec: FatigueSpec
    position_m: float
    model: str
    trains: tuple
    damage: float
    damage_per_year: float
    equivalent_stress_range: float
    governing_train: str
    lambda_method: dict

    def to_dict(self) -> dict:
        return {
            "damage": self.damage,
            "damage_per_year": self.damage_per_year,
            "equivalent_stress_range": self.equivalent_stress_range,
            "governing_train": self.governing_train,
            "trains": [t.to_dict() for t in self.trains],
            "lambda_method": self.lambda_method,
            "position_m": self.position_m,
            "model": self.model,
            "section_modulus": self.spec.section_modulus,
            "detail_category": self.spec.detail_category,
            "design_life_years": self.spec.design_life_years,
        }


def annex_d_factor(bridge, speed: float) -> float:
    """``1 + 0.5 (phi' + 0.5 phi'')`` of EN 1991-2 Annex D (D.2) at ``speed`` [m/s]."""
    from ..codes import en1991_2 as ec

    spans = getattr(bridge, "spans", None)
    l_phi = ec.determinant_length(spans if spans is not None else [bridge.length])
    n0 = float(bridge.omegas[0]) / (2.0 * math.pi)
    return 1.0 + 0.5 * (ec.phi_prime(speed, l_phi, n0) + 0.5 * ec.phi_double_prime(speed, l_phi, n0))


def fatigue(bridge, spec: FatigueSpec, model: str = "moving-loads", options=None) -> FatigueResult:
    """Fatigue verification of the bending stress at the reading point of ``options``."""
    from ..models import get_model
    from ..options import AnalysisOptions
    from ..solvers.forces import static_crawl
    from ..trains.library import axle_train
    from ..trains.resolve import resolve_train
    from .load_effects import passage_effects, unavailable
    from .passage import passage

    opts = options or AnalysisOptions()
    m = get_model(model, "train.model")
    why = unavailable(bridge, m)
    if why is not None:
        raise InputError("bridge", f"no bending moments for the fatigue verification: {why}")
    from ..structures.influence import BeamInfluence

    if BeamInfluence.of(bridge) is None:
        raise InputError("bridge", "the fatigue verification needs a simply supported or continuous deck "
                         "(the static route crawls the trains over its influence line)")
    trains = []
    for i, t in enumerate(spec.traffic):  # every train in the model's form before any passage
        try:
            trains.append(resolve_train(t.train, m.train_kind))
        except InputError as exc:
            raise InputError(f"fatigue.traffic[{i}].train", f"{t.train} with model {m.name}: {exc.reason}") from None
    x = float(opts.position) * float(bridge.length)
    W = spec.section_modulus
    rows = []
    from ..trains.library import speed_kmh as own_speed

    speeds = []
    for i, t in enumerate(spec.traffic):  # None: the type's own speed (EN 1991-2 Annex D)
        kmh = t.speed_kmh if t.speed_kmh is not None else own_speed(t.train)
        if kmh is None:
            raise InputError(f"fatigue.traffic[{i}].speed_kmh", f"missing: {t.train} has no speed of its own")
        speeds.append(float(kmh))
    for t, tr, kmh in zip(spec.traffic, trains, speeds):
        v = kmh / 3.6
        res = passage(bridge, tr, v, model, opts)
        m = passage_effects(bridge, res, [x]).moment[:, 0]
        sigma = m / W / 1e6  # N/mm^2
        S, n = rainflow(sigma)
        d = miner_damage(S, n, spec.detail_category)
        ms = static_crawl(bridge, axle_train(t.train), [x]).moment[:, 0]
        phi = annex_d_factor(bridge, v)
        Ss, ns = rainflow(ms * phi / W / 1e6)
        rows.append(TrainFatigue(t.train, kmh, t.per_day, d, float(S.max()) if S.size else 0.0,
                                 miner_damage(Ss, ns, spec.detail_category), phi, sigma, res.time))
    per_year, life, de2 = _totals(spec, [r.damage_per_passage for r in rows])
    s_year, s_life, s_de2 = _totals(spec, [r.static_damage_per_passage for r in rows])
    share = [r.per_day * r.damage_per_passage for r in rows]
    governing = rows[int(np.argmax(share))].name if max(share) > 0.0 else rows[int(np.argmax(
        [r.max_stress_range for r in rows]))].name
    lam = {
        "damage": s_life, "damage_per_year": s_year, "equivalent_stress_range": s_de2,
        "dynamic_factors": {r.name: r.dynamic_factor for r in rows},
        "method": "static crawl x (1 + 0.5 (phi' + 0.5 phi'')), EN 1991-2 Annex D",
    }
    return FatigueResult(spec, x, model, tuple(rows), life, per_year, de2, governing, lam)
