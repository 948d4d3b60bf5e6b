"""Fuzz test of the command line (issue 13): any input file gives exit 0, or exit 2 with one line.

Case files, train files, rail profiles and raw bytes drawn by hypothesis are
run through ``trainbridge run`` / ``trainbridge check`` in-process (fast), with
a low ``--max-work`` so that an accepted job stays short; a few subprocess
runs check the same of the real command. Never a traceback, never more than
one stderr line on exit 2, and no run hangs (an alarm far above the time an
accepted job takes under ``--max-work``; the wall time is not asserted, it
depends on the load of the machine).
"""

from __future__ import annotations

import io
import signal
from contextlib import redirect_stderr, redirect_stdout

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from trainbridge.cli import main  # noqa: E402

pytestmark = pytest.mark.slow

MAX_WORK = "3e6"  # DOF-steps: an accepted job runs in about a second
HANG_SECONDS = 600  # per run: only a hang gets there (an accepted job is about a second)
SETTINGS = settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def _hang(signum, frame):
    raise TimeoutError(f"no answer within {HANG_SECONDS} s")


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    previous = signal.signal(signal.SIGALRM, _hang)
    signal.alarm(HANG_SECONDS)
    try:
        with redirect_stdout(out), redirect_stderr(err):
            try:
                rc = main([str(a) for a in argv])
            except SystemExit as exc:  # argparse usage errors
                rc = exc.code
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    text = err.getvalue()
    assert "Traceback" not in text, text
    assert rc in (0, 2), (rc, text)
    if rc == 2:
        lines = [ln for ln in text.strip().splitlines() if ln]
        assert len(lines) == 1 or lines[0].startswith("usage:"), text
    return rc, text


# ---------------------------------------------------------------------------
# TOML values
# ---------------------------------------------------------------------------
def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if v != v:
            return "nan"
        if v in (float("inf"), float("-inf")):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    return "[" + ", ".join(toml_value(x) for x in v) + "]"


numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=1e-3, max_value=1e4),
    st.integers(min_value=-10, max_value=2000),
    st.sampled_from([0, 1, 1e9, 1e-12, 1e300, -1.0, 5000.0, 10000.0]),
)
scalars = st.one_of(numbers, st.booleans(), st.text(max_size=8),
                    st.sampled_from(["eurostar", "hslm-a4", "sim", "dim", "der", "tlm", "unilateral"]))
values = st.one_of(scalars, st.lists(scalars, max_size=4))

BRIDGE = {"span": 25.0, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01, "modes": 1}
TRAIN = {"name": "hslm-a4", "model": "moving-loads"}
SPEEDS = {"values": [300.0]}
EXTRA = {
    "bridge": ["bending_stiffness", "colour"],
    "train": ["file", "hslm_b_forces"],
    "speeds": ["start", "stop", "step"],
    "analysis": ["kinematics", "time_step", "contact", "hertz_constant", "contact_filter_hz"],
    "track": ["spectrum", "seed", "wavelengths", "load_distribution", "sleeper_spacing", "profile"],
    "check": ["line_speed_kmh", "deck", "track"],
    "output": ["position"],
}


@st.composite
def case_texts(draw):
    tables = {"bridge": dict(BRIDGE), "train": dict(TRAIN), "speeds": dict(SPEEDS)}
    for _ in range(draw(st.integers(0, 4))):
        table = draw(st.sampled_from(sorted(EXTRA)))
        key = draw(st.sampled_from(EXTRA[table] + list(tables.get(table, {}))))
        tables.setdefault(table, {})
        if draw(st.booleans()) and key in tables[table]:
            del tables[table][key]
        else:
            tables[table][key] = draw(values)
    if draw(st.integers(0, 9)) == 0:
        del tables[draw(st.sampled_from(sorted(tables)))]
    return "\n".join(
        f"[{name}]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in t.items())
        for name, t in tables.items()
    )


@SETTINGS
@given(text=case_texts(), command=st.sampled_from(["run", "check"]))
def test_case_files(tmp_path, text, command):
    p = tmp_path / "case.toml"
    p.write_text(text)
    argv = [command, p, "--max-work", MAX_WORK]
    if command == "run":
        argv.append("--quiet")
    run(*argv)


@SETTINGS
@given(data=st.binary(max_size=300))
def test_raw_bytes(tmp_path, data):
    p = tmp_path / "case.toml"
    p.write_bytes(data)
    run("run", p, "--quiet")


TRAIN_KEYS = ["name", "positions", "loads", "unsprung_mass", "sprung_mass", "suspension_stiffness",
              "suspension_damping", "cars"]


@st.composite
def train_texts(draw):
    n = draw(st.integers(1, 4))
    t = {"name": "t", "positions": [float(4 * i) for i in range(n)], "loads": [1.7e5] * n,
         "unsprung_mass": 2000.0, "sprung_mass": 8000.0, "suspension_stiffness": 1.5e6,
         "suspension_damping": 3e4}
    for _ in range(draw(st.integers(1, 3))):
        key = draw(st.sampled_from(TRAIN_KEYS))
        if draw(st.booleans()) and key in t:
            del t[key]
        else:
            t[key] = draw(values)
    return "".join(f"{k} = {toml_value(v)}\n" for k, v in t.items())


@SETTINGS
@given(text=train_texts(), model=st.sampled_from(["moving-loads", "sim", "lir"]))
def test_train_files(tmp_path, text, model):
    (tmp_path / "t.toml").write_text(text)
    p = tmp_path / "case.toml"
    p.write_text(
        "[bridge]\nspan = 25.0\nmass_per_length = 22000.0\nfrequency = 6.0\ndamping = 0.01\n"
        f'[train]\nfile = "t.toml"\nmodel = "{model}"\n[speeds]\nvalues = [200.0]\n'
    )
    run("run", p, "--quiet", "--max-work", MAX_WORK)


cells = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                  st.floats(-1.0, 100.0).map(repr), st.text(max_size=5))


@SETTINGS
@given(rows=st.lists(st.lists(cells, min_size=0, max_size=3), max_size=8), header=st.booleans())
def test_profiles(tmp_path, rows, header):
    text = ("x_m,r_m\n" if header else "") + "".join(",".join(r) + "\n" for r in rows)
    (tmp_path / "p.csv").write_text(text)
    p = tmp_path / "case.toml"
    p.write_text(
        "[bridge]\nspan = 25.0\nmass_per_length = 22000.0\nfrequency = 6.0\ndamping = 0.01\n"
        '[train]\nname = "hslm-a4"\nmodel = "sim"\n[speeds]\nvalues = [200.0]\n'
        '[track]\nprofile = "p.csv"\n'
    )
    run("run", p, "--quiet", "--max-work", MAX_WORK)


def test_subprocess_bad_inputs(tmp_path):
    """The real command: bad input -> exit 2, one stderr line (a hang fails by the timeout)."""
    from _cli import run_trainbridge

    bad = tmp_path / "bad.toml"
    bad.write_text("[bridge]\nspan = 25.0\nmass_per_length = 22000.0\nfrequency = 1e9\ndamping = 0.01\n"
                   '[train]\nname = "eurostar"\n[speeds]\nvalues = [300.0]\n')
    for argv in (["run", bad], ["run", "/dev/zero"], ["run", tmp_path]):
        r = run_trainbridge(*argv, timeout=HANG_SECONDS)
        assert r.returncode == 2, r.stderr
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr
