"""Every case file of the examples and the docs survives the page: upload, then download.

The page fills its form from the uploaded file (every key a field, or kept as it came
and shown as TOML); the TOML it writes back must parse to the same tables as the file
(compared here with Python's own TOML reader, independent of the page).
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest
from _web_browser import browser, open_page
from _web_server import Server

ROOT = Path(__file__).resolve().parents[1]
TABLES = {"bridge", "train", "speeds", "output", "analysis", "track", "check", "fatigue"}


def case_texts() -> list[tuple[str, str]]:
    """``(where, TOML)`` of every example case file and every case in a TOML block of the docs."""
    out = [(str(p.relative_to(ROOT)), p.read_text()) for p in sorted((ROOT / "examples").glob("*.toml"))]
    for md in sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]:
        for i, m in enumerate(re.finditer(r"```toml\n(.*?)```", md.read_text(), re.DOTALL)):
            try:
                tables = tomllib.loads(m.group(1))
            except tomllib.TOMLDecodeError:
                continue  # a fragment of a file, not a case
            if tables and set(tables) <= TABLES:
                out.append((f"{md.relative_to(ROOT)} block {i + 1}", m.group(1)))
    return out


ROUND_TRIP = """async (text) => {
  const d = await api("POST", "/api/case/parse", text);
  fillForm(d.case);
  return { toml: caseToml(), kept: countKeys(FORM.kept), note: document.getElementById("kept-summary").textContent };
}"""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("web-cases"))
    yield s
    s.stop()


def test_every_example_and_docs_case_comes_back_as_it_went_in(server):
    cases = case_texts()
    assert len(cases) >= 8  # the example and the cases of the docs (README, structures, torsion, check...)
    with browser() as b:
        page = open_page(b, server.url)
        back = {where: page.evaluate(ROUND_TRIP, text) for where, text in cases}
        errors = page.errors
    assert not errors
    for where, text in cases:
        assert tomllib.loads(back[where]["toml"]) == tomllib.loads(text), where


def test_keys_the_form_has_no_field_for_are_kept_and_said(server):
    text = ('[bridge]\nspan = 20.0\nmass_per_length = 1.0e4\nfrequency = 5.0\ndamping = 0.02\n'
            'future_key = "as it came"\n\n[train]\nname = "ice2"\n\n[speeds]\nvalues = [250.0]\n\n'
            '[extra]\nnote = 3\n')
    with browser() as b:
        page = open_page(b, server.url)
        out = page.evaluate(ROUND_TRIP, text)
        kept_toml = page.input_value("#kept-toml")
        # the kept keys are TOML the user may edit: the case written follows the edit
        page.fill("#kept-toml", '[bridge]\nfuture_key = "edited"\n')
        page.dispatch_event("#kept-toml", "change")
        page.wait_for_function("caseToml().includes('edited')", timeout=30_000)
        edited = tomllib.loads(page.evaluate("caseToml()"))
        assert not page.errors
    assert tomllib.loads(out["toml"]) == tomllib.loads(text)
    assert out["kept"] == 2
    assert "2 keys kept from the uploaded file" in out["note"]
    assert tomllib.loads(kept_toml) == {"bridge": {"future_key": "as it came"}, "extra": {"note": 3}}
    assert edited["bridge"]["future_key"] == "edited" and "extra" not in edited and edited["bridge"]["span"] == 20.0
