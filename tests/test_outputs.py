"""Several output points (`[output] positions`): the row maxima over them equal the largest of
separate single-point runs, and the positions reported are those of the governing runs; one
point gives the SPEC §8 row unchanged (no extra fields)."""

from __future__ import annotations

import numpy as np
import pytest
from _contact_helpers import sim_vehicle

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.rows import ROW_FIELDS
from trainbridge.solvers import coupled
from trainbridge.structures import ContinuousBeam

POS = (0.2, 0.35, 0.5, 0.8)


@pytest.mark.parametrize("contact", ["permanent", "unilateral"])
def test_positions_against_single_point_runs(contact):
    beam = ContinuousBeam(spans=(12.0, 18.0), mass_per_length=15000.0, bending_stiffness=1.5e10,
                          damping=0.02, modes=3)
    v = sim_vehicle(np.arange(4) * 16.0, 150e3, 1800.0, 5000.0, 1.8e6, 2.0e4)
    speeds = [55.0, 75.0]
    multi = coupled.sweep_rows(beam, v, speeds, AnalysisOptions(positions=POS, contact=contact))
    single = [coupled.sweep_rows(beam, v, speeds, AnalysisOptions(position=p, contact=contact)) for p in POS]
    for k, row in enumerate(multi):
        d = [s[k]["max_displacement"] for s in single]
        a = [s[k]["max_acceleration"] for s in single]
        assert row["max_displacement"] == pytest.approx(max(d), rel=1e-12)
        assert row["max_acceleration"] == pytest.approx(max(a), rel=1e-12)
        assert row["max_displacement_position"] == POS[int(np.argmax(d))]
        assert row["max_acceleration_position"] == POS[int(np.argmax(a))]
        assert row["min_contact_force_ratio"] == pytest.approx(single[0][k]["min_contact_force_ratio"], rel=1e-12)


def test_one_position_keeps_the_contract_row():
    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01)
    v = sim_vehicle([0.0, 15.0], 150e3, 1800.0, 5000.0, 1.8e6, 2.0e4)
    row = coupled.sweep_rows(b, v, [60.0], AnalysisOptions(positions=(0.5,)))[0]
    assert tuple(row) == ROW_FIELDS
    assert row == coupled.sweep_rows(b, v, [60.0], AnalysisOptions())[0]
