"""One passage of one train at one speed: ``passage(bridge, train, speed, model, options)``.

Speeds in m/s. The model is looked up in the registry (:mod:`trainbridge.models`):
its passage function gives the time history (travelling loads: the closed form
of :mod:`trainbridge.solvers.moving_loads`; SIM, DIM: the coupled integration of
:mod:`trainbridge.solvers.coupled`, which delegates unilateral contact). The
ERRI envelope estimates have no time history: use :func:`~trainbridge.sweep`.

``train`` may be a built-in name (``"eurostar"``, ``"hslm-a4"``), a train file
path, an :class:`~trainbridge.trains.axles.AxleTrain` or a
:class:`~trainbridge.trains.vehicle.Vehicle`; it is resolved for the model's
train kind by :func:`trainbridge.trains.resolve.resolve_train`.
"""

from __future__ import annotations

import math

from ..errors import InputError
from ..models import get_model
from ..options import AnalysisOptions


def passage(
    bridge,
    train,
    speed: float,
    model: str = "moving-loads",
    options: AnalysisOptions | None = None,
    *,
    max_work=None,
    max_memory=None,
):
    """Time history of ``train`` crossing ``bridge`` at ``speed`` [m/s].

    ``max_work`` and ``max_memory`` raise the limits of the cost estimate checked
    before the passage runs (:mod:`trainbridge.analysis.cost`, docs/limits.md).

    Returns
    -------
    PassageResult
        Named arrays (``time``, ``displacement``, ``acceleration``,
        ``contact_forces``), ``.row()``, ``.to_dict()``, ``.to_dataframe()``,
        ``.to_csv()``, ``.plot()``.
    """
    from ..trains.resolve import resolve_train

    m = get_model(model, "model")
    fn = m.load_passage("model")
    opts = options or AnalysisOptions()
    try:
        v = float(speed)
    except (TypeError, ValueError):
        raise InputError("speeds", f"expected a speed in m/s, got {speed!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError("speeds", f"speed must be positive and finite, got {speed!r}")
    tr = resolve_train(train, m.train_kind)
    from .cost import check_limits

    check_limits(bridge, [tr], [v], m, opts, history=True, max_work=max_work, max_memory=max_memory)
    result = fn(bridge, tr, v, opts)
    if opts.forces:  # bending moments and shear forces at the output points
        from .load_effects import with_load_effects

        result = with_load_effects(bridge, result, opts)
    return result
