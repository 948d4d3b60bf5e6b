"""Fuzz of the newest keys (issue 25), on the command line and on the web API.

Case files drawn by hypothesis with the strategies of ``test_fuzz.py`` over the keys
added since: ``[bridge] type``, ``spans``, ``supports``, ``file`` (a modes file),
``torsion_*``, ``half_width``, ``[train.second]``, the eccentricities. Every one ends as
promised: exit 0, or exit 2 with one stderr line naming a field (CLI); 200, or 400 with
one line and its field (every web endpoint that takes a case). Hangs are caught by
timeouts (an alarm in-process, the HTTP client's timeout), not by wall-time assertions.
"""

from __future__ import annotations

import io
import json
import math
import signal
from contextlib import contextmanager, redirect_stderr, redirect_stdout

import pytest

hypothesis = pytest.importorskip("hypothesis")
from _web_server import Server  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from test_fuzz import MAX_WORK, toml_value, values  # noqa: E402  (the CLI fuzz's strategies)

from trainbridge.cli import main  # noqa: E402

pytestmark = pytest.mark.slow

TIMEOUT = 300  # s per example: a hang, not a slow machine
SETTINGS = settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

MODES_FILE = "position,mode_1,mode_2\n" + "".join(
    f"{x:g},{math.sin(math.pi * x / 25.0):.12g},{math.sin(2 * math.pi * x / 25.0):.12g}\n"
    for x in (0.25 * i for i in range(101)))
TRAIN_FILE = 'name = "t"\npositions = [0.0, 20.0]\nloads = [170e3, 170e3]\n'

BRIDGES = {
    "simply-supported": {"span": 25.0, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01},
    "continuous": {"type": "continuous", "spans": [20.0, 25.0], "mass_per_length": 15000.0,
                   "bending_stiffness": 2e10, "damping": 0.02},
    "modes": {"type": "modes", "file": "m.csv", "frequencies": [5.0, 20.0],
              "modal_masses": [275000.0, 275000.0], "damping": 0.01},
}
NEW_KEYS = {
    "bridge": ["type", "spans", "supports", "file", "torsional_stiffness", "polar_mass_moment",
               "torsion_modes", "half_width", "mass_per_length", "bending_stiffness", "modes",
               "frequencies", "modal_masses"],
    "train": ["eccentricity", "name", "file"],
    "train.second": ["name", "file", "eccentricity", "direction", "offset", "speed_kmh"],
    "output": ["eccentricity", "position"],
}
NEW_VALUES = st.one_of(
    values,
    st.sampled_from(["continuous", "modes", "simply-supported", "m.csv", "t.toml", "same",
                     "opposite", "pinned", "fixed", "hslm-a2", "T.toml", "/etc/passwd"]),
    st.lists(st.sampled_from(["pinned", "fixed", "free"]), max_size=4),
    st.lists(st.floats(0.1, 100.0), min_size=1, max_size=4),
)


@st.composite
def case_texts(draw):
    kind = draw(st.sampled_from(sorted(BRIDGES)))
    tables = {"bridge": dict(BRIDGES[kind]), "train": {"name": "hslm-a4"},
              "speeds": {"values": [300.0]}}
    if draw(st.booleans()):  # torsion, all three keys, then perhaps spoilt
        tables["bridge"].update(torsional_stiffness=1e10, polar_mass_moment=1e5, torsion_modes=1,
                                half_width=6.0)
    if draw(st.booleans()):
        tables["train.second"] = {"name": "hslm-a2", "eccentricity": -2.3}
    for _ in range(draw(st.integers(1, 4))):
        table = draw(st.sampled_from(sorted(NEW_KEYS)))
        key = draw(st.sampled_from(NEW_KEYS[table]))
        t = tables.setdefault(table, {})
        if draw(st.booleans()) and key in t:
            del t[key]
        else:
            t[key] = draw(NEW_VALUES)
    return "\n".join(f"[{name}]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in t.items())
                     for name, t in tables.items())


@contextmanager
def alarm(seconds: int):
    def fire(signum, frame):
        raise TimeoutError(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, fire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def one_line(text: str) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln]
    assert len(lines) == 1, text
    assert lines[0].startswith("trainbridge: error: ") and ": " in lines[0][20:], lines[0]
    assert "Traceback" not in text and "Warning" not in text, text
    return lines[0]


def write_files(folder):
    (folder / "m.csv").write_text(MODES_FILE)
    (folder / "t.toml").write_text(TRAIN_FILE)
    (folder / "T.toml").write_text(TRAIN_FILE)


@SETTINGS
@given(text=case_texts(), command=st.sampled_from(["run", "check"]))
def test_new_keys_on_the_command_line(tmp_path, text, command):
    write_files(tmp_path)
    p = tmp_path / "case.toml"
    p.write_text(text)
    argv = [command, str(p), "--max-work", MAX_WORK] + (["--quiet"] if command == "run" else [])
    out, err = io.StringIO(), io.StringIO()
    with alarm(TIMEOUT), redirect_stdout(out), redirect_stderr(err):
        rc = main(argv)
    assert rc in (0, 2), (rc, err.getvalue())
    if rc == 2:
        one_line(err.getvalue())


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("fuzz-web"))
    status, body = s.json("POST", "/api/uploads")
    assert status == 201
    s.upload_id = body["id"]
    for name, text in (("m.csv", MODES_FILE), ("t.toml", TRAIN_FILE), ("T.toml", TRAIN_FILE)):
        assert s.request("PUT", f"/api/uploads/{s.upload_id}/{name}", text)[0] == 201
    yield s
    s.stop()


ENDPOINTS = ["/api/case/parse", "/api/validate?uploads={u}", "/api/validate?kind=check&uploads={u}",
             "/api/jobs?kind=run&uploads={u}"]


@SETTINGS
@given(text=case_texts(), endpoint=st.sampled_from(ENDPOINTS))
def test_new_keys_on_the_web_api(server, text, endpoint):
    status, headers, raw = server.request("POST", endpoint.format(u=server.upload_id), text,
                                          {"Content-Type": "application/toml"}, timeout=TIMEOUT)
    body = json.loads(raw)
    assert status in (200, 202, 400), (status, body)
    if status == 400:
        line = one_line(body["error"])
        assert body["field"] and line.startswith(f"trainbridge: error: {body['field']}"), body
    if status == 202:  # a job: stop it, only its acceptance is under test
        server.request("POST", f"/api/jobs/{body['id']}/cancel")


@SETTINGS
@given(data=st.binary(max_size=300), endpoint=st.sampled_from(ENDPOINTS))
def test_raw_bytes_on_the_web_api(server, data, endpoint):
    status, _, raw = server.request("POST", endpoint.format(u=server.upload_id), data,
                                    {"Content-Type": "text/plain"}, timeout=TIMEOUT)
    body = json.loads(raw)
    assert status in (200, 202, 400), (status, body)
    if status == 400:
        one_line(body["error"])
    if status == 202:
        server.request("POST", f"/api/jobs/{body['id']}/cancel")
