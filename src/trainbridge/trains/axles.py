"""Axle layouts: the travelling-loads view of a train.

Conventions: axle ``k = 1..N``, axle 1 is the front one;
``positions[k-1] = d_k`` is the distance [m] of axle ``k`` behind axle 1
(``d_1 = 0``, non-decreasing); ``loads[k-1] = P_k`` is its static axle load [N],
positive downward (compression on the rail).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_array


@dataclass(frozen=True, eq=False)
class AxleTrain:
    """A train seen as constant axle loads at fixed distances.

    Parameters
    ----------
    name : str
        Name used in results.
    positions : array_like
        Distance ``d_k`` of each axle behind the first one [m]; starts at 0,
        non-decreasing.
    loads : array_like
        Static axle load ``P_k`` of each axle [N], positive.
    """

    name: str
    positions: np.ndarray
    loads: np.ndarray

    def __post_init__(self):
        pos = check_array("train.positions", self.positions, nonnegative=True)
        loads = check_array("train.loads", self.loads, positive=True)
        if pos.size == 0:
            raise InputError("train.positions", "a train needs at least one axle")
        if loads.size == 1 and pos.size > 1:
            loads = np.full(pos.size, loads[0])
        if loads.size != pos.size:
            raise InputError(
                "train.loads", f"{loads.size} loads given for {pos.size} axle positions"
            )
        if pos[0] != 0.0:
            raise InputError("train.positions", f"the first axle must be at 0 m, got {pos[0]!r}")
        if np.any(np.diff(pos) < 0.0):
            raise InputError("train.positions", "positions must be non-decreasing")
        pos.setflags(write=False)
        loads.setflags(write=False)
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "loads", loads)

    @property
    def n_axles(self) -> int:
        """Number of axles."""
        return int(self.positions.size)

    @property
    def length(self) -> float:
        """Distance from the first to the last axle [m]."""
        return float(self.positions[-1])

    @property
    def total_load(self) -> float:
        """Sum of the axle loads [N]."""
        return float(self.loads.sum())

    def __repr__(self):
        return (
            f"AxleTrain({self.name!r}, {self.n_axles} axles, {self.length:.3f} m, "
            f"{self.total_load / 1e3:.1f} kN)"
        )
