"""LM71 deflection: every placement of the load group at once, the 80 kN/m integrated exactly to
the edges of the central zone, against placements one by one with adaptive quadrature."""

import numpy as np
import pytest
from scipy.integrate import quad

from trainbridge import Bridge
from trainbridge.codes.en1991_2 import (
    LM71_CENTRAL_HALF_WIDTH,
    LM71_DISTRIBUTED,
    LM71_POINT_LOAD,
    LM71_POINT_OFFSETS,
)
from trainbridge.solvers.static import lm71_max_deflection
from trainbridge.structures import ContinuousBeam


def _by_quadrature(structure, x_out, nodes, resolution=0.05, best_of=40):
    """The group every 0.05 m; for the ``best_of`` placements of largest point-load deflection the
    distributed load outside the central zone by scipy's adaptive quadrature of the positive part
    of the influence line (supports as break points)."""
    L = structure.length
    a = LM71_CENTRAL_HALF_WIDTH
    centres = np.arange(-a, L + a + resolution, resolution)
    points = LM71_POINT_LOAD * structure.influence_deflection(
        x_out, centres[:, None] + np.array(LM71_POINT_OFFSETS)[None, :]).sum(axis=1)

    def positive(s):
        return max(float(structure.influence_deflection(x_out, s)), 0.0)

    def integral(lo, hi):
        inner = [p for p in nodes if lo < p < hi]
        return quad(positive, lo, hi, points=inner or None, limit=200, epsabs=1e-16)[0] if hi > lo else 0.0

    whole = integral(0.0, L)
    best = 0.0
    for i in np.argsort(points)[-best_of:]:
        c = centres[i]
        best = max(best, points[i] + LM71_DISTRIBUTED * (whole - integral(max(c - a, 0.0), min(c + a, L))))
    return best


@pytest.mark.parametrize("structure, nodes, x", [
    (Bridge(span=20.0, mass_per_length=10000.0, bending_stiffness=1.0e10, damping=0.01), [0.0, 20.0], 10.0),
    (Bridge(span=20.0, mass_per_length=10000.0, bending_stiffness=1.0e10, damping=0.01), [0.0, 20.0], 5.0),
    (ContinuousBeam(spans=[24.0] * 3, mass_per_length=15000.0, bending_stiffness=3.2e10, damping=0.01,
                    modes=3), [0.0, 24.0, 48.0, 72.0], 30.0),
    (ContinuousBeam(spans=[24.0] * 3, mass_per_length=15000.0, bending_stiffness=3.2e10, damping=0.01,
                    modes=3), [0.0, 24.0, 48.0, 72.0], 6.0),
    (ContinuousBeam(spans=[24.0] * 8, mass_per_length=15000.0, bending_stiffness=3.2e10, damping=0.01,
                    modes=2), list(np.arange(0.0, 193.0, 24.0)), 100.0),
])
def test_all_placements_at_once_equal_placements_by_quadrature(structure, nodes, x):
    assert lm71_max_deflection(structure, x) == pytest.approx(_by_quadrature(structure, x, nodes), rel=1e-6)
