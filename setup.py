"""Build hook: compile the numba kernels into the wheel, so an installation starts warm.

Everything else is in pyproject.toml. After the usual ``build_py`` copy of the
package into the build folder, the commands of
``build_support/kernel_workloads.py`` run against that copy, in two processes
at once; numba writes each kernel's machine code next to its module
(``__pycache__/*.nbi, *.nbc``), and the wheel carries these files. numba keys
them on the module's content (not its path or date), the numba release and
this machine's CPU, so the installed package loads them instead of compiling;
on another CPU or numba release it compiles on first use as before.

``TRAINBRIDGE_NO_PRECOMPILE=1`` skips it (a wheel for other machines). A failed
compilation never fails the build: the package then compiles on first use.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
WORKLOADS = HERE / "build_support" / "kernel_workloads.py"


class BuildPyWithKernels(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False) or os.environ.get("TRAINBRIDGE_NO_PRECOMPILE"):
            return
        if not WORKLOADS.exists():
            return
        sys.path.insert(0, str(WORKLOADS.parent))
        from kernel_workloads import GROUPS
        lib = Path(self.build_lib).resolve()
        env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
        env["PYTHONPATH"] = os.pathsep.join([str(lib), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
        t0 = time.perf_counter()
        procs = [
            subprocess.Popen([sys.executable, str(WORKLOADS), *group], env=env, cwd=str(lib),
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            for group in GROUPS
        ]
        for p in procs:
            _, err = p.communicate()
            if p.returncode:
                print(f"trainbridge: kernels not compiled ahead ({err.strip().splitlines()[-1:]}); "
                      "they will compile on first use", file=sys.stderr)
        n = sum(1 for _ in lib.rglob("*.nbc"))
        print(f"trainbridge: {n} compiled kernels in {time.perf_counter() - t0:.0f} s", file=sys.stderr)


setup(cmdclass={"build_py": BuildPyWithKernels})
