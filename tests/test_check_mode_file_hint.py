"""`trainbridge check` of a modes file holding only the modes below 30 Hz: the file cannot
show that no mode is missing up to 30 Hz, so it is refused, telling what to export."""

from __future__ import annotations

from pathlib import Path

import pytest

from trainbridge.analysis.check import check
from trainbridge.errors import InputError
from trainbridge.io.case import load_case

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fe_modes_two_span.toml"


def test_file_of_the_modes_below_30_hz_says_what_to_export(tmp_path):
    text = EXAMPLE.read_text().replace('file = "fe_modes_two_span.csv"',
                                       f'file = "{(EXAMPLE.parent / "fe_modes_two_span.csv").as_posix()}"')
    text = (text.split("[speeds]")[0]
            + '[check]\nline_speed_kmh = 160.0\ndeck = "prestressed-concrete"\ntrack = "ballasted"\n')
    (tmp_path / "c.toml").write_text(text)
    with pytest.raises(InputError) as e:
        check(load_case(tmp_path / "c.toml", command="check"))
    assert e.value.field == "bridge.modes"
    assert "23.86 Hz" in str(e.value) and "export the modes up to the first one above it" in str(e.value)
