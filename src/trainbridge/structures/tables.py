"""The ``[bridge]`` table of a case file, one table per bridge type, and the registry of types.

Each bridge type is one entry of :data:`BRIDGE_TYPES`: its table (keys, units,
ranges, the rules within the table) and the function that builds its
structure from the validated keys. :func:`validate_bridge` checks a table,
the case file's schema (:mod:`trainbridge.io.schema`) takes :data:`BridgeTable`
as its ``[bridge]``, and :mod:`trainbridge.structures.factory` builds.

Adding a bridge type: its structure module (satisfying
:class:`~trainbridge.structures.protocol.Structure`) with its table (a
:class:`BridgeKeys` subclass), and one :class:`BridgeType` entry in ``_TYPES``
(or :func:`register_bridge_type`). The registry is read when a case is
validated, so the schema, its JSON Schema and the factory know the type at once.
"""

from dataclasses import dataclass
from types import MappingProxyType
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, ValidationError, WithJsonSchema, model_validator
from pydantic_core import PydanticCustomError

from ..errors import InputError
from ..fields import (
    Table,
    as_number,
    choice,
    fail,
    input_error,
    modes_count,
    number,
    number_or_list,
    numbers,
    text,
)
from ._checks import MAX_MODES

SUPPORT_KINDS = ("pinned", "fixed")
"""Support kinds of a continuous beam besides a spring (a number, its stiffness in N/m)."""
TORSION_KEYS = ("torsional_stiffness", "polar_mass_moment", "torsion_modes")
"""Uniform torsion with fork supports: all three or none."""


def _support(value):
    if isinstance(value, str):
        key = value.strip().lower()
        if key not in SUPPORT_KINDS:
            raise fail(f"each support is {', '.join(SUPPORT_KINDS)} or a spring stiffness "
                        f"[N/m], got {value!r}")
        return key
    return as_number(value, {"gt": 0})


def _supports(value):
    if not isinstance(value, list) or not value:
        raise fail(f'expected a list like ["pinned", "fixed", 1.2e9], got {value!r}')
    out = []
    for i, v in enumerate(value):  # the entry named: bridge.supports[i]
        if isinstance(v, (bool, list, dict)):
            raise fail(f'expected a list like ["pinned", "fixed", 1.2e9], got {value!r}')
        try:
            out.append(_support(v))
        except PydanticCustomError as exc:
            reason = exc.message()
            if not isinstance(v, str):
                reason = f"a vertical support stiffness [N/m] {reason}"
            raise InputError(f"bridge.supports[{i}]", reason) from None
    return tuple(out)


Supports = Annotated[
    tuple[Literal[SUPPORT_KINDS] | float, ...],
    BeforeValidator(_supports),
    WithJsonSchema({
        "type": "array", "minItems": 2,
        "items": {"anyOf": [{"enum": list(SUPPORT_KINDS)},
                            {"type": "number", "exclusiveMinimum": 0, "unit": "N/m"}]},
        "description": "one per support, from the entry abutment: \"pinned\", \"fixed\" or a "
                       "vertical spring stiffness [N/m] (rotation free); len(spans) + 1 entries",
    }),
]


Damping = number_or_list("damping ratio of the modes (may be omitted only for `trainbridge "
                         "check`, which then takes EN 1991-2 Table 6.6); with torsion a list has "
                         "one value per bending mode then one per torsion mode", per="mode",
                         ge=0.0, lt=1.0)
HalfWidth = number("half width of the deck: eccentricities beyond it are refused", "m", gt=0.0)


GJ = number("torsional stiffness GJ (torsion: all three keys or none)", "N m2", gt=0.0)
PolarMass = number("polar mass moment I_p of the deck per length", "kg m2/m", gt=0.0)
TorsionModes = modes_count("number of torsion modes kept", MAX_MODES)


class BridgeKeys(Table):
    """A ``[bridge]`` table: the base of every bridge type's table (``type``, ``damping`` and
    ``modes`` are expected by the factory)."""

    @classmethod
    def structure_keys(cls, params: dict) -> dict:
        """The keyword arguments of the type's constructor from the table's keys."""
        return params


class _Torsion(BridgeKeys):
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


