"""Two trains: every row an exact maximum, whatever the directions, speeds and tracks.

References, apart from the solver:
* the closed form of the sine modes written in the tests (``_two_trains_closed_form``), scanned
  over the window and sampled 20 000 times per period of the fastest component around every
  scan sample near the largest (at most 1.2e-8 of a component low);
* the one-train solver's own exact maxima, where both trains share one load path (same speed,
  same direction: the axles of both as one train), on a continuous deck and on elastic supports;
* the grid's own samples, which the local solution must reproduce between its two ends;
* on a continuous deck, a DOP853 integration of the modal equations written in the tests.
The rows must agree with the references within 2e-7 (the one-train tolerance of the general
path, docs/benchmarks.md); the sampled rows of before (100 per period) could be 4.9e-4 low.
"""

import math

import numpy as np
import pytest
from _two_trains_closed_form import closed_form_history, closed_form_maxima

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import moving_loads
from trainbridge.solvers import two_trains as tt
from trainbridge.solvers.shapes import output_matrix
from trainbridge.solvers.two_trains_peaks import local_solution
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck, twist_matrix
from trainbridge.trains.axles import AxleTrain
from trainbridge.trains.library import axle_train

TOL = 2e-7
KEYS = ("max_displacement", "max_acceleration", "max_twist")


def span(damping=0.01, modes=3):
    return Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=damping, modes=modes)


def torsion_line(e=2.2):
    return TorsionalDeck(span(0.02), 1.46e10, 112500.0, 2, torsion_damping=0.02).on_line(e)


class NoSines:
    """The same structure without its sine fast path (the general path of any shapes)."""

    def __init__(self, s):
        self._s = s

    def __getattr__(self, name):
        return getattr(self._s, name)

    sine_modes = None
    sine_span = None


@pytest.mark.parametrize("make, second, kmh", [
    (span, ("hslm-a4", 0.0, "opposite", 10.0, None), 300.0),
    (span, ("hslm-a2", 0.0, "same", -40.0, 250.0), 330.0),  # other speeds: no shared load path
    (torsion_line, ("hslm-a5", -2.2, "opposite", 12.0, 280.0), 300.0),
    (torsion_line, ("hslm-a1", 2.2, "same", 30.0, None), 260.0),  # the exact path on one line
], ids=["crossing", "other-speeds", "torsion-crossing", "torsion-same-line"])
def test_rows_are_the_exact_maxima_of_the_closed_form(make, second, kmh):
    structure = make()
    first = axle_train("hslm-a3")
    name, e, direction, offset, v2 = second
    sec = tt.SecondTrain(axle_train(name), e, direction, offset, None if v2 is None else v2 / 3.6)
    opts = AnalysisOptions(positions=(0.3, 0.5), output_eccentricity=-2.2 if e else None)
    row = tt.sweep_rows(structure, first, sec, [kmh / 3.6], opts)[0]
    tw = twist_matrix(structure)
    ref = closed_form_maxima(structure, first, sec, kmh / 3.6, output_matrix(structure, opts),
                             tw if tw.shape[0] else None)
    for k, (value, where) in zip(KEYS, ref):
        assert row[k] == pytest.approx(value, rel=TOL), k
    assert row["max_acceleration_position"] == opts.positions[ref[1][1]]
    assert ("max_twist" in row) == bool(tw.shape[0])


def test_general_path_rows_against_the_closed_form():
    """The same crossing through the path of any shapes (per-mode propagation, no sine formula)."""
    b = span(damping=0.0)  # undamped: the velocity between samples needs no damping
    first, sec = axle_train("hslm-a6"), tt.SecondTrain(axle_train("hslm-a8"), 0.0, "opposite", -5.0)
    V = 280 / 3.6
    opts = AnalysisOptions(positions=(0.25, 0.5))
    m = tt.maxima(tt.history(NoSines(b), first, sec, V), opts)
    ref = closed_form_maxima(b, first, sec, V, output_matrix(b, opts))
    for k, (value, _) in zip(KEYS, ref):
        assert m[k] == pytest.approx(value, rel=TOL), k


