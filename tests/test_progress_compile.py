"""Progress bars and the first compilation: one notice on a terminal, ETA without the compile."""

from __future__ import annotations

import io
import time

from trainbridge.analysis import progress
from trainbridge.solvers import _compile


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def _fresh_kernel():
    """A new function object each call, so numba compiles it again (no disk cache)."""

    def damped_sum(n, a):
        s = 0.0
        x = 1.0
        for i in range(n):
            x *= a
            s += x * (i % 7)
        return s

    return _compile.njit(cache=False)(damped_sum)


def test_compile_clock_counts_a_compilation():
    f = _fresh_kernel()
    c0 = _compile.compile_seconds()
    t0 = time.perf_counter()
    f(10, 0.5)
    wall = time.perf_counter() - t0
    spent = _compile.compile_seconds() - c0
    assert 0.0 < spent <= wall
    assert f(3, 0.5) == 0.5 * 0 + 0.25 * 1 + 0.125 * 2  # sum of a^(i+1) (i % 7), by hand


def test_eta_leaves_the_compile_out():
    bar = progress.ProgressBar(2, "x", stream=io.StringIO(), force=True, min_interval=0.0)
    f = _fresh_kernel()
    t0 = time.perf_counter()
    f(10, 0.5)  # the first unit of work is almost all compilation
    t_unit = time.perf_counter() - t0
    spent = _compile.compile_seconds() - bar._compile0
    bar.update(1)
    eta = bar.eta()
    # one unit done, one left: ETA = the non-compiling time of the first unit
    assert spent > 0.0
    assert eta <= t_unit - spent + 0.05
    assert eta < 0.5 * t_unit or spent < 0.1


def test_one_notice_on_a_terminal_and_none_elsewhere(monkeypatch):
    monkeypatch.setattr(progress, "_announced", False)
    monkeypatch.setattr(progress, "_notice_stream", None)
    quiet = io.StringIO()
    progress.ProgressBar(1, "x", stream=quiet)  # not a terminal: no notice registered
    _fresh_kernel()(5, 0.5)
    assert "compiling" not in quiet.getvalue()
    term = _Terminal()
    progress.ProgressBar(1, "x", stream=term)
    _fresh_kernel()(5, 0.5)
    _fresh_kernel()(6, 0.5)
    lines = [ln for ln in term.getvalue().splitlines() if "compiling" in ln]
    assert len(lines) == 1 and "about" in lines[0] and "first use" in lines[0]
