"""`trainbridge run`: the JSON contract of SPEC §8, table, history, plot, bad input (exit 2)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from _cli import run_trainbridge
from _cli_run_reference import CASE_MAXIMA, RTOL, SWEEP_GOVERNING
from _contract import FORCE_FIELDS_SPEC, ROW_FIELDS_SPEC

from trainbridge.cli import main

CASE = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
modes = 3

[train]
name = ["hslm-a1", "hslm-a8"]
model = "tlm"

[speeds]
start = 300.0
stop = 310.0
step = 5.0

[output]
forces = true  # the rows of the contract with the load effects (on by default; given here)
"""

FIELDS = ROW_FIELDS_SPEC + FORCE_FIELDS_SPEC  # SPEC §8 + §10 + §16, written out in tests/_contract.py


def _run(args, capsys):
    code = main(["run", *map(str, args)])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_contract(write_case, capsys):
    code, out, err = _run([write_case(CASE), "--json"], capsys)
    assert code == 0
    data = json.loads(out)  # stdout holds the JSON object and nothing else
    assert list(data) == ["model", "results"]
    assert data["model"] == "moving-loads"
    rows = data["results"]
    assert [(r["train"], r["speed_kmh"]) for r in rows] == [
        (t, v) for t in ("hslm-a1", "hslm-a8") for v in (300.0, 305.0, 310.0)
    ]
    for r in rows:
        assert list(r) == FIELDS
        assert (r["max_displacement"], r["max_acceleration"]) == pytest.approx(CASE_MAXIMA[(r["train"], r["speed_kmh"])], rel=RTOL)  # noqa: E501
        assert (
            r["min_contact_force_ratio"],
            r["max_contact_force_ratio"],
            r["min_contact_force_axle"],
        ) == (1.0, 1.0, 1)
        assert r["min_contact_force_ratio_filtered"] == 1.0 and r["lift_off_duration"] == 0.0
        assert isinstance(r["min_contact_force_axle"], int)


def test_json_matches_python_api(write_case, capsys):
    """The CLI is a thin layer: same numbers as trainbridge.sweep."""
    import trainbridge as tb
    from trainbridge.io.case import load_case

    p = write_case(CASE)
    _, out, _ = _run([p, "--json"], capsys)
    c = load_case(p)
    res = tb.sweep(
        c.bridge, ["hslm-a1", "hslm-a8"], c.speeds, "moving-loads", c.options, progress=False
    )
    assert json.loads(out)["results"] == json.loads(json.dumps(res.to_json_dict()["results"]))
    assert res.max_acceleration.shape == (2, 3)
    assert res.governing_train == "hslm-a8"  # 1.334 m/s2 at 300 km/h against 0.594 (CASE_MAXIMA)
    assert np.allclose(res.envelope_acceleration, [CASE_MAXIMA[("hslm-a8", v)][1] for v in (300.0, 305.0, 310.0)], rtol=RTOL)  # noqa: E501


def test_table_output(write_case, capsys):
    code, out, _ = _run([write_case(CASE)], capsys)
    assert code == 0
    assert "[km/h]" in out and "[m/s2]" in out and "[mm]" in out
    assert "hslm-a8" in out and "largest acceleration" in out