def _one_span(value, field: str):
    """A per-span list of a single span is its one value."""
    if isinstance(value, tuple):
        if len(value) != 1:
            raise InputError(f"bridge.{field}", f"{len(value)} values given for 1 span "
                             "(a simply supported deck has one span)")
        return value[0]
    return value


class SimplySupported(_Torsion):
    """``type = "simply-supported"``: one span on two pinned supports, sine modes."""

    type: choice("bridge type", ["simply-supported"]) = "simply-supported"
    span: number("span length", "m", gt=0.0)
    mass_per_length: number_or_list("mass per length of the deck", "kg/m", per="span", gt=0.0)
    frequency: number("first natural frequency (give this or bending_stiffness)", "Hz",
                      gt=0.0) | None = None
    bending_stiffness: number_or_list("bending stiffness EI (give this or frequency)", "N m2",
                                      per="span", gt=0.0) | None = None
    damping: Damping | None = None
    modes: modes_count("number of bending modes kept", MAX_MODES) = 1
    half_width: HalfWidth | None = None
    torsional_stiffness: GJ | None = None
    polar_mass_moment: PolarMass | None = None
    torsion_modes: TorsionModes | None = None

    @model_validator(mode="after")
    def _stiffness(self):
        if (self.frequency is None) == (self.bending_stiffness is None):
            raise InputError("bridge.frequency", "give exactly one of frequency and bending_stiffness")
        for key in ("mass_per_length", "bending_stiffness"):
            object.__setattr__(self, key, _one_span(getattr(self, key), key))
        return self


class Continuous(_Torsion):
    """``type = "continuous"``: a beam over several spans, exact Euler-Bernoulli modes."""

    type: choice("bridge type", ["continuous"])
    spans: numbers("span lengths from the entry abutment", "m", what="span lengths [m]", gt=0.0)
    mass_per_length: number_or_list("mass per length", "kg/m", per="span", gt=0.0)
    bending_stiffness: number_or_list("bending stiffness EI", "N m2", per="span", gt=0.0)
    supports: Supports | None = None
    damping: Damping | None = None
    modes: modes_count("number of bending modes kept", MAX_MODES) = 1
    half_width: HalfWidth | None = None
    torsional_stiffness: GJ | None = None
    polar_mass_moment: PolarMass | None = None
    torsion_modes: TorsionModes | None = None


class Modes(BridgeKeys):
    """``type = "modes"``: mode shapes from a file (an export of a finite-element program)."""

    type: choice("bridge type", ["modes"])
    file: text("mode shapes: CSV with the position along the track [m] then one column per mode "
               "(relative to the case file)", "a file name", format="path")
    frequencies: numbers("natural frequency of each shape column, ascending", "Hz",
                         what="frequencies [Hz]", gt=0.0)
    modal_masses: numbers("modal mass of each shape column (int m phi^2 dx)", "kg",
                          what="modal masses [kg]", gt=0.0)
    moment_file: text("modal bending moments [N m per unit modal coordinate]: a file of the "
                      "same form as file (same positions, one column per mode; relative to the "
                      "case file)", "a file name", format="path") | None = None
    damping: Damping | None = None
    modes: modes_count("number of modes kept (default: every column)", MAX_MODES) | None = None
    half_width: HalfWidth | None = None

    @classmethod
    def structure_keys(cls, params: dict) -> dict:
        p = dict(params)
        p["path"] = p.pop("file")
        return p


@dataclass(frozen=True)
class BridgeType:
    """One bridge type of the registry.

    Attributes
    ----------
    name : str
        As written in case files (``[bridge] type``).
    table : type
        Its ``[bridge]`` table (a :class:`~trainbridge.fields.Table`).
    build : str
        ``"module:callable"`` that takes the table's keys (``damping`` and
        ``modes`` included; torsion keys excluded) and returns the bending
        structure; imported only when a structure is built.
    description : str
        One line for help texts and the web form.
    """

    name: str
    table: type
    build: str
    description: str

    @property
    def torsion(self) -> bool:
        """The table takes the torsion keys (the deck may twist)."""
        return all(k in self.table.model_fields for k in TORSION_KEYS)

    def load_build(self):
        """The structure's constructor (imported now)."""
        import importlib

        module, _, attr = self.build.partition(":")
        obj = importlib.import_module(module)
        for part in attr.split("."):
            obj = getattr(obj, part)
        return obj


