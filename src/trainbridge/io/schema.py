"""The case file described once: its tables, keys, types, units, choices and defaults.

Every table of a case file is a pydantic model below; :func:`validate_case`
checks a parsed TOML document against them and returns the typed tables
(:class:`CaseFile`), :func:`case_json_schema` gives the same description as a
JSON Schema (the web form is built from it) and :func:`key_reference` as the
key reference of docs/case-file.md.

What the schema checks: unknown tables and keys (by name, they are usually
typos), the type of every value, its range (positive lengths, fractions in
[0, 1], damping ratios in [0, 1)...), the choices of every key that takes a
name, and the rules within one table (exactly one of ``frequency`` and
``bending_stiffness``; ``values`` or ``start, stop, step``; the three torsion
keys together...). What needs the trains, the files or the models (a train
file's contents, a modes file, the plausibility of the bridge for a train) is
checked afterwards, by :mod:`trainbridge.io.case` and the objects it builds.

Every error is an :class:`~trainbridge.errors.InputError` whose field is the
key as spelled in the file (``bridge.span``, ``speeds.step``,
``train.second.offset``; a list's items are reported on the list's key).

Units are those of the file: lengths in m, masses in kg, frequencies in Hz,
speeds in km/h (converted once, to m/s, by :mod:`trainbridge.io.case`).
"""

import math
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    WithJsonSchema,
    model_validator,
)
from pydantic_core import PydanticCustomError

from ..codes.comfort import LEVELS
from ..codes.en1990_a2 import TRACKS
from ..codes.en1991_2 import DECKS
from ..errors import InputError
from ..models import CONTACT_LAWS, MODELS, get_model
from ..options import KINEMATICS
from ..structures._checks import MAX_MODES
from ..trains.distribution import DISTRIBUTIONS
from ..trains.library import BUILTIN, REAL

MAX_SPEEDS = 1_000_000
"""Most speeds one ``[speeds]`` range may give."""

BRIDGE_TYPES = ("simply-supported", "continuous", "modes")
SUPPORT_KINDS = ("pinned", "fixed")
DIRECTIONS = ("same", "opposite")
COMFORT_LEVELS = tuple(name for name, _ in LEVELS)
CHECK_TRAINS = REAL + ("eurostar",)
TORSION_KEYS = ("torsional_stiffness", "polar_mass_moment", "torsion_modes")
"""Uniform torsion with fork supports: all three or none."""


# ---------------------------------------------------------------------------
# value types: each check is written once and gives both the validation (with
# the messages the CLI prints) and the JSON Schema (with units and ranges)
# ---------------------------------------------------------------------------
def _fail(reason: str):
    return PydanticCustomError("trainbridge", "{reason}", {"reason": reason})


def _bounds_reason(x: float, gt=None, ge=None, lt=None, le=None, what="") -> str | None:
    if gt is not None and not x > gt:
        return f"must be positive, got {x!r}" if gt == 0 else f"must be above {gt:g}, got {x!r}"
    if ge is not None and not x >= ge:
        return f"must not be negative, got {x!r}" if ge == 0 else f"must be at least {ge:g}, got {x!r}"
    if lt is not None and not x < lt:
        return f"must be below {lt:g}, got {x!r}"
    if le is not None and not x <= le:
        return f"must be at most {le:g}, got {x!r}"
    return None


def _as_number(value, bounds: dict) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(f"expected a number, got {value!r}")
    if not math.isfinite(value):
        raise _fail(f"must be finite, got {value!r}")
    x = float(value)
    reason = _bounds_reason(x, **bounds)
    if reason:
        raise _fail(reason)
    return x


def _extra(unit, extra):
    out = dict(extra or {})
    if unit:
        out["unit"] = unit
    return out or None


def number(description: str, unit: str | None = None, *, gt=None, ge=None, lt=None, le=None,
           **extra):
    """A finite real number (not a bool) in the given range, ``unit`` as in the file."""
    bounds = {k: v for k, v in (("gt", gt), ("ge", ge), ("lt", lt), ("le", le)) if v is not None}
    return Annotated[
        float,
        Field(description=description, json_schema_extra=_extra(unit, extra), **bounds),
        BeforeValidator(lambda v: _as_number(v, bounds)),
    ]


