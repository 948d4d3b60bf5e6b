"""``trainbridge run`` of a case with ``[train.second]``: two trains on the deck at once.

The solver (superposition of the two trains' exact modal histories) is
:mod:`trainbridge.solvers.two_trains`, registered with the travelling-loads model
(:attr:`trainbridge.models.Model.two_trains`); this module runs it over the trains and
speeds of a case. Its names are re-exported here for the scripts that import them from
this module.
"""

from __future__ import annotations

from ..models import get_model
from ..solvers.two_trains import (  # noqa: F401  (re-exported)
    SAMPLES_PER_PERIOD,
    SecondTrain,
    TwoTrackHistory,
    cost,
    history,
    maxima,
    row_name,
    sweep_rows,
)
from .cost import check_limits
from .progress import make_progress
from .sweep_result import SweepResult


def run_two_tracks(case, progress=False, *, max_work=None, max_memory=None):
    """``trainbridge run`` of a case with ``[train.second]``: every train of ``[train]`` with the
    second train at every speed (travelling loads only). Returns a SweepResult.

    The cost of both trains is estimated before anything runs (:func:`cost`); ``max_work``,
    ``max_memory`` raise its limits (:func:`trainbridge.analysis.cost.require`)."""
    second = case.second
    solve, _ = get_model(case.model).load_two_trains()
    check_limits(case.bridge, case.trains, case.speeds, case.model, case.options,
                 max_work=max_work, max_memory=max_memory, second=second)
    total = len(case.trains) * case.speeds.size
    bar = make_progress(progress, total, case.model)
    rows = []
    try:
        for j, tr in enumerate(case.trains):
            cb = None
            if bar is not None:
                cb = (lambda off: lambda done, tot: bar.set(off + done))(j * case.speeds.size)
            rows += solve(case.bridge, tr, second, case.speeds, case.options, cb)
    finally:
        if bar is not None:
            bar.close()
    names = tuple(row_name(t, second) for t in case.trains)
    return SweepResult(model=case.model, trains=names, speeds=case.speeds, rows=rows)
