"""Interaction models (SIM, DIM, permanent and unilateral contact) on any structure of the protocol.

Independent references used here:
* the simply supported span written as a *general* structure (numpy sines, modal mass m L / 2,
  ``sine_span = None``), so that the tabulated-shape path must reproduce the sine fast path;
* a two-span continuous beam with its exact Euler-Bernoulli modes written out below (two equal
  pinned spans l: the antisymmetric modes are sin(j pi x / l), the first symmetric one has
  lambda l = 3.9266, the root of tan(lambda l) = tanh(lambda l); e.g. Blevins, *Formulas for
  natural frequency and mode shape*, 1979, table 8-1), modal masses by quadrature;
* car-body acceleration of a conventional car riding a known rail: scipy DOP853 on the car's
  equations with the wheel motion prescribed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _contact_helpers import sim_vehicle
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import coupled, shapes
from trainbridge.solvers import unilateral as U
from trainbridge.structures.protocol import StructureBase
from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim


class SineDeck(StructureBase):
    """A simply supported span through the general path of the protocol (no sine fast path)."""

    def __init__(self, bridge):
        self.b = bridge
        self.length = bridge.span
        self.modes = bridge.modes
        self.frequencies = bridge.frequencies
        self.omegas = bridge.omegas
        self.dampings = bridge.dampings
        self.modal_masses = np.full(bridge.modes, 0.5 * bridge.mass_per_length * bridge.span)
        self.first_frequency = float(bridge.frequencies[0])
        self.period = 1.0 / self.first_frequency
        self.support_positions = np.array([0.0, bridge.span])
        self.sine_span = None

    def _k(self):
        return np.arange(1, self.modes + 1) * math.pi / self.length

    def _inside(self, x):
        return ((x >= 0.0) & (x <= self.length))[..., None]

    def shapes(self, x):
        x = np.asarray(x, dtype=float)
        return np.where(self._inside(x), np.sin(x[..., None] * self._k()), 0.0)

    def shape_slopes(self, x):
        x = np.asarray(x, dtype=float)
        return np.where(self._inside(x), self._k() * np.cos(x[..., None] * self._k()), 0.0)

    def shape_curvatures(self, x):
        x = np.asarray(x, dtype=float)
        return np.where(self._inside(x), -self._k() ** 2 * np.sin(x[..., None] * self._k()), 0.0)


class TwoSpanDeck(StructureBase):
    """Two equal pinned spans ``l`` (three supports), uniform m, EI: exact modes 1-3.

    Mode 1: sin(pi x / l) over both spans (antisymmetric about the middle support);
    mode 2: symmetric, ``lambda l = 3.9266`` (tan = tanh), shape on the first span
    ``sin(lambda x)/sin(lambda l) - sinh(lambda x)/sinh(lambda l)``, mirrored on the second;
    mode 3: sin(2 pi x / l). ``omega = lambda^2 sqrt(EI/m)``.
    """

    def __init__(self, l=20.0, m=15000.0, n1=5.0, zeta=0.02, modes=3):
        self.l = l
        self.length = 2 * l
        self.modes = modes
        lam1 = math.pi / l
        ei_m = (2 * math.pi * n1 / lam1**2) ** 2
        root = brentq(lambda z: math.tan(z) - math.tanh(z), 3.5, 4.5)  # 3.9266
        self.lams = np.array([lam1, root / l, 2 * math.pi / l])[:modes]
        self.omegas = self.lams**2 * math.sqrt(ei_m)
        self.frequencies = self.omegas / (2 * math.pi)
        self.dampings = np.full(modes, zeta)
        self.first_frequency = float(self.frequencies[0])
        self.period = 1.0 / self.first_frequency
        self.support_positions = np.array([0.0, l, 2 * l])
        self.sine_span = None
        self.modal_masses = np.array(
            [m * quad(lambda x, i=i: self._one(np.array([x]), i, 0)[0] ** 2, 0, 2 * l, points=[l], limit=200)[0]
             for i in range(modes)])

    def _one(self, x, i, der):
        """Derivative ``der`` of mode ``i`` at ``x`` (array)."""
        l, lam = self.l, self.lams[i]
        if i != 1:  # sine modes over the whole length
            return lam**der * np.sin(lam * x + der * math.pi / 2)
        s = np.where(x <= l, x, 2 * l - x)  # mirror: symmetric mode
        sign = np.where(x <= l, 1.0, (-1.0) ** der)
        sinh = np.sinh(lam * s) if der % 2 == 0 else np.cosh(lam * s)
        sin = np.sin(lam * s + der * math.pi / 2)
        return sign * lam**der * (sin / math.sin(lam * l) - sinh / math.sinh(lam * l))

    def _eval(self, x, der):
        x = np.asarray(x, dtype=float)
        out = np.stack([self._one(x, i, der) for i in range(self.modes)], axis=-1)
        inside = ((x >= 0.0) & (x <= self.length))[..., None]
        return np.where(inside, out, 0.0)

    def shapes(self, x):
        return self._eval(x, 0)

    def shape_slopes(self, x):
        return self._eval(x, 1)

    def shape_curvatures(self, x):
        return self._eval(x, 2)


FIG1 = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)


def test_two_span_modes_are_exact():
    """Supports, continuity over the middle support, zero moments at the ends, orthogonality."""
    deck = TwoSpanDeck()
    l = deck.l
    assert deck.lams[1] * l == pytest.approx(3.9266, abs=1e-4)
    assert np.abs(deck.shapes(np.array([0.0, l, 2 * l]))).max() < 1e-12
    left, right = deck.shape_slopes(np.array([l - 1e-9, l + 1e-9]))
    assert np.allclose(left, right, atol=1e-6)
    assert np.abs(deck.shape_curvatures(np.array([0.0, 2 * l]))).max() < 1e-9
    # curvature continuous over the middle support (moment continuity)
    cl, cr = deck.shape_curvatures(np.array([l - 1e-9, l + 1e-9]))
    assert np.allclose(cl, cr, atol=1e-6)
    gram = np.array([[quad(lambda x: deck.shapes(np.array([x]))[0, i] * deck.shapes(np.array([x]))[0, j],
                           0, 2 * l, points=[l])[0] for j in range(3)] for i in range(3)])
    assert np.abs(gram - np.diag(np.diag(gram))).max() < 1e-8 * gram.max()


def test_shape_table_error_is_below_its_tolerance():
    """The table's interpolation error, measured on a finer set of points than the refinement used."""
    for deck in (SineDeck(FIG1), TwoSpanDeck()):
        table = shapes.tabulate(deck)
        assert table.sine_span == 0.0 and table.error <= shapes.SHAPE_TOLERANCE
        assert np.all(np.isin(deck.support_positions, table.knots))  # supports are knots
        x = np.linspace(0.0, deck.length, 10007)
        val, slope, curv = shapes.quintic_hermite(table.knots, table.phi, table.dphi, table.ddphi, x)
        for approx, exact in ((val, deck.shapes(x)), (slope, deck.shape_slopes(x)),
                              (curv, deck.shape_curvatures(x))):
            scale = np.abs(exact).max(axis=0)
            assert np.max(np.abs(approx - exact) / scale) < 2 * shapes.SHAPE_TOLERANCE


