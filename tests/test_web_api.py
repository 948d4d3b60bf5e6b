"""HTTP API of ``trainbridge serve`` (SPEC §14) against the CLI, on a real server process.

The reference of every result is ``trainbridge run --json`` / ``trainbridge check --json``
run on the same case outside the server: the server must give the same bytes. The CLI
runs in this test process (``trainbridge.cli.main``, the console script's entry point),
once in a fresh process as a user starts it; the server is one process for the module.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import threading
import time

import pytest
from _cli import run_trainbridge
from _web_server import Server

BRIDGE = """[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
"""
TLM = BRIDGE + """
[train]
name = "hslm-a4"

[speeds]
values = [300.0, 350.0]
"""
SIM = """[bridge]
span = 18.7
mass_per_length = 11500.0
frequency = 7.0
damping = 0.02
modes = 2

[train]
name = "eurostar"
model = "sim"

[speeds]
values = [200.0, 250.0]
"""
TRAIN_FILE = """name = "three axles"
positions = [0.0, 20.0, 40.0]
loads = [170e3, 170e3, 170e3]
"""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("web-data"))
    yield s
    s.stop()


def cli(*args, fresh=False):
    """``trainbridge ARGS``: (status, stdout, stderr), in this process or, with ``fresh``,
    in a new one (``python -m trainbridge``)."""
    if fresh:
        r = run_trainbridge(*args)
        return r.returncode, r.stdout, r.stderr
    from trainbridge.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    return code, out.getvalue(), err.getvalue()


def cli_run(tmp_path, toml: str, files=None, name="case.toml", fresh=False):
    """``trainbridge run CASE --json``: (status, stdout, stderr)."""
    for fname, text in (files or {}).items():
        (tmp_path / fname).write_text(text)
    case = tmp_path / name
    case.write_text(toml)
    return cli("run", case, "--json", "--quiet", fresh=fresh)


def test_health_and_page(server):
    from trainbridge import __version__

    status, body = server.json("GET", "/api/health")
    assert status == 200 and body == {"status": "ok", "version": __version__}
    # the page's acceleration limits come from the server (EN 1990 A2.4.4.2.1(4)P)
    status, body = server.json("GET", "/api/limits")
    assert status == 200 and body["acceleration"] == {"ballasted": 3.5, "direct-fastening": 5.0}
    status, headers, page = server.get("/")
    assert status == 200 and headers["content-type"].startswith("text/html")
    assert b"/static/plotly.min.js" in page
    status, _, js = server.get("/static/plotly.min.js")
    assert status == 200 and len(js) > 1_000_000 and b"plotly.js" in js[:200]
    # offline: the page and its script load nothing from another host
    status, _, app = server.get("/static/app.js")
    assert status == 200
    for text in (page, app):
        assert b"http://" not in text and b"https://" not in text


@pytest.mark.parametrize("toml,fresh", [(TLM, True), (SIM, False)], ids=["moving-loads", "sim"])
def test_run_is_the_cli_json(server, tmp_path, toml, fresh):
    code, out, _ = cli_run(tmp_path, toml, fresh=fresh)
    assert code == 0
    status, headers, body = server.request("POST", "/api/run", toml, {"Content-Type": "application/toml"})
    assert status == 200 and headers["content-type"] == "application/json"
    assert body.decode() == out  # byte for byte: identical rows, same number formatting
    assert len(json.loads(body)["results"]) == 2


BAD = [
    ("[bridge]\nspan = 10.0\n", "bridge.mass_per_length"),
    (BRIDGE.replace("25.0", "-25.0") + TLM[len(BRIDGE):], "bridge.span"),
    (TLM.replace('"hslm-a4"', '"hslm-a11"'), "train.name"),
    (TLM.replace("[300.0, 350.0]", "[300.0, -5.0]"), "speeds.values"),
    (TLM + "\n[output]\nposition = 1.5\n", "output.position"),
    (TLM + "\n[analysis]\ntime_step = 0.0\n", "analysis.time_step"),
    (TLM.replace("[train]", "[train]\nmodel = \"fem\""), "train.model"),
    (TLM + "\n[nonsense]\na = 1\n", "nonsense"),
    ("[bridge\nspan = 1", "case"),
]


@pytest.mark.parametrize("toml,field", BAD, ids=[f for _, f in BAD])
def test_bad_case_400_with_the_cli_line(server, tmp_path, toml, field):
    status, body = server.post_case("/api/run", toml, ctype="text/plain")
    assert status == 400
    assert set(body) == {"error", "field"} and body["field"] == field
    if field != "case":  # the CLI names the file in a TOML syntax error; the API has no file
        code, out, err = cli_run(tmp_path, toml)
        assert code == 2 and out == ""
        assert body["error"] == err.strip()


ESCAPES = [  # (extra [bridge] lines, the other tables, the field refused)
    ("", '[train]\nfile = "/etc/passwd"', "train.file"),
    ("", '[train]\nfile = "../web.sqlite"', "train.file"),
    ("", '[train]\nfile = "sub/t.toml"', "train.file"),
    ("", '[train]\nfile = ["t.toml", "/tmp/t.toml"]', "train.file"),
    ("", '[train]\nname = "/tmp/t.toml"', "train.name"),
    ("", '[train]\nname = "..\\\\t.toml"', "train.name"),
    ("", '[train]\nname = "hslm-a4"\n[track]\nprofile = "/etc/hosts"', "track.profile"),
    ("", '[train]\nname = "hslm-a4"\n[track]\nprofile = "../../r.csv"', "track.profile"),
    ('file = "/etc/passwd"\n', '[train]\nname = "hslm-a4"', "bridge.file"),
    ("", '[train]\nfile = "missing.toml"', "train.file"),
    ("", '[train]\nfile = "link.toml"', "train.file"),
]


def _upload(server, files: dict) -> str:
    status, body = server.json("POST", "/api/uploads")
    assert status == 201
    for name, text in files.items():
        status, _, _ = server.request("PUT", f"/api/uploads/{body['id']}/{name}", text)
        assert status == 201
    return body["id"]


@pytest.mark.parametrize("bridge,tables,field", ESCAPES, ids=[t for _, t, _ in ESCAPES])
def test_paths_outside_the_uploads_are_refused(server, tmp_path, bridge, tables, field):
    upload = _upload(server, {"t.toml": TRAIN_FILE})
    # a symlink planted in the upload folder, pointing at a real train file outside it
    outside = tmp_path / "outside.toml"
    outside.write_text(TRAIN_FILE)
    os.symlink(outside, server.data_dir / "uploads" / upload / "link.toml")
    toml = BRIDGE + bridge + "\n" + tables + "\n[speeds]\nvalues = [300.0]\n"
    for query in (f"?uploads={upload}", ""):
        status, body = server.post_case("/api/run" + query, toml)
        assert status == 400, (toml, body)
        assert body["field"] == field, body


def test_uploaded_train_file_runs_like_the_cli(server, tmp_path):
    toml = BRIDGE + '\n[train]\nfile = "t.toml"\n\n[speeds]\nvalues = [280.0, 300.0]\n'
    code, out, _ = cli_run(tmp_path, toml, {"t.toml": TRAIN_FILE})
    assert code == 0
    upload = _upload(server, {"t.toml": TRAIN_FILE})
    status, headers, body = server.request("POST", f"/api/run?uploads={upload}", toml,
                                           {"Content-Type": "text/plain"})
    assert status == 200 and body.decode() == out
    status, body = server.json("GET", f"/api/uploads/{upload}")
    assert body["files"] == ["t.toml"]


def test_upload_names_and_folders_refused(server):
    upload = _upload(server, {})
    for name in ("..", ".hidden", "a%2Fb", "a%5Cb", "x" * 200):
        status, _, body = server.request("PUT", f"/api/uploads/{upload}/{name}", b"x")
        assert status in (400, 404), name
        assert json.loads(body)["error"]
    status, body = server.json("PUT", "/api/uploads/../x", b"x")
    assert status in (400, 404, 405)
    status, body = server.post_case("/api/run?uploads=../../etc", TLM)
    assert status == 400 and body["field"] == "uploads"


def test_limits_types_hosts_and_errors_are_json(server):
    big = TLM + "#" + "x" * (1 << 20) + "\n"
    status, body = server.post_case("/api/run", big)
    assert status == 413 and body["field"] == "case"
    status, body = server.post_case("/api/run", TLM, ctype="application/json")
    assert status == 415 and body["field"] == "Content-Type"
    status, body = server.json("GET", "/api/health", headers={"Host": "attacker.example"})
    assert status == 403 and body["field"] == "Host"
    status, _, raw = server.request("POST", "/api/run", TLM, {"Content-Type": "text/plain",
                                                             "Origin": "http://attacker.example"})
    assert status == 403 and json.loads(raw)["field"] == "Origin"
    for method, path in (("GET", "/nothing"), ("GET", "/api/jobs/0123456789abcdef"), ("DELETE", "/api/health")):
        status, _, raw = server.request(method, path)
        assert status in (404, 405) and set(json.loads(raw)) == {"error", "field"}
        assert b"Traceback" not in raw


def test_concurrent_runs_give_each_its_own_rows(server):
    cases = [TLM.replace("[300.0, 350.0]", f"[{v:.1f}, {v + 20:.1f}]") for v in (200, 250, 300, 330)]
    alone = [server.post_case("/api/run", c)[1] for c in cases]
    together = [None] * len(cases)

    def post(i):
        together[i] = server.post_case("/api/run", cases[i])[1]

    threads = [threading.Thread(target=post, args=(i,)) for i in range(len(cases))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert together == alone
    assert [r["speed_kmh"] for r in together[0]["results"]] == [200.0, 220.0]


def _events(server, job_id):
    """The server-sent events of a job until its ``end`` event: list of (event, data)."""
    import urllib.request

    out, event = [], None
    with urllib.request.urlopen(server.url + f"/api/jobs/{job_id}/events", timeout=300) as r:
        assert r.headers["content-type"].startswith("text/event-stream")
        for raw in r:
            line = raw.decode().rstrip("\n")
            if line.startswith("event: "):
                event = line[7:]
            elif line.startswith("data: "):
                out.append((event, json.loads(line[6:])))
                if event == "end":
                    return out
    return out


def test_job_progress_store_csv_and_history(server, tmp_path):
    code, out, _ = cli_run(tmp_path, SIM)
    cli_rows = json.loads(out)["results"]
    status, job = server.post_case("/api/jobs?kind=run", SIM)
    assert status == 202 and job["status"] in ("queued", "running")
    events = _events(server, job["id"])
    assert events[-1][0] == "end" and events[-1][1]["status"] == "done"
    assert events[-1][1]["done"] == events[-1][1]["total"] == 2
    status, run = server.json("GET", f"/api/jobs/{job['id']}")
    assert run["result"]["results"] == cli_rows and run["case_toml"] == SIM
    status, listing = server.json("GET", "/api/jobs")
    assert job["id"] in [r["id"] for r in listing["stored"]]
    # the table as CSV: the same rows
    status, headers, raw = server.get(f"/api/jobs/{job['id']}/results.csv")
    assert status == 200 and headers["content-type"].startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(raw.decode())))
    assert [float(r["max_acceleration_m_s2"]) for r in rows] == [r["max_acceleration"] for r in cli_rows]
    # the history at one speed has the row's maxima; F/P per wheel, on the deck, has its minimum
    row = cli_rows[1]
    status, h = server.json("GET", f"/api/jobs/{job['id']}/history?train=eurostar&speed_kmh={row['speed_kmh']}")
    assert status == 200
    # the row's maxima are also read between the grid points of the history (exact modal step)
    for key, hist in (("max_displacement", h["displacement"]), ("max_acceleration", h["acceleration"])):
        assert row[key] * (1 - 2e-3) <= max(abs(y) for y in hist) <= row[key] * (1 + 1e-12)
    v, span = row["speed_kmh"] / 3.6, 18.7
    ratios = h["contact_force_ratios"]
    assert len(ratios) == 48 == len(h["axle_positions"])
    on_deck = [
        r for k, col in enumerate(ratios) for t, r in zip(h["time"], col)
        if -1e-9 <= v * t - h["axle_positions"][k] <= span + 1e-9
    ]
    # the row's minimum is also located between the grid points (exact modal step): at or below
    assert row["min_contact_force_ratio"] <= min(on_deck) <= row["min_contact_force_ratio"] + 1e-4
    status, _, raw = server.get(f"/api/jobs/{job['id']}/history.csv?train=eurostar&speed_kmh=250")
    lines = raw.decode().splitlines()
    assert lines[0].startswith("time_s,displacement_m,acceleration_m_s2,contact_force_ratio_axle_1")
    assert len(lines) == len(h["time"]) + 1
    status, body = server.json("GET", f"/api/jobs/{job['id']}/history?train=talgo&speed_kmh=250")
    assert status == 400 and body["field"] == "train"


LONG = BRIDGE + '\n[train]\nname = "hslm-a"\n\n[speeds]\nstart = 100.0\nstop = 420.0\nstep = 0.005\n'


def test_cancel_running_and_queued_jobs(server):
    ids = [server.post_case("/api/jobs?kind=run", LONG)[1]["id"] for _ in range(3)]
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            states = [server.json("GET", f"/api/jobs/{i}")[1] for i in ids]
            if states[0]["status"] == "running" and states[0]["done"] > 0:
                break
            time.sleep(0.2)
        assert states[2]["status"] == "queued"  # two workers: the third waits
        status, third = server.json("POST", f"/api/jobs/{ids[2]}/cancel")
        assert status == 200 and third["status"] == "cancelled" and third["done"] == 0
    finally:
        for i in ids:
            server.json("POST", f"/api/jobs/{i}/cancel")
    for i in ids[:2]:
        end = _events(server, i)[-1][1]
        assert end["status"] == "cancelled" and end["done"] < end["total"] == 640_010
    status, listing = server.json("GET", "/api/jobs")
    assert not set(ids) & {r["id"] for r in listing["stored"]}  # cancelled runs are not kept


CHECK = """[bridge]
span = 15.0
mass_per_length = 15000.0
frequency = 8.0

[check]
line_speed_kmh = 160.0
deck = "prestressed-concrete"
track = "ballasted"
"""


def test_check_job_is_the_cli_check(server, tmp_path):
    case = tmp_path / "check.toml"
    case.write_text(CHECK)
    code, out, err = cli("check", case, "--json", "--speed-step", "5")
    assert code == 0, err
    status, job = server.post_case("/api/jobs?kind=check&speed_step_kmh=5", CHECK)
    assert status == 202
    assert _events(server, job["id"])[-1][1]["status"] == "done"
    status, run = server.json("GET", f"/api/jobs/{job['id']}")
    assert run["result"] == json.loads(out)
    status, headers, html = server.get(f"/api/jobs/{job['id']}/report.html")
    assert status == 200 and b"Eurocode dynamic check" in html and b"data:image/png;base64," in html
    status, _, raw = server.get(f"/api/jobs/{job['id']}/checks.csv")
    rows = list(csv.DictReader(io.StringIO(raw.decode())))
    assert [r["check"] for r in rows] == [c["name"] for c in run["result"]["checks"]]
    status, body = server.post_case("/api/jobs?kind=check&speed_step_kmh=0", CHECK)
    assert status == 400 and body["field"] == "speed_step_kmh"


def test_runs_are_kept_in_the_data_folder(server):
    status, job = server.post_case("/api/jobs?kind=run", TLM)
    assert _events(server, job["id"])[-1][1]["status"] == "done"
    assert (server.data_dir / "web.sqlite").is_file()
    again = Server(server.data_dir)  # another server process on the same data folder
    try:
        status, run = again.json("GET", f"/api/jobs/{job['id']}")
        assert status == 200 and run["status"] == "done"
        assert run["result"] == server.post_case("/api/run", TLM)[1]
        status, body = again.json("DELETE", f"/api/jobs/{job['id']}")
        assert status == 200
        assert again.json("GET", f"/api/jobs/{job['id']}")[0] == 404
    finally:
        again.stop()


def test_validate_of_a_check_counts_the_checks_own_passages(server, tmp_path):
    """A check case validated for the check reports the trains, speeds and reading points the check
    runs (the ten HSLM-A trains and the real ones, 40 m/s to 1.2 x the line speed every step), not
    the [train]/[speeds] of a run."""
    from trainbridge.codes.en1991_2 import check_speeds

    text = CHECK + 'trains = ["ice2"]\npositions = [0.25, 0.5]\n'
    case = tmp_path / "check.toml"
    case.write_text(text)
    code, out, err = cli("check", case, "--json", "--speed-step", "5")
    assert code == 0, err
    trains = json.loads(out)["trains"]
    status, body = server.post_case("/api/validate?kind=check&speed_step_kmh=5", text)
    assert status == 200, body
    n_speeds = check_speeds(160.0 / 3.6, 5.0).size
    assert sorted(body["trains"]) == sorted(trains) and len(trains) == 11
    assert len(body["speeds_kmh"]) == n_speeds and body["passages"] == 11 * n_speeds
    assert "2 reading points" in body["title"] and f"{11 * n_speeds} passages" in body["title"]
    status, body = server.post_case("/api/validate?kind=check&speed_step_kmh=-1", text)
    assert status == 400 and body["field"] == "speed_step_kmh"
