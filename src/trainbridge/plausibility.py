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
    "bridge.modal_mass_per_length": Range(
        "kg/m", (100.0, 1e6), (1000.0, 1e5),
        "a modal mass divided by the integral of its shape squared over the bridge is the "
        "deck's mass per length the file implies (any normalisation of the shapes: "
        "mass-normalised FE modes give 1 kg); railway decks weigh about 2 to 60 t/m",
    ),
    "bridge.length": Range(
        "m", (0.5, 20_000.0), (2.0, 5000.0),
        "a bridge crossed by a train, entry to exit; the longest railway viaducts are "
        "made of many decks, each below a few kilometres",
    ),
    "bridge.span_ratio": Range(
        "-", (None, 100.0), (None, 10.0),
        "longest over shortest span of a continuous deck: about 1.2-2 in railway decks; "
        "beyond 100 the short spans are supports, not spans (and the modes are not resolved)",
    ),
    "eccentricity": Range(
        "m", (-20.0, 20.0), (-6.0, 6.0),
        "distance of a track from the deck axis: about 2.3 m on a double-track deck; four "
        "tracks are about 20 m wide",
    ),
    "speeds": Range(
        "km/h", (1.0, 1200.0), (10.0, 600.0),
        "the rail speed record is 574.8 km/h (2007); near the speed of sound (1235 km/h) "
        "aerodynamics, which the models ignore, governs; below 1 km/h a crossing takes "
        "hours and is the static deflection",
    ),
    "train.offset": Range(
        "m", (-20_000.0, 20_000.0), (-2000.0, 2000.0),
        "start of the second train behind the first: beyond a train length and a bridge "
        "length the two passages do not meet",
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
        "km/h", (10.0, 1000.0), (40.0, 500.0),
        "line speeds of high-speed lines are at most 350-400 km/h; the check runs to 1.2 x line "
        "speed; below 10 km/h there is no dynamic effect to check",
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


MAX_SPANS = 100
"""Most spans of one continuous deck (its modes cost about spans^2 x modes to find)."""
MAX_SPAN_MODES = 20_000
"""Largest spans^2 x modes of a continuous deck (about 20-40 s to find its modes on one core)."""
MAX_TORSION_MODES = 100
"""Most torsion modes (the twist readings cost grows with their square)."""


def check_bridge(params: dict, notes: list) -> None:
    """Plausibility of validated ``[bridge]`` values, before the structure is built: every
    span and the span ratio, every per-span mass, the first frequency (given or derived,
    of every form), every mode frequency, the torsion frequency, the
    damping, and the cost of finding the modes."""
    if _is_number(params.get("span")):
        check("bridge.span", params["span"], notes)
    _check_each("bridge.spans", params.get("spans"), notes, "bridge.span")
    _check_span_ratio(params.get("spans"), notes)
    _check_each("bridge.mass_per_length", params.get("mass_per_length"), notes)
    freqs = params.get("frequencies")
    _check_each("bridge.frequencies", freqs, None, "bridge.frequency")  # every mode: refused only
    if isinstance(freqs, (list, tuple)) and _values(freqs) is not None:
        lowest = min(range(len(freqs)), key=lambda i: freqs[i])  # the first frequency: noted too
        check("bridge.frequency", freqs[lowest], notes, name=f"bridge.frequencies[{lowest}]")
    n0 = first_frequency(params)
    if n0 is not None:
        name = "bridge.frequency" if params.get("frequency") is not None else "bridge.bending_stiffness"
        check("bridge.frequency", n0, notes, name=name)
    n0 = continuous_first_frequency(params)
    if n0 is not None:
        check("bridge.frequency", n0, notes, name="bridge.bending_stiffness")
    nt = first_torsion_frequency(params)
    if nt is not None:
        check("bridge.frequency", nt, notes, name=_torsion_field(params))
    d = params.get("damping")
    if isinstance(d, (tuple, list)) and d and all(_is_number(x) for x in d):
        check("bridge.damping", max(d), notes)
    elif _is_number(d):
        check("bridge.damping", d, notes)
    check_structure_cost(params)


def _check_span_ratio(spans, notes: list) -> None:
    vals = _values(spans) if isinstance(spans, (list, tuple)) else None
    if not vals or len(vals) < 2 or min(vals) <= 0.0:
        return
    shortest = min(range(len(vals)), key=lambda i: vals[i])
    ratio = max(vals) / vals[shortest]
    r = RANGES["bridge.span_ratio"]
    if ratio > r.refuse[1]:
        raise InputError(f"bridge.spans[{shortest}]", f"{vals[shortest]:g} m beside a {max(vals):g} m "
                         f"span (ratio {ratio:.3g}, at most {r.refuse[1]:g}): {r.reason}")
    check("bridge.span_ratio", ratio, notes, name="bridge.spans")


def _longest(params: dict, key: str):
    """The value of per-span ``key`` on the longest span (or the single value)."""
    spans, v = params.get("spans"), params.get(key)
    if isinstance(v, (list, tuple)):
        i = max(range(len(spans)), key=lambda k: spans[k])
        return v[i] if i < len(v) else None
    return v


def continuous_first_frequency(params: dict) -> float | None:
    """An estimate of ``n0`` [Hz] of a continuous deck: the longest span simply supported,
    with its stiffness and mass (``None`` for the other forms).

    Interior supports only raise the frequency of the longest span, by at most about
    2.3 times (both ends fixed), so the estimate is good enough for a range check.
    """
    spans = _values(params.get("spans")) if params.get("type") == "continuous" else None
    if not spans:
        return None
    ei, m = _longest(params, "bending_stiffness"), _longest(params, "mass_per_length")
    if not (_is_number(ei) and _is_number(m)) or ei <= 0 or m <= 0:
        return None
    span = max(spans)
    return math.pi / (2.0 * span**2) * math.sqrt(ei / m)


def first_torsion_frequency(params: dict) -> float | None:
    """First torsion frequency [Hz] of a deck with fork supports over its longest span:
    ``1 / (2 l) sqrt(GJ / I_p)`` (``None`` without torsion)."""
    gj, ip = params.get("torsional_stiffness"), params.get("polar_mass_moment")
    spans = _values(params.get("spans")) or _values(params.get("span"))
    if not spans or not all(_is_number(x) for x in (gj, ip)) or gj <= 0 or ip <= 0:
        return None
    return 1.0 / (2.0 * max(spans)) * math.sqrt(gj / ip)


TYPICAL_TORSION = {"torsional_stiffness": 1e10, "polar_mass_moment": 1e5}
"""GJ [N m2] and I_p [kg m2/m] of a concrete double-track deck (orders of magnitude)."""


def _torsion_field(params: dict) -> str:
    """The torsion constant further from its typical size (it made the frequency absurd)."""
    key = max(TYPICAL_TORSION, key=lambda k: abs(math.log10(params[k] / TYPICAL_TORSION[k])))
    return f"bridge.{key}"


def check_structure_cost(params: dict) -> None:
    """Refuse decks whose modes alone would take minutes to find (before they are built)."""
    tm = params.get("torsion_modes")
    if isinstance(tm, int) and tm > MAX_TORSION_MODES:
        raise InputError("bridge.torsion_modes", f"{tm} torsion modes, at most {MAX_TORSION_MODES} "
                         "(EN 1991-2 6.4.6.1 asks for the modes up to 30 Hz; the twist readings "
                         "cost grows with the square of their number)")
    spans = params.get("spans")
    if params.get("type") != "continuous" or not isinstance(spans, (list, tuple)):
        return
    if len(spans) > MAX_SPANS:
        raise InputError("bridge.spans", f"{len(spans)} spans, at most {MAX_SPANS} in one continuous "
                         "deck (finding its modes costs about spans^2 x modes)")
    modes = params.get("modes") or 1
    if isinstance(modes, int) and len(spans) ** 2 * modes > MAX_SPAN_MODES:
        raise InputError("bridge.modes", f"{modes} modes of {len(spans)} spans: finding them costs "
                         f"spans^2 x modes = {len(spans) ** 2 * modes:,}, at most {MAX_SPAN_MODES:,} "
                         "(minutes of work before the first passage); give fewer modes")


STRUCTURE_FIELDS = {
    "simply-supported": ("bridge.span", "bridge.frequency"),
    "continuous": ("bridge.spans", "bridge.bending_stiffness"),
    "modes": ("bridge.file", "bridge.frequencies"),
}
"""Per ``[bridge] type``: the fields named for a built structure's length and first frequency."""


def check_structure(structure, kind: str, notes: list) -> None:
    """Plausibility of a built structure (the length of a modes file, the derived first
    frequency of a continuous deck): its length, its lowest frequency and, for a modes
    file, the deck mass each modal mass stands for."""
    length_field, frequency_field = STRUCTURE_FIELDS.get(kind, ("bridge", "bridge"))
    length = getattr(structure, "length", None)
    if _is_number(length):
        check("bridge.length", float(length), notes, name=length_field)
    freqs = getattr(structure, "frequencies", None)
    if freqs is not None and len(freqs) and all(_is_number(float(f)) for f in freqs):
        check("bridge.frequency", float(min(freqs)), notes, name=frequency_field)
    if kind == "modes":
        _check_modal_masses(structure, notes)


def _check_modal_masses(structure, notes: list) -> None:
    """The mass per length a mode file implies, ``M_i / int phi_i^2 dx``, for every mode kept:
    independent of how the shapes are normalised (a modal mass alone is not)."""
    import numpy as np

    length = float(structure.length)
    x = np.linspace(0.0, length, 2001)
    phi2 = np.asarray(structure.shapes(x), float) ** 2
    integral = np.sum(0.5 * (phi2[1:] + phi2[:-1]) * np.diff(x)[:, None], axis=0)
    masses = np.asarray(structure.modal_masses, float)
    for i, (mi, ii) in enumerate(zip(masses, integral)):
        if not (ii > 0.0 and np.isfinite(ii)):
            raise InputError("bridge.file", f"mode {i + 1} of the file is zero along the bridge")
        check("bridge.modal_mass_per_length", float(mi / ii), notes, name=f"bridge.modal_masses[{i}]")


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
    """Plausibility of speeds [km/h] (the lowest and the largest decide)."""
    vals = [float(v) for v in values]
    check("speeds", min(vals), notes, name=field)
    check("speeds", max(vals), notes, name=field)


def check_eccentricity(value, notes: list, field: str) -> None:
    """A track's distance from the deck axis [m], bounded even without ``half_width``."""
    if _is_number(value):
        check("eccentricity", value, notes, name=field)
