"""Speed sweeps of one or several trains: ``sweep(bridge, trains, speeds, model, options)``.

The model is looked up in the registry (:mod:`trainbridge.models`); its sweep
function, imported when the model runs, is called as

    rows = fn(bridge, train, speeds, options, progress)

with ``train`` already resolved for the model's train kind (AxleTrain or
Vehicle), ``speeds`` [m/s] a 1-D array, ``options`` an
:class:`~trainbridge.options.AnalysisOptions`, ``progress`` a callable
``progress(done, total)`` or ``None``, and returns one row per speed
(:mod:`trainbridge.rows`).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..models import get_model
from ..options import AnalysisOptions
from ..rows import ROW_FIELDS, as_row
from .sweep_result import SweepResult

__all__ = ["sweep", "run_case", "check_speeds", "SweepResult", "ROW_FIELDS"]


def _train_list(trains):
    from ..trains.axles import AxleTrain
    from ..trains.library import expand_names
    from ..trains.vehicle import Vehicle

    if isinstance(trains, (str, AxleTrain, Vehicle)) or hasattr(trains, "__fspath__"):
        trains = [trains]
    out = []
    for t in trains:
        if isinstance(t, str) and not t.strip().lower().endswith(".toml"):
            out += expand_names(t)
        else:
            out.append(t)
    if not out:
        raise InputError("train.name", "no train given")
    return out


def check_speeds(speeds, field: str = "speeds") -> np.ndarray:
    """Speeds [m/s] as a 1-D float array; InputError if empty, non-finite or not positive."""
    try:
        v = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        raise InputError(field, f"expected speeds in m/s, got {speeds!r}") from None
    if v.ndim != 1 or v.size == 0:
        raise InputError(field, "no speed given")
    if not np.all(np.isfinite(v)):
        raise InputError(field, "speeds must be finite")
    if np.any(v <= 0.0):
        raise InputError(field, "speeds must be positive")
    return v


def sweep(
    bridge,
    trains,
    speeds,
    model: str = "moving-loads",
    options: AnalysisOptions | None = None,
    progress=True,
    *,
    max_work=None,
    max_memory=None,
) -> SweepResult:
    """Maxima of displacement and acceleration for every train and speed.

    Parameters
    ----------
    bridge : Bridge
    trains : str, AxleTrain, Vehicle, path, or a list of them
        ``"hslm-a"`` stands for the ten HSLM-A trains (the Eurocode envelope).
    speeds : array_like
        Train speeds [m/s].
    model : str
        A model of :data:`trainbridge.models.MODELS` (``"tlm"`` is accepted for ``"moving-loads"``).
    options : AnalysisOptions, optional
    progress : bool, "force" or callable
        ``True`` shows a bar with ETA on stderr when it is a terminal;
        a callable is called as ``progress(done, total)`` over all passages.
    max_work, max_memory : float, optional
        Raise the limits of the cost estimate checked before anything runs
        (:mod:`trainbridge.analysis.cost`, docs/limits.md).

    Returns
    -------
    SweepResult
    """
    from ..trains.resolve import resolve_train
    from .progress import make_progress

    m = get_model(model, "model")
    opts = options or AnalysisOptions()
    v = check_speeds(speeds)
    resolved = [resolve_train(t, m.train_kind) for t in _train_list(trains)]
    from .cost import check_limits

    check_limits(bridge, resolved, v, m, opts, max_work=max_work, max_memory=max_memory)
    fn = m.load_sweep()
    total = len(resolved) * v.size
    bar = make_progress(progress, total, m.name)
    rows = []
    try:
        for j, tr in enumerate(resolved):
            offset = j * v.size
            cb = None
            if bar is not None:
                cb = (lambda off: lambda done, tot: bar.set(off + done))(offset)
            part = None
            if opts.forces:  # bending moments and shear forces from each speed's passage
                from .load_effects import rows_from_passages

                part = rows_from_passages(bridge, tr, v, opts, m, cb)
            if part is None:
                part = fn(bridge, tr, v, opts, cb)
                if len(part) != v.size:
                    raise RuntimeError(f"model {m.name!r} returned {len(part)} rows for {v.size} speeds")
                if opts.forces:
                    from .load_effects import add_to_rows

                    part = add_to_rows(bridge, tr, v, opts, m, part)
            rows += [as_row(r, s) for r, s in zip(part, v)]
            if bar is not None:
                bar.set(offset + v.size)
    finally:
        if bar is not None:
            bar.close()
    return SweepResult(model=m.name, trains=tuple(t.name for t in resolved), speeds=v, rows=rows)


def run_case(case, progress=False, *, max_work=None, max_memory=None) -> SweepResult:
    """Run a case: every train at every speed with the case's model (``trainbridge run``).

    Parameters
    ----------
    case : Case, path or dict
        A :class:`~trainbridge.io.case.Case`, a case file (``*.toml``) or a parsed
        case table (relative file names then against the working folder).
    progress : bool, "force" or callable
        As for :func:`sweep` (default: no bar).
    max_work, max_memory : float, optional
        As for :func:`sweep`.

    Returns
    -------
    SweepResult
        Its :meth:`~SweepResult.to_dict` is the object of ``trainbridge run --json``.
    """
    from ..io.case import Case, load_case, parse_case

    if isinstance(case, dict):
        case = parse_case(case, command="run")
    elif not isinstance(case, Case):
        case = load_case(case, command="run")
    if getattr(case, "second", None) is not None:
        from .two_tracks import run_two_tracks

        return run_two_tracks(case, progress=progress, max_work=max_work, max_memory=max_memory)
    return sweep(case.bridge, case.trains, case.speeds, case.model, case.options, progress=progress,
                 max_work=max_work, max_memory=max_memory)


def case_notes(case, history: bool = False) -> list[str]:
    """Lines about parts of ``case`` that have no effect on its model, and its unusual values.

    ``history``: a time history is computed too (``run --history``), which uses
    ``analysis.time_step`` with travelling loads.
    """
    m = get_model(case.model)
    notes = list(getattr(case, "notes", ()))
    raw = getattr(case, "raw", None)
    an = raw.get("analysis") if isinstance(raw, dict) else None
    an = an if isinstance(an, dict) else {}
    contact_keys = [f"analysis.{k}" for k in ("hertz_constant", "contact_filter_hz") if k in an]
    if m.constant_loads:
        ignored = [
            name
            for name, on in (
                ("[track]", case.options.track is not None),
                ("analysis.contact", case.options.contact not in m.contact_laws),
                ("analysis.kinematics", "kinematics" in an),
                ("analysis.time_step", "time_step" in an and not m.histories),
            )
            if on
        ] + contact_keys
        if ignored:
            verb = "has" if len(ignored) == 1 else "have"
            notes.append(
                f"{' and '.join(ignored)} {verb} no effect on model {m.name} (constant axle loads, F = P)"
            )
        if "time_step" in an and m.histories and not history:
            notes.append(
                f"analysis.time_step sets only the step of a time history (--history) with model "
                f"{m.name}; its sweep samples the closed-form response by itself"
            )
    elif contact_keys and case.options.contact != "unilateral":
        verb = "has" if len(contact_keys) == 1 else "have"
        notes.append(
            f"{' and '.join(contact_keys)} {verb} no effect with permanent contact "
            '(used with analysis.contact = "unilateral")'
        )
    from .load_effects import note as forces_note

    line = forces_note(case, m)
    if line:
        notes.append(line)
    return notes
