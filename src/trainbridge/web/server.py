"""The HTTP server of ``trainbridge serve``: a Starlette app (ASGI, served by uvicorn).

API (the page uses nothing else; bodies and answers are JSON unless said):

=========================================  ==================================================
``GET /``                                  the page
``GET /api/health``                        ``{"status": "ok", "version": ...}``
``POST /api/run[?uploads=ID]``             case TOML body -> exactly ``trainbridge run --json``
``POST /api/validate[?uploads=ID&kind=]``  case TOML -> what it will compute, or the error
``POST /api/case/parse``                   case TOML -> its tables as JSON (fills the form)
``GET /api/case/schema``                   the JSON Schema of the case file (builds the form)
``POST /api/case/view[?uploads=ID]``       case TOML -> the bridge to draw and its mode shapes
``GET /api/trains``                        the train library and the models
``POST /api/uploads``                      a new upload folder ``{"id"}``
``PUT /api/uploads/ID/NAME``               raw body: one file of that folder
``POST /api/jobs?kind=run|check&...``      case TOML -> a background job ``{"id"}`` (202)
``GET /api/jobs``                          running jobs and stored runs
``GET /api/jobs/ID``                       state, case and result of a job or stored run
``GET /api/jobs/ID/events``                server-sent events ``progress`` then ``end``
``POST /api/jobs/ID/cancel``               stop a job
``DELETE /api/jobs/ID``                    forget a stored run
``GET /api/jobs/ID/results.csv``           result rows; ``checks.csv``, ``report.html``
``GET /api/jobs/ID/history[.csv]``         ``?train=NAME&speed_kmh=V[&position=P]``: one passage
=========================================  ==================================================

Bad input -> 400 ``{"error": "<the CLI's line>", "field": "<the field>"}``; every other
error is JSON too (never a traceback page). Request bodies are limited in size; a case
may read only the files uploaded with it (:mod:`trainbridge.web.paths`). When bound
to loopback, requests must name a loopback host (no DNS rebinding), and a request
sent by a page of another origin is refused.
"""

from __future__ import annotations

import asyncio
import json
import re
import secrets
import shutil
from importlib import resources
from pathlib import Path
from urllib.parse import urlsplit

from starlette.applications import Starlette
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import FileResponse, HTMLResponse, JSONResponse, Response, StreamingResponse
from starlette.routing import Route

from ..errors import InputError
from . import engine, tables
from .jobs import JobRunner, error_body
from .paths import check_case_paths, check_upload_name
from .store import RunStore, data_dir

MAX_CASE_BYTES = 1 << 20
"""Largest case TOML accepted [bytes] (1 MiB)."""
MAX_UPLOAD_BYTES = 32 << 20
"""Largest uploaded file [bytes] (32 MiB: a long rail profile or a fine modes file)."""
MAX_UPLOAD_FILES = 32
"""Most files in one upload folder."""
DRAIN_FACTOR = 4
"""A body up to this many times the limit is read and dropped before the 413 answer."""
LOOPBACK = ("127.0.0.1", "localhost", "::1")
CASE_TYPES = ("application/toml", "text/plain", "text/x-toml", "application/x-toml")
_UPLOAD_ID = re.compile(r"^[0-9a-f]{16}$")


class BadRequest(Exception):
    """An answer other than 200 with a JSON error body."""

    def __init__(self, status: int, field: str | None, message: str):
        self.status, self.field, self.message = status, field, message


def _bad_input(exc: InputError) -> JSONResponse:
    return JSONResponse(error_body(exc), status_code=400)


# -- request bodies -----------------------------------------------------------
async def _body(request: Request, limit: int, field: str) -> bytes:
    """The request body, at most ``limit`` bytes; 413 beyond.

    A body somewhat over the limit is read to its end (and dropped) before the answer,
    so that the client hears the 413 instead of a broken connection; from
    ``DRAIN_FACTOR * limit`` on the server stops reading.
    """
    too_big = BadRequest(413, field, f"{field}: the body is larger than {limit} bytes")
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > DRAIN_FACTOR * limit:
        raise too_big
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > DRAIN_FACTOR * limit:
            break
        if size <= limit:
            chunks.append(chunk)
    if size > limit:
        raise too_big
    return b"".join(chunks)


async def _case_text(request: Request) -> str:
    ctype = request.headers.get("content-type", "text/plain").split(";")[0].strip().lower()
    if ctype and ctype not in CASE_TYPES:
        raise BadRequest(415, "Content-Type",
                         f"Content-Type: send the case TOML as application/toml or text/plain, got {ctype!r}")
    raw = await _body(request, MAX_CASE_BYTES, "case")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError("case", "the case is not UTF-8 text") from None


