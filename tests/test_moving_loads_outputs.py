"""Travelling loads read at several points, on another track line, and on decks with torsion.

Checks: several output points against one sweep per point; eccentricity 0 against bending only;
the symmetry of the two tracks; one eccentric train against an independent modal integration
written here (DOP853, shapes, frequencies and modal masses from the formulas, not from the
package), with the deck twist against a grid ten times finer than the package's; a torsional
continuous deck (general path) against the same deck's symmetry; the case file accepts both.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trainbridge import Bridge
from trainbridge.io.case import parse_case
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import moving_loads as ml
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck
from trainbridge.trains.axles import AxleTrain
from trainbridge.trains.library import hslm_a

L, MASS, N0 = 25.0, 22000.0, 6.0
GJ, IP = 1.46e10, 112500.0
S = 1.435


def deck(modes=2, tmodes=2, damping=0.01, bending=None):
    b = bending or Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=damping, modes=modes)
    return TorsionalDeck(b, GJ, IP, tmodes, torsion_damping=damping)


def short_train(n=4):
    return AxleTrain("four", np.arange(n) * 18.7, np.full(n, 170e3))


# -- several output points -----------------------------------------------------------------

def test_several_points_are_the_maxima_of_one_sweep_per_point():
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=3)
    tr = hslm_a(3)
    v = np.array([180.0, 250.0, 320.0]) / 3.6
    pts = (0.25, 0.5, 0.6)
    rows = ml.sweep_rows(b, tr, v, AnalysisOptions(positions=pts))
    single = np.array([ml.sweep_maxima(b, tr, v, p * L) for p in pts])  # (points, 2, speeds)
    for k, r in enumerate(rows):
        d, a = single[:, 0, k], single[:, 1, k]
        assert r["max_displacement"] == pytest.approx(d.max(), rel=1e-12)
        assert r["max_acceleration"] == pytest.approx(a.max(), rel=1e-12)
        assert r["max_displacement_position"] == pts[int(np.argmax(d))]
        assert r["max_acceleration_position"] == pts[int(np.argmax(a))]
        assert "max_twist" not in r


# -- torsion ------------------------------------------------------------------------------

def test_eccentricity_zero_equals_bending_only():
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=3)
    tr = hslm_a(1)
    v = np.array([150.0, 290.0, 400.0]) / 3.6
    ref = ml.sweep_rows(b, tr, v)
    got = ml.sweep_rows(TorsionalDeck(b, GJ, IP, 2).on_line(0.0), tr, v)
    for r, g in zip(ref, got):
        for k in ("max_displacement", "max_acceleration"):
            assert g[k] == pytest.approx(r[k], rel=1e-12), k
        assert g["max_twist"] == 0.0


@pytest.mark.parametrize("structure", ["simply-supported", "continuous"])
def test_other_track_symmetry(structure):
    """Train at e read on the other track (-e) equals the train at -e read at +e."""
    if structure == "continuous":
        beam = ContinuousBeam([15.0, 15.0], 12000.0, 1.2e10, modes=2, damping=0.02)
        d = TorsionalDeck(beam, 8.0e9, 6.0e4, 2, torsion_damping=0.02)
    else:
        d = deck()
    tr = short_train()
    v = [62.0, 75.0]
    a = ml.sweep_rows(d.on_line(2.2), tr, v, AnalysisOptions(output_eccentricity=-2.2, position=0.4))
    b = ml.sweep_rows(d.on_line(-2.2), tr, v, AnalysisOptions(output_eccentricity=2.2, position=0.4))
    same = ml.sweep_rows(d.on_line(2.2), tr, v, AnalysisOptions(position=0.4))
    for ra, rb, rs in zip(a, b, same):
        for k in ("max_displacement", "max_acceleration", "max_twist"):
            assert ra[k] == pytest.approx(rb[k], rel=1e-10), k
        assert rs["max_displacement"] > ra["max_displacement"]  # the loaded track moves more
        assert rs["max_twist"] == pytest.approx(ra["max_twist"], rel=1e-12)
        assert rs["max_twist"] > 0.0


def _reference(e, y, speed, positions, P, x, t_eval):
    """Modal equations of travelling loads on the line ``e`` of a simply supported torsional
    deck: bending sin(i pi x/L) (m L/2), torsion e sin(j pi x/L) (I_p L/2), frequencies from EI
    and GJ written here; DOP853 between events. Returns w, w'' at x on line y and theta_j."""
    from scipy.integrate import solve_ivp

    EI = MASS * (2 * L**2 * N0 / math.pi) ** 2
    i = np.arange(1, 3)
    om = np.concatenate([(i * math.pi / L) ** 2 * math.sqrt(EI / MASS), i * math.pi / L * math.sqrt(GJ / IP)])
    mb = np.concatenate([np.full(2, MASS * L / 2), np.full(2, IP * L / 2)])
    ze = 0.01
    d = np.asarray(positions, float)

    def force(t):
        xa = speed * t - d
        on = ((xa >= 0) & (xa <= L))[:, None]
        a = np.where(on, np.hstack([np.sin(np.outer(xa, i) * math.pi / L),
                                    e * np.sin(np.outer(xa, i) * math.pi / L)]), 0.0)
        return (a.T @ np.full(d.size, P)) / mb

    def rhs(t, s):
        q, qd = s[:4], s[4:]
        return np.concatenate([qd, force(t) - 2 * ze * om * qd - om**2 * q])

    ev = np.unique(np.concatenate([d / speed, (d + L) / speed, [0.0, t_eval[-1]]]))
    ev = ev[ev <= t_eval[-1]]
    s0 = np.zeros(8)
    out = np.zeros((t_eval.size, 8))
    for a0, b0 in zip(ev[:-1], ev[1:]):
        sol = solve_ivp(rhs, (a0, b0), s0, method="DOP853", rtol=1e-11, atol=1e-15, dense_output=True)
        sel = (t_eval >= a0) & (t_eval <= b0)
        out[sel] = sol.sol(t_eval[sel]).T
        s0 = sol.y[:, -1]
    q, qd = out[:, :4], out[:, 4:]
    qdd = np.array([force(t) for t in t_eval]) - 2 * ze * om * qd - om**2 * q
    c = np.array([math.sin(math.pi * x / L), math.sin(2 * math.pi * x / L),
                  y * math.sin(math.pi * x / L), y * math.sin(2 * math.pi * x / L)])
    return q @ c, qdd @ c, q[:, 2:]


@pytest.mark.slow
def test_eccentric_train_against_independent_integration():
    e, y, speed = 2.5, -2.5, 68.0
    tr = short_train()
    view = deck().on_line(e)
    opts = AnalysisOptions(output_eccentricity=y, position=0.4)
    row = ml.sweep_rows(view, tr, [speed], opts)[0]
    t_end = ml.analysis_duration(view, tr, speed)
    t = np.arange(0.0, t_end, 2e-5)
    w, a, th = _reference(e, y, speed, tr.positions, 170e3, 0.4 * L, t)
    # the package's maxima are values of the exact solution: never above it, and within 0.05 %
    for key, ref in (("max_displacement", np.abs(w).max()), ("max_acceleration", np.abs(a).max())):
        assert ref * (1 - 5e-4) <= row[key] <= ref * (1 + 1e-6), key
    # twist on a grid ten times finer than the package's (kinks: an end at an abutment)
    xg = np.union1d(np.linspace(-1.5, L + 1.5, 30001), [1.5, L - 1.5])

    def theta(u):
        u = u[:, None]
        return np.where((u >= 0) & (u <= L), np.sin(u * np.arange(1, 3) * math.pi / L), 0.0)

    tw = S * (theta(xg + 1.5) - theta(xg - 1.5))
    th = th[::10]  # every 0.2 ms: (2 pi 14.4 Hz 0.2 ms)^2 / 8 = 1e-4 below a peak at most
    tw_ref = max(np.abs(th[k:k + 500] @ tw.T).max() for k in range(0, th.shape[0], 500))
    assert tw_ref * (1 - 5e-4) <= row["max_twist"] <= tw_ref * (1 + 1e-6)


# -- case files ----------------------------------------------------------------------------

def test_case_file_takes_torsion_and_several_points_for_travelling_loads():
    c = parse_case({
        "bridge": {"span": L, "mass_per_length": MASS, "frequency": N0, "damping": 0.01, "modes": 2,
                   "torsional_stiffness": GJ, "polar_mass_moment": IP, "torsion_modes": 2},
        "train": {"name": "hslm-a1", "model": "moving-loads", "eccentricity": 2.2},
        "output": {"positions": [0.3, 0.5], "eccentricity": -2.2},
        "speeds": {"values": [250.0]},
    })
    rows = ml.sweep_rows(c.bridge, c.trains[0], c.speeds, c.options)
    assert set(rows[0]) >= {"max_twist", "max_displacement_position", "max_acceleration_position"}
    assert rows[0]["max_twist"] > 0.0


def test_history_on_the_output_line_matches_the_sweep():
    """The passage history is read on the output line: its maximum is the sweep's within the
    history's sampling (40 per period: at most 1 - cos(pi / 40) = 0.3 % below)."""
    view = deck().on_line(2.2)
    tr = short_train()
    opts = AnalysisOptions(output_eccentricity=-2.2, position=0.4)
    row = ml.sweep_rows(view, tr, [70.0], opts)[0]
    res = ml.simulate(view, tr, 70.0, opts)
    got = np.abs(res.displacement).max()
    assert row["max_displacement"] * (1 - 3.1e-3) <= got <= row["max_displacement"] * (1 + 1e-9)
    loaded = np.abs(ml.simulate(view, tr, 70.0, AnalysisOptions(position=0.4)).displacement).max()
    assert loaded > got  # the loaded track moves more than the other one


def test_work_estimate_counts_the_output_points_and_twist_rows():
    """The travelling-loads sweep reads every output row at every sample: the estimate's work
    grows with the twist rows of a torsional deck (those that can govern) and with the output points."""
    from trainbridge.solvers import cost
    from trainbridge.solvers.shapes import twist_rows

    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=2)
    line = deck(modes=2, tmodes=2).on_line(2.2)
    tr = hslm_a(1)
    v = np.array([200.0, 300.0]) / 3.6
    opts = AnalysisOptions()
    plain = cost.moving_loads(b, tr, v, opts, False)
    n_tw = twist_rows(line).shape[0]  # the rows the solver reads
    assert n_tw >= 2
    tors = cost.moving_loads(line, tr, v, opts, False)
    per_step = tors.work / (tors.steps * int(line.modes))
    assert per_step == pytest.approx((1.0 + 0.5 * (1 + n_tw)) / 1.5, rel=1e-12)
    assert plain.work == pytest.approx(plain.steps * b.modes, rel=1e-12)  # one row: unchanged
    three = cost.moving_loads(b, tr, v, AnalysisOptions(positions=(0.25, 0.5, 0.75)), False)
    assert three.work == pytest.approx(2.5 / 1.5 * plain.work, rel=1e-12)
