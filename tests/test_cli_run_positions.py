"""`trainbridge run` at several output points: where each maximum occurs (table and JSON), and
the deck twist column of a deck with torsion.

The reference for the point of the maximum is two runs of the same case, one per point, each
reading a single point: the point of the larger of their maxima.
"""

from __future__ import annotations

import json

import pytest

from trainbridge.cli import main

CASE = """
[bridge]
span = 20.0
mass_per_length = 15000.0
frequency = 5.0
damping = 0.01
modes = 3
{torsion}
[train]
name = ["hslm-a1", "hslm-a5"]
model = "moving-loads"
{eccentricity}
[speeds]
values = [250.0, 290.0]

[output]
{output}
"""

TORSION = "torsional_stiffness = 1.46e10\npolar_mass_moment = 112500.0\ntorsion_modes = 2"


def _run(tmp_path, capsys, output, *args, torsion="", eccentricity=""):
    p = tmp_path / "case.toml"
    p.write_text(CASE.format(output=output, torsion=torsion, eccentricity=eccentricity))
    assert main(["run", str(p), "--quiet", *args]) == 0
    return capsys.readouterr().out


def test_json_rows_give_the_point_of_the_largest_acceleration(tmp_path, capsys):
    many = json.loads(_run(tmp_path, capsys, "positions = [0.25, 0.5]", "--json"))["results"]
    one = {f: json.loads(_run(tmp_path, capsys, f"position = {f}", "--json"))["results"] for f in (0.25, 0.5)}
    assert "position_of_max_acceleration" not in one[0.5][0]  # one point: no position key
    for k, row in enumerate(many):
        best = max((0.25, 0.5), key=lambda f: one[f][k]["max_acceleration"])
        assert row["position_of_max_acceleration"] == best
        assert row["max_acceleration_position"] == best  # the older name, kept
        assert row["max_acceleration"] == pytest.approx(one[best][k]["max_acceleration"], rel=1e-12)


def test_table_shows_where_each_maximum_occurs(tmp_path, capsys):
    rows = json.loads(_run(tmp_path, capsys, "positions = [0.25, 0.5]", "--json"))["results"]
    text = _run(tmp_path, capsys, "positions = [0.25, 0.5]")
    lines = text.splitlines()
    assert lines[0].split()[:7] == ["train", "speed", "max", "w", "at", "max", "a"]
    assert "[m]" in lines[1]
    for r, line in zip(rows, lines[3:]):
        cols = line.split()
        assert float(cols[3]) == pytest.approx(20.0 * r["max_displacement_position"], abs=1e-3)
        assert float(cols[5]) == pytest.approx(20.0 * r["max_acceleration_position"], abs=1e-3)
    assert "largest acceleration" in text and " m/s2 at x = " in text
    single = _run(tmp_path, capsys, "position = 0.5")
    assert " at " not in single.splitlines()[0]


def test_table_shows_the_deck_twist(tmp_path, capsys):
    kw = dict(torsion=TORSION, eccentricity="eccentricity = 2.2")
    rows = json.loads(_run(tmp_path, capsys, "position = 0.5", "--json", **kw))["results"]
    text = _run(tmp_path, capsys, "position = 0.5", **kw)
    lines = text.splitlines()
    assert "twist" in lines[0].split() and "[mm/3m]" in lines[1]
    col = lines[0].split().index("twist") - 2  # "max w" and "max a" are two words each in the head
    for r, line in zip(rows, lines[3:]):
        assert r["max_twist"] > 0.0
        assert float(line.split()[col]) == pytest.approx(1e3 * r["max_twist"], abs=1e-4)
    assert "largest deck twist" in text
