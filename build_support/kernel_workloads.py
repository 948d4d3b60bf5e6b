"""The commands whose numba kernels are compiled ahead (at wheel build) and timed cold.

Each workload is a ``trainbridge`` command line run in process. The kernels they call from
Python, with their argument types, are ``kernel_signatures.txt``, which the wheel build compiles
(``kernel_signatures.py``: recorded from these workloads, checked against them by the tests).
They are the issue-21 commands (HSLM-A envelope on the README deck, DIM Eurostar 31 speeds,
``trainbridge check`` of a 20 m deck, ``examples/three_span.toml``) plus the
paper's interaction models (SIM, DIM with unilateral contact) so that every kernel and
specialisation a user meets is in the cache. Track irregularities need no workload of their own:
the kernels take the same argument types with them (on smooth rails the rail arrays are
stand-ins of those types). Used by ``kernel_signatures.py --record`` and ``benchmarks/bench_compile.py``.

The speeds are thinned (a handful per command instead of every 1 km/h): a kernel is called with
the same argument types at every speed, so a few speeds give the same kernels and compile times.

Run some: ``python build_support/kernel_workloads.py NAME [NAME...]`` (the ``trainbridge``
package must be importable).
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import sys
import tempfile
import textwrap
from pathlib import Path

README_DECK = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
modes = 3
"""

FIG1_DECK = """
[bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
modes = 1
"""

EUROSTAR_SIM = """
[train]
name = "eurostar"
model = "sim"
[speeds]
start = 200.0
stop = 420.0
step = 110.0
"""

CASES = {
    "envelope": README_DECK + """
[train]
name = "hslm-a"
model = "moving-loads"
[speeds]
start = 100.0
stop = 420.0
step = 80.0
""",
    "dim_eurostar": FIG1_DECK + """
[train]
name = "eurostar"
model = "dim"
[speeds]
start = 250.0
stop = 400.0
step = 50.0
""",
    "check": """
[bridge]
span = 20.0
mass_per_length = 12000.0
frequency = 4.0
[check]
line_speed_kmh = 350.0
deck = "prestressed-concrete"
track = "ballasted"
""",
    "sim": FIG1_DECK + EUROSTAR_SIM,
    "sim_3modes": README_DECK + EUROSTAR_SIM,
    "dim_unilateral": FIG1_DECK + """
[train]
name = "eurostar"
model = "dim"
[analysis]
contact = "unilateral"
[speeds]
values = [300.0]
""",
}

ROOT = Path(__file__).resolve().parent.parent


def _argv(name: str, tmp: Path) -> list[str]:
    if name == "dimensionless":  # the dimensionless SIM of the paper's Figs. 6-8
        return ["dimensionless", "--ld", "0.75", "--eta", "1.5", "--mu", "0.02", "--json"]
    if name == "three_span":  # the example's deck and trains, fewer speeds
        text = (ROOT / "examples" / "three_span.toml").read_text()
        speeds = re.search(r"^step = [0-9.]+", text, re.M)
        if speeds is None:
            raise ValueError("examples/three_span.toml: no [speeds] step to thin out")
        case = tmp / "three_span.toml"
        case.write_text(text[: speeds.start()] + "step = 90.0" + text[speeds.end():])
        return ["run", str(case), "--json"]
    case = tmp / f"{name}.toml"
    case.write_text(textwrap.dedent(CASES[name]))
    if name == "check":
        return ["check", str(case), "--json"]
    if name == "dim_eurostar":  # the single-passage path too (histories, contact forces)
        return ["run", str(case), "--json", "--history", str(tmp / "h.csv"), "--speed", "300"]
    return ["run", str(case), "--json"]


WORKLOADS = [
    "envelope", "check", "three_span", "dim_eurostar", "sim", "sim_3modes", "dim_unilateral",
    "dimensionless",
]

def run(name: str) -> int:
    """Run one workload in this process (stdout swallowed); its exit status."""
    from trainbridge.cli import main

    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):
        return main(_argv(name, Path(tmp)))


if __name__ == "__main__":
    names = sys.argv[1:] or WORKLOADS
    bad = [n for n in names if n not in WORKLOADS]
    if bad:
        sys.exit(f"unknown workload(s) {bad}; known: {WORKLOADS}")
    status = 0
    for n in names:
        status |= run(n)
    os._exit(status)  # (skip interpreter teardown of numba threads)
