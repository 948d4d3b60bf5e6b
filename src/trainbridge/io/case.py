"""Case files (TOML, SPEC §8 and §10) -> a validated :class:`Case`.

Tables and keys (units as in the file; speeds in km/h, converted once to m/s)::

    [bridge]    type = "simply-supported" (default): span [m], mass_per_length [kg/m],
                frequency [Hz] | bending_stiffness [N m2] (exactly one);
                type = "continuous": spans, mass_per_length, bending_stiffness, supports;
                type = "modes": file, frequencies, modal_masses
                (see trainbridge.structures.factory); every type: damping (ratio; a
                number or one per mode; may be omitted only for `trainbridge check`),
                modes (int)
    [train]     name = "eurostar" | "hslm-a4" | ["hslm-a1", ...] | "hslm-a" (the ten);
                file = "t.toml" (or a list); model = "moving-loads" (default; alias
                "tlm") | "sim" | "dim" | "der" | "lir"; real trains by name
                (ice2, talgo350, ave-s103); name = "hslm-b" (spans below 7 m) with
                hslm_b_forces (N) and hslm_b_spacing (d [m]) read off EN 1991-2;
                eccentricity [m] (the track's axis from the deck axis, default 0)
    [train.second]  the train on the other track, at the same time (travelling loads):
                name | file (one train), eccentricity [m], direction ("same" | "opposite":
                enters at x = L), offset [m] (travel of its front axle to its entry when
                the first train enters; default 0), speed_kmh (default: the first's)
    [speeds]    values = [...]  or  start, stop, step (stop included) [km/h]
    [output]    position (fraction of the bridge length, default 0.5) or positions = [...]
                (maxima over them, rows gain the positions where they occur);
                eccentricity [m] (line where w and w'' are read; default the train's);
                forces (bool: bending moments and shear forces in the rows; default
                on in `run` wherever they exist, off in `check`)
    [analysis]  kinematics ("paper" | "exact"), time_step [s], contact
                ("permanent" | "unilateral"), hertz_constant [N/m^1.5],
                contact_filter_hz [Hz]
    [track]     profile = "r.csv" | spectrum = "NAME", seed (int),
                wavelengths = [min, max] [m]; load_distribution ("point" |
                "sleepers": EN 1991-2 6.3.6.1, models moving-loads/der/lir),
                sleeper_spacing [m] (default 0.6)
    [check]     line_speed_kmh [km/h], deck, track   (used by `trainbridge check`)

Unknown tables and keys are rejected by name (they are usually typos);
every error is an :class:`~trainbridge.errors.InputError` whose field is
spelled as in the file (``bridge.span``, ``speeds.step``...). Relative file
names are resolved against the case file's folder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, check_finite, check_positive
from ..structures.factory import COMMON_KEYS, TYPE_KEYS, bridge_params, make_bridge

TABLES = ("bridge", "train", "speeds", "output", "analysis", "track", "check")
BRIDGE_KEYS = tuple(dict.fromkeys(COMMON_KEYS + sum(TYPE_KEYS.values(), ())))
TRAIN_KEYS = ("name", "file", "model", "hslm_b_forces", "hslm_b_spacing", "eccentricity", "second")
SECOND_KEYS = ("name", "file", "eccentricity", "direction", "offset", "speed_kmh")
SPEEDS_KEYS = ("values", "start", "stop", "step")
OUTPUT_KEYS = ("position", "positions", "eccentricity", "forces")
ANALYSIS_KEYS = ("kinematics", "time_step", "contact", "hertz_constant", "contact_filter_hz")
TRACK_KEYS = (
    "profile", "spectrum", "seed", "wavelengths", "load_distribution", "sleeper_spacing"
)
DISTRIBUTION_KEYS = ("load_distribution", "sleeper_spacing")
CHECK_KEYS = ("line_speed_kmh", "deck", "track", "trains", "positions", "comfort", "comfort_level",
              "comfort_deflection_ratio")
DECKS = ("steel-composite", "prestressed-concrete", "filler-beam-reinforced-concrete")
TRACKS = ("ballasted", "direct-fastening")
MAX_SPEEDS = 1_000_000


@dataclass(frozen=True, eq=False)
class Case:
    """A validated case file.

    Attributes
    ----------
    path : Path or None
        The case file.
    bridge : Bridge, ContinuousBeam, ModalBridge or None
        The structure of ``[bridge] type``; ``None`` only when ``[bridge]
        damping`` was omitted (allowed for ``check``).
    bridge_params : dict
        Validated ``[bridge]`` values (``damping`` may be ``None``); build a
        bridge with another damping by :meth:`bridge_with_damping`.
    train_specs : list
        Train names (``"hslm-a"`` expanded) and resolved file paths, as given.
    trains : list
        The trains resolved for ``model`` (AxleTrain or Vehicle).
    model : str
        Canonical model name (``"tlm"`` -> ``"moving-loads"``).
    speeds : ndarray or None
        Speeds [m/s] (``None`` if ``[speeds]`` was omitted, allowed for ``check``).
    speeds_kmh : ndarray or None
        The same speeds in km/h, as written (start + i*step, rounded to 1e-9).
    options : AnalysisOptions
        ``[analysis]``, ``[output]`` and the ``[track]`` profile object.
    check : dict or None
        Validated ``[check]`` table.
    track : dict or None
        The raw ``[track]`` table.
    raw : dict
        The whole parsed file.
    notes : tuple of str
        Values accepted outside the usual ranges of the models (:mod:`trainbridge.plausibility`).
    second : SecondTrain or None
        ``[train.second]``: the train on the other track (:mod:`trainbridge.analysis.two_tracks`).
    """

    path: Path | None
    bridge: object
    bridge_params: dict
    train_specs: list
    trains: list
    model: str
    speeds: np.ndarray | None
    speeds_kmh: np.ndarray | None
    options: object
    check: dict | None = None
    track: dict | None = None
    raw: dict = field(default_factory=dict)
    eccentricity: float = 0.0
    notes: tuple = ()
    second: object = None

    @property
    def base_dir(self) -> Path:
        """Folder of the case file (relative paths are resolved against it)."""
        return self.path.parent if self.path is not None else Path(".")

    @property
    def train_names(self) -> list[str]:
        """Names of the resolved trains."""
        return [t.name for t in self.trains]

    def bridge_with_damping(self, damping):
        """The case's bridge with ``damping`` (ratio, scalar or per mode), seen from the train's line."""
        return _on_line(make_bridge(self.bridge_params, damping=damping), self.eccentricity)


# ---------------------------------------------------------------------------
def _table(data: dict, name: str, keys, required=False) -> dict | None:
    if name not in data:
        if required:
            raise InputError(name, f"missing table [{name}]")
        return None
    t = data[name]
    if not isinstance(t, dict):
        raise InputError(name, f"[{name}] must be a table")
    for k in t:
        if k not in keys:
            raise InputError(f"{name}.{k}", f"unknown key {k!r} in [{name}]")
    return t


def _number(field: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(field, f"expected a number, got {value!r}")
    return check_finite(field, value)


def _string(field: str, value, choices=None) -> str:
    if not isinstance(value, str):
        raise InputError(field, f"expected a string, got {value!r}")
    if choices is not None:
        key = value.strip().lower()
        if key not in choices:
            raise InputError(field, f"must be one of {', '.join(choices)}, got {value!r}")
        return key
    return value


def _speeds(t: dict) -> tuple[np.ndarray, np.ndarray]:
    """Speeds in km/h and m/s from the [speeds] table."""
    has_values = "values" in t
    rng = [k for k in ("start", "stop", "step") if k in t]
    if has_values and rng:
        raise InputError(f"speeds.{rng[0]}", "give either values or start/stop/step, not both")
    if has_values:
        vals = t["values"]
        if not isinstance(vals, list):
            vals = [vals]
        if not vals:
            raise InputError("speeds.values", "empty list of speeds")
        kmh = np.array([_number("speeds.values", x) for x in vals], dtype=float)
        if np.any(kmh <= 0.0):
            raise InputError("speeds.values", "speeds must be positive")
    else:
        if not rng:
            raise InputError("speeds", "give values = [...] or start, stop and step (km/h)")
        for k in ("start", "stop", "step"):
            if k not in t:
                raise InputError(f"speeds.{k}", "missing (start, stop and step go together)")
        start = _number("speeds.start", t["start"])
        stop = _number("speeds.stop", t["stop"])
        step = _number("speeds.step", t["step"])
        if start <= 0.0:
            raise InputError("speeds.start", f"must be positive, got {t['start']!r}")
        if step == 0.0:
            raise InputError("speeds.step", "must not be zero")
        if step < 0.0:
            raise InputError("speeds.step", f"must be positive, got {t['step']!r}")
        if stop <= start:
            raise InputError(
                "speeds.stop",
                f"the range must increase: stop {stop:g} is not above start {start:g} "
                "(for a single speed use values = [...])",
            )
        n = int(math.floor((stop - start) / step * (1.0 + 1e-12) + 1e-9)) + 1
        if n > MAX_SPEEDS:
            raise InputError("speeds.step", f"{n} speeds is too many (at most {MAX_SPEEDS})")
        kmh = np.round(start + np.arange(n) * step, 9)
    return kmh, kmh / 3.6


def _options(data: dict, base_dir: Path):
    from ..options import CONTACT_LAWS, KINEMATICS, AnalysisOptions

    kw = {}
    out = _table(data, "output", OUTPUT_KEYS)
    if out is not None and "position" in out and "positions" in out:
        raise InputError("output.positions", "give either position or positions, not both")
    if out is not None and "position" in out:
        pos = _number("output.position", out["position"])
        if not 0.0 <= pos <= 1.0:
            raise InputError(
                "output.position", f"must be a fraction of the span in [0, 1], got {pos!r}"
            )
        kw["position"] = pos
    if out is not None and "positions" in out:
        vals = out["positions"]
        if not isinstance(vals, list) or not vals:
            raise InputError("output.positions", f"expected a list of fractions of the bridge length, got {vals!r}")
        kw["positions"] = tuple(_number("output.positions", v) for v in vals)
    if out is not None and "eccentricity" in out:
        kw["output_eccentricity"] = _number("output.eccentricity", out["eccentricity"])
    if out is not None and "forces" in out:
        if not isinstance(out["forces"], bool):
            raise InputError("output.forces", f"must be true or false, got {out['forces']!r}")
        kw["forces"] = out["forces"]
    an = _table(data, "analysis", ANALYSIS_KEYS)
    if an is not None:
        if "kinematics" in an:
            kw["kinematics"] = _string("analysis.kinematics", an["kinematics"], KINEMATICS)
        if "contact" in an:
            kw["contact"] = _string("analysis.contact", an["contact"], CONTACT_LAWS)
        for k in ("time_step", "hertz_constant", "contact_filter_hz"):
            if k in an:
                kw[k] = check_positive(f"analysis.{k}", _number(f"analysis.{k}", an[k]))
    tr = _table(data, "track", TRACK_KEYS)
    if tr is not None and any(k not in DISTRIBUTION_KEYS for k in tr):
        _validate_track(tr)
        try:
            from ..track import profile_from_table
        except ImportError:
            raise InputError(
                "track", "rail irregularities are not available in this installation"
            ) from None
        kw["track"] = profile_from_table(dict(tr), base_dir)
    return AnalysisOptions(**kw), (dict(tr) if tr is not None else None)


def _validate_track(t: dict) -> None:
    if "profile" in t and "spectrum" in t:
        raise InputError("track.spectrum", "give either profile or spectrum, not both")
    if "profile" not in t and "spectrum" not in t:
        raise InputError("track", 'give profile = "FILE.csv" or spectrum = "NAME"')
    if "profile" in t:
        _string("track.profile", t["profile"])
        for k in ("seed", "wavelengths"):
            if k in t:
                raise InputError(f"track.{k}", "only used with spectrum, not with a profile file")
    if "spectrum" in t:
        _string("track.spectrum", t["spectrum"])
    if "seed" in t and (isinstance(t["seed"], bool) or not isinstance(t["seed"], int)):
        raise InputError("track.seed", f"must be an integer, got {t['seed']!r}")
    if "seed" in t and t["seed"] < 0:
        raise InputError("track.seed", f"must not be negative, got {t['seed']!r}")
    if "wavelengths" in t:
        w = t["wavelengths"]
        if not isinstance(w, list) or len(w) != 2:
            raise InputError("track.wavelengths", f"expected [min, max] in m, got {w!r}")
        lo = check_positive("track.wavelengths", _number("track.wavelengths", w[0]))
        hi = check_positive("track.wavelengths", _number("track.wavelengths", w[1]))
        if not lo < hi:
            raise InputError("track.wavelengths", f"min must be below max, got {w!r}")


def _eccentricities(train: dict | None, output, params: dict) -> float:
    """``[train] eccentricity`` [m] (default 0), both it and ``[output] eccentricity`` within the half-width."""
    hw = params.get("half_width")
    ecc = 0.0
    fields = []
    if train is not None and "eccentricity" in train:
        ecc = _number("train.eccentricity", train["eccentricity"])
        fields.append(("train.eccentricity", ecc))
    if isinstance(output, dict) and "eccentricity" in output:
        fields.append(("output.eccentricity", _number("output.eccentricity", output["eccentricity"])))
    for name, e in fields:
        if hw is not None and abs(e) > hw:
            raise InputError(name, f"|{e:g}| m lies outside the deck (bridge.half_width {hw:g} m)")
    return ecc


def _check_outputs_for_model(model: str, params: dict, options, output, second=None) -> None:
    """Torsion, output lines and several output points: the interaction models only (for now)."""
    from ..models import get_model
    from ..structures.factory import TORSION_KEYS

    if not get_model(model).constant_loads or second is not None:
        return
    if model != "moving-loads" and any(k in params for k in TORSION_KEYS):
        raise InputError("train.model", f"a deck with torsion modes needs model 'moving-loads', 'sim' or "
                         f"'dim' ({model!r} does not take them)")
    if model != "moving-loads" and options.positions is not None and len(options.positions) > 1:
        raise InputError("output.positions", f"several output points need model 'moving-loads', 'sim' or "
                         f"'dim' ({model!r} reads one point)")


def _on_line(bridge, eccentricity: float):
    """The structure seen by a train at ``eccentricity`` (unchanged without torsion modes)."""
    from ..structures.torsion import on_line

    return on_line(bridge, eccentricity)


def _check_table(data: dict) -> dict | None:
    t = _table(data, "check", CHECK_KEYS)
    if t is None:
        return None
    out = {}
    if "line_speed_kmh" in t:
        out["line_speed_kmh"] = check_positive(
            "check.line_speed_kmh", _number("check.line_speed_kmh", t["line_speed_kmh"])
        )
    if "deck" in t:
        out["deck"] = _string("check.deck", t["deck"], DECKS)
    if "track" in t:
        out["track"] = _string("check.track", t["track"], TRACKS)
    if "trains" in t:
        from ..trains.library import REAL

        names = t["trains"] if isinstance(t["trains"], list) else [t["trains"]]
        for n in names:
            if not isinstance(n, str) or n.strip().lower() not in REAL + ("eurostar",):
                raise InputError("check.trains", f"expected real trains of the library ({', '.join(REAL + ('eurostar',))}), got {n!r}")
        out["trains"] = [n.strip().lower() for n in names]
    if "positions" in t:
        p = t["positions"]
        if not isinstance(p, list) or not p:
            raise InputError("check.positions", f"expected a list of fractions of the bridge length, got {p!r}")
        out["positions"] = [_number("check.positions", v) for v in p]
        if any(not 0.0 < v < 1.0 for v in out["positions"]):
            raise InputError("check.positions", f"every position must lie inside (0, 1), got {p!r}")
    if "comfort" in t:
        if not isinstance(t["comfort"], bool):
            raise InputError("check.comfort", f"expected true or false, got {t['comfort']!r}")
        out["comfort"] = t["comfort"]
    if "comfort_level" in t:
        out["comfort_level"] = _string("check.comfort_level", t["comfort_level"], ("very good", "good", "acceptable"))
    if "comfort_deflection_ratio" in t:
        out["comfort_deflection_ratio"] = check_positive(
            "check.comfort_deflection_ratio", _number("check.comfort_deflection_ratio", t["comfort_deflection_ratio"]))
    return out


def _train_specs(t: dict, base_dir: Path) -> list:
    from ..trains.library import expand_names

    if "name" not in t and "file" not in t:
        raise InputError("train.name", "give a train name (or a list of names) or a train file")
    specs = []
    if "name" in t:
        names = t["name"]
        if isinstance(names, list) and not names:
            raise InputError("train.name", "empty list of trains")
        if not isinstance(names, (str, list)):
            raise InputError("train.name", f"expected a name or a list of names, got {names!r}")
        specs += expand_names(names)
    if "file" in t:
        files = t["file"]
        files = files if isinstance(files, list) else [files]
        if not files:
            raise InputError("train.file", "empty list of train files")
        for f in files:
            if not isinstance(f, str) or not f.strip():
                raise InputError("train.file", f"expected a file name, got {f!r}")
            p = Path(f)
            specs.append(p if p.is_absolute() else base_dir / p)
    return specs


def _span_train(spec, t: dict, params: dict):
    """``"hslm-b"`` -> its AxleTrain for the bridge length; other specs unchanged."""
    if spec != "hslm-b":
        return spec
    from ..trains.library import axle_train

    length = params.get("length", params.get("span"))  # m, the bridge from entry to exit
    spacing = t.get("hslm_b_spacing")
    if spacing is not None:
        spacing = _number("train.hslm_b_spacing", spacing)
    return axle_train("hslm-b", span=length, forces=t.get("hslm_b_forces"), spacing=spacing)


def _distributed(trains: list, model: str, track: dict | None) -> list:
    """The trains with the ``[track] load_distribution`` applied (EN 1991-2 6.3.6.1)."""
    if not isinstance(track, dict) or not any(k in track for k in DISTRIBUTION_KEYS):
        return trains
    from ..trains.distribution import DISTRIBUTIONS, distribute

    kind = _string(
        "track.load_distribution", track.get("load_distribution", "point"), DISTRIBUTIONS
    )
    spacing = None
    if "sleeper_spacing" in track:
        if kind != "sleepers":
            raise InputError(
                "track.sleeper_spacing", 'only used with load_distribution = "sleepers"'
            )
        spacing = check_positive(
            "track.sleeper_spacing", _number("track.sleeper_spacing", track["sleeper_spacing"])
        )
    return distribute(trains, model, kind, spacing)


def parse_case(data: dict, base_dir=None, command: str = "run", path=None) -> Case:
    """Validate a parsed case ``data`` (a dict from TOML) into a :class:`Case`.

    ``command="run"`` requires ``[bridge] damping``, ``[train]`` and ``[speeds]``;
    ``command="check"`` lets all three be omitted (the check chooses them).
    """
    from ..options import AnalysisOptions  # noqa: F401  (validates option values)
    from ..trains.resolve import canonical_model, resolve_train

    base = Path(base_dir) if base_dir is not None else Path(".")
    if not isinstance(data, dict):
        raise InputError("case", "a case file must be a TOML table")
    for k in data:
        if k not in TABLES:
            if isinstance(data[k], dict):
                raise InputError(k, f"unknown table [{k}]")
            raise InputError(
                k, f"unknown top-level key {k!r} (keys belong in tables: {', '.join(TABLES)})"
            )
    bt = _table(data, "bridge", BRIDGE_KEYS, required=True)
    params = bridge_params(bt, base)
    if params["damping"] is None:
        if command != "check":
            raise InputError("bridge.damping", "missing (only `trainbridge check` may omit it)")
        make_bridge(params, damping=0.0)  # validate the rest
        bridge = None
    else:
        bridge = make_bridge(params)
    tt = _table(data, "train", TRAIN_KEYS, required=(command != "check"))
    ecc = _eccentricities(tt, data.get("output"), params)
    if bridge is not None:
        bridge = _on_line(bridge, ecc)
    model = canonical_model(
        tt.get("model", "moving-loads") if tt else "moving-loads", "train.model"
    )
    specs = _train_specs(tt, base) if tt is not None else []
    for k in ("hslm_b_forces", "hslm_b_spacing"):
        if tt is not None and k in tt and "hslm-b" not in specs:
            raise InputError(f"train.{k}", 'only used with name = "hslm-b"')
    trains = [resolve_train(_span_train(s, tt, params), model) for s in specs]
    trains = _distributed(trains, model, data.get("track"))
    st = _table(data, "speeds", SPEEDS_KEYS, required=(command != "check"))
    if st is not None:
        kmh, ms = _speeds(st)
    else:
        kmh = ms = None
    notes = _plausible(params, trains, model, kmh, data)
    options, track = _options(data, base)
    second = _second_train(tt, base, model, params)
    _check_outputs_for_model(model, params, options, data.get("output"), second)
    if command == "run":  # bending moments and shear forces wherever they exist
        options = _forces_by_default(bridge, model, options, data.get("output"), second)
    return Case(
        path=Path(path) if path is not None else None,
        bridge=bridge,
        eccentricity=ecc,
        bridge_params=params,
        train_specs=specs,
        trains=trains,
        model=model,
        speeds=ms,
        speeds_kmh=kmh,
        options=options,
        check=_check_table(data),
        track=track,
        raw=data,
        notes=tuple(notes),
        second=second,
    )


def _forces_by_default(bridge, model: str, options, output, second):
    """``trainbridge run``: ``[output] forces`` on where the load effects exist (a beam deck,
    a model with time histories, one train), unless the case gives it."""
    import dataclasses

    from ..models import get_model
    from ..solvers.forces import unavailable_reason

    if isinstance(output, dict) and "forces" in output:
        return options
    if bridge is None or second is not None or not get_model(model).histories:
        return options
    if unavailable_reason(bridge) is not None:
        return options
    return dataclasses.replace(options, forces=True)


def _second_train(t: dict | None, base_dir: Path, model: str, params: dict):
    """``[train.second]`` -> a :class:`~trainbridge.trains.second_train.SecondTrain` (or None)."""
    if t is None or "second" not in t:
        return None
    s = t["second"]
    if not isinstance(s, dict):
        raise InputError("train.second", "[train.second] must be a table")
    for k in s:
        if k not in SECOND_KEYS:
            raise InputError(f"train.second.{k}", f"unknown key {k!r} in [train.second]")
    if model != "moving-loads":
        raise InputError("train.second", "two trains at once are computed with travelling loads "
                         f'(model = "moving-loads"), not {model!r}: the interaction models are not '
                         "linear in the train, so the two passages do not superpose")
    if ("name" in s) == ("file" in s):
        raise InputError("train.second.name", "give one train: a name or a file")
    if "name" in s and not isinstance(s["name"], str):
        raise InputError("train.second.name", f"expected one train name, got {s['name']!r}")
    if "file" in s and (not isinstance(s["file"], str) or not s["file"].strip()):
        raise InputError("train.second.file", f"expected one file name, got {s['file']!r}")
    from ..trains.second_train import SecondTrain
    from ..trains.library import expand_names
    from ..trains.resolve import resolve_train

    if "name" in s:
        specs = expand_names(s["name"])
        if len(specs) != 1 or specs[0] == "hslm-b":
            raise InputError("train.second.name", f"expected one train of the library, got {s['name']!r}")
        spec = specs[0]
    else:
        p = Path(s["file"])
        spec = p if p.is_absolute() else base_dir / p
    field = "train.second.name" if "name" in s else "train.second.file"
    try:
        train = resolve_train(spec, model)
    except InputError as exc:
        raise InputError(field, exc.reason) from None
    ecc = _number("train.second.eccentricity", s.get("eccentricity", 0.0))
    hw = params.get("half_width")
    if hw is not None and abs(ecc) > hw:
        raise InputError("train.second.eccentricity", f"|{ecc:g}| m lies outside the deck (bridge.half_width {hw:g} m)")
    speed = None
    if "speed_kmh" in s:
        speed = check_positive("train.second.speed_kmh", _number("train.second.speed_kmh", s["speed_kmh"])) / 3.6
    direction = _string("train.second.direction", s.get("direction", "same"), ("same", "opposite"))
    offset = _number("train.second.offset", s.get("offset", 0.0))
    return SecondTrain(train, ecc, direction, offset, speed)


def _plausible(params: dict, trains: list, model: str, kmh, data: dict) -> list:
    """Refuse values outside the ranges where the models hold; notes for the unusual ones."""
    from .. import plausibility as pl
    from ..models import get_model

    notes = []
    pl.check_bridge(params, notes)
    train_field = "train.file" if isinstance(data.get("train"), dict) and "name" not in data["train"] else "train.name"
    for t in trains:
        pl.check_train(t, notes, train_field)
        if get_model(model).constant_loads:
            pl.check_mass_ratio(t, params.get("mass_per_length"), notes, train_field)
    if kmh is not None:
        pl.check_speeds_kmh(kmh, notes, "speeds.values" if "values" in data.get("speeds", {}) else "speeds.stop")
    chk = data.get("check")
    if isinstance(chk, dict) and is_number(chk.get("line_speed_kmh")):
        pl.check("check.line_speed_kmh", chk["line_speed_kmh"], notes)
    tr = data.get("track")
    if isinstance(tr, dict) and isinstance(tr.get("wavelengths"), list) and tr["wavelengths"]:
        if is_number(tr["wavelengths"][0]):
            pl.check("track.wavelengths", tr["wavelengths"][0], notes)
    an = data.get("analysis")
    if isinstance(an, dict) and is_number(an.get("hertz_constant")):
        pl.check("analysis.hertz_constant", an["hertz_constant"], notes)
    return notes


def is_number(x) -> bool:
    """A finite int or float (not a bool)."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def load_case(path, command: str = "run") -> Case:
    """Read and validate a case file (see the module docstring for the schema).

    Malformed TOML raises InputError with the line and column of the error.
    """
    from ..inputfiles import read_toml

    p = Path(path)
    data = read_toml(p, p.name)
    return parse_case(data, p.parent, command=command, path=p)
