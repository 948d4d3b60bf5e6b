"""Every ``[bridge]`` form through every entry point: ``run``, ``check``, a study, the web app.

Cheap on purpose (one HSLM-A train by travelling loads at one or two speeds, 2-3 modes): it checks
that each form is read, used and answered with finite results by each entry point, and that the
entry points agree with each other. A form written two ways that describe one beam (the simply
supported span, a one-span continuous beam, its nodal mode file) must give the same maxima.
"""

from __future__ import annotations

import json
import math
import textwrap

import numpy as np
import pytest

from trainbridge.analysis import study as S
from trainbridge.cli import main

SPEEDS = "[250.0, 300.0]"
L, M, N0 = 15.0, 15000.0, 5.0
EI = (2 * math.pi * N0 / (math.pi / L) ** 2) ** 2 * M  # the simply supported span's EI

FORMS = {
    "simply-supported": f"span = {L}\nmass_per_length = {M}\nfrequency = {N0}\ndamping = 0.02\nmodes = 2\n",
    "one-span-continuous": (f'type = "continuous"\nspans = [{L}]\nmass_per_length = {M}\n'
                            f"bending_stiffness = {EI!r}\ndamping = 0.02\nmodes = 2\n"),
    "continuous-scalars": ('type = "continuous"\nspans = [12.0, 15.0]\nmass_per_length = 12000.0\n'
                           "bending_stiffness = 2.0e10\ndamping = 0.02\nmodes = 3\n"),
    "continuous-lists": ('type = "continuous"\nspans = [12.0, 15.0, 12.0]\n'
                         "mass_per_length = [12000.0, 14000.0, 12000.0]\n"
                         "bending_stiffness = [2.0e10, 2.5e10, 2.0e10]\ndamping = 0.02\nmodes = 3\n"),
    "clamped": ('type = "continuous"\nspans = [15.0]\nmass_per_length = 15000.0\n'
                'bending_stiffness = 2.0e10\nsupports = ["fixed", "fixed"]\ndamping = 0.02\nmodes = 2\n'),
    "springs": ('type = "continuous"\nspans = [12.0, 15.0, 12.0]\nmass_per_length = [12000.0, 14000.0, 12000.0]\n'
                'bending_stiffness = 2.0e10\nsupports = ["pinned", 1.2e9, 1.2e9, "pinned"]\n'
                "damping = 0.02\nmodes = 3\n"),
    "modes-file": ('type = "modes"\nfile = "modes.csv"\n'
                   f"frequencies = [{N0}, {4 * N0}, {9 * N0}]\nmodal_masses = [{M * L / 2}, {M * L / 2}, {M * L / 2}]\n"
                   "damping = 0.02\nmodes = 2\n"),
    "torsion": (f"span = {L}\nmass_per_length = {M}\nfrequency = {N0}\ndamping = 0.02\nmodes = 2\n"
                "torsional_stiffness = 5.0e10\npolar_mass_moment = 6.0e4\ntorsion_modes = 1\nhalf_width = 6.0\n"),
}

TRAIN = '[train]\nname = "hslm-a1"\nmodel = "moving-loads"\n'


def _write_modes(folder):
    """The simply supported span exported at the nodes of a 0.5 m mesh, 6 digits, semicolons."""
    x = np.linspace(0.0, L, 31)
    rows = ["# FE export: uz of modes 1 to 3 at the deck nodes", "X [m];Mode 1;Mode 2;Mode 3"]
    rows += [";".join(f"{v:.6g}" for v in (xi, *(math.sin(i * math.pi * xi / L) for i in (1, 2, 3))))
             for xi in x]
    (folder / "modes.csv").write_text("\n".join(rows) + "\n")


def _case(tmp_path, form, extra=""):
    _write_modes(tmp_path)
    text = f"[bridge]\n{FORMS[form]}\n{TRAIN}\n[speeds]\nvalues = {SPEEDS}\n[output]\nposition = 0.5\n{extra}"
    p = tmp_path / f"{form}.toml"
    p.write_text(text)
    return p, text


def _run_cli(path, capsys):
    assert main(["run", str(path), "--json"]) == 0
    return json.loads(capsys.readouterr().out)["results"]


def _maxima(rows):
    return {(r["train"], round(r["speed_kmh"], 6)): (r["max_displacement"], r["max_acceleration"]) for r in rows}


