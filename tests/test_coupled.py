"""Coupled train-bridge solver (paper Eq. 1-6, SPEC §3): limits, convergence, invariants, benchmarks.

Independent references used here:
* travelling loads: the closed-form modal solution of :mod:`trainbridge.solvers.moving_loads`
  (Duhamel integral of a sine pulse; Fryba, *Vibration of solids and structures under moving
  loads*, 3rd ed. 1999, ch. 1);
* moving masses and the quarter-car SIM: scipy ``solve_ivp`` (DOP853, rtol 1e-10) on the same
  modal equations written out by hand below;
* sprung mass on a beam: the closed-form solution of Yang & Lin (2005), "Vehicle-bridge interaction
  dynamics and potential applications", J. Sound Vib. 284, 205-226: beam under the moving weight
  (small vehicle/bridge mass ratio), undamped vehicle response to the moving contact point;
* quasi-static limit: ``P L^3 / (48 EI)`` (Euler-Bernoulli beam, central point load);
* energy balance of the conservative system (no damping, exact kinematics).
"""

import math

import numpy as np
import pytest
from _contract import ROW_FIELDS_SPEC
from _coupled_states import simulate_with_states
from scipy.integrate import solve_ivp

from trainbridge import Bridge, InputError
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import _coupled_kernels as K
from trainbridge.solvers import coupled
from trainbridge.trains.assembly import Assembly
from trainbridge.trains.sim import sim_train
from trainbridge.units import GRAVITY


def quarter_cars(positions, load=150e3, mw=1900.0, mt=1450.0, k=2.0e6, c=1.2e4, name="sim"):
    """SIM axles with the SPEC §8 train-file example's m_w, m_t, k_p, c_p (load 150 kN)."""
    return sim_train(name, positions, load, mw, mt, k, c)


# -- limits -------------------------------------------------------------------------------------

def test_zero_masses_reproduce_travelling_loads():
    """SIM with no wheel and no sprung mass is the TLM: closed form, 3 modes, 5 axles."""
    from trainbridge.solvers import moving_loads as ml
    bridge = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.02, modes=3)
    veh = sim_train("tlm", [0.0, 3.0, 17.0, 20.0, 37.0], 170e3, 0.0, 0.0, 0.0, 0.0)
    assert veh.n_internal == 0
    speed = 70.0
    res = coupled.simulate(bridge, veh, speed)
    w_ref, a_ref = ml.response(bridge, veh.axles, speed, res.time)
    assert np.allclose(res.contact_forces, veh.loads[None, :])
    assert np.max(np.abs(res.displacement - w_ref)) < 2e-3 * np.max(np.abs(w_ref))
    assert abs(res.max_acceleration - np.max(np.abs(a_ref))) < 5e-3 * np.max(np.abs(a_ref))


def test_long_train_phase_accuracy_against_closed_form():
    """Travelling loads of the whole Eurostar (48 axles, ~25 bridge cycles) at the SIM's default step:
    max acceleration and displacement within 0.2 % of the closed form sampled every 0.1 ms, off
    resonance too (the pre-warped bridge frequencies keep the phase of the free vibration)."""
    from trainbridge.solvers import moving_loads as ml
    from trainbridge.trains.eurostar import eurostar_sim
    from trainbridge.trains.library import eurostar

    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    tr = eurostar()
    veh = sim_train("tlm", tr.positions, tr.loads, 0.0, 0.0, 0.0, 0.0)
    for kmh in (300.0, 360.0, 480.0):
        v = kmh / 3.6
        h = coupled.default_time_step(bridge, eurostar_sim(), v)
        res = coupled.simulate(bridge, veh, v, AnalysisOptions(time_step=h))
        tt = np.linspace(0.0, res.time[-1], int(res.time[-1] / 1e-4) + 1)
        w, a = ml.response(bridge, tr, v, tt)
        assert abs(res.max_acceleration / np.abs(a).max() - 1) < 2e-3, kmh
        assert abs(res.max_displacement / np.abs(w).max() - 1) < 2e-3, kmh


