"""Case files (TOML) -> a validated :class:`Case`.

The tables and keys, their units, ranges and choices are described once in
:mod:`trainbridge.io.schema` (the key reference is docs/case-file.md, made
from it); speeds are given in km/h and converted once to m/s. This module
builds what the keys describe: the structure (:mod:`trainbridge.structures`),
the trains for the model, the analysis options, the second train, and
checks what needs them together (the plausibility of the bridge for the
trains, what the model can compute: torsion, several reading points, two
trains at once, from the model registry).

Every error is an :class:`~trainbridge.errors.InputError` whose field is
spelled as in the file (``bridge.span``, ``speeds.step``...). Relative file
names are resolved against the case file's folder.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import plausibility as pl
from ..errors import InputError
from ..models import MODELS, get_model, models_with, quoted
from ..structures.factory import make_bridge, params_of
from .schema import MAX_SPEEDS, TABLES, CaseFile, validate_case

__all__ = ["MAX_SPEEDS", "TABLES", "Case", "FatigueSpec", "TrafficSpec", "load_case", "parse_case"]

COMMANDS = ("run", "check", "fatigue")
"""What reads a case: ``run`` needs damping, [train] and [speeds]; ``check`` may omit all
three; ``fatigue`` needs damping and [fatigue], takes [train] only for ``model``."""


@dataclass(frozen=True)
class TrafficSpec:
    """One train type of the fatigue traffic.

    ``train``: library name (lower case); ``per_day``: trains per day;
    ``speed_kmh``: its speed [km/h], ``None`` for the train's own speed.
    """

    train: str
    per_day: float
    speed_kmh: float | None = None


@dataclass(frozen=True)
class FatigueSpec:
    """The ``[fatigue]`` table: the traffic, the design life [years], the section modulus
    ``W`` [m^3] at the reading point (stress = M / W) and the detail category
    ``Delta sigma_C`` [N/mm^2] of EN 1993-1-9."""

    traffic: tuple
    design_life_years: float
    section_modulus: float
    detail_category: float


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
    fatigue : FatigueSpec or None
        ``[fatigue]`` (only for ``command="fatigue"``).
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
    fatigue: FatigueSpec | None = None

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
def _speeds(t) -> tuple[np.ndarray, np.ndarray]:
    """Speeds in km/h and m/s from the validated [speeds] table."""
    if t.values is not None:
        kmh = np.array(t.values, dtype=float)
    else:
        kmh = np.round(t.start + np.arange(t.count()) * t.step, 9)
    return kmh, kmh / 3.6


IRREGULARITY_KEYS = ("profile", "spectrum", "seed", "wavelengths")


def _options(cf: CaseFile, raw_track, base_dir: Path):
    from ..options import AnalysisOptions

    kw = {}
    if cf.output is not None:
        out = cf.output.given()
        if "eccentricity" in out:
            out["output_eccentricity"] = out.pop("eccentricity")
        kw.update(out)
    if cf.analysis is not None:
        kw.update(cf.analysis.given())
    if cf.track is not None and cf.track.irregular:
        try:
            from ..track import profile_from_table
        except ImportError:
            raise InputError(
                "track", "rail irregularities are not available in this installation"
            ) from None
        kw["track"] = profile_from_table(
            {k: v for k, v in raw_track.items() if k in IRREGULARITY_KEYS}, base_dir
        )
    return AnalysisOptions(**kw)


def _eccentricities(cf: CaseFile, params: dict) -> float:
    """``[train] eccentricity`` [m] (default 0), both it and ``[output] eccentricity`` within the half-width."""
    hw = params.get("half_width")
    fields = []
    if cf.train is not None and "eccentricity" in cf.train.model_fields_set:
        fields.append(("train.eccentricity", cf.train.eccentricity))
    if cf.output is not None and cf.output.eccentricity is not None:
        fields.append(("output.eccentricity", cf.output.eccentricity))
    for name, e in fields:
        pl.check_eccentricity(e, None, name)
        if hw is not None and abs(e) > hw:
            raise InputError(name, f"|{e:g}| m lies outside the deck (bridge.half_width {hw:g} m)")
    return cf.train.eccentricity if cf.train is not None else 0.0


def _check_outputs_for_model(model: str, params: dict, options, second=None) -> None:
    """Torsion and several reading points: the models that can compute them (the registry)."""
    from ..structures.factory import TORSION_KEYS

    m = get_model(model)
    if second is not None:
        return  # two trains at once: checked by the two-train analysis
    if not m.torsion and any(k in params for k in TORSION_KEYS):
        raise InputError("train.model", f"a deck with torsion modes needs model "
                         f"{quoted(models_with('torsion'))} ({model!r} does not take them)")
    if not m.reading_points and options.positions is not None and len(options.positions) > 1:
        raise InputError("output.positions", f"several output points need model "
                         f"{quoted(models_with('reading_points'))} ({model!r} reads one point)")


def _check_track_for_model(model: str, raw_track, options, second=None) -> None:
    """Rail irregularities act through the wheels: refused for the models of constant loads
    (the rail profile would be read and then have no effect)."""
    if options.track is None or get_model(model).contact_forces:  # two trains: moving-loads only
        return
    key = "track.profile" if isinstance(raw_track, dict) and "profile" in raw_track else "track.spectrum"
    raise InputError(key, f"rail irregularities need a model with wheel-rail "
                     f"contact forces, {quoted(tuple(n for n, m in MODELS.items() if m.contact_forces))} "
                     f"({model!r} moves constant loads, on which a rail profile has no effect)")


def _on_line(bridge, eccentricity: float):
    """The structure seen by a train at ``eccentricity`` (unchanged without torsion modes)."""
    from ..structures.torsion import on_line

    return on_line(bridge, eccentricity)


def _train_specs(t, base_dir: Path) -> list:
    from ..trains.library import expand_names

    specs = []
    if t.name is not None:
        for n in (t.name if isinstance(t.name, tuple) else (t.name,)):
            file = _train_file_name(n, base_dir)  # "t.toml": a train file, spelled as written
            specs += [file] if file is not None else expand_names([n])
    if t.file is not None:
        for f in (t.file if isinstance(t.file, tuple) else (t.file,)):
            p = Path(f)
            specs.append(p if p.is_absolute() else base_dir / p)
    return specs


def _train_file_name(name, base_dir: Path):
    """A train name ending in ``.toml`` -> that file (against the case's folder), else None."""
    if not isinstance(name, str) or not name.strip().lower().endswith(".toml"):
        return None
    p = Path(name.strip())
    return p if p.is_absolute() else base_dir / p


def _load_effects_by_default(bridge, model, params, second, command) -> bool:
    """The rows of ``run`` carry the bending moments and shear forces unless ``[output] forces =
    false``: where they exist (a beam model or a given moment file, a model with time
    histories, one train). A moment file given is used by every command."""
    from ..models import get_model
    from ..solvers.forces import unavailable

    if params.get("moment_file") is not None:  # given to be used
        return True
    return command == "run" and bridge is not None and second is None and unavailable(bridge, get_model(model)) is None


def _refuse_impossible_forces(bridge, model, second) -> None:
    """``[output] forces = true`` where the rows cannot carry them: one line saying why."""
    from ..models import get_model
    from ..solvers.forces import unavailable

    why = unavailable(bridge, get_model(model)) or ("two trains give rows of maxima only" if second is not None
                                                   else None)
    if why is not None:
        raise InputError("output.forces", f"no bending moments or shear forces for this case: {why}")


def _span_train(spec, t, params: dict):
    """``"hslm-b"`` -> its AxleTrain for the bridge length; other specs unchanged."""
    if spec != "hslm-b":
        return spec
    from ..trains.library import axle_train

    length = params.get("length", params.get("span"))  # m, the bridge from entry to exit
    return axle_train("hslm-b", span=length, forces=t.hslm_b_forces, spacing=t.hslm_b_spacing)


def _distributed(trains: list, model: str, track) -> list:
    """The trains with the ``[track] load_distribution`` applied (EN 1991-2 6.3.6.1)."""
    if track is None or (track.load_distribution is None and track.sleeper_spacing is None):
        return trains
    from ..trains.distribution import distribute

    return distribute(trains, model, track.load_distribution or "point", track.sleeper_spacing)


def parse_case(data: dict, base_dir=None, command: str = "run", path=None) -> Case:
    """Validate a parsed case ``data`` (a dict from TOML) into a :class:`Case`.

    ``command="run"`` requires ``[bridge] damping``, ``[train]`` and ``[speeds]``;
    ``command="check"`` lets all three be omitted (the check chooses them);
    ``command="fatigue"`` needs ``[fatigue]`` and damping, takes ``[train]`` only for
    ``model`` and no ``[speeds]`` (:class:`FatigueSpec` on the case).
    """
    from ..trains.resolve import resolve_train

    if command not in COMMANDS:
        raise ValueError(f"unknown command {command!r}; known: {', '.join(COMMANDS)}")
    base = Path(base_dir) if base_dir is not None else Path(".")
    cf = validate_case(data, command)
    _tables_for(cf, command)
    params = params_of(cf.bridge, base)
    notes = []
    pl.check_bridge(params, notes)  # ranges and the cost of the modes, before they are found
    if params["damping"] is None:
        if command != "check":
            raise InputError("bridge.damping", "missing (only `trainbridge check` may omit it)")
        built = make_bridge(params, damping=0.0)  # validate the rest
        bridge = None
    else:
        bridge = built = make_bridge(params)
    pl.check_structure(built, params["type"], notes)
    tt = cf.train
    if tt is None and command == "run":
        raise InputError("train", "missing table [train]")
    ecc = _eccentricities(cf, params)
    if bridge is not None:
        bridge = _on_line(bridge, ecc)
    model = tt.model if tt is not None else "moving-loads"
    specs = _train_specs(tt, base) if tt is not None else []
    for k in ("hslm_b_forces", "hslm_b_spacing"):
        if tt is not None and getattr(tt, k) is not None and "hslm-b" not in specs:
            raise InputError(f"train.{k}", 'only used with name = "hslm-b"')
    trains = [resolve_train(_span_train(s, tt, params), model) for s in specs]
    trains = _distributed(trains, model, cf.track)
    if cf.speeds is None and command == "run":
        raise InputError("speeds", "missing table [speeds]")
    kmh, ms = _speeds(cf.speeds) if cf.speeds is not None else (None, None)
    notes += _plausible(params, trains, model, kmh, cf)
    options = _options(cf, data.get("track"), base)
    second = _second_train(tt, base, model, params)
    _check_outputs_for_model(model, params, options, second)
    _check_track_for_model(model, data.get("track"), options, second)
    if command == "run" and cf.output is not None and cf.output.forces is True:
        _refuse_impossible_forces(bridge, model, second)
    if (cf.output is None or cf.output.forces is None) and _load_effects_by_default(bridge, model, params, second,
                                                                                     command):
        import dataclasses

        options = dataclasses.replace(options, forces=True)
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
        check=cf.check.given() if cf.check is not None else None,
        track=dict(data["track"]) if cf.track is not None else None,
        raw=data,
        notes=tuple(notes),
        second=second,
        fatigue=_fatigue(cf.fatigue),
    )


