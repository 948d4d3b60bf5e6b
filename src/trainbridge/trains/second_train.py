"""The train on the other track of a double-track deck (``[train.second]``).

Data only: which train, on which track line, in which direction, and when it enters.
The response to both trains is computed by :mod:`trainbridge.solvers.two_trains`.
Units: m, m/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_finite, check_positive

DIRECTIONS = ("same", "opposite")
"""Directions of travel of the second train relative to the first."""

@dataclass(frozen=True)
class SecondTrain:
    """The train on the other track (``[train.second]``).

    Parameters
    ----------
    train : AxleTrain
        Axle positions [m] behind its front axle and loads [N].
    eccentricity : float
        Its track axis from the deck axis [m] (typically the first train's with the opposite sign).
    direction : {"same", "opposite"}
        ``"opposite"``: enters at ``x = L`` and travels toward ``x = 0``.
    offset : float
        [m] of travel of its front axle to its entry abutment when the first train's front
        axle enters (``t = 0``); negative: it entered earlier.
    speed : float or None
        [m/s]; ``None``: the first train's speed.
    """

    train: object
    eccentricity: float = 0.0
    direction: str = "same"
    offset: float = 0.0
    speed: float | None = None

    def __post_init__(self):
        if not isinstance(self.direction, str) or self.direction.strip().lower() not in DIRECTIONS:
            raise InputError("train.second.direction",
                             f'must be "same" or "opposite", got {self.direction!r}')
        object.__setattr__(self, "direction", self.direction.strip().lower())
        object.__setattr__(self, "offset", _number("train.second.offset", self.offset))
        object.__setattr__(self, "eccentricity", _number("train.second.eccentricity", self.eccentricity))
        if self.speed is not None:
            s = check_positive("train.second.speed_kmh", _number("train.second.speed_kmh", self.speed))
            object.__setattr__(self, "speed", s)


def _number(field: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InputError(field, f"expected a number, got {value!r}")
    return float(check_finite(field, value))