def _upload_dir(request: Request, upload_id: str | None) -> Path | None:
    if upload_id is None or upload_id == "":
        return None
    if not _UPLOAD_ID.match(upload_id):
        raise InputError("uploads", f"not an upload folder id: {upload_id!r}")
    d = request.app.state.uploads / upload_id
    if not d.is_dir():
        raise InputError("uploads", f"no upload folder {upload_id!r}")
    return d


def _load(request: Request, text: str, upload_id: str | None, command: str):
    """Validate a case sent over HTTP: its files must be uploads of this request."""
    folder = _upload_dir(request, upload_id)
    check_case_paths(engine.parse_toml(text), folder)
    return engine.load_case(text, folder or request.app.state.no_uploads, command=command)


# -- pages and static files ---------------------------------------------------
def _static(name: str) -> Path:
    return Path(str(resources.files("trainbridge.web") / "static" / name))


async def index(request: Request):
    html = _static("index.html").read_text(encoding="utf-8")
    return HTMLResponse(html.replace("{{version}}", engine.version()))


_STATIC = {"app.js": "text/javascript", "form.js": "text/javascript", "view.js": "text/javascript",
           "results.js": "text/javascript", "app.css": "text/css"}


async def static(request: Request):
    name = request.path_params["name"]
    if name == "plotly.min.js":
        path = _plotly_js()
        media = "text/javascript"
    elif name in _STATIC:
        path, media = _static(name), _STATIC[name]
    else:
        raise HTTPException(404, f"no file {name!r}")
    return FileResponse(path, media_type=media, headers={"Cache-Control": "no-cache"})


def _plotly_js() -> Path:
    """plotly.js as shipped inside the installed ``plotly`` package (no network needed)."""
    return Path(str(resources.files("plotly") / "package_data" / "plotly.min.js"))


# -- API ------------------------------------------------------------------------
async def health(request: Request):
    return JSONResponse({"status": "ok", "version": engine.version()})


async def trains(request: Request):
    return JSONResponse({
        "trains": engine.train_library(),  # [{name, axles, length, total_load, source}]
        "models": list(engine.models()),
        "history_models": list(engine.history_models()),
        "contact_models": list(engine.contact_models()),
    })


async def limits(request: Request):
    """Deck acceleration limits [m/s^2] by track form, EN 1990 A2.4.4.2.1(4)P."""
    return JSONResponse({"acceleration": engine.acceleration_limits(),
                         "source": "EN 1990 A2.4.4.2.1(4)P"})


async def _await_job(job, request: Request | None = None):
    """Wait for ``job``; cancel it if the client of ``request`` leaves meanwhile."""
    from starlette.concurrency import run_in_threadpool

    while not await run_in_threadpool(job.finished_event.wait, 0.5):
        if request is not None and await request.is_disconnected():
            request.app.state.runner.cancel(job.id)
    return job


async def api_run(request: Request):
    text = await _case_text(request)
    upload_id = request.query_params.get("uploads")
    runner: JobRunner = request.app.state.runner
    case = await _in_thread(_load, request, text, upload_id, "run")
    job = runner.submit("run", "api run", lambda progress: engine.run(case, progress),
                        case_toml=text, upload_id=upload_id, store=False)
    await _await_job(job, request)
    runner.forget(job)
    return _job_answer(job)


def _job_answer(job):
    if job.status == "done":  # byte for byte what `trainbridge run --json` prints
        return Response(json.dumps(job.result) + "\n", media_type="application/json")
    if job.status == "failed":
        return JSONResponse(job.error, status_code=400 if job.error.get("field") else 500)
    return JSONResponse({"error": "trainbridge: the run was cancelled", "field": None}, status_code=409)


async def _in_thread(fn, *args):
    from starlette.concurrency import run_in_threadpool

    return await run_in_threadpool(fn, *args)


async def validate(request: Request):
    text = await _case_text(request)
    command = _kind(request)
    upload_id = request.query_params.get("uploads")

    step = _speed_step(request.query_params.get("speed_step_kmh", "1"))

    def work():
        return engine.describe(_load(request, text, upload_id, command), command, step)

    return JSONResponse({"ok": True, **await _while_connected(request, work)})


