"""``trainbridge run CASE.toml``: passages / speed sweeps of the trains in a case file.

    trainbridge run CASE.toml [--json] [--history FILE.csv [--speed KMH] [--train NAME]]
                              [--plot FILE.png] [--plot-contact FILE.png [--axles 1,24,48]]
                              [--quiet]

``--json`` prints exactly the object of docs/results.md (``{"model": ..., "results":
[rows]}``, one row per train and speed) and nothing else on stdout; without it
a readable table with units. ``--history`` writes the time history of one
speed (the case's single speed, or ``--speed``) of one train (the first, or
``--train``): ``time_s, displacement_m, acceleration_m_s2`` and one
``contact_force_axle_<k>_N`` column per axle when the model has them.
``--plot`` draws the envelope of max acceleration against speed with the
3.5 m/s^2 ballasted-track limit (EN 1990 A2.4.4.2.1). ``--plot-contact``
(sim/dim) draws the normalized contact forces F/P of the passage chosen like
``--history`` against time, like the paper's Fig. 5.
"""

from __future__ import annotations

import json
import math
import sys

from ..codes.en1990_a2 import BALLASTED_LIMIT as ACCELERATION_LIMIT


def add_arguments(parser) -> None:
    parser.add_argument("case", metavar="CASE.toml", help="case file")
    parser.add_argument(
        "--json", action="store_true", help="print the results as JSON only"
    )
    parser.add_argument(
        "--history", metavar="FILE.csv", help="write the time history of one passage"
    )
    parser.add_argument(
        "--speed",
        metavar="KMH",
        type=float,
        help="speed [km/h] of --history (default: the case's single speed)",
    )
    parser.add_argument("--train", metavar="NAME", help="train of --history (default: the first)")
    parser.add_argument(
        "--plot", metavar="FILE.png", help="draw the envelope of max acceleration vs speed"
    )
    parser.add_argument(
        "--plot-contact",
        metavar="FILE.png",
        help="draw F/P of chosen axles against time for the --history passage (sim/dim)",
    )
    parser.add_argument(
        "--axles", metavar="LIST", help="axles of --plot-contact, e.g. 1,24,48 (from 1)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar or notes on stderr")
    add_limit_arguments(parser)


def add_limit_arguments(parser) -> None:
    """``--max-work`` and ``--max-memory`` (shared with ``trainbridge check``)."""
    parser.add_argument(
        "--max-work", metavar="N", type=float,
        help="raise the limit of the estimated work, in time steps x DOFs (default 1e10; docs/limits.md)",
    )
    parser.add_argument(
        "--max-memory", metavar="GB", type=float,
        help="raise the limit of the estimated memory in GB (default 4; docs/limits.md)",
    )


def limits(args) -> dict:
    """``max_work`` and ``max_memory`` [bytes] of the options, validated."""
    from ..errors import InputError

    out = {}
    for opt, key, scale in (("--max-work", "max_work", 1.0), ("--max-memory", "max_memory", 1e9)):
        value = getattr(args, key)
        if value is not None:
            if not (value > 0.0 and math.isfinite(value)):
                raise InputError(opt, f"must be a positive number, got {value!r}")
            out[key] = value * scale
    return out


