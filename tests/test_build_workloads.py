"""The wheel's build compiles the kernels of build_support/kernel_signatures.txt in the isolated
build environment, which holds only pyproject's [build-system] requires (numba, numpy). A kernel
whose compilation needs anything else (SciPy's LAPACK behind ``np.linalg``, say) fails there, and
the build then ships it uncompiled without failing: its first run compiles again. And a list that
no longer matches what the commands call ships kernels nobody loads. Both are checked here."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build_support"

pytestmark = pytest.mark.skipif(not (BUILD / "kernel_signatures.txt").exists(),
                                reason="not a source checkout")


def _names(reqs) -> set[str]:
    return {r.split(">")[0].split("<")[0].split("=")[0].split("[")[0].strip().lower() for r in reqs}


def _block_all_but_build_requirements() -> str:
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    allowed = _names(pyproject["build-system"]["requires"]) | {"llvmlite"}  # numba's own
    blocked = sorted(_names(pyproject["project"]["dependencies"]) - allowed) + ["pandas"]
    assert "scipy" in blocked and "pydantic" in blocked and "numba" not in blocked
    return textwrap.dedent(f"""
        import importlib.abc, sys
        BLOCKED = {blocked!r}

        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name.split(".")[0].replace("_", "-") in BLOCKED or name.split(".")[0] in BLOCKED:
                    raise ImportError(f"{{name}} is not a build requirement")
                return None

        sys.meta_path.insert(0, Block())
        sys.path.insert(0, {str(BUILD)!r})
    """)


def test_the_listed_kernels_compile_with_only_the_build_requirements(tmp_path):
    """Every kernel module imports without SciPy or pydantic, none uses ``np.linalg`` (SciPy's
    LAPACK at compile time), and a kernel and the unilateral contact's own inverse (written out
    for that reason) compile there, cold; the inverse without numba's shape-mismatch message (a
    few seconds of the wheel's compile where it came in)."""
    import re

    code = _block_all_but_build_requirements() + textwrap.dedent("""
        import importlib
        import numpy as np
        import kernel_signatures as k
        modules = sorted({m for m, _, _ in k.read()})
        for m in modules:
            importlib.import_module(m)
        k.read = lambda path=k.LIST, _read=k.read: [
            e for e in _read(path) if e[0] == "trainbridge.analysis.dimensionless._kernel"]
        errors = k.compile_group(k.group_of(*k.read()[0][:2]))
        assert errors == [], errors
        from numba.core import event
        compiled = []
        class Names(event.Listener):
            def on_start(self, ev):
                compiled.append(ev.data["dispatcher"].py_func.__qualname__)
            def on_end(self, ev):
                pass
        event.register("numba:compile", Names())
        from trainbridge.solvers._unilateral_kernels import _invert
        inv = np.empty((3, 3))
        _invert(np.array([[0.0, 2.0, 1.0], [1.0, 0.0, 3.0], [4.0, 1.0, 0.0]]), inv, 3)
        assert "scipy" not in sys.modules and "pydantic" not in sys.modules
        # loops, not slice copies: numba compiles a slice copy's shape-mismatch message with it
        assert compiled[0] == "_invert" and not [c for c in compiled if "shape_context" in c], compiled
        print("ok", len(modules))
    """)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}  # a cold compile
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900,
                       cwd=tmp_path, env=env)
    assert r.returncode == 0 and r.stdout.split()[:1] == ["ok"], r.stderr[-2000:]
    assert int(r.stdout.split()[1]) == 6
    assert len(list((tmp_path / "cache").rglob("*.nbc"))) >= 2
    kernels = ROOT / "src" / "trainbridge"
    for module in {m for m, _, _ in _read_list()}:
        path = kernels.joinpath(*module.split(".")[1:]).with_suffix(".py")
        assert not re.search(r"(np|numpy)\.linalg\.\w+\(", path.read_text()), path


def _kernel_signatures():
    sys.path.insert(0, str(BUILD))
    try:
        import kernel_signatures
    finally:
        sys.path.remove(str(BUILD))
    return kernel_signatures


def _read_list():
    return _kernel_signatures().read()


@pytest.mark.slow
def test_the_list_is_what_the_commands_call():
    """The workloads (the issue-21 commands and the interaction models) call exactly the listed
    specialisations from Python: a kernel whose argument types changed must be recorded again
    (``python build_support/kernel_signatures.py --record``)."""
    k = _kernel_signatures()
    r = subprocess.run([sys.executable, str(BUILD / "kernel_signatures.py"), "--called"],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    listed = [f"{m}:{f} {t}" for m, f, t in k.read()]
    assert r.stdout.split("\n")[:-1] == listed
    assert len(listed) >= 12 and all(k.parse_types(t) for _, _, t in k.read())