async def _while_connected(request: Request, fn):
    """``fn()`` in a worker thread, asked to stop (:func:`~trainbridge.errors.stoppable`) as
    soon as the client leaves: a validation nobody waits for is not computed to its end."""
    import threading

    from ..errors import Stopped, stoppable

    stop = threading.Event()

    def guarded():
        with stoppable(stop):
            return fn()

    task = asyncio.ensure_future(_in_thread(guarded))
    while not task.done():
        await asyncio.wait({task}, timeout=0.25)
        if not task.done() and await request.is_disconnected():
            stop.set()
            task.add_done_callback(lambda t: t.cancelled() or t.exception())  # Stopped, unread
            raise HTTPException(499, "the client left; the work was stopped")
    try:
        return task.result()
    except Stopped:
        raise HTTPException(503, "the server is stopping") from None


def _kind(request: Request) -> str:
    kind = request.query_params.get("kind", "run")
    if kind not in ("run", "check"):
        raise InputError("kind", f"must be run or check, got {kind!r}")
    return kind


async def parse_case(request: Request):
    text = await _case_text(request)
    data = engine.parse_toml(text)
    _no_dates(data)
    return JSONResponse({"case": data})


def _no_dates(data, field: str = "") -> None:
    """Refuse TOML dates and times (no key of a case takes one; JSON has none)."""
    import datetime

    items = data.items() if isinstance(data, dict) else enumerate(data)
    for key, value in items:
        name = f"{field}.{key}" if isinstance(data, dict) and field else (str(key) if not field else field)
        if isinstance(value, (datetime.date, datetime.time)):
            raise InputError(name, f"a date or time ({value.isoformat()}) is not a value of any case key")
        if isinstance(value, (dict, list)):
            _no_dates(value, name)


async def case_schema(request: Request):
    return JSONResponse(await _in_thread(engine.case_schema))


async def case_view(request: Request):
    text = await _case_text(request)
    case = await _in_thread(_load, request, text, request.query_params.get("uploads"), "check")
    return JSONResponse(await _in_thread(engine.view, case))


async def new_upload(request: Request):
    upload_id = secrets.token_hex(8)
    (request.app.state.uploads / upload_id).mkdir(parents=True)
    return JSONResponse({"id": upload_id, "files": []}, status_code=201)


async def put_upload(request: Request):
    folder = _upload_dir(request, request.path_params["upload_id"])
    name = check_upload_name(request.path_params["name"])
    existing = [p.name for p in folder.iterdir()]
    if name not in existing and len(existing) >= MAX_UPLOAD_FILES:
        raise InputError("upload", f"at most {MAX_UPLOAD_FILES} files in one upload folder")
    data = await _body(request, MAX_UPLOAD_BYTES, "upload")
    target = folder / name
    if target.is_symlink():
        target.unlink()
    target.write_bytes(data)
    return JSONResponse({"id": folder.name, "name": name, "bytes": len(data)}, status_code=201)


async def list_upload(request: Request):
    folder = _upload_dir(request, request.path_params["upload_id"])
    return JSONResponse({"id": folder.name, "files": sorted(p.name for p in folder.iterdir())})


async def submit_job(request: Request):
    text = await _case_text(request)
    kind = _kind(request)
    upload_id = request.query_params.get("uploads") or None
    case = await _in_thread(_load, request, text, upload_id, kind)
    if kind == "run":
        work = lambda progress: engine.run(case, progress)  # noqa: E731
        title = engine.describe(case)["title"]
    else:
        step = _speed_step(request.query_params.get("speed_step_kmh", "1"))
        maintenance = request.query_params.get("maintenance", "careful")
        if maintenance not in ("careful", "standard"):
            raise InputError("maintenance", f"must be careful or standard, got {maintenance!r}")
        work = lambda progress: engine.check(case, step, maintenance, progress)  # noqa: E731
        title = "check, " + engine.describe(case, "check")["title"]
    job = request.app.state.runner.submit(kind, title, work, case_toml=text, upload_id=upload_id)
    return JSONResponse(job.summary(), status_code=202)


def _speed_step(text: str) -> float:
    try:
        step = float(text)
    except ValueError:
        step = float("nan")
    if not (0.0 < step < float("inf")):
        raise InputError("speed_step_kmh", f"must be a positive number of km/h, got {text!r}")
    return step


def _find(request: Request) -> dict:
    """A job of this server or a stored run, as one dict."""
    job_id = request.path_params["job_id"]
    job = request.app.state.runner.get(job_id)
    if job is not None:
        out = job.summary()
        out.update(case_toml=job.case_toml, upload_id=job.upload_id, result=job.result,
                   details=job.details, has_report=job.report_html is not None)
        out["_report"] = job.report_html
        return out
    stored = request.app.state.store.get(job_id)
    if stored is None:
        raise HTTPException(404, f"no run {job_id!r}")
    stored["has_report"] = stored.get("report_html") is not None
    stored["_report"] = stored.pop("report_html")
    stored.update(done=1, total=1)
    return stored


