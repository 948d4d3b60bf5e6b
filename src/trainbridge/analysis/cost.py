"""The cost of a job before it starts, and the limits beyond which it is refused.

:func:`estimate` sums the registry's per-model estimators
(:mod:`trainbridge.solvers.cost`) over trains and speeds; :func:`require`
refuses an estimate above :data:`MAX_WORK` or :data:`MAX_MEMORY` with one line
naming the field that drives it, the estimate and the way to raise the limit
(``--max-work`` / ``--max-memory`` on the command line, ``max_work=`` /
``max_memory=`` in :func:`~trainbridge.sweep`, :func:`~trainbridge.passage`,
:func:`~trainbridge.run_case`). The limits and their reasons are listed in
``docs/limits.md``.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_positive
from ..models import get_model
from ..solvers.cost import ROW_BYTES, Cost

__all__ = ["Cost", "MAX_WORK", "MAX_MEMORY", "estimate", "require", "check_limits"]

MAX_WORK = 1e10
"""Default limit of the work of one job: time steps x DOFs over all passages.

Measured on one core of a busy two-core machine: 1e6 to 2.5e6 DOF-steps per
second for travelling loads, SIM, DIM and unilateral contact alike (Eurostar,
25 m span, docs/limits.md), so the limit is one to three hours of computing;
the jobs of the paper and of the documentation's cases stay far below it."""

PASSAGE_WORK = 1000.0
"""Work counted for each passage on top of its steps (setting up a passage costs about
as much as a thousand DOF-steps, measured on one-mode travelling-load sweeps)."""

MAX_MEMORY = 4e9
"""Default limit of the estimated peak memory of one job [bytes] (stored histories, result rows)."""

LOAD_EFFECTS_FACTOR = 6.0
"""Work of a travelling-load sweep with its bending moments and shear forces (``[output]
forces``), as a multiple of the sweep without them: 4.7x measured on the README's HSLM-A
envelope (sine modes), 5.8x on a two-span deck (docs/benchmarks.md, 2026-12-24). The
interaction models take them from their contact-force histories at a small part of a passage."""

SPEED_SAMPLE = 200
"""Largest number of speeds the estimators evaluate; more speeds are represented by a sample."""


def _sample(speeds, n_speeds):
    """``(sample, factor)``: at most :data:`SPEED_SAMPLE` speeds standing for ``n_speeds``."""
    v = np.sort(np.atleast_1d(np.asarray(speeds, dtype=float)))
    n = v.size if n_speeds is None else float(n_speeds)
    if v.size > SPEED_SAMPLE:
        v = v[np.linspace(0, v.size - 1, SPEED_SAMPLE).round().astype(int)]
    return v, n / v.size


def estimate(bridge, trains, speeds, model="moving-loads", options=None, *, history=False,
             n_speeds=None, speeds_field="speeds", second=None) -> Cost:
    """Estimated cost of every train of ``trains`` at every speed.

    Parameters
    ----------
    bridge : structure
        Read through the structure protocol.
    trains : sequence
        Trains already resolved for the model (AxleTrain or Vehicle).
    speeds : array_like
        Speeds [m/s], or a sample of them when ``n_speeds`` is given.
    model : str or Model
    options : AnalysisOptions, optional
    history : bool
        One stored time history per passage (``passage()``) instead of sweep maxima.
    n_speeds : float, optional
        How many speeds ``speeds`` stands for (default: its length).
    speeds_field : str
        Field named when the number of speeds drives the cost (``speeds.step``, ``--speed-step``).
    second : SecondTrain, optional
        ``[train.second]``: every train of ``trains`` with this one on the other track at once
        (:func:`trainbridge.solvers.two_trains.cost`: both trains over their common window).

    Returns
    -------
    Cost
    """
    m = get_model(model, "model")
    fn = m.load_cost()
    v, factor = _sample(speeds, n_speeds)
    total = Cost()
    if second is not None:
        _, two_train_cost = m.load_two_trains()

        def fn(b, tr, s, o, h):  # both trains on the deck (histories of maxima only)
            return two_train_cost(b, tr, second, s, o)
    if fn is None:  # a model without an estimator: count its rows only
        return Cost(kept=ROW_BYTES * factor * v.size * len(trains), passages=factor * v.size * len(trains))
    for tr in trains:
        total = total + fn(bridge, tr, v, options, history).scaled(factor)
    n = total.passages
    work = total.work + PASSAGE_WORK * n
    if options is not None and getattr(options, "forces", False) and m.constant_loads and not history:
        work *= LOAD_EFFECTS_FACTOR  # the exact extrema of the moments and shears of every passage
    total = Cost(total.steps, work, total.kept, total.transient, n, total.dofs, total.driver)
    phrase = (f"{n:.3g} passages ({len(trains)} train{'s' if len(trains) != 1 else ''} "
              f"x {n / max(len(trains), 1):.3g} speeds)")
    total = total.with_driver(n / 1e4, "speeds", phrase)
    if total.driver[1] == "speeds":
        total = Cost(total.steps, total.work, total.kept, total.transient, total.passages, total.dofs,
                     (total.driver[0], speeds_field, total.driver[2]))
    return total


def require(cost: Cost, *, max_work=None, max_memory=None) -> Cost:
    """Return ``cost`` if it is within the limits; InputError naming its driving field otherwise.

    ``max_work`` [DOF-steps] and ``max_memory`` [bytes] default to :data:`MAX_WORK`
    and :data:`MAX_MEMORY`.
    """
    work_limit = MAX_WORK if max_work is None else check_positive("max_work", max_work)
    mem_limit = MAX_MEMORY if max_memory is None else check_positive("max_memory", max_memory)
    _, field, phrase = cost.driver
    field = field or "case"
    if cost.work > work_limit:
        raise InputError(
            field,
            f"a job of ~{cost.work:.2g} DOF-steps ({cost.steps:.2g} time steps x up to "
            f"{cost.dofs} DOFs, {_passages(cost)}) from {phrase}, above the limit of "
            f"{work_limit:.2g}; raise it on purpose with --max-work (max_work= in Python)",
        )
    if cost.memory > mem_limit:
        raise InputError(
            field,
            f"~{cost.memory / 1e9:.3g} GB of memory ({_passages(cost)}) from {phrase}, "
            f"above the limit of {mem_limit / 1e9:.3g} GB; raise it on purpose with --max-memory "
            "(max_memory= in Python)",
        )
    return cost


def _passages(cost: Cost) -> str:
    n = cost.passages
    return "1 passage" if n == 1 else f"{n:.3g} passages"


def check_limits(bridge, trains, speeds, model="moving-loads", options=None, *, history=False,
                 n_speeds=None, speeds_field="speeds", max_work=None, max_memory=None,
                 second=None) -> Cost:
    """:func:`estimate` then :func:`require`: the estimate, or InputError beyond the limits."""
    cost = estimate(bridge, trains, speeds, model, options, history=history, n_speeds=n_speeds,
                    speeds_field=speeds_field, second=second)
    return require(cost, max_work=max_work, max_memory=max_memory)
