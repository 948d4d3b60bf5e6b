"""Value types of the case file's keys, each check written once.

Each builder (:func:`number`, :func:`numbers`, :func:`choice`...) returns an
annotated type for a pydantic model: the same parameters give the validation,
with the messages the command line prints (``expected a number, got 'long'``,
``must be positive, got -1.0``), and the JSON Schema of the key (type, range,
``unit`` as written in the file, ``description``). :class:`Table` is a table of
the case file: unknown keys refused, values checked.

A leaf of the package: it imports pydantic and the errors only.
"""

import math
from typing import Annotated, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, WithJsonSchema
from pydantic_core import PydanticCustomError

from .errors import InputError


def fail(reason: str):
    """The error of a value check: pydantic carries it to the key's location, the reason as written."""
    return PydanticCustomError("trainbridge", "{reason}", {"reason": reason})


def _bounds_reason(x: float, gt=None, ge=None, lt=None, le=None) -> str | None:
    if gt is not None and not x > gt:
        return f"must be positive, got {x!r}" if gt == 0 else f"must be above {gt:g}, got {x!r}"
    if ge is not None and not x >= ge:
        return f"must not be negative, got {x!r}" if ge == 0 else f"must be at least {ge:g}, got {x!r}"
    if lt is not None and not x < lt:
        return f"must be below {lt:g}, got {x!r}"
    if le is not None and not x <= le:
        return f"must be at most {le:g}, got {x!r}"
    return None


def as_number(value, bounds: dict) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(f"expected a number, got {value!r}")
    if not math.isfinite(value):
        raise fail(f"must be finite, got {value!r}")
    x = float(value)
    reason = _bounds_reason(x, **bounds)
    if reason:
        raise fail(reason)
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
        BeforeValidator(lambda v: as_number(v, bounds)),
    ]


def numbers(description: str, unit: str | None = None, *, what: str = "values", size=None,
            scalar_ok=False, **bounds):
    """A non-empty list of numbers (each as :func:`number`); ``size``: exactly that many."""

    def check(value):
        if scalar_ok and not isinstance(value, list):
            value = [value]
        if not isinstance(value, list):
            raise fail(f"expected a list of {what}, got {value!r}")
        if not value:
            raise fail(f"empty list of {what}")
        if size is not None and len(value) != size:
            raise fail(f"expected {size} {what}, got {value!r}")
        return tuple(as_number(v, bounds) for v in value)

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
                raise fail(f"empty list (give one value or one per {per})")
            return tuple(as_number(v, bounds) for v in value)
        return as_number(value, bounds)

    item = {"type": "number", **_json_bounds(bounds)}
    schema = {"anyOf": [item, {"type": "array", "items": item, "minItems": 1}],
              "description": f"{description} (one value, or one per {per})"}
    if unit:
        schema["unit"] = unit
    return Annotated[float | tuple[float, ...], BeforeValidator(check), WithJsonSchema(schema)]


def integer(description: str, *, ge: int = 1, le: int | None = None, what="a positive integer"):
    """An integer (not a bool) in ``[ge, le]``."""

    def check(value):
        if isinstance(value, bool) or not isinstance(value, int):
            raise fail(f"must be {what}, got {value!r}")
        if value < ge:
            raise fail(f"must be at least {ge}, got {value!r}" if ge else
                        f"must not be negative, got {value!r}")
        if le is not None and value > le:
            raise fail(f"too many ({value}); at most {le}")
        return value

    return Annotated[int, Field(description=description, ge=ge, **({"le": le} if le is not None else {})),
                     BeforeValidator(check)]


def modes_count(description: str, most: int):
    """A number of modes, 1 .. ``most``."""

    def check(value):
        if isinstance(value, bool) or not isinstance(value, int):
            raise fail(f"must be a positive integer, got {value!r}")
        if value < 1:
            raise fail(f"must be at least 1, got {value!r}")
        if value > most:
            raise fail(f"too many modes ({value}); at most {most}")
        return value

    return Annotated[int, Field(description=description, ge=1, le=most), BeforeValidator(check)]


