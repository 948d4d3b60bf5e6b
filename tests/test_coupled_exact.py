"""Exact modal step of the coupled solver (SIM, DIM, permanent contact).

Independent references:
* one damped oscillator under a force ramp: scipy DOP853 at rtol 1e-12 (``omega h`` up to 3);
* the coupled passage with the Newmark bridge step (a different integrator: trapezoidal rule with
  pre-warped frequencies, its step following the highest bridge mode) at a quarter of its
  default step, over a small envelope: 1, 3 and 6 modes, a simply supported span and the two-span
  continuous deck of ``test_coupled_general``, SIM and DIM trains, several speeds;
* second-order convergence as the exact step halves;
* constant contact forces: the travelling-load solver (exact modal recurrence), on the sine span
  and on the two-span deck (axles crossing the interior support).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _contact_helpers import sim_vehicle
from scipy.integrate import solve_ivp
from test_coupled_general import TwoSpanDeck

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import _coupled_kernels as K
from trainbridge.solvers import _modal_propagator as MP
from trainbridge.solvers import coupled
from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim
from trainbridge.trains.library import hslm_a
from trainbridge.trains.sim import sim_train

FIG1 = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)


def hslm_a1_sim():
    """HSLM-A1 as SIM axles (the quarter car of ``benchmarks/bench_interaction.py``)."""
    a1 = hslm_a(1)
    return sim_train("hslm-a1", a1.positions, a1.loads, 1900.0, 1450.0, 2.0e6, 1.2e4)


@pytest.mark.parametrize("wh", [1e-4, 0.05, 0.49, 0.51, 0.7, 3.0])
def test_step_of_one_mode_under_a_force_ramp_is_exact(wh):
    """End state and interior state of m (q'' + 2 zeta w q' + w^2 q) = f0 + (f1 - f0) s / h
    against DOP853, for fine steps (power series of the ramp coefficients), both sides of the
    switch to the closed form at omega h = 0.5, and coarse steps."""
    m, w, z = 3.0e5, 2 * math.pi * 6.0, 0.02
    h = wh / w
    u0, v0, a0, f1 = 1.3e-3, -0.04, 0.0, -2.0e5
    f0 = m * (a0 + 2 * z * w * v0 + w * w * u0)  # consistent start acceleration a0 = 0
    om, ze, ms = np.array([w]), np.array([z]), np.array([m])
    coef = np.zeros((1, 8))
    MP.step_coefficients(om, ze, ms, h, coef)
    out = [np.zeros(1) for _ in range(7)]
    MP.affine_step(om, ze, ms, coef, np.array([u0]), np.array([v0]), np.array([a0]), *out)
    f0_k, U0, V0, A0, s0, s1, s2 = (o[0] for o in out)
    assert f0_k == pytest.approx(f0, rel=1e-14)

    def rhs(s, y):
        f = f0 + (f1 - f0) * s / h
        return [y[1], f / m - 2 * z * w * y[1] - w * w * y[0]]

    sol = solve_ivp(rhs, (0, h), [u0, v0], method="DOP853", rtol=1e-12, atol=1e-16, dense_output=True)
    q1, v1 = sol.y[:, -1]
    acc1 = rhs(h, [q1, v1])[1]
    scale_q, scale_v, scale_a = abs(u0) + abs(q1), abs(v0) + abs(v1), abs(acc1) + abs(f1 / m)
    assert U0 + s0 * f1 == pytest.approx(q1, abs=1e-9 * scale_q)
    assert V0 + s1 * f1 == pytest.approx(v1, abs=1e-9 * scale_v)
    assert A0 + s2 * f1 == pytest.approx(acc1, abs=1e-9 * scale_a)
    for tau in (0.3 * h, 0.77 * h):
        q, qd, qa = MP.state_at(0, om, ze, ms, np.array([u0]), np.array([v0]), f0, f1, h, tau)
        qs, vs = sol.sol(tau)
        assert q == pytest.approx(qs, abs=1e-9 * scale_q)
        assert qd == pytest.approx(vs, abs=1e-9 * scale_v)
        assert qa == pytest.approx(rhs(tau, [qs, vs])[1], abs=1e-9 * scale_a)


def test_static_limit_of_the_step():
    """A constant force on a mode at rest in its static deflection leaves it there."""
    m, w, z, f = 2.0e5, 40.0, 0.05, 1.0e5
    om, ze, ms = np.array([w]), np.array([z]), np.array([m])
    for h in (1e-4, 1e-2, 1.0):
        coef = np.zeros((1, 8))
        MP.step_coefficients(om, ze, ms, h, coef)
        out = [np.zeros(1) for _ in range(7)]
        MP.affine_step(om, ze, ms, coef, np.array([f / (m * w * w)]), np.zeros(1), np.zeros(1), *out)
        _, U0, V0, A0, s0, s1, s2 = (o[0] for o in out)
        assert U0 + s0 * f == pytest.approx(f / (m * w * w), rel=1e-9)
        assert abs(V0 + s1 * f) < 1e-9 * f / (m * w)
        assert abs(A0 + s2 * f) < 1e-9 * f / m


def _short_sim():
    return sim_vehicle([0.0, 3.0, 18.7, 21.7, 37.4, 40.4], 170e3, 1900.0, 1450.0, 2.0e6, 1.2e4)


CASES = [  # (deck, vehicle factory, speeds [km/h], output position)
    (FIG1, eurostar_sim, (300.0, 406.0), 0.5),
    (FIG1.replace(modes=3), eurostar_sim, (250.0, 406.0, 489.0), 0.5),
    (FIG1.replace(modes=3), eurostar_dim, (360.0, 415.0), 0.5),
    (FIG1.replace(modes=6), _short_sim, (300.0, 420.0), 0.5),
    (TwoSpanDeck(), eurostar_sim, (300.0, 370.0), 0.25),
    (TwoSpanDeck(), eurostar_dim, (360.0,), 0.25),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_exact_modal_step_agrees_with_newmark_at_a_fine_step(case):
    """Default rows (exact modal step, the step of one mode) against the Newmark bridge step at
    a quarter of its own default step (which follows the highest mode): maxima within 0.2 %,
    contact-force ratios within 5e-4. Measured: at most 0.11 % (benchmarks.md)."""
    deck, make, speeds, pos = CASES[case]
    veh = make()
    for kmh in speeds:
        v = kmh / 3.6
        h_n = coupled.default_time_step(deck, veh, v, exact=False)
        ref = coupled._sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h_n / 4, position=pos), exact=False)[0]
        row = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(position=pos))[0]
        for key in ("max_acceleration", "max_displacement"):
            assert row[key] == pytest.approx(ref[key], rel=2e-3), (kmh, key)
        for key in ("min_contact_force_ratio", "max_contact_force_ratio"):
            assert row[key] == pytest.approx(ref[key], abs=5e-4), (kmh, key)


def test_exact_modal_step_converges_at_second_order():
    """3 modes, Eurostar SIM at 489 km/h: errors against h/16 fall by about 4 per halving."""
    deck, veh, v = FIG1.replace(modes=3), eurostar_sim(), 489 / 3.6
    h0 = coupled.default_time_step(deck, veh, v)
    ref = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h0 / 16))[0]
    errs = []
    for f in (1.0, 0.5, 0.25):
        r = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h0 * f))[0]
        errs.append(abs(r["max_displacement"] / ref["max_displacement"] - 1))
    assert errs[0] / errs[1] > 2.5 and errs[1] / errs[2] > 2.5


def test_step_does_not_follow_the_highest_mode_as_newmark_does():
    """The exact modal step follows the first mode and the vehicle, and keeps the highest mode
    at ``omega_M h <= 1``: 1 and 3 modes take the same step; 6 modes a step 12x longer than the
    Newmark bridge step's (which needs M^2 times more steps for M sine modes)."""
    veh = eurostar_sim()
    v = 300 / 3.6
    h = [coupled.default_time_step(FIG1.replace(modes=m), veh, v) for m in (1, 3, 6)]
    assert h[0] == h[1]
    omega6 = FIG1.replace(modes=6).omegas[-1]
    assert h[2] == pytest.approx(min(h[0], coupled.HIGHEST_MODE_PHASE / omega6), rel=1e-12)
    for m, hm in ((3, h[1]), (6, h[2])):
        h_n = coupled.default_time_step(FIG1.replace(modes=m), veh, v, exact=False)
        assert h_n < hm / 4


def test_simulate_row_reads_the_maxima_inside_steps():
    """The row of ``simulate`` equals the sweep's row (maxima read inside the steps too) and is
    never below the largest grid sample of its own history."""
    veh = eurostar_sim()
    deck = FIG1.replace(modes=3)
    v = 406 / 3.6
    res = coupled.simulate(deck, veh, v)
    row = coupled.sweep_rows(deck, veh, [v])[0]
    assert res.row()["max_acceleration"] == pytest.approx(row["max_acceleration"], rel=1e-12)
    assert row["max_acceleration"] >= np.abs(res.acceleration).max()
    assert row["max_displacement"] >= np.abs(res.displacement).max()


@pytest.mark.parametrize("wh", [1e-3, 0.3, 0.49, 0.51, 1.0, 3.0, 20.0])
def test_mode_under_a_quartic_force_is_exact(wh):
    """In-step force correction: a mode from rest under p(s/h) = sum p_n (s/h)^n, n <= 4, against
    DOP853 (power series below omega h = 0.5, particular polynomial above)."""
    m, w, z = 3.0e5, 2 * math.pi * 6.0, 0.02
    p = np.array([0.3e4, -1.1e5, 2.0e5, 0.7e5, -1.5e5])
    h = wh / w
    om, ze, ms = np.array([w]), np.array([z]), np.array([m])

    def rhs(s, y):
        return [y[1], np.polyval(p[::-1], s / h) / m - 2 * z * w * y[1] - w * w * y[0]]

    sol = solve_ivp(rhs, (0, h), [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-30, dense_output=True)
    for tau in (0.37 * h, h):
        q, qd, qa = MP.poly_response(0, om, ze, ms, p[None, :], h, tau)  # one row per mode
        qs, vs = sol.sol(tau)
        assert q == pytest.approx(qs, rel=1e-9)
        assert qd == pytest.approx(vs, rel=1e-9)
        assert qa == pytest.approx(rhs(tau, [qs, vs])[1], rel=1e-9)


def _constant_forces():
    """SIM axles of HSLM-A1 whose contact forces stay at P (wheel, suspension and body nearly
    massless and free): the passage is then the travelling-load problem."""
    return sim_vehicle(np.asarray(hslm_a(1).positions)[:20], 170e3, 1e-6, 1.0, 1e-6, 1e-6)


@pytest.mark.parametrize("deck,pos", [(FIG1.replace(modes=3), 0.5), (TwoSpanDeck(), 0.25)])
def test_constant_forces_reproduce_the_travelling_load_closed_form(deck, pos):
    """With constant contact forces the modal force is ``sum_k P_k phi_i(V t - d_k)``: the shape
    along the travel is not linear over a step (its curvature, and the support crossings of the
    two-span deck). The in-step correction (cubic Hermite of the shape from its values and slopes
    at both step ends) makes the default step agree with the travelling-load solver (exact modal
    recurrence) to 1e-6 (measured 1e-7; a force linear over the step was 4e-4 low on the sine
    span's max acceleration)."""
    from trainbridge.solvers import moving_loads

    veh = _constant_forces()
    for kmh in (300.0, 360.0, 415.0):
        v = kmh / 3.6
        ref = moving_loads.sweep_rows(deck, veh, [v], AnalysisOptions(position=pos))[0]
        row = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(position=pos))[0]
        for key in ("max_acceleration", "max_displacement"):
            assert row[key] == pytest.approx(ref[key], rel=1e-6), (kmh, key)


def test_parabola_extremum():
    """Vertex of the parabola through three unequally spaced samples; no vertex: the middle sample."""
    f = lambda t: 2.0 + 3.0 * (t - 0.3) ** 2  # noqa: E731
    assert K.parabola_extremum(1.0, 0.5, f(-1.0), f(0.0), f(0.5), -1.0) == pytest.approx(2.0, rel=1e-14)
    assert K.parabola_extremum(1.0, 0.5, -f(-1.0), -f(0.0), -f(0.5), 1.0) == pytest.approx(-2.0, rel=1e-14)
    assert K.parabola_extremum(1.0, 0.5, f(-1.0), f(0.0), f(0.5), 1.0) == f(0.0)  # a minimum, not a maximum
    g = lambda t: 1.0 + t  # noqa: E731
    assert K.parabola_extremum(0.4, 0.7, g(-0.4), g(0.0), g(0.7), -1.0) == g(0.0)


def test_min_contact_force_ratio_is_located_between_steps():
    """min F/P of the default step against the Newmark bridge step at 1/8 of its default step
    (grid samples every ~0.08 ms), HSLM-A1 SIM on the two-span deck: not above it by more than
    2e-5 (measured 1.7e-5 and 1.4e-6; read only at the steps it was up to 1.3e-4 above on the
    envelope of docs/benchmarks.md), and never far below it."""
    deck, veh = TwoSpanDeck(), hslm_a1_sim()
    for kmh in (360.0, 489.0):
        v = kmh / 3.6
        h_n = coupled.default_time_step(deck, veh, v, exact=False)
        ref = coupled._sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h_n / 8, position=0.25), exact=False)[0]
        row = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(position=0.25))[0]
        err = row["min_contact_force_ratio"] - ref["min_contact_force_ratio"]
        assert -2e-4 < err < 2e-5, kmh


