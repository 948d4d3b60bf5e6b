"""Compile the numba kernels for the wheel: started early, in the background, collected at build.

``pip install .`` calls the build backend in steps: the build requirements are installed,
then ``get_requires_for_build_wheel`` and ``prepare_metadata_for_build_wheel`` (a few
seconds), then pip resolves and collects every run-time dependency (about 15 s of index
queries, the cores nearly idle), and only then ``build_wheel``. :func:`start`, called by the
early steps (``build_support/backend.py``), begins the compile right after the build
requirements are in: a copy of ``src/trainbridge`` in a staging folder of the source tree's
``build`` folder (the user's own, never a shared temporary directory that another account could
fill first), named after the content of the sources, the Python and the numba release, and the
kernels of ``kernel_signatures.txt`` are compiled there in two detached processes (their own
session, no pipe back to pip, so pip never waits for them). :func:`collect`, called by ``build_py``
(``setup.py``), waits for them and copies numba's cache files (``__pycache__/*.nbi, *.nbc``)
into the wheel's build folder; numba keys them on the module's content, not its path, so the
copy loads them. Without a staged compile of the same sources (another build tool, a source
changed in between) :func:`collect` compiles in the build folder itself, as before.

A failed compilation never fails the build: the package then compiles on first use.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
COMPILER = HERE / "kernel_signatures.py"
SIGNATURES = HERE / "kernel_signatures.txt"
STAGE_PREFIX = "trainbridge-kernels-"
STALE_SECONDS = 86400.0
"""A staging folder left this long (a build that stopped after its metadata) is removed."""
WAIT_SECONDS = 3600.0
"""Longest wait for a staged compile; then the build goes on without it."""


def wanted() -> bool:
    """False where the kernels are not compiled ahead: ``TRAINBRIDGE_NO_PRECOMPILE`` set, or no
    list of kernels (a tree without build_support)."""
    return not os.environ.get("TRAINBRIDGE_NO_PRECOMPILE") and SIGNATURES.exists()


def _sources(root: Path) -> list[Path]:
    return sorted(p for p in (root / "src" / "trainbridge").rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts)


def stage_dir(root: Path) -> Path:
    """The staging folder of these sources, this Python and this numba release."""
    import numba

    h = hashlib.sha256()
    h.update(f"{sys.version}|{numba.__version__}|".encode())
    extra = [("compiler", COMPILER), ("signatures", SIGNATURES)]
    for name, p in [(str(p.relative_to(root)), p) for p in _sources(root)] + extra:
        h.update(name.encode())
        h.update(p.read_bytes())
    return root / "build" / f"{STAGE_PREFIX}{h.hexdigest()[:20]}"


def _child_env(lib: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
    env["PYTHONPATH"] = os.pathsep.join([str(lib), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return env


def compile_in(lib: Path) -> tuple[list[str], list[float]]:
    """Compile the listed kernels of the package in ``lib``, a group of modules per process, two
    at once. Returns the last line of each failed group's error output (empty: all compiled) and
    each group's wall seconds."""
    sys.path.insert(0, str(HERE))
    from kernel_signatures import GROUPS

    t0 = time.perf_counter()
    procs = [subprocess.Popen([sys.executable, str(COMPILER), str(group)], env=_child_env(lib),
                              cwd=str(lib), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True)
             for group in range(len(GROUPS))]
    seconds = [0.0] * len(procs)
    while not all(seconds):
        for i, p in enumerate(procs):
            if not seconds[i] and p.poll() is not None:
                seconds[i] = time.perf_counter() - t0
        time.sleep(0.1)
    errors = []
    for p in procs:
        _, err = p.communicate()
        if p.returncode:
            errors.append((err.strip().splitlines() or [f"exit status {p.returncode}"])[-1])
    return errors, seconds


