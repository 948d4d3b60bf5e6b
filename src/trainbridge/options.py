"""Options of a passage analysis (the ``[analysis]``, ``[output]`` and ``[track]`` tables).

A leaf of the package (solvers, analyses and io read it): it imports only the
errors and the model registry's list of contact laws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError, check_positive
from .models import CONTACT_LAWS

KINEMATICS = ("paper", "exact")
"""Wheel kinematics: the paper's Eq. 5, or with the convective terms."""


@dataclass(frozen=True)
class AnalysisOptions:
    """How a passage is computed and where the response is read.

    Parameters
    ----------
    position : float
        Output point as a fraction of the bridge length, in ``[0, 1]`` (default midspan).
    kinematics : {"paper", "exact"}
        Wheel kinematics: ``"paper"`` (Eq. 5, convective terms neglected) or
        ``"exact"`` (``z_w'' = A q'' + 2 V A' q' + V^2 A'' q``).
    time_step : float or None
        Integration time step [s]; ``None`` chooses it automatically.
    contact : {"permanent", "unilateral"}
        Wheel-rail contact law.
    hertz_constant : float or None
        Hertzian constant ``C_H`` [N/m^1.5] for unilateral contact; ``None``
        takes the documented default.
    contact_filter_hz : float or None
        Low-pass cut-off [Hz] for ``min_contact_force_ratio_filtered``;
        ``None`` takes the documented default.
    track : object or None
        Rail irregularity profile (see :mod:`trainbridge.track`), ``None`` for smooth rails.
    positions : tuple of float or None
        Several output points (fractions of the bridge length, each in ``[0, 1]``):
        the row maxima are taken over all of them and the rows gain
        ``max_displacement_position`` and ``max_acceleration_position``; time
        histories are those of the first. ``None``: the single point ``position``.
    output_eccentricity : float or None
        Transverse offset [m] of the line where displacement and acceleration
        are read on a deck with torsion (0: the deck axis); ``None``: the line of
        the loaded track.
    forces : bool
        Also compute the bending moments and shear forces at the output points
        (mode-acceleration method, :mod:`trainbridge.solvers.forces`): rows gain
        ``max_bending_moment``, ``min_bending_moment``, ``max_shear_force``.
    """

    position: float = 0.5
    kinematics: str = "paper"
    time_step: float | None = None
    contact: str = "permanent"
    hertz_constant: float | None = None
    contact_filter_hz: float | None = None
    track: object | None = None
    positions: tuple | None = None
    output_eccentricity: float | None = None
    forces: bool = False

    def __post_init__(self):
        if not (0.0 <= float(self.position) <= 1.0) or self.position != self.position:
            raise InputError("output.position", f"must lie in [0, 1], got {self.position!r}")
        if self.positions is not None:
            pos = tuple(float(p) for p in np.atleast_1d(np.asarray(self.positions, dtype=float)))
            if not pos:
                raise InputError("output.positions", "empty list of output points")
            for p in pos:
                if not 0.0 <= p <= 1.0:
                    raise InputError("output.positions", f"each must lie in [0, 1], got {p!r}")
            object.__setattr__(self, "positions", pos)
            object.__setattr__(self, "position", pos[0])
        if self.output_eccentricity is not None:
            e = float(self.output_eccentricity)
            if not math.isfinite(e):
                raise InputError("output.eccentricity", f"must be finite, got {self.output_eccentricity!r}")
            object.__setattr__(self, "output_eccentricity", e)
        if not isinstance(self.forces, (bool, np.bool_)):
            raise InputError("output.forces", f"must be true or false, got {self.forces!r}")
        if self.kinematics not in KINEMATICS:
            raise InputError(
                "analysis.kinematics", f"must be one of {', '.join(KINEMATICS)}, got {self.kinematics!r}"
            )
        if self.contact not in CONTACT_LAWS:
            raise InputError(
                "analysis.contact", f"must be one of {', '.join(CONTACT_LAWS)}, got {self.contact!r}"
            )
        if self.time_step is not None:
            object.__setattr__(self, "time_step", check_positive("analysis.time_step", self.time_step))
        if self.hertz_constant is not None:
            object.__setattr__(
                self, "hertz_constant", check_positive("analysis.hertz_constant", self.hertz_constant)
            )
        if self.contact_filter_hz is not None:
            object.__setattr__(
                self,
                "contact_filter_hz",
                check_positive("analysis.contact_filter_hz", self.contact_filter_hz),
            )
