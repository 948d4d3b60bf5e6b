"""Headless Chromium (the Debian package) driven by Playwright, for the browser tests.

Without Chromium or Playwright the tests are skipped, except under CI (``CI`` set),
where ``.ci/run`` installs both and a missing browser is a failure. Every wait has a
timeout; no test measures wall time.
"""

from __future__ import annotations

import contextlib
import os
import shutil

import pytest

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]
READY_MS = 120_000
"""Longest wait for the page to load (plotly.js is 3.5 MB) and build its form [ms]."""
JOB_MS = 180_000
"""Longest wait for a run or a check to finish [ms] (numba may compile on first call)."""


def sync_playwright():
    try:
        from playwright.sync_api import sync_playwright as sp
    except ImportError:
        sp = None
    if sp is None or not shutil.which(CHROMIUM):
        if os.environ.get("CI"):
            pytest.fail("the browser test needs playwright and /usr/bin/chromium (.ci/run installs them)")
        pytest.skip("playwright or /usr/bin/chromium not installed")
    return sp


@contextlib.contextmanager
def browser():
    """A launched Chromium; ``open_page(url)`` gives a page that is ready, with its errors in ``page.errors``."""
    sp = sync_playwright()
    with sp() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            yield b
        finally:
            b.close()


def open_page(b, url: str):
    page = b.new_page(viewport={"width": 1400, "height": 1000})
    page.errors = []
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.goto(url + "/", timeout=READY_MS)
    page.wait_for_selector("body[data-ready='1']", timeout=READY_MS)
    return page


def upload_case(page, text: str, name: str = "case.toml") -> None:
    """Upload a case file with the page's *Upload TOML* and wait until the form shows it."""
    page.set_input_files("#upload-toml", files=[{"name": name, "mimeType": "application/toml",
                                                 "buffer": text.encode()}])
    page.wait_for_function(f"document.getElementById('upload-note').textContent.startsWith('Read {name}')",
                           timeout=READY_MS)


def wait_status(page) -> str:
    """The validation line once the page has checked its last change."""
    page.wait_for_function("document.getElementById('case-status').dataset.validated === String(state.seq)",
                           timeout=READY_MS)
    return page.inner_text("#case-status")


def run_and_wait(page, button: str = "#run") -> None:
    """Click Run (or the check) and wait until its result is shown; a failed job fails the test."""
    page.evaluate("delete document.getElementById('results').dataset.shown; state.job = null")
    page.click(button)
    page.wait_for_function("(state.job && document.getElementById('results').dataset.shown === state.job) || "
                           "/^(failed|cancelled)/.test(document.getElementById('progress-text').textContent)",
                           timeout=JOB_MS)
    progress = page.inner_text("#progress-text")
    assert progress.startswith("done"), (progress, page.inner_text("#builder"))
