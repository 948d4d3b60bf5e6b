"""Two trains on the two tracks at once (travelling loads, superposition): against the sum of
single-train histories computed independently here (the symmetry of the span replaces the
mirrored view), against a DOP853 integration of the modal equations written here (shapes,
frequencies and modal masses from the formulas), the symmetries of crossing trains, the
convergence of the sampled maxima, and the case file's `[train.second]`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from _cli import run_trainbridge
from _two_trains_closed_form import closed_form_history
from scipy.integrate import solve_ivp

from trainbridge import Bridge
from trainbridge.analysis import two_tracks as tt
from trainbridge.errors import InputError
from trainbridge.io.case import parse_case
from trainbridge.options import AnalysisOptions
from trainbridge.solvers.moving_loads import response
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck
from trainbridge.trains.axles import AxleTrain
from trainbridge.trains.library import axle_train

L, MASS, N0 = 25.0, 22000.0, 6.0
GJ, IP = 1.46e10, 112500.0
S = 1.435
E = 2.2


def short_train(name="four", n=4, spacing=18.7, load=170e3):
    return AxleTrain(name, np.arange(n) * spacing, np.full(n, load))


def deck(modes=3, tmodes=3, damping=0.02):
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=damping, modes=modes)
    return TorsionalDeck(b, GJ, IP, tmodes, torsion_damping=damping)


# -- superposition against independent single-train histories ---------------------------------

def test_bridge_crossing_equals_sum_of_single_trains_mirrored_by_symmetry():
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=3)
    t1, t2 = axle_train("hslm-a1"), axle_train("hslm-a4")
    V, off = 250 / 3.6, 10.0
    sec = tt.SecondTrain(t2, -E, "opposite", off)
    h = tt.history(b, t1, sec, V, samples_per_period=20)
    cq, cqdd, _ = closed_form_history(b, t1, sec, V, h.time)
    for x in (0.3 * L, 0.5 * L):
        w1, a1 = response(b, t1, V, h.time, x)
        w2, a2 = response(b, t2, V, h.time - off / V, L - x)  # the span is symmetric
        # the closed form to rounding, the package to its forcing error
        for q, qdd, tol_w, tol_a in ((cq, cqdd, 1e-12, 1e-12), (h.q, h.qddot, 1e-6, 1e-5)):
            w = q @ b.shapes(np.array([x]))[0]
            a = qdd @ b.shapes(np.array([x]))[0]
            assert np.abs(w - w1 - w2).max() <= tol_w * np.abs(w).max()
            assert np.abs(a - a1 - a2).max() <= tol_a * np.abs(a).max()


def test_continuous_symmetric_deck_general_path_against_single_trains():
    """Two equal spans (a symmetric deck): the opposite train at x is the forward one at L - x."""
    beam = ContinuousBeam(spans=(20.0, 20.0), mass_per_length=MASS, bending_stiffness=2.0e10,
                          damping=0.02, modes=2)
    tr = short_train()
    V = 200 / 3.6
    h = tt.history(beam, tr, tt.SecondTrain(tr, 0.0, "opposite", 0.0), V, samples_per_period=10)
    t_end = h.time[-1]
    n = h.time.size - 1
    assert np.allclose(h.time, np.linspace(0.0, t_end, n + 1))
    for x in (13.0, 20.0 - 3.0):
        phi = beam.shapes(np.array([x]))[0]
        w1, a1 = response(beam, tr, V, h.time, x)
        w2, a2 = response(beam, tr, V, h.time, beam.length - x)
        assert np.abs(h.q @ phi - w1 - w2).max() <= 1e-6 * np.abs(w1 + w2).max()
        assert np.abs(h.qddot @ phi - a1 - a2).max() <= 1e-5 * np.abs(a1 + a2).max()


def test_general_path_equals_closed_form_on_sines():
    """The per-mode exact propagation (mirrored for the opposite train) against the closed form."""
    d = deck(modes=2, tmodes=2)
    line = d.on_line(E)

    class NoSines:  # the same deck without its sine fast path
        def __init__(self, s):
            self._s = s

        def __getattr__(self, name):
            return getattr(self._s, name)

        sine_modes = None

    tr = short_train()
    sec = tt.SecondTrain(short_train("three", 3), -E, "opposite", 7.0, 180 / 3.6)
    V = 220 / 3.6
    k = tt.history(line, tr, sec, V, samples_per_period=10)  # the package: per-mode propagation
    g = tt.history(NoSines(line), tr, sec, V, samples_per_period=10)
    hq, hqdd, _ = closed_form_history(line, tr, sec, V, k.time)
    assert np.abs(k.q - hq).max() <= 1e-7 * np.abs(hq).max()
    assert np.abs(g.q - hq).max() <= 1e-7 * np.abs(hq).max()
    assert np.abs(g.qddot - hqdd).max() <= 1e-6 * np.abs(hqdd).max()


# -- an independent modal integration (DOP853) ------------------------------------------------

def _dop853(t_grid, trains, modes, tmodes, damping):
    """Modal equations of the deck written here: bending sin(i pi x/L) with omega_i = i^2 omega_1,
    mass m L / 2; torsion sin(j pi x/L) with omega_j = j pi/L sqrt(GJ/Ip), mass Ip L / 2; a load
    P at eccentricity e adds P phi_i and P e theta_j. trains: (positions, loads, V, t0, e, forward)."""
    i = np.arange(1, modes + 1)
    j = np.arange(1, tmodes + 1)
    om = np.concatenate([i**2 * 2 * math.pi * N0, j * math.pi / L * math.sqrt(GJ / IP)])
    mm = np.concatenate([np.full(modes, MASS * L / 2), np.full(tmodes, IP * L / 2)])
    nn = np.concatenate([i, j])
    n = om.size

    def force(t):
        f = np.zeros(n)
        for d, p, V, t0, e, fwd in trains:
            u = V * (t - t0) - d
            on = (u >= 0.0) & (u <= L)
            x = u[on] if fwd else L - u[on]
            s = np.sin(np.outer(x, nn) * math.pi / L)
            amp = np.concatenate([np.ones(modes), np.full(tmodes, e)])
            f += (p[on] @ s) * amp
        return f / mm

    def rhs(t, y):
        q, v = y[:n], y[n:]
        return np.concatenate([v, force(t) - 2 * damping * om * v - om**2 * q])

    # split at every axle event (the forcing has kinks there)
    ev = sorted({float(t0 + (d + xs) / V) for dd, _, V, t0, _, _ in trains for d in dd for xs in (0.0, L)})
    ev = [e for e in ev if 0.0 < e < t_grid[-1]]
    edges = [0.0] + ev + [float(t_grid[-1])]
    y = np.zeros(2 * n)
    Q = np.zeros((t_grid.size, n))
    A = np.zeros((t_grid.size, n))
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (t_grid >= a) & (t_grid <= b)
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-11, atol=1e-15, dense_output=True)
        if sel.any():
            ys = sol.sol(t_grid[sel])
            Q[sel] = ys[:n].T
            A[sel] = np.array([rhs(t, yy)[n:] for t, yy in zip(t_grid[sel], ys.T)])
        y = sol.y[:, -1]
    return Q, A


def test_crossing_trains_against_independent_modal_integration():
    zeta = 0.02
    d = deck(modes=2, tmodes=2, damping=zeta)
    line = d.on_line(E)
    t1 = short_train()
    t2 = short_train("two", 2, 15.0, 150e3)
    V, V2, off = 200 / 3.6, 160 / 3.6, 6.0
    h = tt.history(line, t1, tt.SecondTrain(t2, -1.8, "opposite", off, V2), V, samples_per_period=8)
    t = h.time[::7]
    Q, A = _dop853(t, [(t1.positions, t1.loads, V, 0.0, E, True),
                       (t2.positions, t2.loads, V2, off / V2, -1.8, False)], 2, 2, zeta)
    assert np.abs(h.q[::7] - Q).max() <= 1e-6 * np.abs(Q).max()
    # the deflection on the other track (y = -E) and the twist field at one instant
    y_other = line.line_shapes(np.array([0.4 * L]), -E)[0]
    w_ref = Q @ y_other
    assert np.abs(h.q[::7] @ y_other - w_ref).max() <= 1e-6 * np.abs(w_ref).max()
    a_ref = A @ y_other
    assert np.abs(h.qddot[::7] @ y_other - a_ref).max() <= 1e-5 * np.abs(a_ref).max()


# -- symmetries of crossing trains ----------------------------------------------------------------

def test_crossing_identical_trains_opposite_eccentricities_are_antisymmetric_in_torsion():
    """Identical trains, opposite directions, eccentricities +e and -e, meeting at midspan: the
    bending field is symmetric about midspan and the rotation antisymmetric, so the even bending
    modes and the odd torsion modes stay at rest; the odd bending modes carry twice one train's."""
    d = deck(modes=3, tmodes=3)
    line = d.on_line(E)
    tr = short_train()
    V = 230 / 3.6
    h = tt.history(line, tr, tt.SecondTrain(tr, -E, "opposite", 0.0), V, samples_per_period=10)
    one = h.parts[0][0]
    scale = np.abs(h.q).max(axis=0)
    assert np.abs(h.q[:, [1, 3, 5]]).max() <= 1e-12 * np.abs(one).max()  # bending 2, torsion 1, 3
    assert np.allclose(h.q[:, [0, 2]], 2 * one[:, [0, 2]], rtol=0, atol=1e-12 * scale.max())
    assert np.allclose(h.q[:, 4], 2 * one[:, 4], rtol=0, atol=1e-12 * scale.max())
    # the deflection on line +e at x equals the one on line -e at L - x
    x = np.array([0.3 * L])
    wp = h.q @ line.line_shapes(x, E)[0]
    wm = h.q @ line.line_shapes(L - x, -E)[0]
    assert np.allclose(wp, wm, rtol=0, atol=1e-12 * np.abs(wp).max())


