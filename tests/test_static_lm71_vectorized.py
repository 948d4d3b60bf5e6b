"""LM71 deflection with every placement of the load group at once equals the placement loop."""

import numpy as np
import pytest

from trainbridge import Bridge
from trainbridge.codes.en1991_2 import (
    LM71_CENTRAL_HALF_WIDTH,
    LM71_DISTRIBUTED,
    LM71_POINT_LOAD,
    LM71_POINT_OFFSETS,
)
from trainbridge.solvers.static import lm71_max_deflection
from trainbridge.structures import ContinuousBeam


def _loop(structure, x_out, resolution=0.05):
    """One placement after the other (the definition: group every 0.05 m, trapezoidal rule)."""
    L = structure.length
    xs = np.linspace(0.0, L, 801)
    wi_pos = np.maximum(structure.influence_deflection(x_out, xs), 0.0)
    a, best = LM71_CENTRAL_HALF_WIDTH, 0.0
    for c in np.arange(-a, L + a + resolution, resolution):
        w = LM71_POINT_LOAD * float(structure.influence_deflection(x_out, c + np.array(LM71_POINT_OFFSETS)).sum())
        outside = (xs < c - a) | (xs > c + a)
        w += LM71_DISTRIBUTED * float(np.trapezoid(np.where(outside, wi_pos, 0.0), xs))
        best = max(best, w)
    return best


@pytest.mark.parametrize("structure, x", [
    (Bridge(span=20.0, mass_per_length=10000.0, bending_stiffness=1.0e10, damping=0.01), 10.0),
    (ContinuousBeam(spans=[24.0] * 3, mass_per_length=15000.0, bending_stiffness=3.2e10, damping=0.01,
                    modes=3), 30.0),
    (ContinuousBeam(spans=[24.0] * 3, mass_per_length=15000.0, bending_stiffness=3.2e10, damping=0.01,
                    modes=3), 6.0),
])
def test_all_placements_at_once_equal_the_loop(structure, x):
    assert lm71_max_deflection(structure, x) == pytest.approx(_loop(structure, x), rel=1e-12)