def _remove_stale(root: Path, now: float) -> None:
    for d in (root / "build").glob(STAGE_PREFIX + "*"):
        try:
            if now - d.stat().st_mtime > STALE_SECONDS:
                shutil.rmtree(d, ignore_errors=True)
        except OSError:
            pass


def start(root: Path) -> None:
    """Begin compiling the kernels of the sources under ``root`` in the background (once per
    content: a second call finds the staging folder and returns)."""
    if not wanted() or os.name != "posix":  # (a detached session and its pid check are POSIX)
        return
    try:
        _remove_stale(root, time.time())
        stage = stage_dir(root)
        stage.parent.mkdir(exist_ok=True)
        stage.mkdir()  # atomic: one build starts it
    except (OSError, ImportError):
        return
    try:
        shutil.copytree(root / "src" / "trainbridge", stage / "lib" / "trainbridge",
                        ignore=shutil.ignore_patterns("__pycache__"))
        log = open(stage / "log", "w")
        proc = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), "--stage", str(stage)],
                                stdin=subprocess.DEVNULL, stdout=log, stderr=log, cwd=str(stage),
                                start_new_session=True)
        log.close()
        (stage / "pid").write_text(str(proc.pid))
    except OSError:
        shutil.rmtree(stage, ignore_errors=True)


def _run_stage(stage: Path) -> None:
    """The detached process: compile in the staging copy, then write ``done`` (the errors)."""
    errors, seconds = compile_in(stage / "lib")
    tmp = stage / "done.tmp"
    tmp.write_text(json.dumps({"errors": errors, "seconds": seconds}))
    tmp.replace(stage / "done")


def _running(stage: Path) -> bool:
    """True while the staged compile's process is alive (or its pid not yet written)."""
    try:
        pid = int((stage / "pid").read_text())
    except FileNotFoundError:
        try:  # being started (the pid comes right after the copy), or gone
            return time.time() - stage.stat().st_mtime < 60.0
        except OSError:
            return False
    except (OSError, ValueError):
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _copy_caches(src_lib: Path, dst_lib: Path) -> int:
    n = 0
    for f in src_lib.rglob("__pycache__/*.nb[ic]"):
        target = dst_lib / f.relative_to(src_lib)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(f, target)
        n += f.suffix == ".nbc"
    return n


def collect(root: Path, build_lib: Path) -> None:
    """Put the compiled kernels into ``build_lib``: from the staged compile of these sources if
    one was started (waiting for it), else by compiling there now."""
    if not wanted():
        return
    t0 = time.perf_counter()
    try:
        stage = stage_dir(root)
    except ImportError:
        return
    errors, n, seconds = None, 0, []
    if stage.is_dir():
        done = stage / "done"
        while not done.exists() and time.perf_counter() - t0 < WAIT_SECONDS:
            if not stage.is_dir() or (not _running(stage) and not done.exists()):
                break  # collected by another build, or stopped without finishing: compile here
            time.sleep(0.2)
        try:
            result = json.loads(done.read_text())
            errors, seconds = result["errors"], result["seconds"]
            n = _copy_caches(stage / "lib" / "trainbridge", build_lib / "trainbridge")
        except (OSError, ValueError, KeyError):
            errors = None  # removed or never finished: compile here
        shutil.rmtree(stage, ignore_errors=True)
    if errors is None:
        errors, seconds = compile_in(build_lib)
        n = sum(1 for _ in build_lib.rglob("*.nbc"))
    for e in errors:
        print(f"trainbridge: kernels not compiled ahead ({e}); they will compile on first use",
              file=sys.stderr)
    groups = ", ".join(f"{s:.0f}" for s in seconds)
    print(f"trainbridge: {n} compiled kernels (groups {groups} s), {time.perf_counter() - t0:.0f} s "
          "waited in the wheel build", file=sys.stderr)


if __name__ == "__main__":
    if sys.argv[1:2] == ["--stage"]:
        _run_stage(Path(sys.argv[2]))
