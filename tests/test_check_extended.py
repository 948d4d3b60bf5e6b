"""The whole dynamic verification of `check`: L_phi of continuous decks, reading points,
HSLM-B, real trains, comfort, LM71 deflection, the report.

Expected values are written here from the standard's text as restated in the module
docstrings (Table 6.2 factors) or from closed forms, never read from the code under test.
"""

from __future__ import annotations

import json
import math

import pytest

from trainbridge.analysis.check import check, enough_modes, reading_positions
from trainbridge.bridge import Bridge
from trainbridge.codes import comfort, en1991_2
from trainbridge.errors import InputError
from trainbridge.solvers.static import lm71_max_deflection
from trainbridge.structures.continuous import ContinuousBeam


@pytest.mark.parametrize(
    "spans, expected",
    [
        ([20.0], 20.0),  # case 5.1: L
        ([20.0, 20.0], 1.2 * 20.0),  # case 5.2, n = 2: k = 1.2
        ([15.0, 20.0, 15.0], 1.3 * 50.0 / 3.0),  # n = 3: k = 1.3
        ([10.0, 10.0, 10.0, 10.0], 1.4 * 10.0),  # n = 4: k = 1.4
        ([10.0] * 7, 1.5 * 10.0),  # n >= 5: k = 1.5
        ([5.0, 30.0], 30.0),  # 1.2 x 17.5 = 21 < max span 30: not less than the largest span
    ],
)
def test_determinant_length_table_6_2(spans, expected):
    assert en1991_2.determinant_length(spans) == pytest.approx(expected, rel=1e-12)


def test_determinant_length_bad_input():
    with pytest.raises(InputError):
        en1991_2.determinant_length([])
    with pytest.raises(InputError):
        en1991_2.determinant_length([10.0, -1.0])


def test_reading_points_and_modes_of_a_continuous_deck():
    b = ContinuousBeam(spans=[15.0, 20.0, 15.0], mass_per_length=12000.0, bending_stiffness=2.0e10,
                       damping=0.02, modes=2)
    xs = reading_positions(b, 0.5)
    assert xs == pytest.approx([3.75, 7.5, 11.25, 20.0, 25.0, 30.0, 38.75, 42.5, 46.25])
    assert reading_positions(b, 0.5, [0.5]) == [25.0]
    full = enough_modes(b)
    f = full.frequencies
    cut = max(30.0, 1.5 * f[0], f[2])
    assert f[-1] <= cut and full.modes >= 3  # every kept mode is needed ...
    more = b.replace(modes=full.modes + 1, damping=0.0)
    assert more.frequencies[-1] > cut  # ... and the next one is beyond the cut-off


def test_lm71_deflection_closed_form():
    """LM71 at midspan of a simply supported span: 5 q L^4 / 384 EI minus the unloaded central
    6.4 m, plus the four point loads (P b (3 L^2 - 4 b^2) / 48 EI for a load at b <= L/2)."""
    L, EI, q, P, a = 20.0, 1.0e10, 80e3, 250e3, 3.2
    b = Bridge(span=L, mass_per_length=10000.0, bending_stiffness=EI, damping=0.01)
    # the central zone removed: 2 x int_{L/2-a}^{L/2} q s (3 L^2 - 4 s^2) / (48 EI) ds
    lo, hi = L / 2 - a, L / 2
    prim = lambda s: 3 * L**2 * s**2 / 2 - s**4  # noqa: E731
    central = 2 * q * (prim(hi) - prim(lo)) / (48 * EI)
    points = sum(P * s * (3 * L**2 - 4 * s**2) / (48 * EI) for s in (L / 2 - 2.4, L / 2 - 0.8)) * 2
    expected = 5 * q * L**4 / (384 * EI) - central + points
    assert lm71_max_deflection(b, L / 2) == pytest.approx(expected, rel=2e-3)