def test_the_exact_solution_between_samples():
    """q and q'' at any instant against the closed form; the local solution over two steps (its
    velocity from the far end) gives back the grid's middle sample."""
    line = torsion_line()
    first, sec = axle_train("hslm-a2"), tt.SecondTrain(axle_train("hslm-a7"), -2.2, "opposite", 3.0, 70.0)
    V = 240 / 3.6
    h = tt.history(line, first, sec, V, samples_per_period=12)
    t = np.sort(np.random.default_rng(3).uniform(0.0, h.time[-1], 1500))
    q, qdd, _ = closed_form_history(line, first, sec, V, t)
    assert np.abs(h.exact(t) - q).max() <= 1e-9 * np.abs(q).max()
    assert np.abs(h.exact(t, 2) - qdd).max() <= 1e-9 * np.abs(qdd).max()
    j = np.arange(1, h.time.size - 1, 5)
    sol = local_solution(h.time, h.q, np.stack([j - 1, j + 1], axis=1), h.forcing, h.events(),
                         line.omegas, line.dampings, 2 * math.pi * h.rate)
    mid = np.stack([sol.at(h.time[k:k + 1])[0] for k in j])  # brackets overlap: one at a time
    assert np.abs(mid - h.q[j]).max() <= 1e-9 * np.abs(h.q).max()


@pytest.mark.parametrize("make", [
    lambda: ContinuousBeam(spans=(12.0, 15.0), mass_per_length=15000.0, bending_stiffness=1.0e10,
                           damping=0.02, modes=3),
    lambda: ContinuousBeam(spans=(25.0,), mass_per_length=15000.0, bending_stiffness=3.0e10,
                           supports=(1e9, 3e9), damping=0.01, modes=3),
], ids=["two-spans", "elastic-supports"])
def test_summed_histories_against_the_one_train_solver(make):
    """Same speed and direction: the one-train solver on the axles of both trains (its own exact
    maxima) and the summed histories with their exact peaks agree, interior supports and springs
    at the ends included (an axle entering a spring support makes the forcing jump)."""
    structure = make()
    first = axle_train("hslm-a1")
    sec = tt.SecondTrain(axle_train("hslm-a4"), 0.0, offset=20.0)
    opts = AnalysisOptions(positions=(0.25, 0.5))
    V = 300 / 3.6
    one = moving_loads.sweep_rows(structure, tt.one_load_path(structure, first, sec), [V], opts)[0]
    for spp in (10, 100):  # the grid's density changes nothing
        m = tt.maxima(tt.history(structure, first, sec, V, spp), opts)
        for k in ("max_displacement", "max_acceleration"):
            assert m[k] == pytest.approx(one[k], rel=TOL), (spp, k)
        assert m["max_acceleration_position"] == one["max_acceleration_position"]


def test_exact_path_rows_are_the_one_train_rows():
    b = span()
    first = axle_train("hslm-a1")
    second = tt.SecondTrain(axle_train("hslm-a4"), eccentricity=0.0, offset=10.0)
    v = np.array([250.0, 300.0]) / 3.6
    merged = tt.one_load_path(b, first, second)
    assert merged.positions.size == first.positions.size + second.train.positions.size
    assert tt.sweep_rows(b, first, second, v) == moving_loads.sweep_rows(b, merged, v)
    assert [r["train"] for r in tt.sweep_rows(b, first, second, v)] == ["hslm-a1 + hslm-a4"] * 2


def test_the_same_train_twice_is_twice_the_train():
    """Linearity: the same train on both tracks at offset 0 is one train with doubled loads."""
    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01, modes=3)
    train = axle_train("hslm-a6")
    v = np.array([250.0, 300.0]) / 3.6
    rows = tt.sweep_rows(b, train, tt.SecondTrain(train, eccentricity=0.0), v)
    one = moving_loads.sweep_rows(b, train, v)
    for r, o in zip(rows, one):
        assert r["max_acceleration"] == pytest.approx(2.0 * o["max_acceleration"], rel=1e-12)
        assert r["max_displacement"] == pytest.approx(2.0 * o["max_displacement"], rel=1e-12)


def test_a_peak_between_two_samples_is_found():
    """One axle on one undamped mode, 8 samples per period: the largest sample is more than 1e-3
    below the closed form's maximum (sampled every 3.5 us), the row is not."""
    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.0, modes=1)
    axle = AxleTrain("one", np.array([0.0]), np.array([1.0e5]))
    V = 20.0
    h = tt.history(b, axle, None, V, samples_per_period=8)
    exact = tt.maxima(h, AnalysisOptions())
    t = np.linspace(0.0, h.time[-1], 400001)
    q, qdd, _ = closed_form_history(b, axle, None, V, t)
    phi = b.shapes(np.array([10.0]))[0]
    assert exact["max_displacement"] == pytest.approx(np.abs(q @ phi).max(), rel=1e-9)
    assert exact["max_acceleration"] == pytest.approx(np.abs(qdd @ phi).max(), rel=1e-9)
    sampled = np.abs(h.q @ phi).max()
    assert sampled < exact["max_displacement"] * (1.0 - 1e-3)  # the grid alone is far off