def _format_table(result, length: float | None = None) -> str:
    """The readable table of ``trainbridge run``: one line per train and speed.

    Rows read at several points (``max_acceleration_position``) gain the position of each
    maximum in m from the entry (``length`` [m], the bridge length); rows of a deck with torsion
    gain ``max_twist`` [mm over 3 m]; rows with load effects the largest sagging and hogging
    bending moments [kN m] and the largest shear force [kN]."""
    rows = result.rows
    where = length is not None and any("max_acceleration_position" in r for r in rows)
    twist = any("max_twist" in r for r in rows)
    forces = any("max_bending_moment" in r for r in rows)
    head = (
        f"{'train':<16} {'speed':>9} {'max w':>10}" + (f" {'at':>8}" if where else "")
        + f" {'max a':>10}" + (f" {'at':>8}" if where else "")
        + (f" {'twist':>9}" if twist else "")
        + (f" {'max M':>10} {'min M':>10} {'max |V|':>9}" if forces else "")
        + f" {'min F/P':>8} {'max F/P':>8} {'axle':>5}"
    )
    units = (
        f"{'':<16} {'[km/h]':>9} {'[mm]':>10}" + (f" {'[m]':>8}" if where else "")
        + f" {'[m/s2]':>10}" + (f" {'[m]':>8}" if where else "")
        + (f" {'[mm/3m]':>9}" if twist else "")
        + (f" {'[kN m]':>10} {'[kN m]':>10} {'[kN]':>9}" if forces else "")
        + f" {'[-]':>8} {'[-]':>8} {'':>5}"
    )
    lines = [head, units, "-" * len(head)]
    for r in rows:
        at_w = at_a = ""
        if where:
            at_w = f" {_metres(r.get('max_displacement_position'), length)}"
            at_a = f" {_metres(r.get('max_acceleration_position'), length)}"
        tw = f" {1e3 * r['max_twist']:9.4f}" if twist and "max_twist" in r else (f" {'':>9}" if twist else "")
        if forces:
            tw += (f" {1e-3 * r['max_bending_moment']:10.1f} {1e-3 * r['min_bending_moment']:10.1f} "
                   f"{1e-3 * r['max_shear_force']:9.1f}" if "max_bending_moment" in r else f" {'':>31}")
        lines.append(
            f"{r['train']:<16} {r['speed_kmh']:9.2f} {1e3 * r['max_displacement']:10.4f}{at_w} "
            f"{r['max_acceleration']:10.4f}{at_a}{tw} {r['min_contact_force_ratio']:8.4f} "
            f"{r['max_contact_force_ratio']:8.4f} {int(r['min_contact_force_axle']):5d}"
        )
    g = result.governing()
    lines.append("-" * len(head))
    at = f" at x = {_metres(g.get('max_acceleration_position'), length).strip()} m" if where else ""
    lines.append(
        f"model {result.model}: largest acceleration {g['max_acceleration']:.4f} m/s2{at} "
        f"({g['train']} at {g['speed_kmh']:g} km/h); limit {ACCELERATION_LIMIT} m/s2 (ballasted track)"
    )
    gd = result.governing("max_displacement")
    at = f" at x = {_metres(gd.get('max_displacement_position'), length).strip()} m" if where else ""
    lines.append(
        f"largest displacement {1e3 * gd['max_displacement']:.4f} mm{at} ({gd['train']} at {gd['speed_kmh']:g} km/h)"
    )
    if forces:
        gm = result.governing("max_bending_moment")
        lines.append(f"largest bending moment {1e-3 * gm['max_bending_moment']:.1f} kN m (sagging; "
                     f"{gm['train']} at {gm['speed_kmh']:g} km/h)")
    if twist:
        gt = result.governing("max_twist")
        lines.append(f"largest deck twist {1e3 * gt['max_twist']:.4f} mm over 3 m ({gt['train']} at "
                     f"{gt['speed_kmh']:g} km/h)")
    return "\n".join(lines)


def _metres(fraction, length) -> str:
    """A position given as a fraction of ``length`` [m], in m, 8 characters wide."""
    return f"{'':>8}" if fraction is None else f"{float(fraction) * float(length):8.3f}"


def _parse_axles(text):
    from ..errors import InputError

    if text is None:
        return None
    try:
        axles = [int(a) for a in text.replace(" ", "").split(",") if a]
    except ValueError:
        raise InputError("--axles", f"expected axle numbers like 1,24,48, got {text!r}") from None
    if not axles or min(axles) < 1:
        raise InputError("--axles", f"axle numbers start at 1, got {text!r}")
    return axles


def _check_options(args):
    """Options that only act with another one: refused alone rather than ignored."""
    from ..errors import InputError

    passage = args.history or args.plot_contact
    for opt, value in (("--speed", args.speed), ("--train", args.train)):
        if value is not None and not passage:
            raise InputError(opt, "only used with --history or --plot-contact (the passage to write)")
    if args.axles is not None and not args.plot_contact:
        raise InputError("--axles", "only used with --plot-contact (the axles to draw)")


def _check_outputs(args):
    """Every output path is writable before anything is computed."""
    from ..io.paths import PLOT_FORMATS, output_file

    if args.history:
        output_file(args.history, "--history")
    if args.plot:
        output_file(args.plot, "--plot", formats=PLOT_FORMATS)
    if args.plot_contact:
        output_file(args.plot_contact, "--plot-contact", formats=PLOT_FORMATS)