def test_lm71_deflection_check_entry():
    """The check's entry against the closed form: LM71 centred at midspan (the expression of
    the test above) times Phi_2 = 1.44 / (sqrt(L_phi) - 0.2) + 0.82 (EN 1991-2 Eq. 6.4,
    L_phi = L), with EI = m (2 L^2 n0 / pi)^2 from the first frequency."""
    L, m, n0 = 15.0, 15000.0, 5.0
    b = Bridge(span=L, mass_per_length=m, frequency=n0, modes=1)
    r = check(bridge=b, line_speed=200 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=20.0, history=False)
    c = {c.name: c for c in r.checks}["lm71_deflection"]
    EI = m * (2 * L**2 * n0 / math.pi) ** 2
    q, P, a = 80e3, 250e3, 3.2
    lo, hi = L / 2 - a, L / 2

    def prim(s):
        return 3 * L**2 * s**2 / 2 - s**4

    w = (5 * q * L**4 / (384 * EI) - 2 * q * (prim(hi) - prim(lo)) / (48 * EI)
         + 2 * sum(P * s * (3 * L**2 - 4 * s**2) / (48 * EI) for s in (L / 2 - 2.4, L / 2 - 0.8)))
    phi2 = 1.44 / (math.sqrt(L) - 0.2) + 0.82
    assert c.limit == pytest.approx(L / 600.0)
    assert c.value == pytest.approx(w * phi2, rel=2e-3)
    assert c.passed == (c.value <= c.limit)


def test_hslm_b_refused_then_used_below_7_m():
    b = Bridge(span=5.0, mass_per_length=8000.0, frequency=20.0, modes=1)
    kw = dict(bridge=b, line_speed=200 / 3.6, deck="filler-beam-reinforced-concrete", track="ballasted",
              speed_step_kmh=20.0, history=False)
    with pytest.raises(InputError) as err:
        check(**kw)
    assert err.value.field == "train.hslm_b_forces" and "HSLM-B" in str(err.value)
    r = check(**kw, hslm_b=(10, 3.0))
    assert r.trains == ["hslm-b"] and json.loads(r.to_json())["trains"] == ["hslm-b"]
    assert {row["train"] for row in r.rows} == {"hslm-b"}
    # 7 m and above: HSLM-A (Table 6.4)
    r7 = check(**{**kw, "bridge": b.replace(span=7.0)}, hslm_b=(10, 3.0))
    assert r7.trains[0] == "hslm-a1" and len(r7.trains) == 10


def test_real_trains_in_the_envelope():
    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=4.0, modes=1)
    r = check(bridge=b, line_speed=250 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=10.0, history=False, real_trains=["ice2", "talgo350"])
    d = json.loads(r.to_json())
    assert d["trains"] == [f"hslm-a{i}" for i in range(1, 11)] + ["ice2", "talgo350"]
    ran = {row["train"] for row in r.rows}
    assert {"ice2", "talgo350"} <= ran
    assert r.max_acceleration == max(row["max_acceleration"] for row in r.rows)


def test_comfort_deflection_criterion_levels():
    """Through check: the simplified criterion's limit L / (ratio x 0.7 / b_v) for each level."""
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    kw = dict(bridge=b, line_speed=200 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=40.0, history=False, comfort_deflection_ratio=1400.0)
    for level, bv in (("very good", 1.0), ("good", 1.3), ("acceptable", 2.0)):
        r = check(**kw, comfort_level=level)
        c = {c.name: c for c in r.checks}["comfort_deflection"]
        assert c.limit == pytest.approx(15.0 / (1400.0 * 0.7 / bv))


@pytest.mark.parametrize("bv, level", [(1.0, "very good"), (1.0001, "good"), (1.3, "good"),
                                       (1.31, "acceptable"), (2.0, "acceptable"), (2.01, "not acceptable")])
def test_comfort_level_boundaries(bv, level):
    assert comfort.comfort_level(bv) == level


def test_report_lists_every_check_with_clause():
    from trainbridge.io.report import render_report

    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    r = check(bridge=b, line_speed=200 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=40.0, history=False, comfort_deflection_ratio=1400.0)
    page = render_report(r)
    import html

    for c in r.checks:
        assert html.escape(c.name) in page and html.escape(c.clause) in page
    assert "end rotations" in page and "not applicable" in page


@pytest.mark.slow
def test_continuous_deck_governing_span():
    """Two short end spans and one long middle span: the middle span has by far the largest
    static and dynamic response (its single-span frequency is the lowest and it carries the
    most load), so the governing reading point is in it."""
    b = ContinuousBeam(spans=[10.0, 25.0, 10.0], mass_per_length=12000.0, bending_stiffness=2.0e10,
                       damping=0.02, modes=3)
    r = check(bridge=b, line_speed=250 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=10.0, history=False)
    assert 10.0 < r.info["governing_position"] < 35.0
    assert r.info["l_phi"] == pytest.approx(max(1.3 * 15.0, 25.0))
    assert "frequency_lower_limit" not in [c.name for c in r.checks]
    assert any(n == "frequency limits" for n, _, _ in r.info["not_applicable"])