def test_two_span_deck_converges_at_second_order_to_the_newmark_reference():
    """Two-span deck of docs/benchmarks.md (``ContinuousBeam``), HSLM-A1 SIM at 360 km/h (the
    largest error of its envelope, the suspension near resonance with the first mode): max
    acceleration against the Newmark bridge step at 1/8 of its default step falls by about 4 per
    halving of the exact step (measured +3.0e-3, +7.8e-4, +2.0e-4: above the reference, from the
    vehicle's Newmark step)."""
    from trainbridge.structures import ContinuousBeam

    deck = ContinuousBeam([20.0, 20.0], 15000.0, 3.0e10, damping=0.02, modes=3)
    veh, v = hslm_a1_sim(), 360 / 3.6
    h_n = coupled.default_time_step(deck, veh, v, exact=False)
    ref = coupled._sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h_n / 8, position=0.25), exact=False)[0]
    h0 = coupled.default_time_step(deck, veh, v)
    errs = []
    for f in (1.0, 0.5, 0.25):
        r = coupled.sweep_rows(deck, veh, [v], AnalysisOptions(time_step=h0 * f, position=0.25))[0]
        errs.append(r["max_acceleration"] / ref["max_acceleration"] - 1)
    assert errs[0] / errs[1] > 3.0 and errs[1] / errs[2] > 3.0
    assert 0.0 < errs[2] < errs[1] < errs[0] < 5e-3 and errs[2] < 4e-4
