"""Eurocode dynamic check: formulas against published numbers, closed forms and the sweep.

References
----------
* EN 1991-2:2003 (Table 6.6, Eqs. 6.1-6.5, 6.13, Annex C) and EN 1990 A2.4.4.2.1, as
  restated in SPEC §9 (the standard's text was not available: see VERIFICATION).
* SPEC §9 worked example: L_phi 20 m, n0 5 Hz, 300 km/h -> phi' 0.6792, phi'' 0.0562.
* Beam deflections: Timoshenko & Young, Theory of Structures (point load
  ``P a (3 L^2 - 4 a^2) / (48 EI)`` at midspan for a load at ``a <= L/2``; UDL ``5 q L^4 / 384 EI``).
"""

import json
import math

import numpy as np
import pytest
from _contract import CHECK_KEYS_SPEC, ROW_FIELDS_SPEC

from trainbridge import Bridge, InputError
from trainbridge.analysis.check import check
from trainbridge.codes import en1990_a2, en1991_2
from trainbridge.solvers import static
from trainbridge.trains.axles import AxleTrain


# -- Annex C -------------------------------------------------------------------
def test_annex_c_worked_example_spec_9():
    # SPEC §9: L_phi 20 m, n0 5 Hz, 300 km/h -> phi' 0.6792, phi'' 0.0562
    v = 300 / 3.6
    assert en1991_2.phi_prime(v, 20.0, 5.0) == pytest.approx(0.6792, abs=5e-5)
    assert en1991_2.phi_double_prime(v, 20.0, 5.0) == pytest.approx(0.0562, abs=5e-5)
    # 0.67919 and 0.05624: the §9 formulas by hand, K = v / (2 L n0) = 0.416667,
    # phi' = K / (1 - K + K^4); phi'' = 0.01 (56 e^-4 + 50 (100/80 - 1) e^-1) with alpha = 1
    careful = en1991_2.real_train_factor(v, 20.0, 5.0, "careful")
    standard = en1991_2.real_train_factor(v, 20.0, 5.0, "standard")
    assert careful == pytest.approx(1 + 0.67919 + 0.5 * 0.05624, abs=1e-4)
    assert standard - careful == pytest.approx(0.5 * 0.05624, abs=1e-4)


def test_phi_prime_branches_meet_at_k_076():
    # K/(1-K+K^4) at K = 0.76 equals the constant 1.325 of the other branch (to 3 digits)
    n0, L = 5.0, 20.0
    v = 0.76 * 2 * L * n0
    left = en1991_2.phi_prime(v * (1 - 1e-9), L, n0)
    assert left == pytest.approx(1.325, abs=1e-3)
    assert en1991_2.phi_prime(v * 1.5, L, n0) == 1.325


def test_phi_double_prime_alpha_below_22_ms_and_never_negative():
    # alpha = v/22 for v <= 22 m/s: phi'' proportional to v there, constant above
    a = en1991_2.phi_double_prime(11.0, 10.0, 8.0)
    b = en1991_2.phi_double_prime(22.0, 10.0, 8.0)
    c = en1991_2.phi_double_prime(60.0, 10.0, 8.0)
    assert a == pytest.approx(b / 2) and c == pytest.approx(b)
    # small L_phi n0 makes the second term negative enough to clip at 0
    assert en1991_2.phi_double_prime(60.0, 30.0, 1.0) == 0.0


# -- Table 6.6 and Delta zeta ---------------------------------------------------
@pytest.mark.parametrize(
    "deck, span, pct",
    [
        ("steel-composite", 10.0, 0.5 + 0.125 * 10),
        ("steel-composite", 25.0, 0.5),
        ("prestressed-concrete", 10.0, 1.0 + 0.07 * 10),
        ("prestressed-concrete", 40.0, 1.0),
        ("filler-beam-reinforced-concrete", 5.0, 1.5 + 0.07 * 15),
        ("filler-beam-reinforced-concrete", 20.0, 1.5),
    ],
)
def test_table_6_6(deck, span, pct):
    assert en1991_2.damping_lower_limit(deck, span) == pytest.approx(pct / 100)


def test_table_6_6_continuous_at_20m():
    for deck in en1991_2.DECKS:
        assert (en1991_2.damping_lower_limit(deck, 20.0 - 1e-9)
                == pytest.approx(en1991_2.damping_lower_limit(deck, 20.0)))


