"""EN 1990:2002/A1:2005 Annex A2 (application for bridges): the deck acceleration criterion.

Pure functions of numbers: no bridge objects, no solvers. Each states its clause.

* deck acceleration limits, 3.5 m/s^2 ballasted track, 5 m/s^2 direct fastening --
  A2.4.4.2.1(4)P;
* the frequencies to include in that verification, up to max(30 Hz, 1.5 n0, n3) --
  A2.4.4.2.1(4)P.

What each was checked against is in :data:`VERIFICATION`: neither could be checked against
the printed standard.

Conventions: SI units (m/s^2, Hz).
"""

from __future__ import annotations

import math

from ..errors import InputError, check_positive

TRACKS = ("ballasted", "direct-fastening")
"""Track forms of A2.4.4.2.1(4)P, as spelled in ``[check] track``."""

VERIFICATION = {
    "acceleration_limits": (
        "EN 1990 A2.4.4.2.1(4)P values 3.5 and 5 m/s^2 as transcribed from a secondary source; "
        "not checked against the standard"
    ),
    "modes_and_speeds": (
        "frequencies up to max(30 Hz, 1.5 n0, n3) and 1.2 x line speed as transcribed from a secondary source; "
        "the 40 m/s start of the speed range (EN 1991-2 6.4.6.2(3)) is from memory of the "
        "standard, not checked"
    ),
}
"""What each rule of the deck acceleration verification was checked against (shown in the report);
``modes_and_speeds`` covers the speed range of EN 1991-2 6.4.6.2 used with it."""


def track_form(track: str) -> str:
    """``track`` normalised to one of :data:`TRACKS`; InputError ``check.track`` otherwise."""
    if not isinstance(track, str) or track.strip().lower() not in TRACKS:
        raise InputError("check.track", f"must be one of {', '.join(TRACKS)}, got {track!r}")
    return track.strip().lower()


ACCELERATION_LIMITS = {"ballasted": 3.5, "direct-fastening": 5.0}
"""Deck acceleration limit [m/s^2] per track form, EN 1990 A2.4.4.2.1(4)P."""

BALLASTED_LIMIT = ACCELERATION_LIMITS["ballasted"]
"""The ballasted-track limit [m/s^2]: the line drawn on envelopes and quoted by ``trainbridge run``."""


def acceleration_limit(track: str) -> float:
    """Deck acceleration limit [m/s^2], EN 1990 A2.4.4.2.1(4)P: 3.5 ballasted, 5.0 direct fastening."""
    return ACCELERATION_LIMITS[track_form(track)]


def frequency_cutoff(n0: float, n3: float | None = None) -> float:
    """Highest frequency [Hz] to include, EN 1990 A2.4.4.2.1(4)P: max(30 Hz, 1.5 n0, n3).

    ``n0`` is the first and ``n3`` the third natural frequency [Hz]; ``n3`` defaults to
    ``9 n0``, its value for a simply supported beam.
    """
    n0 = check_positive("bridge.frequency", n0)
    n3 = 9.0 * n0 if n3 is None else check_positive("bridge.frequency", n3)
    return max(30.0, 1.5 * n0, n3)


def modes_required(n0: float) -> int:
    """Number of bending modes of a simply supported beam (``n_i = i^2 n0``) with
    frequencies up to :func:`frequency_cutoff` (EN 1990 A2.4.4.2.1(4)P), at least 3."""
    cut = frequency_cutoff(n0)
    n = math.floor(math.sqrt(cut / n0) + 1e-9)
    return max(n, 3)
