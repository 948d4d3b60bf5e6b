"""Bending moments and shear forces: static influence lines against closed forms, the
mode-acceleration method against the plain modal sum with many modes and against an FE
beam integrated in time here (Newmark, all its modes)."""

import numpy as np
import pytest
import scipy.linalg
from _fe_beam import FEBeam

from trainbridge.bridge import Bridge
from trainbridge.solvers.forces import load_effects, static_crawl
from trainbridge.structures.continuous import ContinuousBeam
from trainbridge.structures.influence import BeamInfluence
from trainbridge.trains.axles import AxleTrain

EI = 3.0e10


# -- static: closed forms -----------------------------------------------------------
@pytest.mark.parametrize("L", [10.0, 25.0])
def test_simple_span_midspan_moment_is_PL_over_4(L):
    inf = BeamInfluence([L], EI)
    assert inf.moment(L / 2, L / 2) == pytest.approx(L / 4, rel=1e-12)
    a = 0.3 * L  # M(x) under a load at a: P a (L - x) / L right of it
    assert inf.moment(0.7 * L, a) == pytest.approx(a * 0.3 * L / L, rel=1e-12)
    assert inf.shear(0.5 * L, a) == pytest.approx(-a / L, rel=1e-12)  # right of the load: -P a / L
    assert inf.shear(0.2 * L, a) == pytest.approx((L - a) / L, rel=1e-12)  # left of it: +P b / L
    assert inf.deflection(L / 2, L / 2) == pytest.approx(L**3 / (48 * EI), rel=1e-12)
    # the static crawl of one axle peaks at P L / 4
    crawl = static_crawl(Bridge(L, 10000.0, bending_stiffness=EI, modes=1), AxleTrain("p", [0.0], [1e5]), [L / 2])
    assert crawl.max_bending_moment == pytest.approx(1e5 * L / 4, rel=1e-12)


@pytest.mark.parametrize("k", [None, 5e8, 5e7])
def test_two_span_support_moment_by_three_moment_equation(k):
    """Equal spans L, a unit load at a in span 1; middle support rigid or a spring k.

    Rigid (three-moment equation): M_B = -a (L^2 - a^2) / (4 L^2). With a spring: the
    middle reaction R from compatibility of the 2L simple beam, w_P(L) = R (L^3/(6 EI) + 1/k),
    w_P(L) = a (3 L^2 - a^2) / (12 EI); then M_B = a/2 - R L/2."""
    L, a = 20.0, 7.0
    inf = BeamInfluence([L, L], EI, ["pinned", "pinned" if k is None else k, "pinned"])
    wp = a * (3 * L**2 - a**2) / (12 * EI)
    R = wp / (L**3 / (6 * EI) + (0.0 if k is None else 1.0 / k))
    expected = a / 2 - R * L / 2
    if k is None:
        assert expected == pytest.approx(-a * (L**2 - a**2) / (4 * L**2), rel=1e-12)
    assert inf.moment(L, a) == pytest.approx(expected, rel=1e-10)
    # shear just left and right of the middle support: V_left = (M_B - M(a-side)) from statics
    RA = (1.0 * (L - a) + expected) / L  # moments about B of the left span
    assert inf.shear(L, a, side=-1) == pytest.approx(RA - 1.0, rel=1e-10)


def test_fixed_end_moment():
    L, a = 12.0, 4.0
    inf = BeamInfluence([L], EI, ["fixed", "fixed"])
    b = L - a
    assert inf.moment(0.0, a, side=1) == pytest.approx(-a * b**2 / L**2, rel=1e-10)


# -- dynamic: mode acceleration --------------------------------------------------------
def _single_axle_history(bridge, method, modes, speed=50.0, point=None):
    train = AxleTrain("p", [0.0, 3.0], [2e5, 2e5])
    t = np.linspace(0.0, (bridge.length + 3.0) / speed, 3001)
    x = bridge.length / 2 if point is None else point
    eff = load_effects(bridge, train, speed, t, [x], method=method, modes=modes)
    return t, speed * t[:, None] - train.positions[None, :], eff.moment[:, 0]


