"""Benchmark: first run against second run on a fresh installation (issue 21).

Run ONCE (heavy on a shared machine):  python benchmarks/bench_first_run.py [--keep DIR] [--wheel W]

``--wheel W`` installs an already built wheel instead of building one (``pip wheel .
--no-deps``, timed apart), when the machine is too busy to build twice.

In one go:
1. a new virtual environment; ``pip install .`` of this checkout, timed (the
   kernels are compiled into the wheel by setup.py);
2. no other compiled cache: a fresh environment, ``NUMBA_CACHE_DIR`` unset (when
   set, numba would look only there and ignore the wheel's cache), so the only
   compiled code is what the wheel brought;
3. each command of the issue twice, first and second run, as the user types it:
   the HSLM-A envelope on the README deck (3 210 passages), the DIM Eurostar
   at 31 speeds, ``trainbridge check`` of a 20 m deck, ``examples/three_span.toml``;
   then the web app: a new server, its first DIM run (``/api/run``) timed, and a
   second one;
4. ``trainbridge reproduce all --out figures`` (the README's first command is
   install + this), once;
5. the results of first and second runs compared byte for byte.

Prints one table (first, second, ratio) and the README first-command total,
with the load (``uptime``) before and after.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "build_support"))
import kernel_workloads as kw  # noqa: E402


def _strip_clock(x):
    """The JSON without wall-clock fields (``*seconds*``, ``elapsed``): the rest must be identical."""
    if isinstance(x, dict):
        return {k: _strip_clock(v) for k, v in x.items() if "second" not in k and "elapsed" not in k}
    if isinstance(x, list):
        return [_strip_clock(v) for v in x]
    return x


def _same(a, b) -> bool:
    return _strip_clock(json.loads(a)) == _strip_clock(json.loads(b))


def _timed(cmd, env, cwd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if p.returncode:
        raise SystemExit(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return dt, p.stdout


def _web_dim(tb, env, cwd, case_text):
    """A new server; seconds of its first and second DIM run."""
    proc = subprocess.Popen([str(tb), "serve", "--port", "0"], env=env, cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        url = proc.stdout.readline().strip().rstrip("/")
        for _ in range(600):
            try:
                urllib.request.urlopen(url + "/api/health", timeout=5).read()
                break
            except OSError:
                time.sleep(0.1)
        times, bodies = [], []
        for _ in range(2):
            req = urllib.request.Request(url + "/api/run", data=case_text.encode(), method="POST",
                                         headers={"Content-Type": "application/toml"})
            t0 = time.perf_counter()
            with urllib.request.urlopen(req, timeout=1200) as r:
                bodies.append(r.read())
            times.append(time.perf_counter() - t0)
        return times, bodies
    finally:
        proc.terminate()
        proc.wait(30)


ISSUE_SPEEDS = {
    "envelope": "[speeds]\nstart = 100.0\nstop = 420.0\nstep = 1.0\n",  # 321 speeds x 10 trains
    "dim_eurostar": "[speeds]\nstart = 250.0\nstop = 400.0\nstep = 5.0\n",  # 31 speeds
}
"""The issue's speeds (the build's workloads run the same cases at a few speeds only)."""


def _issue_case(name: str) -> str:
    """The case of the build workload ``name`` with the issue's speeds."""
    text = textwrap.dedent(kw.CASES[name])
    if name in ISSUE_SPEEDS:
        text = text[: text.index("[speeds]")] + ISSUE_SPEEDS[name]
    return text


def main(argv) -> int:
    keep = argv[argv.index("--keep") + 1] if "--keep" in argv else None
    wheel = argv[argv.index("--wheel") + 1] if "--wheel" in argv else None
    work = Path(keep or tempfile.mkdtemp(prefix="tb-first-run-"))
    work.mkdir(parents=True, exist_ok=True)
    venv = work / "venv"
    shutil.rmtree(venv, ignore_errors=True)
    up0 = os.getloadavg()
    print(f"load before: {up0[0]:.1f} {up0[1]:.1f} {up0[2]:.1f}; {os.cpu_count()} cores; in {work}")
    # a copy of the checkout without caches, so nothing compiled travels along
    src = work / "src-copy"
    shutil.rmtree(src, ignore_errors=True)
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        "__pycache__", "*.egg-info", "build", ".ci-venv", ".venv", "figures", "*.sqlite", ".git"))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    t_venv = time.perf_counter() - t0
    py, tb = venv / "bin" / "python", venv / "bin" / "trainbridge"
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "VIRTUAL_ENV") and not k.startswith("NUMBA_CACHE")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env['PATH']}"
    target = str(Path(wheel).resolve()) if wheel else "."
    t_install, _ = _timed([str(py), "-m", "pip", "install", "--quiet", target], env, src)
    print(f"venv {t_venv:.1f} s, pip install {target} {t_install:.1f} s", flush=True)
    n_shipped = sum(1 for _ in next(venv.glob("lib/python*/site-packages/trainbridge")).rglob("*.nbc"))

    cases = work / "cases"
    cases.mkdir(exist_ok=True)
    cmds = {}
    for name in ("envelope", "dim_eurostar", "check"):
        p = cases / f"{name}.toml"
        p.write_text(_issue_case(name))
        cmds[name] = [str(tb), "check" if name == "check" else "run", str(p), "--json"]
    cmds["three_span"] = [str(tb), "run", str(src / "examples" / "three_span.toml"), "--json"]
    labels = {"envelope": "HSLM-A envelope, 3 210 passages, README deck",
              "dim_eurostar": "DIM Eurostar, 31 speeds", "check": "`trainbridge check`, 20 m deck",
              "three_span": "`examples/three_span.toml`"}
    rows = []
    for name, cmd in cmds.items():
        t1, out1 = _timed(cmd, env, work)
        t2, out2 = _timed(cmd, env, work)
        same = _same(out1, out2)
        rows.append((labels[name], t1, t2, same))
        print(f"  {name}: {t1:.2f} s / {t2:.2f} s", flush=True)
    (times, bodies) = _web_dim(tb, env, work, _issue_case("dim_eurostar"))
    rows.append(("web app, first DIM run in a new server", times[0], times[1], _same(bodies[0], bodies[1])))
    t_rep, _ = _timed([str(tb), "reproduce", "all", "--out", str(work / "figures")], env, work)
    up1 = os.getloadavg()
    print("\n| command | first run [s] | second run [s] | ratio | identical |")
    print("|---|---:|---:|---:|:-:|")
    for label, t1, t2, same in rows:
        print(f"| {label} | {t1:.2f} | {t2:.2f} | {t1 / t2:.2f}x | {'yes' if same else 'NO'} |")
    print(f"\nREADME first command: pip install {'(wheel) ' if wheel else '. '}{t_install:.1f} s "
          f"+ reproduce all {t_rep:.1f} s = "
          f"{t_install + t_rep:.1f} s (venv creation {t_venv:.1f} s not counted)")
    site = next(venv.glob("lib/python*/site-packages/trainbridge"))
    print(f"numba cache files in the installed package after the runs: "
          f"{sum(1 for _ in site.rglob('*.nbc'))} (the wheel brought {n_shipped})")
    print(f"load after: {up1[0]:.1f} {up1[1]:.1f} {up1[2]:.1f}")
    if not keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
