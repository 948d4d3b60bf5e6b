"""Built-in trains (axle layouts and static loads).

Interaction models (SIM, DIM) of the same trains live in
:mod:`trainbridge.trains.eurostar` and :mod:`trainbridge.trains.sim`.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_positive
from ..units import GRAVITY
from . import eurostar_data as E
from .axles import AxleTrain
from .fatigue_trains import NAMES as FATIGUE

HSLM_A = {
    # n: (N coaches, D coach length [m], d bogie axle spacing [m], P axle load [kN])
    1: (18, 18.0, 2.0, 170.0),
    2: (17, 19.0, 3.5, 200.0),
    3: (16, 20.0, 2.0, 180.0),
    4: (15, 21.0, 3.0, 190.0),
    5: (14, 22.0, 2.0, 170.0),
    6: (13, 23.0, 2.0, 180.0),
    7: (13, 24.0, 2.0, 190.0),
    8: (12, 25.0, 2.5, 190.0),
    9: (11, 26.0, 2.0, 210.0),
    10: (11, 27.0, 2.0, 210.0),
}
"""EN 1991-2:2003 Annex E, Table E.1: the ten HSLM-A universal trains."""


def hslm_a(number: int) -> AxleTrain:
    """HSLM-A universal dynamic train ``A<number>`` (EN 1991-2:2003, Annex E, Table E.1, Fig. E.1).

    Power car axles at 0, 3, 14 and 17 m; end-coach bogie at 20.525 m and
    20.525 + d; N + 1 shared (Jacobs) bogies centred at D + 18.7625 + j D,
    j = 0..N, axles at centre -/+ d/2; the rear half mirrors the front.
    ``2N + 14`` axles, ``(N + 2) D + 37.525`` m from first to last axle.
    """
    if number not in HSLM_A:
        raise InputError("train.name", f"HSLM-A{number} does not exist (A1..A10)")
    n, coach, d, load_kn = HSLM_A[number]
    front = [0.0, 3.0, 14.0, 17.0, 20.525, 20.525 + d]
    for j in range(n + 1):
        centre = coach + 18.7625 + j * coach
        front += [centre - d / 2.0, centre + d / 2.0]
    # the rear end (end coach bogie + power car) mirrors the front end
    length = (n + 2) * coach + 37.525
    rear = [length - p for p in reversed(front[:6])]
    positions = np.array(front + rear)
    loads = np.full(positions.size, load_kn * 1e3)
    return AxleTrain(f"hslm-a{number}", positions, loads)


def _eurostar_layout():
    """Bogie centres [m] (behind axle 1) and the data column of each bogie, front to rear.

    Returns a list of ``(centre, kind)`` with kind ``"power"`` or a
    :class:`~trainbridge.trains.eurostar_data.CarData` for passenger bogies,
    plus, per ensemble, the list of bogie centres.
    """
    b = E.POWER_CAR.wheelbase
    power1 = [b / 2.0, b / 2.0 + 2 * E.POWER_CAR.front_arm]
    spacing = E.FIRST_CAR.front_arm + E.FIRST_CAR.rear_arm  # 18.7 m for every car
    start1 = power1[-1] + b / 2.0 + E.GAP_POWER_PASSENGER + b / 2.0
    ens1 = [start1 + j * spacing for j in range(E.N_INTERMEDIATE + 3)]
    start2 = ens1[-1] + b / 2.0 + E.GAP_ENSEMBLES + b / 2.0
    ens2 = [start2 + j * spacing for j in range(E.N_INTERMEDIATE + 3)]
    p2 = ens2[-1] + b / 2.0 + E.GAP_POWER_PASSENGER + b / 2.0
    power2 = [p2, p2 + 2 * E.POWER_CAR.front_arm]
    return power1, ens1, ens2, power2


def eurostar_bogie_centres() -> dict[str, list[float]]:
    """Bogie centre positions [m] behind axle 1 of the Eurostar, by vehicle group.

    Keys ``power1``, ``ensemble1``, ``ensemble2``, ``power2``; axles are at
    centre -/+ b/2 (b = 3 m).
    """
    p1, e1, e2, p2 = _eurostar_layout()
    return {"power1": p1, "ensemble1": e1, "ensemble2": e2, "power2": p2}


def eurostar_static_bogie_loads() -> dict[str, list[float]]:
    """Static load [N] carried by each bogie's pair of axles (bogie + wheelsets + body share).

    Car-bodies rest on their two bogies (power car: midway; articulated cars:
    pinned at the shared bogies), so each body's weight splits by the lever rule.
    """
    g = GRAVITY
    pc = E.POWER_CAR
    power = [(pc.body_mass / 2 + pc.bogie_mass + 2 * pc.wheelset_mass) * g] * 2
    cars = E.ensemble_cars()
    bogies = E.ensemble_bogies()
    share = np.zeros(len(bogies))
    for j, car in enumerate(cars):
        span = car.front_arm + car.rear_arm
        share[j] += car.body_mass * car.rear_arm / span
        share[j + 1] += car.body_mass * car.front_arm / span
    ens = [(share[j] + bg.bogie_mass + 2 * bg.wheelset_mass) * g for j, bg in enumerate(bogies)]
    return {"power1": power, "ensemble1": ens, "ensemble2": ens, "power2": power}


def eurostar() -> AxleTrain:
    """Eurostar (Museros, Castillo-Linares & Alarcón 2004, Fig. 3 and Table 1).

    Formation: power car, two ensembles of nine articulated passenger cars on
    ten bogies each, power car: 48 axles, 386.67 m from first to last axle,
    698.5 t. Axle loads follow from the static equilibrium of the DIM data
    (g = 9.81 m/s^2): 153.8 kN x4, 152.1 x2, 141.9 x2, 143.3 x12, 140.5 x2,
    111.0 x2 for axles 1-24, the pattern repeated for 25-48.
    """
    centres = eurostar_bogie_centres()
    loads = eurostar_static_bogie_loads()
    half = E.POWER_CAR.wheelbase / 2.0
    pos, p = [], []
    for key in ("power1", "ensemble1", "ensemble2", "power2"):
        for c, w in zip(centres[key], loads[key]):
            pos += [c - half, c + half]
            p += [w / 2.0, w / 2.0]
    return AxleTrain("eurostar", np.array(pos) - pos[0], np.array(p))


def theoretical(n_axles: int = 15, spacing: float = 18.7, load: float = 150e3) -> AxleTrain:
    """The paper's theoretical train (Museros et al. 2004, §3): ``n_axles`` equal loads at ``spacing`` [m].

    ``load`` is the axle load [N].
    """
    if isinstance(n_axles, bool) or int(n_axles) != n_axles or n_axles < 1:
        raise InputError("train.axles", f"must be a positive integer, got {n_axles!r}")
    spacing = check_positive("train.spacing", spacing)
    load = check_positive("train.load", load)
    n = int(n_axles)
    return AxleTrain(f"theoretical-{n}", np.arange(n) * spacing, np.full(n, load))


REAL = ("ice2", "talgo350", "ave-s103", "ave-s100")
"""Names of the real trains of :mod:`trainbridge.trains.real`."""

BUILTIN = ("eurostar",) + tuple(f"hslm-a{i}" for i in range(1, 11)) + REAL + FATIGUE
"""Names of the built-in trains in case files (and ``"hslm-b"``, which needs the span)."""

SOURCES = {
    "eurostar": "Museros, Castillo-Linares & Alarcon (2004), Fig. 3 and Table 1",
    **{f"hslm-a{i}": "EN 1991-2:2003 Annex E, Table E.1 and Fig. E.1" for i in range(1, 11)},
}
"""Short source of each built-in train (real trains: :mod:`trainbridge.trains.real`)."""


def axle_train(name: str, *, span=None, forces=None, spacing=None) -> AxleTrain:
    """A built-in train by name (case-insensitive).

    ``eurostar``, ``hslm-a1`` .. ``hslm-a10``, the real trains of
    :data:`REAL`, or ``hslm-b``, which needs the ``span`` [m] and the number
    of ``forces`` and their ``spacing`` [m] read for that span from
    EN 1991-2's figure (see :mod:`trainbridge.trains.hslm_b`).
    """
    key = str(name).strip().lower()
    if key == "eurostar":
        return eurostar()
    if key.startswith("hslm-a") and key[6:].isdigit() and int(key[6:]) in HSLM_A:
        return hslm_a(int(key[6:]))
    if key in REAL:
        from .real import REAL_TRAINS

        return REAL_TRAINS[key][0]()
    if key in FATIGUE:
        from .fatigue_trains import fatigue_train

        return fatigue_train(key)
    if key == "hslm-b":
        from .hslm_b import hslm_b

        given = (("span", span), ("hslm_b_forces", forces), ("hslm_b_spacing", spacing))
        missing = [k for k, v in given if v is None]
        if missing:
            field = "train.name" if missing[0] == "span" else f"train.{missing[0]}"
            raise InputError(
                field,
                "HSLM-B needs the span and the number and spacing of its forces read for that span "
                f"from EN 1991-2 (missing: {', '.join(missing)})",
            )
        return hslm_b(span, forces, spacing)
    raise InputError(
        "train.name",
        f"unknown train {name!r}; built-in: {', '.join(BUILTIN)}, 'hslm-a' or 'hslm-b'",
    )


def source(name: str) -> str:
    """The short source of the built-in train ``name``."""
    key = str(name).strip().lower()
    if key in REAL:
        from .real import REAL_TRAINS

        return REAL_TRAINS[key][1]
    if key in FATIGUE:
        from .fatigue_trains import SOURCE

        return SOURCE
    if key in SOURCES:
        return SOURCES[key]
    raise InputError("train.name", f"unknown train {name!r}; built-in: {', '.join(BUILTIN)}")


def speed_kmh(name: str) -> float | None:
    """The train's own speed [km/h] (the fatigue trains of EN 1991-2 Annex D), else ``None``."""
    key = str(name).strip().lower()
    if key in FATIGUE:
        from .fatigue_trains import speed_kmh as fatigue_speed

        return fatigue_speed(key)
    return None


def library() -> list[dict]:
    """Every built-in train as ``{"name", "axles", "length" [m], "total_load" [N], "source",
    "speed_kmh"}`` (``speed_kmh``: the fatigue trains' own speed, else ``None``).

    HSLM-B is not listed: its number of forces and their spacing depend on the
    span and are given with it (:mod:`trainbridge.trains.hslm_b`).
    """
    out = []
    for name in BUILTIN:
        t = axle_train(name)
        out.append(
            {
                "name": name,
                "axles": t.n_axles,
                "length": t.length,
                "total_load": t.total_load,
                "source": source(name),
                "speed_kmh": speed_kmh(name),
            }
        )
    return out


def expand_names(names) -> list[str]:
    """Expand a train name or list of names; ``"hslm-a"`` stands for the ten HSLM-A trains."""
    if isinstance(names, str):
        names = [names]
    out = []
    for n in names:
        if not isinstance(n, str):
            raise InputError("train.name", f"expected a train name, got {n!r}")
        if n.strip().lower() == "hslm-a":
            out += [f"hslm-a{i}" for i in range(1, 11)]
        else:
            out.append(n.strip().lower())
    if not out:
        raise InputError("train.name", "no train given")
    return out