def _tables_for(cf: CaseFile, command: str) -> None:
    """The tables a command does not read are refused (a table given is used)."""
    if command != "fatigue":
        if cf.fatigue is not None:
            raise InputError("fatigue", f"[fatigue] is read by `trainbridge fatigue`, not by "
                             f"`trainbridge {command}`")
        return
    if cf.fatigue is None:
        raise InputError("fatigue", "a fatigue case needs a [fatigue] table (traffic, "
                         "design_life_years, section_modulus, detail_category)")
    for table, why in (("speeds", "the speeds come from fatigue.traffic"),
                       ("check", "it belongs to `trainbridge check`")):
        if getattr(cf, table) is not None:
            raise InputError(table, f"[{table}] is not used by `trainbridge fatigue`: {why}")
    if cf.output is not None and cf.output.positions is not None:
        raise InputError("output.positions", "a fatigue case reads one point: give [output] position")


def _fatigue(table) -> FatigueSpec | None:
    """``[fatigue]`` -> :class:`FatigueSpec`, each train looked up in the library."""
    if table is None:
        return None
    from ..trains.library import axle_train

    traffic = []
    for i, t in enumerate(table.traffic):
        name = t.train.strip().lower()
        try:
            axle_train(name)
        except InputError as exc:
            raise InputError(f"fatigue.traffic[{i}].train", exc.reason) from None
        traffic.append(TrafficSpec(name, t.per_day, t.speed_kmh))
    return FatigueSpec(tuple(traffic), table.design_life_years, table.section_modulus,
                       table.detail_category)


def _second_train(t, base_dir: Path, model: str, params: dict):
    """``[train.second]`` -> a :class:`~trainbridge.trains.second_train.SecondTrain` (or None)."""
    if t is None or t.second is None:
        return None
    s = t.second
    if not get_model(model).superposable:
        models = " or ".join(f'model = "{m}"' for m in models_with("superposable"))
        raise InputError("train.second", f"two trains at once are computed with travelling loads "
                         f"({models}), not {model!r}: the interaction models are not linear in "
                         "the train, so the two passages do not superpose")
    from ..trains.library import expand_names
    from ..trains.resolve import resolve_train
    from ..trains.second_train import SecondTrain

    file = _train_file_name(s.name, base_dir)
    if file is not None:
        spec = file
    elif s.name is not None:
        specs = expand_names(s.name)
        if len(specs) != 1 or specs[0] == "hslm-b":
            raise InputError("train.second.name", f"expected one train of the library, got {s.name!r}")
        spec = specs[0]
    else:
        p = Path(s.file)
        spec = p if p.is_absolute() else base_dir / p
    field = "train.second.name" if s.name is not None else "train.second.file"
    try:
        train = resolve_train(spec, model)
    except InputError as exc:
        raise InputError(field, exc.reason) from None
    pl.check_eccentricity(s.eccentricity, None, "train.second.eccentricity")
    hw = params.get("half_width")
    if hw is not None and abs(s.eccentricity) > hw:
        raise InputError("train.second.eccentricity",
                         f"|{s.eccentricity:g}| m lies outside the deck (bridge.half_width {hw:g} m)")
    if s.speed_kmh is not None:
        pl.check_speeds_kmh([s.speed_kmh], None, "train.second.speed_kmh")
    pl.check("train.offset", s.offset, None, name="train.second.offset")
    speed = s.speed_kmh / 3.6 if s.speed_kmh is not None else None
    return SecondTrain(train, s.eccentricity, s.direction, s.offset, speed)


