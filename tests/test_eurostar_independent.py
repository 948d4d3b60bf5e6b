"""The Eurostar DIM of the library against an independent derivation (tests/_eurostar_independent.py).

Case: the paper's Fig. 1 / Fig. 5 bridge (Museros, Castillo-Linares & Alarcón 2004, §1 and §2;
SPEC §7): L = 25 m, m = 22 000 kg/m, n0 = 6 Hz, zeta = 1 %, one mode, Eurostar DIM (paper Fig. 3,
Table 1; SPEC §4) at 415 km/h, paper kinematics (Eq. 5). The independent model has a different DOF
set (every articulated car-body with its own bounce and pitch, the pins imposed by Lagrange
multipliers), computes the contact forces by Newton's law on the wheelset, and is integrated by
SciPy's DOP853 restarted at every axle entry and exit; it shares with the library only the data
columns of Table 1 and the bogie geometry.

Measured when this test was written (library default step 0.96 ms; reference rtol 1e-8, equal to
rtol 1e-10 within 1e-9): contact-force histories on the bridge agree within 3.2e-5 of P,
per-axle minima within 3.5e-5, max displacement 0.0043336 vs 0.0043345 m, max acceleration 4.4588
vs 4.4593 m/s^2; the minimum is on axle 43 (F/P 0.9264) in both, axle 44 next (0.9389). SPEC §8's
example row names axle 44: the paper analyses "the last wheel of a passenger car (wheel number 44)"
(paper §4, Fig. 10), which is a choice of wheel, not the minimum of this passage.
"""

from __future__ import annotations

import _eurostar_independent as ind
import numpy as np
import pytest
from _contract import EUROSTAR_AXLE_LOADS_KN_SPEC

from trainbridge.bridge import Bridge
from trainbridge.solvers.coupled import simulate
from trainbridge.trains import eurostar_data as E
from trainbridge.trains.eurostar import eurostar_dim
from trainbridge.trains.library import eurostar

SPAN, MASS, N0, ZETA = 25.0, 22000.0, 6.0, 0.01
SPEED = 415.0 / 3.6


def _on_bridge(time, positions, span, speed):
    """0 <= x_k <= L up to round-off: the library's own ``PassageResult.on_bridge`` drops an
    axle's exit instant when ``V t - d_k`` comes out a round-off above L, so both sides use this."""
    x = speed * time[:, None] - positions[None, :]
    tol = 1e-9 * span
    return (x >= -tol) & (x <= span + tol)


@pytest.fixture(scope="module")
def fig1():
    bridge = Bridge(span=SPAN, mass_per_length=MASS, frequency=N0, damping=ZETA, modes=1)
    lib = simulate(bridge, eurostar_dim(), SPEED)
    model = ind.eurostar_model()
    ref = ind.passage(model, SPAN, MASS, N0, ZETA, SPEED, rtol=1e-8, atol=1e-12, times=lib.time)
    return lib, ref, model


def test_independent_statics_give_spec_axle_loads():
    """SPEC §4: 153.8 kN x4, 152.1 x2, 141.9 x2, 143.3 x12, 140.5 x2, 111.0 x2 (axles 1-24),
    ensemble 2 as ensemble 1, the last power car as the first, 698.5 t, 386.67 m; the static loads
    come from the KKT statics of the independent model (pins as constraints), not from the lever rule."""
    m = ind.eurostar_model()
    spec = EUROSTAR_AXLE_LOADS_KN_SPEC
    np.testing.assert_allclose(m.loads[:24] / 1e3, spec, atol=0.05)
    np.testing.assert_allclose(m.loads[24:44], m.loads[4:24], rtol=1e-12)  # ensemble 2
    np.testing.assert_allclose(m.loads[44:], m.loads[:4], rtol=1e-12)  # last power car
    assert m.loads.sum() / 9.81 / 1e3 == pytest.approx(698.5, abs=0.05)
    assert (m.mass[0::2].sum() + m.mw.sum()) / 1e3 == pytest.approx(698.5, abs=0.05)
    assert m.positions.size == 48 and m.positions[-1] == pytest.approx(386.67, abs=0.005)
    lib = eurostar()
    np.testing.assert_allclose(m.positions, lib.positions, atol=1e-9)
    np.testing.assert_allclose(m.loads, lib.loads, rtol=1e-9)
    # the articulated ensembles: 9 bodies, 8 pins each
    assert m.G.shape == (16, m.mass.size)


@pytest.mark.slow
def test_contact_force_histories_agree(fig1):
    lib, ref, _ = fig1
    on = _on_bridge(lib.time, lib.axle_positions, SPAN, SPEED)
    d = np.where(on, (lib.contact_forces - ref["contact_forces"]) / lib.axle_loads, 0.0)
    assert np.abs(d).max() < 2e-4  # measured 3.2e-5
    # off the bridge (rigid track) too: F = P + primary suspension force
    assert np.abs((lib.contact_forces - ref["contact_forces"]) / lib.axle_loads).max() < 2e-4
    np.testing.assert_allclose(lib.displacement, ref["displacement"], atol=2e-3 * 0.00433)
    np.testing.assert_allclose(lib.acceleration, ref["acceleration"], atol=2e-3 * 4.46)


