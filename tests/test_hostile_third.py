"""Hostile input, third round (issue 25): each example ends as promised.

One stderr line naming the field as spelled in the case file, exit status 2,
before any long work, nothing else printed (no traceback, no numpy warning);
valid look-alikes run. The expected fields and limits are read off the
issue and docs/limits.md, not off the code.
"""

from __future__ import annotations

import pytest
from _cli import cli_in_process as cli


def refused(field, *argv):
    """Exit 2 and exactly one stderr line naming ``field``; return the line."""
    rc, _, err, _ = cli(*argv)
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith(f"trainbridge: error: {field}:"), lines[0]
    return lines[0]


CONTINUOUS = """
[bridge]
type = "continuous"
spans = {spans}
mass_per_length = {mass}
bending_stiffness = {ei}
damping = 0.02
modes = 2
[train]
name = "hslm-a1"
[speeds]
values = [200.0]
"""


def continuous(write_case, spans="[20.0, 25.0, 20.0]", mass="15000.0", ei="2e10"):
    return write_case(CONTINUOUS.format(spans=spans, mass=mass, ei=ei))


# -- per-span values: every one range-checked, the one named ---------------------------------


@pytest.mark.parametrize("mass, field", [
    ("[15000.0, 50.0, 15000.0]", "bridge.mass_per_length[1]"),
    ("[15000.0, 15000.0, 5e7]", "bridge.mass_per_length[2]"),
])
def test_per_span_mass_range_checked(write_case, mass, field):
    line = refused(field, "run", continuous(write_case, mass=mass))
    assert "kg/m" in line


@pytest.mark.parametrize("spans, field", [
    ("[20.0, 1e-9, 20.0]", "bridge.spans[1]"),
    ("[0.1, 20.0]", "bridge.spans[0]"),
])
def test_every_span_range_checked(write_case, spans, field):
    ei = "2e10"
    refused(field, "run", continuous(write_case, spans=spans, ei=ei))


def test_per_span_values_in_range_run(write_case):
    """Per-span masses and stiffnesses within the ranges: computed (exit 0), a row per speed."""
    p = continuous(write_case, mass="[15000.0, 18000.0, 15000.0]", ei="[2e10, 3e10, 2e10]")
    rc, out, err, _ = cli("run", p)
    assert rc == 0, err
    assert "200" in out


