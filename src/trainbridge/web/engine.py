"""The one adapter between the web app and the library.

Every call the web app makes into trainbridge goes through this module, so that a
change of the library's API lands here and nowhere else:

* :func:`load_case` - a case TOML text (the body of a request) -> a validated case,
  with relative file names resolved in the request's upload folder;
* :func:`run` - the result of ``trainbridge run --json`` for a case (a dict);
* :func:`history` - the time history of one train at one speed;
* :func:`check` - the Eurocode check of a case (its JSON and the HTML report);
* :func:`train_library`, :data:`MODELS` - what the case builder offers.

Units: SI inside; speeds in km/h at this boundary (as in case files and on the page).
Progress callbacks are ``progress(done, total)`` over all passages; they may raise
to stop the work (see :mod:`trainbridge.web.jobs`).
"""

from __future__ import annotations

import os
import tempfile
import threading
from pathlib import Path

from ..errors import InputError

_REPORT_LOCK = threading.Lock()  # the report's figures use pyplot, whose state all threads share


def _registry():
    from ..models import MODELS

    return MODELS


MODELS = tuple(_registry())
"""Model names of ``[train] model``, from the model registry (:mod:`trainbridge.models`)."""

HISTORY_MODELS = tuple(n for n, m in _registry().items() if m.histories)
"""Models that give a time history (DER and LIR give envelope estimates only)."""

CONTACT_MODELS = tuple(n for n, m in _registry().items() if m.contact_forces)
"""Models with wheel-rail contact forces (travelling loads keep F = P)."""

def version() -> str:
    """The installed trainbridge version."""
    from .. import __version__

    return __version__


def parse_toml(text: str) -> dict:
    """Parse a case TOML text; InputError ``case`` with line and column when malformed."""
    from ..inputfiles import parse_toml

    return parse_toml(text, "case")


def load_case(text: str, upload_dir, command: str = "run"):
    """Validate a case TOML ``text`` as ``trainbridge run`` (or ``check``) does.

    Relative file names are resolved against ``upload_dir``; the caller has already
    made sure that none leaves it (:func:`trainbridge.web.paths.check_case_paths`),
    and the case is read so that no file outside it can be opened.
    """
    from ..inputfiles import only_files_in
    from ..io.case import parse_case

    data = parse_toml(text)
    with only_files_in(upload_dir):
        return parse_case(data, Path(upload_dir), command=command, path=Path(upload_dir) / "case.toml")


def run(case, progress=None) -> dict:
    """``{"model": ..., "results": [rows]}``: exactly what ``trainbridge run --json`` prints."""
    from ..analysis.sweep import run_case

    return run_case(case, progress=progress or False).to_dict()


def _train(case, name: str):
    for t in case.trains:
        if t.name.lower() == str(name).strip().lower():
            return t
    raise InputError("train", f"no train {name!r} in the case ({', '.join(case.train_names)})")


def history(case, train: str, speed_kmh: float) -> dict:
    """Time history of ``train`` (a name of the case) crossing at ``speed_kmh`` [km/h].

    Returns ``time`` [s], ``displacement`` [m] and ``acceleration`` [m/s^2] at the
    output point, and for SIM/DIM ``contact_force_ratios``: one list F_k/P_k per axle
    (axles numbered from 1 in list order), with ``axle_loads`` [N] and ``axle_positions``
    (d_k behind axle 1) [m]; axle k is on the deck while ``0 <= V t - d_k <= length``.
    """
    import math

    from ..analysis.passage import passage

    if case.model not in HISTORY_MODELS:
        raise InputError(
            "train.model", f"model {case.model!r} gives envelope estimates only, no time history"
        )
    if not (isinstance(speed_kmh, (int, float)) and math.isfinite(speed_kmh) and speed_kmh > 0):
        raise InputError("speed_kmh", f"must be a positive speed in km/h, got {speed_kmh!r}")
    res = passage(case.bridge, _train(case, train), speed_kmh / 3.6, case.model, case.options)
    out = {
        "train": res.train,
        "model": res.model,
        "speed_kmh": float(speed_kmh),
        "position": float(res.position),
        "time": res.time.tolist(),
        "displacement": res.displacement.tolist(),
        "acceleration": res.acceleration.tolist(),
        "axle_loads": res.axle_loads.tolist(),
        "axle_positions": res.axle_positions.tolist(),
        "contact_force_ratios": None,
    }
    if res.contact_forces is not None:
        out["contact_force_ratios"] = res.contact_force_ratios.T.tolist()
    return out


def check(case, speed_step_kmh: float = 1.0, maintenance: str = "careful", progress=None):
    """Eurocode dynamic check of ``case`` (loaded with ``command="check"``).

    Returns ``(json_dict, report_html)``: the object ``trainbridge check --json``
    prints and the self-contained HTML report of ``trainbridge check --report``.
    """
    from ..analysis.check import check as eurocode_check

    result = eurocode_check(
        case, maintenance=maintenance, speed_step_kmh=speed_step_kmh, progress=progress or False
    )
    return result.to_dict(), report_html(result)


def report_html(check_result) -> str:
    """The self-contained HTML report of a check result (``trainbridge check --report``)."""
    fd, path = tempfile.mkstemp(prefix="trainbridge-report-", suffix=".html")
    os.close(fd)
    try:
        with _REPORT_LOCK:
            check_result.write_report(path)
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    finally:
        os.unlink(path)


def train_library() -> list[dict]:
    """The trains of ``[train] name``: ``{"name", "axles", "length" [m], "total_load" [N], "source"}``.

    ``"hslm-a"`` stands for the ten HSLM-A trains; HSLM-B (spans below 7 m) is not
    listed, its forces depend on the span.
    """
    from ..trains.library import library

    return library()


def describe(case) -> dict:
    """What a validated case will compute: model, trains, speeds [km/h], passages, a title."""
    kmh = [] if case.speeds_kmh is None else [float(v) for v in case.speeds_kmh]
    names = list(case.train_names)
    trains = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
    length = getattr(case.bridge, "length", None) if case.bridge is not None else None
    parts = [case.model, trains or "no train"]
    if kmh:
        parts.append(f"{min(kmh):g} km/h" if len(kmh) == 1 else f"{min(kmh):g}-{max(kmh):g} km/h")
    if length:
        parts.insert(0, f"L = {length:g} m")
    from ..analysis.sweep import case_notes

    return {
        "model": case.model,
        "notes": case_notes(case),
        "trains": names,
        "speeds_kmh": kmh,
        "passages": len(names) * len(kmh),
        "title": ", ".join(parts),
        "history": case.model in HISTORY_MODELS,
        "contact_forces": case.model in CONTACT_MODELS,
    }
