"""Bounded cost and clear refusals (issue 13, run / check / case part).

* the cost estimate counts the time steps the solvers really take (checked
  against the length of the histories they return, an independent count);
* every example of the issue that belongs to run / check / case files ends
  with exit 2 and one stderr line naming the field, quickly;
* plausibility ranges, ignored input, profiles, input and output files.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from _cli import cli_in_process as cli

from trainbridge import Bridge
from trainbridge.analysis.cost import MAX_WORK, estimate, require
from trainbridge.analysis.passage import passage
from trainbridge.analysis.sweep import sweep
from trainbridge.errors import InputError
from trainbridge.options import AnalysisOptions
from trainbridge.trains.resolve import resolve_train

BASE = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
modes = 1
[train]
name = "eurostar"
model = "moving-loads"
[speeds]
values = [300.0]
"""

CHECK = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
[check]
line_speed_kmh = 300
deck = "prestressed-concrete"
track = "ballasted"
"""


def refused(field, *argv, seconds=2.0):
    """Assert exit 2, one stderr line naming ``field``, within ``seconds``; return the line."""
    rc, _, err, dt = cli(*argv)
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith(f"trainbridge: error: {field}:"), lines[0]
    assert "Traceback" not in err
    assert dt < seconds, f"{dt:.2f} s to refuse"
    return lines[0]


def case(write_case, text=BASE, **replace):
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    return write_case(text)


# ---------------------------------------------------------------------------
# the estimate counts the steps the solvers take
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "model, options",
    [
        ("moving-loads", AnalysisOptions()),
        ("moving-loads", AnalysisOptions(time_step=2e-3)),
        ("sim", AnalysisOptions()),
        ("dim", AnalysisOptions()),
        ("sim", AnalysisOptions(contact="unilateral")),
    ],
)
def test_history_steps_match_the_solver(fig1_bridge, model, options):
    from trainbridge.models import get_model

    train = resolve_train("eurostar", get_model(model).train_kind)
    speed = 300 / 3.6
    res = passage(fig1_bridge, train, speed, model, options)
    est = estimate(fig1_bridge, [train], [speed], model, options, history=True)
    n = res.time.size
    # the estimate may add the axle events (2 per axle) that split steps
    assert n - 2 <= est.steps <= n + 2 * train.positions.size + 2, (n, est.steps)


def test_sweep_steps_match_the_moving_loads_kernel(fig1_bridge):
    """Sweep samples: ceil(t_end 6 f_max) + events, the kernel's own count (closed form here)."""
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)
    train = resolve_train("eurostar", "axles")
    v = 300 / 3.6
    t_end = (train.positions[-1] + 25.0) / v + 2 / 6.0
    f_max = max(9 * 6.0, 3 * v / 50.0)
    est = estimate(b, [train], [v], "moving-loads")
    assert est.steps == np.ceil(t_end * 6 * f_max) + 2 * train.positions.size
    assert est.dofs == 3


def test_work_is_linear_in_speeds_and_trains(fig1_bridge):
    train = resolve_train("eurostar", "axles")
    one = estimate(fig1_bridge, [train], [80.0], "moving-loads")
    many = estimate(fig1_bridge, [train, train], np.full(500, 80.0), "moving-loads")
    assert many.work == pytest.approx(1000 * one.work)
    sampled = estimate(fig1_bridge, [train], np.full(200, 80.0), "moving-loads", n_speeds=1e6)
    assert sampled.work == pytest.approx(1e6 * one.work)


def test_api_refuses_and_can_be_raised(fig1_bridge):
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=400)
    with pytest.raises(InputError) as exc:
        passage(b, "eurostar", 80.0)
    assert exc.value.field == "bridge.modes"
    with pytest.raises(InputError) as exc:
        sweep(fig1_bridge, "eurostar", [80.0], max_work=10.0, progress=False)
    assert "max_work" in str(exc.value)
    # raising the limit on purpose lets the same job run
    res = sweep(fig1_bridge, "eurostar", [80.0], max_work=MAX_WORK * 10, progress=False)
    assert len(res.rows) == 1


def test_memory_limit_names_the_driver(fig1_bridge):
    train = resolve_train("eurostar", "axles")
    cost = estimate(fig1_bridge, [train], [80.0], "moving-loads", AnalysisOptions(time_step=1e-7),
                    history=True)
    with pytest.raises(InputError) as exc:
        require(cost, max_work=1e30, max_memory=1e8)
    assert exc.value.field == "analysis.time_step" and "GB of memory" in str(exc.value)


