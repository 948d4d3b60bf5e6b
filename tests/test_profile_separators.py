"""Rail profiles as measuring cars and spreadsheets export them: the columns separated by
commas, semicolons or tabs (as a modes file), a decimal comma with semicolons or tabs,
a header and ``#`` comment lines.  Every form reads the numbers written."""

from __future__ import annotations

import numpy as np
import pytest

from trainbridge.errors import InputError
from trainbridge.track import read_profile_csv

X = [0.0, 0.25, 0.5, 0.75, 1.0]
R = [0.0, 2.52351e-04, -1.1e-03, 3.0e-05, 0.0]


@pytest.mark.parametrize("sep, comma", [(",", False), (";", False), ("\t", False), (";", True),
                                        ("\t", True)])
def test_every_separator_reads_the_numbers_written(tmp_path, sep, comma):
    def cell(v):
        s = f"{v:.6g}"
        return s.replace(".", ",") if comma else s

    lines = ["# track recording, 2026-12-23", sep.join(["x [m]", "r [m]"])]
    lines += [sep.join([cell(x), cell(r)]) for x, r in zip(X, R)]
    (tmp_path / "rail.csv").write_text("\n".join(lines) + "\n")
    profile = read_profile_csv(tmp_path / "rail.csv")
    assert np.array_equal(profile.x, X)
    assert np.allclose(profile.r, R, rtol=0, atol=1e-12)


def test_three_columns_still_refused(tmp_path):
    (tmp_path / "rail.csv").write_text("x;r\n0;0;1\n1;0;1\n")
    with pytest.raises(InputError, match="two columns"):
        read_profile_csv(tmp_path / "rail.csv")
