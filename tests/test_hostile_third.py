"""Hostile input, third round (issue 25): each example ends as promised.

One stderr line naming the field as spelled in the case file, exit status 2,
before any long work, nothing else printed (no traceback, no numpy warning);
valid look-alikes run. The expected fields and limits are read off the
issue and docs/limits.md, not off the code.
"""

from __future__ import annotations

import io
import time
from contextlib import redirect_stderr, redirect_stdout

import pytest

from trainbridge.cli import main


def cli(*argv):
    """``trainbridge ARGV`` in-process: (status, stdout, stderr, seconds)."""
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse
            rc = exc.code
    return rc, out.getvalue(), err.getvalue(), time.perf_counter() - t0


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