def _mean_mass(params: dict):
    """Mass per length of the deck [kg/m]: the value, or the length-weighted mean of per-span ones."""
    m = params.get("mass_per_length")
    if isinstance(m, (list, tuple)):
        spans = params.get("spans") or [1.0] * len(m)
        return sum(float(a) * float(b) for a, b in zip(m, spans)) / sum(float(b) for b in spans)
    return m


def _plausible(params: dict, trains: list, model: str, kmh, cf: CaseFile) -> list:
    """Refuse values outside the ranges where the models hold; notes for the unusual ones."""

    notes = []
    train_field = "train.file" if cf.train is not None and cf.train.name is None else "train.name"
    for t in trains:
        pl.check_train(t, notes, train_field)
        if get_model(model).constant_loads:
            pl.check_mass_ratio(t, _mean_mass(params), notes, train_field)
    if kmh is not None:
        if cf.speeds.values is not None:
            pl.check_speeds_kmh(kmh, notes, "speeds.values")
        else:  # the range: its start is the lowest speed (as given, before rounding), its stop the largest
            pl.check("speeds", cf.speeds.start, notes, name="speeds.start")
            pl.check("speeds", max(kmh), notes, name="speeds.stop")
    if cf.check is not None and cf.check.line_speed_kmh is not None:
        pl.check("check.line_speed_kmh", cf.check.line_speed_kmh, notes)
    if cf.track is not None and cf.track.wavelengths is not None:
        pl.check("track.wavelengths", cf.track.wavelengths[0], notes)
    if cf.analysis is not None and cf.analysis.hertz_constant is not None:
        pl.check("analysis.hertz_constant", cf.analysis.hertz_constant, notes)
    return notes


def load_case(path, command: str = "run") -> Case:
    """Read and validate a case file (the keys: docs/case-file.md).

    Malformed TOML raises InputError with the line and column of the error.
    """
    from ..inputfiles import read_toml

    p = Path(path)
    data = read_toml(p, p.name)
    return parse_case(data, p.parent, command=command, path=p)