def test_mode_acceleration_with_3_modes_matches_modal_sum_with_100_away_from_loads():
    b = Bridge(20.0, 12000.0, bending_stiffness=EI, damping=0.02, modes=100)
    _, x, m3 = _single_axle_history(b, "mode-acceleration", 3)
    _, _, m100 = _single_axle_history(b, "modal", 100)
    _, _, plain3 = _single_axle_history(b, "modal", 3)
    _, _, ma100 = _single_axle_history(b, "mode-acceleration", 100)
    peak = np.abs(m100).max()
    away = np.all(np.abs(x - 10.0) > 1.0, axis=1)
    assert np.abs(m3 - m100)[away].max() < 0.01 * peak
    # under the loads the plain sum converges slowly: with 3 modes it is off by several %,
    # the mode-acceleration result with 3 modes is not
    assert np.abs(plain3 - ma100).max() > 0.02 * peak
    assert np.abs(m3 - ma100).max() < 0.005 * peak
    assert np.abs(m100 - ma100).max() < 0.01 * peak  # both converge to the same history


def _fe_newmark_moment(spans, m, EIv, damping, train, speed, x_read, t, elements=40):
    """Moment at node ``x_read`` of an FE beam under travelling loads: Newmark average
    acceleration on all DOFs, modal damping on every FE mode, moment from the Hermite
    curvatures of the two elements at the node (averaged)."""
    beam = FEBeam(spans, m, EIv, None, elements)
    K, M = beam.K, beam.M
    w2, Phi = scipy.linalg.eigh(K, M)
    C = M @ Phi @ np.diag(2 * damping * np.sqrt(w2)) @ Phi.T @ M
    eye = np.eye(beam.ndof)
    P = np.asarray(train.loads, float)

    def force(tt):
        xk = speed * tt - np.asarray(train.positions)
        on = (xk >= 0) & (xk <= beam.length)
        if not on.any():
            return np.zeros(beam.free.size)
        return (beam.interpolate(eye, xk[on]).T @ P[on])[beam.free]

    dt = t[1] - t[0]
    Keff = K + 2 / dt * C + 4 / dt**2 * M
    lu = scipy.linalg.lu_factor(Keff)
    u = np.zeros(beam.free.size)
    v = np.zeros_like(u)
    a = np.zeros_like(u)
    j = int(np.argmin(np.abs(beam.nodes - x_read)))
    h = beam.nodes[j] - beam.nodes[j - 1]
    out = []
    full = np.zeros(beam.ndof)
    for tt in t:
        if tt > 0:
            rhs = force(tt) + M @ (4 / dt**2 * u + 4 / dt * v + a) + C @ (2 / dt * u + v)
            un = scipy.linalg.lu_solve(lu, rhs)
            vn = 2 / dt * (un - u) - v
            a = 4 / dt**2 * (un - u) - 4 / dt * v - a
            u, v = un, vn
        full[beam.free] = u
        left = full[2 * (j - 1): 2 * j + 2]  # element ending at node j, curvature at xi = 1
        right = full[2 * j: 2 * j + 4]  # element starting at node j, curvature at xi = 0
        k_left = (6 * left[0] + 2 * h * left[1] - 6 * left[2] + 4 * h * left[3]) / h**2
        k_right = (-6 * right[0] - 4 * h * right[1] + 6 * right[2] - 2 * h * right[3]) / h**2
        out.append(-EIv * 0.5 * (k_left + k_right))
    return np.array(out)


def test_mode_acceleration_matches_an_fe_beam_at_the_middle_support():
    spans, m, zeta, speed = [20.0, 20.0], 12000.0, 0.02, 200 / 3.6
    train = AxleTrain("t", [0.0, 3.0, 17.0, 20.0], [1.7e5] * 4)
    deck = ContinuousBeam(spans, m, EI, damping=zeta, modes=4)
    t = np.linspace(0.0, (40.0 + 20.0) / speed + 0.3, 4001)
    ma = load_effects(deck, train, speed, t, [20.0]).moment[:, 0]
    fe = _fe_newmark_moment(spans, m, EI, zeta, train, speed, 20.0, t)
    peak = np.abs(fe).max()
    assert peak > 1e5
    assert np.abs(ma - fe).max() < 0.015 * peak  # measured 0.65 %
    plain = load_effects(deck, train, speed, t, [20.0], method="modal").moment[:, 0]
    assert np.abs(plain - fe).max() > 0.05 * peak  # the plain sum of 4 modes: 16 % off
    static = static_crawl(deck, train, [20.0])
    assert static.min_bending_moment < 0.0  # hogging over the pier