@pytest.mark.parametrize("form", sorted(FORMS))
def test_run_cli_study_and_web_agree(form, tmp_path, capsys):
    path, text = _case(tmp_path, form)
    rows = _run_cli(path, capsys)
    assert len(rows) == 2
    for r in rows:
        assert np.isfinite(r["max_displacement"]) and r["max_displacement"] > 0.0
        assert np.isfinite(r["max_acceleration"]) and r["max_acceleration"] > 0.0
    ref = _maxima(rows)

    # the web app: the same case text through the engine behind /api/run
    from trainbridge.web import engine

    web = engine.run(engine.load_case(text, tmp_path))["results"]
    web = _maxima(web)
    for k, v in ref.items():
        assert web[k] == pytest.approx(v, rel=1e-12), k

    # a study with the form as its fixed bridge, the speeds as its grid
    fixed = "\n".join(f"{line}" for line in FORMS[form].strip().splitlines())
    study = textwrap.dedent(f"""\
        [study]
        name = "{form}"
        kind = "passage"
        [fixed.bridge]
        """) + fixed + textwrap.dedent("""
        [fixed]
        "train.name" = "hslm-a1"
        "train.model" = "moving-loads"
        "output.position" = 0.5
        [grid]
        speed_kmh = [250.0, 300.0]
        """)
    sp = tmp_path / f"{form}-study.toml"
    sp.write_text(study)
    st = S.load_study(sp)
    db = tmp_path / f"{form}.sqlite"
    S.run_study(st, db, workers=1, progress=False)
    df = S.study_table(db, form)
    got = {round(float(v), 6): (d, a) for v, d, a in zip(df["speed_kmh"], df["max_displacement"],
                                                          df["max_acceleration"])}
    assert len(got) == 2
    for (_, v), (d, a) in ref.items():
        # a study case is one sampled passage, `run` a sweep that locates the extrema between
        # samples: the accelerations differ by up to 1e-3 (measured), the displacements 1e-6
        assert got[v] == pytest.approx((d, a), rel=2e-3), (form, v)


def test_one_beam_written_three_ways_gives_one_answer(tmp_path, capsys):
    ss = _maxima(_run_cli(_case(tmp_path, "simply-supported")[0], capsys))
    cont = _maxima(_run_cli(_case(tmp_path, "one-span-continuous")[0], capsys))
    modes = _maxima(_run_cli(_case(tmp_path, "modes-file")[0], capsys))
    for k, (d, a) in ss.items():
        assert cont[k] == pytest.approx((d, a), rel=1e-6)
        assert modes[k] == pytest.approx((d, a), rel=2e-4)  # the file's interpolation, 6 digits


CHECK = '[check]\nline_speed_kmh = 160.0\ndeck = "prestressed-concrete"\ntrack = "ballasted"\n'


@pytest.mark.parametrize("form", sorted(FORMS))
def test_check_cli(form, tmp_path, capsys):
    _write_modes(tmp_path)
    p = tmp_path / f"{form}-check.toml"
    bridge = FORMS[form].replace("modes = 2\n", "") if form == "modes-file" else FORMS[form]  # all 3: 45 Hz
    p.write_text(f"[bridge]\n{bridge}\n{CHECK}")
    code = main(["check", str(p), "--json", "--speed-step", "20"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    d = json.loads(captured.out)
    assert np.isfinite(d["max_acceleration"]) and d["max_acceleration"] > 0.0
    assert d["modes"] >= 2


@pytest.mark.parametrize("model, analysis", [
    ("sim", 'kinematics = "exact"'),
    ("dim", 'kinematics = "exact"'),
    ("sim", 'contact = "unilateral"'),
])
def test_nodal_mode_file_in_the_interaction_models(tmp_path, capsys, model, analysis):
    """The issue's refusal through the command line: the FE-style file runs in SIM and DIM (exact
    kinematics, unilateral contact on a rough rail) and gives the simply supported span's answer."""
    rows = {}
    for form in ("simply-supported", "modes-file"):
        _write_modes(tmp_path)
        p = tmp_path / f"{form}-{model}.toml"
        p.write_text(f'[bridge]\n{FORMS[form]}\n[train]\nname = "eurostar"\nmodel = "{model}"\n'
                     f"[speeds]\nvalues = [300.0]\n[analysis]\n{analysis}\n"
                     '[track]\nspectrum = "german-low"\nseed = 2\n')
        rows[form] = _run_cli(p, capsys)[0]
    for key in ("max_displacement", "max_acceleration", "min_contact_force_ratio"):
        assert rows["modes-file"][key] == pytest.approx(rows["simply-supported"][key], rel=2e-4), key
