"""Deck twist (EN 1990 A2.4.4.2.2): the static twist of uniform torsion with fork supports under
LM71 against the modal static solution written here (torsion modes sin(n pi x / L) converging),
against a brute-force search on a dense quadrature, the decoupling of the spans, the low-speed
limit of a passage, and the twist verification of `trainbridge check`."""

from __future__ import annotations

import math

import numpy as np
import pytest

from trainbridge import Bridge
from trainbridge.analysis import two_tracks as tt
from trainbridge.analysis.check import check
from trainbridge.analysis.check_twist import governing_passages
from trainbridge.codes.en1991_2 import LM71_CENTRAL_HALF_WIDTH, LM71_DISTRIBUTED, LM71_POINT_LOAD, LM71_POINT_OFFSETS
from trainbridge.io.report import render_report
from trainbridge.options import AnalysisOptions
from trainbridge.solvers.static import lm71_max_twist, lm71_twist, twist_influence
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck, deck_twist_grid
from trainbridge.trains.axles import AxleTrain

L, MASS, N0 = 25.0, 22000.0, 6.0
GJ, IP = 1.46e10, 112500.0
S, HB = 1.435, 1.5
E = 2.2


def deck(modes=2, tmodes=2, damping=0.01, span=L):
    b = Bridge(span=span, mass_per_length=MASS, frequency=N0, damping=damping, modes=modes)
    return TorsionalDeck(b, GJ, IP, tmodes, torsion_damping=damping)


def green(u, xi, a=0.0, b=L):
    """String under a unit torque at xi, held at a and b (written here, not read from the package)."""
    lo, hi = np.minimum(u, xi), np.maximum(u, xi)
    inside = (u >= a) & (u <= b) & (xi >= a) & (xi <= b)
    return np.where(inside, (lo - a) * (b - hi) / (GJ * (b - a)), 0.0)


def modal_twist(x, point_x, point_t, intervals, m, n_modes):
    """s (theta(x + 1.5) - theta(x - 1.5)) from the series of the torsion modes sin(n pi u / L):
    point torques point_t [N m] at point_x, torque m [N m/m] on each interval (p, q)."""
    n = np.arange(1, n_modes + 1)
    k = n * math.pi / L
    F = (point_t[:, None] * np.sin(np.outer(point_x, k))).sum(axis=0)
    for p, q in intervals:
        F = F + m / k * (np.cos(k * p) - np.cos(k * q))
    K = GJ * k**2 * L / 2.0

    def th(u):
        return 0.0 if not 0.0 <= u <= L else float((np.sin(k * u) * F / K).sum())

    return S * (th(x + HB) - th(x - HB))


def unfavourable_intervals(x, c, e, sign, h=2e-4):
    """Where the distributed LM71 load adds to the twist of sign `sign` (outside the central zone)."""
    xi = np.arange(0.0, L + h / 2, h)
    J = sign * S * e * (green(x + HB, xi) - green(x - HB, xi))
    on = (J > 0.0) & ((xi < c - LM71_CENTRAL_HALF_WIDTH) | (xi > c + LM71_CENTRAL_HALF_WIDTH))
    edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
    return [(xi[a], xi[min(b, xi.size - 1)]) for a, b in zip(edges[::2], edges[1::2] - 1)]


@pytest.mark.parametrize("x, c, sign", [(1.5, 5.4, 1.0), (9.0, 12.0, 1.0), (16.0, 14.0, -1.0)])
def test_lm71_twist_against_modal_static_series(x, c, sign):
    d = deck()
    exact = lm71_twist(d, x, c, E, sign)[0, 0]
    px = c + np.asarray(LM71_POINT_OFFSETS)
    pt = np.where((px >= 0) & (px <= L), LM71_POINT_LOAD * E, 0.0)
    iv = unfavourable_intervals(x, c, E, sign)
    errs = [abs(sign * modal_twist(x, px, pt, iv, LM71_DISTRIBUTED * E, n) - exact) / abs(exact)
            for n in (25, 100, 400, 1600)]
    assert errs[-1] <= 2e-4
    assert errs[-1] < errs[1] < errs[0]


def test_lm71_max_twist_against_dense_brute_force():
    d = deck()
    best, x_best, c_best = lm71_max_twist(d, E)
    xi = np.linspace(0.0, L, 2501)
    brute = 0.0
    for x in np.arange(-HB, L + HB + 1e-9, 0.5):
        J = S * E * (green(x + HB, xi) - green(x - HB, xi))
        for c in np.arange(-3.2, L + 3.2 + 1e-9, 0.5):
            px = c + np.asarray(LM71_POINT_OFFSETS)
            pj = (S * E * (green(x + HB, px) - green(x - HB, px)) * ((px >= 0) & (px <= L))).sum()
            outside = (xi < c - 3.2) | (xi > c + 3.2)
            for sg in (1.0, -1.0):
                dist = np.trapezoid(np.where(outside, np.maximum(sg * J, 0.0), 0.0), xi)
                brute = max(brute, sg * LM71_POINT_LOAD * pj + LM71_DISTRIBUTED * dist)
    assert brute * (1 - 1e-5) <= best <= brute * 1.02
    assert lm71_twist(d, x_best, c_best, E, 1.0).max() == pytest.approx(best, rel=1e-12) or \
        lm71_twist(d, x_best, c_best, E, -1.0).max() == pytest.approx(best, rel=1e-12)


