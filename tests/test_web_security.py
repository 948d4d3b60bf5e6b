"""The web app reads no file of the server and answers no page of another site (issue 25).

A case sent over HTTP may read only the files uploaded with it: every key that names a
file, anywhere in the case, is refused (400 naming that key) unless it is the plain name
of an upload, with the same words whether or not the path exists on the server (the
answer must not tell which files exist). A train file given as ``[train] name = "x.toml"``
is the upload of that name, never a file of the server's working folder. Requests sent
by another site (``Origin: null`` from a sandboxed frame, a foreign ``Origin``, a
``Sec-Fetch-Site`` other than same-origin) are refused before anything runs.

The server is one real ``trainbridge serve`` process for the module, started in a
working folder that holds train files of its own (which must never be read).
"""

from __future__ import annotations

import json
import math
import os

import pytest
from _web_server import Server

BRIDGE = """[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
"""
SPEEDS = "\n[speeds]\nvalues = [300.0]\n"
# an upload and a file of the server's own folder, told apart by their loads
UPLOADED = 'name = "uploaded"\npositions = [0.0, 20.0, 40.0]\nloads = [170e3, 170e3, 170e3]\n'
SERVERS = 'name = "servers own"\npositions = [0.0, 20.0]\nloads = [100e3, 100e3]\n'
MODES_FILE = "position,mode_1\n" + "".join(
    f"{x:g},{math.sin(math.pi * x / 25.0):.17g}\n" for x in (0.25 * i for i in range(101)))
"""The first bending mode of the 25 m simply supported span, as a modes file."""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    cwd = tmp_path_factory.mktemp("server-cwd")
    (cwd / "x.toml").write_text(SERVERS)
    (cwd / "Mixed_Case.toml").write_text(SERVERS)
    (cwd / "cases").mkdir()
    (cwd / "cases" / "x.toml").write_text(SERVERS)
    (cwd / "r.csv").write_text("x,z\n0,0\n100,0\n")
    old = os.getcwd()
    os.chdir(cwd)  # the server process inherits it
    try:
        s = Server(tmp_path_factory.mktemp("web-data"))
    finally:
        os.chdir(old)
    yield s
    s.stop()


def upload(server, files: dict) -> str:
    status, body = server.json("POST", "/api/uploads")
    assert status == 201
    for name, text in files.items():
        status, _, _ = server.request("PUT", f"/api/uploads/{body['id']}/{name}", text)
        assert status == 201
    return body["id"]


def second(key_value: str) -> str:
    return BRIDGE + '\n[train]\nname = "hslm-a1"\n\n[train.second]\n' + key_value + "\n" + SPEEDS


def case_with(field: str, path: str) -> str:
    """A case whose ``field`` names ``path`` (everything else valid)."""
    q = json.dumps(path)
    train = '\n[train]\nname = "hslm-a1"\n'
    return {
        "train.file": BRIDGE + f"\n[train]\nfile = {q}\n" + SPEEDS,
        "train.file[]": BRIDGE + f'\n[train]\nfile = ["t.toml", {q}]\n' + SPEEDS,
        "train.name": BRIDGE + f"\n[train]\nname = {q}\n" + SPEEDS,
        "train.name[]": BRIDGE + f'\n[train]\nname = ["hslm-a1", {q}]\n' + SPEEDS,
        "train.second.file": second(f"file = {q}"),
        "train.second.name": second(f"name = {q}"),
        "bridge.file": f"[bridge]\ntype = \"modes\"\nfile = {q}\nfrequencies = [5.0]\n"
                       "modal_masses = [275000.0]\ndamping = 0.01\n" + train + SPEEDS,
        "track.profile": BRIDGE + train + '\nmodel = "sim"\n' + f"\n[track]\nprofile = {q}\n" + SPEEDS,
        "check.trains": BRIDGE + train + SPEEDS + f"\n[check]\ntrains = [{q}]\n",
    }[field]


FIELDS = ["train.file", "train.file[]", "train.name", "train.name[]", "train.second.file",
          "train.second.name", "bridge.file", "track.profile", "check.trains"]
# (a path that exists on the server, a look-alike that does not)
PATHS = [
    ("/etc/passwd", "/etc/passwd-not-there"),
    ("/proc/self/environ", "/proc/self/environ-not-there"),
    ("x.toml", "y.toml"),  # the server's working folder
    ("cases/x.toml", "cases/y.toml"),
    ("../server-cwd0/x.toml", "../server-cwd0/y.toml"),
    ("r.csv", "s.csv"),
]


def _post(server, toml, upload_id=None, endpoint="/api/run"):
    query = f"?uploads={upload_id}" if upload_id else ""
    return server.post_case(endpoint + query, toml, ctype="text/plain")


