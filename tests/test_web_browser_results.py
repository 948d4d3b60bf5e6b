"""Results read at a glance in the page: governing row on top, paginated table in the
plots' units, distinct colours, the time history's reading point in m and as a
fraction, the mode shapes of an uploaded FE modes file, two runs overlaid, and the
check's damping from EN 1991-2 when the case gives none.

Expected values come from the API's rows (the numbers of ``trainbridge run --json``)
and from closed forms written here (the sine shapes of the file, Table 6.6 + Δζ).
"""

from __future__ import annotations

import math
import re

import pytest
from _web_browser import JOB_MS, browser, open_page, run_and_wait, upload_case, wait_status
from _web_server import Server

MANY = """
[bridge]
span = 25.0
mass_per_length = 15000.0
frequency = 5.0
damping = 0.02

[train]
name = ["hslm-a", "ice2", "eurostar"]

[speeds]
start = 150.0
stop = 300.0
step = 5.0

[output]
positions = [0.25, 0.5]
"""


def sig(x: float, n: int) -> float:
    """``x`` to ``n`` significant digits, as the page writes it."""
    return float(f"{x:.{n}g}")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("web-results"))
    yield s
    s.stop()


def test_many_rows_paginated_in_mm_with_distinct_colours_and_the_reading_point_in_metres(server):
    with browser() as b:
        page = open_page(b, server.url)
        upload_case(page, MANY, "many.toml")
        assert wait_status(page).startswith("Valid: 372 passages")
        run_and_wait(page)
        rows = page.evaluate("state.current.result.results")
        glance = page.inner_text("#glance")
        heads = page.locator("#rows thead th").all_inner_texts()
        first_page = page.locator("#rows tbody tr").count()
        pager = page.inner_text("#rows-pager")
        page.click("#rows-pager button[data-page='next']")
        pager2 = page.inner_text("#rows-pager")
        cells = page.locator("#rows tbody tr").first.locator("td").all_inner_texts()
        colours = page.evaluate(
            "document.getElementById('plot-acc').data.slice(0, 12).map(t => [t.name, t.line.color])")
        page.select_option("#history-train", "ice2")
        page.select_option("#history-speed", "250")
        page.select_option("#history-position", "0.5")
        page.click("#history-show")
        page.wait_for_function("document.getElementById('plot-history').data !== undefined", timeout=JOB_MS)
        title = page.evaluate("document.getElementById('plot-history').layout.title.text")
        assert not page.errors
    assert len(rows) == 12 * 31
    g = max(rows, key=lambda r: r["max_acceleration"])
    assert f"max |a| {sig(g['max_acceleration'], 4):g} m/s²" in glance
    assert f"governs: {g['train']} at {g['speed_kmh']:g} km/h" in glance
    # units in every header, displacements in mm as on the plots
    assert all(re.search(r"\[.+\]$", h) for h in heads if h != "train"), heads
    assert "max |w| [mm]" in heads and "max |a| [m/s²]" in heads
    assert first_page == 50
    assert pager.startswith("rows 1-50 of 372") and "page 1 of 8" in pager
    assert pager2.startswith("rows 51-100 of 372")
    row = dict(zip(heads, cells))
    assert float(row["max |w| [mm]"]) == sig(1e3 * rows[50]["max_displacement"], 4)
    assert float(row["max |a| [m/s²]"]) == sig(rows[50]["max_acceleration"], 4)
    assert [c[0] for c in colours] == [f"hslm-a{i}" for i in range(1, 11)] + ["ice2", "eurostar"]
    assert len({c[1] for c in colours}) == 12
    assert title == "ice2 at 250 km/h, reading point x = 12.5 m (0.5 L, L = 25 m)"


def modes_csv(chainage0: float, length: float, n: int) -> tuple[str, list[float]]:
    xs = [chainage0 + length * i / (n - 1) for i in range(n)]
    lines = ["position,mode_1,mode_2"]
    for x in xs:
        s = (x - chainage0) / length
        lines.append(f"{x!r},{math.sin(math.pi * s)!r},{math.sin(2 * math.pi * s)!r}")
    return "\n".join(lines) + "\n", xs


MODES_CASE = """
[bridge]
type = "modes"
file = "fe_modes.csv"
frequencies = [4.0, 16.0]
modal_masses = [150000.0, 150000.0]
damping = 0.02

[train]
name = "hslm-a1"

[speeds]
values = [200.0]
"""