def test_vanishing_masses_tend_to_travelling_loads():
    """Wheel and sprung masses -> 0 (suspension frequency kept): response -> TLM, error ~ mass."""
    from trainbridge.solvers import moving_loads as ml
    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    pos = np.arange(6) * 18.7
    speed = 6.0 * 18.7  # first resonance V = n0 d
    errors = []
    for scale in (1e-1, 1e-2):
        mt = 1450.0 * scale
        k = mt * (2 * math.pi * 5.84) ** 2  # n_t = 5.84 Hz: Eurostar SIM (SPEC §4)
        c = 2 * 0.15 * math.sqrt(k * mt)
        veh = sim_train("s", pos, 150e3, 1900.0 * scale, mt, k, c)
        res = coupled.simulate(bridge, veh, speed, AnalysisOptions(time_step=2.5e-4))
        w_ref, _ = ml.response(bridge, veh.axles, speed, res.time)
        errors.append(np.max(np.abs(res.displacement - w_ref)) / np.max(np.abs(w_ref)))
    assert errors[1] < 0.02
    assert errors[1] < 0.2 * errors[0]  # roughly linear in the mass ratio


def _moving_mass_reference(bridge, mass, load, speed, t_eval, exact=False):
    """solve_ivp of one mode under a moving mass: ``z'' = phi q''`` (paper kinematics) or the exact
    ``z'' = phi q'' + 2 V phi' q' + V^2 phi'' q``."""
    L, mb = bridge.span, bridge.modal_mass
    w, z = bridge.omegas[0], bridge.dampings[0]
    kx = math.pi / L

    def rhs(t, y):
        x = speed * t
        on = 0.0 <= x <= L
        phi = math.sin(kx * x) if on else 0.0
        conv = 0.0
        if exact and on:
            conv = 2 * speed * kx * math.cos(kx * x) * y[1] - speed**2 * kx**2 * phi * y[0]
        qdd = (phi * (load - mass * conv) - mb * (2 * z * w * y[1] + w * w * y[0])) / (mb + mass * phi * phi)
        return [y[1], qdd]

    sol = solve_ivp(rhs, (0.0, t_eval[-1]), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-14,
                    t_eval=t_eval, max_step=(L / speed) / 200)
    return sol.y[0]


def test_stiff_suspension_reproduces_moving_mass():
    """k_p -> infinity: the sprung mass rides rigidly on the wheel. With exact kinematics the SIM
    tends to the exact moving mass; with the paper's kinematics (Eq. 5) a wheel-only mass is the
    paper's moving mass (the sprung mass, tied to the wheel by a spring, always sees the true
    wheel motion, convective terms included)."""
    bridge = Bridge(span=15.0, mass_per_length=5000.0, frequency=4.0, damping=0.01)
    m_w, m_t, P = 4000.0, 6000.0, 120e3
    speed = 30.0
    k = m_t * (2 * math.pi * 160.0) ** 2  # suspension at 160 Hz = 40 n0
    veh = sim_train("stiff", [0.0], P, m_w, m_t, k, 2 * 0.1 * math.sqrt(k * m_t))
    res = coupled.simulate(bridge, veh, speed, AnalysisOptions(kinematics="exact"))
    q_ref = _moving_mass_reference(bridge, m_w + m_t, P, speed, res.time, exact=True)
    assert np.max(np.abs(res.displacement - q_ref)) < 2e-3 * np.max(np.abs(q_ref))
    # the paper's moving mass: all the mass in the wheel, paper kinematics
    wheel_only = sim_train("mass", [0.0], P, m_w + m_t, 0.0, 0.0, 0.0)
    res_p = coupled.simulate(bridge, wheel_only, speed, AnalysisOptions(time_step=2e-4))
    q_p = _moving_mass_reference(bridge, m_w + m_t, P, speed, res_p.time)
    assert np.max(np.abs(res_p.displacement - q_p)) < 2e-3 * np.max(np.abs(q_p))
    # and neither is the travelling load: the mass matters here (mass ratio 0.27)
    q_tlm = _moving_mass_reference(bridge, 0.0, P, speed, res.time)
    assert np.max(np.abs(q_tlm - q_ref)) > 0.05 * np.max(np.abs(q_ref))