@pytest.mark.parametrize("field", FIELDS)
def test_every_file_key_refuses_server_files_without_telling_if_they_exist(server, field):
    upload_id = upload(server, {"t.toml": UPLOADED})
    name = field.removesuffix("[]")
    for real, fake in PATHS:
        answers = []
        for path in (real, fake):
            for endpoint in ("/api/validate", "/api/run", "/api/jobs"):
                status, body = _post(server, case_with(field, path), upload_id, endpoint)
                assert status == 400, (field, path, endpoint, body)
                assert body["field"] == name, (field, path, body)
                # nothing read: no first line, no NUL byte, no TOML parse of a server file
                for leak in ("root", "NUL", "Expected", "malformed", "not found", "No such"):
                    assert leak not in body["error"], body
                answers.append(body["error"].replace(json.dumps(path)[1:-1], "PATH"))
        assert len(set(answers)) == 1, answers  # exists or not: the same words


def test_train_name_ending_in_toml_is_the_upload_not_the_servers_file(server):
    """``name = "x.toml"`` runs the uploaded x.toml, never the one in the server's folder
    (the same rows as ``file =`` of that upload); a name in mixed case is found as written."""
    for name in ("x.toml", "Mixed_Case.toml"):
        upload_id = upload(server, {name: UPLOADED, "same.toml": UPLOADED})
        for by_name, by_file in [
            (BRIDGE + f'\n[train]\nname = "{name}"\n' + SPEEDS,
             BRIDGE + '\n[train]\nfile = "same.toml"\n' + SPEEDS),
            (second(f'name = "{name}"'), second('file = "same.toml"')),
        ]:
            status, body = _post(server, by_name, upload_id)
            assert status == 200, body
            assert "servers own" not in json.dumps(body)
            assert (status, body) == _post(server, by_file, upload_id)
        status, body = _post(server, BRIDGE + f'\n[train]\nname = "{name}"\n' + SPEEDS)
        assert status == 400 and body["field"] == "train.name", body


def test_uploaded_files_of_every_key_are_read(server):
    """The look-alikes that are uploads run: train files by both keys, a modes file."""
    upload_id = upload(server, {"t.toml": UPLOADED, "m.csv": MODES_FILE})
    for field in ("train.file", "train.name", "train.second.file", "bridge.file"):
        path = "m.csv" if field == "bridge.file" else "t.toml"
        status, body = _post(server, case_with(field, path), upload_id)
        assert status == 200, (field, body)


# -- requests from other sites -------------------------------------------------------


def _jobs(server) -> int:
    status, body = server.json("GET", "/api/jobs")
    assert status == 200
    return len(body["active"]) + len(body["stored"])


TLM = BRIDGE + '\n[train]\nname = "hslm-a1"\n' + SPEEDS


@pytest.mark.parametrize("headers", [
    {"Origin": "null"},
    {"Origin": "NULL"},
    {"Origin": "http://attacker.example"},
    {"Origin": ""},
    {"Sec-Fetch-Site": "cross-site"},
    {"Sec-Fetch-Site": "same-site"},
], ids=["null", "NULL", "foreign", "empty", "cross-site", "same-site"])
def test_requests_of_other_sites_start_nothing(server, headers):
    before = _jobs(server)
    for path in ("/api/jobs?kind=run", "/api/run", "/api/validate", "/api/uploads"):
        status, _, raw = server.request("POST", path, TLM, {"Content-Type": "text/plain", **headers})
        assert status == 403, (path, headers, raw)
        assert json.loads(raw)["field"] == "Origin"
    assert _jobs(server) == before


def test_the_page_own_requests_are_answered(server):
    status, _, raw = server.request("POST", "/api/validate", TLM, {
        "Content-Type": "text/plain", "Origin": server.url, "Sec-Fetch-Site": "same-origin"})
    assert status == 200, raw
    # a link from another site still opens the page (a GET changes nothing)
    status, _, _ = server.request("GET", "/", headers={"Sec-Fetch-Site": "cross-site"})
    assert status == 200


# -- bodies the parser chokes on --------------------------------------------------------


def test_toml_dates_and_deep_nesting_answer_400(server):
    status, body = server.post_case("/api/case/parse", BRIDGE + "built = 1979-05-27T07:32:00Z\n")
    assert status == 400 and body["field"] == "bridge.built", body
    status, body = server.post_case("/api/case/parse", "[bridge]\nx = [1, 12:30:00]\n")
    assert status == 400 and body["field"] == "bridge.x", body
    deep = "x = " + "[" * 50_000 + "]" * 50_000 + "\n"
    for endpoint in ("/api/case/parse", "/api/validate", "/api/run"):
        status, body = server.post_case(endpoint, deep)
        assert status == 400 and body["field"] == "case", (endpoint, body)
        assert "nested" in body["error"]
