"""End to end in a real browser: headless Chromium (the Debian package) driven by Playwright.

Loads the page, types a case, sees the CLI's message next to a bad field, runs the case,
waits for the envelope and checks what it shows against the API's rows; draws one time
history. A screenshot is kept in a temporary folder (its path is printed). Without
Chromium or Playwright the test is skipped (see ``_web_browser``); waits have timeouts,
nothing measures wall time.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from _web_browser import JOB_MS, browser, open_page, run_and_wait, wait_status
from _web_server import Server


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("web-browser"))
    yield s
    s.stop()


def test_page_builds_runs_and_draws_a_case(server):
    shots = Path(tempfile.mkdtemp(prefix="trainbridge-web-"))
    with browser() as b:
        page = open_page(b, server.url)
        version = page.inner_text("header .sub")
        # a new case gives no damping: the check would take the standard's, and says so
        assert page.input_value("#f-bridge-damping") == ""
        assert "EN 1991-2 Table 6.6 + Δζ (the case gives none)" in page.inner_text("#check-damping-note")
        # the deck of the paper's Fig. 2, HSLM-A7 and A9, three speeds
        page.fill("#f-bridge-span", "18.7")
        page.fill("#f-bridge-mass-per-length", "11500")
        page.fill("#f-bridge-frequency", "7")
        page.fill("#f-bridge-damping", "0.02")
        wait_status(page)
        assert "takes the damping of the case (0.02)" in page.inner_text("#check-damping-note")
        page.fill("#f-train-name", "hslm-a7")
        page.select_option("#f-train-name-add", "hslm-a9")
        page.fill("#f-speeds-start", "")
        page.fill("#f-speeds-stop", "")
        page.fill("#f-speeds-step", "")
        page.fill("#f-speeds-values", "240, 260, 280")
        # a bad value: the CLI's reason appears next to the field
        page.fill("#f-bridge-mass-per-length", "-11500")
        wait_status(page)
        err = page.locator('[data-err-for="bridge.mass_per_length"]')
        assert err.inner_text() == "bridge.mass_per_length: must be positive, got -11500.0"
        page.fill("#f-bridge-mass-per-length", "11500")
        assert wait_status(page).startswith("Valid: 6 passages")
        assert err.inner_text() == ""
        toml = page.evaluate("caseToml()")
        drawn = {c: page.locator(f"#deck-drawing .{c}").count() for c in ("point", "check-point")}
        run_and_wait(page)
        traces = page.evaluate("document.getElementById('plot-acc').data.map(t => ({name: t.name, x: t.x, y: t.y}))")
        governing = page.inner_text("#governing")
        progress = page.inner_text("#progress-text")
        page.click("#history-show")
        page.wait_for_function("document.getElementById('plot-history').data !== undefined", timeout=JOB_MS)
        history = page.evaluate("document.getElementById('plot-history').data.map(t => t.y.length)")
        runs = page.locator("#runs tbody tr").count()
        shot = shots / "trainbridge-web.png"
        page.screenshot(path=str(shot), full_page=True)
        print(f"\nweb app screenshot: {shot}")
        errors = page.errors
    _, health = server.json("GET", "/api/health")
    assert health["status"] == "ok" and f"version {health['version']}" in version
    assert not errors
    # what the page drew is what the API computes for the TOML the page built
    # the deck drawing marks the reading points (twice: elevation and plan) and the check's points
    status, view = server.post_case("/api/case/view", toml)
    assert status == 200 and len(view["check_points"]) == 1  # one simply supported span
    assert drawn == {"point": 2 * len(view["points"]), "check-point": len(view["check_points"])}
    status, api = server.post_case("/api/run", toml)
    assert status == 200
    rows = api["results"]
    by_name = {t["name"]: t for t in traces}
    for name in ("hslm-a7", "hslm-a9"):
        mine = [r for r in rows if r["train"] == name]
        assert by_name[name]["x"] == [r["speed_kmh"] for r in mine] == [240.0, 260.0, 280.0]
        assert by_name[name]["y"] == [r["max_acceleration"] for r in mine]
    envelope = [max(r["max_acceleration"] for r in rows if r["speed_kmh"] == v) for v in (240.0, 260.0, 280.0)]
    assert by_name["envelope"]["y"] == envelope
    assert by_name["limit 3.5 m/s² (ballasted track)"]["y"] == [3.5, 3.5]
    assert by_name["limit 5 m/s² (direct fastening)"]["y"] == [5.0, 5.0]
    g = max(rows, key=lambda r: r["max_acceleration"])
    assert f"governs: {g['train']} at {g['speed_kmh']:g} km/h" in governing
    assert by_name[f"governing: {g['train']} at {g['speed_kmh']:g} km/h"]["y"] == [g["max_acceleration"]]
    assert progress.startswith("done")
    assert history[0] == history[1] > 100
    assert runs >= 1
    assert shot.stat().st_size > 10_000
