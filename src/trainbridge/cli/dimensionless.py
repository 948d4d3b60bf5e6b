"""``trainbridge dimensionless``: minimum contact force of the dimensionless SIM.

Example::

    trainbridge dimensionless --ld 0.75 --eta 1.5 --mu 0.02 --json
    {"min_contact_force_ratio": 0.1368, "axle": 15, "alpha": 1.3333}

``--search W`` scans the dimensionless speed in ``alpha0 (1 -/+ W)`` for the
resonance peak; the output then also says which alpha was used and why.

Parameters outside the range where the model holds are refused in one line,
and so is a computation whose estimated work (time steps x DOFs x passages)
or memory exceeds ``--max-work`` / ``--max-memory``; all before any passage
runs. Integer options accept any integer-valued number (``--axles 1e5``) so
that the library, not the option parser, names the field.
"""

from __future__ import annotations

import json

from ..analysis.dimensionless.cost import DEFAULT_MAX_MEMORY, DEFAULT_MAX_WORK


def add_arguments(parser) -> None:
    """Options of the sub-command (names as in docs/results.md)."""
    parser.add_argument("--ld", type=float, required=True, help="span over axle spacing L/d, 0.1 to 50")
    parser.add_argument("--eta", type=float, required=True, help="frequency ratio n_t/n0, 0.01 to 20")
    parser.add_argument("--mu", type=float, required=True, help="mass ratio m_t/(m L), 0 to 1")
    parser.add_argument(
        "--mu1", type=float, default=4.0 / 3.0, help="vehicle mass ratio m_w/m_t, 0 to 10 (4/3)"
    )
    parser.add_argument("--zeta", type=float, default=0.01, help="bridge damping ratio (0.01)")
    parser.add_argument(
        "--zeta-t",
        dest="zeta_t",
        type=float,
        default=0.15,
        help="primary suspension damping ratio (0.15)",
    )
    parser.add_argument(
        "--axles", type=float, default=15, help="number of identical axles, 1 to 200 (15)"
    )
    parser.add_argument(
        "--axle", type=float, default=None, help="axle analysed, from 1 (default: the last)"
    )
    parser.add_argument(
        "--alpha",
        type=float,
        default=None,
        help="dimensionless speed V/(n0 L), up to 5 (default: first resonance d/L)",
    )
    parser.add_argument(
        "--search",
        type=float,
        default=None,
        metavar="W",
        help="search alpha in alpha0*(1-W .. 1+W) for the resonance peak",
    )
    parser.add_argument(
        "--search-target",
        dest="search_target",
        choices=("response", "contact"),
        default="response",
        help="peak of the bridge response (default) or lowest contact force",
    )
    parser.add_argument(
        "--steps-per-period",
        dest="steps_per_period",
        type=float,
        default=100,
        help="time steps per period of the fastest oscillator (100)",
    )
    parser.add_argument(
        "--max-work",
        dest="max_work",
        type=float,
        default=DEFAULT_MAX_WORK,
        help=f"largest time steps x DOFs x passages computed ({DEFAULT_MAX_WORK:.0e})",
    )
    parser.add_argument(
        "--max-memory",
        dest="max_memory",
        type=float,
        default=DEFAULT_MAX_MEMORY / 1e9,
        metavar="GB",
        help=f"largest memory of one passage's histories, GB ({DEFAULT_MAX_MEMORY / 1e9:g})",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def execute(args) -> int:
    """Compute and print the minimum normalized contact force."""
    from ..analysis.dimensionless import contact_minimum

    res = contact_minimum(
        args.eta,
        args.mu,
        args.mu1,
        args.ld,
        args.alpha,
        args.zeta,
        args.zeta_t,
        args.axles,
        args.axle,
        search=args.search,
        search_target=args.search_target,
        steps_per_period=args.steps_per_period,
        max_work=args.max_work,
        max_memory=args.max_memory * 1e9,
    )
    out = res.as_dict()
    if args.json:
        print(json.dumps(out))
    else:
        print(
            f"min F/P of axle {out['axle']}: {out['min_contact_force_ratio']:.6f} "
            f"at alpha = {out['alpha']:.6f}"
            + (
                f" (first resonance {res.resonance_alpha:.6f}; searched +/-{res.search:g}, "
                f"target {res.search_target})"
                if res.search is not None
                else ""
            )
        )
    return 0
