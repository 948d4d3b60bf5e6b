"""Exact extrema of bending moments and shear forces in sweeps (``forces.passage_extrema``) against
an independent reference written here: the modal equations integrated by ``scipy`` (DOP853, rtol
1e-11) piece by piece between the instants an axle enters, leaves or crosses a reading point or
support, sampled on 200 001 instants plus both sides of every such instant; the moment by mode
acceleration from closed-form influence lines (simple span) or the deck's influence lines and
``-EI phi''`` of its exact modes (two spans).

The extrema are values of the exact solution located between samples, so they may not fall below
the reference (which samples the same solution) beyond its integration error, nor lie above it by
more than the reference's sampling gap."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from trainbridge.bridge import Bridge
from trainbridge.solvers.forces import ExtremaPlan, load_effects, passage_extrema
from trainbridge.solvers.moving_loads import analysis_duration
from trainbridge.structures.continuous import ContinuousBeam
from trainbridge.structures.influence import BeamInfluence
from trainbridge.trains.axles import AxleTrain

EI = 3.0e10
# six coaches of 18 m, bogie axles 2.5 m apart: resonance of the first mode at V = n0 * 18 m
COACHES = AxleTrain("six-coaches", np.sort(np.concatenate([18.0 * np.arange(6) + o for o in
                                                            (0.0, 2.5, 15.5, 18.0)])), 170e3)


def _modal_reference(shapes, omegas, zetas, masses, train, speed, t_end, marks, n=200_001):
    """``q_i`` on a fine grid with both sides of every event, from ``solve_ivp`` between events."""
    d, P = np.asarray(train.positions, float), np.asarray(train.loads, float)
    ev = ((np.asarray(marks)[:, None] + d[None, :]) / speed).ravel()
    ev = np.unique(np.concatenate([[0.0, t_end], ev[(ev > 0) & (ev < t_end)]]))
    grid = np.linspace(0.0, t_end, n)
    M = omegas.size
    ts, qs = [], []
    y = np.zeros(2 * M)
    for a, b in zip(ev[:-1], ev[1:]):
        mid = 0.5 * (a + b)
        on = (speed * mid - d >= 0.0) & (speed * mid - d <= _deck_length(marks))

        def rhs(t, y, on=on):
            x = np.clip(speed * t - d[on], 0.0, _deck_length(marks))
            f = (shapes(x) * P[on, None]).sum(axis=0) / masses
            q, v = y[:M], y[M:]
            return np.concatenate([v, f - 2 * zetas * omegas * v - omegas**2 * q])

        inside = grid[(grid > a) & (grid < b)]
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-11, atol=1e-14, dense_output=True)
        tt = np.concatenate([[a + 1e-9 * (b - a)], inside, [b - 1e-9 * (b - a)]])
        ts.append(tt)
        qs.append(sol.sol(tt)[:M].T)
        y = sol.y[:, -1]
    return np.concatenate(ts), np.concatenate(qs)


def _deck_length(marks):
    return float(np.max(marks))  # the last support


def _reference(shapes, omegas, zetas, masses, train, speed, t_end, marks, outputs):
    """Largest and smallest value of every output ``(modal row, influence line)`` by mode
    acceleration on the reference samples (each side of an event read from its own piece)."""
    t, q = _modal_reference(shapes, omegas, zetas, masses, train, speed, t_end, marks)
    d, P = np.asarray(train.positions, float), np.asarray(train.loads, float)
    L = _deck_length(marks)
    x = speed * t[:, None] - d[None, :]
    on = (x >= 0.0) & (x <= L)
    f = np.zeros_like(q)
    for k in range(d.size):  # modal forcing of the axles on the deck
        sel = on[:, k]
        f[sel] += shapes(x[sel, k]) * P[k] / masses
    r = q - f / omegas**2
    out = []
    for row, line in outputs:
        y = r @ row + (np.where(on, line(np.clip(x, 0.0, L)), 0.0) * P[None, :]).sum(axis=1)
        out.append((y.max(), y.min()))
    return np.array(out)


def _check(fast, ref, scale):
    """``fast`` never below the sampled reference beyond 1e-7 of ``scale`` (the integration error),
    and above it by at most 2e-5 (the gap of the reference's samples)."""
    assert fast[0] >= ref[0] - 1e-7 * scale and fast[0] <= ref[0] + 2e-5 * scale
    assert fast[1] <= ref[1] + 1e-7 * scale and fast[1] >= ref[1] - 2e-5 * scale


@pytest.mark.slow
@pytest.mark.parametrize("of_resonance", [0.45, 0.7, 1.0])
def test_simple_span_extrema_against_an_independent_reference(of_resonance):
    """Speeds as fractions of the first mode's resonance with the coaches, 18 m n0 (360 km/h)."""
    L, p, m = 20.0, 8.0, 15000.0
    deck = Bridge(L, m, bending_stiffness=EI, damping=0.01, modes=4)
    V = of_resonance * 18.0 * deck.first_frequency
    k = np.arange(1, 5) * np.pi / L
    omegas = k**2 * np.sqrt(EI / m)
    masses = np.full(4, m * L / 2)

    def shapes(x):
        return np.sin(np.multiply.outer(x, k))

    moment_row = EI * k**2 * np.sin(k * p)   # -EI phi''
    shear_row = EI * k**3 * np.cos(k * p)    # d/dx of it

    def m_line(a):  # closed form: M at p of a unit load at a
        return np.where(a <= p, a * (L - p) / L, p * (L - a) / L)

    def v_left(a):  # shear just left of p: -a/L for a load left of the section, (L - a)/L right of it
        return np.where(a < p, -a / L, (L - a) / L)

    def v_right(a):
        return np.where(a <= p, -a / L, (L - a) / L)

    t_end = analysis_duration(deck, COACHES, V)
    ref = _reference(shapes, omegas, np.full(4, 0.01), masses, COACHES, V, t_end, [0.0, p, L],
                     [(moment_row, m_line), (shear_row, v_left), (shear_row, v_right)])
    fast = passage_extrema(deck, COACHES, V, [p])
    scale = ref[0, 0] - ref[0, 1]
    _check((fast.moment[0, 0], fast.moment[1, 0]), ref[0], scale)
    v_ref = max(np.abs(ref[1]).max(), np.abs(ref[2]).max())
    v_fast = np.abs(fast.shear).max()
    assert v_ref - 1e-7 * v_ref <= v_fast <= v_ref * (1 + 2e-5)


@pytest.mark.slow
@pytest.mark.parametrize("of_resonance", [0.5, 1.0])
def test_two_span_extrema_against_an_independent_reference(of_resonance):
    """Midspan and support moments and shears of a two-span deck, below and at resonance."""
    deck = ContinuousBeam([20.0, 20.0], 15000.0, EI, damping=0.02, modes=4)
    inf = BeamInfluence([20.0, 20.0], EI)
    V = of_resonance * 18.0 * deck.first_frequency
    pts = [10.0, 20.0]
    h = 1e-5
    outputs = []
    for p in pts:
        curv = deck.shape_curvatures(np.array([p - 1e-9]))[0]
        outputs.append((-EI * curv, inf.line(p, "moment")))
    # shear at 10 m (left side) and both sides of the support at 20 m: d/dx of -EI phi''
    for p, side in ((10.0, -1), (20.0, -1), (20.0, 1)):  # one-sided difference on the side read
        c = deck.shape_curvatures(np.array([p + side * 3 * h, p + side * h]))
        outputs.append((-EI * (c[0] - c[1]) / (side * 2 * h), inf.line(p, "shear", side)))
    t_end = analysis_duration(deck, COACHES, V)
    ref = _reference(deck.shapes, np.asarray(deck.omegas), np.asarray(deck.dampings),
                     np.asarray(deck.modal_masses), COACHES, V, t_end, [0.0, 10.0, 20.0, 40.0], outputs)
    fast = passage_extrema(deck, COACHES, V, pts)
    for j in range(2):
        scale = ref[j, 0] - ref[j, 1]
        _check((fast.moment[0, j], fast.moment[1, j]), ref[j], scale)
    v10 = np.abs(ref[2]).max()
    v20 = max(np.abs(ref[3]).max(), np.abs(ref[4]).max())
    # the finite-difference shear rows of the reference: 1e-6 of the modal part
    for v_ref, j in ((v10, 0), (v20, 1)):
        assert v_ref * (1 - 1e-6) <= np.abs(fast.shear[:, j]).max() <= v_ref * (1 + 3e-5)


def test_extrema_do_not_depend_on_the_grid():
    """The located extrema are values of the exact solution: a coarser or finer first-pass grid and
    fewer or more samples where refined give the same numbers to rounding."""
    deck = Bridge(25.0, 22000.0, frequency=6.0, damping=0.01, modes=3)
    plan = ExtremaPlan.of(deck, [12.5, 6.25])
    speeds = np.array([200.0, 270.0, 360.0]) / 3.6
    base = [e.moment for e in plan.sweep(COACHES, speeds)]
    for spp, coarse in ((4, 3.0), (16, 24.0)):
        other = plan.sweep(COACHES, speeds, spp, coarse)
        for a, b in zip(base, other):
            np.testing.assert_allclose(b.moment, a, rtol=1e-10, atol=0.0)


def test_interaction_histories_are_sampled_at_their_step():
    """Contact forces are known at the passage's steps only (first-order hold between them), so the
    load effects of an interaction model are sampled there: given the constant loads that way, the
    largest midspan moment is below the exact extremum by at most the static moment missed between
    two samples, ``sum_on P |dI_M/dx| V dt`` (first order in the step: the peaks of the static part
    come when an axle stands on the reading point, in general between samples), and approaches it
    as the step falls."""
    L = 20.0
    deck = Bridge(L, 15000.0, bending_stiffness=EI, damping=0.01, modes=3)
    V = 250 / 3.6
    exact = passage_extrema(deck, COACHES, V, [L / 2]).moment[0, 0]
    t_end = analysis_duration(deck, COACHES, V)
    on = max(np.sum((x - COACHES.positions >= 0) & (x - COACHES.positions <= L)) for x in np.arange(0, 200, 0.1))
    errs = []
    for n in (1000, 4000, 16000):
        t = np.linspace(0.0, t_end, n + 1)
        F = np.broadcast_to(COACHES.loads, (t.size, COACHES.positions.size))
        err = exact - load_effects(deck, COACHES, V, t, [L / 2], contact_forces=F).moment.max()
        assert -1e-6 * exact <= err <= on * 170e3 * 0.5 * V * (t[1] - t[0])
        errs.append(err)
    assert errs[2] < errs[0] and errs[2] < 2e-4 * exact
