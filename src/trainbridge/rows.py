"""The result row: one train at one speed, the unit of every sweep and of the JSON output.

Schema (EN units; the row of ``trainbridge run --json``)::

    train                             str    train name
    speed_kmh                         float  km/h, rounded to 1e-9 once, here
    max_displacement                  float  m, max |w| at the output point (over the output points)
    max_acceleration                  float  m/s^2, max |w''| at the output point (over the output points)
    min_contact_force_ratio           float  min F_k/P_k over all axles on the bridge (1.0: F = P)
    max_contact_force_ratio           float  max F_k/P_k
    min_contact_force_axle            int    axle of the minimum, numbered from 1
    min_contact_force_ratio_filtered  float  min F/P after the contact low-pass filter
    lift_off_duration                 float  s, longest flight of any axle on the bridge

A model may add the optional fields of :data:`OPTIONAL_FIELDS`, always after
the fields above and in that order. To add one, append its name there and
document it; :func:`make_row` refuses fields it does not know (typos).

Several output points (``[output] positions`` with more than one entry): the row
gains ``max_displacement_position`` and ``max_acceleration_position``, the
points (fractions of the bridge length) where the two maxima occur, and
``position_of_max_acceleration``, the second under its documented name
(docs/results.md); :func:`make_row` adds it, no model has to.

This module is a leaf: it imports nothing from trainbridge.
"""

from __future__ import annotations

ROW_FIELDS = (
    "train",
    "speed_kmh",
    "max_displacement",
    "max_acceleration",
    "min_contact_force_ratio",
    "max_contact_force_ratio",
    "min_contact_force_axle",
    "min_contact_force_ratio_filtered",
    "lift_off_duration",
)
"""Fields every row has, in order: one shape for every model."""

OPTIONAL_FIELDS = (
    "max_twist",  # m over 3 m of track: deck twist of a torsional deck (EN 1990 A2.4.4.2.2)
    "max_carbody_acceleration",  # m/s^2: largest car-body acceleration of a DIM consist
    "max_displacement_position",  # fraction of the length: output point of max |w| (several points)
    "max_acceleration_position",  # fraction of the length: output point of max |w''| (several points)
    "max_bending_moment",  # N m: largest sagging moment at the output points ([output] forces)
    "min_bending_moment",  # N m: most hogging (smallest) moment at the output points
    "max_shear_force",  # N: largest |V| at the output points
    "position_of_max_acceleration",  # the same point under the name of the interface contract
)
"""Fields a model may add after :data:`ROW_FIELDS`, in this order (floats)."""

SPEED_DECIMALS = 9
"""Decimals of ``speed_kmh`` (removes the drift of ``V / 3.6 * 3.6``)."""


def speed_kmh(speed: float) -> float:
    """The ``speed_kmh`` of a row from a speed [m/s]."""
    return round(float(speed) * 3.6, SPEED_DECIMALS)


def make_row(
    train: str,
    speed: float,
    max_displacement: float,
    max_acceleration: float,
    min_contact_force_ratio: float = 1.0,
    max_contact_force_ratio: float = 1.0,
    min_contact_force_axle: int = 1,
    min_contact_force_ratio_filtered: float | None = None,
    lift_off_duration: float = 0.0,
    **optional,
) -> dict:
    """One result row, fields in schema order.

    Parameters
    ----------
    train : str
    speed : float
        Train speed [m/s] (the row carries ``speed_kmh``).
    max_displacement, max_acceleration : float
        [m], [m/s^2].
    min_contact_force_ratio, max_contact_force_ratio : float
        ``F/P``; 1.0 (the defaults) for constant axle loads.
    min_contact_force_axle : int
        From 1.
    min_contact_force_ratio_filtered : float, optional
        Defaults to ``min_contact_force_ratio`` (nothing to filter).
    lift_off_duration : float
        [s], 0.0 with permanent contact.
    **optional
        Fields of :data:`OPTIONAL_FIELDS`.
    """
    unknown = [k for k in optional if k not in OPTIONAL_FIELDS]
    if unknown:
        raise TypeError(f"make_row: unknown row field {unknown[0]!r} (add it to OPTIONAL_FIELDS)")
    if min_contact_force_ratio_filtered is None:
        min_contact_force_ratio_filtered = min_contact_force_ratio
    row = {
        "train": str(train),
        "speed_kmh": speed_kmh(speed),
        "max_displacement": float(max_displacement),
        "max_acceleration": float(max_acceleration),
        "min_contact_force_ratio": float(min_contact_force_ratio),
        "max_contact_force_ratio": float(max_contact_force_ratio),
        "min_contact_force_axle": int(min_contact_force_axle),
        "min_contact_force_ratio_filtered": float(min_contact_force_ratio_filtered),
        "lift_off_duration": float(lift_off_duration),
    }
    if "max_acceleration_position" in optional:
        optional.setdefault("position_of_max_acceleration", optional["max_acceleration_position"])
    row.update({k: float(optional[k]) for k in OPTIONAL_FIELDS if k in optional})
    return row


def as_row(fields: dict, speed: float) -> dict:
    """A row from a mapping of row fields (``speed_kmh`` is recomputed from ``speed`` [m/s])."""
    f = {k: v for k, v in fields.items() if k != "speed_kmh"}
    return make_row(speed=speed, **f)