def test_the_estimate_of_the_exact_path_is_one_trains_sweep():
    from trainbridge.solvers.cost import moving_loads as ml_cost

    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01, modes=3)
    first = axle_train("hslm-a1")
    second = tt.SecondTrain(axle_train("hslm-a4"), eccentricity=0.0, offset=10.0)
    merged = tt.one_load_path(b, first, second)
    v = np.array([250.0, 300.0]) / 3.6
    c = tt.cost(b, first, second, v, AnalysisOptions())
    assert c.steps == ml_cost(b, merged, v, AnalysisOptions(), False).steps


def _integrated_maxima(beam, trains, rows, t_end, f_hi):
    """Maxima of ``|rows q|`` and ``|rows q''|`` from a DOP853 integration of the modal equations
    written here (the beam's shapes, frequencies and masses; each axle ``(d, P)`` of a train
    ``(axles, V, t0, forward)`` at ``u = V (t - t0) - d`` from its entry), restarted at every
    support crossing; its dense output read at 200 samples per period, then at 40 000 around
    every sample within 1e-3 of the largest, and at every restart."""
    from scipy.integrate import solve_ivp

    L = float(beam.length)
    om, ze, mm = (np.asarray(a, float) for a in (beam.omegas, beam.dampings, beam.modal_masses))
    n = om.size
    sup = np.unique(np.concatenate([[0.0, L], np.asarray(beam.support_positions, float)]))

    def force(t):
        t = np.atleast_1d(t)
        f = np.zeros((t.size, n))
        for (d, p), V, t0, fwd in trains:
            u = V * (t[:, None] - t0) - d[None, :]
            on = (u >= 0.0) & (u <= L)
            x = np.where(on, u if fwd else L - u, 0.0)
            f += np.einsum("tk,tkm->tm", on * p[None, :], beam.shapes(x))
        return f / mm

    def rhs(t, y):
        return np.concatenate([y[n:], force(t)[0] - 2 * ze * om * y[n:] - om**2 * y[:n]])

    cuts = [t0 + (d[:, None] + (sup if fwd else L - sup)[None, :]).ravel() / V
            for (d, _), V, t0, fwd in trains]
    cuts = np.unique(np.concatenate(cuts + [np.array([0.0, t_end])]))
    cuts = cuts[(cuts >= 0.0) & (cuts <= t_end)]
    y = np.zeros(2 * n)
    pieces = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-11, atol=1e-16, dense_output=True)
        pieces.append((a, b, sol.sol))
        y = sol.y[:, -1]

    def outputs(t):
        q = np.zeros((t.size, n))
        qd = np.zeros_like(q)
        for a, b, s in pieces:
            sel = (t >= a) & (t <= b)
            if sel.any():
                ys = s(t[sel])
                q[sel], qd[sel] = ys[:n].T, ys[n:].T
        qdd = force(t) - 2 * ze * om * qd - om**2 * q
        return np.abs(q @ rows.T).max(axis=1), np.abs(qdd @ rows.T).max(axis=1)

    t = np.linspace(0.0, t_end, int(t_end * f_hi * 200) + 1)
    h = t[1]
    top = []
    for k, y in enumerate(outputs(t)):
        near = t[y >= (1.0 - 1e-3) * y.max()]
        tf = np.unique(np.concatenate([np.linspace(max(c - h, 0.0), min(c + h, t_end), 401) for c in near]
                                      + [cuts[1:-1]]))
        top.append(max(float(y.max()), float(outputs(tf)[k].max())))
    return top


def test_crossing_on_a_continuous_deck_against_an_independent_integration():
    """Opposite directions, other speeds, interior support: the path of any shapes against DOP853."""
    beam = ContinuousBeam(spans=(12.0, 15.0), mass_per_length=15000.0, bending_stiffness=1.0e10,
                          damping=0.01, modes=2)
    a = AxleTrain("four", np.arange(4) * 18.7, np.full(4, 170e3))
    b = AxleTrain("three", np.arange(3) * 15.0, np.full(3, 150e3))
    V, V2, off = 200 / 3.6, 160 / 3.6, 6.0
    opts = AnalysisOptions(positions=(0.3, 0.6))
    row = tt.sweep_rows(beam, a, tt.SecondTrain(b, 0.0, "opposite", off, V2), [V], opts)[0]
    L = beam.length
    t_end = max((a.positions[-1] + L) / V, (off + b.positions[-1] + L) / V2) + 2.0 / beam.first_frequency
    f_hi = max(float(beam.frequencies.max()), V / 12.0)  # the modes or the forcing of the short span
    ref = _integrated_maxima(beam, [((a.positions, a.loads), V, 0.0, True),
                                    ((b.positions, b.loads), V2, off / V2, False)],
                             output_matrix(beam, opts), t_end, f_hi)
    assert row["max_displacement"] == pytest.approx(ref[0], rel=TOL)
    assert row["max_acceleration"] == pytest.approx(ref[1], rel=TOL)
