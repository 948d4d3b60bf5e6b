"""Run the ``trainbridge`` command in a fresh Python process, as a user would (``python -m``)."""

from __future__ import annotations

import subprocess
import sys


def run_trainbridge(*args, timeout: float = 120):
    """``python -m trainbridge ARGS`` (arguments converted with ``str``); text output captured.

    Returns the ``subprocess.CompletedProcess``; the exit status is left to the caller."""
    return subprocess.run(
        [sys.executable, "-m", "trainbridge", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def cli_in_process(*argv):
    """``trainbridge ARGV`` in this process: ``(status, stdout, stderr, seconds)``."""
    import io
    import time
    from contextlib import redirect_stderr, redirect_stdout

    from trainbridge.cli import main

    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse
            rc = exc.code
    return rc, out.getvalue(), err.getvalue(), time.perf_counter() - t0