def test_history_csv_and_plot(write_case, tmp_path, capsys):
    hist = tmp_path / "h.csv"
    png = tmp_path / "e.png"
    code, out, err = _run(
        [
            write_case(CASE),
            "--json",
            "--history",
            hist,
            "--speed",
            305,
            "--train",
            "hslm-a8",
            "--plot",
            png,
            "--quiet",
        ],
        capsys,
    )
    assert code == 0 and err == ""
    json.loads(out)
    with open(hist) as fh:
        rows = list(csv.reader(fh))
    # no contact forces for TLM; the load effects at the reading point (SPEC §16)
    assert rows[0] == ["time_s", "displacement_m", "acceleration_m_s2", "bending_moment_Nm", "shear_force_N"]
    t = np.array([float(r[0]) for r in rows[1:]])
    a = np.array([float(r[2]) for r in rows[1:]])
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    data = json.loads(out)["results"]
    ref = next(r for r in data if r["train"] == "hslm-a8" and r["speed_kmh"] == 305.0)
    # the sampled history against the sweep's exact maxima: within the 2e-3 that the fast
    # path keeps against finely sampled histories (test_moving_loads); measured 1.1e-4
    assert np.abs(a).max() == pytest.approx(ref["max_acceleration"], rel=2e-3)
    moment = np.array([float(r[3]) for r in rows[1:]])
    assert moment.max() == pytest.approx(ref["max_bending_moment"], rel=2e-3)  # sampled vs the sweep's extrema
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_history_needs_a_speed_when_several(write_case, tmp_path, capsys):
    code, out, err = _run([write_case(CASE), "--history", tmp_path / "h.csv"], capsys)
    assert code == 2
    assert err.count("\n") == 1 and "--speed" in err


@pytest.mark.parametrize(
    "old, new, words",
    [
        ("span = 25.0", "span = -25.0", "bridge.span"),
        ("damping = 0.01", "damping = 1.5", "bridge.damping"),
        ("frequency = 6.0", "frequency = nan", "bridge.frequency"),
        ('name = ["hslm-a1", "hslm-a8"]', 'name = "tgv"', "train.name"),
        ("step = 5.0", "step = 0.0", "speeds.step"),
        ("stop = 310.0", "stop = 200.0", "speeds.stop"),
        ("modes = 3", "modes = 3\nspan_m = 3", "unknown key 'span_m'"),
        ("[speeds]", "[speeds", "malformed TOML"),
    ],
)
def test_bad_input_one_line_exit_2(write_case, capsys, old, new, words):
    code, out, err = _run([write_case(CASE.replace(old, new)), "--json"], capsys)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and words in err and "Traceback" not in err


def test_console_script_process(write_case):
    """The installed entry point in a fresh process: exit 2 and one line for a bad file."""
    p = write_case(CASE.replace("span = 25.0", "span = 0"))
    r = run_trainbridge("run", p, "--json")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().count("\n") == 0 and "bridge.span" in r.stderr


@pytest.mark.slow
def test_sim_train_file_history_has_contact_forces(write_case, tmp_path, capsys):
    """A SPEC §8 SIM train file through `run` with model sim: rows keep the contract,
    --history gets one contact-force column per axle."""
    (tmp_path / "t.toml").write_text(
        'name = "three"\npositions = [0.0, 20.0, 40.0]\nloads = [170e3, 170e3, 170e3]\n'
        "unsprung_mass = 1900.0\nsprung_mass = 1450.0\nsuspension_stiffness = 2.0e6\n"
        "suspension_damping = 1.2e4\n"
    )
    case = CASE.replace(
        'name = ["hslm-a1", "hslm-a8"]\nmodel = "tlm"', 'file = "t.toml"\nmodel = "sim"'
    )
    case = case.replace("modes = 3", "modes = 1").replace(
        "start = 300.0\nstop = 310.0\nstep = 5.0", "values = [300.0]"
    )
    hist = tmp_path / "h.csv"
    code, out, err = _run([write_case(case), "--json", "--history", hist, "--quiet"], capsys)
    assert code == 0, err
    (row,) = json.loads(out)["results"]
    assert list(row) == FIELDS and row["train"] == "three" and row["speed_kmh"] == 300.0
    assert row["min_contact_force_ratio"] < 1.0 < row["max_contact_force_ratio"]
    header = hist.read_text().splitlines()[0].split(",")
    assert header[3:] == [f"contact_force_axle_{k}_N" for k in (1, 2, 3)] + ["bending_moment_Nm", "shear_force_N"]


