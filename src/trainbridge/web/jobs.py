"""Background jobs of the web app: runs and checks in worker threads, with progress and cancel.

A job is a function ``work(progress) -> dict`` where ``progress(done, total)`` is called
as passages finish (the library's progress callback). At most ``workers`` jobs run at
once (default 2, ``$TRAINBRIDGE_WEB_WORKERS``); the others wait in order. Cancelling a
queued job drops it; a running job stops at its next progress call, that is after the
chunk of speeds being computed (the sweeps report progress per chunk of up to 32-64
speeds), so a cancel takes effect within one chunk of work.

States: ``queued`` -> ``running`` -> ``done`` | ``failed`` | ``cancelled``.
A failed job keeps ``error = {"error": line, "field": field}``: the one line of the CLI.
"""

from __future__ import annotations

import os
import secrets
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from ..errors import InputError

TERMINAL = ("done", "failed", "cancelled")


class Cancelled(Exception):
    """Raised inside a job's progress callback once the job was cancelled."""


def error_body(exc: InputError) -> dict:
    """The JSON error of a bad input: the CLI's one line and the field."""
    return {"error": f"trainbridge: error: {exc}", "field": exc.field}


@dataclass(eq=False)
class Job:
    """One background computation and what the page needs to follow it."""

    id: str
    kind: str
    title: str
    case_toml: str = ""
    upload_id: str | None = None
    store: bool = True
    status: str = "queued"
    done: int = 0
    total: int = 0
    created: float = field(default_factory=time.time)
    started: float | None = None
    finished: float | None = None
    result: dict | None = None
    report_html: str | None = None
    details: dict | None = None
    error: dict | None = None
    cancel_event: threading.Event = field(default_factory=threading.Event)
    finished_event: threading.Event = field(default_factory=threading.Event)
    future: object = None

    def progress(self, done, total) -> None:
        """The library's ``progress(done, total)`` callback; raises :class:`Cancelled` when asked to stop."""
        if self.cancel_event.is_set():
            raise Cancelled()
        self.done, self.total = int(done), int(total)

    def summary(self) -> dict:
        """State of the job as JSON (without the result)."""
        elapsed = None
        if self.started is not None:
            elapsed = (self.finished or time.time()) - self.started
        return {
            "id": self.id, "kind": self.kind, "title": self.title, "status": self.status,
            "done": self.done, "total": self.total, "created": self.created,
            "elapsed": elapsed, "error": self.error,
        }


class JobRunner:
    """A small queue of background jobs over a thread pool."""

    def __init__(self, store=None, workers: int | None = None):
        if workers is None:
            workers = int(os.environ.get("TRAINBRIDGE_WEB_WORKERS", "2"))
        self.workers = max(1, int(workers))
        self.store = store
        self._pool = ThreadPoolExecutor(max_workers=self.workers, thread_name_prefix="trainbridge-job")
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    def submit(self, kind: str, title: str, work, *, case_toml="", upload_id=None, store=True) -> Job:
        """Queue ``work(progress) -> dict`` (or ``(dict, report_html, details)`` for a check); returns the job."""
        job = Job(id=secrets.token_hex(8), kind=kind, title=title, case_toml=case_toml,
                  upload_id=upload_id, store=store)
        with self._lock:
            self._jobs[job.id] = job
        job.future = self._pool.submit(self._run, job, work)
        return job

    def get(self, job_id: str) -> Job | None:
        """The job ``job_id`` of this server, or ``None``."""
        with self._lock:
            return self._jobs.get(job_id)

    def active(self) -> list[Job]:
        """Jobs not finished yet, oldest first."""
        with self._lock:
            return [j for j in self._jobs.values() if j.status not in TERMINAL]

    def cancel(self, job_id: str) -> Job | None:
        """Ask job ``job_id`` to stop (a queued job never starts)."""
        job = self.get(job_id)
        if job is None:
            return None
        job.cancel_event.set()
        if job.status == "queued" and job.future is not None and job.future.cancel():
            self._finish(job, "cancelled")
        return job

    def forget(self, job: Job) -> None:
        """Drop a finished job from memory (it stays in the store if it was kept)."""
        with self._lock:
            self._jobs.pop(job.id, None)

    def _run(self, job: Job, work) -> None:
        if job.cancel_event.is_set():
            self._finish(job, "cancelled")
            return
        job.status, job.started = "running", time.time()
        try:
            out = work(job.progress)
        except Cancelled:
            self._finish(job, "cancelled")
            return
        except InputError as exc:
            job.error = error_body(exc)
            self._finish(job, "failed")
            return
        except MemoryError:
            job.error = {"error": "trainbridge: error: case: not enough memory for this case",
                         "field": "case"}
            self._finish(job, "failed")
            return
        except Exception as exc:  # a defect of the library: reported, never a traceback page
            job.error = {"error": f"trainbridge: internal error: {type(exc).__name__}: {exc}",
                         "field": None}
            self._finish(job, "failed")
            return
        if isinstance(out, tuple):
            job.result, job.report_html, job.details = out
        else:
            job.result = out
        self._finish(job, "done")

    def _finish(self, job: Job, status: str) -> None:
        job.status, job.finished = status, time.time()
        if job.started is None:
            job.started = job.finished
        if job.store and self.store is not None and status in ("done", "failed"):
            self.store.save({
                "id": job.id, "kind": job.kind, "status": status, "title": job.title,
                "created": job.created, "finished": job.finished,
                "elapsed": job.finished - job.started, "case_toml": job.case_toml,
                "upload_id": job.upload_id, "result": job.result,
                "report_html": job.report_html, "details": job.details, "error": job.error,
            })
            self.forget(job)  # kept in the store from now on, not in memory
        job.finished_event.set()

    def shutdown(self) -> None:
        """Cancel every job and stop the workers."""
        for job in self.active():
            job.cancel_event.set()
        self._pool.shutdown(wait=False, cancel_futures=True)
