"""User trains from TOML files.

SIM-level file (scalars broadcast to every axle)::

    name = "my train"
    positions = [0.0, 20.0, 40.0]   # m behind the first axle
    loads = [170e3, 170e3, 170e3]   # N, static axle loads P
    unsprung_mass = 1900.0          # kg, m_w        (sim only)
    sprung_mass = 1450.0            # kg, m_t        (sim only)
    suspension_stiffness = 2.0e6    # N/m, k_p       (sim only)
    suspension_damping = 1.2e4      # N s/m, c_p     (sim only)

A train is read for a kind (:data:`trainbridge.models.TRAIN_KINDS`): for
``"axles"`` (travelling loads, DER/LIR) only ``name``, ``positions`` and
``loads`` are used; for ``"sim"`` the four suspension keys are required and the vehicle
is built by :func:`trainbridge.trains.sim.sim_train`. A file with a
top-level ``cars`` array is a detailed (DIM) consist, read by
:func:`trainbridge.trains.dim_files.load_dim_train` (schema in
``docs/train-files.md``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError, check_array, check_nonnegative
from ..inputfiles import read_toml
from ..models import models_of_kind, quoted, train_kind

SIM_KEYS = ("unsprung_mass", "sprung_mass", "suspension_stiffness", "suspension_damping")
AXLE_KEYS = ("name", "positions", "loads")


def _per_axle(field: str, value, n: int, *, positive=False, nonnegative=False) -> np.ndarray:
    if isinstance(value, (list, tuple)):
        a = check_array(field, value, positive=positive, nonnegative=nonnegative)
        if a.size == 1:
            a = np.full(n, a[0])
        if a.size != n:
            raise InputError(field, f"{a.size} values given for {n} axles")
        return a
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(field, f"expected a number or a list of numbers, got {value!r}")
    a = check_array(field, [value], positive=positive, nonnegative=nonnegative)
    return np.full(n, a[0])


def parse_train_table(data: dict, model: str, path=None):
    """Build the train described by a parsed train file ``data`` for ``model`` (a model or a train kind)."""
    from .axles import AxleTrain

    kind = train_kind(model)
    where = f" in train file {Path(path).name}" if path is not None else ""
    if not isinstance(data, dict):
        raise InputError("train.file", "a train file must be a TOML table")
    if "cars" in data:
        from .dim_files import load_dim_train

        vehicle = load_dim_train(data, path)
        if kind == "dim":
            return vehicle
        if kind == "sim":
            from .sim import sim_from_dim

            return sim_from_dim(vehicle)
        return vehicle.axles
    unknown = [k for k in data if k not in AXLE_KEYS + SIM_KEYS]
    if unknown:
        raise InputError("train.file", f"unknown key {unknown[0]!r}{where}")
    for k in ("name", "positions", "loads"):
        if k not in data:
            raise InputError(f"train.{k}", f"missing{where}")
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise InputError("train.name", f"must be a non-empty string{where}, got {name!r}")
    if not isinstance(data["positions"], list):
        raise InputError("train.positions", f"expected a list of numbers{where}")
    positions = check_array("train.positions", data["positions"], nonnegative=True)
    loads = _per_axle("train.loads", data["loads"], positions.size, positive=True)
    axles = AxleTrain(name.strip(), positions, loads)
    if kind == "axles":
        return axles
    if kind == "dim":
        raise InputError(
            "train.model",
            f"train file{where} is SIM level (no car bodies): use model "
            f"{quoted(models_of_kind('sim') + models_of_kind('axles'))}",
        )
    missing = [k for k in SIM_KEYS if k not in data]
    if missing:
        raise InputError(f"train.{missing[0]}", f"missing{where} (needed by a SIM vehicle)")
    vals = {}
    for k in SIM_KEYS:
        positive = k in ("sprung_mass", "suspension_stiffness")
        vals[k] = _per_axle(
            f"train.{k}", data[k], axles.n_axles, positive=positive, nonnegative=True
        )
    from .sim import sim_train

    return sim_train(
        axles.name,
        axles.positions,
        axles.loads,
        vals["unsprung_mass"],
        vals["sprung_mass"],
        vals["suspension_stiffness"],
        vals["suspension_damping"],
    )


def load_train_file(path, model: str = "moving-loads"):
    """Read a train file (SIM level, or a DIM consist with ``cars``) for ``model``.

    ``model`` is a model name or a train kind. Returns an AxleTrain for the kind
    ``"axles"``, a Vehicle for ``"sim"`` / ``"dim"``.
    """
    data = read_toml(path, "train.file")
    return parse_train_table(data, model, path)


__all__ = ["load_train_file", "parse_train_table", "check_nonnegative"]
