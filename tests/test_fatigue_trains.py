"""The fatigue trains of EN 1991-2 Annex D and the AVE S-100 against their sources.

Totals, speeds and lengths over buffers: the values the tests of pacril state
(``pacril/test.py``, ``TestECFatigueTrains``, github.com/Gunnstein/pacril); axle
counts counted off EN 1991-2 Annex D Figures D.1-D.12. AVE S-100: CALDINTAV
``trains/ave.def`` (52 lines; its last axle at 393.31 m, loads summed by hand
from the file: 2 x 4214.6 kN).
"""

import json

import numpy as np
import pytest

from trainbridge.trains import fatigue_trains as F
from trainbridge.trains.library import axle_train, library

# pacril/test.py TestECFatigueTrains: total mass [t], speed [km/h], length over buffers [m]
PACRIL_WEIGHTS_T = [663.0, 530.0, 940.0, 510.0, 2160.0, 1431.0, 1035.0, 1035.0, 296.0, 360.0, 1135.0, 1135.0]
PACRIL_SPEEDS = [200.0, 160.0, 250.0, 250.0, 100.0, 100.0, 80.0, 100.0, 120.0, 120.0, 120.0, 100.0]
PACRIL_LENGTHS = [262.10, 281.10, 385.52, 237.60, 270.30, 333.10, 196.50, 212.50, 134.80, 129.60, 198.50, 212.50]
# axles: locomotive + wagons as drawn in Annex D
AXLES = [6 + 12 * 4, 4 + 10 * 4, 4 + 13 * 4 + 4, 4 + 3 + 8 * 2 + 3 + 4, 6 + 15 * 6,
         6 + 9 * 2 + 13 * 4, 6 + 10 * 4, 6 + 20 * 2, 6 * 4, 8 * 4, 6 + 10 * 4, 6 + 20 * 2]


@pytest.mark.parametrize("n", range(1, 13))
def test_fatigue_train_totals_match_pacril(n):
    t = axle_train(f"fatigue-{n}")
    assert t.n_axles == AXLES[n - 1]
    assert t.total_load == pytest.approx(PACRIL_WEIGHTS_T[n - 1] * 10e3, rel=1e-12)  # 10 kN per tonne
    assert F.speed_kmh(f"fatigue-{n}") == PACRIL_SPEEDS[n - 1]
    _, _, over_buffers = F.layout(f"fatigue-{n}")
    assert over_buffers == pytest.approx(PACRIL_LENGTHS[n - 1], abs=1e-9)
    # first to last axle = length over buffers minus the two end overhangs
    veh = F.FATIGUE_TRAINS[n][2]
    assert t.length == pytest.approx(over_buffers - veh[0][1][0] - veh[-1][1][-1], abs=1e-9)


def test_axle_loads_are_ten_kn_per_tonne():
    t = axle_train("fatigue-5")
    assert np.all(t.loads == 225e3)  # 22.5 t axles
    assert set(axle_train("fatigue-12").loads) == {225e3, 250e3}
    assert axle_train("fatigue-10").loads[:4].tolist() == [150e3, 100e3, 100e3, 150e3]


def test_ave_s100_matches_caldintav_file():
    t = axle_train("ave-s100")
    assert t.n_axles == 52
    assert t.length == pytest.approx(393.31)
    assert t.total_load == pytest.approx(8429.2e3)
    assert t.positions[26] == pytest.approx(200.15) and t.loads[0] == 172.1e3


def test_library_lists_them_with_speeds(capsys):
    rows = {r["name"]: r for r in library()}
    assert rows["fatigue-3"]["speed_kmh"] == 250.0 and rows["fatigue-7"]["speed_kmh"] == 80.0
    assert rows["ave-s100"]["axles"] == 52 and rows["hslm-a1"]["speed_kmh"] is None
    from trainbridge.cli import main

    assert main(["trains", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["speed_kmh"] for r in out if r["name"].startswith("fatigue-")] == PACRIL_SPEEDS


def test_unknown_fatigue_train_is_refused():
    from trainbridge.errors import InputError

    with pytest.raises(InputError, match="train.name"):
        axle_train("fatigue-13")
