"""``trainbridge fatigue CASE.toml [--json] [--report FILE.html]``: fatigue of the bending stress.

The case needs ``[bridge]`` (a simply supported or continuous deck, with ``damping``),
``[fatigue]`` (``traffic``, ``design_life_years``, ``section_modulus`` [m3] at the reading
point ``[output] position``, ``detail_category`` [N/mm2] of EN 1993-1-9) and optionally
``[train] model`` (default ``moving-loads``). The trains and their speeds come from
``traffic``; ``[speeds]`` and a train name in ``[train]`` are refused. See
docs/forces-and-fatigue.md.

``--json`` prints one object: ``damage`` (over the design life), ``damage_per_year``,
``equivalent_stress_range`` [N/mm2 at 2e6 cycles], ``governing_train``, ``trains`` (one
object per traffic entry) and ``lambda_method`` (the static comparison).
"""

from __future__ import annotations

import json
import sys


def add_arguments(parser) -> None:
    """Arguments of ``trainbridge fatigue``."""
    parser.add_argument("case", metavar="CASE.toml", help="case file with [bridge] and [fatigue] tables")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    parser.add_argument("--report", metavar="FILE.html", help="write a self-contained HTML report")


def load_fatigue_case(path):
    """``(case, spec, model)`` of a fatigue case file: the deck and options, the ``[fatigue]``
    table and the model of ``[train] model`` (default ``moving-loads``)."""
    from pathlib import Path

    from ..analysis.fatigue import fatigue_spec_from_table
    from ..errors import InputError
    from ..inputfiles import read_toml
    from ..io import case as case_module
    from ..io.case import parse_case

    if "fatigue" in getattr(case_module, "COMMANDS", ()):  # the case reader knows [fatigue] itself
        case = case_module.load_case(path, command="fatigue")
        return case, case.fatigue, case.model
    p = Path(path)
    data = dict(read_toml(p, p.name))
    if "fatigue" not in data:
        raise InputError("fatigue", "a fatigue case needs a [fatigue] table (traffic, design_life_years, "
                         "section_modulus, detail_category)")
    spec = fatigue_spec_from_table(data.pop("fatigue"))
    for table, why in (("speeds", "the speeds come from fatigue.traffic"),
                       ("check", "it belongs to `trainbridge check`")):
        if table in data:
            raise InputError(table, f"[{table}] is not used by `trainbridge fatigue`: {why}")
    train = data.get("train")
    if train is not None:
        if not isinstance(train, dict):
            raise InputError("train", "[train] must be a table")
        for k in train:
            if k != "model":
                raise InputError(f"train.{k}", "a fatigue case takes only [train] model (the trains come "
                                 "from fatigue.traffic)")
    bridge = data.get("bridge")
    if isinstance(bridge, dict) and "damping" not in bridge:
        raise InputError("bridge.damping", "missing (the passages of a fatigue case need it)")
    if isinstance(data.get("output"), dict) and "positions" in data["output"]:
        raise InputError("output.positions", "a fatigue case reads one point: give [output] position")
    model = "moving-loads"
    if train is not None:
        from ..trains.resolve import canonical_model

        model = canonical_model(data.pop("train").get("model", "moving-loads"), "train.model")
    case = parse_case(data, p.parent, command="check", path=p)
    return case, spec, model


def execute(args) -> int:
    """Run the fatigue verification and print it."""
    from ..analysis.fatigue import fatigue

    if args.report:
        from ..io.paths import output_file

        output_file(args.report, "--report")
    case, spec, model = load_fatigue_case(args.case)
    result = fatigue(case.bridge, spec, model, case.options)
    if not args.json:
        for note in case.notes:
            print(f"trainbridge: note: {note}", file=sys.stderr)
    if args.report:
        from ..io.fatigue_report import write_fatigue_report

        write_fatigue_report(result, args.report)
    if args.json:
        sys.stdout.write(json.dumps(result.to_dict()) + "\n")
    else:
        sys.stdout.write(summary(result))
    return 0


def summary(result) -> str:
    """The readable summary of a :class:`~trainbridge.analysis.fatigue.FatigueResult`."""
    s = result.spec
    lam = result.lambda_method
    lines = [
        (f"Fatigue of the bending stress at x = {result.position_m:.3f} m ({result.model}), "
         f"W = {s.section_modulus:g} m3, detail category {s.detail_category:g} N/mm2 (EN 1993-1-9)"),
        f"{'train':<10} {'km/h':>6} {'per day':>8} {'max range [N/mm2]':>18} {'damage/passage':>15}",
    ]
    for t in result.trains:
        lines.append(f"{t.name:<10} {t.speed_kmh:>6.0f} {t.per_day:>8g} {t.max_stress_range:>18.3f} "
                     f"{t.damage_per_passage:>15.4e}")
    lines += [
        (f"damage per year {result.damage_per_year:.4e}; over {s.design_life_years:g} years "
         f"{result.damage:.4e} ({'OK' if result.damage <= 1.0 else 'EXCEEDS 1'})"),
        (f"equivalent stress range at 2e6 cycles {result.equivalent_stress_range:.3f} N/mm2; "
         f"governing train {result.governing_train}"),
        (f"static route (crawl x Annex D factor): damage {lam['damage']:.4e}, "
         f"equivalent range {lam['equivalent_stress_range']:.3f} N/mm2"),
    ]
    return "\n".join(lines) + "\n"