_TYPES = {
    t.name: t
    for t in (
        BridgeType("simply-supported", SimplySupported, "trainbridge.bridge:Bridge",
                   "one span on two pinned supports, sine modes"),
        BridgeType("continuous", Continuous, "trainbridge.structures.continuous:ContinuousBeam",
                   "a beam over several spans, exact Euler-Bernoulli modes"),
        BridgeType("modes", Modes, "trainbridge.structures.modal_moments:modal_bridge_from_files",
                   "mode shapes from a file (finite-element export)"),
    )
}
BRIDGE_TYPES = MappingProxyType(_TYPES)
"""Bridge type name -> :class:`BridgeType` (read-only; add with :func:`register_bridge_type`);
the first is the default."""
DEFAULT_TYPE = next(iter(BRIDGE_TYPES))


def register_bridge_type(entry: BridgeType) -> BridgeType:
    """Add a bridge type (a new type: its structure module, its table and this one call).

    The case file's ``[bridge]`` table, its JSON Schema and the factory read the
    registry when they run, so the type is usable at once.
    """
    if entry.name in _TYPES:
        raise ValueError(f"bridge type {entry.name!r} is already registered")
    if "type" not in entry.table.model_fields:
        raise ValueError(f"bridge type {entry.name!r}: its table needs a `type` key")
    _TYPES[entry.name] = entry
    return entry


def unregister_bridge_type(name: str) -> None:
    """Remove a type added by :func:`register_bridge_type` (tests)."""
    if name == DEFAULT_TYPE:
        raise ValueError("the default bridge type cannot be removed")
    del _TYPES[name]


def bridge_type(value) -> str:
    """The type name of a ``[bridge]`` table (default the first type); InputError ``bridge.type``."""
    kind = value.get("type", DEFAULT_TYPE)
    if isinstance(kind, str) and kind.strip().lower() in BRIDGE_TYPES:
        return kind.strip().lower()
    raise InputError("bridge.type", f"must be one of {', '.join(BRIDGE_TYPES)}, got {kind!r}")


class _BridgeChoices:
    """The JSON Schema of ``[bridge]``: one of the registered types' tables, read when made."""

    @classmethod
    def __get_pydantic_json_schema__(cls, core_schema, handler):
        return {"title": "Bridge", "description": "the structure; `type` chooses its keys",
                "oneOf": [t.table.model_json_schema() for t in BRIDGE_TYPES.values()]}


def bridge_hint(kind: str, table, key=None) -> str:
    """What an unknown or a missing ``[bridge]`` key message adds: the keys of the type, and,
    for a key of other types given without ``type``, the types that take it."""
    if not isinstance(table, dict):
        return ""
    name = bridge_type(table)
    if kind == "extra_forbidden":
        allowed = [k for k in BRIDGE_TYPES[name].table.model_fields if k != "type"]
        others = [t for t, e in BRIDGE_TYPES.items() if t != name and key in e.table.model_fields]
        if others and "type" not in table:
            return (f" (a key of type = {' or '.join(repr(t).replace(chr(39), chr(34)) for t in others)}; "
                    f"without type the bridge is {name!r}, which takes {', '.join(allowed)})")
        return f" (type {name!r} takes {', '.join(allowed)})"
    if kind == "missing" and "type" in table:
        return f" (type {name!r})"
    return ""


def validate_bridge(table):
    """The ``[bridge]`` table validated: the table of its type, or InputError naming the key."""
    if not isinstance(table, dict):
        raise InputError("bridge", "[bridge] must be a table")
    entry = BRIDGE_TYPES[bridge_type(table)]
    try:
        return entry.table.model_validate(table)
    except ValidationError as exc:
        raise input_error(exc, prefix=("bridge",),
                          hint=lambda kind, loc: bridge_hint(kind, table, loc[-1])) from None


BridgeTable = Annotated[Any, BeforeValidator(validate_bridge), _BridgeChoices]
"""The ``[bridge]`` table of the case file: the table of its registered type."""