# ---------------------------------------------------------------------------
# the examples (run / check / case files)
# ---------------------------------------------------------------------------
def test_frequency_1e9_refused(write_case):
    line = refused("bridge.frequency", "run", case(write_case, **{"frequency = 6.0": "frequency = 1e9"}))
    assert "1000 Hz" in line


def test_frequency_high_but_plausible_refused_by_cost(write_case):
    p = case(write_case, **{"frequency = 6.0": "frequency = 900.0", "modes = 1": "modes = 200"})
    line = refused("bridge.modes", "run", p)
    assert "DOF-steps" in line and "--max-work" in line


def test_modes_1000_refused(write_case):
    line = refused("bridge.modes", "run", case(write_case, **{"modes = 1": "modes = 1000"}))
    assert "limit" in line


def test_check_speed_step_1e6_refused(write_case):
    line = refused("--speed-step", "check", write_case(CHECK), "--speed-step", "1e-6")
    assert "passages" in line


def test_time_step_1e12_refused(write_case):
    p = case(write_case, **{'model = "moving-loads"': 'model = "sim"',
                            "values = [300.0]": "values = [300.0]\n[analysis]\ntime_step = 1e-12"})
    refused("analysis.time_step", "run", p)


def test_history_time_step_tiny_refused(write_case, tmp_path):
    p = case(write_case, **{"values = [300.0]": "values = [300.0]\n[analysis]\ntime_step = 1e-9"})
    refused("analysis.time_step", "run", p, "--history", tmp_path / "h.csv")


def test_max_work_option_validated(write_case):
    refused("--max-work", "run", case(write_case), "--max-work", "-1")
    refused("--max-memory", "check", write_case(CHECK), "--max-memory", "nan")


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("span = 25.0", "span = 5000.0", "bridge.span"),
        ("mass_per_length = 22000.0", "mass_per_length = 1e300", "bridge.mass_per_length"),
        ("values = [300.0]", "values = [10000.0]", "speeds.values"),
        ("damping = 0.01", "damping = 0.995", "bridge.damping"),
        ("frequency = 6.0", "bending_stiffness = 1e30", "bridge.bending_stiffness"),
    ],
)
def test_implausible_values_refused(write_case, old, new, field):
    line = refused(field, "run", case(write_case, **{old: new}))
    assert "range where the models hold" in line


def test_unusual_values_noted(write_case):
    p = case(write_case, **{"values = [300.0]": "values = [650.0]", "damping = 0.01": "damping = 0.15"})
    rc, out, err, _ = cli("run", p)
    assert rc == 0
    notes = [ln for ln in err.splitlines() if ln.startswith("trainbridge: note:")]
    assert any("speeds.values = 650 km/h" in n for n in notes)
    assert any("bridge.damping = 0.15" in n for n in notes)


def test_mass_ratio_noted_for_travelling_loads(write_case):
    p = case(write_case, **{"mass_per_length = 22000.0": "mass_per_length = 1500.0",
                            "frequency = 6.0": "frequency = 3.0"})
    rc, _, err, _ = cli("run", p)
    assert rc == 0 and "train.name = " in err and "inertia" in err


def test_line_speed_refused(write_case):
    refused("check.line_speed_kmh", "check", write_case(CHECK.replace("300", "5000")))


# ---------------------------------------------------------------------------
# silently ignored input
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("argv, field", [
    (["--speed", "300"], "--speed"),
    (["--train", "eurostar"], "--train"),
    (["--axles", "1,2"], "--axles"),
])
def test_options_that_act_alone_refused(write_case, argv, field):
    refused(field, "run", case(write_case), *argv)


def test_analysis_keys_with_moving_loads_noted(write_case):
    p = case(write_case, **{"values = [300.0]": 'values = [300.0]\n[analysis]\nkinematics = "exact"\n'
                                                'hertz_constant = 1e11\ntime_step = 1e-3'})
    rc, _, err, _ = cli("run", p)
    assert rc == 0
    assert "analysis.kinematics and analysis.hertz_constant have no effect on model moving-loads" in err
    assert "analysis.time_step sets only the step of a time history" in err


def test_contact_keys_with_permanent_contact_noted(write_case):
    p = case(write_case, **{'model = "moving-loads"': 'model = "sim"',
                            "values = [300.0]": "values = [300.0]\n[analysis]\ncontact_filter_hz = 100"})
    rc, _, err, _ = cli("run", p)
    assert rc == 0 and "analysis.contact_filter_hz has no effect with permanent contact" in err


