"""``trainbridge check``: JSON contract of SPEC §10, HTML report, bad input (exit 2, one line)."""

import json

import pytest
from _cli import run_trainbridge
from _contract import CHECK_KEYS_SPEC

from trainbridge.cli import main
from trainbridge.codes import en1991_2

CASE = """
[bridge]
span = 15.0
mass_per_length = 15000.0
frequency = 5.0
{damping}

[check]
line_speed_kmh = 250.0
deck = "prestressed-concrete"
track = "ballasted"
"""

KEYS = CHECK_KEYS_SPEC  # SPEC §10, written out in tests/_contract.py


def _case(tmp_path, text=None, damping=""):
    p = tmp_path / "case.toml"
    p.write_text(text if text is not None else CASE.format(damping=damping))
    return p


@pytest.mark.slow
def test_json_contract(tmp_path, capsys):
    p = _case(tmp_path)
    assert main(["check", str(p), "--json", "--speed-step", "5"]) == 0
    out = capsys.readouterr().out
    d = json.loads(out)  # exactly one JSON object on stdout
    assert list(d) == KEYS + ["trains", "modes_source", "positions_m"]  # SPEC §10 keys in order, then SPEC §13's
    assert d["damping"] == pytest.approx(en1991_2.design_damping("prestressed-concrete", 15.0))
    # 3 modes: cut-off max(30 Hz, 1.5 n0, n3) = 45 Hz = 9 n0; 300 km/h = 1.2 x line speed
    assert d["modes"] == 3 and d["max_speed_kmh"] == pytest.approx(300.0)
    assert d["acceleration_limit"] == 3.5
    assert d["governing_train"].startswith("hslm-a")
    assert d["pass"] == all(c["pass"] for c in d["checks"])
    names = [c["name"] for c in d["checks"]]
    assert names == ["deck_acceleration", "dynamic_factor", "frequency_lower_limit", "frequency_upper_limit",
                     "lm71_deflection"]
    assert d["checks"][0]["value"] == d["max_acceleration"]
    assert d["checks"][1]["value"] == pytest.approx(1 + d["phi_dyn"])


def test_given_damping_and_text_output(tmp_path, capsys):
    p = _case(tmp_path, damping="damping = 0.03")
    assert main(["check", str(p), "--json", "--speed-step", "10"]) == 0
    assert json.loads(capsys.readouterr().out)["damping"] == 0.03
    assert main(["check", str(p), "--speed-step", "10", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "verdict:" in text and "deck_acceleration" in text


@pytest.mark.slow
def test_report_file(tmp_path, capsys):
    p = _case(tmp_path)
    rep = tmp_path / "report.html"
    assert main(["check", str(p), "--report", str(rep), "--json", "--speed-step", "10"]) == 0
    html = rep.read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>") and "data:image/png;base64," in html
    assert json.loads(capsys.readouterr().out)["max_speed_kmh"] == pytest.approx(300.0)


@pytest.mark.parametrize(
    "text, field",
    [
        (CASE.format(damping="").replace('deck = "prestressed-concrete"', 'deck = "wood"'), "check.deck"),
        (CASE.format(damping="").replace('track = "ballasted"', 'track = "slab"'), "check.track"),
        (CASE.format(damping="").replace("line_speed_kmh = 250.0", "line_speed_kmh = -5.0"), "check.line_speed_kmh"),
        (CASE.format(damping="").replace("line_speed_kmh = 250.0\n", ""), "check.line_speed_kmh"),
        (CASE.format(damping="damping = 1.5"), "bridge.damping"),
        (CASE.format(damping="").split("[check]")[0], "check"),
        (CASE.format(damping="spam = 1"), "bridge.spam"),
        (CASE.format(damping="") + "\n[output]\nposition = 0.0\n", "output.position"),
        (CASE.format(damping="").replace("span = 15.0", "span = 5.0").replace("frequency = 5.0", "frequency = 20.0"),
         "train.hslm_b_forces"),
        (CASE.format(damping="") + 'trains = ["tgv-x"]\n', "check.trains"),
        (CASE.format(damping="") + "positions = [0.5, 1.0]\n", "check.positions"),
        (CASE.format(damping="") + 'comfort = "yes"\n', "check.comfort"),
        (CASE.format(damping="") + 'comfort_level = "great"\n', "check.comfort_level"),
        (CASE.format(damping="") + "comfort_deflection_ratio = -1.0\n", "check.comfort_deflection_ratio"),
    ],
)
def test_bad_input_one_line_exit_2(tmp_path, capsys, text, field):
    p = _case(tmp_path, text)
    assert main(["check", str(p), "--json"]) == 2
    err = capsys.readouterr()
    assert err.out == ""
    lines = err.err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in err.err


def test_bad_speed_step_and_missing_file(tmp_path, capsys):
    p = _case(tmp_path)
    assert main(["check", str(p), "--speed-step", "0"]) == 2
    assert "--speed-step" in capsys.readouterr().err
    assert main(["check", str(tmp_path / "nope.toml")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


@pytest.mark.slow
def test_console_script_subprocess(tmp_path):
    p = _case(tmp_path)
    r = run_trainbridge("check", p, "--json", "--speed-step", "20")
    assert r.returncode == 0, r.stderr
    assert list(json.loads(r.stdout)) == KEYS + ["trains", "modes_source", "positions_m"]
    bad = run_trainbridge("check", tmp_path / "x.toml")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "Traceback" not in bad.stderr


def test_case_keys_hslm_b_real_trains_sleepers(tmp_path, capsys):
    """[train] hslm_b_* for a 5 m span, [check] trains, [track] sleepers reach the check."""
    text = (CASE.format(damping="").replace("span = 15.0", "span = 5.0").replace("frequency = 5.0", "frequency = 20.0")
            + 'trains = ["ice2"]\ncomfort_deflection_ratio = 1200.0\n'
            + '\n[train]\nname = "hslm-b"\nhslm_b_forces = 10\nhslm_b_spacing = 3.0\n'
            + '\n[track]\nload_distribution = "sleepers"\n')
    p = _case(tmp_path, text)
    assert main(["check", str(p), "--json", "--speed-step", "25"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["trains"] == ["hslm-b", "ice2"]
    assert "comfort_deflection" in [c["name"] for c in d["checks"]]
    from trainbridge.analysis.check import check
    from trainbridge.io.case import load_case

    r = check(load_case(p, command="check"), speed_step_kmh=25.0, history=False)
    assert "three sleepers" in r.info["load_distribution"] and r.info["hslm_b"] == [10, 3.0]
    assert r.damping > 0 and "[train]" not in r.info["ignored_tables"]
