"""The wheel build's staged compile (build_support/kernel_precompile.py): begun early in a
staging folder of the source tree's build folder named after the sources' content, collected
into the build folder by build_py.
The compile itself is replaced here by a stand-in that writes cache-like files: what is tested
is the staging (which folder, when it is reused, when the build compiles in place instead)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture()
def kp(monkeypatch, tmp_path):
    if not (ROOT / "build_support" / "kernel_precompile.py").exists():
        pytest.skip("not a source checkout")
    monkeypatch.syspath_prepend(str(ROOT / "build_support"))
    import kernel_precompile

    monkeypatch.delenv("TRAINBRIDGE_NO_PRECOMPILE", raising=False)
    return kernel_precompile


def _tree(root: Path, body: str = "x = 1\n") -> Path:
    pkg = root / "src" / "trainbridge"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text(body)
    (pkg / "__pycache__").mkdir()
    (pkg / "__pycache__" / "stale.pyc").write_bytes(b"not a source")
    return root


def test_the_stage_is_named_after_the_content_not_the_place(kp, tmp_path):
    a = kp.stage_dir(_tree(tmp_path / "a"))
    b = kp.stage_dir(_tree(tmp_path / "b"))
    c = kp.stage_dir(_tree(tmp_path / "c", "x = 2\n"))
    assert a.name == b.name  # same sources elsewhere: the same compile
    assert a.name != c.name  # one changed line: another compile
    assert a.parent == tmp_path / "a" / "build" and a.name.startswith(kp.STAGE_PREFIX)
    # in the user's own tree, not a shared temporary folder another account could fill first
    assert b.parent == tmp_path / "b" / "build"


def test_a_finished_stage_is_copied_into_the_build_and_removed(kp, tmp_path, monkeypatch):
    root = _tree(tmp_path / "src")
    stage = kp.stage_dir(root)
    cache = stage / "lib" / "trainbridge" / "solvers" / "__pycache__"
    cache.mkdir(parents=True)
    (cache / "_k.f-10.py311.nbi").write_bytes(b"index")
    (cache / "_k.f-10.py311.1.nbc").write_bytes(b"code")
    (cache / "_k.cpython-311.pyc").write_bytes(b"bytecode")
    (stage / "done").write_text(json.dumps({"errors": [], "seconds": [1.0, 2.0]}))
    monkeypatch.setattr(kp, "compile_in", lambda lib: pytest.fail("compiled again"))
    build_lib = tmp_path / "build" / "lib"
    (build_lib / "trainbridge" / "solvers").mkdir(parents=True)
    kp.collect(root, build_lib)
    got = sorted(p.name for p in (build_lib / "trainbridge" / "solvers" / "__pycache__").iterdir())
    assert got == ["_k.f-10.py311.1.nbc", "_k.f-10.py311.nbi"]  # numba's files only
    assert not stage.exists()


def test_a_stage_whose_compile_died_is_compiled_in_place(kp, tmp_path, monkeypatch):
    root = _tree(tmp_path / "src")
    stage = kp.stage_dir(root)
    stage.mkdir(parents=True)
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (stage / "pid").write_text(str(dead.pid))  # finished, no "done": it stopped part way
    calls = []

    def compile_here(lib):
        calls.append(lib)
        (lib / "k.1.nbc").write_bytes(b"code")
        return [], [0.5, 0.5]

    monkeypatch.setattr(kp, "compile_in", compile_here)
    build_lib = tmp_path / "build" / "lib"
    build_lib.mkdir(parents=True)
    kp.collect(root, build_lib)
    assert calls == [build_lib] and (build_lib / "k.1.nbc").exists() and not stage.exists()


def test_no_stage_compiles_in_the_build_folder(kp, tmp_path, monkeypatch, capsys):
    root = _tree(tmp_path / "src")
    monkeypatch.setattr(kp, "compile_in", lambda lib: (["ImportError: no numba"], [0.1, 0.1]))
    kp.collect(root, tmp_path)
    err = capsys.readouterr().err
    assert "kernels not compiled ahead (ImportError: no numba)" in err  # the build goes on


def test_start_once_per_content_and_never_when_switched_off(kp, tmp_path, monkeypatch):
    root = _tree(tmp_path / "src")
    started = []
    monkeypatch.setattr(kp.subprocess, "Popen", lambda *a, **k: started.append(a[0]) or
                        type("P", (), {"pid": 12345})())
    monkeypatch.setenv("TRAINBRIDGE_NO_PRECOMPILE", "1")
    kp.start(root)
    assert started == [] and not kp.stage_dir(root).exists()
    monkeypatch.delenv("TRAINBRIDGE_NO_PRECOMPILE")
    kp.start(root)
    kp.start(root)  # the metadata hook after the requirements hook: already under way
    stage = kp.stage_dir(root)
    assert len(started) == 1 and started[0][-2:] == ["--stage", str(stage)]
    assert (stage / "lib" / "trainbridge" / "__init__.py").read_text() == "x = 1\n"
    assert not (stage / "lib" / "trainbridge" / "__pycache__").exists()
    assert (stage / "pid").read_text() == "12345"


def test_the_backend_is_setuptools_with_the_early_start():
    if not (ROOT / "build_support" / "backend.py").exists():
        pytest.skip("not a source checkout")
    import tomllib

    build = tomllib.loads((ROOT / "pyproject.toml").read_text())["build-system"]
    assert build["build-backend"] == "backend" and build["backend-path"] == ["build_support"]
    code = ("import sys; sys.path.insert(0, 'build_support'); import backend; "
            "from setuptools import build_meta as s; "
            "print(all(callable(getattr(backend, h)) for h in s.__all__ if not h.startswith('_') and h.islower() "
            "and h != 'setuptools'), backend.build_wheel is s.build_wheel, "
            "backend.get_requires_for_build_wheel is not s.get_requires_for_build_wheel)")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=60)
    assert r.stdout.split() == ["True", "True", "True"], r.stderr