def test_mode_shapes_of_an_uploaded_fe_file(server):
    csv, xs = modes_csv(1000.0, 20.0, 41)
    with browser() as b:
        page = open_page(b, server.url)
        upload_case(page, MODES_CASE, "fe.toml")
        # the file is not uploaded yet: the message is under the file's field
        wait_status(page)
        assert page.inner_text('[data-err-for="bridge.file"]').startswith("bridge.file:")
        page.set_input_files("#f-bridge-file-upload", files=[{"name": "fe_modes.csv", "mimeType": "text/csv",
                                                               "buffer": csv.encode()}])
        page.wait_for_function("document.getElementById('case-status').textContent.startsWith('Valid')", timeout=JOB_MS)
        wait_status(page)
        traces = page.evaluate("document.getElementById('plot-modes').data.map(t => ({name: t.name, x: t.x, y: t.y}))")
        title = page.evaluate("document.getElementById('plot-modes').layout.title.text")
        view_title = page.inner_text("#view-title")
        # a broken file: the message names the file's field and stays next to it
        page.set_input_files("#f-bridge-file-upload", files=[{"name": "fe_modes.csv", "mimeType": "text/csv",
                                                               "buffer": b"position,mode_1,mode_2\n0,0,x\n"}])
        page.wait_for_function("document.querySelector('[data-err-for=\"bridge.file\"]').textContent !== ''",
                               timeout=JOB_MS)
        bad = page.inner_text('[data-err-for="bridge.file"]')
        assert not page.errors
    assert "4.00 Hz" in title and "16.00 Hz" in title
    assert view_title == "modes, 20 m, 2 modes"
    curves = [t for t in traces if t["name"].startswith("bending")]
    rows = [t for t in traces if "file" in t["name"]]
    assert len(curves) == 2 and len(rows) == 2
    for k, (curve, table) in enumerate(zip(curves, rows), start=1):
        # the rows as read, re-based to x = 0 at the first position
        assert table["x"] == pytest.approx([x - 1000.0 for x in xs], abs=1e-9)
        assert table["y"] == pytest.approx([math.sin(k * math.pi * (x - 1000.0) / 20.0) for x in xs], abs=1e-12)
        # the interpolated shape between the rows: the sine within the spline's error
        for x, y in zip(curve["x"], curve["y"]):
            assert y == pytest.approx(math.sin(k * math.pi * x / 20.0), abs=2e-4)
    assert bad.startswith("bridge.file:")


def deck(frequency: float) -> str:
    return (f"[bridge]\nspan = 20.0\nmass_per_length = 12000.0\nfrequency = {frequency}\ndamping = 0.02\n\n"
            '[train]\nname = ["hslm-a1", "hslm-a5"]\n\n[speeds]\nvalues = [200.0, 250.0, 300.0]\n')


def test_two_finished_runs_overlaid_with_their_labels(server):
    with browser() as b:
        page = open_page(b, server.url)
        ids = []
        for f in (4.0, 6.0):
            upload_case(page, deck(f), f"deck{f:g}.toml")
            wait_status(page)
            run_and_wait(page)
            ids.append(page.evaluate("state.current.id"))
        for i in ids:
            page.check(f"#runs input[data-compare='{i}']")
        page.wait_for_function("document.getElementById('plot-compare-acc').data?.length === 2", timeout=JOB_MS)
        traces = page.evaluate(
            "document.getElementById('plot-compare-acc').data.map(t => ({name: t.name, x: t.x, y: t.y}))")
        disp = page.evaluate("document.getElementById('plot-compare-disp').data.map(t => t.y)")
        assert not page.errors
    for i, f, t, dy in zip(ids, (4.0, 6.0), traces, disp):  # oldest run first
        _, run = server.json("GET", f"/api/jobs/{i}")
        rows = run["result"]["results"]
        assert t["name"] == f"bridge.frequency = {f:g} ({i[:6]})"  # what tells the two apart
        assert t["x"] == [200.0, 250.0, 300.0]
        assert t["y"] == [max(r["max_acceleration"] for r in rows if r["speed_kmh"] == v) for v in t["x"]]
        assert dy == pytest.approx([1e3 * max(r["max_displacement"] for r in rows if r["speed_kmh"] == v)
                                    for v in t["x"]], rel=1e-12)


NO_DAMPING = """
[bridge]
span = 15.0
mass_per_length = 15000.0
frequency = 6.0

[check]
line_speed_kmh = 160.0
deck = "prestressed-concrete"
track = "ballasted"
"""


def test_check_without_damping_uses_table_6_6_plus_delta_zeta_and_says_so(server):
    L = 15.0
    zeta = 1.0 + 0.07 * (20.0 - L)  # % , EN 1991-2 Table 6.6, prestressed concrete, L < 20 m
    dzeta = (0.0187 * L - 0.00064 * L**2) / (1 - 0.0441 * L - 0.0044 * L**2 + 0.000255 * L**3)  # %, Eq. (6.13)
    with browser() as b:
        page = open_page(b, server.url)
        upload_case(page, NO_DAMPING, "check.toml")
        status = wait_status(page)
        assert page.input_value("#f-bridge-damping") == ""  # nothing pre-filled
        note = page.inner_text("#check-damping-note")
        page.fill("#check-step", "20")
        run_and_wait(page, "#check")
        damping = page.evaluate("state.current.result.damping")
        text = page.inner_text("#check-damping")
        assert not page.errors
    assert status.startswith("Valid for the Eurocode check")
    assert note == "The check takes the damping of EN 1991-2 Table 6.6 + Δζ (the case gives none)."
    assert damping == pytest.approx((zeta + dzeta) / 100.0, rel=1e-12)
    assert text.startswith(f"damping used: {sig(damping, 4):g}, EN 1991-2 Table 6.6 + Δζ")
