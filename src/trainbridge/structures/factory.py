"""The ``[bridge]`` table of a case file -> a structure.

Types and keys (units as in the file)::

    type = "simply-supported" (default)
        span [m], mass_per_length [kg/m], frequency [Hz] | bending_stiffness [N m2]
        (exactly one; a list of one value per span is accepted), damping, modes (default 1)
    type = "continuous"
        spans [m] (list), mass_per_length [kg/m] and bending_stiffness [N m2]
        (one value or one per span), supports (list of "pinned" | "fixed" | a
        vertical spring stiffness [N/m], len(spans) + 1, default all pinned),
        damping, modes (default 1)
    type = "modes"
        file (CSV: position,mode_1,...; relative to the case file),
        frequencies [Hz] and modal_masses [kg] (one per shape column),
        damping, modes (default: every column), moment_file (optional, modal
        bending moments in the same form as file)

Torsion (types simply-supported and continuous; all three or none)::

    torsional_stiffness [N m2] (GJ), polar_mass_moment [kg m2/m] (I_p), torsion_modes (int)

Any type may give ``half_width`` [m]: eccentricities beyond it are refused.

``damping`` is a ratio, one value or one per mode; with torsion a list has one
value per bending mode followed by one per torsion mode (``modes +
torsion_modes`` values). The keys, their units and ranges are
those of the tables in :mod:`trainbridge.structures.tables` (the registry of
bridge types); every key is checked and unknown keys are named
(``bridge.<key>``); errors are :class:`~trainbridge.errors.InputError`.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from .tables import BRIDGE_TYPES, TORSION_KEYS, validate_bridge

__all__ = ["BRIDGE_TYPES", "TORSION_KEYS", "bridge_from_table", "bridge_params", "make_bridge"]


def bridge_params(table: dict, base_dir=None) -> dict:
    """Validate the ``[bridge]`` table into keyword values for :func:`make_bridge`.

    Returns a dict with ``"type"``, ``"damping"`` (``None`` when omitted),
    ``"modes"`` (``None``: every column of a modes file) and the keys given
    (a modes ``file`` resolved against ``base_dir``).
    """
    return params_of(validate_bridge(table), base_dir)


def params_of(table, base_dir=None) -> dict:
    """The keyword values of a validated ``[bridge]`` table (see :func:`bridge_params`)."""
    p = {"type": table.type, **table.given(), "damping": table.damping, "modes": table.modes}
    base = Path(base_dir if base_dir is not None else ".")
    for key in ("file", "moment_file"):
        if key in p:
            path = Path(p[key])
            p[key] = path if path.is_absolute() else base / path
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
    if kind not in BRIDGE_TYPES:
        raise InputError("bridge.type", f"must be one of {', '.join(BRIDGE_TYPES)}, got {kind!r}")
    entry = BRIDGE_TYPES[kind]
    return entry.load_build()(**entry.table.structure_keys(p))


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
