"""Two trains on the exact-maxima solver of one train (same speed, same direction, same shapes).

Reference: both trains' modal histories summed on a fine grid (3000 samples per period of the
fastest component: at most 1 - cos(pi / 3000) = 5.5e-7 low), by the closed form on sine modes
and by each mode's own propagation on a continuous deck, apart from the sweep's kernels. The
rows of the solver are exact maxima (never above the exact ones, below them only by a missed
extremum); the two must agree within 2e-6, where the sampled rows of before (100 per period)
could be up to 4.9e-4 low.
"""

import numpy as np
import pytest
from _two_trains_closed_form import closed_form_maxima_history

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import moving_loads
from trainbridge.solvers import two_trains as tt
from trainbridge.structures import ContinuousBeam
from trainbridge.trains.library import axle_train

SPEEDS = np.array([250.0, 300.0, 350.0]) / 3.6
FINE = 3000


def _reference(structure, first, second, speed, options, closed_form):
    if closed_form:
        h = closed_form_maxima_history(structure, first, second, speed, FINE)
    else:
        h = tt.history(structure, first, second, speed, samples_per_period=FINE)
    return tt.maxima(h, options)


@pytest.mark.parametrize("make, closed_form, offset", [
    (lambda: Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3), True, 30.0),
    (lambda: Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3), True, -12.5),
    (lambda: ContinuousBeam(spans=(12.0, 15.0), mass_per_length=15000.0, bending_stiffness=1.0e10,
                            damping=0.02, modes=3), False, 20.0),
], ids=["sines", "sines-second-first", "continuous"])
def test_rows_against_a_fine_sampled_reference(make, closed_form, offset):
    structure = make()
    first = axle_train("hslm-a1")
    second = tt.SecondTrain(axle_train("hslm-a4"), eccentricity=0.0, offset=offset)
    opts = AnalysisOptions(positions=(0.25, 0.5))
    rows = tt.sweep_rows(structure, first, second, SPEEDS, opts)
    assert [r["train"] for r in rows] == ["hslm-a1 + hslm-a4"] * SPEEDS.size
    for r, s in zip(rows, SPEEDS):
        ref = _reference(structure, first, second, float(s), opts, closed_form)
        for k in ("max_displacement", "max_acceleration"):
            assert r[k] == pytest.approx(ref[k], rel=2e-6), k
            assert r[k] >= ref[k] * (1.0 - 2e-6), k  # never below the exact maxima beyond that
        assert r["max_acceleration_position"] == ref["max_acceleration_position"]


def test_the_same_train_twice_is_twice_the_train():
    """Linearity: the same train on both tracks at offset 0 is one train with doubled loads."""
    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01, modes=3)
    train = axle_train("hslm-a6")
    rows = tt.sweep_rows(b, train, tt.SecondTrain(train, eccentricity=0.0), SPEEDS)
    one = moving_loads.sweep_rows(b, train, SPEEDS)
    for r, o in zip(rows, one):
        assert r["max_acceleration"] == pytest.approx(2.0 * o["max_acceleration"], rel=1e-12)
        assert r["max_displacement"] == pytest.approx(2.0 * o["max_displacement"], rel=1e-12)


def test_opposite_directions_keep_the_summed_histories():
    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01, modes=2)
    first, second = axle_train("hslm-a1"), tt.SecondTrain(axle_train("hslm-a2"), eccentricity=0.0,
                                                          direction="opposite")
    assert tt.one_load_path(b, first, second) is None
    rows = tt.sweep_rows(b, first, second, SPEEDS[:1])
    ref = tt.maxima(tt.history(b, first, second, float(SPEEDS[0])), AnalysisOptions())
    assert rows[0]["max_acceleration"] == ref["max_acceleration"]


def test_the_estimate_of_the_exact_path_is_one_trains_sweep():
    from trainbridge.solvers.cost import moving_loads as ml_cost

    b = Bridge(span=20.0, mass_per_length=15000.0, frequency=5.0, damping=0.01, modes=3)
    first = axle_train("hslm-a1")
    second = tt.SecondTrain(axle_train("hslm-a4"), eccentricity=0.0, offset=10.0)
    merged = tt.one_load_path(b, first, second)
    assert merged.positions.size == first.positions.size + second.train.positions.size
    c = tt.cost(b, first, second, SPEEDS, AnalysisOptions())
    assert c.steps == ml_cost(b, merged, SPEEDS, AnalysisOptions(), False).steps
