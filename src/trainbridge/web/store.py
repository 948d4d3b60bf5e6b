"""Finished runs of the web app in an SQLite file in the user's data folder.

Folder: ``$TRAINBRIDGE_DATA_DIR`` if set (tests point it at a temporary folder),
else ``$XDG_DATA_HOME/trainbridge``, else ``~/.local/share/trainbridge``. It holds
``web.sqlite`` and ``uploads/<id>/`` (the files uploaded with each case, kept so a
stored run can be reopened and its histories recomputed).

Schema (``PRAGMA user_version = 2``)::

    runs(id PRIMARY KEY, kind "run" | "check", status "done" | "failed", title,
         created, finished, elapsed [s], case_toml, upload_id, result JSON,
         report_html, error JSON, details JSON)

``details`` (version 2) holds what a check used beside its ``check --json`` result
(the damping's source, the governing reading point); a version-1 file gains the
column when opened.
"""

from __future__ import annotations

import contextlib
import json
import os
import sqlite3
import threading
import time
from pathlib import Path

SCHEMA_VERSION = 2
DATA_DIR_ENV = "TRAINBRIDGE_DATA_DIR"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS runs (
    id TEXT PRIMARY KEY, kind TEXT NOT NULL, status TEXT NOT NULL, title TEXT NOT NULL,
    created REAL NOT NULL, finished REAL NOT NULL, elapsed REAL NOT NULL,
    case_toml TEXT NOT NULL, upload_id TEXT, result TEXT, report_html TEXT, error TEXT,
    details TEXT);
"""


def data_dir() -> Path:
    """The user's trainbridge data folder (see the module docstring); created if missing."""
    if os.environ.get(DATA_DIR_ENV):
        d = Path(os.environ[DATA_DIR_ENV])
    else:
        base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
        d = Path(base) / "trainbridge"
    d.mkdir(parents=True, exist_ok=True)
    return d


class RunStore:
    """Thread-safe store of finished runs (one connection per call, WAL mode)."""

    def __init__(self, path=None):
        self.path = Path(path) if path is not None else data_dir() / "web.sqlite"
        self._lock = threading.Lock()
        with self._connect() as db:
            db.execute("PRAGMA journal_mode = WAL")
            db.executescript(_SCHEMA)
            columns = [r[1] for r in db.execute("PRAGMA table_info(runs)")]
            if "details" not in columns:  # a version-1 file
                db.execute("ALTER TABLE runs ADD COLUMN details TEXT")
            db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")

    @contextlib.contextmanager
    def _connect(self):
        db = sqlite3.connect(self.path, timeout=30)
        db.row_factory = sqlite3.Row
        try:
            with db:  # commit, or roll back on an error
                yield db
        finally:
            db.close()

    def save(self, run: dict) -> None:
        """Store a finished run (a dict with the columns of ``runs``; JSON fields as objects)."""
        row = dict(run)
        for k in ("result", "error", "details"):
            row[k] = None if row.get(k) is None else json.dumps(row[k])
        row.setdefault("report_html", None)
        row.setdefault("upload_id", None)
        row.setdefault("finished", time.time())
        cols = ("id", "kind", "status", "title", "created", "finished", "elapsed",
                "case_toml", "upload_id", "result", "report_html", "error", "details")
        with self._lock, self._connect() as db:
            db.execute(
                f"INSERT OR REPLACE INTO runs ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})",
                [row.get(c) for c in cols],
            )

    def list(self, limit: int = 200) -> list[dict]:
        """The latest runs, newest first, without their results."""
        with self._connect() as db:
            rows = db.execute(
                "SELECT id, kind, status, title, created, finished, elapsed FROM runs "
                "ORDER BY finished DESC LIMIT ?",
                (int(limit),),
            ).fetchall()
        return [dict(r) for r in rows]

    def get(self, run_id: str) -> dict | None:
        """One stored run with its case, result, report and error, or ``None``."""
        with self._connect() as db:
            r = db.execute("SELECT * FROM runs WHERE id = ?", (run_id,)).fetchone()
        if r is None:
            return None
        out = dict(r)
        for k in ("result", "error", "details"):
            out[k] = None if out[k] is None else json.loads(out[k])
        return out

    def delete(self, run_id: str) -> bool:
        """Remove a stored run; ``True`` if it existed."""
        with self._lock, self._connect() as db:
            return db.execute("DELETE FROM runs WHERE id = ?", (run_id,)).rowcount > 0