def choice(description: str, names, *, normalise=True, **extra):
    """One of ``names`` (case-insensitive, surrounding spaces ignored)."""
    names = tuple(names)

    def check(value):
        if not isinstance(value, str):
            raise fail(f"expected a string, got {value!r}")
        key = value.strip().lower() if normalise else value
        if key not in names:
            raise fail(f"must be one of {', '.join(names)}, got {value!r}")
        return key

    return Annotated[Literal[names], BeforeValidator(check),
                     Field(description=description, json_schema_extra=extra or None)]


def text(description: str, what: str = "a string", **extra):
    """A non-empty string."""

    def check(value):
        if not isinstance(value, str) or not value.strip():
            raise fail(f"expected {what}, got {value!r}")
        return value

    return Annotated[str, BeforeValidator(check),
                     Field(description=description, json_schema_extra=extra or None)]


def texts(description: str, what: str, empty: str, **extra):
    """One string or a non-empty list of strings (kept as given: a str or a tuple)."""

    def check(value):
        if isinstance(value, list):
            if not value:
                raise fail(empty)
            for v in value:
                if not isinstance(v, str) or not v.strip():
                    raise fail(f"expected {what}, got {v!r}")
            return tuple(value)
        if not isinstance(value, str) or not value.strip():
            raise fail(f"expected {what} or a list of them, got {value!r}")
        return value

    item = {"type": "string", "minLength": 1, **extra}
    schema = {"anyOf": [item, {"type": "array", "items": item, "minItems": 1}],
              "description": description}
    return Annotated[str | tuple[str, ...], BeforeValidator(check), WithJsonSchema(schema)]


def flag(description: str):
    """``true`` or ``false``."""

    def check(value):
        if not isinstance(value, bool):
            raise fail(f"expected true or false, got {value!r}")
        return value

    return Annotated[bool, BeforeValidator(check), Field(description=description)]


class Table(BaseModel):
    """A table of the case file: unknown keys refused, values typed and checked."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=False)

    def given(self) -> dict:
        """The keys given in the file, with their validated values."""
        return {k: getattr(self, k) for k in self.model_fields_set}


def dotted(loc) -> str:
    """A key's location as written in messages: ``fatigue.traffic[0].per_day``."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


def input_error(exc: ValidationError, order=(), skip=(), hint=None, prefix=()) -> InputError:
    """The first error of a validation as an InputError naming the key as in the file.

    ``order``: table names, reported in that order (in a table its unknown keys, then
    its missing keys, then the other errors); ``skip``: the tags of a union of tables (a
    location part right after the table's name that is no key); ``hint(kind, loc)``: a suffix for an unknown
    (``"extra_forbidden"``) or a ``"missing"`` key; ``prefix``: the location of the
    validated table in the file. An InputError raised by a table's own rule is
    returned as it is.
    """

    def rank(err):
        loc = err["loc"]
        first = loc[0] if loc else ""
        kind = {"extra_forbidden": 0, "missing": 1}.get(err["type"], 2)
        return (order.index(first) if first in order else len(order), kind)

    err = min(exc.errors(include_url=False), key=rank)
    error = (err.get("ctx") or {}).get("error")
    if isinstance(error, InputError):
        return error
    loc = [*prefix, *(p for i, p in enumerate(err["loc"]) if not (i == 1 and p in skip))]
    field = dotted(loc) or "case"
    kind = err["type"]
    suffix = hint(kind, loc) if hint is not None and loc else ""
    if kind == "extra_forbidden":
        *table, key = loc
        return InputError(field, f"unknown key {key!r} in [{dotted(table)}]{suffix}")
    if kind == "missing":
        if len(loc) == 1:
            return InputError(field, f"missing table [{field}]")
        return InputError(field, f"missing{suffix}")
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return InputError(field, f"[{field}] must be a table")
    return InputError(field, err["msg"])
