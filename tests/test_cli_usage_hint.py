"""A refused command line names the help of the command that was typed, subcommands included."""

from __future__ import annotations

import io
from contextlib import redirect_stderr

import pytest

from trainbridge.cli import main


@pytest.mark.parametrize("argv, hint", [
    (["study", "export", "--db", "x.sqlite"], "(see trainbridge study export --help)"),
    (["run"], "(see trainbridge run --help)"),
])
def test_refusal_points_to_the_typed_commands_help(argv, hint):
    err = io.StringIO()
    with redirect_stderr(err), pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    lines = err.getvalue().splitlines()
    assert len(lines) == 1 and lines[0].startswith("trainbridge: error: ") and lines[0].endswith(hint), lines
