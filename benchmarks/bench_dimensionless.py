"""Benchmark: the dimensionless SIM kernel, this checkout against another commit's, in one process.

    python benchmarks/bench_dimensionless.py [--old COMMIT]   (default: HEAD~1)

The other commit's ``analysis/dimensionless/_kernel.py`` is loaded from git into a temporary
module and compiled beside this one; both integrate the passages of the paper's Figs. 6-8 kind
(15 axles, L/d 0.75 / 1 / 2, eta 0.5-4, mu 0.02) in turns, best of 5, and their histories are
compared bit for bit. Prints the seconds of each and the ratio.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
KERNEL = "src/trainbridge/analysis/dimensionless/_kernel.py"


def _old_kernel(commit: str):
    text = subprocess.run(["git", "show", f"{commit}:{KERNEL}"], cwd=ROOT, check=True,
                          capture_output=True, text=True).stdout
    path = Path(tempfile.mkdtemp()) / "old_dimensionless_kernel.py"
    path.write_text(text.replace("cache=True", "cache=False"))
    spec = importlib.util.spec_from_file_location("old_dimensionless_kernel", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.newmark_sim


def _cases():
    from trainbridge.analysis import dimensionless as D

    out = []
    for ld in (0.75, 1.0, 2.0):
        for eta in (0.5, 1.0, 2.0, 4.0):
            p = D.DimensionlessParameters(eta=eta, mu=0.02, ld=ld, n_axles=15)
            tau = p.entry_times()
            h = p.time_step()
            n = int((tau[-1] + 1.0 / p.speed) / h) + 1
            out.append(((p.eta, p.mu, p.mu1, p.speed, p.zeta, p.zeta_t, tau, h, n)))
    return out


def main(argv):
    commit = argv[argv.index("--old") + 1] if "--old" in argv else "HEAD~1"
    from trainbridge.analysis.dimensionless._kernel import newmark_sim as new

    old = _old_kernel(commit)
    cases = _cases()
    for f in (old, new):  # compile both first
        f(*cases[0])
    same = all(all(np.array_equal(a, b) for a, b in zip(old(*c), new(*c))) for c in cases)
    best = {"old": 1e9, "new": 1e9}
    for _ in range(5):
        for name, f in (("old", old), ("new", new)):
            t0 = time.perf_counter()
            for c in cases:
                f(*c)
            best[name] = min(best[name], time.perf_counter() - t0)
    print(f"{len(cases)} passages, 15 axles: {commit} {best['old'] * 1e3:.1f} ms, this checkout "
          f"{best['new'] * 1e3:.1f} ms, ratio {best['new'] / best['old']:.2f}; histories bit-identical: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