def test_additional_damping_eq_6_13():
    # hand evaluation at L = 10 m: (0.187 - 0.064) / (1 - 0.441 - 0.44 + 0.255) = 0.32888 %
    assert en1991_2.additional_damping(10.0) == pytest.approx(0.0032888, rel=1e-4)
    assert en1991_2.additional_damping(30.0) == 0.0 and en1991_2.additional_damping(45.0) == 0.0
    spans = np.linspace(0.5, 29.99, 300)
    vals = np.array([en1991_2.additional_damping(L) for L in spans])
    assert np.all(vals >= 0.0) and vals.max() < 0.01  # below 1 % everywhere (Fig. 6.15 scale)
    assert en1991_2.design_damping("steel-composite", 10.0) == pytest.approx(0.0175 + 0.0032888, rel=1e-4)


# -- Phi2, Phi3 ------------------------------------------------------------------
def test_phi2_phi3_values_and_bounds():
    # L = 4 m: sqrt(4) - 0.2 = 1.8 -> 1.44/1.8 + 0.82 = 1.62, 2.16/1.8 + 0.73 = 1.93
    assert en1991_2.phi2(4.0) == pytest.approx(1.62)
    assert en1991_2.phi3(4.0) == pytest.approx(1.93)
    assert en1991_2.phi2(1.0) == 1.67 and en1991_2.phi3(1.0) == 2.0  # upper bounds
    assert en1991_2.phi2(400.0) == 1.0 and en1991_2.phi3(1000.0) == 1.0  # lower bounds
    assert en1991_2.phi_static(20.0, "careful") == en1991_2.phi2(20.0)
    assert en1991_2.phi_static(20.0, "standard") == en1991_2.phi3(20.0)


# -- Fig. 6.10, modes, speeds, limits ------------------------------------------------
def test_frequency_limits_fig_6_10():
    lo, hi = en1991_2.frequency_limits(10.0)
    assert lo == pytest.approx(8.0) and hi == pytest.approx(94.76 * 10**-0.748)
    # the two lower-limit branches meet at 20 m (consistency of the published constants)
    assert 23.58 * 20**-0.592 == pytest.approx(80 / 20, rel=3e-3)
    # ... and so does the function: no jump in the lower limit across 20 m, 80/20 = 4 Hz at 20 m
    assert en1991_2.frequency_limits(20.0)[0] == pytest.approx(4.0)
    assert en1991_2.frequency_limits(20.0 + 1e-9)[0] == pytest.approx(4.0, rel=3e-3)
    assert en1991_2.frequency_limits(4.0) == pytest.approx((20.0, 94.76 * 4.0**-0.748))  # 80/4 Hz
    assert en1991_2.frequency_limits(100.0) == pytest.approx((23.58 * 100**-0.592, 94.76 * 100**-0.748))
    lo50, hi50 = en1991_2.frequency_limits(50.0)
    assert lo50 == pytest.approx(23.58 * 50**-0.592) and lo50 < hi50
    assert en1991_2.frequency_limits(3.0) is None and en1991_2.frequency_limits(120.0) is None


def test_modes_required():
    # max(30 Hz, 1.5 n0, n3) with n3 = 9 n0 for the simply supported beam
    assert en1990_a2.modes_required(5.0) == 3      # cut-off 45 Hz: modes 1..3
    assert en1990_a2.modes_required(1.5) == 4      # cut-off 30 Hz: 16 x 1.5 = 24 <= 30 < 37.5
    assert en1990_a2.modes_required(0.9) == 5      # 25 x 0.9 = 22.5 <= 30 < 32.4
    assert en1990_a2.modes_required(30 / 16) == 4  # exactly on the cut-off: included
    assert en1990_a2.frequency_cutoff(2.0) == 30.0 and en1990_a2.frequency_cutoff(5.0) == 45.0


def test_speeds_and_limits():
    v = en1991_2.check_speeds(350 / 3.6, 1.0)
    kmh = np.round(v * 3.6, 6)
    # from 40 m/s = 144 km/h (EN 1991-2 6.4.6.2(3)) to 1.2 x 350 km/h (6.4.6.2(1))
    assert kmh[0] == pytest.approx(144.0) and kmh[-1] == pytest.approx(420.0)
    assert np.allclose(np.diff(kmh), 1.0)
    assert en1990_a2.acceleration_limit("ballasted") == 3.5
    assert en1990_a2.acceleration_limit("direct-fastening") == 5.0
    with pytest.raises(InputError) as e:
        en1990_a2.acceleration_limit("slab")
    assert e.value.field == "check.track"
    with pytest.raises(InputError) as e:
        en1991_2.damping_lower_limit("timber", 10.0)
    assert e.value.field == "check.deck"