def test_first_order_hold_on_a_non_uniform_grid():
    """Interaction models step non-uniformly: the step-by-step exact recurrence against the
    filter on a 100x finer uniform grid of the same piecewise-linear forcing, and against
    the static limit (a constant force F gives q = F / omega^2 once the motion has died out)."""
    from trainbridge.solvers.forces import first_order_hold

    om, z = np.array([20.0, 60.0, 150.0]), np.array([0.02, 0.02, 0.05])
    rng = np.random.default_rng(1)
    tn = np.sort(np.concatenate([[0.0, 2.0], rng.uniform(0.0, 2.0, 1500)]))
    fn = (np.sin(7 * tn) + (tn > 0.5))[:, None] * np.ones(3)
    qn = first_order_hold(om, z, tn, fn)
    tf = np.linspace(0.0, 2.0, 200001)
    qf = first_order_hold(om, z, tf, np.interp(tf, tn, fn[:, 0])[:, None] * np.ones(3))
    for i in range(3):
        assert np.abs(np.interp(tn, tf, qf[:, i]) - qn[:, i]).max() < 1e-5 * np.abs(qn[:, i]).max()
    tc = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 60.0, 3000)), [60.0]])
    qc = first_order_hold(om, z, tc, np.ones((tc.size, 3)))
    assert qc[-1] == pytest.approx(1.0 / om**2, rel=1e-6)


def test_lm71_midspan_moment_by_hand():
    """L = 20 m: the group centred 0.8 m off midspan (a load on it) and 80 kN/m outside the
    6.4 m zone. With I_M(a) = a (L - x) / L left of x = 10 m (and mirrored): loads at 8.4, 10,
    11.6, 13.2 m -> 250 kN x (4.2 + 5.0 + 4.2 + 3.4) m; distributed load outside
    [7.6, 14.0]: 50 - 26.56 = 23.44 m^2 of the influence line. M = 4.2e6 + 1.8752e6 N m
    (the centred group gives 4.2e6 + 1.8496e6: the offset group is worse)."""
    from trainbridge.solvers.forces import lm71_moment

    b = Bridge(20.0, 10000.0, bending_stiffness=EI, modes=1)
    assert lm71_moment(b, 10.0) == pytest.approx(4.2e6 + 80e3 * 23.44, rel=1e-6)
    two = ContinuousBeam([20.0, 20.0], 10000.0, EI, modes=1)
    hog = lm71_moment(two, 20.0, -1)
    assert hog < 0.0 and abs(hog) > 0.0


def test_check_load_effects_slow_passage_is_static():
    """At walking speed M_dyn / M_stat -> 1: phi'dyn of the midspan and pier moments near 0;
    the design effect is the larger of Phi x LM71 and the train's."""
    from trainbridge.analysis.load_effects import check_load_effects

    deck = ContinuousBeam([15.0, 15.0], 10000.0, EI, damping=0.02, modes=4)
    train = AxleTrain("two", [0.0, 3.0], [2e5, 2e5])
    out = check_load_effects(deck, [train], np.array([2.0, 3.0]), "moving-loads", None, 1.2, 0.0)
    for kind in ("midspan", "support"):
        assert 0.0 <= out[kind]["phi_dyn"] < 0.02
        assert abs(out[kind]["design"]) == pytest.approx(
            max(abs(out[kind]["lm71_design"]), abs(out[kind]["dynamic_design"])))
    assert out["support"]["static"] < 0.0 < out["midspan"]["static"]


