"""User DIM trains from TOML: consists of conventional and articulated cars (schema in docs/train-files.md).

A DIM train file has a top-level ``name`` and a ``cars`` array of tables, front
to rear. Each entry is one *unit* that does not interact with the others
(the paper, §2: "power cars do not interact with passenger cars"):

* ``type = "conventional"``: a car-body on two bogies (paper Fig. 3, power car).
  Keys ``body_mass`` [kg], ``body_inertia`` [kg m^2], ``front_arm`` and
  ``rear_arm`` [m] (car-body centre of gravity to front/rear bogie centre),
  ``bogie`` (one table for both bogies) or ``bogies`` (two tables), optional
  ``count`` (repeat the car, default 1) and ``gap``.
* ``type = "articulated"``: ``n`` car-bodies on ``n + 1`` bogies, adjacent
  bodies pinned above their shared bogie. Keys ``bodies`` (array of
  tables with ``mass``, ``inertia``, ``front_arm``, ``rear_arm``) and
  ``bogie`` (one table) or ``bogies`` (``n + 1`` tables), optional ``gap``.

A bogie table has ``mass`` [kg], ``inertia`` [kg m^2], ``wheelbase`` [m],
``wheelset_mass`` [kg], ``primary_stiffness`` [N/m] and ``primary_damping``
[N s/m] per axle, ``secondary_stiffness`` [N/m] and ``secondary_damping``
[N s/m] per bogie. ``gap`` [m] is the distance from the last wheel of the
previous unit to the first wheel of this one (default 0 for the first
unit; required for the others). The first wheel of the train is at 0 m.
Static axle loads follow from the statics of the assembled model.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError, check_finite, check_nonnegative, check_positive
from .assembly import Assembly, articulated_ensemble, conventional_car

BOGIE_KEYS = ("mass", "inertia", "wheelbase", "wheelset_mass", "primary_stiffness", "primary_damping",
              "secondary_stiffness", "secondary_damping")
BODY_KEYS = ("mass", "inertia", "front_arm", "rear_arm")
CONVENTIONAL_KEYS = ("type", "body_mass", "body_inertia", "front_arm", "rear_arm", "bogie", "bogies",
                     "count", "gap", "name")
ARTICULATED_KEYS = ("type", "bodies", "bogie", "bogies", "gap", "name")
TOP_KEYS = ("name", "cars", "description")


@dataclass(frozen=True)
class _Car:
    """Car-body data and bogie data in the attribute names the assembly helpers use."""

    front_arm: float
    rear_arm: float
    body_mass: float
    body_inertia: float
    wheelbase: float = 0.0
    bogie_mass: float = 0.0
    bogie_inertia: float = 0.0
    wheelset_mass: float = 0.0
    primary_stiffness: float = 0.0
    primary_damping: float = 0.0
    secondary_stiffness: float = 0.0
    secondary_damping: float = 0.0


def _table(field: str, value) -> dict:
    if not isinstance(value, dict):
        raise InputError(field, f"expected a table, got {value!r}")
    return value


def _keys(field: str, table: dict, allowed, required=()):
    for k in table:
        if k not in allowed:
            raise InputError(field, f"unknown key {k!r} (allowed: {', '.join(allowed)})")
    for k in required:
        if k not in table:
            raise InputError(f"{field}.{k}", "missing")


def _num(field, value, kind="positive"):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(field, f"expected a number, got {value!r}")
    return {"positive": check_positive, "nonnegative": check_nonnegative, "finite": check_finite}[kind](field, value)


def _bogie(field: str, value) -> dict:
    t = _table(field, value)
    _keys(field, t, BOGIE_KEYS, BOGIE_KEYS)
    out = {}
    for k in BOGIE_KEYS:
        kind = "nonnegative" if k in ("wheelset_mass", "primary_damping", "secondary_damping") else "positive"
        out[k] = _num(f"{field}.{k}", t[k], kind)
    return out


def _bogies(field: str, car: dict, n: int) -> list[dict]:
    if ("bogie" in car) == ("bogies" in car):
        raise InputError(f"{field}.bogie", "give exactly one of 'bogie' (one table for all) and 'bogies' (a list)")
    if "bogie" in car:
        return [_bogie(f"{field}.bogie", car["bogie"])] * n
    lst = car["bogies"]
    if not isinstance(lst, list) or len(lst) != n:
        raise InputError(f"{field}.bogies", f"expected a list of {n} bogie tables")
    return [_bogie(f"{field}.bogies[{i}]", b) for i, b in enumerate(lst)]


def _column(body: dict, bogie: dict) -> _Car:
    return _Car(body["front_arm"], body["rear_arm"], body["mass"], body["inertia"], bogie["wheelbase"],
                bogie["mass"], bogie["inertia"], bogie["wheelset_mass"], bogie["primary_stiffness"],
                bogie["primary_damping"], bogie["secondary_stiffness"], bogie["secondary_damping"])


def dim_assembly(data: dict, path=None) -> Assembly:
    """The :class:`~trainbridge.trains.assembly.Assembly` of a parsed DIM train file ``data``."""
    where = f" in {Path(path).name}" if path is not None else ""
    if not isinstance(data, dict):
        raise InputError("train.file", "a train file must be a TOML table")
    for k in data:
        if k not in TOP_KEYS:
            raise InputError("train.file", f"unknown key {k!r}{where} (a DIM train file has name, cars)")
    name = data.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputError("train.name", f"must be a non-empty string{where}, got {name!r}")
    cars = data.get("cars")
    if not isinstance(cars, list) or not cars:
        raise InputError("train.cars", f"expected a non-empty array of tables [[cars]]{where}")
    asm = Assembly(name.strip())
    last_wheel = None  # position of the last wheel so far [m]
    unit = 0
    for i, raw in enumerate(cars):
        field = f"train.cars[{i}]"
        car = _table(field, raw)
        kind = car.get("type")
        if kind not in ("conventional", "articulated"):
            raise InputError(f"{field}.type", f"must be 'conventional' or 'articulated', got {kind!r}")
        allowed = CONVENTIONAL_KEYS if kind == "conventional" else ARTICULATED_KEYS
        _keys(field, car, allowed)
        if "gap" in car:
            gap = _num(f"{field}.gap", car["gap"], "nonnegative")
        elif last_wheel is None:
            gap = 0.0
        else:
            raise InputError(f"{field}.gap", "missing (distance from the previous unit's last wheel [m])")
        label = car.get("name", f"car{i + 1}")
        if not isinstance(label, str):
            raise InputError(f"{field}.name", f"expected a string, got {label!r}")
        if kind == "conventional":
            _keys(field, car, allowed, ("body_mass", "body_inertia", "front_arm", "rear_arm"))
            body = {"mass": _num(f"{field}.body_mass", car["body_mass"]),
                    "inertia": _num(f"{field}.body_inertia", car["body_inertia"]),
                    "front_arm": _num(f"{field}.front_arm", car["front_arm"]),
                    "rear_arm": _num(f"{field}.rear_arm", car["rear_arm"])}
            bogies = _bogies(field, car, 2)
            count = car.get("count", 1)
            if isinstance(count, bool) or not isinstance(count, int) or count < 1:
                raise InputError(f"{field}.count", f"must be a positive integer, got {count!r}")
            if count > 1 and "gap" not in car:
                raise InputError(f"{field}.gap", "missing (needed between repeated cars, count > 1)")
            for rep in range(count):
                start = 0.0 if last_wheel is None else last_wheel + gap
                front_centre = start + bogies[0]["wheelbase"] / 2.0
                unit += 1
                nm = label if count == 1 else f"{label}.{rep + 1}"
                _conventional(asm, nm, front_centre, body, bogies)
                last_wheel = front_centre + body["front_arm"] + body["rear_arm"] + bogies[1]["wheelbase"] / 2.0
        else:
            _keys(field, car, allowed, ("bodies",))
            bl = car["bodies"]
            if not isinstance(bl, list) or not bl:
                raise InputError(f"{field}.bodies", "expected a non-empty array of car-body tables")
            bodies = []
            for j, b in enumerate(bl):
                bf = f"{field}.bodies[{j}]"
                bt = _table(bf, b)
                _keys(bf, bt, BODY_KEYS, BODY_KEYS)
                bodies.append({k: _num(f"{bf}.{k}", bt[k]) for k in BODY_KEYS})
            bogies = _bogies(field, car, len(bodies) + 1)
            start = 0.0 if last_wheel is None else last_wheel + gap
            front_centre = start + bogies[0]["wheelbase"] / 2.0
            unit += 1
            cols = [_column(b, bogies[0]) for b in bodies]
            bcols = [_column(bodies[0], bg) for bg in bogies]
            articulated_ensemble(asm, label, front_centre, cols, bcols)
            length = sum(b["front_arm"] + b["rear_arm"] for b in bodies)
            last_wheel = front_centre + length + bogies[-1]["wheelbase"] / 2.0
    return asm


def _conventional(asm, name, front_centre, body, bogies):
    # conventional_car takes one column for both bogies; different bogies are built by hand here
    if bogies[0] == bogies[1]:
        conventional_car(asm, name, front_centre, _column(body, bogies[0]))
        return
    from .assembly import bogie as make_bogie

    c_body = front_centre + body["front_arm"]
    rear_centre = c_body + body["rear_arm"]
    cb = asm.rigid_body(f"{name}.body", body["mass"], body["inertia"], c_body, role="car-body")
    for j, (c, bd) in enumerate(zip((front_centre, rear_centre), bogies)):
        bg = make_bogie(asm, f"{name}.bogie{j + 1}", c, bd["mass"], bd["inertia"], bd["wheelbase"],
                        bd["wheelset_mass"], bd["primary_stiffness"], bd["primary_damping"])
        asm.suspension(cb.at(c), bg.point, bd["secondary_stiffness"], bd["secondary_damping"],
                       name=f"{name}.secondary{j + 1}")


def load_dim_train(data: dict, path=None):
    """A :class:`~trainbridge.trains.vehicle.Vehicle` (model ``"dim"``) from a parsed DIM train file.

    ``data`` is the TOML table (schema in the module docstring and docs/train-files.md), ``path``
    the file it came from (for messages). Raises :class:`InputError` naming ``train.cars[i].key``.
    """
    return dim_assembly(data, path).build(model="dim")