# -- static deflections -------------------------------------------------------------
def test_static_deflection_single_load_is_pl3_48ei():
    b = Bridge(span=17.0, mass_per_length=12000.0, frequency=6.0)
    one = AxleTrain("one", [0.0], [200e3])
    assert static.static_max_deflection(b, one, 8.5) == pytest.approx(b.static_midspan_deflection(200e3), rel=1e-9)


def independent_crawl(L, EI, positions, loads, x, h=2e-3):
    """Largest static deflection at ``x``: front axle every ``h`` on the influence line of a
    simply supported beam (Timoshenko & Young: load P at a, b = L - a;
    w(x) = P b x (L^2 - b^2 - x^2) / 6 L EI for x <= a, P a (L - x)(2 L x - x^2 - a^2) / 6 L EI
    for x >= a), not the library's influence line."""
    d, P = np.asarray(positions), np.asarray(loads)
    best = 0.0
    for fronts in np.array_split(np.arange(0.0, L + d[-1] + h, h), 10):
        a = fronts[:, None] - d[None, :]
        bb = L - a
        w = np.where(x <= a, bb * x * (L**2 - bb**2 - x**2),
                     a * (L - x) * (2 * L * x - x**2 - a**2)) / (6 * L * EI)
        w = np.where((a >= 0) & (a <= L), w, 0.0)  # axles off the span carry nothing
        best = max(best, float((w @ P).max()))
    return best


def test_influence_deflection_closed_forms_and_reciprocity():
    b = Bridge(span=12.0, mass_per_length=10000.0, frequency=7.0)
    L, EI = b.span, b.stiffness
    # midspan under a central load: L^3 / 48 EI; under a load at a <= L/2: a (3 L^2 - 4 a^2) / 48 EI
    assert b.influence_deflection(L / 2, L / 2) == pytest.approx(L**3 / (48 * EI), rel=1e-12)
    a = np.array([0.0, 1.0, 2.5, 4.0, 6.0])
    assert np.allclose(b.influence_deflection(L / 2, a), a * (3 * L**2 - 4 * a**2) / (48 * EI), rtol=1e-12, atol=0)
    # Maxwell-Betti: deflection at x under a unit load at s equals deflection at s under it at x
    x = np.linspace(0.0, L, 37)
    W = b.influence_deflection(x[:, None], x[None, :])
    assert np.allclose(W, W.T, rtol=1e-12, atol=1e-18 * W.max())
    # a unit load spread over the span: 5 L^4 / 384 EI at midspan (Simpson, exact for the quartic pieces)
    from scipy.integrate import simpson

    s = np.linspace(0.0, L, 2001)
    assert simpson(b.influence_deflection(L / 2, s), x=s) == pytest.approx(5 * L**4 / (384 * EI), rel=1e-9)
    # zero off the bridge, for the load and for the reading point
    assert np.all(b.influence_deflection(3.0, np.array([-0.1, L + 0.1])) == 0.0)
    assert b.influence_deflection(-1.0, 3.0) == 0.0 and b.influence_deflection(L + 1.0, 3.0) == 0.0


def test_static_crawl_matches_a_brute_force_crawl():
    from trainbridge.trains.library import hslm_a

    b = Bridge(span=13.0, mass_per_length=12000.0, frequency=6.0)
    tr = hslm_a(8)
    for x in (6.5, 3.9):
        brute = static.static_max_deflection(b, tr, x, resolution=0.005)
        assert static.static_max_deflection(b, tr, x) == pytest.approx(brute, rel=1e-7)
        # a 2 mm crawl is within ~1e-8 of the maximum (measured 3e-9 with 1 mm)
        independent = independent_crawl(b.span, b.stiffness, tr.positions, tr.loads, x)
        assert static.static_max_deflection(b, tr, x) == pytest.approx(independent, rel=1e-7)