def _choose_passage(args, case, notes):
    """Train and speed [km/h] of --history / --plot-contact (validated before any computing)."""
    from .. import plausibility
    from ..errors import InputError
    from ..models import get_model

    opt = "--history" if args.history else "--plot-contact"
    if not get_model(case.model).histories:
        raise InputError(
            opt, f"model {case.model!r} gives envelope estimates only, no time history"
        )
    if args.speed is not None:
        if not math.isfinite(args.speed) or args.speed <= 0:
            raise InputError("--speed", f"must be a positive speed in km/h, got {args.speed!r}")
        kmh = float(args.speed)
        plausibility.check_speeds_kmh([kmh], notes, "--speed")
    elif case.speeds_kmh.size == 1:
        kmh = float(case.speeds_kmh[0])
    else:
        raise InputError(
            "--speed",
            f"the case has {case.speeds_kmh.size} speeds: choose the one of {opt} with --speed KMH",
        )
    trains = case.trains
    if args.train is not None:
        match = [t for t in trains if t.name.lower() == args.train.strip().lower()]
        if not match:
            names = ", ".join(case.train_names)
            raise InputError("--train", f"no train {args.train!r} in the case ({names})")
        train = match[0]
    else:
        train = trains[0]
        if len(trains) > 1:
            notes.append(f"{opt} of the first train, {train.name} (choose with --train)")
    return train, kmh


def _writing(option, path, write):
    """Call ``write()``; an unwritable ``path`` (or a format matplotlib does not know) is bad input."""
    from ..errors import InputError

    try:
        write()
    except InputError:
        raise
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or exc
        raise InputError(option, f"cannot write {path!r}: {reason}") from None


def execute(args) -> int:
    from ..analysis.passage import passage
    from ..analysis.sweep import case_notes, run_case
    from ..errors import InputError
    from ..io.case import load_case
    from ..models import get_model

    # options, output paths, the case and the cost are checked before anything is computed
    _check_options(args)
    lim = limits(args)
    axles = _parse_axles(args.axles)
    _check_outputs(args)
    case = load_case(args.case, command="run")
    notes = []
    if args.plot_contact and not get_model(case.model).contact_forces:
        raise InputError("--plot-contact", f"model {case.model!r} has no contact forces (F = P)")
    if case.second is not None and (args.history or args.plot_contact):
        raise InputError("--history" if args.history else "--plot-contact",
                         "not available with [train.second] (two trains give rows of maxima only)")
    chosen = _choose_passage(args, case, notes) if (args.history or args.plot_contact) else None
    if axles is not None and max(axles) > chosen[0].n_axles:
        raise InputError("--axles", f"the train has {chosen[0].n_axles} axles, got {max(axles)}")
    notes += case_notes(case, history=chosen is not None)
    _check_cost(case, chosen, lim)

    result = run_case(case, progress=not args.quiet, **lim)  # a bar only when stderr is a terminal
    if chosen is not None:
        train, kmh = chosen
        one = passage(case.bridge, train, kmh / 3.6, case.model, case.options, **lim)
        if args.history:
            _writing("--history", args.history, lambda: one.to_csv(args.history))
        if args.plot_contact:
            if axles is not None and max(axles) > one.axle_loads.size:
                raise InputError(
                    "--axles", f"the train has {one.axle_loads.size} axles, got {max(axles)}"
                )
            from ..plotting.contact import save_contact_forces

            _writing(
                "--plot-contact", args.plot_contact,
                lambda: save_contact_forces(one, args.plot_contact, axles=axles),
            )
    if args.plot:
        _writing("--plot", args.plot, lambda: result.save_plot(args.plot, limit=ACCELERATION_LIMIT))
    if not args.quiet:  # notes last, so that an error is always a single line
        for n in notes:
            print(f"trainbridge: note: {n}", file=sys.stderr)
    try:
        if args.json:
            json.dump(result.to_dict(), sys.stdout)
            sys.stdout.write("\n")
        else:
            print(_format_table(result, getattr(case.bridge, "length", None)))
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. piped into `head`: not an error of the analysis
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0


def _check_cost(case, chosen, lim):
    """The sweep and the chosen passage together within the limits (analysis.cost)."""
    from ..analysis.cost import estimate, require

    field = "speeds.step" if "step" in case.raw.get("speeds", {}) else "speeds.values"
    cost = estimate(case.bridge, case.trains, case.speeds, case.model, case.options,
                    speeds_field=field, second=getattr(case, "second", None))
    if chosen is not None:
        train, kmh = chosen
        cost = cost + estimate(case.bridge, [train], [kmh / 3.6], case.model, case.options,
                               history=True, speeds_field="--speed")
    require(cost, **lim)
