"""The rest of the verification in the check: end rotations under LM71 and the screened
car-body acceleration of the comfort check.

End rotations are compared with the closed form of a simply supported Euler-Bernoulli span
(each load ``P`` at ``a`` from the end turns it by ``P a (L - a)(2L - a) / (6 L EI)``; a
uniform load over the span by ``q L^3 / 24 EI``), with the LM71 group placed by brute force on
a grid 250 times finer than the check's. The screened comfort value is compared with the
maximum of a sweep of every speed with every mode.
"""

from __future__ import annotations

import numpy as np
import pytest

from trainbridge.analysis import check as chk
from trainbridge.analysis.sweep import sweep
from trainbridge.bridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.structures.continuous import ContinuousBeam


def _theta(a, L, EI):
    a = np.asarray(a, dtype=float)
    return np.where((a >= 0.0) & (a <= L), a * (L - a) * (2.0 * L - a) / (6.0 * L * EI), 0.0)


def _theta_integral(a, L, EI):
    """Antiderivative of ``_theta`` from 0, clipped to the span."""
    a = np.clip(a, 0.0, L)
    return (L * L * a**2 - L * a**3 + a**4 / 4.0) / (6.0 * L * EI)


def _lm71_rotation_closed_form(L, EI):
    q, P, half = 80e3, 250e3, 3.2
    offsets = np.array([-2.4, -0.8, 0.8, 2.4])
    c = np.linspace(-half, L + half, 200_001)
    point = P * _theta(c[:, None] + offsets, L, EI).sum(axis=1)
    udl = q * (_theta_integral(L, L, EI) - (_theta_integral(c + half, L, EI) - _theta_integral(c - half, L, EI)))
    return float((point + udl).max())


def test_uniform_load_rotation_integral():
    """The rotation influence line integrates to L^3 / 24 EI (uniform load over the span)."""
    b = Bridge(span=17.0, mass_per_length=11000.0, frequency=5.0, modes=1)
    inf = chk._EndRotationInfluence(b, "entry")
    xs = np.linspace(0.0, b.span, 20001)
    got = np.trapezoid(inf.influence_deflection(0.0, xs), xs)
    assert got == pytest.approx(b.span**3 / (24.0 * b.stiffness), rel=1e-7)


@pytest.mark.parametrize("span, frequency", [(8.0, 15.0), (20.0, 4.0), (40.0, 2.5)])
def test_lm71_end_rotation_simply_supported(span, frequency):
    b = Bridge(span=span, mass_per_length=12000.0, frequency=frequency, modes=1)
    ref = _lm71_rotation_closed_form(span, b.stiffness)
    got = chk.lm71_end_rotations(b)
    assert got["entry"] == pytest.approx(ref, rel=2e-5)
    assert got["exit"] == pytest.approx(ref, rel=2e-5)  # symmetric span
    assert chk.lm71_end_rotations(b, 1.3)["entry"] == pytest.approx(1.3 * got["entry"], rel=1e-12)


def test_lm71_end_rotation_one_span_continuous_beam():
    """A one-span pinned ContinuousBeam is the same simply supported span."""
    EI = 3.0e10
    beam = ContinuousBeam(spans=[15.0], mass_per_length=12000.0, bending_stiffness=EI, damping=0.02, modes=3)
    ref = _lm71_rotation_closed_form(15.0, EI)
    got = chk.lm71_end_rotations(beam)
    assert got["entry"] == pytest.approx(ref, rel=1e-4)