def test_two_identical_trains_together_are_twice_one():
    """Same track line, same direction, no offset: exactly one train with twice the loads."""
    d = deck(modes=2, tmodes=2)
    line = d.on_line(E)
    tr = axle_train("hslm-a2")
    V = 280 / 3.6
    opts = AnalysisOptions(position=0.4)
    both = tt.maxima(tt.history(line, tr, tt.SecondTrain(tr, E, "same", 0.0), V, 20), opts)
    one = tt.maxima(tt.history(line, tr, None, V, 20), opts)
    for k in ("max_displacement", "max_acceleration", "max_twist"):
        assert both[k] == pytest.approx(2 * one[k], rel=1e-12)
    assert one["max_twist"] > 0.0


def test_swapping_the_tracks_mirrors_the_output_line():
    """Train A on +e and B on -e read on line y equals A on -e and B on +e read on -y."""
    d = deck(modes=2, tmodes=2)
    a, b = short_train(), short_train("two", 2, 15.0, 150e3)
    V = 210 / 3.6
    h1 = tt.history(d.on_line(E), a, tt.SecondTrain(b, -E, "opposite", 4.0), V, 10)
    h2 = tt.history(d.on_line(-E), a, tt.SecondTrain(b, E, "opposite", 4.0), V, 10)
    for y in (E, 0.0, -1.0):
        m1 = tt.maxima(h1, AnalysisOptions(position=0.45, output_eccentricity=y))
        m2 = tt.maxima(h2, AnalysisOptions(position=0.45, output_eccentricity=-y))
        for k in m1:
            assert m1[k] == pytest.approx(m2[k], rel=1e-12)