def test_lm71_midspan_closed_form():
    b = Bridge(span=24.0, mass_per_length=15000.0, frequency=5.0)
    L, EI = b.span, b.stiffness
    pts = [L / 2 - 2.4, L / 2 - 0.8]  # symmetric pairs, a <= L/2
    w = 2 * sum(250e3 * a * (3 * L**2 - 4 * a**2) / (48 * EI) for a in pts)
    c = L / 2 - 3.2  # UDL from each support to the 6.4 m central zone
    w += 80e3 * (3 * L**2 * c**2 - 2 * c**4) / (48 * EI)
    assert static.lm71_max_deflection(b, L / 2) == pytest.approx(w, rel=2e-3)
    # sanity of the UDL expression itself: c = L/2 gives 5 q L^4 / 384 EI
    assert (3 * L**2 * (L / 2) ** 2 - 2 * (L / 2) ** 4) / 48 == pytest.approx(5 * L**4 / 384)


# -- the check against the sweep ---------------------------------------------------------
SPEC_10_KEYS = CHECK_KEYS_SPEC  # SPEC §10, written out in tests/_contract.py


@pytest.fixture(scope="module")
def result():
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    return check(bridge=b, line_speed=300 / 3.6, deck="prestressed-concrete", track="ballasted",
                 speed_step_kmh=4.0)


def test_check_json_contract(result):
    d = json.loads(result.to_json())
    assert list(d)[: len(SPEC_10_KEYS)] == SPEC_10_KEYS  # the keys, in the SPEC's order
    assert list(d)[len(SPEC_10_KEYS):] == ["trains", "modes_source", "positions_m"]  # appended
    assert d["trains"] == [f"hslm-a{i}" for i in range(1, 11)]
    for c in d["checks"]:
        assert set(c) == {"name", "value", "limit", "pass", "clause"}
        assert isinstance(c["pass"], bool) and c["clause"].startswith("EN 199")
    assert d["pass"] == all(c["pass"] for c in d["checks"])
    assert d["damping"] == pytest.approx(en1991_2.design_damping("prestressed-concrete", 15.0))
    assert d["modes"] == 3  # raised from 1 to max(30 Hz, 1.5 n0, n3) = 45 Hz
    assert d["max_speed_kmh"] == pytest.approx(360.0)  # 1.2 x line speed 300 km/h
    assert d["acceleration_limit"] == 3.5


def midspan_maxima(L, m, n0, zetas, positions, loads, speed, per_period=20):
    """Largest |w| [m] and |w''| [m/s^2] at midspan of a simply supported span under travelling
    loads: the modal equations of SPEC §2 (modal mass m L / 2, n_i = i^2 n0, sine shapes written
    out here) discretized exactly for a piecewise-linear load (scipy cont2discrete, "foh") and run
    through scipy.signal.lfilter, ``per_period`` samples per period of the highest mode, from
    the first axle's entry to 2/n0 after the last one's exit. Independent of the library's
    closed form; against DOP853 (tests/_modal_reference.py) it agrees to 4e-4 with 20 samples
    per period (measured on the fixture's governing passage)."""
    from scipy import signal

    M = len(zetas)
    i = np.arange(1, M + 1)
    w = 2 * math.pi * n0 * i**2
    z = np.asarray(zetas, dtype=float)
    d, P = np.asarray(positions, dtype=float), np.asarray(loads, dtype=float)
    dt = 1.0 / (per_period * n0 * M**2)
    t = np.arange(0.0, (d[-1] + L) / speed + 2.0 / n0 + dt, dt)
    x = speed * t[:, None] - d[None, :]
    on = (x >= 0.0) & (x <= L)
    F = np.zeros((t.size, M))
    q, qd = np.zeros((t.size, M)), np.zeros((t.size, M))
    for k in range(M):
        F[:, k] = np.where(on, np.sin(i[k] * math.pi * x / L), 0.0) @ P * 2.0 / (m * L)
        A = np.array([[0.0, 1.0], [-w[k] ** 2, -2.0 * z[k] * w[k]]])
        disc = signal.cont2discrete((A, np.array([[0.0], [1.0]]), np.eye(2), np.zeros((2, 1))), dt, method="foh")
        num, den = signal.ss2tf(*disc[:4])
        q[:, k] = signal.lfilter(num[0], den, F[:, k])
        qd[:, k] = signal.lfilter(num[1], den, F[:, k])
    qdd = F - 2.0 * z * w * qd - w**2 * q
    phi = np.sin(i * math.pi / 2.0)
    return float(np.abs(q @ phi).max()), float(np.abs(qdd @ phi).max())


