"""Physical plausibility of the input: the ranges where the models hold.

Each entry of :data:`RANGES` gives, for a case-file field, the range outside
which a value is refused (:class:`~trainbridge.errors.InputError`, one line
naming the field: the models or the numbers no longer mean anything there)
and the narrower range outside which it is accepted with a note (a user may
mean it, but it lies beyond the bridges and trains the models were made for).
The table and its reasons are in ``docs/limits.md``.

This module is a leaf: it imports only the errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError

GRAVITY = 9.81  # m/s2, as trainbridge.units (kept here so that this module stays a leaf)


@dataclass(frozen=True)
class Range:
    """Limits of one quantity (in the unit of the case file).

    ``refuse`` = ``(low, high)``: outside, the value is refused (``None``: no limit on that side);
    ``note`` = ``(low, high)``: outside, a one-line note; ``reason``: why.
    """

    unit: str
    refuse: tuple
    note: tuple
    reason: str


RANGES = {
    "bridge.span": Range(
        "m", (0.5, 2000.0), (2.0, 200.0),
        "a deck spanning a railway: beam models of spans from 2 m (culverts) to 200 m; "
        "the longest railway spans are about 1100 m",
    ),
    "bridge.mass_per_length": Range(
        "kg/m", (100.0, 1e6), (1000.0, 1e5),
        "railway decks weigh from about 2 t/m (light steel, one track) to 60 t/m "
        "(concrete, several tracks)",
    ),
    "bridge.frequency": Range(
        "Hz", (0.05, 1000.0), (0.3, 100.0),
        "first bending frequency of a railway deck: 1.5-35 Hz for spans of 4-100 m "
        "(EN 1991-2 6.4.4, Fig. 6.10)",
    ),
    "bridge.damping": Range(
        "-", (0.0, 0.99), (0.0, 0.1),
        "damping ratio of a railway deck: 0.5-2.5 % (EN 1991-2 Table 6.6) plus up to "
        "about 1 % (Eq. 6.13); at 1 the deck is critically damped",
    ),
    "speeds": Range(
        "km/h", (None, 1200.0), (None, 600.0),
        "the rail speed record is 574.8 km/h (2007); near the speed of sound (1235 km/h) "
        "aerodynamics, which the models ignore, governs",
    ),
    "train.axle_load": Range(
        "N", (None, 2e6), (None, 4e5),
        "axle loads of railway vehicles are below 40 t (heavy haul, 392 kN); "
        "LM71 has 250 kN (EN 1991-2 6.3.2)",
    ),
    "train.length": Range(
        "m", (None, 10_000.0), (None, 1000.0),
        "passenger trains are below 400 m, the longest freight trains about 7 km",
    ),
    "train.mass_ratio": Range(
        "-", (None, None), (None, 1.0),
        "train mass per metre over deck mass per metre: travelling loads neglect the "
        "train's inertia, which is no longer small when the train outweighs the deck "
        "(use model = \"sim\" or \"dim\")",
    ),
    "check.line_speed_kmh": Range(
        "km/h", (None, 1000.0), (None, 500.0),
        "line speeds of high-speed lines are at most 350-400 km/h; the check runs to 1.2 x line speed",
    ),
    "track.wavelengths": Range(
        "m", (0.1, None), (1.0, None),
        "the spectra are defined from 1 m (German) and 1.5 m (FRA) wavelength; a profile "
        "samples its shortest wavelength 24 times over 2 km (memory)",
    ),
    "analysis.hertz_constant": Range(
        "N/m^1.5", (None, None), (1e10, 1e12),
        "steel wheel on steel rail: about 0.9e11-1.1e11 N/m^1.5 (docs/contact-and-track.md)",
    ),
}
"""Case-file field -> :class:`Range` (the values in the case file's units)."""


def check(field: str, value: float, notes: list | None = None, *, name: str | None = None) -> float:
    """Return ``value``; InputError outside the refuse range, a note outside the note range.

    ``field`` is the key of :data:`RANGES`; ``name`` the field shown in the message
    (default ``field``); ``notes`` collects the notes (none are made without it).
    """
    r = RANGES[field]
    shown = name or field
    lo, hi = r.refuse
    v = float(value)
    unit = "" if r.unit == "-" else f" {r.unit}"
    if (lo is not None and v < lo) or (hi is not None and v > hi) or not math.isfinite(v):
        bounds = _bounds(lo, hi, unit)
        raise InputError(shown, f"{v:.4g}{unit} is outside the range where the models hold "
                                f"({bounds}): {r.reason}")
    nlo, nhi = r.note
    if notes is not None and ((nlo is not None and v < nlo) or (nhi is not None and v > nhi)):
        notes.append(f"{shown} = {v:.4g}{unit} lies outside {_bounds(nlo, nhi, unit)} "
                     f"(computed as given): {r.reason}")
    return value


def _bounds(lo, hi, unit) -> str:
    if lo is None:
        return f"at most {hi:g}{unit}"
    if hi is None:
        return f"at least {lo:g}{unit}"
    return f"{lo:g} to {hi:g}{unit}"


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _values(x) -> list | None:
    """The numbers of a scalar or a list (``None`` if anything in it is not a number)."""
    vals = list(x) if isinstance(x, (list, tuple)) else [x]
    return vals if vals and all(_is_number(v) for v in vals) else None


def _check_each(field: str, value, notes: list, range_key: str | None = None) -> None:
    """Range-check a number or every value of a list (``field[i]`` named, from 0)."""
    vals = _values(value)
    if vals is None:
        return
    if not isinstance(value, (list, tuple)):
        check(range_key or field, value, notes, name=field)
        return
    for i, v in enumerate(vals):
        check(range_key or field, v, notes, name=f"{field}[{i}]")


def first_frequency(params: dict) -> float | None:
    """``n0`` [Hz] of validated simply supported ``[bridge]`` values (given, or from the
    bending stiffness); ``None`` for the other forms."""
    if params.get("frequency") is not None:
        return float(params["frequency"])
    ei, m, span = params.get("bending_stiffness"), params.get("mass_per_length"), params.get("span")
    if not (_is_number(ei) and _is_number(m) and _is_number(span)) or m <= 0 or span <= 0:
        return None
    return math.pi / (2.0 * span**2) * math.sqrt(ei / m)


def lightest_mass_per_length(value) -> float | None:
    """The smallest mass per length [kg/m] of a number or a per-span list (``None`` if not numbers)."""
    vals = _values(value)
    return None if vals is None else float(min(vals))


def check_bridge(params: dict, notes: list) -> None:
    """Plausibility of validated ``[bridge]`` values: every span, every per-span mass,
    the first frequency (given or derived), every mode frequency, the damping."""
    if _is_number(params.get("span")):
        check("bridge.span", params["span"], notes)
    _check_each("bridge.spans", params.get("spans"), notes, "bridge.span")
    _check_each("bridge.mass_per_length", params.get("mass_per_length"), notes)
    freqs = params.get("frequencies")
    if isinstance(freqs, (list, tuple)) and _values(freqs) is not None:
        lowest = min(range(len(freqs)), key=lambda i: freqs[i])  # the first frequency of the deck
        check("bridge.frequency", freqs[lowest], notes, name=f"bridge.frequencies[{lowest}]")
    n0 = first_frequency(params)
    if n0 is not None:
        name = "bridge.frequency" if params.get("frequency") is not None else "bridge.bending_stiffness"
        check("bridge.frequency", n0, notes, name=name)
    d = params.get("damping")
    if isinstance(d, (tuple, list)) and d and all(_is_number(x) for x in d):
        check("bridge.damping", max(d), notes)
    elif _is_number(d):
        check("bridge.damping", d, notes)


def check_train(train, notes: list, field: str = "train.name") -> None:
    """Plausibility of a resolved train (axle loads, length); errors name ``field``."""
    loads = [float(p) for p in train.loads]
    positions = [float(d) for d in train.positions]
    check("train.axle_load", max(loads), notes, name=field)
    check("train.length", positions[-1] - positions[0], notes, name=field)


def check_mass_ratio(train, mass_per_length, notes: list, field: str = "train.name") -> None:
    """Note when a train outweighs the deck per metre (travelling loads only; ``mass_per_length``
    a number or one per span)."""
    positions = [float(d) for d in train.positions]
    length = positions[-1] - positions[0]
    lightest = lightest_mass_per_length(mass_per_length)  # per span: the lightest span decides
    if length <= 0.0 or not lightest:
        return
    ratio = sum(float(p) for p in train.loads) / GRAVITY / length / lightest
    check("train.mass_ratio", ratio, notes, name=field)


def check_speeds_kmh(values, notes: list, field: str = "speeds") -> None:
    """Plausibility of speeds [km/h] (the largest one decides)."""
    check("speeds", max(float(v) for v in values), notes, name=field)
