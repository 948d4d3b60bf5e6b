"""A modal mass means something only with the scale of its shape.

FE programs export mass-normalised shapes (modal mass 1 kg), the usual form of a modes
file (docs/structures.md, examples/fe_modes_two_span.toml): such a case must load, while a
modal mass that stands for an absurd deck (1e-300 kg with a unit sine) is refused, naming
the mode's entry.  The deck mass a modal mass stands for is ``M / int phi^2 dx``, checked
here against the closed form of a sine: ``int_0^L sin^2(pi x / L) dx = L / 2``.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from trainbridge.errors import InputError
from trainbridge.io.case import load_case

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

CASE = """
[bridge]
type = "modes"
file = "m.csv"
frequencies = [5.0]
modal_masses = [{mm}]
damping = 0.02
[train]
name = "hslm-a1"
[speeds]
values = [200.0]
"""


def _sine_file(path, amplitude, length=25.0, n=51):
    rows = ["X [m];Mode 1"] + [f"{x:.6g};{amplitude * math.sin(math.pi * x / length):.6g}"
                               for x in (length * i / (n - 1) for i in range(n))]
    path.write_text("# exported\n" + "\n".join(rows) + "\n")


def test_worked_example_of_an_fe_export_loads():
    case = load_case(EXAMPLES / "fe_modes_two_span.toml")
    assert list(case.bridge.modal_masses) == [1.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize("m", [12000.0, 150.0, 9e5])
def test_mass_normalised_shapes_of_any_plausible_deck_load(tmp_path, m):
    """Mass-normalised sine of a deck of m kg/m on 25 m: amplitude sqrt(2 / (m L))."""
    _sine_file(tmp_path / "m.csv", math.sqrt(2.0 / (m * 25.0)))
    (tmp_path / "c.toml").write_text(CASE.format(mm=1.0))
    case = load_case(tmp_path / "c.toml")
    assert case.bridge.modal_masses[0] == 1.0


@pytest.mark.parametrize("amplitude, mm, m", [(1.0, 1e-300, 8e-302), (1.0, 12.5, 1.0),
                                               (1e-4, 1.0, 8e6)])
def test_modal_mass_of_an_absurd_deck_refused(tmp_path, amplitude, mm, m):
    """Deck mass M / (A^2 L / 2): 1e-300 kg -> 8e-302 kg/m, 12.5 kg -> 1 kg/m, 1 kg on a
    shape of 1e-4 -> 8e6 kg/m: all outside 100 to 1e6 kg/m."""
    assert mm / (amplitude**2 * 25.0 / 2.0) == pytest.approx(m, rel=1e-12)
    _sine_file(tmp_path / "m.csv", amplitude)
    (tmp_path / "c.toml").write_text(CASE.format(mm=mm))
    with pytest.raises(InputError) as e:
        load_case(tmp_path / "c.toml")
    assert e.value.field == "bridge.modal_masses[0]"
    assert f"{m:.4g} kg/m" in str(e.value)
