"""AVE S-100 (Alstom, TGV-Atlantique family) double unit: 52 axles.

Source: the train file ``trains/ave.def`` of CALDINTAV (Universidad
Politécnica de Madrid; ``github.com/khanh-nguyen-gia/caldintav``,
``caldintav/trains/ave.def``, commit 06ff19d): one line per axle, its distance
behind axle 1 [m] and its load [N], copied here as printed. Two units of two
power cars (172.1 and 170.7 kN axles) and eight articulated trailers on nine
shared bogies; 52 axles, 393.31 m from first to last axle, 8429.2 kN.
"""

from __future__ import annotations

import numpy as np

from .axles import AxleTrain

_UNIT = (
    (0.000, 172100), (3.000, 172100), (14.000, 170700), (17.000, 170700),
    (20.280, 131600), (23.280, 131600), (38.980, 161900), (41.980, 161900),
    (57.680, 169200), (60.680, 169200), (76.380, 167900), (79.380, 167900),
    (95.080, 160500), (98.080, 160500), (113.780, 167900), (116.780, 167900),
    (132.480, 169200), (135.480, 169200), (151.180, 161900), (154.180, 161900),
    (169.880, 131600), (172.880, 131600), (176.160, 170700), (179.160, 170700),
    (190.160, 172100), (193.160, 172100),
)  # fmt: skip
"""Axles 1-26 of ``ave.def``: distance [m], load [N]."""

_SECOND_UNIT_OFFSET = 200.150
"""Distance [m] of axle 27 (first axle of the second unit) behind axle 1 in ``ave.def``."""

SOURCE = "CALDINTAV trains/ave.def (Universidad Politécnica de Madrid)"


def ave_s100() -> AxleTrain:
    """AVE S-100 double unit (52 axles) as in CALDINTAV's ``trains/ave.def``.

    Axles 27-52 of the file repeat axles 1-26 shifted by 200.15 m.
    """
    d = np.array([p for p, _ in _UNIT])
    loads = np.array([float(w) for _, w in _UNIT])
    pos = np.concatenate([d, d + _SECOND_UNIT_OFFSET])
    return AxleTrain("ave-s100", np.round(pos, 6), np.concatenate([loads, loads]))
