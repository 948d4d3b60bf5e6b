"""A passage case of a study with ``output.positions`` gives the maxima over all the points.

Regression: the case's row came from the passage's time histories, those of the first
point only, so a study of a continuous deck read at [0.15, 0.5, 0.85] reported the first
point silently (30 % low in the acceleration of a three-span deck on elastic piers). The
expected values here are the single-point cases computed one by one, each its own passage.
"""

from __future__ import annotations

import pytest

from trainbridge.analysis.study import passage_case

BASE = {
    "bridge.type": "continuous",
    "bridge.spans": [20.0, 25.0, 20.0],
    "bridge.mass_per_length": [12000.0, 14000.0, 12000.0],
    "bridge.bending_stiffness": [2.4e10, 3.0e10, 2.4e10],
    "bridge.supports": ["pinned", 1.2e9, 1.2e9, "pinned"],
    "bridge.modes": 3,
    "bridge.damping": 0.02,
    "train.name": "eurostar",
    "speed_kmh": 300.0,
}
POINTS = [0.1538, 0.5, 0.8462]


def test_several_output_points_give_the_maxima_over_them():
    single = [passage_case.run({**BASE, "output.position": p}) for p in POINTS]
    row = passage_case.run({**BASE, "output.positions": POINTS})
    for key in ("max_displacement", "max_acceleration"):
        values = [r[key] for r in single]
        assert max(values) > 1.05 * values[0]  # the first point is not the largest here
        assert row[key] == pytest.approx(max(values), rel=2e-3), key
        assert row[f"{key}_position"] == POINTS[values.index(max(values))]