async def list_jobs(request: Request):
    active = [j.summary() for j in request.app.state.runner.active()]
    return JSONResponse({"active": active, "stored": request.app.state.store.list()})


async def get_job(request: Request):
    out = _find(request)
    out.pop("_report")
    return JSONResponse(out)


async def job_events(request: Request):
    job = request.app.state.runner.get(request.path_params["job_id"])
    stored = None
    if job is None:  # finished already: its stored state (404 unless stored)
        run = _find(request)
        stored = {k: run.get(k) for k in ("id", "kind", "title", "status", "done", "total",
                                          "created", "elapsed", "error")}

    async def stream():
        last = None
        while True:
            state = stored if job is None else job.summary()
            key = (state.get("status"), state.get("done"), state.get("total"))
            if key != last:
                last = key
                yield f"event: progress\ndata: {json.dumps(state)}\n\n"
            if state["status"] in ("done", "failed", "cancelled"):
                yield f"event: end\ndata: {json.dumps(state)}\n\n"
                return
            if await request.is_disconnected():
                return
            await asyncio.sleep(0.2)

    return StreamingResponse(stream(), media_type="text/event-stream",
                             headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})


async def cancel_job(request: Request):
    job = request.app.state.runner.cancel(request.path_params["job_id"])
    if job is None:
        raise HTTPException(404, "no running job with this id")
    return JSONResponse(job.summary())


async def delete_job(request: Request):
    if not request.app.state.store.delete(request.path_params["job_id"]):
        raise HTTPException(404, "no stored run with this id")
    return JSONResponse({"deleted": request.path_params["job_id"]})


def _result(request: Request, kind: str) -> dict:
    run = _find(request)
    if run.get("result") is None:
        raise InputError("run", f"run {run['id']} has no result ({run['status']})")
    if run["kind"] != kind:
        raise InputError("run", f"run {run['id']} is a {run['kind']}, not a {kind}")
    return run


def _csv(text: str, name: str) -> Response:
    return Response(text, media_type="text/csv",
                    headers={"Content-Disposition": f'attachment; filename="{name}"'})


async def results_csv(request: Request):
    run = _result(request, "run")
    return _csv(tables.results_csv(run["result"]), f"trainbridge-{run['id']}-results.csv")


async def checks_csv(request: Request):
    run = _result(request, "check")
    return _csv(tables.checks_csv(run["result"]), f"trainbridge-{run['id']}-checks.csv")


async def report(request: Request):
    run = _result(request, "check")
    return HTMLResponse(run["_report"] or "")


async def _history(request: Request) -> tuple[dict, dict]:
    run = _result(request, "run")
    train = request.query_params.get("train")
    if not train:
        raise InputError("train", "choose a train of the run")
    try:
        speed = float(request.query_params.get("speed_kmh", ""))
    except ValueError:
        raise InputError("speed_kmh", "must be a speed in km/h") from None
    position = request.query_params.get("position")
    if position is not None:
        try:
            position = float(position)
        except ValueError:
            raise InputError("position", "must be a fraction of the bridge length") from None
    case = await _in_thread(_load, request, run["case_toml"], run.get("upload_id"), "run")
    runner: JobRunner = request.app.state.runner
    job = runner.submit("history", f"history {train} {speed:g} km/h",
                        lambda progress: engine.history(case, train, speed, position), store=False)
    await _await_job(job)
    runner.forget(job)
    if job.status != "done":
        raise _JobFailed(job)
    return run, job.result


class _JobFailed(Exception):
    def __init__(self, job):
        self.job = job


async def history(request: Request):
    _, h = await _history(request)
    return JSONResponse(h)


async def history_csv(request: Request):
    run, h = await _history(request)
    return _csv(tables.history_csv(h), f"trainbridge-{run['id']}-{h['train']}-{h['speed_kmh']:g}kmh.csv")


# -- errors, hosts ------------------------------------------------------------------
async def _on_input_error(request, exc: InputError):
    return _bad_input(exc)


async def _on_bad_request(request, exc: BadRequest):
    return JSONResponse({"error": f"trainbridge: error: {exc.message}", "field": exc.field},
                        status_code=exc.status)


async def _on_http(request, exc: HTTPException):
    return JSONResponse({"error": f"trainbridge: {exc.detail}", "field": None},
                        status_code=exc.status_code)


async def _on_job_failed(request, exc: _JobFailed):
    return _job_answer(exc.job)


async def _on_any(request, exc: Exception):
    return JSONResponse({"error": f"trainbridge: internal error: {type(exc).__name__}: {exc}",
                         "field": None}, status_code=500)


