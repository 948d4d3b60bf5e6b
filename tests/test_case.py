"""Case files (SPEC §8, §10): schema, validation, unknown keys, paths, speeds."""

from __future__ import annotations

import numpy as np
import pytest

from trainbridge import InputError
from trainbridge.io.case import load_case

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
values = [415.0]
"""


def test_minimal_case(write_case):
    c = load_case(write_case(BASE))
    assert c.bridge.span == 25.0 and c.bridge.first_frequency == 6.0
    assert c.model == "moving-loads"
    assert c.train_names == ["eurostar"]
    assert c.trains[0].n_axles == 48
    assert np.allclose(c.speeds, [415.0 / 3.6]) and list(c.speeds_kmh) == [415.0]
    assert c.options.position == 0.5 and c.options.kinematics == "paper"
    assert c.check is None and c.track is None


def test_full_case_with_options(write_case):
    c = load_case(
        write_case(
            BASE.replace('model = "moving-loads"', 'model = "TLM"')
            + """
[output]
position = 0.25

[analysis]
kinematics = "exact"
time_step = 0.001
contact = "unilateral"
hertz_constant = 1.0e11
contact_filter_hz = 20.0

[check]
line_speed_kmh = 300.0
deck = "prestressed-concrete"
track = "ballasted"
"""
        )
    )
    assert c.model == "moving-loads"
    o = c.options
    assert (o.position, o.kinematics, o.time_step, o.contact) == (
        0.25,
        "exact",
        0.001,
        "unilateral",
    )
    assert o.hertz_constant == 1e11 and o.contact_filter_hz == 20.0
    assert c.check == {
        "line_speed_kmh": 300.0,
        "deck": "prestressed-concrete",
        "track": "ballasted",
    }


def test_speed_range_includes_stop_without_drift(write_case):
    """start + i*step, stop included, rounded to 1e-9 (no 0.1 + 0.2 drift)."""
    c = load_case(
        write_case(BASE.replace("values = [415.0]", "start = 100.0\nstop = 420.0\nstep = 1.0"))
    )
    assert c.speeds_kmh.size == 321 and c.speeds_kmh[-1] == 420.0
    c = load_case(
        write_case(BASE.replace("values = [415.0]", "start = 250.0\nstop = 251.0\nstep = 0.1"))
    )
    assert c.speeds_kmh.size == 11
    assert list(c.speeds_kmh) == [round(250 + 0.1 * i, 9) for i in range(11)]
    assert c.speeds_kmh[3] == 250.3


def test_train_lists_and_hslm_envelope(write_case):
    c = load_case(write_case(BASE.replace('name = "eurostar"', 'name = "hslm-a"')))
    assert c.train_names == [f"hslm-a{i}" for i in range(1, 11)]
    c = load_case(write_case(BASE.replace('name = "eurostar"', 'name = ["hslm-a1", "Eurostar"]')))
    assert c.train_names == ["hslm-a1", "eurostar"]


def test_train_file_relative_to_case_folder(tmp_path, write_case):
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "t.toml").write_text('name = "mine"\npositions = [0.0, 10.0]\nloads = 1e5\n')
    p = write_case(BASE.replace('name = "eurostar"', 'file = "t.toml"'), name="sub/case.toml")
    c = load_case(p)
    assert c.train_names == ["mine"]


def test_check_may_omit_damping_speeds_and_train(write_case):
    text = """
[bridge]
span = 15.0
mass_per_length = 12000.0
frequency = 7.0

