"""The wheel's build compiles the kernels by running build_support/kernel_workloads.py in
the isolated build environment, which holds only pyproject's [build-system] requires. A
workload that imports anything else fails there, and the build then ships no compiled
kernels without failing (setup.py): every first run compiles again. This test runs the
workloads with every other third-party package made unimportable."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _build_requires() -> set[str]:
    req = tomllib.loads((ROOT / "pyproject.toml").read_text())["build-system"]["requires"]
    return {r.split(">")[0].split("<")[0].split("=")[0].strip().lower() for r in req}


def test_kernel_workloads_need_only_the_build_requirements(tmp_path):
    allowed = _build_requires() | {"llvmlite"}  # numba's own
    runtime = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    names = {r.split(">")[0].split("<")[0].split("[")[0].strip().lower() for r in runtime}
    blocked = sorted(names - allowed) + ["matplotlib", "pandas"]
    assert "pydantic" not in blocked and "fatpack" in blocked  # the list means something
    code = textwrap.dedent(f"""
        import importlib.abc, sys
        BLOCKED = {blocked!r}

        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name.split(".")[0].replace("_", "-") in BLOCKED or name.split(".")[0] in BLOCKED:
                    raise ImportError(f"{{name}} is not a build requirement")
                return None

        sys.meta_path.insert(0, Block())
        sys.path.insert(0, {str(ROOT / "build_support")!r})
        import kernel_workloads as k
        for name in ("check", "dimensionless"):
            assert k.run(name) == 0, name
        print("ok")
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900,
                       cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stderr[-2000:]
