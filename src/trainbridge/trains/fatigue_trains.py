"""The twelve fatigue trains of EN 1991-2 Annex D (D.3, traffic types 1 to 12).

Source of the numbers: EN 1991-2:2003, Annex D, Figures D.1 to D.12, as
transcribed in the MIT-licensed pacril package (G. Frøseth,
``github.com/Gunnstein/pacril``, ``pacril/data/eurocode.py``, commit 64939a5);
the totals below are those its tests state (``pacril/test.py``,
``TestECFatigueTrains``: total mass, speed and overall length of each type).

Each vehicle is given as its gaps [m] from the front buffer: front overhang,
the axle spacings, rear overhang (so the gaps add up to the vehicle's length
over buffers), and its axle loads in tonnes. Axle loads in N are 10 x 1000 x
the tonnes (EN 1991-2 Annex D gives the loads as 10 kN per tonne: 225 kN for
22.5 t). ``speed_kmh`` is the type's speed of Annex D.

Conventions as :mod:`trainbridge.trains.axles`: axle 1 in front, ``positions``
the distances [m] behind it, ``loads`` [N].
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .axles import AxleTrain

KN_PER_TONNE = 10.0
"""Axle load per tonne of Annex D [kN/t]."""

_LOCO_6 = ((1.4, 2.2, 2.2, 6.9, 2.2, 2.2, 1.4), (22.5,) * 6)  # six-axle locomotive, types 1, 7, 8, 11, 12
_LOCO_6F = ((2.0, 2.1, 2.1, 4.4, 2.1, 2.1, 2.0), (22.5,) * 6)  # six-axle locomotive, types 5 and 6
_T6_A = ((1.9, 6.5, 1.9), (7.0, 7.0))
_T6_B = ((1.8, 1.8, 12.8, 1.8, 1.8), (22.5,) * 4)
_T6_C = ((1.6, 1.8, 8.0, 1.8, 1.6), (22.5,) * 4)
_T9_13 = ((2.15, 2.5, 14.0, 2.5, 2.15), (13.0,) * 4)
_T9_11 = ((2.15, 2.5, 11.5, 2.5, 2.15), (11.0,) * 4)
_T10_A = ((1.75, 2.4, 7.9, 2.4, 1.75), (15.0, 10.0, 10.0, 15.0))
_T10_B = ((1.75, 2.4, 7.9, 2.4, 1.75), (10.0,) * 4)

FATIGUE_TRAINS = {
    # type: (kind, speed [km/h], ((count, (gaps [m]), (axle loads [t])), ...))
    1: ("locomotive-hauled passenger train", 200.0, (
        (1, *_LOCO_6), (12, (1.8, 2.6, 11.5, 2.6, 1.8), (11.0,) * 4))),
    2: ("locomotive-hauled passenger train", 160.0, (
        (1, (1.4, 3.3, 6.7, 3.3, 1.4), (22.5,) * 4), (10, (2.5, 2.5, 16.5, 2.5, 2.5), (11.0,) * 4))),
    3: ("high-speed passenger train", 250.0, (
        (1, (4.7, 3.0, 8.46, 3.0, 2.0), (20.0,) * 4),
        (13, (2.45, 2.5, 16.5, 2.5, 2.45), (15.0,) * 4),
        (1, (2.0, 3.0, 8.46, 3.0, 4.7), (20.0,) * 4))),
    4: ("high-speed passenger train", 250.0, (
        (1, (3.5, 3.0, 11.0, 3.0, 1.65), (17.0,) * 4),
        (1, (1.65, 3.0, 15.7, 1.5), (17.0,) * 3),
        (8, (1.5, 15.7, 1.5), (17.0,) * 2),
        (1, (1.5, 15.7, 3.0, 1.65), (17.0,) * 3),
        (1, (1.65, 3.0, 11.0, 3.0, 3.5), (17.0,) * 4))),
    5: ("locomotive-hauled freight train", 100.0, (
        (1, *_LOCO_6F), (15, (2.0, 1.8, 1.8, 5.7, 1.8, 1.8, 2.0), (22.5,) * 6))),
    6: ("locomotive-hauled freight train", 100.0, (
        (1, *_LOCO_6F), (2, *_T6_A), (1, *_T6_B), (1, *_T6_A), (2, *_T6_C), (1, *_T6_A),
        (3, *_T6_B), (2, *_T6_A), (2, *_T6_C), (1, *_T6_A), (1, *_T6_B), (1, *_T6_C),
        (2, *_T6_A), (2, *_T6_C), (1, *_T6_B))),
    7: ("locomotive-hauled freight train", 80.0, (
        (1, *_LOCO_6), (10, (1.6, 1.8, 11.0, 1.8, 1.6), (22.5,) * 4))),
    8: ("locomotive-hauled freight train", 100.0, (
        (1, *_LOCO_6), (20, (2.1, 5.5, 2.1), (22.5,) * 2))),
    9: ("suburban multiple unit train", 120.0, (
        (1, *_T9_13), (1, *_T9_11), (2, *_T9_13), (1, *_T9_11), (1, *_T9_13))),
    10: ("underground train", 120.0, (
        (1, *_T10_A), (2, *_T10_B), (2, *_T10_A), (2, *_T10_B), (1, *_T10_A))),
    11: ("locomotive-hauled freight train (25 t axles)", 120.0, (
        (1, *_LOCO_6), (10, (1.5, 2.0, 11.0, 2.0, 1.5), (25.0,) * 4))),
    12: ("locomotive-hauled freight train (25 t axles)", 100.0, (
        (1, *_LOCO_6), (20, (2.1, 5.5, 2.1), (25.0,) * 2))),
}
"""EN 1991-2 Annex D traffic types: kind, speed [km/h] and vehicles front to rear."""

NAMES = tuple(f"fatigue-{n}" for n in FATIGUE_TRAINS)
"""Library names ``fatigue-1`` .. ``fatigue-12``."""

SOURCE = "EN 1991-2:2003 Annex D (D.3), as in pacril/data/eurocode.py (MIT)"
"""Short source of the fatigue trains."""


def _number(name: str) -> int:
    key = str(name).strip().lower()
    if key in NAMES:
        return int(key.split("-")[1])
    raise InputError("train.name", f"unknown fatigue train {name!r} (fatigue-1 .. fatigue-12)")


def layout(name: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Axle positions [m] from the front buffer, axle loads [t] and the length over buffers [m]."""
    vehicles = FATIGUE_TRAINS[_number(name)][2]
    pos, tonnes, front = [], [], 0.0
    for count, gaps, loads in vehicles:
        for _ in range(count):
            axles = front + np.cumsum(gaps[:-1])
            pos += list(axles)
            tonnes += list(loads)
            front += float(sum(gaps))
    return np.array(pos), np.array(tonnes), front


def fatigue_train(name: str) -> AxleTrain:
    """The EN 1991-2 Annex D fatigue train ``fatigue-<n>`` (n = 1..12) as axle loads [N]."""
    pos, tonnes, _ = layout(name)
    return AxleTrain(str(name).strip().lower(), np.round(pos - pos[0], 6), tonnes * KN_PER_TONNE * 1e3)


def speed_kmh(name: str) -> float:
    """The speed [km/h] of the traffic type in EN 1991-2 Annex D."""
    return FATIGUE_TRAINS[_number(name)][1]


def kind(name: str) -> str:
    """What the traffic type is (e.g. ``"high-speed passenger train"``)."""
    return FATIGUE_TRAINS[_number(name)][0]
