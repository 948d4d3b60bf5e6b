"""The one place where the numerical kernels are handed to numba.

Every kernel module imports its decorators from here
(``from ._compile import njit``) instead of from numba, so that

* the private numba option ``_nrt=False`` (compile without numba's reference
  counted runtime: smaller, faster code for kernels that allocate no arrays)
  is used only where the installed numba release accepts it; a release that
  no longer knows the option gets plain compilation (same results, the
  runtime left in), never an error at the first call;
* every kernel is cached on disk (``cache=True``) unless a caller says
  otherwise;
* the time spent compiling is counted (:func:`compile_seconds`) and the start
  of a compilation can be announced (:func:`on_compile_start`): progress bars
  leave it out of their ETA and say once that code is being compiled;
* sweeps run one kernel that releases the GIL (``nogil=True``) per speed on
  Python threads (:func:`in_threads`) instead of a ``parallel=True`` twin of
  it: numba compiles (and LLVM optimises) every kernel a compiled caller calls
  once more inside that caller, so a parallel sweep around a passage kernel
  compiled the whole passage a second time.

numba is imported here, so importing this module loads numba; the package
imports kernel modules lazily (``import trainbridge`` does not load numba).
"""

from __future__ import annotations

import itertools
import threading
import time

import numba
from numba.core import event as _event

__all__ = [
    "njit", "nrt_option_accepted", "compile_seconds", "on_compile_start",
    "cold_compile_estimate", "in_threads",
]


def _numba_knows(option: str) -> bool:
    """True if the installed numba's CPU target lists ``option`` as a target option."""
    try:
        from numba.core.cpu import CPUTargetOptions
        from numba.core.options import TargetOptions
    except ImportError:  # internal layout changed: assume the option is gone
        return False
    return isinstance(getattr(CPUTargetOptions, option, None), TargetOptions.Mapping)


def nrt_option_accepted() -> bool:
    """True if the installed numba release accepts ``_nrt`` (checked at each decoration)."""
    return _numba_knows("_nrt")


def njit(*args, **options):
    """``numba.njit`` with ``cache=True`` by default and the private options guarded.

    Used exactly like ``numba.njit``: bare (``@njit``), with options
    (``@njit(nogil=True)``) or with signatures. A private option the
    installed numba does not accept is dropped (plain compilation).
    """
    options.setdefault("cache", True)
    if "_nrt" in options and not nrt_option_accepted():
        del options["_nrt"]
    return numba.njit(*args, **options)


class _CompileClock(_event.Listener):
    """Seconds spent in numba compilations of this process (outermost ones only: a kernel
    compiles the kernels it calls inside its own compilation). numba compiles under one
    global lock, so the events never interleave."""

    def __init__(self):
        self.depth = 0
        self.t0 = 0.0
        self.seconds = 0.0
        self.callbacks = []
        self.lock = threading.Lock()

    def on_start(self, event):
        if self.depth == 0:
            self.t0 = time.perf_counter()
            for cb in list(self.callbacks):
                try:
                    cb(event.data["dispatcher"].py_func)
                except Exception:  # an announcement never breaks a compilation
                    pass
        self.depth += 1

    def on_end(self, event):
        self.depth -= 1
        if self.depth == 0:
            self.seconds += time.perf_counter() - self.t0

    def now(self) -> float:
        extra = time.perf_counter() - self.t0 if self.depth > 0 else 0.0
        return self.seconds + extra


_CLOCK = _CompileClock()
_event.register("numba:compile", _CLOCK)


def compile_seconds() -> float:
    """Seconds this process has spent compiling kernels so far (a compilation under way included)."""
    return _CLOCK.now()


def on_compile_start(callback) -> None:
    """Call ``callback(python_function)`` whenever an outermost kernel compilation starts."""
    with _CLOCK.lock:
        if callback not in _CLOCK.callbacks:
            _CLOCK.callbacks.append(callback)


# Seconds to compile, with an empty cache on 2 cores, what a first command needs from each
# kernel module (benchmarks/bench_compile.py: the CPU seconds of the compiling thread,
# 2026-12-24, docs/benchmarks.md); only for the notice, an order of magnitude.
_COLD_SECONDS = {
    "_sine_load_kernels": 20.0,
    "_general_load_kernels": 30.0,
    "_force_kernels": 15.0,
    "_coupled_kernels": 30.0,
    "_unilateral_kernels": 20.0,
    "_kernel": 5.0,
}


def cold_compile_estimate(py_func=None) -> float:
    """About how long a first compilation of the kernels of ``py_func``'s module takes [s]."""
    module = getattr(py_func, "__module__", "") or ""
    return _COLD_SECONDS.get(module.rsplit(".", 1)[-1], 30.0)


def in_threads(one, total: int, workers: int | None = None, progress=None) -> None:
    """``one(i)`` for every ``i < total`` on ``workers`` threads (default numba's number of
    threads), the calling one included, never more threads than indices.

    ``one`` calls a kernel compiled with ``nogil=True``, so the threads compute at the same
    time. Each thread takes the next index as it finishes one (passages differ in cost); the
    first exception raised by ``one`` is raised here once every thread has stopped.
    ``progress(done, total)``, if given, is called after each ``one`` (one call at a time, from
    the thread that finished it)."""
    if workers is None:
        workers = numba.get_num_threads()
    lock = threading.Lock()
    done = [0]

    def run(i):
        one(i)
        if progress is not None:
            with lock:
                done[0] += 1
                progress(done[0], total)

    if workers <= 1 or total <= 1:
        for i in range(total):
            run(i)
        return
    from concurrent.futures import ThreadPoolExecutor

    ids = itertools.count()  # next() is atomic under the GIL: each index is taken once

    def work():
        for i in ids:
            if i >= total:
                return
            run(i)

    with ThreadPoolExecutor(min(workers, total) - 1) as pool:
        others = [pool.submit(work) for _ in range(min(workers, total) - 1)]
        try:
            work()
        finally:
            errors = [f.exception() for f in others]
    for e in errors:
        if e is not None:
            raise e