[check]
line_speed_kmh = 250
deck = "filler-beam-reinforced-concrete"
track = "direct-fastening"
"""
    c = load_case(write_case(text), command="check")
    assert c.bridge is None and c.bridge_params["damping"] is None
    assert c.bridge_with_damping(0.02).damping == 0.02
    assert c.speeds is None and c.trains == []
    with pytest.raises(InputError) as e:
        load_case(write_case(text))
    assert e.value.field == "bridge.damping"


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("span = 25.0", "span = -25.0", "bridge.span"),
        ("span = 25.0", "span = 0.0", "bridge.span"),
        ("span = 25.0", "span = nan", "bridge.span"),
        ("span = 25.0", "span = inf", "bridge.span"),
        ("span = 25.0", 'span = "long"', "bridge.span"),
        ("span = 25.0\n", "", "bridge.span"),
        ("mass_per_length = 22000.0", "mass_per_length = 0", "bridge.mass_per_length"),
        ("frequency = 6.0", "frequency = -6.0", "bridge.frequency"),
        ("frequency = 6.0", "frequency = 6.0\nbending_stiffness = 1e10", "bridge.frequency"),
        ("frequency = 6.0\n", "", "bridge.frequency"),
        ("damping = 0.01", "damping = 1.0", "bridge.damping"),
        ("damping = 0.01", "damping = -0.1", "bridge.damping"),
        ("modes = 1", "modes = 0", "bridge.modes"),
        ("modes = 1", "modes = 1.5", "bridge.modes"),
        ("modes = 1", "modes = 1\nspam = 2", "bridge.spam"),
        ('name = "eurostar"', 'name = "tgv"', "train.name"),
        ('name = "eurostar"', "name = []", "train.name"),
        ('name = "eurostar"\n', "", "train.name"),
        ('model = "moving-loads"', 'model = "fem"', "train.model"),
        ('name = "eurostar"', 'name = "hslm-a1"\nmodel2 = 1', "train.model2"),
        ("values = [415.0]", "values = []", "speeds.values"),
        ("values = [415.0]", "values = [-415.0]", "speeds.values"),
        ("values = [415.0]", "values = [nan]", "speeds.values"),
        ("values = [415.0]", "start = 300.0\nstop = 200.0\nstep = 10.0", "speeds.stop"),
        ("values = [415.0]", "start = 300.0\nstop = 300.0\nstep = 10.0", "speeds.stop"),
        ("values = [415.0]", "start = 300.0\nstop = 400.0\nstep = 0.0", "speeds.step"),
        ("values = [415.0]", "start = 300.0\nstop = 400.0\nstep = -1.0", "speeds.step"),
        ("values = [415.0]", "start = 300.0\nstop = 400.0", "speeds.step"),
        ("values = [415.0]", "start = 0.0\nstop = 400.0\nstep = 1.0", "speeds.start"),
        ("values = [415.0]", "values = [415.0]\nstart = 3.0", "speeds.start"),
        ("values = [415.0]", "values = [415.0]\nstride = 3.0", "speeds.stride"),
    ],
)
def test_bad_values_name_the_field(write_case, old, new, field):
    assert old in BASE
    with pytest.raises(InputError) as e:
        load_case(write_case(BASE.replace(old, new, 1)))
    assert e.value.field == field


@pytest.mark.parametrize(
    "extra, field",
    [
        ("[output]\nposition = 1.5\n", "output.position"),
        ("[output]\nposition = 0.5\nwhere = 1\n", "output.where"),
        ('[analysis]\nkinematics = "fast"\n', "analysis.kinematics"),
        ('[analysis]\ncontact = "glue"\n', "analysis.contact"),
        ("[analysis]\ntime_step = 0.0\n", "analysis.time_step"),
        ('[analysis]\ntime_step = "1 ms"\n', "analysis.time_step"),
        ("[analysis]\nhertz_constant = -1.0\n", "analysis.hertz_constant"),
        ("[analysis]\ncontact_filter_hz = 0.0\n", "analysis.contact_filter_hz"),
        ("[analysis]\nsolver = 1\n", "analysis.solver"),
        ("[check]\nline_speed_kmh = -3.0\n", "check.line_speed_kmh"),
        ('[check]\ndeck = "wood"\n', "check.deck"),
        ('[check]\ntrack = "slab"\n', "check.track"),
        ("[check]\nfoo = 1\n", "check.foo"),
        ('[track]\nseed = 1.5\nspectrum = "x"\n', "track.seed"),
        ('[track]\nspectrum = "x"\nwavelengths = [10.0]\n', "track.wavelengths"),
        ('[track]\nspectrum = "x"\nwavelengths = [100.0, 10.0]\n', "track.wavelengths"),
        ("[track]\nprofile = 3\n", "track.profile"),
        ('[track]\nprofile = "a.csv"\nspectrum = "x"\n', "track.spectrum"),
        ("[track]\nroughness = 1\n", "track.roughness"),
        ("[spam]\na = 1\n", "spam"),
    ],
)
def test_bad_tables(write_case, extra, field):
    with pytest.raises(InputError) as e:
        load_case(write_case(BASE + "\n" + extra))
    assert e.value.field == field


def test_unknown_key_message_names_it(write_case):
    with pytest.raises(InputError, match=r"unknown key 'spam' in \[bridge\]"):
        load_case(write_case(BASE.replace("modes = 1", "modes = 1\nspam = 2")))


def test_malformed_toml_gives_line(write_case):
    with pytest.raises(InputError, match="line 3"):
        load_case(write_case("[bridge]\nspan = 25.0\nmass_per_length = = 3\n"))


def test_missing_case_file(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_case(tmp_path / "nope.toml")


def test_track_profile_built_through_track_module(tmp_path, write_case):
    """[track] profile is passed to trainbridge.track.profile_from_table with the case folder."""
    from trainbridge import track
    (tmp_path / "r.csv").write_text("x,r\n0,0\n10,0.001\n20,0\n30,0\n")
    c = load_case(write_case(BASE.replace('"moving-loads"', '"sim"') + '\n[track]\nprofile = "r.csv"\n'))
    assert c.track == {"profile": "r.csv"}
    assert c.options.track is not None
    assert abs(float(np.asarray(c.options.track.elevation(np.array([10.0])))[0]) - 0.001) < 1e-12
    del track


@pytest.mark.parametrize("table, field", [('profile = "r.csv"', "track.profile"),
                                          ('spectrum = "german-low"', "track.spectrum")])
def test_rail_irregularities_refused_for_constant_loads(tmp_path, write_case, table, field):
    """Travelling loads do not feel the rail: a profile given there would be read and ignored."""
    (tmp_path / "r.csv").write_text("x;r\n0;0\n10;0,001\n20;0\n30;0\n")
    with pytest.raises(InputError) as e:
        load_case(write_case(BASE + f"\n[track]\n{table}\n"))
    assert e.value.field == field and "'sim' or 'dim'" in str(e.value)


def test_rail_profile_refused_with_two_trains(tmp_path, write_case):
    (tmp_path / "r.csv").write_text("x,r\n0,0\n10,0.001\n20,0\n30,0\n")
    with pytest.raises(InputError) as e:
        load_case(write_case(BASE + '\n[train.second]\nname = "ice2"\n[track]\nprofile = "r.csv"\n'))
    assert e.value.field == "track.profile"