def _sine_mode_files(tmp_path, L, m, n_modes, rows=201, moment_rows=None):
    x = np.linspace(0.0, L, rows)
    k = np.arange(1, n_modes + 1) * np.pi / L
    shapes = np.sin(np.outer(x, k))
    xm = np.linspace(0.0, L, moment_rows or rows)
    moments = EI * k**2 * np.sin(np.outer(xm, k))  # -EI phi'' per unit modal coordinate
    head = "position," + ",".join(f"mode_{i + 1}" for i in range(n_modes))
    np.savetxt(tmp_path / "modes.csv", np.column_stack([x, shapes]), delimiter=",", header=head, comments="")
    np.savetxt(tmp_path / "moments.csv", np.column_stack([xm, moments]), delimiter=",", header=head, comments="")
    freqs = [float(kk**2 * np.sqrt(EI / m) / (2 * np.pi)) for kk in k]
    return freqs, [m * L / 2] * n_modes


def test_mode_file_with_moment_file_matches_the_sine_modes(tmp_path):
    """A mode file of the sine modes of a simple span and its modal moments EI (i pi/L)^2 sin:
    the tabulated modal sum against the same modal sum of the exact sine modes."""
    from trainbridge.structures.factory import bridge_from_table

    L, m = 20.0, 12000.0
    freqs, masses = _sine_mode_files(tmp_path, L, m, 3)
    deck = bridge_from_table({"type": "modes", "file": "modes.csv", "moment_file": "moments.csv",
                              "frequencies": freqs, "modal_masses": masses, "damping": 0.02}, tmp_path)
    exact = Bridge(L, m, bending_stiffness=EI, damping=0.02, modes=3)
    train = AxleTrain("p", [0.0, 3.0], [2e5, 2e5])
    t = np.linspace(0.0, 23.0 / 40.0 + 0.2, 2001)
    a = load_effects(deck, train, 40.0, t, [7.0])
    b = load_effects(exact, train, 40.0, t, [7.0], method="modal")
    assert np.abs(a.moment - b.moment).max() < 2e-3 * np.abs(b.moment).max()
    assert np.abs(a.shear - b.shear).max() < 5e-3 * np.abs(b.shear).max()


def test_moment_file_not_matching_the_mode_file_is_refused(tmp_path):
    from trainbridge.errors import InputError
    from trainbridge.structures.factory import bridge_from_table

    freqs, masses = _sine_mode_files(tmp_path, 20.0, 12000.0, 3, moment_rows=101)
    with pytest.raises(InputError) as e:
        bridge_from_table({"type": "modes", "file": "modes.csv", "moment_file": "moments.csv",
                           "frequencies": freqs, "modal_masses": masses, "damping": 0.02}, tmp_path)
    assert e.value.field == "bridge.moment_file"


@pytest.mark.parametrize("with_moments", [False, True])
def test_run_rows_of_a_mode_file_deck(tmp_path, capsys, with_moments):
    import json

    from trainbridge.cli import main

    freqs, masses = _sine_mode_files(tmp_path, 20.0, 12000.0, 2)
    # with a moment file its load effects are given; without one they are absent and run says why
    # (and refuses them when asked for)
    extra = 'moment_file = "moments.csv"\n' if with_moments else ""
    case = ('[bridge]\ntype = "modes"\nfile = "modes.csv"\n' + extra
            + f"frequencies = {freqs}\nmodal_masses = {masses}\ndamping = 0.02\n"
            '[train]\nname = "hslm-a1"\nmodel = "moving-loads"\n[speeds]\nvalues = [200.0]\n')
    (tmp_path / "c.toml").write_text(case + "[output]\nforces = true\n")
    assert main(["run", str(tmp_path / "c.toml"), "--json"]) == (0 if with_moments else 2)
    first = capsys.readouterr()
    assert "output.forces" in first.err if not with_moments else "moment" not in first.err
    (tmp_path / "c.toml").write_text(case)
    assert main(["run", str(tmp_path / "c.toml"), "--json"]) == 0
    out = capsys.readouterr()
    (row,) = json.loads(out.out)["results"]
    keys = {"max_bending_moment", "min_bending_moment", "max_shear_force"}
    if with_moments:
        assert keys <= set(row) and row["max_bending_moment"] > 0.0
        assert "moment" not in out.err
    else:
        assert not keys & set(row)
        assert out.err.count("bridge.moment_file") == 1  # run says why, once


