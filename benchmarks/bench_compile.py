"""Benchmark: compile time of every numba kernel and specialisation, with an empty cache.

Run once (the machine is shared; cold compiles are noisy under load, so the load
is printed with the numbers):  python benchmarks/bench_compile.py [WORKLOAD ...]

A child process is started with ``NUMBA_CACHE_DIR`` set to a new temporary
directory (nothing compiled), runs the workloads of
``build_support/kernel_workloads.py`` one after the other (the issue-21
commands and the interaction models) and records every numba compilation
through numba's event API (``numba:compile``): which function, which type
signature, inclusive and exclusive seconds, wall and CPU of the compiling
thread (a kernel that calls another kernel compiles the callee inside its own
compilation; numba compiles on one thread under one lock, so the CPU seconds
are the compile's own, the wall seconds include the machine's load). Printed:

1. per workload: wall time, seconds spent compiling (wall, CPU), new specialisations;
2. per function: module, number of signatures, serial/parallel twin
   (``parallel=True``), source lines, exclusive compile seconds (wall, CPU);
3. the sums, and the share of the ten largest functions.

``--src DIR`` times the package under ``DIR/src`` instead of this checkout's (a copy
of another commit, for before/after tables).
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
            stack.append([time.perf_counter(), 0.0, time.thread_time(), 0.0])

        def on_end(self, event):
            t0, child, c0, cchild = stack.pop()
            total = time.perf_counter() - t0
            cpu = time.thread_time() - c0
            if stack:
                stack[-1][1] += total
                stack[-1][3] += cpu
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
                "cpu": cpu - cchild,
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
    import trainbridge

    print(json.dumps({"records": records, "walls": walls, "package": trainbridge.__file__}))
    sys.stdout.flush()
    os._exit(0)


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT / "build_support"))
    import kernel_workloads as kw

    src = ROOT
    if argv[:1] == ["--src"]:
        src, argv = Path(argv[1]).resolve(), argv[2:]
    names = argv or kw.WORKLOADS
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(src / "src"))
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
    print(f"package: {data['package']}\n")
    print("| workload | wall [s] | compiling, wall [s] | compiling, CPU [s] | new specialisations |")
    print("|---|---:|---:|---:|---:|")
    for n in names:
        mine = [r for r in recs if r["workload"] == n]
        print(f"| {n} | {walls[n][0]:.1f} | {sum(r['exclusive'] for r in mine):.1f} | "
              f"{sum(r['cpu'] for r in mine):.1f} | {len(mine)} |")
    by = {}
    for r in recs:
        e = by.setdefault(r["function"], {"sigs": 0, "s": 0.0, "cpu": 0.0, "parallel": r["parallel"],
                                          "lines": r["lines"], "first": r["workload"]})
        e["sigs"] += 1
        e["s"] += r["exclusive"]
        e["cpu"] += r["cpu"]
    total = sum(e["s"] for e in by.values())
    cpu = sum(e["cpu"] for e in by.values())
    print("\n| function | signatures | parallel | lines | compile, wall [s] | compile, CPU [s] | first needed by |")
    print("|---|---:|:-:|---:|---:|---:|---|")
    for f, e in sorted(by.items(), key=lambda kv: -kv[1]["cpu"]):
        print(f"| {f} | {e['sigs']} | {'yes' if e['parallel'] else ''} | {e['lines']} | "
              f"{e['s']:.2f} | {e['cpu']:.2f} | {e['first']} |")
    top = sum(sorted((e["cpu"] for e in by.values()), reverse=True)[:10])
    print(f"\n{len(by)} functions, {len(recs)} specialisations, {total:.1f} s compiling in all "
          f"({cpu:.1f} s of CPU); the ten largest {top:.1f} s of CPU ({100 * top / max(cpu, 1e-9):.0f} %)")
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
