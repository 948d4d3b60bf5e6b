"""The numba kernels compiled into the wheel, named by their argument types.

``kernel_signatures.txt`` lists every kernel that the commands of ``kernel_workloads.py`` call
from Python, one line per specialisation: ``module:function (argument types)`` in numba's
spelling. Compiling exactly these specialisations compiles (and caches) everything they call, so
the wheel build computes nothing: its environment needs numba and numpy only, not SciPy or
pydantic, and is ready about 10 s sooner (docs/benchmarks.md).

    python build_support/kernel_signatures.py --record   # rewrite the list (a kernel's arguments changed)
    python build_support/kernel_signatures.py GROUP      # compile group 0 or 1 (the wheel build)

The list is checked against the workloads by tests/test_build_workloads.py. A line that no longer
parses or compiles (another numba release) is reported and skipped: that kernel compiles on first
use, as without the list.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
LIST = HERE / "kernel_signatures.txt"
HEADER = """\
# The numba kernels trainbridge calls from Python in the commands of kernel_workloads.py, with
# the argument types of each call. Written by `python build_support/kernel_signatures.py --record`.
"""

GROUPS = (
    ("trainbridge.solvers._sine_load_kernels", "trainbridge.solvers._general_load_kernels",
     "trainbridge.solvers._force_kernels:event_grid", "trainbridge.solvers._coupled_kernels:time_grid",
     "trainbridge.solvers._coupled_kernels:grid_times", "trainbridge.analysis.dimensionless._kernel"),
    ("trainbridge.solvers._force_kernels", "trainbridge.solvers._coupled_kernels",
     "trainbridge.solvers._unilateral_kernels"),
)
"""Two groups of about equal compile time, one process each at wheel build: kernel modules, or
``module:function`` for a kernel that calls nothing of its module (a kernel compiles the
functions it calls, so a module's kernels that share them stay in one process). Seconds alone,
each module in its own process (2026-12-24, a quiet hour): sine 15.6, any shapes 23.0, load
effects 13.7, coupled 25.3, unilateral contact 11.9, dimensionless 1.9; the two groups alone 39
and 43 s (the second shares much between its modules); in the wheel build, both compiling, 44-50
and 48-55 s. None of the other partitions tried was better: any shapes with coupled 53 / 38 s,
sine with coupled 45 / 41 s, unilateral with any shapes 38 / 53 s."""


def group_of(module: str, function: str) -> int:
    """The group that compiles ``module:function``: the one naming it, else the one naming its module."""
    for i, g in enumerate(GROUPS):
        if f"{module}:{function}" in g:
            return i
    return next(i for i, g in enumerate(GROUPS) if module in g)


def read(path: Path = LIST) -> list[tuple[str, str, str]]:
    """``(module, function, argument types)`` of every line of the list."""
    out = []
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, types = line.partition(" ")
            module, _, function = name.partition(":")
            out.append((module, function, types))
    return out


def parse_types(text: str) -> tuple:
    """numba types from their printed form, e.g. ``(float64, Array(int64, 1, 'C', False, aligned=True))``."""
    from numba.core import types

    names = {k: v for k, v in vars(types).items() if not k.startswith("_")}
    names["bool"] = types.boolean
    value = eval(text, {"__builtins__": {}}, names)  # (a file of this source tree)
    return value if isinstance(value, tuple) else (value,)


def compile_group(group: int) -> list[str]:
    """Compile the listed specialisations of group ``group``; the failures, one line each."""
    import importlib

    errors = []
    for module, function, types in read():
        if group_of(module, function) != group:
            continue
        try:
            getattr(importlib.import_module(module), function).compile(parse_types(types))
        except Exception as exc:  # noqa: BLE001 (a kernel that fails compiles on first use)
            first = (str(exc).splitlines() or [""])[0][:200]
            errors.append(f"{module}:{function}: {type(exc).__name__}: {first}")
    return errors


def called_from_python(workloads) -> list[str]:
    """Run ``workloads`` in this process and return the list's lines: every kernel specialisation
    a Python call asked for (compiled or loaded from the cache alike; not the functions a kernel
    calls inside itself)."""
    from numba.core.dispatcher import Dispatcher

    sys.path.insert(0, str(HERE))
    import kernel_workloads

    seen = set()
    original = Dispatcher._compile_for_args

    def recording(self, *args, **kws):
        before = set(self.signatures)
        try:
            return original(self, *args, **kws)
        finally:
            f = self.py_func
            for sig in set(self.signatures) - before:
                seen.add(f"{f.__module__}:{f.__qualname__} {sig}")

    Dispatcher._compile_for_args = recording
    try:
        for name in workloads:
            if kernel_workloads.run(name):
                raise RuntimeError(f"workload {name} failed")
    finally:
        Dispatcher._compile_for_args = original
    lines = sorted(line for line in seen if line.startswith("trainbridge."))
    for line in lines:  # every line must read back as the same types
        text = line.partition(" ")[2]
        if str(parse_types(text)) != text:
            raise ValueError(f"the types of {line!r} do not read back")
    return lines


def _main(argv: list[str]) -> int:
    if argv[:1] == ["--record"]:  # in a child: the workloads' state stays out of this process
        out = subprocess.run([sys.executable, __file__, "--called"], check=True,
                             capture_output=True, text=True).stdout
        LIST.write_text(HEADER + out.strip() + "\n")
        print(f"{len(read())} specialisations written to {LIST}")
        return 0
    if argv[:1] == ["--called"]:  # the lines the workloads ask for now (tests compare)
        sys.stdout.write("\n".join(called_from_python(argv[1:] or _workloads())) + "\n")
        sys.stdout.flush()
        os._exit(0)
    errors = []
    for group in argv:
        errors += compile_group(int(group))
    for e in errors:
        print(e, file=sys.stderr)
    sys.stderr.flush()
    os._exit(1 if errors else 0)  # (skip interpreter teardown of numba threads)


def _workloads() -> list[str]:
    sys.path.insert(0, str(HERE))
    import kernel_workloads

    return kernel_workloads.WORKLOADS


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
