"""The train's forcing table of the general travelling-loads path against the sum over the axles
of the exact shapes, written here with numpy.

With the first axle at ``x``, the modal force per unit modal mass is
``G_i(x) = sum_k P_k phi_i(x - d_k) / M_i`` over the axles on the deck; a passage at speed ``V``
reads ``f = G``, ``f' = V G'``, ``f'' = V^2 G''`` from the table (quintic Hermite cells between the
positions where an axle crosses a support).
"""

from __future__ import annotations

import numpy as np

from trainbridge.solvers import moving_loads as ml
from trainbridge.structures import ContinuousBeam
from trainbridge.trains.library import hslm_a


def _exact(deck, d, P, x):
    """``G``, ``G'``, ``G''`` (3, n, M) at the first-axle positions ``x`` from the exact shapes."""
    m = np.asarray(deck.modal_masses, float)
    out = np.zeros((3, x.size, deck.modes))
    for k in range(d.size):
        xi = x - d[k]
        on = (xi >= 0.0) & (xi <= deck.length)
        for j, f in enumerate((deck.shapes, deck.shape_slopes, deck.shape_curvatures)):
            out[j, on] += P[k] * np.asarray(f(xi[on]), float) / m
    return out


def test_train_table_reproduces_the_sum_over_the_axles_of_the_exact_shapes():
    """Four-span deck, 8 modes, HSLM-A3 (the axles on several spans at once): values within 5e-11,
    first derivatives within 4e-9, second within 2.5e-7 of each mode's largest (measured 7.5e-12,
    3.9e-10, 2.5e-8), read at positions away from the events (an axle on a support, where G' and
    G'' jump)."""
    k = ml._get_general_kernels()
    deck = ContinuousBeam(spans=[24.0] * 4, mass_per_length=15000.0, bending_stiffness=3.0e10,
                          damping=0.01, modes=8)
    train = hslm_a(3)
    d = np.ascontiguousarray(train.positions, float)
    P = np.ascontiguousarray(train.loads, float)
    table = ml.shape_table(deck)
    tr = k.train_table(d, P, *table.arrays())
    events = tr[0]
    rng = np.random.default_rng(3)
    x = np.sort(rng.uniform(events[0], events[-1], 3000))
    gap = np.min(np.abs(x[:, None] - events[None, :]), axis=1)
    x = x[gap > 1e-6]
    V = 1.0
    got = np.zeros((3, x.size, deck.modes))
    F = np.zeros((3, deck.modes))
    for j, xj in enumerate(x):
        k._table_forcing(xj / V, xj / V, V, *tr, 0, F)
        got[:, j] = F
    exact = _exact(deck, d, P, x)
    for j, tol in enumerate((5e-11, 4e-9, 2.5e-7)):
        scale = np.abs(exact[j]).max(axis=0)
        err = np.abs(got[j] - exact[j]).max(axis=0) / scale
        assert err.max() < tol, (j, err)
    # before the first axle enters and after the last one leaves: no forcing
    for xj in (events[0] - 1.0, events[-1] + 1.0):
        k._table_forcing(xj, xj, 1.0, *tr, 0, F)
        assert not F.any()
