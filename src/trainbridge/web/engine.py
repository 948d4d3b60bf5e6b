"""The one adapter between the web app and the library.

Every call the web app makes into trainbridge goes through this module, so that a
change of the library's API lands here and nowhere else:

* :func:`load_case` - a case TOML text (the body of a request) -> a validated case,
  with relative file names resolved in the request's upload folder;
* :func:`run` - the result of ``trainbridge run --json`` for a case (a dict);
* :func:`history` - the time history of one train at one speed;
* :func:`check` - the Eurocode check of a case (its JSON, the HTML report, what it used);
* :func:`view` - the bridge of a case to draw: spans, supports, lines, reading points,
  mode shapes with their frequencies;
* :func:`case_schema` - the JSON Schema of the case file (the form is built from it);
* :func:`train_library`, :func:`models`, :func:`acceleration_limits` - what the case builder
  and the results offer.

Units: SI inside; speeds in km/h at this boundary (as in case files and on the page).
Progress callbacks are ``progress(done, total)`` over all passages; they may raise
to stop the work (see :mod:`trainbridge.web.jobs`).
"""

from __future__ import annotations

import os
import tempfile
import threading
from pathlib import Path

import numpy as np

from ..errors import InputError

_REPORT_LOCK = threading.Lock()  # the report's figures use pyplot, whose state all threads share


def models() -> tuple:
    """Model names of ``[train] model``, read from the model registry (:mod:`trainbridge.models`)
    at each call, so that a model registered after import is offered too."""
    from ..models import capabilities

    return tuple(capabilities())


def history_models() -> tuple:
    """Models that give a time history (DER and LIR give envelope estimates only)."""
    from ..models import capabilities

    return tuple(n for n, c in capabilities().items() if c["histories"])


def contact_models() -> tuple:
    """Models with wheel-rail contact forces (travelling loads keep F = P)."""
    from ..models import capabilities

    return tuple(n for n, c in capabilities().items() if c["contact_forces"])


def acceleration_limits() -> dict:
    """Deck acceleration limits [m/s^2] per track form, EN 1990 A2.4.4.2.1(4)P (:mod:`trainbridge.codes.en1990_a2`)."""
    from ..codes.en1990_a2 import ACCELERATION_LIMITS

    return dict(ACCELERATION_LIMITS)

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


def reading_points(case) -> list[float]:
    """The reading points of a case, fractions of the bridge length (``[output]``)."""
    opts = case.options
    return [float(p) for p in (opts.positions if opts.positions is not None else (opts.position,))]


