"""Fuzz test of the ``[bridge]`` forms (issue 20): any value of ``type``, ``spans``, ``supports``,
``file`` (and the mode file's content), ``torsion_*``, ``[train.second]`` and ``eccentricity`` gives
exit 0, or exit 2 with one line naming a field. Never a traceback, never a hang.

Drawn by hypothesis around valid cases (each key is mutated on its own, so that a refusal comes
from that key), run in-process with a low ``--max-work``.
"""

from __future__ import annotations

import io
import re
import time
from contextlib import redirect_stderr, redirect_stdout

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from trainbridge.cli import main  # noqa: E402

pytestmark = pytest.mark.slow

MAX_WORK = "2e7"  # DOF-steps: two trains with torsion on the 15 m span need 4e6
SECONDS = 120.0  # per run: a first numba compile on a loaded machine
SETTINGS = settings(max_examples=30, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
FIELD = re.compile(r"^trainbridge: error: [a-z_]+(\.[a-z_0-9]+|\[\d+\])*(\[\d+\])?(\.[a-z_0-9]+)*: ")


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:
            rc = exc.code
    text = err.getvalue()
    assert "Traceback" not in text, text
    assert rc in (0, 2), (rc, text)
    if rc == 2:
        lines = [ln for ln in text.strip().splitlines() if ln]
        assert len(lines) == 1, text
        assert FIELD.match(lines[0]), lines[0]
    assert time.perf_counter() - t0 < SECONDS, argv
    return rc, text


def toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if v != v else ("inf" if v == float("inf") else "-inf" if v == float("-inf") else repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {toml(x)}" for k, x in v.items()) + "}"
    return "[" + ", ".join(toml(x) for x in v) + "]"


numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 10**10),
                    st.sampled_from([0, 1e-300, 1e300, -1.2e9, 1.2e9, 1e20, 12.0, 24.0]))
values = st.one_of(numbers, st.booleans(), st.text(max_size=10),
                   st.sampled_from(["pinned", "fixed", "Fixed ", "roller", "", "modes", "continuous"]),
                   st.lists(st.one_of(numbers, st.sampled_from(["pinned", "fixed"])), max_size=5),
                   st.dictionaries(st.sampled_from(["a", "name"]), numbers, max_size=2))

BASE = {
    "continuous": {"type": "continuous", "spans": [12.0, 15.0], "mass_per_length": [12000.0, 14000.0],
                   "bending_stiffness": 2.0e10, "supports": ["pinned", 1.2e9, "pinned"], "damping": 0.02,
                   "modes": 2},
    "modes": {"type": "modes", "file": "modes.csv", "frequencies": [5.0, 20.0], "modal_masses": [1.1e5, 1.1e5],
              "damping": 0.02},
    "simply-supported": {"span": 15.0, "mass_per_length": 15000.0, "frequency": 5.0, "damping": 0.02,
                         "torsional_stiffness": 5.0e10, "polar_mass_moment": 6.0e4, "torsion_modes": 1,
                         "half_width": 6.0},
}
KEYS = ["type", "spans", "supports", "file", "torsional_stiffness", "polar_mass_moment", "torsion_modes",
        "mass_per_length", "bending_stiffness", "half_width"]

GOOD_MODES = "x;Mode 1;Mode 2\n" + "\n".join(
    f"{0.5 * i:g};{__import__('math').sin(3.14159265 * i / 30):.6g};{__import__('math').sin(6.2831853 * i / 30):.6g}"
    for i in range(31)) + "\n"


def _write(tmp_path, bridge: dict, train_extra: str = "", modes_text: str = GOOD_MODES):
    (tmp_path / "modes.csv").write_text(modes_text)
    lines = ["[bridge]"] + [f"{k} = {toml(v)}" for k, v in bridge.items()]
    lines += ["[train]", 'name = "hslm-a1"', 'model = "moving-loads"', train_extra,
              "[speeds]", "values = [250.0]"]
    p = tmp_path / "case.toml"
    p.write_text("\n".join(lines) + "\n")
    return p


@SETTINGS
@given(form=st.sampled_from(sorted(BASE)), key=st.sampled_from(KEYS), value=values)
def test_one_bridge_key_mutated(tmp_path, form, key, value):
    bridge = dict(BASE[form])
    bridge[key] = value
    run("run", _write(tmp_path, bridge), "--quiet", "--max-work", MAX_WORK)


mode_rows = st.lists(st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                                        st.sampled_from(["", "x", "0,5", "1e5"])), min_size=1, max_size=4),
                     max_size=40)


@SETTINGS
@given(rows=mode_rows, sep=st.sampled_from([",", ";", "\t", " "]),
       header=st.sampled_from(["x;a;b", "position,mode_1,mode_2", "1,2,3", "", "# only\n"]))
def test_mode_file_contents(tmp_path, rows, sep, header):
    text = header + "\n" + "\n".join(sep.join(str(c) for c in r) for r in rows) + "\n"
    run("run", _write(tmp_path, BASE["modes"], modes_text=text), "--quiet", "--max-work", MAX_WORK)


@SETTINGS
@given(ecc=values, second=st.dictionaries(
    st.sampled_from(["name", "file", "eccentricity", "direction", "offset", "speed_kmh", "bogus"]),
    values, max_size=4))
def test_eccentricity_and_second_train(tmp_path, ecc, second):
    extra = f"eccentricity = {toml(ecc)}\n[train.second]\n" + "\n".join(f"{k} = {toml(v)}" for k, v in second.items())
    run("run", _write(tmp_path, BASE["simply-supported"], train_extra=extra), "--quiet", "--max-work", MAX_WORK)


@pytest.mark.parametrize("form", sorted(BASE))
def test_the_unmutated_cases_run(tmp_path, form):
    extra = ('eccentricity = 1.0\n[train.second]\nname = "hslm-a2"\neccentricity = -1.0'
             if form == "simply-supported" else "")
    assert run("run", _write(tmp_path, BASE[form], train_extra=extra), "--quiet", "--max-work", MAX_WORK)[0] == 0