@pytest.mark.parametrize("kinematics", ["paper", "exact"])
@pytest.mark.slow
def test_quarter_car_against_solve_ivp_with_two_modes(kinematics):
    """Full SIM (two axles, two modes) against a direct ODE integration, both wheel kinematics."""
    bridge = Bridge(span=20.0, mass_per_length=8000.0, frequency=5.0, damping=0.02, modes=2)
    mw, mt, k, c, P = 1900.0, 2900.0, 2.0e6, 1.5e4, 150e3
    d = np.array([0.0, 12.0])
    veh = sim_train("qc", d, P, mw, mt, k, c)
    V = 45.0
    L, mb = bridge.span, bridge.modal_mass
    om, ze = bridge.omegas, bridge.dampings
    n = np.arange(1, 3)
    kx = n * math.pi / L
    exact = kinematics == "exact"

    def shapes(t):
        x = V * t - d
        on = (x >= 0) & (x <= L)
        A = np.where(on[:, None], np.sin(np.outer(x, kx)), 0.0)
        B = np.where(on[:, None], V * kx * np.cos(np.outer(x, kx)), 0.0) if exact else 0.0 * A
        D = -V * kx * np.where(on[:, None], V * kx * np.sin(np.outer(x, kx)), 0.0) if exact else 0.0 * A
        return A, B, D

    def accelerations(t, y):
        q, qd, zt, ztd = y[0:2], y[2:4], y[4:6], y[6:8]
        A, B, D = shapes(t)
        zw, zwd = A @ q, A @ qd + B @ q
        ztdd = (-c * (ztd - zwd) - k * (zt - zw)) / mt
        conv = 2 * B @ qd + D @ q  # z_w'' = A q'' + conv
        # F = P - mw (A q'' + conv) - mt zt'' ; mb (q'' + ...) = A^T F
        Mq = mb * np.eye(2) + mw * A.T @ A
        f = A.T @ (P - mw * conv - mt * ztdd) - mb * (2 * ze * om * qd + om**2 * q)
        qdd = np.linalg.solve(Mq, f)
        F = P - mw * (A @ qdd + conv) - mt * ztdd
        return qdd, ztdd, F

    def rhs(t, y):
        qdd, ztdd, _ = accelerations(t, y)
        return np.concatenate([y[2:4], qdd, y[6:8], ztdd])

    res = coupled.simulate(bridge, veh, V, AnalysisOptions(position=0.3, kinematics=kinematics))
    sol = solve_ivp(rhs, (0, res.time[-1]), np.zeros(8), method="DOP853", rtol=1e-10, atol=1e-14,
                    t_eval=res.time, max_step=0.002)
    phi = np.sin(n * math.pi * 0.3)
    w_ref = phi @ sol.y[0:2]
    assert np.max(np.abs(res.displacement - w_ref)) < 3e-3 * np.max(np.abs(w_ref))
    # contact forces of both axles while on the bridge
    F_ref = np.array([accelerations(t, sol.y[:, i])[2] for i, t in enumerate(res.time)])
    on = res.on_bridge
    err = np.abs(res.contact_forces - F_ref)[on].max() / P
    assert err < 2e-3
    # the two kinematics differ measurably here (the test can tell them apart)
    if exact:
        paper = coupled.simulate(bridge, veh, V, AnalysisOptions(position=0.3))
        assert np.abs(paper.contact_forces - F_ref)[on].max() / P > 3 * err


