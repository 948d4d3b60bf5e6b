"""Benchmark: compile time of every numba kernel and specialisation, with an empty cache.

Run once (the machine is shared; cold compiles are noisy under load, so the load
is printed with the numbers):  python benchmarks/bench_compile.py [WORKLOAD ...]

A child process is started with ``NUMBA_CACHE_DIR`` set to a new temporary
directory (nothing compiled), runs the workloads of
``build_support/kernel_workloads.py`` one after the other (the issue-21
commands and the interaction models) and records every numba compilation
through numba's event API (``numba:compile``): which function, which type
signature, inclusive and exclusive seconds (a kernel that calls another
kernel compiles the callee inside its own compilation). Printed:

1. per workload: wall time, seconds spent compiling, new specialisations;
2. per function: module, number of signatures, serial/parallel twin
   (``parallel=True``), source lines, exclusive compile seconds;
3. the sum, and the share of the ten largest functions.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _child(names: list[str]) -> None:
    import inspect

    from numba.core import event as ev

    sys.path.insert(0, str(ROOT / "build_support"))
    import kernel_workloads as kw

    records, stack = [], []

    class Recorder(ev.Listener):
        def on_start(self, event):
            stack.append([time.perf_counter(), 0.0])

        def on_end(self, event):
            t0, child = stack.pop()
            total = time.perf_counter() - t0
            if stack:
                stack[-1][1] += total
            disp = event.data["dispatcher"]
            f = disp.py_func
            try:
                lines = len(inspect.getsourcelines(f)[0])
            except OSError:
                lines = 0
            records.append({
                "function": f"{f.__module__.rsplit('.', 1)[-1]}.{f.__qualname__}",
                "signature": str(tuple(event.data["args"]))[:200],
                "parallel": bool(disp.targetoptions.get("parallel")),
                "lines": lines,
                "inclusive": total,
                "exclusive": total - child,
                "workload": current[0],
            })

    ev.register("numba:compile", Recorder())
    current = [None]
    walls = {}
    for n in names:
        current[0] = n
        t0 = time.perf_counter()
        status = kw.run(n)
        walls[n] = (time.perf_counter() - t0, status)
    print(json.dumps({"records": records, "walls": walls}))
    sys.stdout.flush()
    os._exit(0)


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT / "build_support"))
    import kernel_workloads as kw

    names = argv or kw.WORKLOADS
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(ROOT / "src"))
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, __file__, "--child", *names], env=env,
                             capture_output=True, text=True)
        wall = time.perf_counter() - t0
    if out.returncode:
        print(out.stderr[-3000:], file=sys.stderr)
        return 1
    data = json.loads(out.stdout.strip().splitlines()[-1])
    recs, walls = data["records"], data["walls"]
    print(f"# cold compile, numba cache empty; load {load0:.1f} -> {os.getloadavg()[0]:.1f} "
          f"(uptime 1-min), {os.cpu_count()} cores; whole child {wall:.1f} s\n")
    print("| workload | wall [s] | compiling [s] | new specialisations |")
    print("|---|---:|---:|---:|")
    for n in names:
        mine = [r for r in recs if r["workload"] == n]
        print(f"| {n} | {walls[n][0]:.1f} | {sum(r['exclusive'] for r in mine):.1f} | {len(mine)} |")
    by = {}
    for r in recs:
        e = by.setdefault(r["function"], {"sigs": 0, "s": 0.0, "parallel": r["parallel"],
                                          "lines": r["lines"], "first": r["workload"]})
        e["sigs"] += 1
        e["s"] += r["exclusive"]
    total = sum(e["s"] for e in by.values())
    print("\n| function | signatures | parallel | lines | compile [s] | first needed by |")
    print("|---|---:|:-:|---:|---:|---|")
    for f, e in sorted(by.items(), key=lambda kv: -kv[1]["s"]):
        print(f"| {f} | {e['sigs']} | {'yes' if e['parallel'] else ''} | {e['lines']} | "
              f"{e['s']:.2f} | {e['first']} |")
    top = sum(sorted((e["s"] for e in by.values()), reverse=True)[:10])
    print(f"\n{len(by)} functions, {len(recs)} specialisations, {total:.1f} s compiling in all; "
          f"the ten largest {top:.1f} s ({100 * top / max(total, 1e-9):.0f} %)")
    multi = {f: e["sigs"] for f, e in by.items() if e["sigs"] > 1}
    if multi:
        print("more than one signature:", ", ".join(f"{f} ({n})" for f, n in sorted(multi.items())))
        for f in sorted(multi):
            for r in recs:
                if r["function"] == f:
                    print(f"    {f}: {r['signature']}")
    return 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child"]:
        _child(sys.argv[2:])
    sys.exit(main(sys.argv[1:]))
