"""Torsion with fork supports and eccentric tracks (SPEC §12): modes against closed forms, the
static twist against the torsion-bar solution, eccentricity 0 against bending only, the symmetry
of the two tracks, and an eccentric SIM train against an independent solve_ivp modal integration
written here (shapes, frequencies and modal masses from the formulas, not from the package)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _contact_helpers import sim_vehicle
from _coupled_states import simulate_with_states

from trainbridge import Bridge
from trainbridge.errors import InputError
from trainbridge.io.case import parse_case
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import coupled
from trainbridge.solvers.shapes import tabulate
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck, max_twist

L, MASS, N0 = 25.0, 22000.0, 6.0
GJ, IP = 1.46e10, 112500.0
S = 1.435


def deck(modes=2, tmodes=2, damping=0.01, bending=None):
    b = bending or Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=damping, modes=modes)
    return TorsionalDeck(b, GJ, IP, tmodes, torsion_damping=damping)


def vehicle(n=6):
    return sim_vehicle(np.arange(n) * 18.7, 170e3, 2000.0, 6000.0, 2.0e6, 2.0e4)


# -- modes -----------------------------------------------------------------------------

def test_simply_supported_torsion_modes_closed_form():
    d = deck(tmodes=3)
    j = np.arange(1, 4)
    assert np.allclose(d.torsion_omegas, j * math.pi / L * math.sqrt(GJ / IP), rtol=1e-14)
    assert np.allclose(d.torsion_modal_masses, IP * L / 2)
    x = np.linspace(0.0, L, 20001)
    th = d.rotations(x)
    assert np.allclose(th, np.sin(np.outer(x, j) * math.pi / L), atol=1e-12)
    gram = np.trapezoid(IP * th[:, :, None] * th[:, None, :], x, axis=0)
    assert np.allclose(gram, np.diag(d.torsion_modal_masses), atol=1e-6 * IP * L)


def test_continuous_deck_torsion_modes_per_span():
    beam = ContinuousBeam(spans=(20.0, 10.0), mass_per_length=MASS, bending_stiffness=2e10, modes=2)
    d = TorsionalDeck(beam, GJ, IP, 3)
    c = math.sqrt(GJ / IP)
    # by hand: span 20 n=1, then pi/10 twice (span 20 n=2 first, then span 10 n=1)
    assert np.allclose(d.torsion_omegas, [math.pi / 20 * c, math.pi / 10 * c, math.pi / 10 * c], rtol=1e-14)
    assert np.allclose(d.torsion_modal_masses, [IP * 10, IP * 10, IP * 5])
    x = np.array([5.0, 25.0])
    th = d.rotations(x)
    assert th[1, 0] == 0.0 and th[1, 1] == 0.0 and th[0, 2] == 0.0
    assert th[1, 2] == pytest.approx(math.sin(math.pi * 5.0 / 10.0))
    # the view's shapes have slope jumps at the interior support: tabulated with a double knot
    table = tabulate(d.on_line(2.0))
    assert table.error <= 1e-7
    assert np.count_nonzero(table.knots == 20.0) == 2


def test_static_twist_against_torsion_bar():
    """Modal static rotation under a point torque converges to T x (L - a)/(GJ L); max twist closed form."""
    d = deck(tmodes=400)
    a, T = 9.0, 1.0e6
    x = np.linspace(0.0, L, 501)
    exact = np.where(x <= a, T * x * (L - a), T * a * (L - x)) / (GJ * L)
    modal = d.rotations(x) @ (d.rotations(np.array([a]))[0] * T / (d.torsion_modal_masses * d.torsion_omegas**2))
    assert np.max(np.abs(modal - exact)) < 2e-3 * exact.max()
    assert np.allclose(d.static_rotation(x, a, T), exact, rtol=1e-12, atol=1e-18)
    # the steeper side (x < a, slope T (L - a) / (GJ L)) holds a whole 3 m window
    expected = S * 3.0 * T * (L - a) / (GJ * L)
    got = max_twist(lambda u: d.static_rotation(u, a, T), L)
    assert got == pytest.approx(expected, rel=1e-12)


# -- eccentricity 0, symmetry --------------------------------------------------------

@pytest.mark.parametrize("contact", ["permanent", "unilateral"])
def test_eccentricity_zero_equals_bending_only(contact):
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=2)
    opts = AnalysisOptions(time_step=4e-4, contact=contact)
    v = vehicle(4)
    ref = coupled.sweep_rows(b, v, [70.0], opts)[0]
    got = coupled.sweep_rows(deck(bending=b).on_line(0.0), v, [70.0], opts)[0]
    for k in ("max_displacement", "max_acceleration", "min_contact_force_ratio", "max_contact_force_ratio"):
        assert got[k] == pytest.approx(ref[k], rel=1e-10), k
    assert got["max_twist"] == 0.0


def test_eccentricity_zero_equals_bending_only_continuous():
    beam = ContinuousBeam(spans=(15.0, 20.0), mass_per_length=MASS, bending_stiffness=2e10, damping=0.01, modes=2)
    opts = AnalysisOptions(time_step=4e-4)
    v = vehicle(3)
    ref = coupled.sweep_rows(beam, v, [60.0], opts)[0]
    got = coupled.sweep_rows(TorsionalDeck(beam, GJ, IP, 2).on_line(0.0), v, [60.0], opts)[0]
    for k in ("max_displacement", "max_acceleration", "min_contact_force_ratio"):
        assert got[k] == pytest.approx(ref[k], rel=1e-9), k


def test_other_track_symmetry():
    """Train at e read on the other track (-e) equals the train at -e read at +e."""
    d = deck()
    v = vehicle(4)
    a = coupled.sweep_rows(d.on_line(2.2), v, [75.0], AnalysisOptions(output_eccentricity=-2.2))[0]
    b = coupled.sweep_rows(d.on_line(-2.2), v, [75.0], AnalysisOptions(output_eccentricity=2.2))[0]
    same = coupled.sweep_rows(d.on_line(2.2), v, [75.0], AnalysisOptions())[0]
    for k in ("max_displacement", "max_acceleration", "max_twist", "min_contact_force_ratio"):
        assert a[k] == pytest.approx(b[k], rel=1e-12), k
    # the loaded track moves more than the other one, and twist is the same quantity for both
    assert same["max_displacement"] > a["max_displacement"]
    assert same["max_twist"] == pytest.approx(a["max_twist"], rel=1e-12)


# -- independent modal integration ------------------------------------------------------

def _reference(e, speed, positions, P, mw, mt, kp, cp, t_eval):
    """SIM axles on the line e, paper kinematics: bending sin(i pi x/L) (m L/2) and torsion
    e sin(j pi x/L) (I_p L/2), frequencies from EI and GJ written here; DOP853 between events."""
    from scipy.integrate import solve_ivp

    nb, nt = 2, 2
    EI = MASS * (2 * L**2 * N0 / math.pi) ** 2
    i = np.arange(1, nb + 1)
    j = np.arange(1, nt + 1)
    om = np.concatenate([(i * math.pi / L) ** 2 * math.sqrt(EI / MASS), j * math.pi / L * math.sqrt(GJ / IP)])
    mb = np.concatenate([np.full(nb, MASS * L / 2), np.full(nt, IP * L / 2)])
    ze = 0.01
    d = np.asarray(positions, float)
    n = d.size

    def A(t):
        x = speed * t - d
        on = ((x >= 0) & (x <= L))[:, None]
        return np.where(on, np.hstack([np.sin(np.outer(x, i) * math.pi / L),
                                       e * np.sin(np.outer(x, j) * math.pi / L)]), 0.0)

    def rhs(t, y):
        q, qd, zt, ztd = y[:4], y[4:8], y[8:8 + n], y[8 + n:]
        a = A(t)
        ztdd = -(cp * (ztd - a @ qd) + kp * (zt - a @ q)) / mt
        lhs = np.diag(mb) + mw * a.T @ a
        qdd = np.linalg.solve(lhs, -mb * (2 * ze * om * qd + om**2 * q) + a.T @ (P - mt * ztdd))
        return np.concatenate([qd, qdd, ztd, ztdd])

    ev = np.unique(np.concatenate([d / speed, (d + L) / speed, [0.0, t_eval[-1]]]))
    ev = ev[ev <= t_eval[-1]]
    y = np.zeros(8 + 2 * n)
    out = np.zeros((t_eval.size, 8 + 2 * n))
    for a0, b0 in zip(ev[:-1], ev[1:]):
        sol = solve_ivp(rhs, (a0, b0), y, method="DOP853", rtol=1e-10, atol=1e-14, dense_output=True)
        sel = (t_eval >= a0) & (t_eval <= b0)
        out[sel] = sol.sol(t_eval[sel]).T
        y = sol.y[:, -1]
    return out


def test_eccentric_sim_against_independent_integration():
    e, speed = 2.5, 68.0
    pos = np.arange(4) * 18.7
    v = sim_vehicle(pos, 170e3, 2000.0, 6000.0, 2.0e6, 2.0e4)
    view = deck().on_line(e)
    opts = AnalysisOptions(time_step=2e-4, output_eccentricity=-e, position=0.4)
    res, states = simulate_with_states(view, v, speed, opts)
    ref = _reference(e, speed, pos, 170e3, 2000.0, 6000.0, 2.0e6, 2.0e4, res.time)
    x = 0.4 * L
    c = np.array([math.sin(math.pi * x / L), math.sin(2 * math.pi * x / L),
                  -e * math.sin(math.pi * x / L), -e * math.sin(2 * math.pi * x / L)])
    w_ref = ref[:, :4] @ c
    assert np.max(np.abs(res.displacement - w_ref)) < 2e-3 * np.max(np.abs(w_ref))
    assert res.max_displacement == pytest.approx(np.max(np.abs(w_ref)), rel=2e-3)
    # twist: torsion coordinates of the reference on a grid 10x finer than the package's
    xg = np.union1d(np.linspace(-1.5, L + 1.5, 30001), [1.5, L - 1.5])  # kinks: an end at an abutment

    def th(u):
        u = u[:, None]
        return np.where((u >= 0) & (u <= L), np.sin(u * np.arange(1, 3) * math.pi / L), 0.0)

    tw = S * (th(xg + 1.5) - th(xg - 1.5))  # (grid, 2)
    tw_ref = np.max(np.abs(ref[:, 2:4] @ tw.T))
    assert res.extra["max_twist"] == pytest.approx(tw_ref, rel=3e-3)
    # the package's own states give the same twist on the fine grid to its grid tolerance
    tw_pkg = np.max(np.abs(states[:, 2:4] @ tw.T))
    assert tw_pkg * (1 - 2e-4) <= res.extra["max_twist"] <= tw_pkg * (1 + 1e-12)


# -- bad input ---------------------------------------------------------------------------

BASE = {
    "bridge": {"span": 25.0, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01, "modes": 2},
    "train": {"name": "eurostar", "model": "sim"},
    "speeds": {"values": [300.0]},
}


def _case(bridge=None, train=None, output=None):
    data = {k: dict(v) for k, v in BASE.items()}
    data["bridge"].update(bridge or {})
    data["train"].update(train or {})
    if output is not None:
        data["output"] = output
    return parse_case(data)


@pytest.mark.parametrize(
    "bridge, train, output, field",
    [
        ({"torsional_stiffness": GJ, "torsion_modes": 2}, {}, None, "bridge.polar_mass_moment"),
        ({"torsional_stiffness": -1.0, "polar_mass_moment": IP, "torsion_modes": 2}, {}, None,
         "bridge.torsional_stiffness"),
        ({"torsional_stiffness": GJ, "polar_mass_moment": 0.0, "torsion_modes": 2}, {}, None,
         "bridge.polar_mass_moment"),
        ({"torsional_stiffness": GJ, "polar_mass_moment": IP, "torsion_modes": 0}, {}, None,
         "bridge.torsion_modes"),
        ({"half_width": 6.0}, {"eccentricity": 6.5}, None, "train.eccentricity"),
        ({"half_width": 6.0}, {}, {"eccentricity": -7.0}, "output.eccentricity"),
        ({"torsional_stiffness": GJ, "polar_mass_moment": IP, "torsion_modes": 2, "damping": [0.01, 0.01]},
         {}, None, "bridge.damping"),
        ({}, {}, {"positions": [0.2, 1.2]}, "output.positions"),
    ],
)
def test_bad_torsion_input_names_the_field(bridge, train, output, field):
    with pytest.raises(InputError) as exc:
        _case(bridge, train, output)
    assert exc.value.field == field


def test_case_builds_the_view_on_the_train_line():
    c = _case({"torsional_stiffness": GJ, "polar_mass_moment": IP, "torsion_modes": 2,
               "damping": [0.01, 0.02, 0.03, 0.04]}, {"eccentricity": 2.2})
    assert c.bridge.eccentricity == 2.2 and c.bridge.modes == 4
    assert np.allclose(c.bridge.dampings, [0.01, 0.02, 0.03, 0.04])
    assert c.bridge_with_damping(0.02).eccentricity == 2.2
    # no torsion: the eccentricity changes nothing
    assert isinstance(_case(train={"eccentricity": 1.0}).bridge, Bridge)


def test_governing_twist_rows_give_the_largest_twist_of_all_rows():
    """The hull vertices of +-rows give max_r |row . q| of all rows for any modal state q
    (random states, 2 and 3 torsion modes, a simply supported and a continuous deck)."""
    from trainbridge.io.case import parse_case
    from trainbridge.solvers.shapes import governing_rows, twist_rows
    from trainbridge.structures.torsion import twist_matrix

    rng = np.random.default_rng(7)
    decks = [{"span": L, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01, "modes": 2},
             {"type": "continuous", "spans": [15.0, 20.0, 15.0], "mass_per_length": 12000.0,
              "bending_stiffness": 2.0e10, "damping": 0.02, "modes": 3}]
    for bridge in decks:
        for tm in (2, 3):
            b = dict(bridge, torsional_stiffness=GJ, polar_mass_moment=IP, torsion_modes=tm)
            c = parse_case({"bridge": b, "train": {"name": "hslm-a1", "eccentricity": 2.2},
                            "speeds": {"values": [250.0]}})
            every = twist_matrix(c.bridge)
            kept = twist_rows(c.bridge)
            assert 0 < kept.shape[0] <= every.shape[0]
            q = rng.normal(size=(20000, every.shape[1])) * rng.uniform(0.1, 10.0, every.shape[1])
            full = np.abs(q @ every.T).max(axis=1)
            assert np.allclose(np.abs(q @ kept.T).max(axis=1), full, rtol=1e-12, atol=0.0)
    # the 2 torsion modes of a simply supported span: the hull of a parabola arc and its mirror
    c = parse_case({"bridge": dict(decks[0], torsional_stiffness=GJ, polar_mass_moment=IP, torsion_modes=2),
                    "train": {"name": "hslm-a1", "eccentricity": 2.2}, "speeds": {"values": [250.0]}})
    assert twist_rows(c.bridge).shape[0] <= 8
    # rank one: one row; a single row stays
    a = np.outer(np.linspace(-1.0, 2.0, 7), [1.0, 0.5])
    assert np.array_equal(governing_rows(a), a[[6]])