def test_static_limit_deflection_and_contact_force():
    """A train creeping over the bridge: midspan deflection = P L^3/(48 EI) and F = P."""
    bridge = Bridge(span=10.0, mass_per_length=10000.0, frequency=8.0, damping=0.02, modes=5)
    P = 100e3
    veh = quarter_cars([0.0], load=P, mw=1000.0, mt=2000.0, k=3e6, c=2e4)
    speed = 0.5
    res = coupled.simulate(bridge, veh, speed)
    i = np.argmin(np.abs(speed * res.time - 5.0))  # axle at midspan
    static = bridge.static_midspan_deflection(P)
    assert abs(res.displacement[i] - static) < 2e-3 * static  # 5 modes: 0.9993 of the exact value
    on = res.on_bridge[:, 0]
    assert np.max(np.abs(res.contact_force_ratios[on, 0] - 1.0)) < 1e-3


def test_static_limit_of_a_dim_car():
    """A conventional DIM car (car-body, two bogies, four wheelsets) creeping over a 3-mode bridge:
    every F = P, and the midspan deflection is the static one of the four axle loads,
    ``sum P a (3 L^2 - 4 a^2) / (48 EI)`` (a = distance of a load to the nearer support)."""
    from trainbridge.trains import eurostar_data as E
    from trainbridge.trains.assembly import conventional_car

    asm = Assembly("car")
    conventional_car(asm, "c", 1.5, E.POWER_CAR)
    veh = asm.build()
    bridge = Bridge(span=30.0, mass_per_length=12000.0, frequency=4.0, damping=0.02, modes=3)
    speed = 0.5
    res = coupled.simulate(bridge, veh, speed)
    L, EI = bridge.span, bridge.stiffness
    # the instant the car is centred on the bridge: axle 1 at L/2 + 8.5 m
    i = np.argmin(np.abs(speed * res.time - (L / 2 + 8.5)))
    x = speed * res.time[i] - veh.positions
    a = np.minimum(x, L - x)
    static = np.sum(veh.loads * a * (3 * L**2 - 4 * a**2)) / (48 * EI)
    assert abs(res.displacement[i] - static) < 3e-3 * static  # 3 modes: ~0.1 % truncation
    on = res.on_bridge
    assert np.max(np.abs(res.contact_force_ratios[on] - 1.0)) < 2e-3


# -- published sprung-mass benchmark --------------------------------------------------------------

def test_sprung_mass_yang_lin_2005_closed_form():
    """Sprung mass (no unsprung mass, no damping) on an undamped simple beam.

    Closed-form solution of Yang & Lin (2005), J. Sound Vib. 284, 205-226, for a small
    vehicle/bridge mass ratio: the beam, first mode, responds to the moving weight ``m_v g``,
    ``q = D/(1 - S^2) [sin(pi V t/L) - S sin(omega_b t)]``, ``D = 2 m_v g L^3 / (pi^4 EI)``,
    ``S = pi V / (L omega_b)``, and the vehicle is an undamped oscillator driven by the contact
    point displacement ``q(t) sin(pi V t / L)``, whose response is a sum of cosines at
    ``2 pi V/L``, ``omega_b -/+ pi V/L`` and ``omega_v`` (re-derived below).
    Parameters chosen here: L 25 m, m 4800 kg/m, EI = 27.5 GPa x 0.175 m^4, V 10 m/s, and a
    1.2 kg, 1.5 Hz oscillator, so that the mass ratio (1e-5) makes the small-mass-ratio
    assumption exact to the tolerance used.
    """
    L, m, EI = 25.0, 4800.0, 27.5e9 * 0.175
    bridge = Bridge(span=L, mass_per_length=m, bending_stiffness=EI, damping=0.0)
    mv = 1.2  # kg: mass ratio mv/(mL) = 1e-5
    kv = mv * (2 * math.pi * 1.5) ** 2  # 1.5 Hz vehicle
    V = 10.0
    veh = sim_train("yang-lin", [0.0], mv * GRAVITY, 0.0, mv, kv, 0.0)
    res, states = simulate_with_states(bridge, veh, V, AnalysisOptions(time_step=1e-3))
    t = res.time
    on = t <= L / V
    wb = bridge.omegas[0]
    wv = math.sqrt(kv / mv)
    D = 2 * mv * GRAVITY * L**3 / (math.pi**4 * EI)
    S = math.pi * V / (L * wb)
    W = math.pi * V / L
    q_ref = D / (1 - S**2) * (np.sin(W * t) - S * np.sin(wb * t))
    assert np.max(np.abs(states[on, 0] - q_ref[on])) < 1e-3 * D
    # contact point: u = D/(1-S^2) [ (1 - cos 2Wt)/2 - S/2 (cos (wb-W)t - cos (wb+W)t) ]
    # undamped oscillator y'' + wv^2 y = wv^2 u, y(0) = y'(0) = 0:
    # each cos(nu t) -> (cos nu t - cos wv t)/(1 - nu^2/wv^2)
    def resp(nu):
        return (np.cos(nu * t) - np.cos(wv * t)) / (1 - (nu / wv) ** 2)

    y_ref = D / (1 - S**2) * (0.5 * (1 - np.cos(wv * t)) - 0.5 * resp(2 * W)
                              - 0.5 * S * (resp(wb - W) - resp(wb + W)))
    zt = states[:, 2]  # state columns: q, q', z_t, z_t'
    assert np.max(np.abs(zt[on] - y_ref[on])) < 2e-3 * np.max(np.abs(y_ref[on]))