def _foreign(headers: dict, host: str, method: str) -> str | None:
    """Why a request comes from a page of another site (None if it does not).

    ``Origin: null`` (a sandboxed frame, a file page, a redirect) is another site; so
    is, for a request that changes something (not GET or HEAD: a link to the page
    still opens it), any ``Sec-Fetch-Site`` but ``same-origin`` and ``none``. A
    client that is not a browser sends neither header and is answered.
    """
    origin = headers.get("origin")
    if origin is not None and (origin.strip().lower() == "null" or urlsplit(origin).netloc != host):
        return f"Origin: requests from another site are refused ({origin!r})"
    site = headers.get("sec-fetch-site")
    if method not in ("GET", "HEAD") and site is not None and site.strip().lower() not in ("same-origin", "none"):
        return f"Origin: requests from another site are refused (Sec-Fetch-Site: {site!r})"
    return None


class HostGuard:
    """ASGI middleware: loopback servers answer only loopback host names; no cross-origin requests."""

    def __init__(self, app, loopback_only: bool):
        self.app, self.loopback_only = app, loopback_only
        self.state = app.state  # the store and the job runner, for the server's owner

    async def __call__(self, scope, receive, send):
        if scope["type"] == "http":
            headers = {k.decode("latin-1"): v.decode("latin-1") for k, v in scope["headers"]}
            host = headers.get("host", "")
            reason = None
            if self.loopback_only and urlsplit(f"//{host}").hostname not in LOOPBACK:
                reason = f"Host: this server answers on loopback only, not {host!r}"
            reason = reason or _foreign(headers, host, scope.get("method", "GET"))
            if reason:
                resp = JSONResponse({"error": f"trainbridge: error: {reason}",
                                     "field": reason.split(":")[0]}, status_code=403)
                await resp(scope, receive, send)
                return
        await self.app(scope, receive, send)


def create_app(data_folder=None, workers: int | None = None, loopback_only: bool = True):
    """The ASGI application of ``trainbridge serve``.

    Parameters
    ----------
    data_folder : path, optional
        Where ``web.sqlite`` and ``uploads/`` live (default :func:`~trainbridge.web.store.data_dir`).
    workers : int, optional
        Jobs computed at once (default 2, ``$TRAINBRIDGE_WEB_WORKERS``).
    loopback_only : bool
        Refuse requests whose Host is not a loopback name (the server listens on loopback).
    """
    folder = Path(data_folder) if data_folder is not None else data_dir()
    folder.mkdir(parents=True, exist_ok=True)
    store = RunStore(folder / "web.sqlite")
    routes = [
        Route("/", index),
        Route("/static/{name}", static),
        Route("/api/health", health),
        Route("/api/trains", trains),
        Route("/api/limits", limits),
        Route("/api/run", api_run, methods=["POST"]),
        Route("/api/validate", validate, methods=["POST"]),
        Route("/api/case/parse", parse_case, methods=["POST"]),
        Route("/api/case/schema", case_schema),
        Route("/api/case/view", case_view, methods=["POST"]),
        Route("/api/uploads", new_upload, methods=["POST"]),
        Route("/api/uploads/{upload_id}", list_upload),
        Route("/api/uploads/{upload_id}/{name}", put_upload, methods=["PUT"]),
        Route("/api/jobs", list_jobs),
        Route("/api/jobs", submit_job, methods=["POST"]),
        Route("/api/jobs/{job_id}", get_job),
        Route("/api/jobs/{job_id}", delete_job, methods=["DELETE"]),
        Route("/api/jobs/{job_id}/events", job_events),
        Route("/api/jobs/{job_id}/cancel", cancel_job, methods=["POST"]),
        Route("/api/jobs/{job_id}/results.csv", results_csv),
        Route("/api/jobs/{job_id}/checks.csv", checks_csv),
        Route("/api/jobs/{job_id}/report.html", report),
        Route("/api/jobs/{job_id}/history", history),
        Route("/api/jobs/{job_id}/history.csv", history_csv),
    ]
    handlers = {InputError: _on_input_error, BadRequest: _on_bad_request,
                HTTPException: _on_http, _JobFailed: _on_job_failed, Exception: _on_any}
    app = Starlette(routes=routes, exception_handlers=handlers)
    app.state.store = store
    app.state.runner = JobRunner(store, workers)
    app.state.uploads = folder / "uploads"
    app.state.uploads.mkdir(exist_ok=True)
    app.state.no_uploads = folder / "no-uploads"
    if app.state.no_uploads.exists():
        shutil.rmtree(app.state.no_uploads)
    app.state.no_uploads.mkdir()
    return HostGuard(app, loopback_only)
