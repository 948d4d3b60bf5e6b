"""The models of trainbridge, each defined once: what it needs and where its solver lives.

A model is a way to compute a passage: travelling loads (TLM), the
simplified or detailed interaction model (SIM, DIM, Museros et al. 2004) or
the ERRI D214 envelope estimates (DER, LIR). Every other part of the package
asks this registry instead of testing model names:

* the train layer resolves a train by the model's ``train_kind``
  (``"axles"``: constant axle loads, an AxleTrain; ``"sim"`` / ``"dim"``: a
  Vehicle with the simplified or the detailed suspension);
* ``sweep()`` and ``passage()`` call the functions named by ``sweep`` and
  ``passage`` (``"module:function"``, imported only when the model runs);
* the CLI, the studies and the check read ``histories`` (a time history
  exists), ``contact_forces`` (wheel-rail forces are computed, not ``F = P``)
  and ``contact_laws``.

The solver functions follow one signature::

    sweep(bridge, train, speeds, options, progress, **sweep_kwargs) -> list[dict]
    passage(bridge, train, speed, options) -> PassageResult

with speeds in m/s and one row per speed (:mod:`trainbridge.rows`).

What a model can compute besides a passage is said by its capabilities
(``torsion``, ``reading_points``, ``superposable``): the case file, the web
form and the analyses ask :func:`models_with` instead of listing names.

Adding a model: its solver module plus one :class:`Model` entry in :data:`MODELS`
(or one :func:`register` call from outside the package).

This module is a leaf: it imports nothing from trainbridge but the errors.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType

from .errors import InputError

TRAIN_KINDS = ("axles", "sim", "dim")
"""What a model needs of a train: axle loads, a SIM vehicle, a DIM consist."""

CONTACT_LAWS = ("permanent", "unilateral")
"""Wheel-rail contact laws (``[analysis] contact``)."""


@dataclass(frozen=True)
class Model:
    """One model of the registry.

    Attributes
    ----------
    name : str
        Canonical name, as written in case files (``[train] model``).
    aliases : tuple of str
        Other accepted spellings (lower case).
    train_kind : {"axles", "sim", "dim"}
        What the model needs of a train.
    sweep : str
        ``"module:function"`` of the sweep solver (rows of maxima per speed).
    passage : str or None
        ``"module:function"`` of the single passage (time history), ``None`` when
        the model gives envelope estimates only.
    histories : bool
        A passage gives time histories.
    contact_forces : bool
        Wheel-rail contact forces are computed (otherwise ``F = P``).
    contact_laws : tuple of str
        Contact laws the model honours.
    description : str
        One line for help texts and reports.
    sweep_kwargs : mapping
        Fixed keyword arguments of the sweep function (e.g. the ERRI method).
    cost : str or None
        ``"module:function"`` of the cost estimator
        ``fn(bridge, train, speeds, options, history) -> Cost`` (time steps, DOFs,
        memory; :mod:`trainbridge.solvers.cost`), read before anything runs.
    torsion : bool
        Takes a deck with torsion modes (a train off the deck axis twists it).
    reading_points : bool
        Reads several points in one passage (``[output] positions``).
    superposable : bool
        The response is linear in the train: two trains at once are the sum of
        their passages (``[train.second]``).
    two_trains : str or None
        ``"module:function"`` of the solver of two trains on the deck at once
        (``[train.second]``: ``fn(bridge, first, second, speeds, options, progress) -> rows``),
        for models whose response superposes (constant loads); ``None``: not offered.
    two_trains_cost : str or None
        ``"module:function"`` of its cost estimator ``fn(bridge, first, second, speeds, options)``.
    rows_from_passages : tuple of str
        Contact laws under which the row of a passage (``passage(...).row()``) is the sweep's row
        to the last bit: a sweep with load effects then takes both from one passage per speed
        instead of a sweep and a passage (models of moving masses; constant loads have their
        exact extrema without a history).
    """

    name: str
    aliases: tuple
    train_kind: str
    sweep: str
    passage: str | None
    histories: bool
    contact_forces: bool
    contact_laws: tuple
    description: str
    sweep_kwargs: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    cost: str | None = None
    torsion: bool = False
    reading_points: bool = False
    superposable: bool = False
    two_trains: str | None = None
    two_trains_cost: str | None = None
    rows_from_passages: tuple = ()

    def __post_init__(self):
        if self.train_kind not in TRAIN_KINDS:
            raise ValueError(f"model {self.name!r}: train_kind must be one of {TRAIN_KINDS}")
        if self.histories != (self.passage is not None):
            raise ValueError(f"model {self.name!r}: histories exist exactly when a passage is given")
        object.__setattr__(self, "sweep_kwargs", MappingProxyType(dict(self.sweep_kwargs)))

    @property
    def constant_loads(self) -> bool:
        """The train acts as constant axle loads (no suspension, ``F = P``)."""
        return self.train_kind == "axles"

    def load_sweep(self):
        """The sweep function ``fn(bridge, train, speeds, options, progress)`` (imported now)."""
        fn = _load(self.sweep, self.name)
        if not self.sweep_kwargs:
            return fn
        import functools

        return functools.partial(fn, **self.sweep_kwargs)

    def load_passage(self, field: str = "train.model"):
        """The passage function ``fn(bridge, train, speed, options)``; InputError if none."""
        if self.passage is None:
            raise InputError(
                field,
                f"model {self.name!r} gives envelope estimates only (no time history): use sweep()",
            )
        return _load(self.passage, self.name)

    def load_two_trains(self, field: str = "train.second"):
        """The two-train solver ``fn(bridge, first, second, speeds, options, progress)`` and its
        cost estimator; InputError if the model offers none."""
        if self.two_trains is None:
            raise InputError(field, f"two trains at once need a model with constant axle loads "
                             f"(moving-loads), not {self.name!r}")
        cost = None if self.two_trains_cost is None else _load(self.two_trains_cost, self.name)
        return _load(self.two_trains, self.name), cost

    def load_cost(self):
        """The cost estimator ``fn(bridge, train, speeds, options, history)``, or ``None``."""
        return None if self.cost is None else _load(self.cost, self.name)


def _load(target: str, model: str):
    """Import ``"module:function"``; InputError if that part of trainbridge is missing."""
    import importlib

    module, _, attr = target.partition(":")
    try:
        return getattr(importlib.import_module(module), attr)
    except ModuleNotFoundError as exc:
        if exc.name and exc.name.startswith("trainbridge"):
            raise InputError(
                "train.model", f"model {model!r} is not available ({exc.name} missing)"
            ) from None
        raise


_ML = "trainbridge.solvers.moving_loads"
_COUPLED = "trainbridge.solvers.coupled"
_ERRI = "trainbridge.solvers.erri"
_COST = "trainbridge.solvers.cost"
_TWO = "trainbridge.solvers.two_trains"

_REGISTRY = (
    {
        m.name: m
        for m in (
            Model(
                name="moving-loads",
                aliases=("tlm", "moving_loads", "movingloads"),
                train_kind="axles",
                sweep=f"{_ML}:sweep_rows",
                passage=f"{_ML}:simulate",
                histories=True,
                contact_forces=False,
                contact_laws=("permanent",),
                description="travelling loads (TLM): constant axle loads, closed-form modal response",
                cost=f"{_COST}:moving_loads",
                torsion=True,
                reading_points=True,
                superposable=True,
                two_trains=f"{_TWO}:sweep_rows",
                two_trains_cost=f"{_TWO}:cost",
            ),
            Model(
                name="sim",
                aliases=(),
                train_kind="sim",
                sweep=f"{_COUPLED}:sweep_rows",
                passage=f"{_COUPLED}:simulate",
                histories=True,
                contact_forces=True,
                contact_laws=CONTACT_LAWS,
                description="simplified interaction model (SIM): wheelset, primary suspension, "
                "half-bogie per axle",
                cost=f"{_COST}:coupled",
                torsion=True,
                reading_points=True,
                rows_from_passages=("permanent",),  # (unilateral: the filtered minimum differs, 1e-14)
            ),
            Model(
                name="dim",
                aliases=(),
                train_kind="dim",
                sweep=f"{_COUPLED}:sweep_rows",
                passage=f"{_COUPLED}:simulate",
                histories=True,
                contact_forces=True,
                contact_laws=CONTACT_LAWS,
                description="detailed interaction model (DIM): car bodies, bogies, wheelsets, "
                "both suspensions",
                cost=f"{_COST}:coupled",
                torsion=True,
                reading_points=True,
                rows_from_passages=("permanent",),  # (unilateral: the filtered minimum differs, 1e-14)
            ),
            Model(
                name="der",
                aliases=(),
                train_kind="axles",
                sweep=f"{_ERRI}:sweep_rows",
                passage=None,
                histories=False,
                contact_forces=False,
                contact_laws=("permanent",),
                description="ERRI D214 decomposition of excitation at resonance (envelope estimate)",
                sweep_kwargs={"method": "der"},
                cost=f"{_COST}:erri",
            ),
            Model(
                name="lir",
                aliases=(),
                train_kind="axles",
                sweep=f"{_ERRI}:sweep_rows",
                passage=None,
                histories=False,
                contact_forces=False,
                contact_laws=("permanent",),
                description="ERRI D214 residual influence line method (envelope estimate)",
                sweep_kwargs={"method": "lir"},
                cost=f"{_COST}:erri",
            ),
        )
    }
)

MODELS = MappingProxyType(_REGISTRY)
"""Model name -> :class:`Model`, in the order help texts list them (read-only; add with
:func:`register`)."""

_LOOKUP = {
    **{m.name: m for m in MODELS.values()},
    **{a: m for m in MODELS.values() for a in m.aliases},
}


def register(model: Model) -> Model:
    """Add ``model`` to the registry (a new model: its solver module and this one call).

    The case file, the sweeps and the web page's model list read the registry when
    they run, so the model is usable at once. Names and aliases must be new.
    """
    taken = [n for n in (model.name, *model.aliases) if n in _LOOKUP]
    if taken:
        raise ValueError(f"model name {taken[0]!r} is already registered")
    _REGISTRY[model.name] = model
    _LOOKUP.update({n: model for n in (model.name, *model.aliases)})
    return model


def unregister(name: str) -> None:
    """Remove a model added by :func:`register` (tests)."""
    model = _REGISTRY.pop(name)
    for n in (model.name, *model.aliases):
        _LOOKUP.pop(n, None)


def model_names() -> tuple:
    """Canonical names of the registered models."""
    return tuple(MODELS)


def get_model(name, field: str = "train.model") -> Model:
    """The :class:`Model` called ``name`` (case-insensitive, aliases such as ``"tlm"``).

    A :class:`Model` is returned as it is. Unknown names raise
    :class:`~trainbridge.errors.InputError` naming ``field`` and listing the known names.
    """
    if isinstance(name, Model):
        return name
    if not isinstance(name, str):
        raise InputError(field, f"expected a model name, got {name!r}")
    model = _LOOKUP.get(name.strip().lower())
    if model is None:
        raise InputError(
            field, f"unknown model {name!r}; known: {', '.join(MODELS)} (or 'tlm')"
        )
    return model


def train_kind(model_or_kind, field: str = "train.model") -> str:
    """The train kind of a model name, or the kind itself (``"axles"``, ``"sim"``, ``"dim"``)."""
    if isinstance(model_or_kind, str) and model_or_kind in TRAIN_KINDS:
        return model_or_kind
    return get_model(model_or_kind, field).train_kind


CAPABILITIES = ("torsion", "reading_points", "superposable")
"""What a model may be asked besides a passage (:class:`Model` attributes)."""


def models_with(capability: str) -> tuple:
    """Names of the models that have ``capability`` (one of :data:`CAPABILITIES`)."""
    if capability not in CAPABILITIES:
        raise ValueError(f"unknown capability {capability!r}; known: {', '.join(CAPABILITIES)}")
    return tuple(m.name for m in MODELS.values() if getattr(m, capability))


def capabilities() -> dict:
    """What each model offers, for choices in a user interface (the web page's model list).

    ``{name: {"description", "aliases", "train_kind", "histories", "contact_forces",
    "contact_laws", "torsion", "reading_points", "superposable"}}`` in registry order,
    plain JSON values.
    """
    return {
        m.name: {
            "description": m.description,
            "aliases": list(m.aliases),
            "train_kind": m.train_kind,
            "histories": m.histories,
            "contact_forces": m.contact_forces,
            "contact_laws": list(m.contact_laws),
            **{c: getattr(m, c) for c in CAPABILITIES},
        }
        for m in MODELS.values()
    }


def models_of_kind(kind: str) -> tuple:
    """Names of the models that need trains of ``kind``."""
    return tuple(m.name for m in MODELS.values() if m.train_kind == kind)


def quoted(names) -> str:
    """``'a', 'b' or 'c'``: a list of names for a message."""
    q = [f"'{n}'" for n in names]
    return q[0] if len(q) == 1 else f"{', '.join(q[:-1])} or {q[-1]}"