def test_profile_without_header_keeps_first_row(tmp_path):
    from trainbridge.track import read_profile_csv

    rows = "0.0,0.0\n10.0,0.001\n20.0,0.0\n"
    plain = tmp_path / "a.csv"
    plain.write_text(rows)
    headed = tmp_path / "b.csv"
    headed.write_text("x_m,r_m\n" + rows)
    a, b = read_profile_csv(plain), read_profile_csv(headed)
    assert a.x.size == b.x.size == 3
    np.testing.assert_array_equal(a.r, [0.0, 0.001, 0.0])


def test_empty_profile_one_line(write_case, tmp_path):
    (tmp_path / "p.csv").write_text("x,r\n")
    p = case(write_case, **{'model = "moving-loads"': 'model = "sim"',
                            "values = [300.0]": 'values = [300.0]\n[track]\nprofile = "p.csv"'})
    line = refused("track.profile", "run", p)
    assert "no samples" in line


def test_bad_profile_row_names_the_line(tmp_path):
    from trainbridge.track import read_profile_csv

    f = tmp_path / "p.csv"
    f.write_text("x,r\n0,0\n1,zero\n")
    with pytest.raises(InputError, match="line 3"):
        read_profile_csv(f)


# ---------------------------------------------------------------------------
# input and output files
# ---------------------------------------------------------------------------
def test_binary_case_refused(tmp_path):
    f = tmp_path / "c.toml"
    f.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    refused("c.toml", "run", f)


def test_non_utf8_case_refused(tmp_path):
    f = tmp_path / "c.toml"
    f.write_bytes("[bridge]\nspan = 25 # \xe9\n".encode("latin-1"))
    line = refused("c.toml", "run", f)
    assert "UTF-8" in line


def test_devices_and_fifos_refused_quickly(tmp_path):
    refused("zero", "run", "/dev/zero")
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    refused("fifo.toml", "run", fifo)


def test_huge_case_refused(tmp_path):
    f = tmp_path / "big.toml"
    with open(f, "wb") as fh:
        fh.truncate(50_000_000)
    line = refused("big.toml", "run", f)
    assert "bytes" in line


def test_directory_case_refused(tmp_path):
    refused(tmp_path.name, "run", tmp_path)


@pytest.mark.parametrize("option", ["--history", "--plot"])
def test_output_paths_checked_first(write_case, tmp_path, option):
    p = case(write_case, **{"values = [300.0]": "values = [300.0, 301.0]"})
    extra = ["--speed", "300"] if option == "--history" else []
    refused(option, "run", p, option, tmp_path / "missing" / "x.png", *extra)
    refused(option, "run", p, option, tmp_path, *extra)
    # nothing was left behind by the check
    assert sorted(x.name for x in tmp_path.iterdir()) == ["case.toml"]


def test_plot_format_checked_first(write_case, tmp_path):
    refused("--plot", "run", case(write_case), "--plot", tmp_path / "x.docx")


def test_report_path_checked_first(write_case, tmp_path):
    refused("--report", "check", write_case(CHECK), "--report", tmp_path / "no" / "r.html", seconds=1.5)


def test_output_path_read_only(write_case, tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root writes anywhere")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        refused("--history", "run", case(write_case), "--history", ro / "h.csv")
    finally:
        ro.chmod(0o700)


def test_train_file_binary_refused(write_case, tmp_path):
    (tmp_path / "t.toml").write_bytes(b"\x00\x01\x02")
    p = case(write_case, **{'name = "eurostar"': 'file = "t.toml"'})
    refused("train.file", "run", p)


def test_valid_case_still_runs(write_case, tmp_path):
    rc, out, err, _ = cli("run", case(write_case), "--history", tmp_path / "h.csv", "--quiet")
    assert rc == 0, err
    assert (tmp_path / "h.csv").stat().st_size > 0


def test_continuous_deck_span_refused(write_case):
    p = write_case("""
    [bridge]
    type = "continuous"
    spans = [15.0, 2500.0, 15.0]
    mass_per_length = 12000.0
    bending_stiffness = 2e10
    supports = ["pinned", "pinned", "pinned", "pinned"]
    damping = 0.02
    modes = 6
    [train]
    name = "eurostar"
    [speeds]
    values = [300.0]
    """)
    refused("bridge.spans[1]", "run", p)
