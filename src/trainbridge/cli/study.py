"""``trainbridge study``: run, resume, inspect and export parametric studies.

::

    trainbridge study run STUDY.toml --db results.sqlite [--scheduler ADDR] [--workers N]
                          [--replace] [--max-work N] [--max-memory GB]
    trainbridge study status --db results.sqlite [STUDY.toml] [--json]
    trainbridge study export --db results.sqlite --csv out.csv [--study NAME]

``run`` computes only the cases missing from the store, so running it again
after an interruption resumes the study; its local workers end with it, however
it ends. Every case is validated, its estimated cost held against the limits
(``--max-work``, ``--max-memory``, as in ``trainbridge run``), and the output
paths checked, before any work starts. Schema of STUDY.toml: docs/studies.md.
"""

from __future__ import annotations

import contextlib
import json
import signal
import sys


def add_arguments(parser) -> None:
    """Sub-commands ``run``, ``status``, ``export``."""
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    run = sub.add_parser("run", help="run (or resume) a study")
    run.add_argument("study", help="study TOML file")
    run.add_argument("--db", required=True, help="SQLite results store (created if missing)")
    run.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="address of an existing Dask distributed scheduler (needs the [cluster] extra: "
        "pip install 'trainbridge[cluster]')",
    )
    run.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local worker processes (default: CPU count; 1 = this process)",
    )
    run.add_argument(
        "--chunk-size",
        dest="chunk_size",
        type=int,
        default=None,
        help="cases per task (default: automatic)",
    )
    run.add_argument(
        "--replace",
        action="store_true",
        help="redefine a study stored under the same name with other cases (results are kept)",
    )
    run.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    run.add_argument("--json", action="store_true", help="print the run summary as JSON")
    run.add_argument(
        "--max-work", metavar="N", type=float,
        help="raise the limit of the estimated work of a case, in time steps x DOFs (default "
        "1e10 for passages, 2e7 for dimensionless cases; docs/limits.md)",
    )
    run.add_argument(
        "--max-memory", metavar="GB", type=float,
        help="raise the limit of the estimated memory of a case in GB (default 4 for passages, "
        "2 for dimensionless cases; docs/limits.md)",
    )

    st = sub.add_parser("status", help="cases stored per study")
    st.add_argument("study", nargs="?", default=None, help="study TOML file (optional)")
    st.add_argument("--db", required=True, help="SQLite results store")
    st.add_argument("--json", action="store_true", help="print JSON")

    ex = sub.add_parser("export", help="export stored cases to CSV")
    ex.add_argument("--db", required=True, help="SQLite results store")
    ex.add_argument("--csv", required=True, help="output CSV file")
    ex.add_argument("--study", default=None, help="only this study (by name)")


def _existing_db(path):
    import os

    from ..errors import InputError

    if not os.path.exists(path):
        raise InputError("db", f"{path!r} does not exist")
    if os.path.isdir(path):
        raise InputError("db", f"{path!r} is a folder, expected an SQLite file")


@contextlib.contextmanager
def _sigterm_interrupts():
    """SIGTERM stops the run as Ctrl-C does: workers ended, finished cases kept."""

    def stop(signum, frame):
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, stop)
    except ValueError:  # not the main thread: leave the default
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def execute(args) -> int:
    """Dispatch the action."""
    from ..analysis.study import load_study, run_study
    from ..analysis.study.workers import scheduler_address
    from ..errors import InputError
    from ..io.paths import output_file
    from ..io.store import Store
    from .run import limits

    if args.action == "run":
        if args.workers is not None and args.workers < 1:
            raise InputError("workers", f"must be at least 1, got {args.workers}")
        if args.chunk_size is not None and args.chunk_size < 1:
            raise InputError("chunk_size", f"must be at least 1, got {args.chunk_size}")
        lim = limits(args)
        output_file(args.db, "db")
        if args.scheduler is not None:
            scheduler_address(args.scheduler)
        study = load_study(args.study, **lim)
        with _sigterm_interrupts():
            res = run_study(
                study,
                args.db,
                workers=args.workers,
                scheduler=args.scheduler,
                chunk_size=args.chunk_size,
                progress=args.progress,
                replace=args.replace,
                **lim,
            )
        if args.json:
            print(json.dumps(res.to_dict()))
        else:
            print(
                f"study {res.name}: {res.total} cases, {res.already_done} already stored, "
                f"{res.computed} computed, {res.failed} failed in {res.elapsed:.1f} s "
                f"[{res.backend}]"
            )
        if res.failed:
            with Store(args.db) as s:
                for f in s.failures(res.name)[:5]:
                    print(f"  failed {f['key']}: {f['error']}", file=sys.stderr)
            return 1
        return 0

    _existing_db(args.db)
    if args.action == "status":
        with Store(args.db) as s:
            rows = s.studies()
            if args.study is not None:
                study = load_study(args.study)
                keys = [k for k, _ in study.keyed_cases()]
                done = len(s.done_keys(keys))
                rows = [
                    {
                        "name": study.name,
                        "kind": study.kind,
                        "cases": len(keys),
                        "done": done,
                        "failed": len({f["key"] for f in s.failures(study.name)}),
                    }
                ]
        if args.json:
            print(json.dumps(rows))
        else:
            for r in rows:
                print(
                    f"{r['name']} ({r['kind']}): {r['done']}/{r['cases']} cases stored, "
                    f"{r['failed']} failed, {r['cases'] - r['done']} to run"
                )
            if not rows:
                print("no study in this store")
        return 0

    if args.action == "export":
        output_file(args.csv, "csv")
        with Store(args.db) as s:
            n = s.export_csv(args.csv, args.study)
        print(f"{n} cases written to {args.csv}")
        return 0
    return 2  # pragma: no cover