def numbers(description: str, unit: str | None = None, *, what: str = "values", size=None,
            scalar_ok=False, **bounds):
    """A non-empty list of numbers (each as :func:`number`); ``size``: exactly that many."""

    def check(value):
        if scalar_ok and not isinstance(value, list):
            value = [value]
        if not isinstance(value, list):
            raise _fail(f"expected a list of {what}, got {value!r}")
        if not value:
            raise _fail(f"empty list of {what}")
        if size is not None and len(value) != size:
            raise _fail(f"expected {size} {what}, got {value!r}")
        return tuple(_as_number(v, bounds) for v in value)

    item = {"type": "number", **_json_bounds(bounds)}
    schema = {"type": "array", "items": item, "minItems": size or 1, "description": description}
    if size is not None:
        schema["maxItems"] = size
    if unit:
        schema["unit"] = unit
    if scalar_ok:
        schema = {"anyOf": [item, schema], "description": description,
                  **({"unit": unit} if unit else {})}
    return Annotated[tuple[float, ...], BeforeValidator(check), WithJsonSchema(schema)]


def _json_bounds(bounds: dict) -> dict:
    names = {"gt": "exclusiveMinimum", "ge": "minimum", "lt": "exclusiveMaximum", "le": "maximum"}
    return {names[k]: v for k, v in bounds.items()}


def number_or_list(description: str, unit: str | None = None, *, per: str, **bounds):
    """One number, or a non-empty list of them (one per ``per``)."""

    def check(value):
        if isinstance(value, list):
            if not value:
                raise _fail(f"empty list (give one value or one per {per})")
            return tuple(_as_number(v, bounds) for v in value)
        return _as_number(value, bounds)

    item = {"type": "number", **_json_bounds(bounds)}
    schema = {"anyOf": [item, {"type": "array", "items": item, "minItems": 1}],
              "description": f"{description} (one value, or one per {per})"}
    if unit:
        schema["unit"] = unit
    return Annotated[Union[float, tuple[float, ...]], BeforeValidator(check), WithJsonSchema(schema)]


def integer(description: str, *, ge: int = 1, le: int | None = None, what="a positive integer"):
    """An integer (not a bool) in ``[ge, le]``."""

    def check(value):
        if isinstance(value, bool) or not isinstance(value, int):
            raise _fail(f"must be {what}, got {value!r}")
        if value < ge:
            raise _fail(f"must be at least {ge}, got {value!r}" if ge else
                        f"must not be negative, got {value!r}")
        if le is not None and value > le:
            raise _fail(f"too many ({value}); at most {le}")
        return value

    return Annotated[int, Field(description=description, ge=ge, **({"le": le} if le is not None else {})),
                     BeforeValidator(check)]


def modes_count(description: str):
    """A number of modes, 1 .. MAX_MODES."""

    def check(value):
        if isinstance(value, bool) or not isinstance(value, int):
            raise _fail(f"must be a positive integer, got {value!r}")
        if value < 1:
            raise _fail(f"must be at least 1, got {value!r}")
        if value > MAX_MODES:
            raise _fail(f"too many modes ({value}); at most {MAX_MODES}")
        return value

    return Annotated[int, Field(description=description, ge=1, le=MAX_MODES), BeforeValidator(check)]


def choice(description: str, names, *, normalise=True, **extra):
    """One of ``names`` (case-insensitive, surrounding spaces ignored)."""
    names = tuple(names)

    def check(value):
        if not isinstance(value, str):
            raise _fail(f"expected a string, got {value!r}")
        key = value.strip().lower() if normalise else value
        if key not in names:
            raise _fail(f"must be one of {', '.join(names)}, got {value!r}")
        return key

    return Annotated[Literal[names], BeforeValidator(check),
                     Field(description=description, json_schema_extra=extra or None)]


def text(description: str, what: str = "a string", **extra):
    """A non-empty string."""

    def check(value):
        if not isinstance(value, str) or not value.strip():
            raise _fail(f"expected {what}, got {value!r}")
        return value

    return Annotated[str, BeforeValidator(check),
                     Field(description=description, json_schema_extra=extra or None)]


