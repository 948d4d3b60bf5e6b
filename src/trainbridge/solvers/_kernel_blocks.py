"""numba building blocks of the travelling-loads kernels (sine and any-shape paths), one copy each.

* the damped free transition of one mode (:func:`free_transition`, :func:`fill_transitions`,
  :func:`damped_frequencies`): ``q'' + 2 zeta omega q' + omega^2 q = 0`` over ``tau``,
  ``[q, q'](tau) = [[p11, p12], [p21, p22]] [q, q'](0)``;
* the cubic Hermite bound of a sampled output over an interval (:func:`hermite_bound`) and its
  interior extrema (:func:`hermite_extrema`, the roots of its derivative);
* the Newton step that locates an extremum on the exact solution (:func:`newton_take`), shared by
  the locators of both paths, which differ only in how they evaluate the solution;
* the store of candidates (:func:`prune`).

Between two samples of an output with exact values and slopes at both ends, the cubic Hermite
interpolant points at the interior extrema; the candidates within :data:`MARGIN` of the largest
estimate are kept and located on the exact solution by the kernels that know it between samples.
All helpers take and return scalars or index arrays in place (no allocation): called from loops
compiled without reference counting.
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit

MARGIN = 0.01
"""A Hermite candidate within this fraction of the largest estimate is located exactly
(the Hermite estimates of peaks sampled 6 times per period were within 0.35 % of them)."""
NEWTON = 3
"""Newton steps at most after the first exact evaluation of a candidate."""
SETTLED = 2e-13
"""A located extremum is settled when the value still to gain, ``y'^2 / (2 |y''|)`` to second order,
is at most ``1e-13 |y|``: ``y'^2 <= 2e-13 |y y''|``."""
STORE = 128
"""Candidates kept for exact location at the end of a passage (pruned as the maximum grows)."""
ZERO = np.int64(0)
"""The integer 0 where a kernel hands it to another kernel: as an argument (the first mode, the
first row) or as the start of a counter it passes on (candidates stored, intervals). numba
compiles a kernel once per type it is called with, and the literal ``0`` is a type of its own:
a ``0`` written at one call and an ``int64`` at another, or a counter typed ``0`` in the first
round of type inference and ``int64`` after its first increment, compile the same kernel twice.
A numpy scalar is an ``int64`` everywhere."""


# ---------------------------------------------------------------------------
# the damped free transition
# ---------------------------------------------------------------------------
@njit(cache=True)
def damped_frequencies(w, z):
    """Damped circular frequencies ``omega sqrt(1 - zeta^2)``."""
    wd = np.empty(w.size)
    for i in range(w.size):
        wd[i] = w[i] * math.sqrt(1.0 - z[i] * z[i])
    return wd


@njit(cache=True, inline="always")
def free_transition(w, z, wd, tau):
    """The damped free transition ``(p11, p12, p21, p22)`` of one mode over ``tau`` (scalars):
    ``e^{-zeta omega tau} [[c + r s, s / omega_d], [-omega^2 s / omega_d, c - r s]]``,
    ``c, s = cos, sin(omega_d tau)``, ``r = zeta omega / omega_d``."""
    e = math.exp(-z * w * tau)
    c = math.cos(wd * tau)
    s = math.sin(wd * tau)
    r = z * w / wd
    return e * (c + r * s), e * s / wd, -w * w * e * s / wd, e * (c - r * s)


@njit(cache=True, _nrt=False)
def fill_transitions(w, z, wd, dt, E):
    """Per mode the damped free transition over ``dt`` into ``E[i, 0:4]``."""
    for i in range(w.size):
        E[i, 0], E[i, 1], E[i, 2], E[i, 3] = free_transition(w[i], z[i], wd[i], dt)


@njit(cache=True, inline="always")
def compose_transitions(A, B, i):
    """``B[i] = A[i] B[i]``: the transition over the sum of both steps (2 x 2 matrices, rows
    ``p11, p12, p21, p22``; the free transitions of one mode commute)."""
    b11, b12, b21, b22 = B[i, 0], B[i, 1], B[i, 2], B[i, 3]
    B[i, 0] = A[i, 0] * b11 + A[i, 1] * b21
    B[i, 1] = A[i, 0] * b12 + A[i, 1] * b22
    B[i, 2] = A[i, 2] * b11 + A[i, 3] * b21
    B[i, 3] = A[i, 2] * b12 + A[i, 3] * b22


