"""``trainbridge check CASE.toml [--json] [--report FILE.html]``: Eurocode dynamic check.

The case needs ``[bridge]`` (any type; ``damping`` may be omitted: then EN 1991-2 Table 6.6
+ Delta zeta) and ``[check]`` with ``line_speed_kmh``, ``deck`` and ``track``; optional
``trains`` (real trains), ``positions`` (fractions of the bridge length), ``comfort``,
``comfort_level``, ``comfort_deflection_ratio``. The check runs the ten HSLM-A trains
(travelling loads), or HSLM-B for a simply supported span below 7 m (``[train]
hslm_b_forces``, ``hslm_b_spacing``), from 40 m/s to 1.2 x line speed; ``[speeds]`` is not
used (the report says so). ``[track] load_distribution = "sleepers"`` is applied.

``--json`` prints exactly the object of docs/results.md on stdout; without it, a readable
summary. Exit status 0 whether the deck passes or not (the verdict is in the output);
2 on bad input, with one line on stderr.
"""

from __future__ import annotations

import json
import sys


def add_arguments(parser) -> None:
    """Arguments of ``trainbridge check``."""
    parser.add_argument("case", metavar="CASE.toml", help="case file with [bridge] and [check] tables")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    parser.add_argument("--report", metavar="FILE.html", help="write a self-contained HTML report")
    parser.add_argument(
        "--speed-step", type=float, default=1.0, metavar="KMH",
        help="speed increment of the sweep [km/h] (default 1)",
    )
    parser.add_argument(
        "--maintenance", choices=("careful", "standard"), default="careful",
        help="track maintenance: careful -> Phi2 (default), standard -> Phi3 (EN 1991-2 6.4.5.2)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    from .run import add_limit_arguments

    add_limit_arguments(parser)


def execute(args) -> int:
    """Run the check and print it."""
    from ..analysis.check import check
    from ..errors import InputError
    from ..io.case import load_case
    from .run import limits

    if not (args.speed_step > 0.0 and args.speed_step < float("inf")):
        raise InputError("--speed-step", f"must be a positive number of km/h, got {args.speed_step!r}")
    lim = limits(args)
    if args.report:
        from ..io.paths import output_file

        output_file(args.report, "--report")
    case = load_case(args.case, command="check")
    # the check estimates its own job (trains, speeds, modes, reading points) before it runs
    result = check(case, maintenance=args.maintenance, speed_step_kmh=args.speed_step,
                   progress=not (args.quiet or args.json), history=bool(args.report), **lim)
    if not args.json:
        for note in case.notes:
            print(f"trainbridge: note: {note}", file=sys.stderr)
    if args.report:
        result.write_report(args.report)
    if args.json:
        sys.stdout.write(json.dumps(result.to_dict()) + "\n")
    else:
        sys.stdout.write(summary(result))
    return 0


def summary(result) -> str:
    """Readable text summary of a CheckResult."""
    info = result.info
    lines = [
        "Eurocode dynamic check (EN 1991-2, EN 1990 A2)",
        f"  span {info['span']:g} m, n0 {info['first_frequency']:.4g} Hz, {info['deck']}, {info['track']} track",
        f"  damping {100 * result.damping:.4g} % ({result.damping_source})",
        f"  L_phi {info.get('l_phi', info['span']):.4g} m ({info.get('l_phi_source', '')}); "
        f"read at x = {', '.join(f'{x:.4g}' for x in info.get('positions', [info['position']]))} m",
        f"  trains: {', '.join(result.trains)}",
        f"  modes {result.modes}: "
        f"{result.modes_source or 'frequencies up to ' + format(info['frequency_cutoff'], '.4g') + ' Hz'}",
        (
            f"  speeds {info['speed_range_kmh'][0]:.6g}-{info['speed_range_kmh'][1]:.6g} km/h "
            f"(design speed 1.2 x {info['line_speed_kmh']:.6g} km/h), {info['n_passages']} passages"
        ),
        (
            f"  max acceleration {result.max_acceleration:.4g} m/s2 by {result.governing_train} "
            f"at {result.governing_speed_kmh:.6g} km/h (limit {result.acceleration_limit:g} m/s2)"
        ),
        f"  phi'_dyn {result.phi_dyn:.4g}",
        "",
        f"  {'check':24s} {'value':>10s} {'limit':>10s}  verdict  clause",
    ]
    for c in result.checks:
        lines.append(
            f"  {c.name:24s} {c.value:10.4g} {c.limit:10.4g}  {'pass' if c.passed else 'FAIL':7s}  {c.clause}"
        )
    for kind, le in (info.get("load_effects") or {}).items():
        if isinstance(le, dict):  # [output] forces: bending moments (EN 1991-2 6.4.6.5)
            lines.append(
                f"  {kind} moment: phi'_dyn {le['phi_dyn']:.4g} ({le['governing_train']} at "
                f"{le['governing_speed_kmh']:.6g} km/h); design {le['design'] / 1e3:.6g} kN m "
                f"= max(Phi x LM71 {le['lm71_design'] / 1e3:.6g}, (1 + phi'_dyn + phi''/2) x train "
                f"{le['dynamic_design'] / 1e3:.6g}): {le['governs']} governs")
    for name, clause, why in info.get("not_applicable", []):
        lines.append(f"  {name:24s} {'':>10s} {'':>10s}  n/a      {clause}: {why}")
    if info.get("ignored_tables"):
        lines.append(f"  note: {', '.join(info['ignored_tables'])} of the case not used by the check")
    lines += ["", f"  verdict: {'PASS' if result.passed else 'FAIL'}", ""]
    return "\n".join(lines)
