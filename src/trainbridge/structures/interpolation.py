"""Quintic Hermite interpolation of tabulated mode shapes (values, slopes, curvatures).

The one interpolant of a mode file: :class:`trainbridge.structures.modal.ModalBridge`
evaluates its shapes with it, and the solvers' shape tables
(:mod:`trainbridge.solvers.shapes`, the kernels' evaluation in
:mod:`trainbridge.solvers._shape_kernels`) use the same formula, so every model sees the
same shapes and curvatures.
"""

from __future__ import annotations

import numpy as np


def quintic_hermite(knots, f, df, ddf, x):
    """Quintic Hermite interpolant of values ``f``, slopes ``df``, curvatures ``ddf`` (each (n, M))
    at ``x``.

    Returns ``(value, slope, curvature)``, each of shape ``x.shape + (M,)`` (numpy twin of the
    kernels' evaluation, :func:`trainbridge.solvers._shape_kernels.evaluate`). A double knot
    (left-hand limits, then right-hand ones) is never chosen as an interval.
    """
    x = np.asarray(x, dtype=float)
    j = np.clip(np.searchsorted(knots, x, side="right") - 1, 0, knots.size - 2)
    h = (knots[j + 1] - knots[j])[..., None]
    t = ((x - knots[j])[..., None]) / h
    t2, t3 = t * t, t * t * t
    f0, f1, d0, d1, c0, c1 = f[j], f[j + 1], df[j], df[j + 1], ddf[j], ddf[j + 1]
    a0 = 1 - t3 * (10 - 15 * t + 6 * t2)
    val = (a0 * f0 + (1 - a0) * f1 + h * (t - t3 * (6 - 8 * t + 3 * t2)) * d0
           + h * t3 * (-4 + 7 * t - 3 * t2) * d1
           + h * h * 0.5 * (t2 * (1 - 3 * t + 3 * t2 - t3) * c0 + t3 * (1 - 2 * t + t2) * c1))
    der = (-30 * t2 * (1 - 2 * t + t2) / h * (f0 - f1) + (1 - t2 * (18 - 32 * t + 15 * t2)) * d0
           + t2 * (-12 + 28 * t - 15 * t2) * d1
           + h * 0.5 * (t * (2 - 9 * t + 12 * t2 - 5 * t3) * c0 + t2 * (3 - 8 * t + 5 * t2) * c1))
    cur = (-60 * t * (1 - 3 * t + 2 * t2) / (h * h) * (f0 - f1)
           + t * (-36 + 96 * t - 60 * t2) / h * d0 + t * (-24 + 84 * t - 60 * t2) / h * d1
           + (1 - 9 * t + 18 * t2 - 10 * t3) * c0 + t * (3 - 12 * t + 10 * t2) * c1)
    return val, der, cur
