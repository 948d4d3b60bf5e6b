"""Embedded SQLite store of study results: one row per case, written as it finishes.

Schema (``PRAGMA user_version = 1``)::

    studies(name PRIMARY KEY, kind, definition JSON, created)
    study_cases(study, key, position)        -- which cases make up a study, in grid order
    cases(key PRIMARY KEY, kind, params JSON, results JSON, elapsed, finished, worker)
    failures(key, study, error, time)        -- cases that raised; retried on the next run

A case's ``key`` is the hash of its kind and parameters (:func:`case_key`), so
a case is stored at most once (``INSERT OR IGNORE`` on the primary key) and
studies sharing a database share their common cases. The database runs in WAL
mode with ``synchronous = NORMAL``: every committed case survives a killed
process (not necessarily a power cut). Only the coordinating process writes;
workers return results to it.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import sqlite3
import time
from pathlib import Path

from ..errors import InputError

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS studies (
    name TEXT PRIMARY KEY, kind TEXT NOT NULL, definition TEXT NOT NULL, created REAL NOT NULL);
CREATE TABLE IF NOT EXISTS study_cases (
    study TEXT NOT NULL, key TEXT NOT NULL, position INTEGER NOT NULL,
    PRIMARY KEY (study, key));
CREATE TABLE IF NOT EXISTS cases (
    key TEXT PRIMARY KEY, kind TEXT NOT NULL, params TEXT NOT NULL, results TEXT NOT NULL,
    elapsed REAL, finished REAL NOT NULL, worker TEXT);
CREATE TABLE IF NOT EXISTS failures (
    key TEXT NOT NULL, study TEXT, error TEXT NOT NULL, time REAL NOT NULL);
"""


_COLUMNS = {
    "studies": ("name", "kind", "definition", "created"),
    "study_cases": ("study", "key", "position"),
    "cases": ("key", "kind", "params", "results", "elapsed", "finished", "worker"),
    "failures": ("key", "study", "error", "time"),
}
"""The columns of each table, in order (as :data:`_SCHEMA` creates them)."""


