"""The case file described once: its tables, keys, types, units, choices and defaults.

Every table of a case file is a pydantic model below; :func:`validate_case`
checks a parsed TOML document against them and returns the typed tables
(:class:`CaseFile`), :func:`case_json_schema` gives the same description as a
JSON Schema (the web form is built from it, and the key reference
docs/case-file.md by :mod:`trainbridge.io.case_reference`).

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
from typing import Annotated, Literal

from pydantic import (
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    WithJsonSchema,
    model_validator,
)

from ..codes.comfort import LEVELS
from ..codes.en1990_a2 import TRACKS
from ..codes.en1991_2 import DECKS
from ..errors import InputError
from ..fields import Table, choice, fail, flag, input_error, integer, number, numbers, text, texts
from ..models import CONTACT_LAWS, MODELS, get_model
from ..options import KINEMATICS
from ..structures.tables import BridgeTable, bridge_hint
from ..trains.distribution import DISTRIBUTIONS
from ..trains.library import BUILTIN, REAL

MAX_SPEEDS = 1_000_000
"""Most speeds one ``[speeds]`` range may give."""

DIRECTIONS = ("same", "opposite")
COMFORT_LEVELS = tuple(name for name, _ in LEVELS)
CHECK_TRAINS = REAL + ("eurostar",)


def _model_name(value):
    if not isinstance(value, str):
        raise fail(f"expected a model name, got {value!r}")
    return get_model(value, "train.model").name  # the registry's words for unknown names


def _model_choices(schema: dict) -> None:
    """The registered models, read when the JSON Schema is made (a new model appears in it)."""
    schema["enum"] = list(MODELS)
    schema["descriptions"] = {m.name: m.description for m in MODELS.values()}
    schema["aliases"] = {a: m.name for m in MODELS.values() for a in m.aliases}


ModelName = Annotated[
    str,
    BeforeValidator(_model_name),
    Field(description="how the passage is computed (aliases such as \"tlm\" accepted)",
          json_schema_extra=_model_choices),
]


# ---------------------------------------------------------------------------
# tables
# ---------------------------------------------------------------------------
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
    def _some_train(self, info: ValidationInfo):
        if (info.context or {}).get("command") == "fatigue":
            other = sorted(self.model_fields_set - {"model"})
            if other:
                raise InputError(f"train.{other[0]}", "a fatigue case takes only [train] model "
                                 "(the trains come from fatigue.traffic)")
            return self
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
            span = (self.stop - self.start) / self.step  # inf for a step of 5e-324
            if not span < MAX_SPEEDS:
                raise InputError("speeds.step", f"{span + 1:.3g} speeds is too many (at most {MAX_SPEEDS})")
        return self

    def count(self) -> int:
        """Number of speeds."""
        if self.values is not None:
            return len(self.values)
        return math.floor((self.stop - self.start) / self.step * (1.0 + 1e-12) + 1e-9) + 1


Fraction = number("reading point as a fraction of the bridge length", ge=0.0, le=1.0)


class Output(Table):
    """``[output]``: where the response is read."""

    position: Fraction = 0.5
    positions: numbers("several reading points (fractions of the bridge length): the maxima "
                       "over them, rows gain where they occur", what="fractions of the bridge "
                       "length", ge=0.0, le=1.0) | None = None
    eccentricity: number("line where displacement and acceleration are read (default the "
                         "train's)", "m") | None = None
    forces: flag("bending moments and shear forces at the reading point in the rows of run "
                 "(default on where the deck has a beam model; false: a travelling-load sweep "
                 "about five times faster); in check, true adds phi'dyn of the moments") | None = None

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
            raise fail(f"expected real trains of the library ({', '.join(CHECK_TRAINS)}), got {n!r}")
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


class Traffic(Table):
    """One train type of the ``[fatigue]`` traffic."""

    train: text("a train of the library", "a train name")
    per_day: number("trains of this type per day", ge=0.0)
    speed_kmh: number("its speed (default: the train's own, for the fatigue trains of "
                      "EN 1991-2 Annex D)", "km/h", gt=0.0) | None = None


def _traffic(value):
    if not isinstance(value, list) or not value:
        raise fail(f"expected a non-empty list of {{train, per_day, speed_kmh}}, got {value!r}")
    return value


FATIGUE_MISSING = {
    "traffic": "the traffic, a list of {train, per_day, speed_kmh}",
    "design_life_years": "the design life [years]",
    "section_modulus": "the section modulus W [m3] at the reading point (stress = M / W)",
    "detail_category": "the detail category of EN 1993-1-9 [N/mm2]",
}


class Fatigue(Table):
    """``[fatigue]``: the fatigue verification (``trainbridge fatigue``), EN 1993-1-9."""

    traffic: Annotated[tuple[Traffic, ...], BeforeValidator(_traffic),
                       Field(description="the traffic: one table per train type",
                             json_schema_extra={"minItems": 1})]
    design_life_years: number("design life", "years", gt=0.0)
    section_modulus: number("section modulus W at the reading point (stress = M / W)", "m3",
                            gt=0.0)
    detail_category: number("detail category Delta sigma_C of EN 1993-1-9 (stress range at "
                            "2e6 cycles)", "N/mm2", gt=0.0)


TABLES = {
    "bridge": "the structure",
    "train": "the trains and the model",
    "speeds": "the speeds [km/h]",
    "output": "where the response is read",
    "analysis": "how the passage is computed",
    "track": "rail irregularities and load distribution",
    "check": "the EN 1991-2 check",
    "fatigue": "the fatigue verification",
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
    fatigue: Fatigue | None = None


# ---------------------------------------------------------------------------
# entry points
# ---------------------------------------------------------------------------
def validate_case(data, command: str = "run") -> CaseFile:
    """The typed tables of a parsed case file; InputError naming the first bad key.

    ``command``: the command that reads the case (``"fatigue"``: ``[train]``
    takes only ``model``).
    """
    if not isinstance(data, dict):
        raise InputError("case", "a case file must be a TOML table")
    for k, v in data.items():
        if k not in TABLES:
            if isinstance(v, dict):
                raise InputError(k, f"unknown table [{k}]")
            raise InputError(k, f"unknown top-level key {k!r} (keys belong in tables: "
                             f"{', '.join(TABLES)})")
    try:
        return CaseFile.model_validate(data, context={"command": command})
    except ValidationError as exc:
        raise input_error(exc, order=tuple(TABLES), hint=lambda kind, loc: _hint(kind, loc, data)) from None


def _hint(kind: str, loc: list, data: dict) -> str:
    """What a message on an unknown or a missing key adds."""
    if loc[0] == "bridge":
        return bridge_hint(kind, data.get("bridge"), loc[-1])
    if kind == "missing" and loc[0] == "fatigue" and len(loc) == 2:
        return f": {FATIGUE_MISSING[loc[1]]}"
    return ""


def case_json_schema() -> dict:
    """The case file as a JSON Schema (draft 2020-12): tables, keys, types, units, ranges, choices.

    Each key carries its ``description`` and, where it has one, its ``unit``
    as written in the file; choices are ``enum``; defaults are ``default``.
    """
    return CaseFile.model_json_schema()