# -- DIM -> SIM limit -------------------------------------------------------------------------------

def test_dim_with_soft_secondary_and_point_bogie_inertia_is_the_sim():
    """Paper §1: the SIM is the DIM without car-bodies/secondary suspensions, each bogie as two
    half masses. Soft secondary (k_s -> 0) and bogie inertia m_b (b/2)^2 make the DIM exactly that."""
    import dataclasses

    from trainbridge.trains import eurostar_data as E
    from trainbridge.trains.eurostar import eurostar_dim
    from trainbridge.trains.sim import sim_from_dim

    def soft(col):
        return dataclasses.replace(col, secondary_stiffness=col.secondary_stiffness * 1e-6,
                                   secondary_damping=col.secondary_damping * 1e-6,
                                   bogie_inertia=col.bogie_mass * (col.wheelbase / 2) ** 2)

    cols = {"power": soft(E.POWER_CAR), "first": soft(E.FIRST_CAR),
            "intermediate": soft(E.INTERMEDIATE_CAR), "last": soft(E.LAST_CAR)}
    dim = eurostar_dim(**cols)
    sim = sim_from_dim(dim)
    bridge = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    opts = AnalysisOptions(time_step=1e-3)  # the soft car-bodies would otherwise not set the step
    rd = coupled.sweep_rows(bridge, dim, [415 / 3.6], opts)[0]
    rs = coupled.sweep_rows(bridge, sim, [415 / 3.6], opts)[0]
    assert abs(rd["max_acceleration"] - rs["max_acceleration"]) < 1e-4 * rs["max_acceleration"]
    assert abs(rd["min_contact_force_ratio"] - rs["min_contact_force_ratio"]) < 1e-4
    assert abs(rd["max_contact_force_ratio"] - rs["max_contact_force_ratio"]) < 1e-4
    # and the real DIM is not the SIM (the limit test can fail)
    real = coupled.sweep_rows(bridge, eurostar_dim(), [415 / 3.6], opts)[0]
    assert abs(real["max_acceleration"] - rs["max_acceleration"]) > 1e-2 * rs["max_acceleration"]


# -- convergence ------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fig1():
    return Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)


