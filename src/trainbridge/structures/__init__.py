"""Bridge structures: everything a solver may analyse, behind one protocol.

* :class:`Bridge` -- one simply supported span, sine modes (closed-form fast paths);
* :class:`ContinuousBeam` -- any number of spans, per-span ``m`` and ``EI``,
  pinned or fixed supports, exact Euler-Bernoulli modes;
* :class:`ModalBridge` -- tabulated mode shapes with their frequencies and
  modal masses (an export from a finite-element program).

All three satisfy :class:`~trainbridge.structures.protocol.Structure`;
:func:`bridge_from_table` builds one from the ``[bridge]`` table of a case.
"""

import importlib

_LAZY = {
    "BRIDGE_TYPES": ".factory",
    "Bridge": "..bridge",
    "ContinuousBeam": ".continuous",
    "ModalBridge": ".modal",
    "Structure": ".protocol",
    "bridge_from_table": ".factory",
    "bridge_params": ".factory",
    "make_bridge": ".factory",
    "read_modes_csv": ".modal",
}
"""Names of the package, imported when first used (the structures import the protocol's
defaults from this package, and ``trainbridge.bridge`` is one of them)."""

__all__ = sorted(_LAZY)


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name], __name__), name)
    globals()[name] = value
    return value
