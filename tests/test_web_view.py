"""``/api/case/view``, ``/api/case/schema`` and the history at a chosen reading point.

The drawn bridge is checked against closed forms: a simply supported beam's first mode
is a half sine at the case's frequency, uniform torsion with fork supports has
``f_j = j / (2 L) sqrt(GJ / I_p)`` and a half-sine rotation; supports and reading points
are where the case puts them.
"""

from __future__ import annotations

import math
import time

import pytest
from _web_server import Server

TORSION = """[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
modes = 2
torsional_stiffness = 1.46e10
polar_mass_moment = 112500.0
torsion_modes = 2
half_width = 6.0

[train]
name = "hslm-a1"
eccentricity = 2.2

[speeds]
values = [250.0]

[output]
positions = [0.25, 0.5]
eccentricity = -2.2
"""

THREE_SPAN = """[bridge]
type = "continuous"
spans = [15.0, 20.0, 15.0]
mass_per_length = 12000.0
bending_stiffness = 2.0e10
supports = ["pinned", "pinned", "pinned", "fixed"]

[check]
line_speed_kmh = 200.0
deck = "prestressed-concrete"
track = "ballasted"
"""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("web-view"))
    yield s
    s.stop()


def test_torsion_deck_view_has_its_lines_points_and_closed_form_modes(server):
    status, v = server.post_case("/api/case/view", TORSION)
    assert status == 200, v
    L = 25.0
    assert v["length"] == L and v["spans"] == [L] and v["half_width"] == 6.0
    assert [(s["x"], s["kind"]) for s in v["supports"]] == [(0.0, "pinned"), (L, "pinned")]
    assert v["lines"] == [{"name": "train", "eccentricity": 2.2}, {"name": "reading line", "eccentricity": -2.2}]
    assert v["points"] == [{"position": 0.25, "x": 6.25}, {"position": 0.5, "x": 12.5}]
    kinds = [(m["kind"], m["number"]) for m in v["modes"]]
    assert kinds == [("bending", 1), ("bending", 2), ("torsion", 1), ("torsion", 2)]
    assert v["modes"][0]["frequency"] == pytest.approx(6.0, rel=1e-12)
    assert v["modes"][1]["frequency"] == pytest.approx(24.0, rel=1e-9)  # n^2 f1 for a simply supported beam
    for j, m in enumerate(v["modes"][2:], start=1):
        assert m["frequency"] == pytest.approx(j / (2 * L) * math.sqrt(1.46e10 / 112500.0), rel=1e-9)
    for i, (kind, n) in enumerate(kinds):  # half sines: shape / sin(n pi x / L) is one constant
        ratios = [y / math.sin(n * math.pi * x / L) for x, y in zip(v["x"], v["shapes"][i])
                  if abs(math.sin(n * math.pi * x / L)) > 0.1]
        assert max(ratios) == pytest.approx(min(ratios), rel=1e-9), kind


def test_continuous_deck_view_puts_supports_at_the_span_ends(server):
    status, v = server.post_case("/api/case/view", THREE_SPAN)
    assert status == 200, v
    assert v["type"] == "continuous" and v["length"] == 50.0
    assert v["spans"] == [15.0, 20.0, 15.0]
    assert [(s["x"], s["kind"]) for s in v["supports"]] == [(0.0, "pinned"), (15.0, "pinned"), (35.0, "pinned"),
                                                            (50.0, "fixed")]
    i = v["x"].index(15.0)
    assert all(abs(shape[i]) < 1e-9 for shape in v["shapes"])  # every mode is still over a support
    assert v["points"] == [{"position": 0.5, "x": 25.0}]
    # the check reads each span at its quarter points when [check] gives no positions
    quarters = [a + f * (b - a) for a, b in ((0.0, 15.0), (15.0, 35.0), (35.0, 50.0)) for f in (0.25, 0.5, 0.75)]
    assert [p["x"] for p in v["check_points"]] == pytest.approx(quarters, abs=1e-12)
    assert [p["position"] for p in v["check_points"]] == pytest.approx([x / 50.0 for x in quarters], abs=1e-12)
    # [check] positions are drawn where they are
    status, w = server.post_case("/api/case/view", THREE_SPAN + "positions = [0.2, 0.6]\n")
    assert status == 200, w
    assert [(p["position"], p["x"]) for p in w["check_points"]] == [(0.2, pytest.approx(10.0)),
                                                                    (0.6, pytest.approx(30.0))]
    # one simply supported span without [check]: the check reads it at the case's one position
    _, t = server.post_case("/api/case/view", TORSION.replace("positions = [0.25, 0.5]", "position = 0.3"))
    assert t["check_points"] == [{"position": pytest.approx(0.3), "x": pytest.approx(7.5)}]


def test_view_of_a_bad_case_names_the_field(server):
    status, body = server.post_case("/api/case/view", THREE_SPAN.replace("[15.0, 20.0, 15.0]", "[15.0, -20.0, 15.0]"))
    assert status == 400 and body["field"].startswith("bridge.spans")


def test_schema_describes_every_table_with_units(server):
    status, s = server.json("GET", "/api/case/schema")
    assert status == 200
    assert {"bridge", "train", "speeds", "output", "analysis", "track", "check"} <= set(s["properties"])
    types = {t["properties"]["type"]["const"]: t for t in s["properties"]["bridge"]["oneOf"]}
    assert {"simply-supported", "continuous", "modes"} <= set(types)
    span = types["simply-supported"]["properties"]["span"]
    assert "unit" in str(span) and "description" in str(span)


def test_history_at_a_chosen_reading_point_in_metres(server):
    status, job = server.json("POST", "/api/jobs?kind=run", TORSION, {"Content-Type": "application/toml"})
    assert status == 202
    for _ in range(600):
        status, run = server.json("GET", f"/api/jobs/{job['id']}")
        if run["status"] in ("done", "failed"):
            break
        time.sleep(0.5)
    assert run["status"] == "done", run
    status, h = server.json("GET", f"/api/jobs/{job['id']}/history?train=hslm-a1&speed_kmh=250&position=0.25")
    assert status == 200, h
    assert (h["position"], h["position_m"], h["length"]) == (0.25, 6.25, 25.0)
    rows = [r for r in run["result"]["results"] if r["train"] == "hslm-a1"]
    # the history's maximum at 0.25 L is at most the row's maximum over both reading points
    assert max(abs(a) for a in h["acceleration"]) <= rows[0]["max_acceleration"] * (1 + 1e-9)
    status, body = server.json("GET", f"/api/jobs/{job['id']}/history?train=hslm-a1&speed_kmh=250&position=0.3")
    assert status == 400 and body["field"] == "position"


def test_second_train_is_drawn_on_its_own_track(server):
    text = TORSION.replace("[speeds]", '[train.second]\nname = "hslm-a1"\neccentricity = -2.2\n\n[speeds]')
    text = text.replace("[output]\npositions = [0.25, 0.5]\neccentricity = -2.2", "[output]\npositions = [0.25, 0.5]")
    status, v = server.post_case("/api/case/view", text)
    assert status == 200, v
    assert v["lines"] == [{"name": "train", "eccentricity": 2.2}, {"name": "second train", "eccentricity": -2.2}]
