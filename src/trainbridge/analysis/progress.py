"""A small progress bar with ETA on stderr (sweeps, studies, reproduction).

Silent when the stream is not a terminal, unless ``force=True``: piping
``trainbridge run --json`` or running under CI prints nothing extra.

Usage::

    with ProgressBar(total=3210, label="sweep") as bar:
        for ...:
            bar.update()          # or bar.set(done)

A bar is also a ``progress(done, total)`` callable, the signature the solver
layer uses (:func:`trainbridge.analysis.sweep.sweep`).

The first run after an installation may have to compile the numerical kernels
(numba; the result is cached on disk). A bar on a terminal then says so once,
on its own line, with about how long it takes, and its ETA leaves out the time
spent compiling (it would otherwise extrapolate the compile over the whole run).
"""

from __future__ import annotations

import sys
import time

_announced = False
_notice_stream = None


def _compile_seconds() -> float:
    """Seconds this process has spent compiling kernels (0 if no kernel module is loaded)."""
    mod = sys.modules.get("trainbridge.solvers._compile")
    return mod.compile_seconds() if mod is not None else 0.0


def _announce(py_func) -> None:
    """At the first kernel compilation of the process: one line on the latest terminal bar's stream."""
    global _announced
    if _announced or _notice_stream is None:
        return
    _announced = True
    from ..solvers._compile import cold_compile_estimate

    about = _fmt_seconds(cold_compile_estimate(py_func)).strip()
    try:
        _notice_stream.write(
            f"\r\x1b[Kcompiling the numerical kernels for their first use (about {about}, "
            "once per installation; later runs reuse them)\n"
        )
        _notice_stream.flush()
    except (ValueError, OSError):
        pass


def _watch_compiles(stream) -> None:
    """Announce the first compilation on ``stream`` (a terminal)."""
    global _notice_stream
    from ..solvers._compile import on_compile_start

    _notice_stream = stream
    on_compile_start(_announce)


def _isatty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def _fmt_seconds(s: float) -> str:
    s = max(0.0, float(s))
    if s < 60:
        return f"{s:4.1f}s"
    m, s = divmod(int(round(s)), 60)
    if m < 60:
        return f"{m:d}m{s:02d}s"
    h, m = divmod(m, 60)
    return f"{h:d}h{m:02d}m"


class ProgressBar:
    """Progress of ``total`` work units, with rate-based ETA.

    Parameters
    ----------
    total : int
        Number of work units (passages, cases, figures).
    label : str
        Text in front of the bar.
    stream : file, optional
        Where to write (default ``sys.stderr``).
    enabled : bool, optional
        ``True``/``False`` to force on/off; ``None`` (default) shows the bar
        only when ``stream`` is a terminal.
    force : bool
        Alias of ``enabled=True`` (show even when not a terminal).
    min_interval : float
        Minimum seconds between redraws [s].
    width : int
        Characters of the bar itself.
    """

    def __init__(
        self,
        total: int,
        label: str = "",
        stream=None,
        enabled: bool | None = None,
        force: bool = False,
        min_interval: float = 0.1,
        width: int = 30,
    ):
        self.total = max(int(total), 0)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        if force:
            enabled = True
        if enabled is None:
            try:
                enabled = bool(self.stream.isatty())
            except (AttributeError, ValueError):
                enabled = False
        self.enabled = enabled
        self.min_interval = min_interval
        self.width = width
        self.done = 0
        self.start = time.perf_counter()
        self._compile0 = _compile_seconds()
        if self.enabled and not _announced and _isatty(self.stream):
            _watch_compiles(self.stream)
        self._last = -1e9
        self._closed = False

    # -- updates -------------------------------------------------------------
    def update(self, n: int = 1) -> None:
        """Add ``n`` finished units."""
        self.set(self.done + n)

    def set(self, done: int) -> None:
        """Set the number of finished units."""
        self.done = min(max(int(done), 0), self.total) if self.total else int(done)
        now = time.perf_counter()
        if self.enabled and (now - self._last >= self.min_interval or self.done >= self.total):
            self._last = now
            self._draw()

    def __call__(self, done: int, total: int | None = None) -> None:
        """``progress(done, total)`` callback form; ``total`` updates the total if given."""
        if total is not None and total != self.total:
            self.total = int(total)
        self.set(done)

    # -- text ----------------------------------------------------------------
    def eta(self) -> float | None:
        """Estimated seconds left, from the mean rate so far, compile time left out
        (``None`` before any progress)."""
        if self.done <= 0 or self.total <= 0:
            return None
        compiling = _compile_seconds() - self._compile0
        elapsed = max(time.perf_counter() - self.start - compiling, 0.0)
        return elapsed * (self.total - self.done) / self.done

    def text(self) -> str:
        """The current bar as a string (without carriage return)."""
        frac = self.done / self.total if self.total else 1.0
        filled = int(round(frac * self.width))
        bar = "#" * filled + "-" * (self.width - filled)
        elapsed = time.perf_counter() - self.start
        eta = self.eta()
        eta_s = "ETA  --" if eta is None else f"ETA {_fmt_seconds(eta)}"
        if self.done >= self.total:
            eta_s = f"in {_fmt_seconds(elapsed)}"
        head = f"{self.label} " if self.label else ""
        return f"{head}[{bar}] {self.done}/{self.total} {100 * frac:5.1f}% {eta_s}"

    def _draw(self) -> None:
        try:
            self.stream.write("\r" + self.text())
            self.stream.flush()
        except (ValueError, OSError):  # closed stream: stop drawing
            self.enabled = False

    def close(self) -> None:
        """Finish the line (only if something was drawn)."""
        if self._closed:
            return
        self._closed = True
        if self.enabled:
            self._draw()
            try:
                self.stream.write("\n")
                self.stream.flush()
            except (ValueError, OSError):
                pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def make_progress(progress, total: int, label: str = ""):
    """Turn the ``progress`` argument of the API into a ``ProgressBar`` or ``None``.

    ``True``: a bar on stderr if it is a terminal; ``False``/``None``: nothing;
    ``"force"``: always a bar; a :class:`ProgressBar`: itself; any other
    callable ``f(done, total)``: wrapped so it is called as work finishes.
    """
    if progress is None or progress is False:
        return None
    if isinstance(progress, ProgressBar):
        progress.total = total
        return progress
    if progress is True:
        return ProgressBar(total, label)
    if progress == "force":
        return ProgressBar(total, label, force=True)
    if callable(progress):
        return _CallbackProgress(progress, total)
    raise TypeError(
        f"progress must be a bool, 'force', a ProgressBar or a callable, got {progress!r}"
    )


class _CallbackProgress:
    """Adapter calling a user function ``f(done, total)``."""

    def __init__(self, fn, total):
        self.fn = fn
        self.total = total
        self.done = 0

    def set(self, done):
        self.done = done
        self.fn(done, self.total)

    def update(self, n=1):
        self.set(self.done + n)

    def __call__(self, done, total=None):
        self.set(done)

    def close(self):
        pass
