"""numba helpers shared by the travelling-loads kernels: candidate extrema of a sampled output.

Between two samples of an output with exact values and slopes at both ends, the cubic Hermite
interpolant points at the interior extrema (:func:`_hermite2`); the candidates within
:data:`_MARGIN` of the largest estimate are kept (:func:`_prune`) and located on the exact
solution by the kernels that know it between samples.
"""

from __future__ import annotations

import math

from ._compile import njit

_MARGIN = 0.01
"""A Hermite candidate within this fraction of the largest estimate is located exactly
(the Hermite estimates of peaks sampled 6 times per period were within 0.35 % of them)."""
_NEWTON = 3
"""Newton steps at most after the first exact evaluation of a candidate."""
_SETTLED = 2e-13
"""A located extremum is settled when the value still to gain, ``y'^2 / (2 |y''|)`` to second order,
is at most ``1e-13 |y|``: ``y'^2 <= 2e-13 |y y''|``."""
_STORE = 128
"""Candidates kept for exact location at the end of a passage (pruned as the maximum grows)."""


# ---------------------------------------------------------------------------
# Hermite candidates
# ---------------------------------------------------------------------------
@njit(cache=True, inline="always")
def _hermite2(h, y0, m0, y1, m1):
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


@njit(cache=True)
def _prune(S, n, hm):
    """Keep the stored candidates within :data:`_MARGIN` of the estimate ``hm`` of their kind."""
    k = 0
    for c in range(n):
        if S[c, 2] >= (1.0 - _MARGIN) * hm[int(S[c, 3])]:
            if k != c:
                S[k, :] = S[c, :]
            k += 1
    return k
