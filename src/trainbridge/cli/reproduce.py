"""``trainbridge reproduce [IDS... | all] --out DIR``: regenerate the paper's figures and tables.

Writes ``<id>.png`` and ``<id>.csv`` for each of fig1, fig2, fig5, fig6, fig7,
fig8, fig9, fig10, fig11 and table2 (default: all, into ``figures/``), printing
one progress line per figure on stderr; figures run two at a time in two
processes (``--jobs``). The parametric cases are kept in
``DIR/reproduce.sqlite`` (or ``--db``): a second run, or a run after an
interruption, reuses every case already computed.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path


def add_arguments(parser) -> None:
    """Positional ids and options."""
    parser.add_argument(
        "ids",
        nargs="*",
        default=["all"],
        metavar="ID",
        help="figure/table ids (fig1 fig2 fig5 fig6 fig7 fig8 fig9 fig10 fig11 "
        "table2) or 'all' (default)",
    )
    parser.add_argument("--out", default="figures", help="output directory (default: figures)")
    parser.add_argument(
        "--db",
        default=None,
        help="SQLite store of the computed cases (default: OUT/reproduce.sqlite)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local worker processes for the dimensional studies (default: CPU count)",
    )
    parser.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="figures computed at once, one process each (default: 2, at most the CPU count)",
    )
    parser.add_argument(
        "--no-progress",
        dest="progress",
        action="store_false",
        help="no progress bars within a figure",
    )


def execute(args) -> int:
    """Run the reproduction, one progress line per figure."""
    from ..errors import InputError
    from ..io.paths import output_dir, output_file
    from ..paper import reproduce, resolve_ids

    ids = resolve_ids(args.ids)
    if args.workers is not None and args.workers < 1:
        raise InputError("workers", f"must be at least 1, got {args.workers}")
    if args.jobs is not None and args.jobs < 1:
        raise InputError("jobs", f"must be at least 1, got {args.jobs}")
    output_dir(args.out, "out")
    if args.db is not None and Path(args.db).absolute().parent != Path(args.out).absolute():
        output_file(args.db, "db")  # (a store inside OUT is checked once OUT exists)

    t0 = time.perf_counter()
    results = reproduce(
        ids, args.out, db=args.db, workers=args.workers, progress=args.progress, report=_report,
        jobs=args.jobs,
    )
    wall = time.perf_counter() - t0
    print(f"{len(results)} figure(s) written to {args.out} in {wall:.1f} s", file=sys.stderr)
    return 0


def _report(i, n, fid, res, seconds):
    """One progress line per figure on stderr (module level: called in the figures' processes)."""
    if res is None:
        print(f"[{i}/{n}] {fid} ...", file=sys.stderr, flush=True)
    else:
        names = ", ".join(p.name for p in res.paths)
        print(f"[{i}/{n}] {fid} done in {seconds:.1f} s: {names}; {res.summary}", file=sys.stderr, flush=True)