def test_lm71_twist_linear_and_symmetric_in_the_eccentricity():
    d = deck()
    t1 = lm71_max_twist(d, E, resolution=0.2)[0]
    assert lm71_max_twist(d, -E, resolution=0.2)[0] == pytest.approx(t1, rel=1e-12)
    assert lm71_max_twist(d, 2 * E, resolution=0.2)[0] == pytest.approx(2 * t1, rel=1e-12)
    assert lm71_max_twist(d, 0.0, resolution=0.2)[0] == 0.0


def test_spans_decouple_with_fork_supports():
    """A load in one span does not twist the other; on its own span it twists as a single span."""
    beam = ContinuousBeam(spans=(20.0, 30.0), mass_per_length=MASS, bending_stiffness=2.0e10, modes=2)
    two = TorsionalDeck(beam, GJ, IP, 2)
    xi = np.linspace(0.5, 19.5, 39)
    assert np.all(twist_influence(two, 30.0, xi, E) == 0.0)
    ref = S * E * (green(8.0 + HB, xi, 0.0, 20.0) - green(8.0 - HB, xi, 0.0, 20.0))
    assert np.allclose(twist_influence(two, 8.0, xi, E), ref, rtol=1e-12, atol=0.0)
    # across the interior support (x - 1.5 in span 1, x + 1.5 in span 2)
    ref2 = S * E * (green(21.0 + HB, xi + 20.0, 20.0, 50.0) - green(21.0 - HB, xi + 20.0, 0.0, 20.0))
    assert np.allclose(twist_influence(two, 21.0, xi + 20.0, E), ref2, rtol=1e-12, atol=0.0)


def test_slow_passage_tends_to_the_static_twist_of_the_modes():
    """At walking speed the passage twist is the static twist of the same torsion modes (the
    modal static solution written here, the train crawled every 5 cm)."""
    T = 3
    d = deck(modes=1, tmodes=T, damping=0.02)
    line = d.on_line(E)
    tr = AxleTrain("two bogies", np.array([0.0, 2.5, 17.5, 20.0]), np.full(4, 170e3))
    V = 2.0
    dyn = tt.maxima(tt.history(line, tr, None, V, 20), AnalysisOptions())["max_twist"]
    n = np.arange(1, T + 1)
    k = n * math.pi / L
    K = GJ * k**2 * L / 2.0
    xg = deck_twist_grid(d)
    rot = lambda u: np.where(((u >= 0) & (u <= L))[:, None], np.sin(np.outer(u, k)), 0.0)  # noqa: E731
    tw_modes = S * (rot(xg + HB) - rot(xg - HB))
    static = 0.0
    for front in np.arange(0.0, L + 20.0 + 1e-9, 0.05):
        u = front - tr.positions
        on = (u >= 0) & (u <= L)
        F = (tr.loads[on, None] * E * np.sin(np.outer(u[on], k))).sum(axis=0)
        static = max(static, float(np.abs(tw_modes @ (F / K)).max()))
    assert dyn == pytest.approx(static, rel=0.01)


def test_governing_passages_take_each_trains_peaks():
    rows = [{"train": "a", "speed_kmh": 100.0, "max_acceleration": 1.0, "dynamic_ratio": 1.5},
            {"train": "a", "speed_kmh": 200.0, "max_acceleration": 2.0, "dynamic_ratio": 1.2},
            {"train": "b", "speed_kmh": 150.0, "max_acceleration": 0.5, "dynamic_ratio": 1.1}]
    assert governing_passages(rows) == [("a", 200.0), ("a", 100.0), ("b", 150.0)]


@pytest.fixture(scope="module")
def checked():
    line = deck(modes=3).on_line(E)
    return check(bridge=line, line_speed=300 / 3.6, deck="prestressed-concrete", track="ballasted",
                 speed_step_kmh=40.0, history=False, trains=("hslm-a1", "hslm-a8"))


def test_check_reports_the_twist_against_the_limit(checked):
    tw = next(c for c in checked.checks if c.name == "deck_twist")
    info = checked.info["twist"]
    assert tw.limit == 1.5e-3  # V > 200 km/h
    assert "A2.4.4.2.2" in tw.clause
    phi2 = checked.info["phi2"]
    assert info["lm71_phi"] == pytest.approx(phi2 * lm71_max_twist(deck(), E)[0], rel=1e-12)
    assert tw.value == max(info["lm71_phi"], info["dynamic"])
    assert tw.passed == (tw.value <= tw.limit)
    assert ("LM71" in tw.note) and ("governs" in tw.note)
    # the passages: each train's peaks, recomputed here on the same deck
    b = checked.bridge
    for p in info["passages"]:
        from trainbridge.trains.library import axle_train

        h = tt.history(b, axle_train(p["train"]), None, p["speed_kmh"] / 3.6)
        located = tt.maxima(h, AnalysisOptions())["max_twist"]
        # the check reads the envelope's own passage; the two-track solver locates its maximum on
        # the exact solution between samples too: the same value to the solvers' tolerances
        assert located == pytest.approx(p["max_twist"], rel=1e-7)
    entry = next(c for c in checked.to_dict()["checks"] if c["name"] == "deck_twist")
    assert set(entry) == {"name", "value", "limit", "pass", "clause"}
    html = render_report(checked)
    assert "Deck twist (EN 1990 A2.4.4.2.2)" in html and "not included" in html


def test_check_without_torsion_says_twist_not_checked():
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=3)
    r = check(bridge=b, line_speed=160 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=60.0, history=False, trains=("hslm-a1",))
    assert not any(c.name == "deck_twist" for c in r.checks)
    assert any(n[0] == "deck twist" for n in r.info["not_applicable"])
    assert r.info["twist"] is None
