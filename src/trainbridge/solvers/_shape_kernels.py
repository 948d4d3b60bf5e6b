"""Numba evaluation of the mode shapes of a :class:`trainbridge.solvers.shapes.ShapeTable`.

Imported only by the numba kernels (numba is loaded lazily). SI units.
"""

from __future__ import annotations

import math

import numpy as np
from ._compile import njit


@njit(cache=True)
def evaluate(x, nm, sine_span, knots, tphi, tdphi, tddphi, phi, dphi, ddphi, need_derivs):
    """``phi_i(x)`` into ``phi`` and, if ``need_derivs``, ``phi_i'``, ``phi_i''`` into ``dphi``, ``ddphi``.

    ``x`` [m] must lie in ``[0, length]`` (the caller tests whether the wheel is on the bridge).
    ``sine_span > 0``: ``a_k sin(n_k pi x / L)`` with the numbers ``n_k = knots[k]`` and the
    amplitudes ``a_k = tphi[0, k]``, by the Chebyshev recurrence over each run of consecutive
    numbers (restarted with two sines and cosines where a run starts); else the cubic Hermite
    table (see :mod:`trainbridge.solvers.shapes`).
    """
    if sine_span > 0.0:
        th = math.pi * x / sine_span
        s1 = math.sin(th)
        c1 = math.cos(th)
        s_prev = 0.0
        c_prev = 1.0
        s = s1
        c = c1
        n_prev = 0.0
        for i in range(nm):
            n = knots[i]
            if n != n_prev + 1.0:  # a new run of mode numbers starts at n
                s = math.sin(n * th)
                c = math.cos(n * th)
                s_prev = math.sin((n - 1.0) * th)
                c_prev = math.cos((n - 1.0) * th)
            a = tphi[0, i]
            phi[i] = a * s
            if need_derivs:
                k = n * math.pi / sine_span
                dphi[i] = a * k * c
                ddphi[i] = -a * k * k * s
            s_new = 2.0 * c1 * s - s_prev
            c_new = 2.0 * c1 * c - c_prev
            s_prev = s
            c_prev = c
            s = s_new
            c = c_new
            n_prev = n
        return
    n = knots.size
    j = np.searchsorted(knots, x, side="right") - 1
    if j < 0:
        j = 0
    if j > n - 2:
        j = n - 2
    h = knots[j + 1] - knots[j]
    t = (x - knots[j]) / h
    t2 = t * t
    h00 = (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t)
    h10 = t * (1.0 - t) * (1.0 - t) * h
    h01 = t2 * (3.0 - 2.0 * t)
    h11 = t2 * (t - 1.0) * h
    for i in range(nm):
        phi[i] = h00 * tphi[j, i] + h10 * tdphi[j, i] + h01 * tphi[j + 1, i] + h11 * tdphi[j + 1, i]
    if need_derivs:
        d00 = (6.0 * t2 - 6.0 * t) / h
        d10 = 3.0 * t2 - 4.0 * t + 1.0
        d01 = (6.0 * t - 6.0 * t2) / h
        d11 = 3.0 * t2 - 2.0 * t
        for i in range(nm):
            dphi[i] = h00 * tdphi[j, i] + h10 * tddphi[j, i] + h01 * tdphi[j + 1, i] + h11 * tddphi[j + 1, i]
            ddphi[i] = d00 * tdphi[j, i] + d10 * tddphi[j, i] + d01 * tdphi[j + 1, i] + d11 * tddphi[j + 1, i]