def test_which_train_is_first_does_not_matter():
    """A first and B `offset` later equals B first and A `-offset` later (same speed, same clock)."""
    d = deck(modes=2, tmodes=2)
    a, b = short_train(), short_train("two", 2, 15.0, 150e3)
    V = 190 / 3.6
    h1 = tt.history(d.on_line(E), a, tt.SecondTrain(b, -1.0, "same", 9.0), V, 10)
    h2 = tt.history(d.on_line(-1.0), b, tt.SecondTrain(a, E, "same", -9.0), V, 10)
    assert np.allclose(h1.time, h2.time, rtol=0, atol=1e-12)
    assert np.abs(h1.q - h2.q).max() <= 1e-9 * np.abs(h1.q).max()


def test_maxima_do_not_depend_on_the_grid():
    """The peaks are located between the samples on the exact solution: 10, 20 and 100 samples per
    period give the same maxima (to 1e-10), where the largest samples alone are 1e-4 or more low
    at 10 for the acceleration."""
    d = deck(modes=3, tmodes=2)
    line = d.on_line(E)
    tr = axle_train("hslm-a3")
    sec = tt.SecondTrain(axle_train("hslm-a5"), -E, "opposite", 12.0)
    V = 300 / 3.6
    opts = AnalysisOptions(output_eccentricity=-E)
    ref = tt.maxima(tt.history(line, tr, sec, V, 100), opts)
    for N in (10, 20):
        h = tt.history(line, tr, sec, V, N)
        m = tt.maxima(h, opts)
        for k in ref:
            assert m[k] == pytest.approx(ref[k], rel=1e-10), (N, k)
    a = np.abs(h.qddot @ line.line_shapes(np.array([0.5 * L]), -E)[0]).max()
    assert a < (1.0 - 1e-4) * ref["max_acceleration"]


