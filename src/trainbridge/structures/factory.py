"""The ``[bridge]`` table of a case file -> a structure.

Types and keys (units as in the file)::

    type = "simply-supported" (default)
        span [m], mass_per_length [kg/m], frequency [Hz] | bending_stiffness [N m2]
        (exactly one), damping, modes (default 1)
    type = "continuous"
        spans [m] (list), mass_per_length [kg/m] and bending_stiffness [N m2]
        (one value or one per span), supports (list of "pinned" | "fixed",
        len(spans) + 1, default all pinned), damping, modes (default 1)
    type = "modes"
        file (CSV: position,mode_1,...; relative to the case file),
        frequencies [Hz] and modal_masses [kg] (one per shape column),
        damping, modes (default: every column), moment_file (optional, the same
        form: modal bending moments [N m] per unit modal coordinate)

Torsion (types simply-supported and continuous; all three or none)::

    torsional_stiffness [N m2] (GJ), polar_mass_moment [kg m2/m] (I_p), torsion_modes (int)

Any type may give ``half_width`` [m]: eccentricities beyond it are refused.

``damping`` is a ratio, one value or one per mode; with torsion a list has one
value per bending mode followed by one per torsion mode (``modes +
torsion_modes`` values). Every key is checked and
unknown keys are named (``bridge.<key>``); errors are
:class:`~trainbridge.errors.InputError`.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError, check_finite, check_positive
from ._checks import MAX_MODES

BRIDGE_TYPES = ("simply-supported", "continuous", "modes")
COMMON_KEYS = ("type", "damping", "modes", "half_width")
TORSION_KEYS = ("torsional_stiffness", "polar_mass_moment", "torsion_modes")
"""Uniform torsion with fork supports: all three or none."""
TYPE_KEYS = {
    "simply-supported": ("span", "mass_per_length", "frequency", "bending_stiffness") + TORSION_KEYS,
    "continuous": ("spans", "mass_per_length", "bending_stiffness", "supports") + TORSION_KEYS,
    "modes": ("file", "frequencies", "modal_masses", "moment_file"),
}


def _number(field: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(field, f"expected a number, got {value!r}")
    return check_finite(field, value)


def _number_or_list(field: str, value, what: str):
    if isinstance(value, list):
        if not value:
            raise InputError(field, f"empty list (give one value or one per {what})")
        return tuple(_number(field, v) for v in value)
    return _number(field, value)


def _list_of_numbers(field: str, value, what: str) -> tuple:
    if not isinstance(value, list):
        raise InputError(field, f"expected a list of {what}, got {value!r}")
    if not value:
        raise InputError(field, f"empty list of {what}")
    return tuple(_number(field, v) for v in value)


def _modes(value, default, field="bridge.modes"):
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(field, f"must be a positive integer, got {value!r}")
    if value < 1:
        raise InputError(field, f"must be at least 1, got {value!r}")
    if value > MAX_MODES:
        raise InputError(field, f"too many modes ({value}); at most {MAX_MODES}")
    return value


def bridge_params(table: dict, base_dir=None) -> dict:
    """Validate the ``[bridge]`` table into keyword values for :func:`make_bridge`.

    Returns a dict with ``"type"`` and the type's keys (``damping`` is ``None``
    when omitted; a modes ``file`` is resolved against ``base_dir``).
    """
    if not isinstance(table, dict):
        raise InputError("bridge", "[bridge] must be a table")
    kind = table.get("type", "simply-supported")
    if not isinstance(kind, str) or kind.strip().lower() not in BRIDGE_TYPES:
        raise InputError("bridge.type", f"must be one of {', '.join(BRIDGE_TYPES)}, got {kind!r}")
    kind = kind.strip().lower()
    allowed = COMMON_KEYS + TYPE_KEYS[kind]
    for k in table:
        if k not in allowed:
            raise InputError(
                f"bridge.{k}",
                f"unknown key {k!r} in [bridge] (type {kind!r} takes "
                f"{', '.join(a for a in allowed if a != 'type')})",
            )
    p = {"type": kind}
    if kind == "simply-supported":
        p.update(_simply_supported(table))
    elif kind == "continuous":
        for k in ("spans", "mass_per_length", "bending_stiffness"):
            if k not in table:
                raise InputError(f"bridge.{k}", f"missing (type {kind!r})")
        p["spans"] = _list_of_numbers("bridge.spans", table["spans"], "span lengths [m]")
        p["mass_per_length"] = _number_or_list(
            "bridge.mass_per_length", table["mass_per_length"], "span"
        )
        p["bending_stiffness"] = _number_or_list(
            "bridge.bending_stiffness", table["bending_stiffness"], "span"
        )
        if "supports" in table:
            s = table["supports"]
            if not isinstance(s, list) or not all(isinstance(k, str) for k in s):
                raise InputError(
                    "bridge.supports", f'expected a list like ["pinned", "fixed"], got {s!r}'
                )
            p["supports"] = tuple(s)
        p["modes"] = _modes(table.get("modes"), 1)
    else:
        for k in ("file", "frequencies", "modal_masses"):
            if k not in table:
                raise InputError(f"bridge.{k}", f"missing (type {kind!r})")
        f = table["file"]
        if not isinstance(f, str) or not f.strip():
            raise InputError("bridge.file", f"expected a file name, got {f!r}")
        path = Path(f)
        if not path.is_absolute():
            path = Path(base_dir if base_dir is not None else ".") / path
        p["file"] = path
        p["frequencies"] = _list_of_numbers(
            "bridge.frequencies", table["frequencies"], "frequencies [Hz]"
        )
        p["modal_masses"] = _list_of_numbers(
            "bridge.modal_masses", table["modal_masses"], "modal masses [kg]"
        )
        p["modes"] = _modes(table.get("modes"), None)
        if "moment_file" in table:  # modal bending moments, same form as the mode file
            mf = table["moment_file"]
            if not isinstance(mf, str) or not mf.strip():
                raise InputError("bridge.moment_file", f"expected a file name, got {mf!r}")
            mp = Path(mf)
            p["moment_file"] = mp if mp.is_absolute() else Path(base_dir if base_dir is not None else ".") / mp
    p["damping"] = (
        _number_or_list("bridge.damping", table["damping"], "mode") if "damping" in table else None
    )
    if "half_width" in table:
        p["half_width"] = check_positive("bridge.half_width", _number("bridge.half_width", table["half_width"]))
    given = [k for k in TORSION_KEYS if k in table]
    if given:
        missing = [k for k in TORSION_KEYS if k not in table]
        if missing:
            raise InputError(f"bridge.{missing[0]}", f"missing: torsion needs {', '.join(TORSION_KEYS)} "
                             f"together (given: {', '.join(given)})")
        for k in ("torsional_stiffness", "polar_mass_moment"):
            p[k] = check_positive(f"bridge.{k}", _number(f"bridge.{k}", table[k]))
        p["torsion_modes"] = _modes(table["torsion_modes"], 1, "bridge.torsion_modes")
    return p


def _simply_supported(t: dict) -> dict:
    for k in ("span", "mass_per_length"):
        if k not in t:
            raise InputError(f"bridge.{k}", "missing")
    if ("frequency" in t) == ("bending_stiffness" in t):
        raise InputError("bridge.frequency", "give exactly one of frequency and bending_stiffness")
    p = {"span": _number("bridge.span", t["span"]),
         "mass_per_length": _number("bridge.mass_per_length", t["mass_per_length"])}
    for k in ("frequency", "bending_stiffness"):
        if k in t:
            p[k] = _number(f"bridge.{k}", t[k])
    p["modes"] = _modes(t.get("modes"), 1)
    return p


def make_bridge(params: dict, damping=None):
    """Build the structure from :func:`bridge_params` values (``damping`` overrides theirs).

    With torsion keys the result is the deck seen from its axis (a
    :class:`~trainbridge.structures.torsion.DeckLine` with eccentricity 0);
    ``.on_line(e)`` gives it from another line.
    """
    p = dict(params)
    kind = p.pop("type", "simply-supported")
    if damping is not None:
        p["damping"] = damping
    if p.get("damping") is None:
        raise InputError("bridge.damping", "missing")
    half_width = p.pop("half_width", None)
    torsion = {k: p.pop(k) for k in TORSION_KEYS if k in p}
    if torsion:
        from .torsion import TorsionalDeck

        bending_damping, torsion_damping = _split_damping(p["damping"], p.get("modes", 1),
                                                          torsion["torsion_modes"])
        p["damping"] = bending_damping
        deck = TorsionalDeck(_bending(kind, p), torsion_damping=torsion_damping,
                             half_width=half_width, **torsion)
        return deck.on_line(0.0)  # the deck axis; a case puts it on the train's line
    return _bending(kind, p)


def _split_damping(damping, modes: int, torsion_modes: int):
    """One ratio for all modes, or ``modes + torsion_modes`` values: bending first, then torsion."""
    if not isinstance(damping, (tuple, list)):
        return damping, damping
    if len(damping) != modes + torsion_modes:
        raise InputError("bridge.damping", f"{len(damping)} per-mode values given for {modes} bending "
                         f"+ {torsion_modes} torsion modes (give one, or bending values then torsion values)")
    return tuple(damping[:modes]), tuple(damping[modes:])


def _bending(kind: str, p: dict):
    if kind == "simply-supported":
        from ..bridge import Bridge

        return Bridge(**p)
    if kind == "continuous":
        from .continuous import ContinuousBeam

        return ContinuousBeam(**p)
    if kind == "modes":
        from .modal import ModalBridge

        path = p.pop("file")
        moment_file = p.pop("moment_file", None)
        bridge = ModalBridge.from_csv(path, **p)
        if moment_file is not None:
            from .modal_moments import with_moment_file

            bridge = with_moment_file(bridge, moment_file)
        return bridge
    raise InputError("bridge.type", f"must be one of {', '.join(BRIDGE_TYPES)}, got {kind!r}")


def bridge_from_table(table: dict, base_dir=None):
    """The structure described by a ``[bridge]`` table (``damping`` required).

    Parameters
    ----------
    table : dict
        The parsed ``[bridge]`` table.
    base_dir : path, optional
        Folder against which a relative modes ``file`` is resolved.
    """
    return make_bridge(bridge_params(table, base_dir))
