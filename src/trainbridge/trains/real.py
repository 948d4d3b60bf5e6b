"""Real high-speed trains as axle layouts (travelling loads, DER, LIR).

Each factory returns an :class:`~trainbridge.trains.axles.AxleTrain`
(axle 1 in front, distances behind it [m], static axle loads [N], positive
downward) and its docstring cites the public document the axle positions and
loads come from. A train whose numbers cannot be traced to a public document
is not in this module.

The data are copied as numbers; loads stated in the source as masses are
turned into forces with ``GRAVITY`` = 9.81 m/s^2 (:mod:`trainbridge.units`).
"""

from __future__ import annotations

import numpy as np

from ..units import GRAVITY
from .ave_s100 import SOURCE as _AVE_S100_SOURCE
from .ave_s100 import ave_s100 as _ave_s100
from .axles import AxleTrain

# ---------------------------------------------------------------------------
# IAPF-07, Annex C, clause C.2 (Spanish code of actions on railway bridges,
# Ministerio de Fomento 2007): axle positions [m] and loads [kN].
# ---------------------------------------------------------------------------
_ICE2_POWER = (0.00, 3.00, 11.46, 14.46)  # front power car, 195 kN axles
_ICE2_FIRST_COACH = 19.31  # first axle of the first coach
_ICE2_COACH = 26.40  # coach-to-coach repetition [m]
_ICE2_COACH_AXLES = (0.00, 2.50, 19.00, 21.50)  # one coach, 112 kN axles
_ICE2_COACHES = 12

_TALGO_AXLES = (
    0.00, 2.65, 11.00, 13.65, 19.13, 28.10, 41.24, 54.38, 67.52, 80.66,
    93.80, 106.94, 120.08, 133.22, 146.36, 155.33, 160.80, 163.45, 171.80, 174.45,
    181.60, 184.25, 192.60, 195.25, 200.73, 209.70, 222.84, 235.98, 249.12, 262.26,
    275.40, 288.54, 301.68, 314.82, 327.96, 336.93, 342.40, 345.05, 353.40, 356.05,
)  # fmt: skip


def ice2() -> AxleTrain:
    """ICE 2 (two power cars, 12 coaches) of the Spanish code IAPF-07, Annex C, C.2.

    Source: *Instrucción de acciones a considerar en el proyecto de puentes de
    ferrocarril (IAPF-07)*, Ministerio de Fomento, 2007, Annex C, clause C.2
    (real high-speed trains), as transcribed in the open-source xc finite
    element package (``xcfem/xc``, ``actions/railway_traffic/IAPF_rail_load_models.py``).

    Power cars: axles at 0, 3.00, 11.46, 14.46 m, 195 kN each; 12 coaches of
    four 112 kN axles (bogie wheelbase 2.50 m, 19.00 m between the bogies'
    first axles), the first at 19.31 m, repeated every 26.40 m; the rear
    power car mirrors the front one. 56 axles, 350.52 m from first to last
    axle, 6936 kN.
    """
    pos = list(_ICE2_POWER)
    for j in range(_ICE2_COACHES):
        start = _ICE2_FIRST_COACH + j * _ICE2_COACH
        pos += [start + a for a in _ICE2_COACH_AXLES]
    last = pos[-1] + (_ICE2_FIRST_COACH - _ICE2_POWER[-1])  # coupling gap mirrored
    pos += [last + a for a in _ICE2_POWER]
    loads = [195e3] * 4 + [112e3] * (4 * _ICE2_COACHES) + [195e3] * 4
    return AxleTrain("ice2", np.round(pos, 6), np.array(loads))


def talgo350() -> AxleTrain:
    """Talgo 350 (AVE S-102) of the Spanish code IAPF-07, Annex C, C.2.

    Source: IAPF-07 (Ministerio de Fomento, 2007), Annex C, clause C.2, as
    transcribed in ``xcfem/xc`` (``IAPF_rail_load_models.py``): two sets of a
    power car on two bogies and twelve Talgo cars on single axles
    (13.14 m apart), 40 axles of 170 kN, 356.05 m from first to last axle,
    6800 kN. The axle positions are those of the annex, copied as printed.
    """
    return AxleTrain("talgo350", np.array(_TALGO_AXLES), np.full(len(_TALGO_AXLES), 170e3))


# ---------------------------------------------------------------------------
# Goicolea (2014): AVE S-103 (Siemens Velaro E, ICE 3 family), eight cars.
# ---------------------------------------------------------------------------
_S103_BOGIE_CENTRES = 17.375  # m, between the two bogie centres of a car
_S103_CAR_GAP = 7.40  # m, between the facing bogie centres of two cars
_S103_WHEELBASE = 2.50  # m
_S103_BOGIE_MASS = 3500.0  # kg
_S103_WHEELSET_MASS = 1800.0  # kg
_S103_BODY_MASSES = (47800.0, 47800.0, 47800.0, 41200.0, 41200.0, 47800.0, 47800.0, 47800.0)


def ave_s103() -> AxleTrain:
    """AVE S-103 (Siemens Velaro E, ICE 3 family), eight cars, from Goicolea (2014).

    Source: J. M. Goicolea, *Simplified mechanical description of AVE S-103
    - ICE3 Velaro E high speed train*, Universidad Politécnica de Madrid, 2014,
    https://oa.upm.es/43946/ (numbers as transcribed in the TTB-2D
    train-track-bridge tool, D. Cantero, SoftwareX 20, 2022,
    ``DanielCanteroNTNU/TTB-2D``, ``TrainProp_AVE_S103_ICE3_Velaro_E_C*.m``).

    Every car: bogie centres 17.375 m apart, wheelbase 2.50 m, 7.40 m between
    the facing bogie centres of adjacent cars, bogie 3500 kg, wheelset
    1800 kg, body 47 800 kg (cars 1-3 and 6-8) or 41 200 kg (cars 4-5),
    each body resting half on each of its bogies. Static axle load
    ``(body/2 + bogie)/2 + wheelset`` times g: 152.06 kN (15 500 kg) and
    135.87 kN (13 850 kg). 32 axles, 193.30 m from first to last axle,
    482.8 t, 4736.3 kN.
    """
    pos, loads = [], []
    pitch = _S103_BOGIE_CENTRES + _S103_CAR_GAP
    half = _S103_WHEELBASE / 2.0
    for j, body in enumerate(_S103_BODY_MASSES):
        axle_mass = (body / 2.0 + _S103_BOGIE_MASS) / 2.0 + _S103_WHEELSET_MASS
        for centre in (j * pitch, j * pitch + _S103_BOGIE_CENTRES):
            pos += [centre - half, centre + half]
            loads += [axle_mass * GRAVITY] * 2
    pos = np.array(pos) - pos[0]
    return AxleTrain("ave-s103", np.round(pos, 6), np.array(loads))


REAL_TRAINS = {
    "ice2": (ice2, "IAPF-07 (Ministerio de Fomento 2007), Annex C, C.2"),
    "talgo350": (talgo350, "IAPF-07 (Ministerio de Fomento 2007), Annex C, C.2"),
    "ave-s103": (
        ave_s103,
        "Goicolea (2014), Simplified mechanical description of AVE S-103, oa.upm.es/43946",
    ),
    "ave-s100": (_ave_s100, _AVE_S100_SOURCE),
}
"""Name -> (factory, short source) of the real trains of this module."""
