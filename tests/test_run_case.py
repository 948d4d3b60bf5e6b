"""trainbridge.run_case: the API behind `trainbridge run`; its to_dict() is the --json object."""

from __future__ import annotations

import csv
import json

from _cli import run_trainbridge
from _contract import FORCE_FIELDS_SPEC, ROW_FIELDS_SPEC

import trainbridge as tb

CASE = """
[bridge]
span = 18.7
mass_per_length = 11500.0
frequency = 7.0
damping = 0.01

[train]
name = ["hslm-a1", "hslm-a4"]
model = "tlm"

[speeds]
values = [200.0, 250.0]

[output]
forces = true  # the rows of the contract with the load effects (on by default; given here)
"""


def test_run_case_to_dict_is_the_cli_json(write_case):
    path = write_case(CASE)
    proc = run_trainbridge("run", path, "--json", "--quiet")
    assert proc.returncode == 0, proc.stderr
    res = tb.run_case(path)
    assert res.to_dict() == json.loads(proc.stdout)
    assert tb.run_case(tb.load_case(path)).to_dict() == res.to_dict()  # a Case as well as a path


def test_run_case_from_a_parsed_table():
    import tomllib

    res = tb.run_case(tomllib.loads(CASE))
    assert [list(r) for r in res.rows] == [ROW_FIELDS_SPEC + FORCE_FIELDS_SPEC] * 4
    assert [(r["train"], r["speed_kmh"]) for r in res.rows] == [
        (t, v) for t in ("hslm-a1", "hslm-a4") for v in (200.0, 250.0)
    ]


def test_sweep_to_csv_round_trips(write_case, tmp_path):
    res = tb.run_case(write_case(CASE))
    out = tmp_path / "rows.csv"
    res.to_csv(out)
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ROW_FIELDS_SPEC + FORCE_FIELDS_SPEC
    for got, want in zip(rows, res.rows):
        assert got["train"] == want["train"]
        for k in ROW_FIELDS_SPEC[1:]:
            assert float(got[k]) == want[k]  # every digit written