def test_sweep_extrema_match_a_finely_sampled_history():
    """The sweep's exact extrema against the mode-acceleration history of the same passage on a
    20001-point grid (first-order hold of the modal forcing): never below it beyond its own
    error, above it by no more than its sampling gap (measured 1e-6 for the moments, 2e-3 for
    the shear, whose jumps when an axle passes a reading point the grid does not hit)."""
    from trainbridge.solvers.forces import passage_extrema
    from trainbridge.trains.library import axle_train

    deck = ContinuousBeam([20.0, 20.0], 15000.0, EI, damping=0.02, modes=4)
    tr, v = axle_train("hslm-a5"), 300 / 3.6
    pts = [10.0, 20.0]
    t = np.linspace(0.0, (tr.length + 40.0) / v + 2 / deck.frequencies[0], 20001)
    fine = load_effects(deck, tr, v, t, pts)
    fast = passage_extrema(deck, tr, v, pts)
    top, bottom = fine.moment.max(axis=0), fine.moment.min(axis=0)
    span = top - bottom
    assert np.all(fast.moment[0] >= top - 1e-5 * span) and np.all(fast.moment[0] <= top + 1e-3 * span)
    assert np.all(fast.moment[1] <= bottom + 1e-5 * span) and np.all(fast.moment[1] >= bottom - 1e-3 * span)
    v_fine = np.abs(fine.shear).max(axis=0)
    assert np.all(np.abs(fast.shear).max(axis=0) >= v_fine * (1 - 1e-5))
    assert np.all(np.abs(fast.shear).max(axis=0) <= v_fine * (1 + 1e-2))


def test_check_reports_the_moment_factor_beside_the_deflections():
    """One simply supported span dominated by its first mode: phi'dyn of the midspan moment
    close to the deflection's (both follow the first mode at resonance; measured 1.813 against
    1.753 for HSLM-A3 at 199 km/h); the design effect is the larger of the two routes."""
    from trainbridge.analysis.check import check
    from trainbridge.options import AnalysisOptions

    deck = Bridge(20.0, 15000.0, bending_stiffness=EI, damping=0.01, modes=3)
    res = check(bridge=deck, line_speed=200 / 3.6, deck="steel-composite", track="ballasted",
                options=AnalysisOptions(forces=True), trains=("hslm-a3",), history=False,
                speed_step_kmh=5.0)
    le = res.info["load_effects"]
    assert "support" not in le and le["midspan"]["positions"] == [10.0]
    assert le["midspan"]["phi_dyn"] == pytest.approx(res.phi_dyn, abs=0.15)
    assert le["midspan"]["design"] == pytest.approx(max(le["midspan"]["lm71_design"], le["midspan"]["dynamic_design"]))


@pytest.mark.parametrize("output, model, present, note", [
    ("forces = false\n", "moving-loads", False, False),   # turned off: absent, nothing said
    ("", "der", False, False),                             # envelope model, not asked: silent
    ("", "moving-loads", True, False),                     # on by default where they exist
])
def test_run_forces_switch(tmp_path, capsys, output, model, present, note):
    import json

    from trainbridge.cli import main

    (tmp_path / "c.toml").write_text(
        "[bridge]\nspan = 20.0\nmass_per_length = 15000.0\nfrequency = 5.0\ndamping = 0.01\n"
        f'[train]\nname = "hslm-a1"\nmodel = "{model}"\n[speeds]\nvalues = [200.0]\n[output]\n{output}')
    assert main(["run", str(tmp_path / "c.toml"), "--json"]) == 0
    out = capsys.readouterr()
    (row,) = json.loads(out.out)["results"]
    assert ("max_bending_moment" in row) == present
    assert out.err.count("no bending moments") == (1 if note else 0)