# ---------------------------------------------------------------------------
# Hermite bound and candidates
# ---------------------------------------------------------------------------
@njit(cache=True, inline="always")
def hermite_bound(h, y0, m0, y1, m1):
    """Bound of the cubic Hermite interpolant of values ``y0, y1`` and slopes ``m0, m1`` on
    ``[0, h]``: ``max(|y0|, |y1|) + 4/27 h (|m0| + |m1|)`` (the largest of the basis functions
    ``|h00| + |h01| = 1``, ``|h10|, |h11| <= 4/27``). The signal itself adds the interpolation error
    ``h^4/384 max|y''''|``, which the callers add."""
    return max(abs(y0), abs(y1)) + (4.0 / 27.0) * h * (abs(m0) + abs(m1))


@njit(cache=True, inline="always")
def hermite_extrema(h, y0, m0, y1, m1):
    """Interior extrema of the cubic Hermite interpolant on ``[0, h]``.

    Returns ``(n, tau_1, |p(tau_1)|, tau_2, |p(tau_2)|)``, ``n`` (0 to 2) roots of ``p'`` inside.
    """
    a1 = h * m0
    a2 = 3.0 * (y1 - y0) - h * (2.0 * m0 + m1)
    a3 = 2.0 * (y0 - y1) + h * (m0 + m1)
    n = 0
    r1 = 0.0
    v1 = 0.0
    r2 = 0.0
    v2 = 0.0
    if abs(a3) <= 1e-12 * (abs(a1) + abs(a2)):
        if a2 != 0.0:
            r = -a1 / (2.0 * a2)
            if 0.0 < r < 1.0:
                n = 1
                r1 = r * h
                v1 = abs(y0 + r * (a1 + r * (a2 + r * a3)))
        return n, r1, v1, r2, v2
    disc = a2 * a2 - 3.0 * a1 * a3
    if disc < 0.0:
        return 0, r1, v1, r2, v2
    sq = math.sqrt(disc)
    for sgn in (1.0, -1.0):
        r = (-a2 + sgn * sq) / (3.0 * a3)
        if 0.0 < r < 1.0:
            if n == 0:
                r1 = r * h
                v1 = abs(y0 + r * (a1 + r * (a2 + r * a3)))
            else:
                r2 = r * h
                v2 = abs(y0 + r * (a1 + r * (a2 + r * a3)))
            n += 1
    return n, r1, v1, r2, v2


@njit(cache=True, inline="always")
def newton_take(kind, row, y0, y1, y2, y3, y4, tau, h, mx, arg):
    """One step of the locator of an extremum of row ``row`` on the exact solution.

    ``y0 .. y4``: the row's value and its first four time derivatives at ``tau`` in ``[0, h]``;
    kind 0 (deflection) and 2 (twist) seek an extremum of ``y0``, kind 1 (acceleration) of ``y2``.
    The value taken updates ``mx[kind]`` (and ``arg[kind]``, the row, for kinds 0 and 1). Returns
    the next ``tau`` (Newton on the derivative, kept in ``[0, h]``), or ``-1.0`` when settled
    (:data:`SETTLED`) or the curvature vanishes."""
    if kind != 1:
        y, yd, ydd = y0, y1, y2
    else:
        y, yd, ydd = y2, y3, y4
    if abs(y) > mx[kind]:
        mx[kind] = abs(y)
        if kind < 2:
            arg[kind] = row
    if ydd == 0.0 or yd * yd <= SETTLED * abs(y * ydd):
        return -1.0
    return min(max(tau - yd / ydd, 0.0), h)


@njit(cache=True, _nrt=False)
def prune(S, n, hm):
    """Keep the stored candidates (rows of ``S``: column 2 the estimate, column 3 its kind) within
    :data:`MARGIN` of the estimate ``hm`` of their kind, copied element by element (no
    allocation); returns their count."""
    k = 0
    for c in range(n):
        if S[c, 2] >= (1.0 - MARGIN) * hm[int(S[c, 3])]:
            if k != c:
                for j in range(S.shape[1]):
                    S[k, j] = S[c, j]
            k += 1
    return k