def _canonical(value):
    """Numbers as floats (so ``1`` and ``1.0`` hash alike), containers recursively."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        x = float(value)
        if not math.isfinite(x):
            raise InputError("study.parameters", f"non-finite value {value!r}")
        return x
    if isinstance(value, dict):
        return {str(k): _canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    try:  # numpy scalars
        return _canonical(value.item())
    except AttributeError:
        raise InputError("study.parameters", f"unsupported value {value!r}") from None


def case_key(kind: str, params: dict) -> str:
    """Unique key of a case: SHA-256 of its kind and canonical parameters (32 hex digits)."""
    text = json.dumps([kind, _canonical(params)], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _json_default(o):
    try:
        return o.item()
    except AttributeError:
        raise TypeError(f"not JSON serializable: {o!r}") from None


def dumps(obj) -> str:
    """JSON text of parameters or results (NaN kept as ``NaN``)."""
    return json.dumps(obj, sort_keys=True, default=_json_default)


class Store:
    """An SQLite results store (a file path, or ``":memory:"``).

    Parameters
    ----------
    path : str or Path
        Database file; created with its tables if missing.
    """

    def __init__(self, path):
        self.path = str(path)
        if self.path != ":memory:":
            parent = Path(self.path).parent
            if not parent.exists():
                raise InputError("db", f"directory {str(parent)!r} does not exist")
        try:
            self._con = sqlite3.connect(self.path, timeout=60.0)
            self._con.execute("PRAGMA journal_mode=WAL")
            self._con.execute("PRAGMA synchronous=NORMAL")
            version = self._con.execute("PRAGMA user_version").fetchone()[0]
            if version not in (0, SCHEMA_VERSION):
                raise InputError("db", f"unsupported store version {version} in {self.path!r}")
            with self._con:
                self._con.executescript(_SCHEMA)
                self._check_columns()
                self._con.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
        except sqlite3.DatabaseError as exc:
            raise InputError(
                "db", f"{self.path!r} is not a usable SQLite database ({exc})"
            ) from None

    def _check_columns(self) -> None:
        """Refuse a database whose tables of our names have other columns (another program's)."""
        for table, columns in _COLUMNS.items():
            have = [row[1] for row in self._con.execute(f"PRAGMA table_info({table})")]
            if have != list(columns):
                raise InputError("db", f"{self.path!r} is not a trainbridge study store: its table "
                                       f"{table!r} has the columns {', '.join(have)} (expected "
                                       f"{', '.join(columns)}); give another file")

    # -- context manager -------------------------------------------------------
    def close(self) -> None:
        """Close the connection."""
        self._con.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- writing ---------------------------------------------------------------
    def register_study(
        self, name: str, kind: str, definition: dict, cases, *, replace: bool = False
    ) -> None:
        """Record a study and the keys of its cases.

        Registering the same cases again (a resumed run) only updates the
        stored definition. A study already stored under ``name`` with another
        kind or another list of cases (an edited grid) is refused, naming
        ``study.name`` and what changed, unless ``replace``: then it gets the
        new list of cases, and results of cases no longer in it stay in ``cases``.
        """
        keys = [key for key, _ in cases]
        row = self._con.execute("SELECT kind FROM studies WHERE name = ?", (name,)).fetchone()
        if row is not None and not replace:
            change = self._change(name, row[0], kind, keys)
            if change:
                raise InputError(
                    "study.name",
                    f"a study {name!r} with {change} is already in {self.path!r}: give the "
                    "study another name, or replace the stored definition on purpose "
                    "(--replace; stored results are kept)",
                )
        with self._con:
            self._con.execute(
                "INSERT OR REPLACE INTO studies(name, kind, definition, created) VALUES (?,?,?,?)",
                (name, kind, dumps(definition), time.time()),
            )
            self._con.execute("DELETE FROM study_cases WHERE study = ?", (name,))
            self._con.executemany(
                "INSERT OR IGNORE INTO study_cases(study, key, position) VALUES (?,?,?)",
                [(name, key, i) for i, key in enumerate(keys)],
            )

    def _change(self, name: str, old_kind: str, kind: str, keys: list) -> str:
        """What differs between the stored study ``name`` and ``kind, keys`` ("" if nothing)."""
        if old_kind != kind:
            return f"kind {old_kind!r} (now {kind!r})"
        old = [
            r[0]
            for r in self._con.execute(
                "SELECT key FROM study_cases WHERE study = ? ORDER BY position", (name,)
            )
        ]
        if old == keys:
            return ""
        added = len(set(keys) - set(old))
        removed = len(set(old) - set(keys))
        if not added and not removed:
            return f"the same {len(old)} cases in another order"
        return (
            f"another grid ({len(old)} cases stored; the new grid has {len(keys)}: "
            f"{added} added, {removed} removed)"
        )

    def add_results(self, kind: str, rows, *, study: str | None = None) -> int:
        """Store finished cases in one transaction; returns how many were new.

        ``rows``: iterable of ``(key, params, results, elapsed, error)``; a row
        with ``error`` set goes to ``failures`` instead.
        """
        new = 0
        now = time.time()
        worker = (
            f"{os.uname().nodename}:{os.getpid()}" if hasattr(os, "uname") else str(os.getpid())
        )
        with self._con:
            for key, params, results, elapsed, error in rows:
                if error is not None:
                    self._con.execute(
                        "INSERT INTO failures(key, study, error, time) VALUES (?,?,?,?)",
                        (key, study, str(error), now),
                    )
                    continue
                cur = self._con.execute(
                    "INSERT OR IGNORE INTO cases(key, kind, params, results, elapsed, finished, worker)"
                    " VALUES (?,?,?,?,?,?,?)",
                    (key, kind, dumps(params), dumps(results), elapsed, now, worker),
                )
                new += cur.rowcount
                self._con.execute("DELETE FROM failures WHERE key = ?", (key,))
        return new

    # -- reading ---------------------------------------------------------------
    def done_keys(self, keys=None) -> set[str]:
        """Keys of stored cases (restricted to ``keys`` if given)."""
        if keys is None:
            return {r[0] for r in self._con.execute("SELECT key FROM cases")}
        keys = list(keys)
        out = set()
        for i in range(0, len(keys), 500):
            part = keys[i : i + 500]
            q = f"SELECT key FROM cases WHERE key IN ({','.join('?' * len(part))})"
            out.update(r[0] for r in self._con.execute(q, part))
        return out

    def count(self) -> int:
        """Number of stored cases."""
        return self._con.execute("SELECT COUNT(*) FROM cases").fetchone()[0]

    def studies(self) -> list[dict]:
        """Every study with its case counts: ``name, kind, cases, done, failed``."""
        out = []
        for name, kind in self._con.execute("SELECT name, kind FROM studies ORDER BY created"):
            total = self._con.execute(
                "SELECT COUNT(*) FROM study_cases WHERE study = ?", (name,)
            ).fetchone()[0]
            done = self._con.execute(
                "SELECT COUNT(*) FROM study_cases s JOIN cases c ON s.key = c.key WHERE s.study = ?",
                (name,),
            ).fetchone()[0]
            failed = self._con.execute(
                "SELECT COUNT(DISTINCT f.key) FROM failures f JOIN study_cases s ON f.key = s.key "
                "WHERE s.study = ? AND f.key NOT IN (SELECT key FROM cases)",
                (name,),
            ).fetchone()[0]
            out.append({"name": name, "kind": kind, "cases": total, "done": done, "failed": failed})
        return out

    def failures(self, study: str | None = None) -> list[dict]:
        """Failed cases not stored since: ``key, study, error, time``."""
        q = "SELECT key, study, error, time FROM failures WHERE key NOT IN (SELECT key FROM cases)"
        args = ()
        if study is not None:
            q += " AND study = ?"
            args = (study,)
        return [dict(zip(("key", "study", "error", "time"), r)) for r in self._con.execute(q, args)]

    def records(self, study: str | None = None) -> list[dict]:
        """Stored cases as dicts ``{key, kind, params, results, elapsed, finished, worker}``,
        in grid order for a study, else in order of completion."""
        if study is None:
            q = (
                "SELECT key, kind, params, results, elapsed, finished, worker FROM cases "
                "ORDER BY finished, rowid"
            )
            rows = self._con.execute(q)
        else:
            if not self._con.execute("SELECT 1 FROM studies WHERE name = ?", (study,)).fetchone():
                raise InputError("study", f"no study named {study!r} in {self.path!r}")
            q = (
                "SELECT c.key, c.kind, c.params, c.results, c.elapsed, c.finished, c.worker "
                "FROM study_cases s JOIN cases c ON s.key = c.key WHERE s.study = ? ORDER BY s.position"
            )
            rows = self._con.execute(q, (study,))
        out = []
        for key, kind, params, results, elapsed, finished, worker in rows:
            out.append(
                {
                    "key": key,
                    "kind": kind,
                    "params": json.loads(params),
                    "results": json.loads(results),
                    "elapsed": elapsed,
                    "finished": finished,
                    "worker": worker,
                }
            )
        return out

    def results(self, keys) -> dict[str, dict]:
        """``{key: results}`` for the stored cases among ``keys``."""
        keys = list(keys)
        out = {}
        for i in range(0, len(keys), 500):
            part = keys[i : i + 500]
            q = f"SELECT key, results FROM cases WHERE key IN ({','.join('?' * len(part))})"
            out.update((k, json.loads(r)) for k, r in self._con.execute(q, part))
        return out

    # -- export ----------------------------------------------------------------
    def table(self, study: str | None = None) -> tuple[list[str], list[list]]:
        """Flat table: ``key``, parameter columns, result columns (prefixed on name clashes)."""
        recs = self.records(study)
        pcols, rcols = [], []
        for r in recs:
            for k in r["params"]:
                if k not in pcols:
                    pcols.append(k)
            for k in r["results"]:
                if k not in rcols:
                    rcols.append(k)
        rnames = [f"result.{k}" if k in pcols else k for k in rcols]
        header = ["key", "kind"] + pcols + rnames + ["elapsed_s"]
        body = []
        for r in recs:
            row = [r["key"], r["kind"]]
            row += [_cell(r["params"].get(k)) for k in pcols]
            row += [_cell(r["results"].get(k)) for k in rcols]
            row.append(r["elapsed"])
            body.append(row)
        return header, body

    def export_csv(self, path, study: str | None = None) -> int:
        """Write the flat table to ``path`` (CSV); returns the number of rows.

        The path is checked (:func:`trainbridge.io.paths.output_file`) before the
        table is built; an error while writing is an InputError naming ``csv``.
        """
        from .paths import output_file

        output_file(path, "csv")
        header, body = self.table(study)
        try:
            with open(path, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(header)
                w.writerows(body)
        except OSError as exc:
            raise InputError("csv", f"cannot write {str(path)!r}: {exc.strerror}") from None
        return len(body)

    def to_dataframe(self, study: str | None = None):
        """The flat table as a pandas DataFrame (pandas imported here)."""
        import pandas as pd

        header, body = self.table(study)
        return pd.DataFrame(body, columns=header)


def _cell(v):
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return v
