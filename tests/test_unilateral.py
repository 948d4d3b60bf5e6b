"""Unilateral (Hertzian) wheel-rail contact (SPEC §10, trainbridge.solvers.unilateral).

References used here:
* an independent permanent-contact solution with the exact convective
  kinematics (SPEC §3), integrated by SciPy's DOP853 (tests/_contact_helpers.py);
* the linear natural frequency sqrt(k_H/m_w) of a wheel on its linearized
  Hertz spring k_H = 1.5 C_H^(2/3) P^(1/3) (Hertz contact, e.g. K. L. Johnson,
  Contact Mechanics, CUP 1985, ch. 4), and the exact period elongation of the
  trapezoidal rule, tan(w_num dt/2) = w dt/2 (Hughes, The Finite Element Method,
  2000, §9.3);
* momentum balance at the kink of the rail at each abutment: a wheel that keeps
  contact through a slope change ds of the rail at speed V receives the
  impulse -m_w V ds that permanent contact leaves out;
* steady-state harmonic response of a 2-DOF sprung mass on a sinusoidal rail
  (closed form);
* the paper's loss-of-contact case L/d = 0.75, eta = 3, mu = 0.04 (Museros et
  al. 2004, Fig. 6): step-size convergence and energy balance through
  separation and re-impact.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _contact_helpers import energy_balance, permanent_exact_reference, sim_vehicle
from _contract import ROW_FIELDS_SPEC

from trainbridge import Bridge, InputError
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import unilateral as U
from trainbridge.track import RailProfile
from trainbridge.trains.vehicle import Vehicle

UNI = AnalysisOptions(contact="unilateral")


# ---------------------------------------------------------------------------
# defaults
# ---------------------------------------------------------------------------
def test_default_hertz_constant_from_jenkins_formula():
    # G = 3.86 R^-0.115 1e-8 m/N^(2/3) (Jenkins et al. 1974), C_H = G^-1.5, R = 0.46 m
    g = 3.86e-8 * 0.46 ** (-0.115)
    assert U.DEFAULT_HERTZ_CONSTANT == pytest.approx(g**-1.5, rel=1e-12)
    assert 1.1e11 < U.DEFAULT_HERTZ_CONSTANT < 1.2e11
    # static compression of a 143.3 kN Eurostar axle: about 0.12 mm
    assert (143.3e3 / U.DEFAULT_HERTZ_CONSTANT) ** (2 / 3) == pytest.approx(1.2e-4, rel=0.05)


def test_default_filter_is_the_running_safety_cut_off():
    # UIC 518 / EN 14363: the vertical wheel force Q is assessed after a 20 Hz low-pass
    assert U.DEFAULT_FILTER_HZ == 20.0


def test_wheel_on_hertz_spring_near_150_hz():
    # SPEC §10: "the wheel on its Hertz spring rings near 150 Hz" (Eurostar wheelset 1900 kg, 143.3 kN)
    v = sim_vehicle([0.0], 143.3e3, 1900.0, 2900.0, 3.9e6, 1.2e4)
    f = U.wheel_frequencies(v)[0]
    assert 140.0 < f < 180.0
    kh = U.contact_stiffness(143.3e3)
    assert f == pytest.approx(math.sqrt(kh / 1900.0) / (2 * math.pi))


def _ringing_frequency(res, t0):
    """Frequency [Hz] of the force oscillation of axle 1 after t0, from interpolated zero crossings."""
    t = res.time
    sel = t > t0
    f = res.contact_forces[sel, 0]
    f = f - np.mean(f)
    tt = t[sel]
    s = np.sign(f)
    idx = np.flatnonzero(s[:-1] * s[1:] < 0)
    tz = tt[idx] - f[idx] * (tt[idx + 1] - tt[idx]) / (f[idx + 1] - f[idx])
    return (tz.size - 1) / (2.0 * (tz[-1] - tz[0]))


@pytest.mark.parametrize("dt", [2.0e-5, None])
def test_wheel_rings_at_linear_hertz_frequency(dt):
    """A lone wheelset hits a 2-micron dip on a (practically rigid) deck and rings freely."""
    mw, load = 1500.0, 120e3
    v = Vehicle("wheel", [[mw]], [[0.0]], [[0.0]], 0, [0.0], [load], model="sim")
    bridge = Bridge(span=10.0, mass_per_length=1.0e7, frequency=40.0, damping=0.0)
    x = np.linspace(0.0, 2.0, 401)
    r = np.where((x > 1.0) & (x < 1.5), 1e-6 * (1 - np.cos(2 * np.pi * (x - 1.0) / 0.5)), 0.0)
    opts = AnalysisOptions(contact="unilateral", time_step=dt, track=RailProfile(x, r))
    res = U.simulate(bridge, v, 50.0, opts)
    kh = U.contact_stiffness(load)
    w = math.sqrt(kh / mw)
    h = res.stats["time_step"]
    f_trap = 2.0 / h * math.atan(w * h / 2.0) / (2 * math.pi)  # trapezoidal rule, exact
    f_meas = _ringing_frequency(res, 0.04)
    assert f_meas == pytest.approx(f_trap, rel=2e-3)
    assert f_meas == pytest.approx(w / (2 * math.pi), rel=0.01 if dt is None else 2e-3)
    assert res.extra["lift_off_duration"] == 0.0


# ---------------------------------------------------------------------------
# agreement with permanent contact (exact kinematics) when contact is never lost
# ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def resonant_sim():
    """Fig. 1 bridge of the paper (L 25 m, 22 t/m, 6 Hz, 1 %), 8 Eurostar-like SIM axles, first resonance."""
    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    n, d = 8, 18.7
    speed = 6.0 * d
    mw, mt, load = 1900.0, 2900.0, 143e3
    kp, cp = mt * (2 * np.pi * 5.84) ** 2, 1.2e4  # n_t = 5.84 Hz: Eurostar SIM (SPEC §4)
    veh = sim_vehicle(np.arange(n) * d, load, mw, mt, kp, cp)
    res = U.simulate(bridge, veh, speed, UNI)
    forces, w = permanent_exact_reference(
        bridge, veh.positions, load, mw, mt, kp, cp, speed, res.time
    )
    ref_f = U.lowpass(forces, res.stats["time_step"], U.DEFAULT_FILTER_HZ)
    return dict(
        bridge=bridge, veh=veh, speed=speed, res=res, ref=forces, ref_f=ref_f, w=w, mw=mw, load=load
    )


@pytest.mark.slow
def test_agrees_with_permanent_exact_kinematics(resonant_sim):
    s = resonant_sim
    res, veh, bridge, speed = s["res"], s["veh"], s["bridge"], s["speed"]
    ref_ratio = np.where(res.on_bridge, s["ref"] / s["load"], np.inf)
    assert ref_ratio.min() > 0.9  # permanent contact never predicts loss of contact here
    # bridge response
    assert res.max_displacement == pytest.approx(np.abs(s["w"]).max(), rel=1e-3)
    # filtered contact forces, away from the impacts at the abutments (tested below)
    t = res.time[:, None]
    far = (
        res.on_bridge
        & (np.abs(t - veh.positions / speed) > 0.1)
        & (np.abs(t - (veh.positions + bridge.span) / speed) > 0.1)
    )
    diff = np.abs(res.filtered_forces - s["ref_f"]) / s["load"]
    assert np.where(far, diff, 0.0).max() < 1e-3
    ref_min_f = np.where(res.on_bridge, s["ref_f"] / s["load"], np.inf).min()
    assert res.extra["min_contact_force_ratio_filtered"] == pytest.approx(ref_min_f, abs=2e-3)
    assert res.extra["lift_off_duration"] == 0.0
    assert res.min_contact_force_ratio > 0.0


def test_abutment_impulse_is_wheel_momentum_change(resonant_sim):
    """At each abutment the rail slope jumps by ds (deck to rigid track); the unilateral force
    carries the impulse -m_w V ds that permanent contact omits (filtered forces, +-0.1 s).
    The estimate ignores the suspension's share of the momentum exchange and the
    slow response of the sprung mass to the impulse (a few % of it), hence the tolerance."""
    s = resonant_sim
    res, veh, bridge, speed, mw = s["res"], s["veh"], s["bridge"], s["speed"], s["mw"]
    h = res.stats["time_step"]
    L = bridge.span
    checked = 0
    for k in range(veh.n_axles):
        for tc, sign in ((veh.positions[k] / speed, +1.0), ((veh.positions[k] + L) / speed, -1.0)):
            q = np.interp(tc, res.time, res.displacement)  # one mode, midspan output: q = w(L/2)
            ds = (math.pi / L) * q  # entry: 0 -> w'(0+) = (pi/L) q ; exit: w'(L-) = -(pi/L) q -> 0
            expected = -mw * speed * ds
            sel = np.abs(res.time - tc) < 0.1
            got = np.sum(res.filtered_forces[sel, k] - s["ref_f"][sel, k]) * h
            assert got == pytest.approx(expected, rel=0.08, abs=1.0), (k, sign)
            checked += abs(expected) > 5.0
    assert checked >= 10


# ---------------------------------------------------------------------------
# separation and re-impact: the paper's L/d = 0.75, large eta, large mu case
# ---------------------------------------------------------------------------
def _paper_case(zeta=0.01, zeta_t=0.15):
    from trainbridge.analysis.dimensionless import DimensionlessParameters, dimensional_system

    p = DimensionlessParameters(eta=3.0, mu=0.04, ld=0.75, zeta=zeta, zeta_t=zeta_t, n_axles=15)
    s = dimensional_system(p)
    veh = sim_vehicle(
        s.positions,
        s.load,
        s.unsprung_mass,
        s.sprung_mass,
        s.suspension_stiffness,
        s.suspension_damping,
    )
    return s.bridge, veh, s.speed


@pytest.fixture(scope="module")
def separation_runs():
    bridge, veh, speed = _paper_case()
    dt0 = U.default_time_step(bridge, veh, speed)
    runs = {
        f: U.simulate(bridge, veh, speed, AnalysisOptions(contact="unilateral", time_step=dt0 * f))
        for f in (1.0, 0.5, 0.25, 0.125)
    }
    return bridge, veh, speed, runs


def test_permanent_contact_predicts_negative_force_there():
    from trainbridge.analysis.dimensionless import min_contact_force_ratio

    assert min_contact_force_ratio(3.0, 0.04, ld=0.75) < -0.5


def test_separation_runs_stably(separation_runs):
    bridge, veh, speed, runs = separation_runs
    for res in runs.values():
        assert np.all(np.isfinite(res.contact_forces))
        assert np.all(res.contact_forces >= 0.0)
        row = res.row()
        assert row["min_contact_force_ratio"] == 0.0
        assert row["lift_off_duration"] > 0.02
        ax = res.axle_contact
        k = 14  # axle 15
        assert ax["unloading_ratio"][k] == pytest.approx(1.0)
        assert 0.0 <= ax["lift_off_position"][k] <= bridge.span
        assert ax["lift_off_time"][k] == pytest.approx(
            (ax["lift_off_position"][k] + veh.positions[k]) / speed
        )
        assert ax["lift_off_total"][k] >= ax["lift_off_duration"][k] > 0.0
        # re-contact: every axle is back on the rail at the end of the analysis
        assert np.all(res.compression[-1] > 0.0)


@pytest.mark.parametrize("ratio", [0.9, 1.15])
def test_lift_off_onset_on_a_sinusoidal_rail(ratio):
    """A lone wheelset (mass m_w, static load P) follows a rail r = a sin(k x) on a rigid deck:
    in permanent contact F = P - m_w V^2 r'' = P + m_w V^2 a k^2 sin(k x), so the wheel must lift
    off exactly when m_w V^2 a k^2 > P (closed form), first near the crests sin(k x) = -1.
    The Hertz spring (ringing near 160 Hz) follows the 25 Hz forcing quasi-statically
    (dynamic amplification 1/(1 - (25/160)^2) = 1.025), hence ratios 0.9 and 1.15."""
    mw, load, speed, lam = 1500.0, 120e3, 50.0, 2.0
    k = 2 * np.pi / lam
    amp = ratio * load / (mw * speed**2 * k**2)
    x = np.arange(-5.0, 70.0, 0.005)
    taper = np.clip(x / (3 * lam), 0.0, 1.0) ** 2 * (3 - 2 * np.clip(x / (3 * lam), 0.0, 1.0))  # smooth run-in
    prof = RailProfile(x, amp * taper * np.sin(k * x))
    v = Vehicle("wheel", [[mw]], [[0.0]], [[0.0]], 0, [0.0], [load], model="sim")
    bridge = Bridge(span=60.0, mass_per_length=1.0e8, frequency=50.0, damping=0.02)
    res = U.simulate(bridge, v, speed, AnalysisOptions(contact="unilateral", track=prof))
    ax = res.axle_contact
    if ratio < 1.0:
        assert res.extra["lift_off_duration"] == 0.0
        # the force dips at least to the closed-form minimum 1 - ratio: dynamics only amplify the
        # dip, here by at most 10 % (the Hertz spring softens as the load falls: near 0.1 P it
        # rings near 110 Hz, amplification 1/(1 - (25/110)^2) = 1.055; measured 0.035 = 1 - 1.072 x 0.9)
        assert 1.0 - 1.1 * ratio < res.min_contact_force_ratio < 1.0 - ratio
    else:
        assert res.extra["lift_off_duration"] > 0.0
        # the first flight starts past the run-in, just before a crest (k x = 3 pi / 2 mod 2 pi)
        phase = (ax["lift_off_position"][0] % lam) / lam
        assert 3 * lam <= ax["lift_off_position"][0] + lam
        assert 0.55 < phase < 0.76


def test_step_size_convergence_through_impact(separation_runs):
    """Errors against the run at 1/8 of the default step shrink as the step is halved."""
    _, _, _, runs = separation_runs
    rows = {f: runs[f].row() for f in runs}
    ref = rows[0.125]
    for key, tol_default in (
        ("max_displacement", 2e-3),
        ("lift_off_duration", 0.03),
        ("max_acceleration", 0.03),
        ("min_contact_force_ratio_filtered", 0.01),
    ):
        err = [abs(rows[f][key] - ref[key]) for f in (1.0, 0.5, 0.25)]
        assert err[2] < err[1] < err[0], (key, err)
        assert err[0] < tol_default * abs(ref[key]), (key, err)
    # second-order behaviour of the bridge displacement
    e = [abs(rows[f]["max_displacement"] - ref["max_displacement"]) for f in (1.0, 0.5)]
    assert e[1] < 0.35 * e[0]


def test_energy_balance_through_separation():
    """Undamped bridge and suspension: vehicle + bridge + Hertz energy plus the work taken by the
    moving contact points, int sum F V (w' + r') dt, stays constant; the error shrinks with the step."""
    bridge, veh, speed = _paper_case(zeta=0.0, zeta_t=0.0)
    dt0 = U.default_time_step(bridge, veh, speed)
    drift = []
    for f in (1.0, 0.25):
        eb = energy_balance(
            bridge, veh, speed, AnalysisOptions(contact="unilateral", time_step=dt0 * f)
        )
        total = eb["energy"] + eb["work"] + eb["dissipated"]
        drift.append(np.abs(total - total[0]).max())
        scale = np.abs(eb["work"]).max()
        assert eb["dissipated"][-1] == pytest.approx(0.0, abs=1e-9 * scale)
    # measured at the default step: 0.79 % of the work without pre-warped bridge frequencies,
    # 1.14 % with them (the impacts' timing moves; the drift is the trapezoidal bookkeeping of
    # the 24 P impact forces, and it converges: see the two checks below)
    assert drift[0] < 0.015 * scale
    assert drift[1] < 0.002 * scale
    assert drift[1] < 0.5 * drift[0]


def test_energy_balance_dissipation_positive():
    bridge, veh, speed = _paper_case()
    eb = energy_balance(bridge, veh, speed, UNI)
    total = eb["energy"] + eb["work"] + eb["dissipated"]
    assert np.all(np.diff(eb["dissipated"]) >= -1e-9)
    assert np.abs(total - total[0]).max() < 0.01 * np.abs(eb["work"]).max()


# ---------------------------------------------------------------------------
# rail profile under the wheel: harmonic closed form
# ---------------------------------------------------------------------------
def test_sinusoidal_rail_steady_state_matches_closed_form():
    mw, mt, load = 1900.0, 2900.0, 143e3
    kp, cp = mt * (2 * np.pi * 5.84) ** 2, 2.0e4  # n_t = 5.84 Hz: Eurostar SIM (SPEC §4)
    veh = sim_vehicle([0.0], load, mw, mt, kp, cp)
    bridge = Bridge(span=120.0, mass_per_length=1.0e8, frequency=20.0, damping=0.0)
    amp, lam, speed = 1.0e-3, 10.0, 50.0
    x = np.arange(-20.0, 200.0, 0.05)
    prof = RailProfile(x, amp * np.sin(2 * np.pi * x / lam))
    res = U.simulate(bridge, veh, speed, AnalysisOptions(contact="unilateral", track=prof))
    om = 2 * np.pi * speed / lam
    kh = U.contact_stiffness(load)
    # [m_t, m_w] with suspension (kp, cp) and the linearized Hertz spring kh to the rail r = amp e^{i om t}
    Z = np.array(
        [
            [kp + 1j * om * cp - mt * om**2, -(kp + 1j * om * cp)],
            [-(kp + 1j * om * cp), kp + 1j * om * cp + kh - mw * om**2],
        ]
    )
    z = np.linalg.solve(Z, np.array([0.0, kh * amp]))
    f_amp = abs(kh * (z[1] - amp))  # F - P = k_H (z_w - r)
    sel = (res.time > 1.2) & (res.time < 2.2)
    t = res.time[sel]
    basis = np.column_stack([np.cos(om * t), np.sin(om * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, res.filtered_forces[sel, 0], rcond=None)
    assert math.hypot(coef[0], coef[1]) == pytest.approx(f_amp, rel=5e-3)
    assert coef[2] == pytest.approx(load, rel=1e-3)


# ---------------------------------------------------------------------------
# contract, options and errors
# ---------------------------------------------------------------------------
def test_sweep_rows_contract_and_progress():
    veh = sim_vehicle([0.0, 15.0], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    bridge = Bridge(span=15.0, mass_per_length=15000.0, frequency=7.0, damping=0.02, modes=2)
    calls = []
    rows = U.sweep_rows(bridge, veh, [60.0, 80.0], UNI, lambda d, n: calls.append((d, n)))
    assert calls == [(1, 2), (2, 2)]
    assert [r["speed_kmh"] for r in rows] == [pytest.approx(216.0), pytest.approx(288.0)]
    for r in rows:
        assert list(r) == ROW_FIELDS_SPEC  # SPEC §8 + §10, in order
        assert r["lift_off_duration"] == 0.0
        assert 0.0 < r["min_contact_force_ratio"] <= 1.0 <= r["max_contact_force_ratio"]
    res = U.simulate(bridge, veh, 60.0, UNI)
    full = res.row()
    # sweeps filter each axle's time on the bridge only (with a margin): same value to ~1e-8
    assert full.pop("min_contact_force_ratio_filtered") == pytest.approx(
        rows[0]["min_contact_force_ratio_filtered"], abs=1e-6
    )
    for key, value in full.items():  # same solver, two post-processing paths: equal to rounding
        assert rows[0][key] == (pytest.approx(value, rel=1e-9, abs=1e-12) if key != "train" else value), key
    # the per-axle shortcuts agree with the generic on-bridge masks of PassageResult
    from trainbridge.passage_result import PassageResult

    for name in ("min_contact_force_ratio", "max_contact_force_ratio", "min_contact_force_axle"):
        assert getattr(res, name) == getattr(PassageResult, name).fget(res)


def test_options_override_hertz_and_filter():
    veh = sim_vehicle([0.0], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    bridge = Bridge(span=15.0, mass_per_length=15000.0, frequency=7.0, damping=0.02)
    soft = U.simulate(bridge, veh, 60.0, AnalysisOptions(contact="unilateral", hertz_constant=1e10))
    assert soft.stats["time_step"] > U.simulate(bridge, veh, 60.0, UNI).stats["time_step"]
    raw = U.simulate(
        bridge, veh, 60.0, AnalysisOptions(contact="unilateral", contact_filter_hz=1e6)
    )
    assert raw.extra["min_contact_force_ratio_filtered"] == pytest.approx(
        raw.min_contact_force_ratio
    )


def test_bad_inputs():
    from trainbridge.trains.axles import AxleTrain

    bridge = Bridge(span=15.0, mass_per_length=15000.0, frequency=7.0, damping=0.02)
    with pytest.raises(InputError) as e:
        U.simulate(bridge, AxleTrain("x", [0.0], [1e5]), 50.0, UNI)
    assert e.value.field == "train.model"
    veh = sim_vehicle([0.0], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    with pytest.raises(InputError) as e:
        U.simulate(bridge, veh, 50.0, AnalysisOptions(contact="unilateral", time_step=0.01))
    assert e.value.field == "analysis.time_step"
    with pytest.raises(InputError) as e:
        U.simulate(bridge, veh, -5.0, UNI)
    assert e.value.field == "speeds"
    floating = Vehicle(
        "bad", np.diag([1000.0, 0.0]), np.zeros((2, 2)), np.zeros((2, 2)), 1, [0.0], [1e4]
    )
    with pytest.raises(InputError) as e:
        U.simulate(bridge, floating, 50.0, UNI)
    assert e.value.field == "train"


# ---------------------------------------------------------------------------
# the paper's Eurostar DIM through trainbridge.solvers.coupled (H2's permanent-contact solver)
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("rough", [False, True])
@pytest.mark.slow
def test_eurostar_dim_agrees_with_coupled_permanent_exact(rough):
    """Fig. 1 bridge, Eurostar DIM at 415 km/h (no loss of contact): the unilateral model, reached
    through coupled.simulate's delegation, agrees with permanent contact (exact kinematics) after the
    same 20 Hz filter, on smooth rails and on a German low-level rail (3-80 m)."""
    from trainbridge.solvers import coupled
    from trainbridge.track import random_profile
    from trainbridge.trains.eurostar import eurostar_dim

    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    veh = eurostar_dim()
    speed = 415.0 / 3.6
    track = random_profile("german-low", seed=1) if rough else None
    uni = coupled.simulate(bridge, veh, speed, AnalysisOptions(contact="unilateral", track=track))
    assert isinstance(uni, U.UnilateralResult)
    perm = coupled.simulate(bridge, veh, speed, AnalysisOptions(kinematics="exact", track=track))
    h = uni.stats["time_step"]
    forces = np.column_stack(
        [np.interp(uni.time, perm.time, perm.contact_forces[:, k]) for k in range(veh.n_axles)]
    )
    perm_f = U.lowpass(forces, h, U.DEFAULT_FILTER_HZ)
    ref_min = np.where(uni.on_bridge, perm_f / veh.loads, np.inf).min()
    assert uni.extra["min_contact_force_ratio_filtered"] == pytest.approx(ref_min, abs=2e-3)
    assert uni.max_displacement == pytest.approx(perm.max_displacement, rel=2e-3)
    assert uni.extra["lift_off_duration"] == 0.0
    # sweeps integrate each vehicle group only while it matters: same row
    row = U.sweep_rows(bridge, veh, [speed], AnalysisOptions(contact="unilateral", track=track))[0]
    full = uni.row()
    assert row.pop("min_contact_force_ratio_filtered") == pytest.approx(
        full.pop("min_contact_force_ratio_filtered"), abs=1e-6
    )
    assert list(row) == list(full)
    for key, value in full.items():
        assert row[key] == (pytest.approx(value, rel=1e-9, abs=1e-12) if key != "train" else value), key


def test_massless_wheels_and_undamped_suspension():
    """Zero unsprung mass and zero suspension damping are valid: the Hertz spring is then in series
    with the primary spring; against the exact-kinematics permanent-contact reference."""
    bridge = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01)
    veh = sim_vehicle([0.0, 10.0, 20.0], 100e3, 0.0, 3000.0, 3e6, 0.0)
    res = U.simulate(bridge, veh, 50.0, UNI)
    forces, w = permanent_exact_reference(
        bridge, veh.positions, 100e3, 0.0, 3000.0, 3e6, 0.0, 50.0, res.time
    )
    assert res.max_displacement == pytest.approx(np.abs(w).max(), rel=1e-3)
    assert np.abs(res.contact_forces - forces).max() < 5e-3 * 100e3
    assert res.extra["lift_off_duration"] == 0.0


@pytest.mark.slow
def test_random_rail_agrees_with_exact_reference():
    """Irregular rail under the train from t = 0 (both start quasi-statically on the rail):
    unilateral contact against the independent permanent-contact reference with V r', V^2 r''."""
    from trainbridge.track import random_profile

    bridge = Bridge(span=12.0, mass_per_length=12000.0, frequency=8.0, damping=0.02)
    veh = sim_vehicle([0.0, 3.0], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    prof = random_profile("german-high", seed=2, wavelengths=(3.0, 30.0), start=-50.0, length=400.0)
    res = U.simulate(bridge, veh, 70.0, AnalysisOptions(contact="unilateral", track=prof))
    forces, w = permanent_exact_reference(
        bridge, veh.positions, 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4, 70.0, res.time, profile=prof
    )
    assert res.max_displacement == pytest.approx(np.abs(w).max(), rel=1e-3)
    ref_f = U.lowpass(forces, res.stats["time_step"], U.DEFAULT_FILTER_HZ)
    t = res.time[:, None]
    far = (np.abs(t - veh.positions / 70.0) > 0.1) & (
        np.abs(t - (veh.positions + bridge.span) / 70.0) > 0.1
    )
    assert np.where(far, np.abs(res.filtered_forces - ref_f), 0.0).max() < 3e-3 * 150e3


# ---------------------------------------------------------------------------
# the fast kernel's shortcuts (benchmarks/bench_contact.py) against plain linear algebra
# ---------------------------------------------------------------------------
def test_dense_group_operators_reproduce_a_newmark_step():
    """The kernel's vehicle update, dense per-group K_hat^-1 M, K_hat^-1 C, K_hat^-1 B, against one
    Newmark average-acceleration step solved directly: K_hat u' = M (a0 u + a2 v + a)
    + C (a1 u + v) + B f, K_hat = K + a1 C + a0 M (Hughes 2000, §9.1), on the Eurostar DIM."""
    from trainbridge.solvers import _unilateral_kernels as K
    from trainbridge.trains.eurostar import eurostar_dim

    veh = eurostar_dim()
    dt = 3e-4
    prep = U.prepare_vehicle(veh, dt, U.DEFAULT_HERTZ_CONSTANT)
    assert prep.grp_row.size > 2  # several groups (power cars, articulated ensembles)
    a0, a1, a2 = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    rng = np.random.default_rng(5)
    n = veh.n_dofs
    u, v, a = rng.normal(size=(3, n)) * [[1e-3], [1e-2], [1e-1]]
    f = rng.normal(size=veh.n_axles) * 1e4
    khat = veh.stiffness + a1 * veh.damping_matrix + a0 * veh.mass
    rhs = veh.mass @ (a0 * u + a2 * v + a) + veh.damping_matrix @ (a1 * u + v)
    rhs[veh.n_internal :] += f
    ref = np.linalg.solve(khat, rhs)
    perm = prep.perm
    x1 = (a0 * u + a2 * v + a)[perm]
    x2 = (a1 * u + v)[perm]
    y = np.zeros(n)
    ng = prep.grp_row.size - 1
    K._group_predictor(prep.q_off, prep.q1, prep.q2, prep.grp_row, x1, x2, y, 0, ng)
    K._group_forces(prep.h_off, prep.hd, prep.grp_row, prep.grp_axle, f, y, 0, ng)
    out = np.empty(n)
    out[perm] = y
    assert np.abs(out - ref).max() < 1e-10 * np.abs(ref).max()


def test_lagged_wheel_coupling_within_newton_tolerance(monkeypatch):
    """The kernel lags the wheel-wheel coupling through the vehicle (off-diagonal wheel compliance)
    and refreshes it from a bound: Eurostar DIM at 415 km/h against the same passage solved with
    a 1000 times tighter Newton tolerance (contact forces, bridge response)."""
    from trainbridge.trains.eurostar import eurostar_dim

    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    veh = eurostar_dim()
    res = U.simulate(bridge, veh, 415.0 / 3.6, UNI)
    st = res.stats
    assert 0 < st["coupling_refreshes"] < st["steps"]  # the lag is in use and is refreshed
    monkeypatch.setattr(U, "NEWTON_TOLERANCE", 1e-9)
    tight = U.simulate(bridge, veh, 415.0 / 3.6, UNI)
    assert np.abs(res.contact_forces - tight.contact_forces).max() < 1e-4 * veh.loads.min()
    assert np.abs(res.displacement - tight.displacement).max() < 1e-7 * res.max_displacement


def test_newton_jacobian_inverse_matches_lapack():
    """The kernel's inverse of ``I + S D`` (a column at a time) against numpy's LAPACK inverse, on
    matrices of that form (S symmetric positive definite, D >= 0 with zeros: wheels off the rail)
    and on one that needs row exchanges."""
    from trainbridge.solvers._unilateral_kernels import _invert

    rng = np.random.default_rng(7)
    for m in (1, 2, 5, 17, 40):
        b = rng.normal(size=(m, m))
        s = b @ b.T / m + np.eye(m)
        d = rng.uniform(0.0, 50.0, m) * (rng.uniform(size=m) > 0.3)
        a = np.eye(m) + s * d
        inv = np.empty((m + 3, m + 3))
        _invert(a.copy(), inv, m)
        np.testing.assert_allclose(inv[:m, :m], np.linalg.inv(a), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(inv[:m, :m] @ a, np.eye(m), atol=1e-10)
    perm = np.array([[0.0, 2.0, 1.0], [1.0, 0.0, 3.0], [4.0, 1.0, 0.0]])
    inv = np.empty((3, 3))
    _invert(perm.copy(), inv, 3)
    np.testing.assert_allclose(inv @ perm, np.eye(3), atol=1e-14)