def test_check_governing_values_against_an_independent_integration(result):
    """The governing acceleration, the envelope over the ten HSLM-A at the governing speed and
    phi'_dyn, each recomputed with the independent integration above and the textbook static
    crawl (not the library's sweep, static crawl or selection of the governing row)."""
    from trainbridge.trains.library import hslm_a

    rows = result.rows
    speeds = sorted({r["speed_kmh"] for r in rows})
    assert len(rows) == 10 * len(speeds)  # HSLM-A1..A10 (EN 1991-2 Annex E)
    assert speeds[0] == pytest.approx(144.0) and speeds[-1] == pytest.approx(360.0)
    L, m, n0, zetas = 15.0, 15000.0, 5.0, result.bridge.dampings
    assert result.modes == 3 and np.allclose(zetas, en1991_2.design_damping("prestressed-concrete", L))
    v = result.governing_speed_kmh / 3.6
    acc = {}
    for k in range(1, 11):
        tr = hslm_a(k)
        acc[f"hslm-a{k}"] = midspan_maxima(L, m, n0, zetas, tr.positions, tr.loads, v)[1]
    # the governing train is the worst of the ten at that speed, and its value is right
    assert result.max_acceleration == pytest.approx(acc[result.governing_train], rel=1e-3)
    assert max(acc.values()) <= result.max_acceleration * (1 + 1e-3)
    # ... and the governing speed is a maximum for that train (the neighbouring speed of the grid)
    tr = hslm_a(int(result.governing_train.removeprefix("hslm-a")))
    near = [s for s in speeds if 0 < abs(s - result.governing_speed_kmh) <= 4.0 + 1e-9]
    for s in near:
        assert (midspan_maxima(L, m, n0, zetas, tr.positions, tr.loads, s / 3.6)[1]
                <= result.max_acceleration * (1 + 1e-3))
    checked = next(c for c in result.checks if c.name == "deck_acceleration")
    assert checked.limit == 3.5 and checked.passed == (acc[result.governing_train] <= 3.5)
    # phi'_dyn: independent dynamic displacement over independent static crawl, where the check
    # says the ratio is largest
    name, kmh = result.info["governing_displacement_train"], result.info["governing_displacement_speed_kmh"]
    tr = hslm_a(int(name.removeprefix("hslm-a")))
    w_dyn = midspan_maxima(L, m, n0, zetas, tr.positions, tr.loads, kmh / 3.6)[0]
    w_stat = independent_crawl(L, result.bridge.stiffness, tr.positions, tr.loads, L / 2)
    assert 1.0 + result.phi_dyn == pytest.approx(w_dyn / w_stat, rel=1e-3)
    # the governing passage kept for the figures is that of the governing train and speed
    h = result.history
    assert (h.train, h.speed * 3.6) == (result.governing_train, pytest.approx(result.governing_speed_kmh))
    assert h.max_acceleration == pytest.approx(result.max_acceleration, rel=2e-3)


def test_quasi_static_limit_of_the_dynamic_ratio():
    # at a crawl the dynamic displacement equals the static one (exact beam vs 3 modes: < 0.5 %)
    from trainbridge.analysis.sweep import sweep
    from trainbridge.trains.library import hslm_a

    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, damping=0.02, modes=3)
    res = sweep(b, "hslm-a5", [0.5], "moving-loads", progress=False)
    y = static.static_max_deflection(b, hslm_a(5), 7.5)
    assert res.rows[0]["max_displacement"] / y == pytest.approx(1.0, abs=5e-3)


def test_given_damping_is_used_as_is():
    b = Bridge(span=30.0, mass_per_length=20000.0, frequency=4.0, damping=0.025, modes=3)
    r = check(bridge=b, line_speed=200 / 3.6, deck="steel-composite", track="direct-fastening",
              damping=0.025, speed_step_kmh=10.0)
    assert r.damping == 0.025 and r.acceleration_limit == 5.0
    assert r.max_speed_kmh == pytest.approx(240.0)  # 1.2 x 200 km/h


def test_bridge_given_by_stiffness():
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0)
    b_ei = Bridge(span=15.0, mass_per_length=15000.0, bending_stiffness=b.stiffness)
    kw = {"line_speed": 160 / 3.6, "deck": "steel-composite", "track": "ballasted", "speed_step_kmh": 8.0}
    r1, r2 = check(bridge=b, **kw), check(bridge=b_ei, **kw)
    assert r2.modes == r1.modes == 3
    assert r2.max_acceleration == pytest.approx(r1.max_acceleration, rel=1e-9)