def test_progress_bar(capsys):
    """Progress: silent on a non-terminal unless forced; ETA text; callback form."""
    import io

    from trainbridge.analysis.progress import ProgressBar, make_progress

    s = io.StringIO()
    bar = ProgressBar(10, "x", stream=s)
    bar.update(5)
    bar.close()
    assert s.getvalue() == ""  # StringIO is not a TTY
    s = io.StringIO()
    with ProgressBar(4, "sweep", stream=s, force=True, min_interval=0.0) as bar:
        bar.update(2)
        assert "ETA" in bar.text() and "2/4" in bar.text()
        bar(4, 4)
    assert "4/4" in s.getvalue() and s.getvalue().endswith("\n")
    calls = []
    cb = make_progress(lambda d, t: calls.append((d, t)), 7)
    cb.update(3)
    assert calls == [(3, 7)]
    assert make_progress(False, 3) is None


def test_sweep_result_api(tmp_path):
    """SweepResult: named arrays, envelope, governing row, DataFrame, plot; progress callback totals."""
    import trainbridge as tb

    bridge = tb.Bridge(span=20.0, mass_per_length=12000.0, frequency=5.0, damping=0.02, modes=2)
    seen = []
    res = tb.sweep(
        bridge,
        ["hslm-a1", tb.hslm_a(5)],
        np.array([200.0, 250.0, 300.0]) / 3.6,
        progress=lambda d, t: seen.append((d, t)),
    )
    assert seen[-1] == (6, 6)
    assert res.trains == ("hslm-a1", "hslm-a5") and len(res) == 6
    assert res.max_displacement.shape == (2, 3)
    g = res.governing()
    assert g["train"] == SWEEP_GOVERNING[0]
    assert (g["speed_kmh"], g["max_acceleration"]) == pytest.approx(SWEEP_GOVERNING[1:], rel=RTOL)
    assert res.governing_speed_kmh == 300.0 and res.governing_train == "hslm-a1"
    one = res.for_train("hslm-a5")
    assert np.allclose(one["max_acceleration"], res.max_acceleration[1])
    df = res.to_dataframe()
    assert list(df.columns) == ROW_FIELDS_SPEC and len(df) == 6  # the API sweep: no forces unless asked
    ax = res.plot()
    ax.figure.savefig(tmp_path / "s.png")
    with pytest.raises(KeyError):
        res.for_train("eurostar")
    p = tb.passage(bridge, "hslm-a1", 250 / 3.6)
    # sampled passage vs the sweep's exact maxima (2e-3 as in test_moving_loads; measured 5e-5)
    assert p.max_acceleration == pytest.approx(res.max_acceleration[0, 1], rel=2e-3)
    assert p.max_displacement == pytest.approx(res.max_displacement[0, 1], rel=2e-3)
    axes = p.plot()
    axes[0].figure.savefig(tmp_path / "p.png")
    assert list(p.to_dataframe().columns) == ["time_s", "displacement_m", "acceleration_m_s2"]


def test_api_rejects_bad_input():
    import trainbridge as tb

    bridge = tb.Bridge(span=20.0, mass_per_length=12000.0, frequency=5.0, damping=0.02)
    for bad in ([], [0.0], [-3.0], [float("inf")]):
        with pytest.raises(tb.InputError) as e:
            tb.sweep(bridge, "hslm-a1", bad, progress=False)
        assert e.value.field == "speeds"
    with pytest.raises(tb.InputError):
        tb.sweep(bridge, "hslm-a1", [50.0], model="fem")
    with pytest.raises(tb.InputError) as e:
        tb.passage(bridge, "hslm-a1", 50.0, model="sim")  # HSLM has no suspension
    assert e.value.field == "train.name"
    with pytest.raises(tb.InputError) as e:
        tb.passage(bridge, "hslm-a1", 0.0)
    assert e.value.field == "speeds"


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--plot", "figure.unknownformat"], "--plot"),
        (["--history", "/nonexistent-dir/h.csv", "--speed", "300"], "--history"),
        (["--history", "h.csv", "--speed", "-3"], "--speed"),
        (["--history", "h.csv", "--speed", "300", "--train", "tgv"], "--train"),
        (["--plot-contact", "c.png"], "--plot-contact"),  # travelling loads: F = P
    ],
)
def test_bad_options_one_line_exit_2(write_case, tmp_path, capsys, monkeypatch, extra, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run([write_case(CASE), "--json", *extra], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and words in err