def texts(description: str, what: str, empty: str, **extra):
    """One string or a non-empty list of strings (kept as given: a str or a tuple)."""

    def check(value):
        if isinstance(value, list):
            if not value:
                raise _fail(empty)
            for v in value:
                if not isinstance(v, str) or not v.strip():
                    raise _fail(f"expected {what}, got {v!r}")
            return tuple(value)
        if not isinstance(value, str) or not value.strip():
            raise _fail(f"expected {what} or a list of them, got {value!r}")
        return value

    item = {"type": "string", "minLength": 1, **extra}
    schema = {"anyOf": [item, {"type": "array", "items": item, "minItems": 1}],
              "description": description}
    return Annotated[Union[str, tuple[str, ...]], BeforeValidator(check), WithJsonSchema(schema)]


def flag(description: str):
    """``true`` or ``false``."""

    def check(value):
        if not isinstance(value, bool):
            raise _fail(f"expected true or false, got {value!r}")
        return value

    return Annotated[bool, BeforeValidator(check), Field(description=description)]


def _support(value):
    if isinstance(value, str):
        key = value.strip().lower()
        if key not in SUPPORT_KINDS:
            raise _fail(f"each support is {', '.join(SUPPORT_KINDS)} or a spring stiffness "
                        f"[N/m], got {value!r}")
        return key
    return _as_number(value, {"gt": 0})


def _supports(value):
    if not isinstance(value, list) or not value:
        raise _fail(f'expected a list like ["pinned", "fixed", 1.2e9], got {value!r}')
    return tuple(_support(v) for v in value)


Supports = Annotated[
    tuple[Union[Literal[SUPPORT_KINDS], float], ...],
    BeforeValidator(_supports),
    WithJsonSchema({
        "type": "array", "minItems": 2,
        "items": {"anyOf": [{"enum": list(SUPPORT_KINDS)},
                            {"type": "number", "exclusiveMinimum": 0, "unit": "N/m"}]},
        "description": "one per support, from the entry abutment: \"pinned\", \"fixed\" or a "
                       "vertical spring stiffness [N/m] (rotation free); len(spans) + 1 entries",
    }),
]


def _model_name(value):
    if not isinstance(value, str):
        raise _fail(f"expected a model name, got {value!r}")
    return get_model(value, "train.model").name  # the registry's words for unknown names


ModelName = Annotated[
    Literal[tuple(MODELS)],
    BeforeValidator(_model_name),
    Field(description="how the passage is computed (aliases such as \"tlm\" accepted)",
          json_schema_extra={"descriptions": {m.name: m.description for m in MODELS.values()},
                             "aliases": {a: m.name for m in MODELS.values() for a in m.aliases}}),
]