def history(case, train: str, speed_kmh: float, position: float | None = None) -> dict:
    """Time history of ``train`` (a name of the case) crossing at ``speed_kmh`` [km/h].

    ``position`` is the reading point, a fraction of the bridge length, one of the
    case's (default: the first, as ``trainbridge run --history``).

    Returns ``time`` [s], ``displacement`` [m] and ``acceleration`` [m/s^2] at the
    reading point (``position`` as a fraction, ``position_m`` [m], ``length`` [m]),
    and for SIM/DIM ``contact_force_ratios``: one list F_k/P_k per axle
    (axles numbered from 1 in list order), with ``axle_loads`` [N] and ``axle_positions``
    (d_k behind axle 1) [m]; axle k is on the deck while ``0 <= V t - d_k <= length``.
    """
    import dataclasses
    import math

    from ..analysis.passage import passage

    if case.model not in history_models():
        raise InputError(
            "train.model", f"model {case.model!r} gives envelope estimates only, no time history"
        )
    if case.second is not None:
        raise InputError("train.second", "no time history with [train.second] "
                         "(two trains give rows of maxima only, as `trainbridge run --history`)")
    if not (isinstance(speed_kmh, (int, float)) and math.isfinite(speed_kmh) and speed_kmh > 0):
        raise InputError("speed_kmh", f"must be a positive speed in km/h, got {speed_kmh!r}")
    options = case.options
    if position is not None:
        points = reading_points(case)
        if not any(abs(position - p) <= 1e-12 for p in points):
            raise InputError("position", f"not a reading point of the case ({', '.join(f'{p:g}' for p in points)}), "
                             f"got {position!r}")
        options = dataclasses.replace(options, positions=None, position=float(position))
    res = passage(case.bridge, _train(case, train), speed_kmh / 3.6, case.model, options)
    out = {
        "train": res.train,
        "model": res.model,
        "speed_kmh": float(speed_kmh),
        "position": float(res.position),
        "position_m": float(res.position_m),
        "length": float(case.bridge.length),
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

    Returns ``(json_dict, report_html, details)``: the object ``trainbridge check
    --json`` prints, the self-contained HTML report of ``trainbridge check --report``
    and :func:`check_details` (what the check used and where it governs).
    """
    from ..analysis.check import check as eurocode_check

    result = eurocode_check(
        case, maintenance=maintenance, speed_step_kmh=speed_step_kmh, progress=progress or False
    )
    return result.to_dict(), report_html(result), check_details(case, result)


def check_details(case, result) -> dict:
    """What the page shows on top of a check: the damping used and its source, where it governs.

    ``damping_given``: the case gave ``[bridge] damping`` (else EN 1991-2 Table 6.6 +
    Delta zeta); ``governing_position_m`` [m] and ``governing_position`` (fraction of
    ``length`` [m]) of the largest acceleration; the real trains and reading points
    the check ran.
    """
    info = result.info or {}
    length = float(info.get("length") or 0.0)
    pos_m = info.get("governing_position")
    return {
        "damping": float(result.damping),
        "damping_source": result.damping_source,
        "damping_given": case.bridge_params.get("damping") is not None,
        "length": length,
        "governing_position_m": None if pos_m is None else float(pos_m),
        "governing_position": None if pos_m is None or not length else float(pos_m) / length,
        "positions_m": [float(x) for x in info.get("positions", [])],
        "real_trains": list(info.get("real_trains") or []),
        "model": info.get("model"),
        "speed_range_kmh": info.get("speed_range_kmh"),
    }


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


def describe(case, command: str = "run", speed_step_kmh: float = 1.0) -> dict:
    """What a validated case will compute: model, trains, speeds [km/h], passages, a title.

    ``command="check"``: what the Eurocode check of the case runs (its own trains, its speeds
    every ``speed_step_kmh`` and its reading points, as planned by the check itself) and what it
    takes (line speed, deck, track, damping, real trains, reading points).
    """
    from ..analysis.sweep import case_notes
    from ..structures.factory import make_bridge

    kmh = [] if case.speeds_kmh is None else [float(v) for v in case.speeds_kmh]
    names = list(case.train_names)
    passages = len(names) * len(kmh)
    trains = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
    length = float(make_bridge(case.bridge_params, damping=0.0).length)
    if command == "check":  # the check's own trains, speeds and reading points, as it will run
        from ..analysis.check import plan_check

        job = plan_check(case, speed_step_kmh=speed_step_kmh)
        names = list(job.names) + list(job.real_names)
        kmh = [round(float(v) * 3.6, 9) for v in job.speeds]
        passages = len(names) * int(job.n_speeds)
        parts = [f"L = {length:g} m"] + _check_parts(case)
        parts.append(f"{len(names)} trains, {min(kmh):g}-{max(kmh):g} km/h, {passages} passages")
        if len(job.xs) > 1:
            parts.append(f"{len(job.xs)} reading points")
    else:
        parts = [f"L = {length:g} m", case.model, trains or "no train"]
        if case.second is not None:
            parts.append(f"second train {case.second.train.name}")
        if kmh:
            parts.append(f"{min(kmh):g} km/h" if len(kmh) == 1 else f"{min(kmh):g}-{max(kmh):g} km/h")
        n_points = len(reading_points(case))
        if n_points > 1:
            parts.append(f"{n_points} reading points")
    return {
        "model": case.model,
        "notes": case_notes(case),
        "trains": names,
        "speeds_kmh": kmh,
        "passages": passages,
        "title": ", ".join(parts),
        "history": case.model in history_models() and case.second is None,
        "contact_forces": case.model in contact_models(),
    }


def _check_parts(case) -> list[str]:
    c = case.check or {}
    parts = []
    if "line_speed_kmh" in c:
        parts.append(f"line speed {c['line_speed_kmh']:g} km/h")
    parts += [c[k] for k in ("deck", "track") if k in c]
    d = case.bridge_params.get("damping")
    if d is None:
        parts.append("damping of EN 1991-2 Table 6.6 + Δζ")
    else:
        parts.append("damping " + (f"{d:g}" if isinstance(d, float) else ", ".join(f"{v:g}" for v in d)) + " (given)")
    if c.get("trains"):
        parts.append("real trains " + ", ".join(c["trains"]))
    if c.get("positions"):
        parts.append("read at " + ", ".join(f"{p:g}" for p in c["positions"]) + " L")
    return parts


VIEW_POINTS = 401
"""Positions sampled along the deck for the drawn mode shapes."""


def view(case) -> dict:
    """The bridge of ``case`` as the page draws it (to scale, SI units).

    ``length`` [m], ``spans`` [m], ``supports``: ``{"x" [m], "kind": "pinned" | "fixed" |
    "spring" | "file", "stiffness" [N/m] or None}``, ``half_width`` [m] or None,
    ``lines``: the train's track, the second train's and the reading line,
    ``{"name", "eccentricity" [m]}`` from the deck axis, ``points``: the reading points
    ``{"position" (fraction), "x" [m]}``; ``check_points``: where ``trainbridge check`` reads
    the deck (``[check]`` or ``[output] positions``, or the check's own points), same form;
    ``modes``: ``{"kind": "bending" | "torsion",
    "number", "frequency" [Hz], "modal_mass" [kg or kg m^2]}`` with ``shapes`` sampled at
    ``x`` (bending: phi as the structure returns it, downward positive; torsion: the
    rotation theta [rad] of a unit modal coordinate); ``nodes``: for a modes file, the
    tabulated shapes as read, at their positions re-based to the entry (x = 0 at the
    first row, as the structure takes them).
    """
    from ..structures.factory import make_bridge

    params = case.bridge_params
    structure = make_bridge(params, damping=0.0)
    deck = getattr(structure, "deck", None)  # a torsional deck: bending + torsion modes
    bending = deck.bending if deck is not None else structure
    length = float(structure.length)
    at = [float(v) for v in structure.support_positions]
    kinds = list(params.get("supports") or ())
    if params["type"] == "modes":
        kinds = ["file"] * len(at)
    elif not kinds:
        kinds = ["pinned"] * len(at)
    supports = []
    for x, k in zip(at, kinds):
        spring = isinstance(k, (int, float)) and not isinstance(k, bool)
        supports.append({"x": x, "kind": "spring" if spring else str(k), "stiffness": float(k) if spring else None})
    lines = [{"name": "train", "eccentricity": float(case.eccentricity)}]
    if case.second is not None:
        lines.append({"name": "second train", "eccentricity": float(case.second.eccentricity)})
    if case.options.output_eccentricity is not None:
        lines.append({"name": "reading line", "eccentricity": float(case.options.output_eccentricity)})
    x = _samples(length, at)
    modes, shapes = [], []
    phi = np.asarray(bending.shapes(x), dtype=float)
    for i, f in enumerate(np.asarray(bending.frequencies, dtype=float)):
        modes.append({"kind": "bending", "number": i + 1, "frequency": float(f),
                      "modal_mass": float(np.asarray(bending.modal_masses)[i])})
        shapes.append(phi[:, i].tolist())
    if deck is not None:
        theta = np.asarray(deck.rotations(x), dtype=float)
        for j, f in enumerate(deck.torsion_frequencies):
            modes.append({"kind": "torsion", "number": j + 1, "frequency": float(f),
                          "modal_mass": float(deck.torsion_modal_masses[j])})
            shapes.append(theta[:, j].tolist())
    nodes = None
    if params["type"] == "modes":
        args = bending._args  # the table as read from the file
        k = len(modes)
        xs = np.asarray(args["positions"], float)  # as in the file (a chainage maybe): re-based to x = 0
        nodes = {"x": (xs - xs[0]).tolist(),
                 "shapes": np.asarray(args["shapes"], float)[:, :k].T.tolist()}
    return {
        "type": params["type"],
        "length": length,
        "spans": np.diff(at).tolist() if len(at) > 1 else [length],
        "supports": supports,
        "half_width": params.get("half_width"),
        "lines": lines,
        "points": [{"position": p, "x": p * length} for p in reading_points(case)],
        "check_points": _check_points(case, structure),
        "modes": modes,
        "x": x.tolist(),
        "shapes": shapes,
        "nodes": nodes,
    }


def _check_points(case, structure) -> list[dict]:
    """``[{"position", "x"}]`` of the points ``trainbridge check`` reads the deck at: the
    ``[check]`` or ``[output] positions``, or without them the check's own points."""
    from ..analysis.check import _check_fractions, reading_positions

    options = case.options
    fractions, field = _check_fractions((case.check or {}).get("positions"), options)
    given = "position" in ((getattr(case, "raw", None) or {}).get("output") or {})
    bending = getattr(structure, "deck", None)
    bending = bending.bending if bending is not None else structure
    length = float(bending.length)
    xs = reading_positions(bending, float(options.position), fractions, field, given)
    return [{"position": float(x) / length, "x": float(x)} for x in xs]


def _samples(length: float, supports) -> "np.ndarray":
    """Evenly spaced positions over the deck, the supports among them."""
    x = np.linspace(0.0, length, VIEW_POINTS)
    return np.unique(np.concatenate([x, np.clip(np.asarray(supports, float), 0.0, length)]))


def case_schema() -> dict:
    """The JSON Schema of the case file, the one the command line's parser is built from."""
    from ..io.schema import case_json_schema

    return case_json_schema()