# -- the case file and the command -------------------------------------------------------------

def _case(second=None, model="moving-loads", **bridge):
    tb = {"span": L, "mass_per_length": MASS, "frequency": N0, "damping": 0.01, "modes": 2,
          "torsional_stiffness": GJ, "polar_mass_moment": IP, "torsion_modes": 2, "half_width": 6.0}
    tb.update(bridge)
    train = {"name": "hslm-a1", "eccentricity": E, "model": model}
    if second is not None:
        train["second"] = second
    return {"bridge": tb, "train": train, "speeds": {"values": [250.0]}}


def test_case_reads_the_second_train():
    c = parse_case(_case({"name": "hslm-a2", "eccentricity": -E, "direction": "Opposite",
                          "offset": 5.0, "speed_kmh": 180.0}))
    s = c.second
    assert (s.train.name, s.eccentricity, s.direction, s.offset) == ("hslm-a2", -E, "opposite", 5.0)
    assert s.speed == pytest.approx(50.0)


@pytest.mark.parametrize("second, field", [
    ({"name": "hslm-a2", "eccentricity": 7.0}, "train.second.eccentricity"),
    ({"name": "hslm-a2", "eccentricity": "left"}, "train.second.eccentricity"),
    ({"name": "hslm-a2", "direction": "up"}, "train.second.direction"),
    ({"name": "hslm-a2", "offset": float("nan")}, "train.second.offset"),
    ({"name": "hslm-a2", "speed_kmh": -10.0}, "train.second.speed_kmh"),
    ({"name": "hslm-a2", "speed": 100.0}, "train.second.speed"),
    ({"name": ["hslm-a2", "hslm-a3"]}, "train.second.name"),
    ({"name": "no-such-train"}, "train.second.name"),
    ({"eccentricity": -2.0}, "train.second.name"),
    ("hslm-a2", "train.second"),
])
def test_bad_second_train_names_the_field(second, field):
    with pytest.raises(InputError) as exc:
        parse_case(_case(second))
    assert exc.value.field == field


def test_other_models_refused_in_one_line():
    with pytest.raises(InputError) as exc:
        parse_case(_case({"name": "hslm-a2"}, model="der"))
    assert exc.value.field == "train.second"
    assert "travelling loads" in exc.value.reason


def test_cli_run_two_trains(tmp_path):
    case = _case({"name": "hslm-a1", "eccentricity": -E, "direction": "opposite"})
    lines = ["[bridge]"] + [f"{k} = {v!r}" for k, v in case["bridge"].items()]
    lines += ["[train]", 'name = "hslm-a1"', f"eccentricity = {E}",
              "[train.second]", 'name = "hslm-a1"', f"eccentricity = {-E}", 'direction = "opposite"',
              "[speeds]", "values = [250.0]"]
    p = tmp_path / "two.toml"
    p.write_text("\n".join(lines) + "\n")
    r = run_trainbridge("run", p, "--json")
    assert r.returncode == 0, r.stderr
    row = json.loads(r.stdout)["results"][0]
    assert row["train"] == "hslm-a1 + hslm-a1 (opposite)"
    # the same trains at +e and -e crossing at midspan: torsion mode 1 stays at rest and mode 2
    # carries twice one train's (see the antisymmetry test), so the largest twist over 3 m is
    # 2 max|q2| s |sin(2 pi (x + 1.5)/L) - sin(2 pi (x - 1.5)/L)| at its largest, x = L/2:
    # 2 max|q2| * 2 s sin(3 pi / L), with q2 of one train from the modal integration written here
    tr = axle_train("hslm-a1")
    V = 250 / 3.6
    t = np.linspace(0.0, (tr.positions[-1] + L) / V + 2 / N0, 6001)
    Q, _ = _dop853(t, [(tr.positions, tr.loads, V, 0.0, E, True)], 2, 2, 0.01)
    ref = 2 * np.abs(Q[:, 3]).max() * 2 * 1.435 * math.sin(3 * math.pi / L)
    assert row["max_twist"] == pytest.approx(ref, rel=2e-3)
    assert row["max_displacement"] > 0.0
    p.write_text("\n".join(lines).replace('"opposite"', '"backwards"') + "\n")
    r = run_trainbridge("run", p)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "train.second.direction" in r.stderr
