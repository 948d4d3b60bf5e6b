"""The web server does not compute for clients that left, and stops on SIGTERM (issue 25).

Each test starts its own ``trainbridge serve`` process. "Stops computing" is read off
the process's CPU time (``/proc/PID/stat``), not off wall time: a validation whose
client left must not keep a core busy.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import threading
import time

import pytest
from _web_server import Server

HEAVY = """[bridge]
type = "continuous"
spans = [{spans}]
mass_per_length = 15000.0
bending_stiffness = 5e10
damping = 0.02
modes = 2

[train]
name = "hslm-a1"

[speeds]
values = [300.0]
""".format(spans=", ".join(["24.0"] * 100))
"""The largest continuous deck the cost check lets through: 100 spans x 2 modes (its
modes take tens of seconds to find)."""


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of process ``pid`` [s]."""
    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_stoppable_loops_stop_when_asked():
    from trainbridge.errors import Stopped, stoppable
    from trainbridge.structures.factory import bridge_params, make_bridge

    table = dict(type="continuous", spans=[24.0] * 20, mass_per_length=15000.0,
                 bending_stiffness=5e10, damping=0.02, modes=2)
    stop = threading.Event()
    stop.set()
    with stoppable(stop), pytest.raises(Stopped):
        make_bridge(bridge_params(table))
    with stoppable(threading.Event()):  # not asked: built, and the same as without
        assert make_bridge(bridge_params(table)).frequencies[0] > 0


@pytest.mark.skipif(not os.path.exists("/proc/self/stat"), reason="needs /proc")
def test_validate_stops_when_its_client_leaves(tmp_path):
    server = Server(tmp_path / "data")
    try:
        host, port = server.url.split("//")[1].split(":")
        body = HEAVY.encode()
        sock = socket.create_connection((host, int(port)))
        sock.sendall(b"POST /api/validate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: text/plain\r\n"
                     + f"Content-Length: {len(body)}\r\n\r\n".encode() + body)
        time.sleep(2.0)  # the modes are being found
        sock.close()  # the client leaves
        time.sleep(2.0)  # the server notices within a poll
        before = cpu_seconds(server.proc.pid)
        time.sleep(5.0)
        used = cpu_seconds(server.proc.pid) - before
        assert used < 1.0, f"the server computed {used:.2f} s of CPU in 5 s after its client left"
        status, body = server.json("GET", "/api/health")  # and still answers
        assert status == 200
    finally:
        server.stop()


def test_serve_stops_on_sigterm_while_a_job_runs(tmp_path):
    server = Server(tmp_path / "data")
    try:
        # one long passage (cancel is looked at between passages only): SIM, a fine step
        case = ("[bridge]\nspan = 25.0\nmass_per_length = 22000.0\nfrequency = 6.0\ndamping = 0.01\n"
                "modes = 3\n"
                '[train]\nname = "eurostar"\nmodel = "sim"\n[speeds]\nvalues = [300.0]\n'
                "[analysis]\ntime_step = 2e-6\n")
        status, body = server.post_case("/api/jobs?kind=run", case)
        assert status == 202, body
        deadline = time.time() + 60
        while time.time() < deadline:
            status, job = server.json("GET", f"/api/jobs/{body['id']}")
            if job["status"] != "queued":
                break
            time.sleep(0.2)
        assert job["status"] == "running", job
        # open requests too: a run waiting for its rows, a client following the job's events,
        # a validation finding the modes of a large deck
        for path, method, data in (("/api/run", "POST", case), (f"/api/jobs/{body['id']}/events", "GET", None),
                                   ("/api/validate", "POST", HEAVY)):
            threading.Thread(target=_quietly, args=(server, method, path, data), daemon=True).start()
        time.sleep(2.0)
        server.proc.send_signal(signal.SIGTERM)
        try:
            server.proc.wait(timeout=15)  # seconds, not the job's minutes
        except subprocess.TimeoutExpired:
            pytest.fail("trainbridge serve did not stop within 15 s of SIGTERM")
    finally:
        server.stop()


def _quietly(server, method, path, data):
    try:
        server.request(method, path, data, {"Content-Type": "text/plain"}, timeout=120)
    except Exception:  # noqa: BLE001  (the server went away: expected)
        pass