# ---------------------------------------------------------------------------
# tables
# ---------------------------------------------------------------------------
class Table(BaseModel):
    """A table of the case file: unknown keys refused, values typed and checked."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=False)

    def given(self) -> dict:
        """The keys given in the file, with their validated values."""
        return {k: getattr(self, k) for k in self.model_fields_set}


Damping = number_or_list("damping ratio of the modes (may be omitted only for `trainbridge "
                         "check`, which then takes EN 1991-2 Table 6.6); with torsion a list has "
                         "one value per bending mode then one per torsion mode", per="mode",
                         ge=0.0, lt=1.0)
HalfWidth = number("half width of the deck: eccentricities beyond it are refused", "m", gt=0.0)


GJ = number("torsional stiffness GJ (torsion: all three keys or none)", "N m2", gt=0.0)
PolarMass = number("polar mass moment I_p of the deck per length", "kg m2/m", gt=0.0)
TorsionModes = modes_count("number of torsion modes kept")


class _Torsion(Table):
    """A deck that may twist: ``torsional_stiffness``, ``polar_mass_moment``, ``torsion_modes``."""

    @model_validator(mode="after")
    def _all_or_none(self):
        given = [k for k in TORSION_KEYS if getattr(self, k) is not None]
        missing = [k for k in TORSION_KEYS if getattr(self, k) is None]
        if given and missing:
            raise InputError(f"bridge.{missing[0]}", f"missing: torsion needs {', '.join(TORSION_KEYS)} "
                             f"together (given: {', '.join(given)})")
        return self

    @property
    def torsion(self) -> dict:
        """The torsion keys given (all three or none)."""
        return {k: getattr(self, k) for k in TORSION_KEYS if getattr(self, k) is not None}


class SimplySupported(_Torsion):
    """``type = "simply-supported"``: one span on two pinned supports, sine modes."""

    type: choice("bridge type", ["simply-supported"]) = "simply-supported"
    span: number("span length", "m", gt=0.0)
    mass_per_length: number("mass per length of the deck", "kg/m", gt=0.0)
    frequency: number("first natural frequency (give this or bending_stiffness)", "Hz",
                      gt=0.0) | None = None
    bending_stiffness: number("bending stiffness EI (give this or frequency)", "N m2",
                              gt=0.0) | None = None
    damping: Damping | None = None
    modes: modes_count("number of bending modes kept") = 1
    half_width: HalfWidth | None = None
    torsional_stiffness: GJ | None = None
    polar_mass_moment: PolarMass | None = None
    torsion_modes: TorsionModes | None = None

    @model_validator(mode="after")
    def _stiffness(self):
        if (self.frequency is None) == (self.bending_stiffness is None):
            raise InputError("bridge.frequency", "give exactly one of frequency and bending_stiffness")
        return self


class Continuous(_Torsion):
    """``type = "continuous"``: a beam over several spans, exact Euler-Bernoulli modes."""

    type: choice("bridge type", ["continuous"])
    spans: numbers("span lengths from the entry abutment", "m", what="span lengths [m]", gt=0.0)
    mass_per_length: number_or_list("mass per length", "kg/m", per="span", gt=0.0)
    bending_stiffness: number_or_list("bending stiffness EI", "N m2", per="span", gt=0.0)
    supports: Supports | None = None
    damping: Damping | None = None
    modes: modes_count("number of bending modes kept") = 1
    half_width: HalfWidth | None = None
    torsional_stiffness: GJ | None = None
    polar_mass_moment: PolarMass | None = None
    torsion_modes: TorsionModes | None = None


class Modes(Table):
    """``type = "modes"``: mode shapes from a file (an export of a finite-element program)."""

    type: choice("bridge type", ["modes"])
    file: text("mode shapes: CSV with the position along the track [m] then one column per mode "
               "(relative to the case file)", "a file name", format="path")
    frequencies: numbers("natural frequency of each shape column, ascending", "Hz",
                         what="frequencies [Hz]", gt=0.0)
    modal_masses: numbers("modal mass of each shape column (int m phi^2 dx)", "kg",
                          what="modal masses [kg]", gt=0.0)
    damping: Damping | None = None
    modes: modes_count("number of modes kept (default: every column)") | None = None
    half_width: HalfWidth | None = None


def _bridge_type(value):
    if not isinstance(value, dict):
        return getattr(value, "type", None)
    kind = value.get("type", "simply-supported")
    if isinstance(kind, str) and kind.strip().lower() in BRIDGE_TYPES:
        return kind.strip().lower()
    raise InputError("bridge.type", f"must be one of {', '.join(BRIDGE_TYPES)}, got {kind!r}")


BridgeTable = Annotated[
    Union[Annotated[SimplySupported, Tag("simply-supported")],
          Annotated[Continuous, Tag("continuous")],
          Annotated[Modes, Tag("modes")]],
    Discriminator(_bridge_type),
]

Eccentricity = number("transverse distance of the track's axis from the deck axis (needs "
                      "torsion to matter; within bridge.half_width)", "m")


class SecondTrain(Table):
    """``[train.second]``: a train on the other track at the same time (travelling loads)."""

    name: text("one built-in train", "one train name", choices=list(BUILTIN)) | None = None
    file: text("one train file (relative to the case file)", "one file name",
               format="path") | None = None
    eccentricity: Eccentricity = 0.0
    direction: choice("direction of travel; \"opposite\" enters at x = L", DIRECTIONS) = "same"
    offset: number("travel of its front axle to its entry when the first train enters", "m") = 0.0
    speed_kmh: number("its speed (default: the first train's)", "km/h", gt=0.0) | None = None

    @model_validator(mode="after")
    def _one_train(self):
        if (self.name is None) == (self.file is None):
            raise InputError("train.second.name", "give one train: a name or a file")
        return self


class Train(Table):
    """``[train]``: the trains (several are run one after the other) and the model."""

    name: texts("built-in trains: a name or a list; \"hslm-a\" stands for the ten HSLM-A, "
                "\"hslm-b\" needs hslm_b_forces and hslm_b_spacing", "a train name",
                "empty list of trains", enum=list(BUILTIN) + ["hslm-a", "hslm-b"]) | None = None
    file: texts("train files (relative to the case file)", "a file name",
                "empty list of train files", format="path") | None = None
    model: ModelName = "moving-loads"
    hslm_b_forces: integer("HSLM-B: number of point forces N read off EN 1991-2 Fig. E.4 for "
                           "the span") | None = None
    hslm_b_spacing: number("HSLM-B: spacing d of the forces read off EN 1991-2 Fig. E.4", "m",
                           gt=0.0) | None = None
    eccentricity: Eccentricity = 0.0
    second: SecondTrain | None = None

    @model_validator(mode="after")
    def _some_train(self):
        if self.name is None and self.file is None:
            raise InputError("train.name", "give a train name (or a list of names) or a train file")
        return self


class Speeds(Table):
    """``[speeds]``: the speeds of the sweep, a list or a range (stop included)."""

    values: numbers("speeds", "km/h", what="speeds", scalar_ok=True, gt=0.0) | None = None
    start: number("first speed of the range", "km/h", gt=0.0) | None = None
    stop: number("last speed of the range (included)", "km/h") | None = None
    step: number("step of the range", "km/h", gt=0.0) | None = None

    @model_validator(mode="before")
    @classmethod
    def _values_or_range(cls, data):
        if not isinstance(data, dict):
            return data
        rng = [k for k in ("start", "stop", "step") if k in data]
        if "values" in data and rng:
            raise InputError(f"speeds.{rng[0]}", "give either values or start/stop/step, not both")
        if "values" not in data:
            if not rng:
                raise InputError("speeds", "give values = [...] or start, stop and step (km/h)")
            for k in ("start", "stop", "step"):
                if k not in data:
                    raise InputError(f"speeds.{k}", "missing (start, stop and step go together)")
        step = data.get("step")
        if isinstance(step, (int, float)) and not isinstance(step, bool) and step == 0:
            raise InputError("speeds.step", "must not be zero")
        return data

    @model_validator(mode="after")
    def _range(self):
        if self.values is None:
            if self.stop <= self.start:
                raise InputError(
                    "speeds.stop",
                    f"the range must increase: stop {self.stop:g} is not above start "
                    f"{self.start:g} (for a single speed use values = [...])",
                )
            if self.count() > MAX_SPEEDS:
                raise InputError("speeds.step", f"{self.count()} speeds is too many (at most {MAX_SPEEDS})")
        return self

    def count(self) -> int:
        """Number of speeds."""
        if self.values is not None:
            return len(self.values)
        return int(math.floor((self.stop - self.start) / self.step * (1.0 + 1e-12) + 1e-9)) + 1


Fraction = number("reading point as a fraction of the bridge length", ge=0.0, le=1.0)


class Output(Table):
    """``[output]``: where the response is read."""

    position: Fraction = 0.5
    positions: numbers("several reading points (fractions of the bridge length): the maxima "
                       "over them, rows gain where they occur", what="fractions of the bridge "
                       "length", ge=0.0, le=1.0) | None = None
    eccentricity: number("line where displacement and acceleration are read (default the "
                         "train's)", "m") | None = None

    @model_validator(mode="before")
    @classmethod
    def _one_form(cls, data):
        if isinstance(data, dict) and "position" in data and "positions" in data:
            raise InputError("output.positions", "give either position or positions, not both")
        return data


class Analysis(Table):
    """``[analysis]``: how the passage is integrated."""

    kinematics: choice("wheel kinematics: \"paper\" (convective terms neglected) or \"exact\"",
                       KINEMATICS) = "paper"
    time_step: number("integration time step (default: chosen automatically)", "s",
                      gt=0.0) | None = None
    contact: choice("wheel-rail contact law (interaction models)", CONTACT_LAWS) = "permanent"
    hertz_constant: number("Hertzian constant C_H of unilateral contact", "N/m^1.5",
                           gt=0.0) | None = None
    contact_filter_hz: number("low-pass cut-off of the filtered contact force ratio", "Hz",
                              gt=0.0) | None = None


class Track(Table):
    """``[track]``: rail irregularities and the distribution of the axle loads."""

    profile: text("rail irregularity profile, CSV x [m], r [m] (relative to the case file)",
                  "a string", format="path") | None = None
    spectrum: text("rail irregularity spectrum by name", "a string") | None = None
    seed: integer("random seed of the spectrum's sample", ge=0, what="an integer") | None = None
    wavelengths: numbers("shortest and longest wavelength of the sample", "m", size=2,
                         what="[min, max] in m", gt=0.0) | None = None
    load_distribution: choice("\"sleepers\": each axle load spread over three sleepers "
                              "(EN 1991-2 6.3.6.1; models moving-loads, der, lir)",
                              DISTRIBUTIONS) | None = None
    sleeper_spacing: number("sleeper spacing (default 0.6)", "m", gt=0.0) | None = None

    @model_validator(mode="before")
    @classmethod
    def _profile_or_spectrum(cls, data):
        if not isinstance(data, dict):
            return data
        if any(k not in ("load_distribution", "sleeper_spacing") for k in data):
            if "profile" in data and "spectrum" in data:
                raise InputError("track.spectrum", "give either profile or spectrum, not both")
            if "profile" in data:
                for k in ("seed", "wavelengths"):
                    if k in data:
                        raise InputError(f"track.{k}", "only used with spectrum, not with a profile file")
            elif "spectrum" not in data and all(k in cls.model_fields for k in data):
                raise InputError("track", 'give profile = "FILE.csv" or spectrum = "NAME"')
        return data

    @model_validator(mode="after")
    def _sleepers(self):
        if self.wavelengths is not None and not self.wavelengths[0] < self.wavelengths[1]:
            raise InputError("track.wavelengths", f"min must be below max, got {list(self.wavelengths)!r}")
        if self.sleeper_spacing is not None and self.load_distribution != "sleepers":
            raise InputError("track.sleeper_spacing", 'only used with load_distribution = "sleepers"')
        return self

    @property
    def irregular(self) -> bool:
        """Rail irregularities are given (a profile or a spectrum)."""
        return self.profile is not None or self.spectrum is not None


def _check_trains(value):
    names = value if isinstance(value, list) else [value]
    for n in names:
        if not isinstance(n, str) or n.strip().lower() not in CHECK_TRAINS:
            raise _fail(f"expected real trains of the library ({', '.join(CHECK_TRAINS)}), got {n!r}")
    return tuple(n.strip().lower() for n in names)


class Check(Table):
    """``[check]``: the EN 1991-2 dynamic check (``trainbridge check``)."""

    line_speed_kmh: number("maximum line speed", "km/h", gt=0.0) | None = None
    deck: choice("deck type (EN 1991-2 Table 6.6 damping)", DECKS) | None = None
    track: choice("track form (EN 1990 A2.4.4.2.1 acceleration limit)", TRACKS) | None = None
    trains: Annotated[
        tuple[Literal[CHECK_TRAINS], ...], BeforeValidator(_check_trains),
        WithJsonSchema({"type": "array", "items": {"enum": list(CHECK_TRAINS)},
                        "description": "real trains checked besides HSLM-A"}),
    ] | None = None
    positions: numbers("reading points (fractions of the bridge length, inside (0, 1))",
                       what="fractions of the bridge length", gt=0.0, lt=1.0) | None = None
    comfort: flag("also check passenger comfort (EN 1990 A2.4.4.3)") | None = None
    comfort_level: choice("comfort level", COMFORT_LEVELS) | None = None
    comfort_deflection_ratio: number("L/delta limit of the comfort check (given instead of the "
                                     "standard's)", gt=0.0) | None = None

    def given(self) -> dict:
        out = super().given()
        if "trains" in out:
            out["trains"] = list(out["trains"])
        if "positions" in out:
            out["positions"] = list(out["positions"])
        return out


TABLES = {
    "bridge": "the structure",
    "train": "the trains and the model",
    "speeds": "the speeds [km/h]",
    "output": "where the response is read",
    "analysis": "how the passage is computed",
    "track": "rail irregularities and load distribution",
    "check": "the EN 1991-2 check",
}


class CaseFile(Table):
    """A case file: ``[bridge]`` always; ``[train]`` and ``[speeds]`` for ``trainbridge run``."""

    model_config = ConfigDict(extra="forbid", frozen=True,
                              json_schema_extra={"title": "trainbridge case file"})

    bridge: BridgeTable
    train: Train | None = None
    speeds: Speeds | None = None
    output: Output | None = None
    analysis: Analysis | None = None
    track: Track | None = None
    check: Check | None = None


# ---------------------------------------------------------------------------
# entry points
# ---------------------------------------------------------------------------
def validate_case(data) -> CaseFile:
    """The typed tables of a parsed case file; InputError naming the first bad key."""
    if not isinstance(data, dict):
        raise InputError("case", "a case file must be a TOML table")
    for k, v in data.items():
        if k not in TABLES:
            if isinstance(v, dict):
                raise InputError(k, f"unknown table [{k}]")
            raise InputError(k, f"unknown top-level key {k!r} (keys belong in tables: "
                             f"{', '.join(TABLES)})")
    try:
        return CaseFile.model_validate(data)
    except ValidationError as exc:
        raise _input_error(exc, data) from None


def validate_bridge(table) -> "SimplySupported | Continuous | Modes":
    """The ``[bridge]`` table validated on its own."""
    if not isinstance(table, dict):
        raise InputError("bridge", "[bridge] must be a table")
    return validate_case({"bridge": table}).bridge


def case_json_schema() -> dict:
    """The case file as a JSON Schema (draft 2020-12): tables, keys, types, units, ranges, choices.

    Each key carries its ``description`` and, where it has one, its ``unit``
    as written in the file; choices are ``enum``; defaults are ``default``.
    """
    return CaseFile.model_json_schema()


def _table_order(err) -> tuple:
    loc = err["loc"]
    first = loc[0] if loc else ""
    table = list(TABLES).index(first) if first in TABLES else len(TABLES)
    return (table, 0 if err["type"] == "extra_forbidden" else 1)


def _input_error(exc: ValidationError, data: dict) -> InputError:
    errors = sorted(exc.errors(include_url=False), key=_table_order)
    err = errors[0]
    error = (err.get("ctx") or {}).get("error")
    if isinstance(error, InputError):
        return error
    loc = [p for p in err["loc"] if isinstance(p, str) and p not in BRIDGE_TYPES]
    field = ".".join(loc) or "case"
    kind = err["type"]
    if kind == "extra_forbidden":
        *table, key = loc
        where = ".".join(table)
        reason = f"unknown key {key!r} in [{where}]"
        if where == "bridge":
            kind_name = _bridge_type(data["bridge"])
            allowed = [k for k in _BRIDGE_MODELS[kind_name].model_fields if k != "type"]
            reason += f" (type {kind_name!r} takes {', '.join(allowed)})"
        return InputError(field, reason)
    if kind == "missing":
        if len(loc) == 1:
            return InputError(field, f"missing table [{field}]")
        if loc[0] == "bridge" and isinstance(data.get("bridge"), dict) and "type" in data["bridge"]:
            return InputError(field, f"missing (type {_bridge_type(data['bridge'])!r})")
        return InputError(field, "missing")
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return InputError(field, f"[{field}] must be a table")
    return InputError(field, err["msg"])


_BRIDGE_MODELS = {"simply-supported": SimplySupported, "continuous": Continuous, "modes": Modes}
