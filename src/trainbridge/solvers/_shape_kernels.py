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
    numbers (restarted with two sines and cosines where a run starts); else the quintic Hermite
    interpolant of the table's values, slopes and curvatures (see :mod:`trainbridge.solvers.shapes`).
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
    t3 = t2 * t
    # quintic Hermite basis: values, slopes (times h), curvatures (times h^2) at both knots
    a0 = 1.0 - t3 * (10.0 - 15.0 * t + 6.0 * t2)
    a1 = h * (t - t3 * (6.0 - 8.0 * t + 3.0 * t2))
    a2 = h * h * 0.5 * t2 * (1.0 - 3.0 * t + 3.0 * t2 - t3)
    b0 = 1.0 - a0
    b1 = h * t3 * (-4.0 + 7.0 * t - 3.0 * t2)
    b2 = h * h * 0.5 * t3 * (1.0 - 2.0 * t + t2)
    for i in range(nm):
        phi[i] = (a0 * tphi[j, i] + a1 * tdphi[j, i] + a2 * tddphi[j, i]
                  + b0 * tphi[j + 1, i] + b1 * tdphi[j + 1, i] + b2 * tddphi[j + 1, i])
    if need_derivs:
        c0 = -30.0 * t2 * (1.0 - 2.0 * t + t2) / h
        c1 = 1.0 - t2 * (18.0 - 32.0 * t + 15.0 * t2)
        c2 = h * 0.5 * t * (2.0 - 9.0 * t + 12.0 * t2 - 5.0 * t3)
        c4 = t2 * (-12.0 + 28.0 * t - 15.0 * t2)
        c5 = h * 0.5 * t2 * (3.0 - 8.0 * t + 5.0 * t2)
        e0 = -60.0 * t * (1.0 - 3.0 * t + 2.0 * t2) / (h * h)
        e1 = t * (-36.0 + 96.0 * t - 60.0 * t2) / h
        e2 = 1.0 - 9.0 * t + 18.0 * t2 - 10.0 * t3
        e4 = t * (-24.0 + 84.0 * t - 60.0 * t2) / h
        e5 = t * (3.0 - 12.0 * t + 10.0 * t2)
        for i in range(nm):
            f0 = tphi[j, i]
            f1 = tphi[j + 1, i]
            dphi[i] = (c0 * (f0 - f1) + c1 * tdphi[j, i] + c2 * tddphi[j, i]
                       + c4 * tdphi[j + 1, i] + c5 * tddphi[j + 1, i])
            ddphi[i] = (e0 * (f0 - f1) + e1 * tdphi[j, i] + e2 * tddphi[j, i]
                        + e4 * tdphi[j + 1, i] + e5 * tddphi[j + 1, i])