def test_end_rotation_two_span_continuous_beam():
    """Two equal continuous spans: a uniform load on the first span gives the support moment
    M_B = q L^2 / 16 (three-moment equation), so the end turns by q L^3 / 24 EI - M_B L / 6 EI
    = q L^3 / 32 EI; on the second span only by - M_B L / 6 EI = - q L^3 / 96 EI. The
    distributed part of LM71 covers the first span (where the influence line is positive)."""
    EI, L = 2.0e10, 20.0
    beam = ContinuousBeam(spans=[L, L], mass_per_length=12000.0, bending_stiffness=EI, damping=0.02, modes=4)
    inf = chk._EndRotationInfluence(beam, "entry")
    xs = np.linspace(0.0, 2.0 * L, 40001)
    theta = inf.influence_deflection(0.0, xs)
    assert np.trapezoid(np.maximum(theta, 0.0), xs) == pytest.approx(L**3 / (32.0 * EI), rel=1e-6)
    assert np.trapezoid(np.minimum(theta, 0.0), xs) == pytest.approx(-(L**3) / (96.0 * EI), rel=1e-6)
    rot = chk.lm71_end_rotations(beam)
    assert rot["entry"] == pytest.approx(rot["exit"], rel=1e-6)  # symmetric deck
    # at least the distributed load on the first span, at most that plus the four point loads
    # at the largest ordinate of the influence line
    assert (80e3 * (L**3 / (32.0 * EI) - 6.4 * theta.max()) < rot["entry"]
            < 80e3 * L**3 / (32.0 * EI) + 1e6 * theta.max())


def test_end_rotation_in_the_result():
    """Through check: LM71 x Phi_2 rotation in the info and in the "not checked" entry that the
    report prints (tests/test_check_extended.py renders that report)."""
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    r = chk.check(bridge=b, line_speed=200 / 3.6, deck="prestressed-concrete", track="ballasted",
                  speed_step_kmh=40.0, history=False)
    rot = r.info["lm71_end_rotations"]
    phi = r.info["phi2"]
    assert rot["entry"] == pytest.approx(phi * _lm71_rotation_closed_form(15.0, b.stiffness), rel=2e-5)
    entry = next(why for name, _, why in r.info["not_applicable"] if name == "end rotations")
    assert f"{rot['entry']:.4g} rad" in entry and "no verdict" in entry
    assert "end_rotation" not in [c.name for c in r.checks]  # no limit: no verdict


def test_comfort_screen_keeps_the_modes_below_the_vehicle_frequency():
    b = Bridge(span=20.0, mass_per_length=12000.0, frequency=4.0, modes=3, damping=0.015)
    s = chk.comfort_screen_structure(b, 12.5)
    assert s.modes == 1 and s.frequencies[0] == pytest.approx(4.0)
    assert chk.comfort_screen_structure(b, 40.0) is None  # every mode below: nothing to screen
    assert chk.comfort_screen_structure(b.replace(modes=1), 12.5) is None


@pytest.mark.slow
def test_comfort_screened_equals_full_sweep(monkeypatch):
    """The screened b_v is the maximum of the sweep of every speed with every mode (same
    passages, so equal to rounding); with a tolerance that nothing meets, every speed is
    recomputed with every mode and the result is the same."""
    b = Bridge(span=20.0, mass_per_length=12000.0, frequency=4.0, modes=3, damping=0.015)
    speeds = np.array([250.0, 262.0, 274.0, 286.0]) / 3.6
    opt = AnalysisOptions()
    full = sweep(b, ["eurostar"], speeds, "dim", opt, progress=False)
    bv = np.array([r["max_carbody_acceleration"] for r in full.rows])
    got = chk.comfort_carbody(b, speeds, opt)
    assert got["carbody_acceleration"] == pytest.approx(bv.max(), rel=1e-12)
    assert got["speed_kmh"] == pytest.approx(speeds[bv.argmax()] * 3.6)
    assert got["screen_modes"] == 1 and got["screen_difference"] <= chk.COMFORT_SCREEN_TOLERANCE
    assert got["n_passages"] == speeds.size + got["full_passages"] < 2 * speeds.size
    monkeypatch.setattr(chk, "COMFORT_SCREEN_TOLERANCE", -1.0)
    again = chk.comfort_carbody(b, speeds, opt)
    assert again["full_passages"] == speeds.size
    assert again["carbody_acceleration"] == pytest.approx(bv.max(), rel=1e-12)
