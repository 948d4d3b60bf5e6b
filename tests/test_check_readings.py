"""The check is never silently low: it reads every point it is given and keeps the case's modes.

Regression tests of two unconservative results (both failed on the code before the fix):

* a simply supported span with ``[output] positions = [0.25, 0.5]`` was read at the first
  point only (quarter span), far below midspan;
* a deck whose 30 Hz rule asks for fewer modes than the case's ``modes`` was cut down to the
  rule's modes (clamped span, ``modes = 6`` -> 3), below ``trainbridge run`` with the case's 6.

The reference is the sweep of ``trainbridge run`` (every HSLM-A train at the check's speeds)
at the same points with the same damping and modes, computed here apart from the check.
"""

import json

import numpy as np
import pytest

from trainbridge.analysis.check import check, reading_positions
from trainbridge.analysis.sweep import sweep
from trainbridge.errors import InputError
from trainbridge.io.case import load_case
from trainbridge.options import AnalysisOptions

SIMPLE = """
[bridge]
span = 15.0
mass_per_length = 15000.0
frequency = 5.0
damping = 0.01

[check]
line_speed_kmh = 250.0
deck = "prestressed-concrete"
track = "ballasted"
{extra}
"""

CLAMPED = """
[bridge]
type = "continuous"
spans = [20.0]
supports = ["fixed", "fixed"]
mass_per_length = 15000.0
bending_stiffness = 1.0e10
damping = 0.01
modes = 6

[check]
line_speed_kmh = 250.0
deck = "prestressed-concrete"
track = "ballasted"
"""

STEP = 10.0  # km/h


def _case(tmp_path, text):
    p = tmp_path / "case.toml"
    p.write_text(text)
    return load_case(p, command="check")


def _speeds(result):
    """The check's speeds [m/s] as its rows give them."""
    return np.unique([r["speed_kmh"] for r in result.rows]) / 3.6


def _run_max(bridge, speeds, fractions):
    """Largest acceleration of the ten HSLM-A trains over ``speeds`` at each point, by sweep."""
    best = 0.0
    for f in fractions:
        res = sweep(bridge, "hslm-a", speeds, options=AnalysisOptions(position=f), progress=False)
        best = max(best, max(r["max_acceleration"] for r in res.rows))
    return best


def test_output_positions_are_all_read_on_a_simple_span(tmp_path):
    case = _case(tmp_path, SIMPLE.format(extra="[output]\npositions = [0.25, 0.5]"))
    r = check(case, speed_step_kmh=STEP, history=False)
    assert r.info["positions"] == pytest.approx([3.75, 7.5])
    midspan = _run_max(r.bridge, _speeds(r), [0.5])
    quarter = _run_max(r.bridge, _speeds(r), [0.25])
    assert midspan > 1.2 * quarter  # the case where reading the first point only is 28 % low
    assert r.max_acceleration == pytest.approx(midspan, rel=1e-9)
    assert json.loads(r.to_json())["positions_m"] == pytest.approx([3.75, 7.5])


def test_output_and_check_positions_are_both_read(tmp_path):
    same = SIMPLE.format(extra="positions = [0.5]\n[output]\npositions = [0.5]")
    assert check(_case(tmp_path, same), speed_step_kmh=40.0, history=False).info["positions"] == [7.5]
    # [check] reads midspan only, [output] the quarter point too: the check reads both sets
    other = SIMPLE.format(extra="positions = [0.5]\n[output]\npositions = [0.25, 0.5]")
    r = check(_case(tmp_path, other), speed_step_kmh=40.0, history=False)
    assert r.info["positions"] == pytest.approx([3.75, 7.5])
    outside = SIMPLE.format(extra="positions = [0.5]\n[output]\npositions = [0.25, 1.0]")
    with pytest.raises(InputError) as err:
        check(_case(tmp_path, outside), speed_step_kmh=40.0, history=False)
    assert err.value.field == "output.positions" and "\n" not in str(err.value)
    edge = SIMPLE.format(extra="[output]\npositions = [0.0, 0.5]")
    with pytest.raises(InputError) as err:
        check(_case(tmp_path, edge), speed_step_kmh=40.0, history=False)
    assert err.value.field == "output.positions"


def test_given_output_position_joins_the_points_of_a_deck_of_spans():
    from trainbridge.structures.continuous import ContinuousBeam

    b = ContinuousBeam(spans=[15.0, 20.0, 15.0], mass_per_length=12000.0, bending_stiffness=2.0e10,
                       damping=0.02, modes=6)
    quarter = reading_positions(b, 0.5)
    assert len(quarter) == 9
    assert reading_positions(b, 0.5, position_given=True) == quarter  # 25 m is a midspan already
    assert reading_positions(b, 0.1, position_given=True) == sorted(quarter + [5.0])


def test_check_keeps_the_cases_modes(tmp_path):
    case = _case(tmp_path, CLAMPED)
    r = check(case, speed_step_kmh=STEP, history=False)
    assert r.bridge.frequencies[2] < 45.0 < r.bridge.frequencies[3]  # the rule asks for 3 modes
    assert r.modes == 6 and r.bridge.modes == 6
    assert "case's 6 modes" in r.modes_source and "3 up to" in r.modes_source
    d = json.loads(r.to_json())
    assert d["modes"] == 6 and d["modes_source"] == r.modes_source
    # trainbridge run with the case's 6 modes at the check's reading points
    reference = _run_max(case.bridge, _speeds(r), [x / 20.0 for x in r.info["positions"]])
    # every point in one passage on the general path: a finer grid than one point's (the modes
    # of all the points), equal within the solver's forcing tolerance (1e-7; 3e-9 measured)
    assert r.max_acceleration == pytest.approx(reference, rel=1e-7)


def test_check_adds_modes_the_rule_asks_for():
    from trainbridge.structures.continuous import ContinuousBeam

    b = ContinuousBeam(spans=[15.0, 20.0, 15.0], mass_per_length=12000.0, bending_stiffness=2.0e10,
                       damping=0.02, modes=2)
    r = check(bridge=b, line_speed=200 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=40.0, history=False, positions=[0.5])
    assert r.modes > 2 and r.bridge.frequencies[-1] <= r.info["frequency_cutoff"]
    assert "more than the case's 2" in r.modes_source