@pytest.mark.parametrize("model", ["sim", "dim"])
def test_default_step_converged(fig1, model):
    """Halving the default step changes max acceleration by < 0.2 % and F/P by < 0.002 (issue 3)."""
    from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim

    veh = eurostar_dim() if model == "dim" else eurostar_sim()
    # resonance (415) and the speeds of a 250-500 km/h sweep most sensitive to the step (406, 489)
    for kmh in (300.0, 406.0, 415.0, 489.0):
        v = kmh / 3.6
        h = coupled.default_time_step(fig1, veh, v)
        a = coupled.sweep_rows(fig1, veh, [v])[0]
        b = coupled.sweep_rows(fig1, veh, [v], AnalysisOptions(time_step=h / 2))[0]
        assert abs(a["max_acceleration"] - b["max_acceleration"]) < 2e-3 * b["max_acceleration"], kmh
        assert abs(a["min_contact_force_ratio"] - b["min_contact_force_ratio"]) < 2e-3, kmh
        assert abs(a["max_contact_force_ratio"] - b["max_contact_force_ratio"]) < 2e-3, kmh


def test_observed_order_is_two(fig1):
    """Errors at the event times (common to all grids) against a fine reference: slope ~ 2."""
    veh = quarter_cars(np.arange(8) * 18.7, mt=2900.0)
    v = 6.0 * 18.7
    t_end = coupled._t_end(fig1, veh, v)

    def run(h):
        res = coupled.simulate(fig1, veh, v, AnalysisOptions(time_step=h))
        starts, _, _ = K.time_grid(veh.positions, np.array([0.0, fig1.span]), v, t_end, h)
        idx = np.searchsorted(res.time, starts)
        assert np.allclose(res.time[idx], starts, rtol=0, atol=1e-12)
        return res.displacement[idx], res.contact_forces[idx]

    h0 = 2e-3
    w_ref, f_ref = run(h0 / 32)
    hs = [h0, h0 / 2, h0 / 4]
    ew, ef = [], []
    for h in hs:
        w, f = run(h)
        ew.append(np.max(np.abs(w - w_ref)))
        ef.append(np.max(np.abs(f - f_ref)))
    pw = np.polyfit(np.log(hs), np.log(ew), 1)[0]
    pf = np.polyfit(np.log(hs), np.log(ef), 1)[0]
    assert 1.8 < pw < 2.3
    assert 1.8 < pf < 2.3


# -- energy ---------------------------------------------------------------------------------------

def _energy_balance(c):
    bridge = Bridge(span=20.0, mass_per_length=6000.0, frequency=4.0, damping=0.0, modes=2)
    mw, mt, k, P = 2000.0, 3000.0, 4e6, 100e3
    veh = sim_train("e", [0.0], P, mw, mt, k, c)
    V = 50.0
    res, st = simulate_with_states(bridge, veh, V, AnalysisOptions(kinematics="exact", time_step=2e-4))
    t = res.time
    on = (V * t >= 0) & (V * t <= bridge.span)
    t, st, F = t[on], st[on], res.contact_forces[on, 0]
    q, qd = st[:, 0:2], st[:, 2:4]
    zt, ztd = st[:, 4], st[:, 5]
    x = V * t
    phi = bridge.shapes(x)
    dphi = bridge.shape_slopes(x)
    zw = np.sum(phi * q, axis=1)
    zwd = np.sum(phi * qd, axis=1) + V * np.sum(dphi * q, axis=1)
    mb, om = bridge.modal_mass, bridge.omegas
    E = (0.5 * mb * np.sum(qd**2 + (om * q) ** 2, axis=1) + 0.5 * mt * ztd**2 + 0.5 * mw * zwd**2
         + 0.5 * k * (zt - zw) ** 2)
    power = F * V * np.sum(dphi * q, axis=1)
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    return E - P * zw + work, P * np.max(np.abs(zw))


