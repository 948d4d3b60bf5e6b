"""The analysis window of a passage and the instants where axles cross supports.

Conventions: ``t = 0`` when axle 1 enters the bridge; axle ``k`` is at
``x_k(t) = V t - d_k`` [m] and is on the bridge while ``0 <= x_k <= length``. Maxima are taken
from ``t = 0`` until two first-mode periods after the last axle has left the bridge.
"""

from __future__ import annotations

import numpy as np


def end_time(bridge, positions, speed: float) -> float:
    """End of the analysis window ``t_end = (d_N + length) / V + 2 / n0`` [s].

    Parameters
    ----------
    bridge : structure protocol
        Uses ``length`` [m] and ``first_frequency`` [Hz].
    positions : array_like
        Axle distances ``d_k`` [m] behind axle 1 (the last one is the largest).
    speed : float
        Train speed ``V`` [m/s].
    """
    d_last = float(np.max(positions))
    return (d_last + float(bridge.length)) / float(speed) + 2.0 / float(bridge.first_frequency)


def support_positions(bridge) -> np.ndarray:
    """Sorted support positions [m] of ``bridge``, always including both ends ``0`` and ``length``.

    Axles crossing them are kinks of the rail seen by a wheel (the abutments) or of the
    curvature of continuous decks (interior supports); time grids put events there.
    """
    length = float(bridge.length)
    s = np.asarray(getattr(bridge, "support_positions", (0.0, length)), dtype=float).ravel()
    s = np.unique(np.concatenate([s[(s >= 0.0) & (s <= length)], [0.0, length]]))
    return np.ascontiguousarray(s)
