"""Fatigue: rainflow and Miner of constructed stress histories checked by hand, the
EN 1993-1-9 curve written out here, the [fatigue] table's refusals, the command."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from trainbridge.analysis.fatigue import (
    equivalent_stress_range,
    fatigue_spec_from_table,
    miner_damage,
    rainflow,
    reversals,
)
from trainbridge.errors import InputError

SRC = str(Path(__file__).resolve().parents[1] / "src")


def en1993_endurance(S, dsc):
    """N(S) of EN 1993-1-9 Fig. 7.1 written out: m = 3 to 5e6, m = 5 to 1e8, cut-off below."""
    sd = dsc * (2 / 5) ** (1 / 3)  # constant-amplitude limit at 5e6 cycles
    sl = sd * (5 / 100) ** (1 / 5)  # cut-off at 1e8 cycles
    if S >= sd:
        return 2e6 * (dsc / S) ** 3
    if S >= sl:
        return 5e6 * (sd / S) ** 5
    return np.inf


def test_rainflow_of_a_constructed_history_by_hand():
    # reversals 0, 100, 20, 60, 0: the inner pair (20, 60) closes one cycle of 40
    # (|20-60| <= |100-20| and <= |60-0|); the residue 0, 100, 0 gives two half cycles of 100
    y = np.array([0.0, 50.0, 100.0, 60.0, 20.0, 40.0, 60.0, 60.0, 30.0, 0.0])
    assert reversals(y).tolist() == [0.0, 100.0, 20.0, 60.0, 0.0]
    S, n = rainflow(y)
    pairs = sorted(zip(S.tolist(), n.tolist()))
    assert pairs == [(40.0, 1.0), (100.0, 0.5), (100.0, 0.5)]
    D = miner_damage(S, n, 71.0)
    by_hand = 1 / en1993_endurance(40.0, 71.0) + 2 * 0.5 / en1993_endurance(100.0, 71.0)
    assert D == pytest.approx(by_hand, rel=1e-9)
    # 1 / (2e6 (71/100)^3) + 1 / (5e6 (52.313/40)^5), the numbers: 1.3970e-6 + 5.2274e-8
    assert D == pytest.approx(1.3970e-6 + 5.2274e-8, rel=1e-3)


def test_ranges_below_the_cut_off_do_no_damage():
    y = 10.0 * np.sin(np.linspace(0, 40 * np.pi, 4001))  # 20 cycles of 20 N/mm2 < 28.7 (cut-off of 71)
    S, n = rainflow(y)
    # reversals 0, 10, -10, ..., 10, -10, 0: 19 closed cycles of 20, residue 0, 10, -10, 0
    # gives half cycles of 10, 20 and 10
    big = np.isclose(S, 20.0, rtol=1e-6)
    assert n[big].sum() == pytest.approx(19.5) and n[~big].sum() == pytest.approx(1.0)
    assert miner_damage(S, n, 71.0) == 0.0


def test_equivalent_stress_range_inverts_the_curve():
    for S in (90.0, 45.0):  # one range on each slope
        D = 2e6 / en1993_endurance(S, 71.0)
        assert equivalent_stress_range(D, 71.0) == pytest.approx(S, rel=1e-9)
    assert equivalent_stress_range(0.0, 71.0) == 0.0


TABLE = {"traffic": [{"train": "fatigue-3", "per_day": 5, "speed_kmh": 250.0}, {"train": "fatigue-1", "per_day": 12}],
         "design_life_years": 100, "section_modulus": 0.25, "detail_category": 71.0}


def test_spec_takes_the_type_speed_when_none_given():
    spec = fatigue_spec_from_table(TABLE)
    assert [t.speed_kmh for t in spec.traffic] == [250.0, 200.0]


@pytest.mark.parametrize("change, field", [
    ({"section_modulus": None}, "fatigue.section_modulus"),
    ({"detail_category": None}, "fatigue.detail_category"),
    ({"traffic": [{"train": "fatigue-3", "per_day": -1}]}, "fatigue.traffic[0].per_day"),
    ({"traffic": [{"train": "hslm-a1", "per_day": 1}]}, "fatigue.traffic[0].speed_kmh"),
    ({"traffic": [{"train": "nope", "per_day": 1}]}, "fatigue.traffic[0].train"),
    ({"section_modulus": -0.1}, "fatigue.section_modulus"),
    ({"colour": 1}, "fatigue.colour"),
])
def test_bad_fatigue_tables_name_the_field(change, field):
    table = {**TABLE, **change}
    table = {k: v for k, v in table.items() if v is not None}
    with pytest.raises(InputError) as e:
        fatigue_spec_from_table(table)
    assert e.value.field == field


CASE = """
[bridge]
span = 25.0
mass_per_length = 15000.0
bending_stiffness = 3.0e10
damping = 0.01
modes = 3
[output]
position = 0.5
[fatigue]
traffic = [{ train = "fatigue-3", per_day = 5, speed_kmh = 250.0 }, { train = "fatigue-9", per_day = 20 }]
design_life_years = 100
section_modulus = SECTION
detail_category = 71.0
"""


def _run(tmp_path, text, *args):
    p = tmp_path / "case.toml"
    p.write_text(text)
    return subprocess.run([sys.executable, "-m", "trainbridge", "fatigue", str(p), *args],
                          capture_output=True, text=True, check=False, env={"PYTHONPATH": SRC, "PATH": "/usr/bin:/bin"})


def test_fatigue_command_json_adds_up(tmp_path):
    out = _run(tmp_path, CASE.replace("SECTION", "0.08"), "--json", "--report", str(tmp_path / "r.html"))
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert {"damage", "damage_per_year", "equivalent_stress_range", "governing_train", "trains",
            "lambda_method"} <= set(r)
    per_year = 365 * sum(t["per_day"] * t["damage_per_passage"] for t in r["trains"])
    assert r["damage_per_year"] == pytest.approx(per_year, rel=1e-12)
    assert r["damage"] == pytest.approx(100 * per_year, rel=1e-12)
    assert r["damage"] > 0.0 and r["governing_train"] in ("fatigue-3", "fatigue-9")
    assert [t["speed_kmh"] for t in r["trains"]] == [250.0, 120.0]
    # the largest range is at least the static stress of one 200 kN axle at midspan,
    # P L / 4 / W (the power car of type 3 puts two of them on the 25 m deck)
    assert max(t["max_stress_range"] for t in r["trains"]) > 200e3 * 25 / 4 / 0.08 / 1e6
    # 2e6 cycles of the equivalent range on the curve written out here give the damage
    assert 2e6 / en1993_endurance(r["equivalent_stress_range"], 71.0) == pytest.approx(r["damage"], rel=1e-9)
    assert (tmp_path / "r.html").read_text().startswith("<!DOCTYPE html>")


@pytest.mark.parametrize("edit, field", [
    (lambda s: s.replace("section_modulus = SECTION\n", ""), "fatigue.section_modulus"),
    (lambda s: s.replace("per_day = 20", "per_day = -2"), "fatigue.traffic[1].per_day"),
    (lambda s: s + '[speeds]\nvalues = [200.0]\n', "speeds"),
    (lambda s: s + '[train]\nname = "eurostar"\n', "train.name"),
    (lambda s: s + '[train]\nmodel = "sim"\n', "fatigue.traffic[0].train"),  # no suspension data
])
def test_fatigue_command_refuses_bad_cases_in_one_line(tmp_path, edit, field):
    out = _run(tmp_path, edit(CASE).replace("SECTION", "0.08"))
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and field in out.stderr and "Traceback" not in out.stderr