def test_energy_balance_conservative_system():
    """No damping, exact kinematics: E(t) = P z_w(t) - int F V phi'(x) q dt (the work of the static
    load on the wheel and of the traction that keeps V constant), while the axle is on the bridge."""
    balance, scale = _energy_balance(0.0)
    assert np.max(np.abs(balance)) < 1e-3 * scale
    # with suspension damping the same balance goes negative: energy is dissipated
    balance_d, _ = _energy_balance(3e4)
    assert balance_d[-1] < -10 * np.max(np.abs(balance))


# -- API ----------------------------------------------------------------------------------------------

def test_rows_match_simulate_and_contract(fig1):
    veh = quarter_cars([0.0, 3.0, 18.7, 21.7])
    speeds = np.array([200.0, 300.0]) / 3.6
    rows = coupled.sweep_rows(fig1, veh, speeds)
    assert [r["speed_kmh"] for r in rows] == pytest.approx([200.0, 300.0])
    for r, v in zip(rows, speeds):
        assert list(r) == ROW_FIELDS_SPEC  # SPEC §8 + §10, in order
        ref = coupled.simulate(fig1, veh, v).row()
        assert r["train"] == ref["train"]
        for key in r.keys() - {"train"}:
            assert r[key] == pytest.approx(ref[key], rel=1e-12, abs=1e-15), key
        assert r["min_contact_force_ratio_filtered"] == r["min_contact_force_ratio"]
        assert r["lift_off_duration"] == 0.0


def test_progress_callback(fig1):
    veh = quarter_cars([0.0])
    calls = []
    coupled.sweep_rows(fig1, veh, np.linspace(50, 100, 40), progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (40, 40)


def test_bad_time_steps_rejected(fig1):
    veh = quarter_cars([0.0])
    with pytest.raises(InputError) as e:
        coupled.simulate(fig1, veh, 100.0, AnalysisOptions(time_step=0.05))
    assert e.value.field == "analysis.time_step"
    with pytest.raises(InputError) as e:
        coupled.simulate(fig1, veh, 100.0, AnalysisOptions(time_step=1e-9))
    assert e.value.field == "analysis.time_step"
    with pytest.raises(InputError) as e:
        coupled.sweep_rows(fig1, veh, [-1.0])
    assert e.value.field == "speeds"


def test_exact_kinematics_and_smooth_track_profile(fig1):
    """A rail profile: with a rigid-like bridge a quarter car follows r(x) = a sin(2 pi x / lam);
    after the transient the sprung mass has the base-excitation transmissibility amplitude."""

    class Sine:
        def __init__(self, a, lam):
            self.a, self.k = a, 2 * math.pi / lam

        def elevation(self, x):
            return self.a * np.sin(self.k * np.asarray(x))

        def slope(self, x):
            return self.a * self.k * np.cos(self.k * np.asarray(x))

        def curvature(self, x):
            return -self.a * self.k**2 * np.sin(self.k * np.asarray(x))

    stiff = Bridge(span=300.0, mass_per_length=1e7, frequency=50.0, damping=0.01)
    mw, mt, k, c = 1900.0, 2900.0, 2e6, 2 * 0.2 * math.sqrt(2e6 * 2900.0)
    veh = sim_train("qc", [0.0], 150e3, mw, mt, k, c)
    a, lam, V = 1e-3, 20.0, 30.0
    res = coupled.simulate(stiff, veh, V, AnalysisOptions(track=Sine(a, lam), time_step=5e-4))
    w = 2 * math.pi * V / lam
    H = (k + 1j * w * c) / (k - mt * w**2 + 1j * w * c)  # z_t / r, base excitation
    # F - P = -m_w r'' - m_t z_t'' = w^2 a (m_w + m_t H) (complex amplitudes)
    amp_ref = w**2 * a * abs(mw + mt * H)
    late = (res.time > 5.0) & (res.time < 9.5)  # transient gone (zeta_t 0.2), still on the bridge
    dF = res.contact_forces[late, 0] - veh.loads[0]
    amp = 0.5 * (dF.max() - dF.min())
    assert abs(amp - amp_ref) < 5e-3 * amp_ref