def _close(a, b, rel):
    for key in ("max_displacement", "max_acceleration", "min_contact_force_ratio", "max_contact_force_ratio",
                "min_contact_force_ratio_filtered", "max_carbody_acceleration"):
        if key in a:
            scale = abs(b[key]) if "ratio" not in key else 1.0
            assert a[key] == pytest.approx(b[key], abs=rel * scale), key
    assert a["min_contact_force_axle"] == b["min_contact_force_axle"]


@pytest.mark.parametrize("model", ["sim", "dim"])
@pytest.mark.parametrize("kinematics", ["paper", "exact"])
def test_general_path_reproduces_sine_fast_path_permanent(model, kinematics):
    veh = eurostar_dim() if model == "dim" else eurostar_sim()
    speeds = np.array([300.0, 415.0]) / 3.6
    opts = AnalysisOptions(kinematics=kinematics)
    fast = coupled.sweep_rows(FIG1, veh, speeds, opts)
    general = coupled.sweep_rows(SineDeck(FIG1), veh, speeds, opts)
    for a, b in zip(general, fast):
        _close(a, b, 1e-6)


def test_general_path_reproduces_sine_fast_path_irregular_rail():
    from trainbridge.track import random_profile

    veh = sim_vehicle([0.0, 3.0, 18.7, 21.7], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    track = random_profile("german-low", seed=3)
    opts = AnalysisOptions(kinematics="exact", track=track)
    a = coupled.simulate(SineDeck(FIG1), veh, 100.0, opts)
    b = coupled.simulate(FIG1, veh, 100.0, opts)
    assert np.abs(a.displacement - b.displacement).max() < 1e-6 * np.abs(b.displacement).max()
    assert np.abs(a.contact_forces - b.contact_forces).max() < 1e-6 * veh.loads.max()


@pytest.mark.parametrize("rough", [False, True])
def test_general_path_reproduces_sine_fast_path_unilateral(rough):
    from trainbridge.track import random_profile

    veh = sim_vehicle([0.0, 3.0, 18.7, 21.7], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    track = random_profile("german-low", seed=3) if rough else None
    opts = AnalysisOptions(contact="unilateral", track=track)
    a = U.simulate(SineDeck(FIG1), veh, 100.0, opts)
    b = U.simulate(FIG1, veh, 100.0, opts)
    assert np.abs(a.displacement - b.displacement).max() < 1e-6 * np.abs(b.displacement).max()
    assert np.abs(a.contact_forces - b.contact_forces).max() < 1e-6 * veh.loads.max()
    _close(a.row(), b.row(), 1e-6)


@pytest.mark.parametrize("model", ["sim", "dim"])
def test_two_span_deck_converges_as_the_step_halves(model):
    """SIM and DIM on the two-span deck (interior support crossings are grid events): the maxima
    at steps h, h/2, h/4 approach the h/16 run with ratios near 4 (second order), and the
    default step is within 0.2 % of it."""
    deck = TwoSpanDeck()
    veh = eurostar_dim() if model == "dim" else eurostar_sim()
    v = 5.0 * 18.7 * 1.1 if model == "sim" else 360 / 3.6
    h0 = coupled.default_time_step(deck, veh, v)
    opts = lambda h: AnalysisOptions(time_step=h, position=0.25)  # noqa: E731 - mid first span
    ref = coupled.sweep_rows(deck, veh, [v], opts(h0 / 16))[0]
    errs = []
    for f in (1.0, 0.5, 0.25):
        r = coupled.sweep_rows(deck, veh, [v], opts(h0 * f))[0]
        errs.append(abs(r["max_displacement"] / ref["max_displacement"] - 1))
        if f == 1.0:
            assert abs(r["max_acceleration"] / ref["max_acceleration"] - 1) < 2e-3
            assert abs(r["min_contact_force_ratio"] - ref["min_contact_force_ratio"]) < 2e-3
    assert errs[0] < 2e-3
    assert errs[2] < errs[1] < errs[0]
    assert errs[0] / errs[1] > 2.5 and errs[1] / errs[2] > 2.5


def test_two_span_unilateral_agrees_with_permanent_exact():
    """No lift-off on the two-span deck: unilateral contact and permanent contact with the exact
    kinematics give the same deflection (they differ only by the wheel's Hertz ringing)."""
    deck = TwoSpanDeck()
    veh = sim_vehicle([0.0, 3.0, 18.7, 21.7], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    uni = U.simulate(deck, veh, 80.0, AnalysisOptions(contact="unilateral", position=0.25))
    perm = coupled.simulate(deck, veh, 80.0, AnalysisOptions(kinematics="exact", position=0.25))
    assert uni.max_displacement == pytest.approx(perm.max_displacement, rel=2e-3)
    assert uni.extra["lift_off_duration"] == 0.0


# -- car-body acceleration (SPEC §13) ----------------------------------------------------------

class Bump:
    """Rail ``r = a (1 - cos k x)`` for x >= 0, 0 before (r and r' continuous)."""

    def __init__(self, a, lam):
        self.a, self.k = a, 2 * math.pi / lam

    def elevation(self, x):
        x = np.asarray(x, dtype=float)
        return np.where(x >= 0, self.a * (1 - np.cos(self.k * x)), 0.0)

    def slope(self, x):
        x = np.asarray(x, dtype=float)
        return np.where(x >= 0, self.a * self.k * np.sin(self.k * x), 0.0)

    def curvature(self, x):
        x = np.asarray(x, dtype=float)
        return np.where(x >= 0, self.a * self.k**2 * np.cos(self.k * x), 0.0)


def test_carbody_acceleration_of_a_car_on_a_known_rail():
    """A conventional DIM car (power car data) on a practically rigid deck over the rail of
    :class:`Bump`: the row's ``max_carbody_acceleration`` against DOP853 on the car's own
    equations, ``M_tt z'' + C_tt z' + K_tt z = -C_tw z_w' - K_tw z_w`` with ``z_w = r(x_k)``."""
    from trainbridge.trains import eurostar_data as E
    from trainbridge.trains.assembly import Assembly, conventional_car

    asm = Assembly("car")
    conventional_car(asm, "c", 1.5, E.POWER_CAR)
    veh = asm.build(model="dim")
    body = veh.dof_names.index("c.body.z")
    assert veh.carbody_cg.shape == (1, veh.n_internal)
    assert veh.carbody_cg[0, body] == 1.0 and np.count_nonzero(veh.carbody_cg) == 1
    rigid = Bridge(span=300.0, mass_per_length=1e8, frequency=50.0, damping=0.01)
    rail, V = Bump(2e-3, 30.0), 50.0  # 1.7 Hz forcing, near the car body's bounce
    res = coupled.simulate(rigid, veh, V, AnalysisOptions(track=rail, time_step=5e-4))
    got = res.row()["max_carbody_acceleration"]
    nt, d = veh.n_internal, veh.positions
    M, C, K = (a[:nt, :nt] for a in (veh.mass, veh.damping_matrix, veh.stiffness))
    Ctw, Ktw = veh.damping_matrix[:nt, nt:], veh.stiffness[:nt, nt:]
    Minv = np.linalg.inv(M)

    def acc(t, y):
        x = V * t - d
        zw, zwd = rail.elevation(x), V * rail.slope(x)
        return Minv @ (-C @ y[nt:] - K @ y[:nt] - Ctw @ zwd - Ktw @ zw)

    t_end = res.time[-1]
    events = np.unique(np.concatenate([[0.0], d / V, [t_end]]))
    y, peak = np.zeros(2 * nt), 0.0
    for a, b in zip(events[:-1], events[1:]):
        sol = solve_ivp(lambda t, y: np.concatenate([y[nt:], acc(t, y)]), (a, b), y, method="DOP853",
                        rtol=1e-10, atol=1e-12, dense_output=True)
        tt = np.linspace(a, b, max(3, int((b - a) / 1e-3)))
        peak = max(peak, max(abs(acc(t, sol.sol(t))[body]) for t in tt))
        y = sol.y[:, -1]
    assert got == pytest.approx(peak, rel=3e-3)
    assert got > 0.1  # the car body is really shaken (the test can fail)


def test_carbody_acceleration_only_for_dim_rows():
    speeds = [415 / 3.6]
    dim_row = coupled.sweep_rows(FIG1, eurostar_dim(), speeds)[0]
    sim_row = coupled.sweep_rows(FIG1, eurostar_sim(), speeds)[0]
    assert list(dim_row)[-1] == "max_carbody_acceleration" and dim_row["max_carbody_acceleration"] > 0.0
    assert "max_carbody_acceleration" not in sim_row
    full = coupled.simulate(FIG1, eurostar_dim(), speeds[0]).row()
    assert full["max_carbody_acceleration"] == pytest.approx(dim_row["max_carbody_acceleration"], rel=1e-12)


def test_unilateral_dim_rows_carry_carbody_acceleration():
    """SPEC §13: every DIM row has ``max_carbody_acceleration``, unilateral contact too. Without
    lift-off it equals the permanent-contact value with the exact kinematics (the wheels' Hertz
    ringing is far above the car bodies' frequencies); SIM rows have none; sweep = simulate."""
    v = 300 / 3.6
    opts = AnalysisOptions(contact="unilateral")
    uni = U.simulate(FIG1, eurostar_dim(), v, opts)
    assert uni.extra["lift_off_duration"] == 0.0
    perm = coupled.simulate(FIG1, eurostar_dim(), v, AnalysisOptions(kinematics="exact")).row()
    assert uni.row()["max_carbody_acceleration"] == pytest.approx(perm["max_carbody_acceleration"], rel=1e-2)
    row = U.sweep_rows(FIG1, eurostar_dim(), [v], opts, workers=1)[0]
    assert row["max_carbody_acceleration"] == pytest.approx(uni.row()["max_carbody_acceleration"], rel=1e-12)
    assert "max_carbody_acceleration" not in U.sweep_rows(FIG1, eurostar_sim(), [v], opts, workers=1)[0]
