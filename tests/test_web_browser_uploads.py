"""Real cases uploaded into the page keep every key and give the command line's numbers.

A torsion case (torsional_stiffness, polar_mass_moment, torsion_modes, train.eccentricity,
several reading points) and a two-span case ([output] positions, [check] trains and
positions): each is uploaded with *Upload TOML*, must show every key in a field (none
kept aside, none dropped), and its run and check in the page must equal what
``trainbridge run --json`` / ``trainbridge check --json`` print for the same file.
"""

from __future__ import annotations

import json
import tomllib

import pytest
from _cli import run_trainbridge
from _web_browser import JOB_MS, browser, open_page, run_and_wait, upload_case, wait_status
from _web_server import Server

TORSION = """
[bridge]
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
model = "moving-loads"
eccentricity = 2.2

[speeds]
values = [250.0, 300.0]

[output]
positions = [0.25, 0.5]
"""

TWO_SPAN = """
[bridge]
type = "continuous"
spans = [12.5, 12.5]
mass_per_length = 14000.0
bending_stiffness = 1.2e10
supports = ["pinned", "pinned", "pinned"]
damping = 0.02
modes = 4

[train]
name = ["hslm-a1", "ice2"]

[speeds]
start = 200.0
stop = 300.0
step = 50.0

[output]
positions = [0.25, 0.5, 0.75]

[check]
line_speed_kmh = 160.0
deck = "prestressed-concrete"
track = "ballasted"
trains = ["ice2", "eurostar"]
positions = [0.25, 0.75]
"""

CHECK_STEP = 20.0
"""Speed step of the checks here [km/h], coarse to keep the test short (the same for the CLI)."""


def field(path: str) -> str:
    return "#f-" + path.replace(".", "-").replace("_", "-")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("web-uploads"))
    yield s
    s.stop()


def cli_json(tmp_path, text, *args):
    case = tmp_path / "case.toml"
    case.write_text(text)
    out = run_trainbridge(*args, case, "--json", timeout=900)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_torsion_upload_keeps_every_key_and_runs_as_the_cli(server, tmp_path):
    with browser() as b:
        page = open_page(b, server.url)
        upload_case(page, TORSION, "torsion.toml")
        assert page.is_hidden("#kept")  # every key has its field
        shown = {p: page.input_value(field(p)) for p in (
            "bridge.torsional_stiffness", "bridge.polar_mass_moment", "bridge.torsion_modes",
            "bridge.half_width", "train.eccentricity", "output.positions")}
        assert wait_status(page).startswith("Valid: 2 passages")
        # the note stays after the validation
        assert page.inner_text("#upload-note") == "Read torsion.toml: 14 keys on the form."
        download = page.evaluate("caseToml()")
        lines = page.evaluate("[...document.querySelectorAll('#deck-drawing .line-label')].map(t => t.textContent)")
        modes = page.evaluate("document.getElementById('plot-modes').data.map(t => t.name)")
        run_and_wait(page)
        rows = page.evaluate("state.current.result.results")
        assert not page.errors
    assert shown == {"bridge.torsional_stiffness": "14600000000", "bridge.polar_mass_moment": "112500",
                     "bridge.torsion_modes": "2", "bridge.half_width": "6", "train.eccentricity": "2.2",
                     "output.positions": "0.25, 0.5"}
    assert tomllib.loads(download) == tomllib.loads(TORSION)
    assert lines == ["train: e = 2.2 m"]
    assert sum("bending" in n for n in modes) == 2 and sum("torsion" in n for n in modes) == 2
    assert rows == cli_json(tmp_path, TORSION, "run")["results"]


def test_two_span_upload_keeps_every_key_and_checks_as_the_cli(server, tmp_path):
    with browser() as b:
        page = open_page(b, server.url)
        upload_case(page, TWO_SPAN, "two_span.toml")
        assert page.is_hidden("#kept")
        shown = {p: page.input_value(field(p)) for p in (
            "bridge.spans", "bridge.supports", "output.positions", "check.trains", "check.positions")}
        assert wait_status(page).startswith("Valid: 6 passages")
        assert tomllib.loads(page.evaluate("caseToml()")) == tomllib.loads(TWO_SPAN)
        supports = page.evaluate("[...document.querySelectorAll('#deck-drawing .support')]"
                                 ".map(g => [g.dataset.x, g.getAttribute('class')])")
        run_and_wait(page)
        rows = page.evaluate("state.current.result.results")
        page.fill("#check-step", f"{CHECK_STEP:g}")
        run_and_wait(page, "#check")
        page.wait_for_selector("#verdict", timeout=JOB_MS)
        check = page.evaluate("state.current.result")
        glance = page.inner_text("#check-glance")
        status = page.inner_text("#case-status")
        assert not page.errors
    assert shown == {"bridge.spans": "12.5, 12.5", "bridge.supports": "pinned, pinned, pinned",
                     "output.positions": "0.25, 0.5, 0.75", "check.trains": "ice2, eurostar",
                     "check.positions": "0.25, 0.75"}
    assert supports == [["0", "support pinned"], ["12.5", "support pinned"], ["25", "support pinned"]]
    assert rows == cli_json(tmp_path, TWO_SPAN, "run")["results"]
    cli = cli_json(tmp_path, TWO_SPAN, "check", "--speed-step", CHECK_STEP)
    assert check == cli
    assert {"ice2", "eurostar"} <= set(check["trains"])
    assert "reading points x = 6.25, 12.5, 18.75 m" in glance  # [check] and [output] positions together
    phi = float(f"{cli['phi_dyn']:.4g}")
    assert f"φ'dyn = {phi:g}" in glance
    assert "damping used: 0.02, given in the case" in glance
    assert status.startswith("Valid: 6 passages")  # the run case stays a run case after the check
