"""Real trains of the library against their public sources; the `trainbridge trains` command.

Expected values are written out from the sources (not read from the library):

* ICE 2 and Talgo 350: IAPF-07 (Ministerio de Fomento 2007), Annex C, C.2, axle
  positions and loads as transcribed in xcfem/xc, IAPF_rail_load_models.py.
* AVE S-103: Goicolea (2014), https://oa.upm.es/43946/, masses as transcribed in
  DanielCanteroNTNU/TTB-2D, TrainProp_AVE_S103_ICE3_Velaro_E_C*.m: per car 2 bogies
  of 3500 kg, 4 wheelsets of 1800 kg, body 47 800 kg (cars 1-3, 6-8) or 41 200 kg
  (cars 4, 5); bogie centres 17.375 m apart, 7.40 m between cars, wheelbase 2.50 m.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from _cli import run_trainbridge

from trainbridge.errors import InputError
from trainbridge.io.case import parse_case
from trainbridge.trains.library import axle_train, library

ICE2_POSITIONS = [
    0.00, 3.00, 11.46, 14.46, 19.31, 21.81, 38.31, 40.81, 45.71, 48.21, 64.71, 67.21,
    72.11, 74.61, 91.11, 93.61, 98.51, 101.01, 117.51, 120.01, 124.91, 127.41, 143.91,
    146.41, 151.31, 153.81, 170.31, 172.81, 177.71, 180.21, 196.71, 199.21, 204.11,
    206.61, 223.11, 225.61, 230.51, 233.01, 249.51, 252.01, 256.91, 259.41, 275.91,
    278.41, 283.31, 285.81, 302.31, 304.81, 309.71, 312.21, 328.71, 331.21, 336.06,
    339.06, 347.52, 350.52,
]  # fmt: skip

SOURCE_FIGURES = {
    # name: (axles, first-to-last axle [m], total load [N])
    "ice2": (56, 350.52, 8 * 195e3 + 48 * 112e3),
    "talgo350": (40, 356.05, 40 * 170e3),
    "ave-s103": (32, 7 * (17.375 + 7.40) + 17.375 + 2.50, (6 * 62000.0 + 2 * 55400.0) * 9.81),
}


@pytest.mark.parametrize("name", sorted(SOURCE_FIGURES))
def test_axle_count_length_and_total_load_match_the_source(name):
    n, length, total = SOURCE_FIGURES[name]
    t = axle_train(name)
    assert t.n_axles == n
    assert t.length == pytest.approx(length, abs=1e-9)
    assert t.total_load == pytest.approx(total, rel=1e-12)
    assert np.all(np.diff(t.positions) > 0.0)


def test_ice2_every_axle_as_printed():
    t = axle_train("ice2")
    assert np.allclose(t.positions, ICE2_POSITIONS, rtol=0, atol=1e-9)
    assert np.all(t.loads[[0, 1, 2, 3, -4, -3, -2, -1]] == 195e3)
    assert np.all(t.loads[4:-4] == 112e3)


def test_talgo350_single_axles_13_14_m_apart_and_symmetric_sets():
    d = axle_train("talgo350").positions
    # IAPF-07 C.2 as printed: first set ends 174.45 m, second starts 181.60 m
    assert d[:5].tolist() == [0.00, 2.65, 11.00, 13.65, 19.13]
    assert d[17:22].tolist() == [163.45, 171.80, 174.45, 181.60, 184.25]
    assert np.allclose(np.diff(d[5:15]), 13.14, atol=1e-9)


def test_ave_s103_axle_loads_from_the_masses():
    t = axle_train("ave-s103")
    heavy = (47800.0 / 2 + 3500.0) / 2 + 1800.0  # kg per axle, cars 1-3 and 6-8
    light = (41200.0 / 2 + 3500.0) / 2 + 1800.0  # cars 4 and 5
    expected = np.repeat([heavy] * 3 + [light] * 2 + [heavy] * 3, 4) * 9.81
    assert np.allclose(t.loads, expected, rtol=1e-14)
    # first car: axles at 0, 2.5 and 17.375 + (0, 2.5)
    assert np.allclose(t.positions[:4], [0.0, 2.5, 17.375, 19.875], atol=1e-12)


def test_real_trains_run_from_a_case_and_refuse_interaction_models():
    base = {
        "bridge": {"span": 20.0, "mass_per_length": 15000.0, "frequency": 5.0, "damping": 0.02},
        "train": {"name": ["ice2", "talgo350", "ave-s103"]},
        "speeds": {"values": [250.0]},
    }
    case = parse_case(base)
    assert case.train_names == ["ice2", "talgo350", "ave-s103"]
    with pytest.raises(InputError) as err:
        parse_case({**base, "train": {"name": "ice2", "model": "dim"}})
    assert err.value.field == "train.name"


def test_library_lists_every_builtin_train_with_its_source():
    rows = {r["name"]: r for r in library()}
    assert {"eurostar", "hslm-a1", "hslm-a10", "ice2", "talgo350", "ave-s103"} <= set(rows)
    assert "hslm-b" not in rows  # span dependent: given with its span (documented)
    assert rows["hslm-a4"]["axles"] == 2 * 15 + 14  # EN 1991-2 Annex E: 2N + 14
    assert rows["hslm-a4"]["length"] == pytest.approx((15 + 2) * 21.0 + 37.525)
    assert all(r["source"] for r in rows.values())


def test_cli_trains_json_and_table():
    out = run_trainbridge("trains", "--json")
    assert out.returncode == 0, out.stderr
    rows = json.loads(out.stdout)
    assert all(set(r) == {"name", "axles", "length", "total_load", "source", "speed_kmh"} for r in rows)
    ice2 = next(r for r in rows if r["name"] == "ice2")
    assert (ice2["axles"], ice2["length"], ice2["total_load"]) == (56, 350.52, 6936e3)
    table = run_trainbridge("trains")
    assert table.returncode == 0, table.stderr
    assert "[kN]" in table.stdout and "[m]" in table.stdout and "talgo350" in table.stdout
    assert "hslm-b" in table.stdout
