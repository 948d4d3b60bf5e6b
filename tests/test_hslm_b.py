"""HSLM-B (EN 1991-2 6.4.6.1.1): N forces of 170 kN at uniform spacing d, spans below 7 m.

The standard gives N and d for a span only as a figure, not carried by the library:
the tests check the geometry built from given N and d, the span limit, the case keys, and
the response against the superposed closed form of single moving forces.
"""

from __future__ import annotations

import numpy as np
import pytest

from trainbridge.errors import InputError
from trainbridge.io.case import parse_case
from trainbridge.trains.hslm_b import hslm_b
from trainbridge.trains.library import axle_train


@pytest.mark.parametrize("span, n, d", [(2.0, 10, 3.5), (4.5, 16, 2.9), (6.9, 20, 2.5)])
def test_geometry_of_n_forces_at_uniform_spacing(span, n, d):
    t = hslm_b(span, n, d)
    assert t.n_axles == n
    assert np.allclose(t.positions, [k * d for k in range(n)], rtol=0, atol=1e-12)
    assert np.all(t.loads == 170e3)
    assert t.length == pytest.approx((n - 1) * d)
    assert t.total_load == pytest.approx(n * 170e3)


@pytest.mark.parametrize("span", [7.0, 12.0])
def test_spans_from_7_m_refused(span):
    with pytest.raises(InputError) as err:
        hslm_b(span, 10, 3.0)
    assert err.value.field == "train.name" and "7 m" in err.value.reason


@pytest.mark.parametrize("n", [0, 2.5, True, "10"])
def test_number_of_forces_must_be_a_positive_whole_number(n):
    with pytest.raises(InputError) as err:
        hslm_b(5.0, n, 3.0)
    assert err.value.field == "train.hslm_b_forces"


def test_name_alone_names_what_is_missing():
    with pytest.raises(InputError) as err:
        axle_train("hslm-b")
    assert "hslm_b_forces" in err.value.reason and "span" in err.value.reason


def _case(span, **train):
    return {
        "bridge": {"span": span, "mass_per_length": 8000.0, "frequency": 20.0, "damping": 0.02},
        "train": {"name": "hslm-b", **train},
        "speeds": {"values": [200.0]},
    }


def test_case_passes_the_bridge_length():
    case = parse_case(_case(5.0, hslm_b_forces=14, hslm_b_spacing=3.0))
    (t,) = case.trains
    assert t.name == "hslm-b" and t.n_axles == 14 and t.length == pytest.approx(39.0)
    with pytest.raises(InputError) as err:
        parse_case(_case(8.0, hslm_b_forces=14, hslm_b_spacing=3.0))
    assert err.value.field == "train.name"


def test_case_keys_checked():
    with pytest.raises(InputError) as err:
        parse_case(_case(5.0, hslm_b_forces=14))
    assert "hslm_b_spacing" in err.value.reason
    with pytest.raises(InputError) as err:
        parse_case(_case(5.0, hslm_b_forces=14, hslm_b_spacing="3"))
    assert err.value.field == "train.hslm_b_spacing"
    bad = _case(5.0, hslm_b_forces=14, hslm_b_spacing=3.0)
    bad["train"]["name"] = "hslm-a1"
    with pytest.raises(InputError) as err:
        parse_case(bad)
    assert err.value.field == "train.hslm_b_forces"


def _one_force_mode1(t, P, V, L, m, n0):
    """Mode 1 of an undamped simply supported span under one force P entering at t = 0 (closed
    form: forced response while on the span, free vibration after it leaves)."""
    w, W, M = 2 * np.pi * n0, np.pi * V / L, m * L / 2
    T = L / V
    amp = P / (M * (w**2 - W**2))
    on = (t >= 0.0) & (t <= T)
    q = np.where(on, amp * (np.sin(W * t) - W / w * np.sin(w * t)), 0.0)
    qdd = np.where(on, amp * (-W**2 * np.sin(W * t) + W * w * np.sin(w * t)), 0.0)
    qT = amp * (np.sin(W * T) - W / w * np.sin(w * T))
    vT = amp * (W * np.cos(W * T) - W * np.cos(w * T))
    after = t > T
    s = t - T
    free = qT * np.cos(w * s) + vT / w * np.sin(w * s)
    return np.where(after, free, q), np.where(after, -w**2 * free, qdd)


@pytest.mark.parametrize("n, d, kmh", [(10, 3.5, 126.0), (14, 3.0, 108.0)])
def test_response_is_the_superposed_single_force_closed_form(n, d, kmh):
    """HSLM-B on one undamped sine mode: the rows' maxima at midspan against the sum of the
    closed-form responses to N single forces entering d / V apart, at the resonance
    V = n0 d / 2 (each force enters two periods after the previous one)."""
    L, m, n0 = 5.0, 8000.0, 20.0
    case = parse_case({"bridge": {"span": L, "mass_per_length": m, "frequency": n0, "damping": 0.0},
                       "train": {"name": "hslm-b", "hslm_b_forces": n, "hslm_b_spacing": d},
                       "speeds": {"values": [kmh]}})
    from trainbridge.analysis.sweep import run_case

    row = run_case(case).rows[0]
    V = kmh / 3.6
    t = np.linspace(0.0, ((n - 1) * d + L) / V + 2 / n0, 200001)
    w = np.zeros_like(t)
    a = np.zeros_like(t)
    for k in range(n):
        wk, ak = _one_force_mode1(t - k * d / V, 170e3, V, L, m, n0)
        w += wk
        a += ak
    assert row["max_displacement"] == pytest.approx(np.abs(w).max(), rel=1e-6)
    assert row["max_acceleration"] == pytest.approx(np.abs(a).max(), rel=1e-6)
    # at resonance each force adds to the free vibration the previous ones left: the
    # acceleration grows far above one force's
    _, a1 = _one_force_mode1(t, 170e3, V, L, m, n0)
    assert np.abs(a).max() > 0.8 * n * np.abs(a1).max()