def test_check_bad_input():
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0)
    with pytest.raises(InputError) as e:
        check(bridge=b, line_speed=-1.0, deck="steel-composite", track="ballasted")
    assert e.value.field == "check.line_speed_kmh"
    with pytest.raises(InputError) as e:
        check(bridge=b, line_speed=80.0, deck="steel-composite", track="ballasted", maintenance="poor")
    assert e.value.field == "check.maintenance"


def _forbid_solvers(monkeypatch):
    """Make every passage, sweep and static solution raise."""
    import trainbridge.analysis.passage
    import trainbridge.analysis.sweep
    import trainbridge.solvers.moving_loads
    import trainbridge.solvers.static

    def refuse(*args, **kwargs):
        raise AssertionError("a solver was called")

    for module, names in (
        (trainbridge.analysis.passage, ("passage",)),
        (trainbridge.analysis.sweep, ("sweep",)),
        (trainbridge.solvers.moving_loads, ("simulate", "sweep_maxima", "response", "modal_history")),
        (trainbridge.solvers.static, ("static_max_deflection", "lm71_max_deflection")),
    ):
        for name in names:
            monkeypatch.setattr(module, name, refuse)


def test_report_and_figures_from_the_result_alone(result, tmp_path, monkeypatch):
    """The report and the figures are drawn from the CheckResult: no solver runs."""
    _forbid_solvers(monkeypatch)
    result.write_report(tmp_path / "r.html")
    text = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert text.count("data:image/png;base64,") == 4  # envelope, amplification, Fig. 6.10, history
    assert "http://" not in text and "https://" not in text and "<script" not in text
    assert "not checked against" in text and "Table 6.6" in text
    assert math.isfinite(result.info["eq_6_14_static"])
    import matplotlib.pyplot as plt

    figs = result.plot(tmp_path / "acc.png")
    assert len(figs) == 4 and (tmp_path / "acc.png").stat().st_size > 0
    # the history figure shows the stored passage
    line = figs[3].axes[-1].lines[0]
    assert np.array_equal(line.get_ydata(), result.history.acceleration)
    for f in figs:
        plt.close(f)


def test_report_and_plotting_import_no_analysis_or_solver_module():
    import ast
    import importlib.util

    for module in ("trainbridge.plotting.check", "trainbridge.io.report"):
        tree = ast.parse(open(importlib.util.find_spec(module).origin, encoding="utf-8").read())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                target = ("." * node.level) + (node.module or "")
                assert "analysis" not in target and "solvers" not in target, (module, target)
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    assert "trainbridge.analysis" not in alias.name and "trainbridge.solvers" not in alias.name


def test_result_exports(result):
    df = result.to_dataframe()
    assert list(df.columns) == ROW_FIELDS_SPEC + ["position_m", "y_stat", "dynamic_ratio"]
    assert len(df) == len(result.rows)
    assert np.allclose(df["max_acceleration"], [r["max_acceleration"] for r in result.rows])
    assert result.to_dict() == json.loads(result.to_json())
    text = repr(result)
    assert text.startswith("CheckResult(FAIL") and "\n" not in text and len(text) < 200
    assert result.governing_train in text


def test_check_without_time_histories_der(tmp_path, monkeypatch):
    # the ERRI D214 estimates give no time history: no history, three figures
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    r = check(bridge=b, line_speed=250 / 3.6, deck="prestressed-concrete", track="ballasted",
              speed_step_kmh=20.0, model="der", trains=["hslm-a1", "hslm-a2"])
    assert r.history is None
    _forbid_solvers(monkeypatch)
    r.write_report(tmp_path / "r.html")
    assert (tmp_path / "r.html").read_text(encoding="utf-8").count("data:image/png;base64,") == 3
    monkeypatch.undo()
    # history=False skips the governing passage of a model that has one; the verdicts stay
    kw = {"line_speed": 250 / 3.6, "deck": "prestressed-concrete", "track": "ballasted",
          "speed_step_kmh": 20.0, "trains": ["hslm-a1", "hslm-a2"]}
    with_h, without = check(bridge=b, **kw), check(bridge=b, history=False, **kw)
    assert with_h.history is not None and without.history is None
    assert without.to_dict() == with_h.to_dict()