def test_per_axle_minima_and_the_minimum_axle(fig1):
    lib, ref, _ = fig1
    on = _on_bridge(lib.time, lib.axle_positions, SPAN, SPEED)
    lib_min = np.where(on, lib.contact_force_ratios, np.inf).min(axis=0)
    ref_min = np.where(on, ref["contact_forces"] / ref["loads"], np.inf).min(axis=0)
    np.testing.assert_allclose(lib_min, ref_min, atol=2e-4)  # measured 3.5e-5, all 48 axles
    # the library's own per-axle minima (its on-bridge mask): measured 2.4e-5, axle 42
    per = np.array([lib.axle_min_contact_force_ratio(k) for k in range(1, 49)])
    np.testing.assert_allclose(per, ref_min, atol=1e-4)
    row = lib.row()
    assert row["min_contact_force_axle"] == 43 == int(np.argmin(ref_min)) + 1
    # SPEC §8 example row: 0.00433, 4.46, 0.926, 1.072 (three digits)
    assert round(np.abs(ref["displacement"]).max(), 5) == 0.00433
    assert round(np.abs(ref["acceleration"]).max(), 2) == 4.46
    assert round(ref_min.min(), 3) == 0.926 == round(row["min_contact_force_ratio"], 3)
    assert round(np.where(on, ref["contact_forces"] / ref["loads"], -np.inf).max(), 3) == 1.072
    # axle 43 (front wheelset of the last car's rear bogie) is the minimum by a margin far
    # above the discrepancy of the two models; axle 44 is second
    assert ref_min[43] - ref_min[42] > 0.01
    assert int(np.argsort(ref_min)[1]) + 1 == 44
    # Fig. 5 of the paper: oscillations grow towards the rear of the train
    assert ref_min[40:44].min() < ref_min[4:8].min() - 0.03


@pytest.mark.slow
def test_comparison_detects_a_wrong_data_reading(fig1):
    """The tolerances above are tight enough to catch a wrong reading of Table 1: the last bogie
    of each ensemble given the intermediate-car column instead of the last-car one."""
    lib, _, _ = fig1
    cols = [E.FIRST_CAR] + [E.INTERMEDIATE_CAR] * 9
    wrong = ind.eurostar_model(bogie_columns=cols)
    # only the loads of the changed bogies differ; compare F/P over the bridge
    r = ind.passage(wrong, SPAN, MASS, N0, ZETA, SPEED, rtol=1e-6, atol=1e-9, times=lib.time)
    on = _on_bridge(lib.time, lib.axle_positions, SPAN, SPEED)
    d = np.where(on, lib.contact_force_ratios - r["contact_forces"] / r["loads"], 0.0)
    assert np.abs(d).max() > 50 * 2e-4


@pytest.mark.slow
def test_bogie_pitch_sign_is_immaterial():
    """Invariant: reversing the sign of every bogie pitch in the wheel coupling is a relabelling of
    the bogie rotation (the secondary suspension acts at the bogie centre), so forces are equal.
    Short check on the first power car and ensemble (24 axles) over the Fig. 2 bridge, 3 modes."""
    groups = ("power1", "ensemble1")
    a = ind.eurostar_model(groups=groups)
    b = ind.eurostar_model(groups=groups, flip_pitch=True)
    args = (18.7, 11500.0, 7.0, 0.01, 250 / 3.6)
    ra = ind.passage(a, *args, modes=3, rtol=1e-7, atol=1e-10, samples_per_second=2000)
    rb = ind.passage(b, *args, modes=3, rtol=1e-7, atol=1e-10, samples_per_second=2000)
    np.testing.assert_allclose(ra["contact_forces"], rb["contact_forces"], atol=1e-4 * 1.5e5)
    assert ra["min_ratio"].min() < 0.999  # the passage does load the wheels


@pytest.mark.slow
def test_three_modes_fig2_bridge_agree():
    """Multi-mode coupling: the paper's Fig. 2 bridge (L 18.7 m, 11 500 kg/m, n0 7 Hz, zeta 1 %;
    SPEC §7) with 3 modes, Eurostar DIM at 250 km/h. Measured with the Newmark bridge step (0.23 ms):
    F/P within 2.4e-6, acceleration within 1.7e-4 of 1.99 m/s^2; with the exact modal step (the
    default, 1 ms): acceleration history within 1.12e-3 of the peak at the grid points."""
    speed = 250.0 / 3.6
    bridge = Bridge(span=18.7, mass_per_length=11500.0, frequency=7.0, damping=0.01, modes=3)
    lib = simulate(bridge, eurostar_dim(), speed)
    ref = ind.passage(
        ind.eurostar_model(),
        18.7,
        11500.0,
        7.0,
        0.01,
        speed,
        modes=3,
        rtol=1e-8,
        atol=1e-12,
        times=lib.time,
    )
    on = _on_bridge(lib.time, lib.axle_positions, 18.7, speed)
    d = np.where(on, (lib.contact_forces - ref["contact_forces"]) / lib.axle_loads, 0.0)
    assert np.abs(d).max() < 1e-4
    scale = np.abs(ref["acceleration"]).max()
    assert np.abs(lib.acceleration - ref["acceleration"]).max() < 1.5e-3 * scale
    assert lib.min_contact_force_axle == int(np.argmin(ref["min_ratio"])) + 1