SIMPLE = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
{bridge}
[train]
name = "hslm-a1"
{train}
[speeds]
{speeds}
"""


def simple(write_case, bridge="", train="", speeds="values = [300.0]", extra=""):
    return write_case(SIMPLE.format(bridge=bridge, train=train, speeds=speeds) + extra)


def sine_modes(path, length=25.0, n=101, edit=None):
    """The first bending mode of a simply supported span as a modes file (row ``edit`` replaced)."""
    import math

    rows = ["position,mode_1"] + [f"{x:.17g},{math.sin(math.pi * x / length):.17g}"
                                  for x in (length * i / (n - 1) for i in range(n))]
    if edit:
        rows[edit[0]] = edit[1]
    path.write_text("\n".join(rows) + "\n")
    return path


MODES = """
[bridge]
type = "modes"
file = "m.csv"
frequencies = [{f}]
modal_masses = [{mm}]
damping = 0.01
[train]
name = "hslm-a1"
[speeds]
values = [300.0]
"""

# -- tracebacks: each now one line naming the field ----------------------------------------


def test_toml_nested_50000_deep(write_case):
    p = write_case("x = " + "[" * 50_000 + "]" * 50_000 + "\n")
    assert "nested" in refused("case.toml", "run", p)


@pytest.mark.parametrize("speeds, field", [
    ("start = 100.0\nstop = 200.0\nstep = 5e-324", "speeds.step"),
    ("start = 1e-300\nstop = 200.0\nstep = 10.0", "speeds.start"),
    ("values = [1e-300, 200.0]", "speeds.values"),
])
def test_speed_ranges_that_overflowed(write_case, speeds, field):
    refused(field, "run", simple(write_case, speeds=speeds))


@pytest.mark.parametrize("edit", [(51, "12.5,1e308"), (1, "-1e308,0"), (101, "1e308,0")])
def test_modes_file_values_of_1e308(write_case, tmp_path, edit):
    sine_modes(tmp_path / "m.csv", edit=edit)
    refused("bridge.file", "run", write_case(MODES.format(f=5.0, mm=275000.0)))


@pytest.mark.parametrize("rows", ["0,0\n50,1e308\n100,0", "-1e308,0\n50,0.001\n1e308,0"])
def test_rail_profile_values_of_1e308(write_case, tmp_path, rows):
    (tmp_path / "r.csv").write_text("x,z\n" + rows + "\n")
    (tmp_path / "t.toml").write_text('name = "t"\npositions = [0.0, 20.0]\nloads = [170e3, 170e3]\n'
                                     "unsprung_mass = 2000.0\nsprung_mass = 15000.0\n"
                                     "suspension_stiffness = 2e6\nsuspension_damping = 4e4\n")
    p = write_case(SIMPLE.format(bridge="", train="", speeds="values = [300.0]")
                   .replace('name = "hslm-a1"', 'file = "t.toml"\nmodel = "sim"')
                   + '\n[track]\nprofile = "r.csv"\n')
    refused("track.profile", "run", p)


def test_thirty_short_spans_beside_a_2000_m_span(write_case):
    spans = "[" + ", ".join(["0.5"] * 30) + ", 2000.0]"
    refused("bridge.spans[0]", "run", continuous(write_case, spans=spans))


def test_study_database_of_another_program(tmp_path):
    import sqlite3

    from trainbridge.errors import InputError
    from trainbridge.io.store import Store

    db = tmp_path / "other.sqlite"
    con = sqlite3.connect(db)
    con.execute("CREATE TABLE cases (id INTEGER, name TEXT)")
    con.commit()
    con.close()
    with pytest.raises(InputError) as exc:
        Store(db)
    assert exc.value.field == "db" and "other.sqlite" in exc.value.reason
    Store(tmp_path / "new.sqlite").close()  # a new file is made a store, and reopened
    Store(tmp_path / "new.sqlite").close()


# -- hangs: refused before the structure is built ------------------------------------------


def test_ten_thousand_spans_refused_at_once(write_case):
    spans = "[" + ", ".join(["20.0"] * 10_000) + "]"
    rc, _, err, seconds = cli("run", continuous(write_case, spans=spans))
    assert rc == 2 and err.startswith("trainbridge: error: bridge.spans:"), err
    assert seconds < 60  # a generous bound: the modes alone took minutes


def test_thousand_torsion_modes_refused_at_once(write_case):
    p = simple(write_case, bridge="torsional_stiffness = 1e10\npolar_mass_moment = 1e5\n"
                                  "torsion_modes = 1000\nhalf_width = 3.0", train="eccentricity = 1.0")
    refused("bridge.torsion_modes", "run", p)


# -- absurd decks: every form range-checked --------------------------------------------


@pytest.mark.parametrize("ei, field", [("1.0", "bridge.bending_stiffness"),
                                       ("[2e10, 1.0, 2e10]", "bridge.bending_stiffness")])
def test_continuous_deck_of_1e_5_hz(write_case, ei, field):
    """EI = 1 N m2: n0 = pi / (2 L^2) sqrt(EI / m) ~ 2e-5 Hz, far below 0.05 Hz."""
    refused(field, "run", continuous(write_case, ei=ei))


@pytest.mark.parametrize("f, mm, field", [
    ("5.0", "1e-300", "bridge.modal_masses[0]"),
    ("0.002", "275000.0", "bridge.frequencies[0]"),
    ("5000.0", "275000.0", "bridge.frequencies[0]"),
])
def test_modes_form_values_range_checked(write_case, tmp_path, f, mm, field):
    sine_modes(tmp_path / "m.csv")
    refused(field, "run", write_case(MODES.format(f=f, mm=mm)))


def test_modes_file_of_a_1000_km_bridge(write_case, tmp_path):
    sine_modes(tmp_path / "m.csv", length=1e6)
    refused("bridge.file", "run", write_case(MODES.format(f=5.0, mm=275000.0)))


@pytest.mark.parametrize("train, extra, field", [
    ("eccentricity = 1e6", "", "train.eccentricity"),
    ("", "\n[output]\neccentricity = 1e6\n", "output.eccentricity"),
    ('[train.second]\nname = "hslm-a2"\neccentricity = 1e6', "", "train.second.eccentricity"),
    ('[train.second]\nname = "hslm-a2"\nspeed_kmh = 2000.0', "", "train.second.speed_kmh"),
    ('[train.second]\nname = "hslm-a2"\nspeed_kmh = 1e7', "", "train.second.speed_kmh"),
    ('[train.second]\nname = "hslm-a2"\noffset = 1e300', "", "train.second.offset"),
])
def test_train_line_second_train_and_speed_bounded(write_case, train, extra, field):
    refused(field, "run", simple(write_case, train=train, extra=extra))


def test_torsion_frequency_of_0_002_hz(write_case):
    """f_T = 1 / (2 L) sqrt(GJ / I_p) = 1/50 x sqrt(1e-2) = 0.002 Hz."""
    p = simple(write_case, bridge="torsional_stiffness = 1e3\npolar_mass_moment = 1e5\n"
                                  "torsion_modes = 1\nhalf_width = 3.0", train="eccentricity = 1.0")
    refused("bridge.torsional_stiffness", "run", p)


def test_look_alikes_in_range_run(write_case, tmp_path):
    """A two-track deck with torsion, a second train and a modes file within the ranges run."""
    p = simple(write_case, bridge="torsional_stiffness = 1e10\npolar_mass_moment = 1e5\n"
                                  "torsion_modes = 2\nhalf_width = 6.0",
               train='eccentricity = 2.3\n[train.second]\nname = "hslm-a2"\neccentricity = -2.3\n'
                     'speed_kmh = 250.0\noffset = 100.0')
    rc, _, err, _ = cli("run", p)
    assert rc == 0, err
    sine_modes(tmp_path / "m.csv")
    rc, _, err, _ = cli("run", write_case(MODES.format(f=5.0, mm=275000.0), name="modes.toml"))
    assert rc == 0, err


# -- the field named ----------------------------------------------------------------------


def test_line_speed_of_1e_9_names_the_line_speed(write_case):
    p = write_case("[bridge]\nspan = 25.0\nmass_per_length = 22000.0\nfrequency = 6.0\n"
                   "[check]\nline_speed_kmh = 1e-9\n")
    refused("check.line_speed_kmh", "check", p)


def test_missing_hslm_b_input_names_hslm_b_forces(write_case):
    p = write_case("[bridge]\nspan = 5.0\nmass_per_length = 10000.0\nfrequency = 20.0\ndamping = 0.02\n"
                   '[train]\nname = "hslm-b"\nhslm_b_spacing = 3.0\n[speeds]\nvalues = [200.0]\n')
    refused("train.hslm_b_forces", "run", p)


def test_bad_maintenance_is_one_line(write_case):
    p = simple(write_case)
    refused("--maintenance", "check", p, "--maintenance", "bogus")


# -- valid input found as written ---------------------------------------------------------


def test_train_name_in_mixed_case_found_relative_to_the_case(write_case, tmp_path, monkeypatch):
    (tmp_path / "Mixed_Case.toml").write_text('name = "mixed"\npositions = [0.0, 20.0]\n'
                                              "loads = [170e3, 170e3]\n")
    p = simple(write_case).read_text().replace('name = "hslm-a1"', 'name = "Mixed_Case.toml"')
    p = write_case(p)
    monkeypatch.chdir(tmp_path.parent)  # the working folder is not the case's
    rc, out, err, _ = cli("run", p)
    assert rc == 0, err
    assert "mixed" in out


def test_second_train_cost_refusal_names_the_second_train(write_case):
    """A second train at 1 km/h, 19 km behind: its window (~7e4 s) is what costs."""
    p = simple(write_case, train='[train.second]\nname = "hslm-a2"\nspeed_kmh = 1.0\noffset = 19000.0')
    line = refused("train.second.speed_kmh", "run", p, "--max-work", "1e7")
    assert "second train" in line


def test_warnings_before_a_refusal_are_not_printed(write_case, monkeypatch):
    """The one line is the only line, whatever numpy said on the way (a command that runs
    still shows its warnings)."""
    import sys
    import warnings

    import trainbridge.cli.run as run_cli
    from trainbridge.errors import InputError

    def execute(args):
        warnings.warn("overflow encountered in multiply", RuntimeWarning)
        raise InputError("bridge.span", "refused after a warning")

    monkeypatch.setattr(run_cli, "execute", execute)
    path = simple(write_case)
    with warnings.catch_warnings():  # shown on stderr as outside pytest (which records them)
        warnings.simplefilter("always")
        warnings.showwarning = lambda msg, cat, fn, ln, file=None, line=None: sys.stderr.write(
            warnings.formatwarning(msg, cat, fn, ln, line))
        refused("bridge.span", "run", path)


def test_study_run_on_a_database_of_another_program(write_case, tmp_path):
    import sqlite3

    study = write_case('[study]\nname = "small"\nkind = "dimensionless"\n[fixed]\naxles = 3\n'
                       "mu = 0.01\nld = 1.0\n[grid]\neta = [1.0, 2.0]\n", name="study.toml")
    db = tmp_path / "other.sqlite"
    con = sqlite3.connect(db)
    con.execute("CREATE TABLE studies (id INTEGER, title TEXT)")
    con.commit()
    con.close()
    line = refused("db", "study", "run", study, "--db", db)
    assert "other.sqlite" in line


def test_study_file_nested_50000_deep(write_case, tmp_path):
    study = write_case("x = " + "[" * 50_000 + "]" * 50_000 + "\n", name="study.toml")
    refused("study", "study", "run", study, "--db", tmp_path / "s.sqlite")


@pytest.mark.parametrize("gj, ip, field", [
    ("1e30", "1e5", "bridge.torsional_stiffness"),
    ("1e10", "1e-20", "bridge.polar_mass_moment"),
    ("1e10", "1e25", "bridge.polar_mass_moment"),
])
def test_extreme_torsion_constants_name_themselves(write_case, gj, ip, field):
    p = simple(write_case, bridge=f"torsional_stiffness = {gj}\npolar_mass_moment = {ip}\n"
                                  "torsion_modes = 1\nhalf_width = 3.0", train="eccentricity = 1.0")
    refused(field, "run", p)


def test_mass_normalised_fe_modes_run_as_the_unnormalised_ones(write_case, tmp_path):
    """FE programs often write mass-normalised modes (modal mass 1 kg): the implied deck mass
    M / int phi^2 dx is what is range-checked, so both forms give the same response."""
    import json
    import math

    length, m = 25.0, 22000.0
    mass = m * length / 2.0  # unit-amplitude sine: int m phi^2 dx = m L / 2
    scale = 1.0 / math.sqrt(mass)
    n = 201
    xs = [length * i / (n - 1) for i in range(n)]
    (tmp_path / "unit.csv").write_text("x,m1\n" + "".join(
        f"{x:.9g},{math.sin(math.pi * x / length):.9g}\n" for x in xs))
    (tmp_path / "norm.csv").write_text("x,m1\n" + "".join(
        f"{x:.9g},{scale * math.sin(math.pi * x / length):.9g}\n" for x in xs))
    rows = {}
    for name, mm in (("unit", mass), ("norm", 1.0)):
        case = write_case(MODES.format(f=5.0, mm=mm).replace('"m.csv"', f'"{name}.csv"'))
        rc, out, err, _ = cli("run", case, "--json")
        assert rc == 0, err
        rows[name] = json.loads(out)["results"][0]
    for key in ("max_displacement", "max_acceleration"):
        assert rows["norm"][key] == pytest.approx(rows["unit"][key], rel=1e-6)