@pytest.mark.parametrize("extra, model", [
    ("", "der"),  # an envelope model: no history to take them from
    ("half_width = 6.0\ntorsional_stiffness = 3e10\npolar_mass_moment = 2e5\ntorsion_modes = 1\n",
     "moving-loads"),  # a deck with torsion: no beam model
])
def test_forces_asked_where_impossible_refused_in_one_line(tmp_path, capsys, extra, model):
    """``[output] forces = true`` that the case cannot honour is refused before any work (exit 2,
    one line naming ``output.forces``), by run and by check."""
    from trainbridge.cli import main

    bridge = f"[bridge]\nspan = 20.0\nmass_per_length = 15000.0\nfrequency = 5.0\ndamping = 0.01\n{extra}"
    (tmp_path / "r.toml").write_text(bridge + f'[train]\nname = "hslm-a1"\nmodel = "{model}"\n'
                                     "[speeds]\nvalues = [200.0]\n[output]\nforces = true\n")
    assert main(["run", str(tmp_path / "r.toml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("trainbridge: error: output.forces: ")
    if extra:
        (tmp_path / "c.toml").write_text(bridge + "[output]\nforces = true\n[check]\nline_speed_kmh = 300.0\n"
                                         'deck = "prestressed-concrete"\ntrack = "ballasted"\n')
        assert main(["check", str(tmp_path / "c.toml")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("trainbridge: error: output.forces: ")


def test_run_rows_carry_load_effects_unless_turned_off(tmp_path):
    """On by default where they exist; `[output] forces = false` removes them and the deflection
    rows do not change; a deck with no beam model (torsion) and two trains give none, silently
    unless they were asked for."""
    import tomllib

    import trainbridge as tb

    base = """
[bridge]
span = 20.0
mass_per_length = 12000.0
frequency = 5.0
damping = 0.01
[train]
name = "hslm-a1"
[speeds]
values = [250.0]
"""
    plain = tb.run_case(tomllib.loads(base + "[output]\nforces = false\n")).rows[0]
    default = tb.run_case(tomllib.loads(base)).rows[0]
    asked = tb.run_case(tomllib.loads(base + "[output]\nforces = true\n")).rows[0]
    keys = ("max_bending_moment", "min_bending_moment", "max_shear_force")
    assert not any(k in plain for k in keys) and all(k in asked for k in keys)
    assert {k: default[k] for k in keys} == {k: asked[k] for k in keys}
    assert asked["max_acceleration"] == plain["max_acceleration"] == default["max_acceleration"]
    assert asked["max_displacement"] == plain["max_displacement"] == default["max_displacement"]
    torsion = base.replace("damping = 0.01", "damping = 0.01\nhalf_width = 6.0\ntorsional_stiffness = 3e10\n"
                           "polar_mass_moment = 2e5\ntorsion_modes = 1")
    twisted = tb.run_case(tomllib.loads(torsion)).rows[0]
    assert not any(k in twisted for k in keys) and "max_displacement" in twisted


@pytest.mark.parametrize("model, options", [
    ("dim", {}), ("sim", {}), ("sim", {"kinematics": "exact", "positions": (0.25, 0.5)}),
    ("dim", {"contact": "unilateral"}),
])
def test_interaction_sweep_with_load_effects_takes_rows_and_effects_from_one_passage(model, options):
    """In permanent contact a sweep with load effects builds each row from the speed's passage
    (its row is the sweep's to the last bit): the rows equal the model's sweep rows with the
    effects of separate passages added; other contact laws take that second path itself."""
    from trainbridge.analysis.load_effects import add_to_rows, rows_from_passages
    from trainbridge.models import get_model
    from trainbridge.options import AnalysisOptions
    from trainbridge.trains.resolve import resolve_train

    m = get_model(model)
    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=1)
    train = resolve_train("eurostar", m.train_kind)
    speeds = np.array([250.0, 330.0, 410.0]) / 3.6
    opts = AnalysisOptions(forces=True, **options)
    separate = add_to_rows(bridge, train, speeds, opts, m, m.load_sweep()(bridge, train, speeds, opts, None))
    one = rows_from_passages(bridge, train, speeds, opts, m)
    if opts.contact != "permanent":
        assert one is None  # (the filtered minimum of a passage differs from the sweep's by 1e-14)
        return
    assert one == separate
    assert all("max_bending_moment" in r and r["max_bending_moment"] > 0 for r in one)
    import trainbridge as tb

    rows = tb.sweep(bridge, "eurostar", speeds, model, opts, progress=False).rows
    assert [r["max_bending_moment"] for r in rows] == [r["max_bending_moment"] for r in one]
