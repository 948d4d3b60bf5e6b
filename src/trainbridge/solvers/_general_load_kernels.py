"""numba kernels of the travelling-loads solver for any mode shapes (see
:mod:`trainbridge.solvers.moving_loads`; the maxima follow the rules stated in
:mod:`trainbridge.solvers._sine_load_kernels`).

Between two samples (and events: every axle crossing every support, where the shapes have
kinks and the forcing a slope jump) the modal force per unit modal mass ``f_i`` is replaced by
its quintic Hermite interpolant in time from the exact values, slopes and curvatures
``f_i = sum_k P_k phi_i(x_k) / M_i``, ``f_i' = V sum_k P_k phi_i'(x_k) / M_i``,
``f_i'' = V^2 sum_k P_k phi_i''(x_k) / M_i`` at both ends (interpolation error
``h^6/46080 max|f_i^(6)|``, against ``h^4/384 max|f_i''''|`` of the cubic: for the same bound
the step is 5.2 times longer at a forcing tolerance of 1e-7); under that quintic the oscillator
is advanced exactly (polynomial particular solution + damped free vibration). The shapes are
read from a table of values, slopes and curvatures per support-to-support segment,
interpolated by quintic Hermite polynomials (the same axle on the same segment between events:
its forcing is smooth there).

The forcing depends on time only through the train's position ``x = V t``: ``f_i = G_i(x)``,
``f_i' = V G_i'``, ``f_i'' = V^2 G_i''`` with ``G_i(x) = sum_k P_k phi_i(x - d_k) / M_i``. A sweep
therefore tabulates ``G``, ``G'``, ``G''`` once per train (:func:`train_table`: the sum over the
axles at nodes every ``k dx = 0.1``, pieces ending at every event, quintic Hermite cells, error
2e-11 of the forcing), and a passage reads the forcing of all its modes from one cell at any
instant, whatever the number of axles on the structure (a long viaduct carries twenty or more:
summing them at every step was nine tenths of a passage of 16 modes on eight spans).

Speed: the loops are compiled without reference counting (an array handed to a compiled helper
otherwise costs two atomic reference-count operations, which were a third of a passage); the
interpolation basis is written out once per cell read (:func:`_add_cell`).
A sweep builds the train's table once (:func:`train_table`) and calls
:func:`general_passage_maxima` once per speed; it releases the GIL, so the speeds run on Python
threads from the one compiled body.
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit
from ._kernel_blocks import (
    MARGIN,
    NEWTON,
    STORE,
    ZERO,
    compose_transitions,
    damped_frequencies,
    fill_transitions,
    free_transition,
    hermite_bound,
    hermite_extrema,
    newton_take,
    prune,
)

_SHORT = 0.1
"""Any shapes: modes with ``omega h`` below this over an interval ``h`` are advanced by the Taylor
series (:func:`_taylor_state`), where the polynomial particular solution is ill-conditioned."""
_TAYLOR = 16
"""Terms of that series."""
_LOW = 2.0
"""Modes up to this times the lowest frequency set the coarse grid with the forcing's step; the
others are bounded by their amplitudes there (:func:`general_passage_maxima`)."""
_SPLIT = 2
"""The coarse grid applies when the fine one has at least this many points per coarse one."""
_COARSE_FORCING = 1.0
"""The coarse grid's step is at most this fraction of the low modes' forcing step."""
_NC = 6
"""Coefficients of the forcing polynomial in time (quintic)."""
_CW = 2 + 2 * _NC
"""Per mode in a stored candidate: q0, qd0, the forcing's and the particular part's coefficients."""
_AT_START, _GIVEN, _COMPUTE = np.int64(0), np.int64(1), np.int64(2)
"""The free transition of :func:`_poly_state`: none (``tau = 0``), given, computed there
(``int64`` scalars, not literals: one compilation, see :data:`_kernel_blocks.ZERO`)."""
_TRAIN_CELLS = 2.0
"""A cell of the train's forcing table is at most this many cells of the shape table (``k dx``
0.1 against 0.05: quintic Hermite error ``(k dx)^6 / 46080 = 2e-11`` of the forcing)."""

# ---------------------------------------------------------------------------
# the forcing: quintic Hermite in space (tables), quintic Hermite in time
# ---------------------------------------------------------------------------
@njit(cache=True, inline="always")
def _add_cell(r, dx, P, speed, y, m, c, k0, i0, F):
    """Add ``P`` times the quintic Hermite interpolant of the nodal values ``y``, slopes ``m`` and
    curvatures ``c`` (node, mode) on the cell ``k0, k0 + 1`` of length ``dx`` at ``r`` in [0, 1]
    to ``F[0, i]``, its derivative in space times ``speed`` to ``F[1, i]`` and its second
    derivative times ``speed^2`` to ``F[2, i]`` (modes ``i >= i0``)."""
    r2 = r * r
    r3 = r2 * r
    r4 = r3 * r
    r5 = r4 * r
    Pv = P * speed / dx
    Pa = P * (speed / dx) * (speed / dx)
    dx2 = dx * dx
    # values: quintic Hermite basis of (y0, dx m0, dx^2 c0, y1, dx m1, dx^2 c1)
    a3 = 10.0 * r3 - 15.0 * r4 + 6.0 * r5
    a0 = P * (1.0 - a3)
    a1 = P * dx * (r - 6.0 * r3 + 8.0 * r4 - 3.0 * r5)
    a2 = P * dx2 * 0.5 * (r2 - 3.0 * r3 + 3.0 * r4 - r5)
    a4 = P * dx * (-4.0 * r3 + 7.0 * r4 - 3.0 * r5)
    a5 = P * dx2 * 0.5 * (r3 - 2.0 * r4 + r5)
    a3 = P * a3
    # first derivatives (d/dr, times V / dx)
    b3 = 30.0 * r2 - 60.0 * r3 + 30.0 * r4
    b0 = -Pv * b3
    b1 = Pv * dx * (1.0 - 18.0 * r2 + 32.0 * r3 - 15.0 * r4)
    b2 = Pv * dx2 * 0.5 * (2.0 * r - 9.0 * r2 + 12.0 * r3 - 5.0 * r4)
    b4 = Pv * dx * (-12.0 * r2 + 28.0 * r3 - 15.0 * r4)
    b5 = Pv * dx2 * 0.5 * (3.0 * r2 - 8.0 * r3 + 5.0 * r4)
    b3 = Pv * b3
    # second derivatives (d2/dr2, times (V / dx)^2)
    e3 = 60.0 * r - 180.0 * r2 + 120.0 * r3
    e0 = -Pa * e3
    e1 = Pa * dx * (-36.0 * r + 96.0 * r2 - 60.0 * r3)
    e2 = Pa * dx2 * 0.5 * (2.0 - 18.0 * r + 36.0 * r2 - 20.0 * r3)
    e4 = Pa * dx * (-24.0 * r + 84.0 * r2 - 60.0 * r3)
    e5 = Pa * dx2 * 0.5 * (6.0 * r - 24.0 * r2 + 20.0 * r3)
    e3 = Pa * e3
    k1 = k0 + 1
    for i in range(i0, F.shape[1]):
        y0 = y[k0, i]
        m0 = m[k0, i]
        c0 = c[k0, i]
        y1 = y[k1, i]
        m1 = m[k1, i]
        c1 = c[k1, i]
        F[0, i] += a0 * y0 + a1 * m0 + a2 * c0 + a3 * y1 + a4 * m1 + a5 * c1
        F[1, i] += b0 * y0 + b1 * m0 + b2 * c0 + b3 * y1 + b4 * m1 + b5 * c1
        F[2, i] += e0 * y0 + e1 * m0 + e2 * c0 + e3 * y1 + e4 * m1 + e5 * c1


@njit(cache=True, _nrt=False)
def _forcing(t, tm, speed, positions, loads, first, seg_a, seg_b, seg_dx, seg_n, seg_off,
             tab_phi, tab_dphi, tab_ddphi, i0, F):
    """``F[0, i], F[1, i], F[2, i]``, modes ``i >= i0``: modal force per unit modal mass at ``t`` and its
    first two time derivatives, summed over the axles, every axle read on the segment holding it
    at ``tm`` (one-sided values at an event). ``first``: the first axle that may be on the
    structure at ``tm``; returns the updated value.

    ``tab_phi``, ``tab_dphi``, ``tab_ddphi`` (node, mode): shape values, slopes and curvatures
    divided by ``M_i``; between nodes the quintic Hermite interpolant and its derivatives."""
    M = F.shape[1]
    for i in range(i0, M):
        F[0, i] = 0.0
        F[1, i] = 0.0
        F[2, i] = 0.0
    nseg = seg_a.size
    length = seg_b[nseg - 1]
    n_ax = positions.size
    while first < n_ax and speed * tm - positions[first] > length:
        first += 1
    k = first
    while k < n_ax:
        xm = speed * tm - positions[k]
        if xm < seg_a[0]:
            break
        s = 0
        while s < nseg - 1 and xm > seg_b[s]:
            s += 1
        dx = seg_dx[s]
        u = (speed * t - positions[k] - seg_a[s]) / dx
        c = int(u)
        if c < 0:
            c = 0
        elif c > seg_n[s] - 1:
            c = seg_n[s] - 1
        _add_cell(u - c, dx, loads[k], speed, tab_phi, tab_dphi, tab_ddphi, seg_off[s] + c, i0, F)
        k += 1
    return first


@njit(cache=True)
def train_table(positions, loads, seg_a, seg_b, seg_dx, seg_n, seg_off, tab_phi, tab_dphi,
                tab_ddphi):
    """The train's modal forcing as a function of its position, tabulated once for every speed.

    With the first axle at ``x`` (``x = V t``), ``G_i(x) = sum_k P_k phi_i(x - d_k) / M_i``, and
    the forcing of a passage at speed ``V`` is ``f_i = G_i``, ``f_i' = V G_i'``,
    ``f_i'' = V^2 G_i''``. ``G`` is smooth between the positions where an axle crosses a support
    (``d_k + x_s``: the pieces, whose ends are the passage's events); each piece is cut into equal
    cells of at most :data:`_TRAIN_CELLS` cells of the shape table, its nodes hold ``G``, ``G'``,
    ``G''`` summed from the shape table (one-sided at the piece's ends) and the cells are read by
    quintic Hermite polynomials (error ``(k dx)^6 / 46080 = 2e-11`` of the forcing at
    ``k dx = 0.1``). Positions closer than ``1e-9`` of a cell are one event.

    Returns ``(tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf)``: the pieces' ends (pieces + 1)
    [m], per piece its cell [m], cell count and first node; per node and mode ``G``, ``G'``,
    ``G''``."""
    M = tab_phi.shape[1]
    n_sup = seg_a.size + 1
    xs = np.empty(positions.size * n_sup)
    for k in range(positions.size):
        for s in range(n_sup):
            xs[k * n_sup + s] = positions[k] + (seg_a[s] if s < seg_a.size else seg_b[seg_b.size - 1])
    xs = np.sort(xs)
    dx_max = _TRAIN_CELLS * seg_dx.min()
    tiny = 1e-9 * dx_max
    bx = np.empty(xs.size + 1)
    nb = 0
    for x in xs:
        if nb == 0 or x > bx[nb - 1] + tiny:
            bx[nb] = x
            nb += 1
    if nb < 2:  # no axle: one empty piece over the structure
        bx[0] = seg_a[0]
        bx[1] = seg_b[seg_b.size - 1]
        nb = 2
    npc = nb - 1
    tr_x = bx[:nb].copy()
    tr_dx = np.empty(npc)
    tr_n = np.empty(npc, dtype=np.int64)
    tr_off = np.empty(npc, dtype=np.int64)
    nodes = 0
    for p in range(npc):
        n = max(1, int(math.ceil((tr_x[p + 1] - tr_x[p]) / dx_max - 1e-9)))
        tr_n[p] = n
        tr_dx[p] = (tr_x[p + 1] - tr_x[p]) / n
        tr_off[p] = nodes
        nodes += n + 1
    tr_f = np.zeros((nodes, M))
    tr_df = np.zeros((nodes, M))
    tr_ddf = np.zeros((nodes, M))
    F = np.zeros((3, M))
    first = ZERO  # (an int64 from the start: one compilation of _forcing)
    for p in range(npc):
        xm = 0.5 * (tr_x[p] + tr_x[p + 1])
        for c in range(tr_n[p] + 1):
            x = tr_x[p + 1] if c == tr_n[p] else tr_x[p] + c * tr_dx[p]
            first = _forcing(x, xm, 1.0, positions, loads, first, seg_a, seg_b, seg_dx, seg_n,
                             seg_off, tab_phi, tab_dphi, tab_ddphi, 0, F)
            for i in range(M):
                tr_f[tr_off[p] + c, i] = F[0, i]
                tr_df[tr_off[p] + c, i] = F[1, i]
                tr_ddf[tr_off[p] + c, i] = F[2, i]
    return tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf


@njit(cache=True, _nrt=False)
def _table_forcing(t, tm, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, i0, F):
    """``F[0, i], F[1, i], F[2, i]``, modes ``i >= i0``: the forcing at ``t`` and its first two time
    derivatives read from the train's table (:func:`train_table`) on the piece that holds the
    train at ``tm`` (one-sided values at an event); zero before the first axle enters and after
    the last one leaves."""
    M = F.shape[1]
    for i in range(i0, M):
        F[0, i] = 0.0
        F[1, i] = 0.0
        F[2, i] = 0.0
    npc = tr_dx.size
    xm = speed * tm
    if xm < tr_x[0] or xm >= tr_x[npc]:
        return
    lo = 0
    hi = npc - 1
    while lo < hi:  # the last piece starting at or before xm
        mid = (lo + hi + 1) // 2
        if tr_x[mid] <= xm:
            lo = mid
        else:
            hi = mid - 1
    dx = tr_dx[lo]
    u = (speed * t - tr_x[lo]) / dx
    c = int(u)
    if c < 0:
        c = 0
    elif c > tr_n[lo] - 1:
        c = tr_n[lo] - 1
    _add_cell(u - c, dx, 1.0, speed, tr_f, tr_df, tr_ddf, tr_off[lo] + c, i0, F)


@njit(cache=True, _nrt=False)
def _forcing_ends(at_event, t0, t1, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, F0, F1):
    """The forcing at both ends of ``[t0, t1]`` into ``F0``, ``F1`` (:func:`_table_forcing`, on the
    piece holding the train at mid-interval). Where ``t0`` is no event the previous interval's end
    values are this start's (the same piece at the same instant: the same numbers) and only the
    end is evaluated."""
    tm = 0.5 * (t0 + t1)
    if at_event:
        _table_forcing(t0, tm, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, ZERO, F0)
    else:
        for j in range(3):
            for i in range(F0.shape[1]):
                F0[j, i] = F1[j, i]
    _table_forcing(t1, tm, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, ZERO, F1)


@njit(cache=True, _nrt=False)
def _poly_coefficients(h, F0, F1, w, z, cf, pp, i0):
    """Quintic Hermite forcing ``cf[i, 0:6]`` on ``[0, h]`` from the ends' values and first two
    derivatives, and its particular solution ``pp[i, 0:6]``
    (``omega^2 p_k + 2 zeta omega (k+1) p_(k+1) + (k+2)(k+1) p_(k+2) = c_k``), modes ``i >= i0``."""
    for i in range(i0, w.size):
        c0 = F0[0, i]
        c1 = F0[1, i]
        c2 = 0.5 * F0[2, i]
        d0 = F1[0, i] - (c0 + h * (c1 + h * c2))
        d1 = h * (F1[1, i] - (c1 + 2.0 * h * c2))
        d2 = h * h * (F1[2, i] - 2.0 * c2)
        h3 = h * h * h
        c3 = (10.0 * d0 - 4.0 * d1 + 0.5 * d2) / h3
        c4 = (-15.0 * d0 + 7.0 * d1 - d2) / (h3 * h)
        c5 = (6.0 * d0 - 3.0 * d1 + 0.5 * d2) / (h3 * h * h)
        cf[i, 0] = c0
        cf[i, 1] = c1
        cf[i, 2] = c2
        cf[i, 3] = c3
        cf[i, 4] = c4
        cf[i, 5] = c5
        w2 = w[i] * w[i]
        zw = 2.0 * z[i] * w[i]
        p5 = c5 / w2
        p4 = (c4 - 5.0 * zw * p5) / w2
        p3 = (c3 - 4.0 * zw * p4 - 20.0 * p5) / w2
        p2 = (c2 - 3.0 * zw * p3 - 12.0 * p4) / w2
        p1 = (c1 - 2.0 * zw * p2 - 6.0 * p3) / w2
        p0 = (c0 - zw * p1 - 2.0 * p2) / w2
        pp[i, 0] = p0
        pp[i, 1] = p1
        pp[i, 2] = p2
        pp[i, 3] = p3
        pp[i, 4] = p4
        pp[i, 5] = p5


@njit(cache=True, inline="always")
def _taylor_state(q0, qd0, w, z, c0, c1, c2, c3, c4, c5, tau):
    """Exact ``(q, qd)`` of one mode ``tau`` after ``(q0, qd0)`` under the forcing
    ``c0 + c1 t + ... + c5 t^5``, by the Taylor series of the solution (scalars).

    Used where ``w h <`` :data:`_SHORT`: there the polynomial particular solution loses
    ``1 / (w h)^5`` of its digits to cancellation (an interval of 1e-12 s between two axles at the
    same place gave q ~ 1e9), while the series' terms ``c_k tau^k`` stay of the forcing's size and
    its remainder after :data:`_TAYLOR` terms is below ``(w h)^_TAYLOR / _TAYLOR!`` (< 1e-25)."""
    zw = 2.0 * z * w
    w2 = w * w
    dm2 = q0  # q^(n-2), q^(n-1) as the recursion runs
    dm1 = qd0
    q = q0 + qd0 * tau
    qd = qd0
    fac = 1.0  # tau^(n-1) / (n-1)!
    for n in range(2, _TAYLOR + 2):
        k = n - 2
        if k == 0:
            g = c0
        elif k == 1:
            g = c1
        elif k == 2:
            g = 2.0 * c2
        elif k == 3:
            g = 6.0 * c3
        elif k == 4:
            g = 24.0 * c4
        elif k == 5:
            g = 120.0 * c5
        else:
            g = 0.0
        dn = g - zw * dm1 - w2 * dm2
        qd += fac * tau * dn / (n - 1)
        fac = fac * tau / (n - 1)
        q += fac * tau * dn / n
        dm2 = dm1
        dm1 = dn
    return q, qd


@njit(cache=True, inline="always")
def _free(q0, qd0, w, z, wd, p0, p1, p2, p3, p4, p5, e11, e12, e21, e22, tau):
    """``(q, qd)`` of one mode ``tau`` into an interval: the particular quintic plus the free
    transition ``e`` over ``tau`` of the start's remainder (scalars)."""
    hq = q0 - p0
    hv = qd0 - p1
    p = p0 + tau * (p1 + tau * (p2 + tau * (p3 + tau * (p4 + tau * p5))))
    pd = p1 + tau * (2.0 * p2 + tau * (3.0 * p3 + tau * (4.0 * p4 + tau * 5.0 * p5)))
    return e11 * hq + e12 * hv + p, e21 * hq + e22 * hv + pd


@njit(cache=True, _nrt=False)
def _poly_state(q0, qd0, w, z, wd, cf, pp, tau, E, how, i):
    """Exact ``(q, qd, f, f', f'')`` of mode ``i`` at ``tau`` into the interval from its start
    ``(q0, qd0)`` (scalars).

    ``how``: 0 at ``tau = 0``; 1 with the free transition ``(p11, p12, p21, p22)``
    over ``tau`` given in ``E[i]``; 2 computes it here. Below ``w tau <`` :data:`_SHORT` the
    Taylor series instead (``pp`` unused)."""
    c0, c1, c2, c3, c4, c5 = cf[i, 0], cf[i, 1], cf[i, 2], cf[i, 3], cf[i, 4], cf[i, 5]
    f = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
    fd = c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
    fdd = 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))
    if w[i] * tau < _SHORT:
        q, qd = _taylor_state(q0, qd0, w[i], z[i], c0, c1, c2, c3, c4, c5, tau)
        return q, qd, f, fd, fdd
    if how == _AT_START:
        e11, e12, e21, e22 = 1.0, 0.0, 0.0, 1.0
    elif how == _GIVEN:
        e11, e12, e21, e22 = E[i, 0], E[i, 1], E[i, 2], E[i, 3]
    else:
        e11, e12, e21, e22 = free_transition(w[i], z[i], wd[i], tau)
    q, qd = _free(q0, qd0, w[i], z[i], wd[i], pp[i, 0], pp[i, 1], pp[i, 2], pp[i, 3],
                  pp[i, 4], pp[i, 5], e11, e12, e21, e22, tau)
    return q, qd, f, fd, fdd


@njit(cache=True, _nrt=False)
def _poly_locate_stored(S, k, w, z, wd, R, mx, arg):
    """Newton on the exact derivative for stored candidate ``k`` (row ``S[k]``: tau in ``[0, h]``,
    h, estimate, kind, row, then per mode q0, qd0, the forcing's 6 and the particular part's 6
    coefficients at the interval's start). Every value taken updates ``mx``/``arg``."""
    M = w.size
    tau = S[k, 0]
    h = S[k, 1]
    kind = int(S[k, 3])
    row = int(S[k, 4])
    for _ in range(NEWTON + 1):
        y0 = 0.0
        y1 = 0.0
        y2 = 0.0
        y3 = 0.0
        y4 = 0.0
        for i in range(M):
            b = 5 + _CW * i
            c0, c1, c2 = S[k, b + 2], S[k, b + 3], S[k, b + 4]
            c3, c4, c5 = S[k, b + 5], S[k, b + 6], S[k, b + 7]
            if w[i] * tau < _SHORT:
                q, qd = _taylor_state(S[k, b], S[k, b + 1], w[i], z[i], c0, c1, c2, c3, c4, c5, tau)
            else:
                e11, e12, e21, e22 = free_transition(w[i], z[i], wd[i], tau)
                q, qd = _free(S[k, b], S[k, b + 1], w[i], z[i], wd[i], S[k, b + 8], S[k, b + 9],
                              S[k, b + 10], S[k, b + 11], S[k, b + 12], S[k, b + 13],
                              e11, e12, e21, e22, tau)
            f = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
            fd = c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
            fdd = 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))
            zw = 2.0 * z[i] * w[i]
            w2 = w[i] * w[i]
            qa = f - zw * qd - w2 * q
            qj = fd - zw * qa - w2 * qd
            qs = fdd - zw * qj - w2 * qa
            cc = R[row, i]
            y0 += cc * q
            y1 += cc * qd
            y2 += cc * qa
            y3 += cc * qj
            y4 += cc * qs
        tau = newton_take(kind, row, y0, y1, y2, y3, y4, tau, h, mx, arg)
        if tau < 0.0:
            return


@njit(cache=True, _nrt=False)
def _poly_flush(S, n, w, z, wd, R, mx, arg):
    """Locate the ``n`` stored candidates on the exact solution; returns 0."""
    for k in range(n):
        _poly_locate_stored(S, k, w, z, wd, R, mx, arg)
    return 0


@njit(cache=True, _nrt=False)
def _rows_obs(R, A, ob, n_out):
    """``ob[r, k] = R[r] . A[:, k]`` for the modal derivatives ``A`` (M, 5) that the maxima read:
    ``k`` = 0 to 3 for the output rows (deflection, acceleration and their slopes), 0 and 1 for
    the twist rows (the rest of ``ob`` left as it is)."""
    M = A.shape[0]
    for r in range(R.shape[0]):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        if r < n_out:
            for i in range(M):
                c = R[r, i]
                a0 += c * A[i, 0]
                a1 += c * A[i, 1]
                a2 += c * A[i, 2]
                a3 += c * A[i, 3]
            ob[r, 2] = a2
            ob[r, 3] = a3
        else:
            for i in range(M):
                c = R[r, i]
                a0 += c * A[i, 0]
                a1 += c * A[i, 1]
        ob[r, 0] = a0
        ob[r, 1] = a1


@njit(cache=True, _nrt=False)
def _derivatives(q, qd, f, fd, fdd, w, z, A, i):
    """Modal ``q`` and its first four derivatives of mode ``i`` into ``A[i]`` from the state and
    the forcing with its first two derivatives at the same instant."""
    zw = 2.0 * z[i] * w[i]
    w2 = w[i] * w[i]
    qa = f - zw * qd - w2 * q
    qj = fd - zw * qa - w2 * qd
    A[i, 0] = q
    A[i, 1] = qd
    A[i, 2] = qa
    A[i, 3] = qj
    A[i, 4] = fdd - zw * qj - w2 * qa


@njit(cache=True, _nrt=False)
def _advance(at_event, tc, t1, how, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, w, z,
             wd, Eu, R, n_out, q, qd, F0, F1, cf, pp, A0, A1, pv, ob):
    """One interval ``[tc, t1]`` of the exact recurrence: forcing at its ends, its quintic and
    particular solution (``cf``, ``pp``), modal derivatives at the start (``A0``, right-hand
    limits) and the end (``A1``, left-hand limits) and the rows there (``pv``, ``ob``). ``how``
    as in :func:`_poly_state`. The state ``q, qd`` is left at the start."""
    h = t1 - tc
    _forcing_ends(at_event, tc, t1, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, F0, F1)
    _poly_coefficients(h, F0, F1, w, z, cf, pp, ZERO)
    for i in range(w.size):
        _derivatives(q[i], qd[i], F0[0, i], F0[1, i], F0[2, i], w, z, A0, i)
        qq, qv, _, _, _ = _poly_state(q[i], qd[i], w, z, wd, cf, pp, h, Eu, how, i)
        _derivatives(qq, qv, F1[0, i], F1[1, i], F1[2, i], w, z, A1, i)
    _rows_obs(R, A0, pv, n_out)
    _rows_obs(R, A1, ob, n_out)


@njit(cache=True, _nrt=False)
def _take_samples(pv, ob, n_out, mx, hm, arg):
    """The rows' values at both ends of an interval (exact values) into the maxima and estimates."""
    for r in range(pv.shape[0]):
        for kk in range(2 if r < n_out else 1):
            kind = kk if r < n_out else 2
            for y in (abs(pv[r, 2 * kk]), abs(ob[r, 2 * kk])):
                if y > mx[kind]:
                    mx[kind] = y
                    if kind < 2:
                        arg[kind] = r
                if y > hm[kind]:
                    hm[kind] = y


@njit(cache=True, _nrt=False)
def _candidates(h, pv, ob, n_out, R, mx, hm, arg, S, nst, q0, qd0, cf, pp, toff, hs, w, z, wd):
    """Samples and Hermite candidates of every row over one (sub-)interval of length ``h`` whose
    start and end rows are ``pv`` and ``ob``; a candidate is stored with the start state
    ``q0, qd0`` and the polynomials ``cf, pp`` of its interval (length ``hs``), at ``toff`` plus
    its offset. Returns the store's new count."""
    M = w.size
    _take_samples(pv, ob, n_out, mx, hm, arg)
    for r in range(R.shape[0]):
        for kk in range(2 if r < n_out else 1):
            kind = kk if r < n_out else 2
            jj = 2 * kk
            bound = hermite_bound(h, pv[r, jj], pv[r, jj + 1], ob[r, jj], ob[r, jj + 1])
            if h <= 0.0 or bound < (1.0 - MARGIN) * hm[kind]:
                continue
            nroot, tau1, val1, tau2, val2 = hermite_extrema(h, pv[r, jj], pv[r, jj + 1], ob[r, jj],
                                                      ob[r, jj + 1])
            for c in range(nroot):
                tau = tau1 if c == 0 else tau2
                val = val1 if c == 0 else val2
                if val > hm[kind]:
                    hm[kind] = val
                if val < (1.0 - MARGIN) * hm[kind]:
                    continue
                if nst == STORE:
                    nst = prune(S, nst, hm)
                    if 2 * nst > STORE:  # a steady response keeps them all: locate now
                        nst = _poly_flush(S, nst, w, z, wd, R, mx, arg)
                S[nst, 0] = toff + tau
                S[nst, 1] = hs
                S[nst, 2] = val
                S[nst, 3] = kind
                S[nst, 4] = r
                for i in range(M):
                    b = 5 + _CW * i
                    S[nst, b] = q0[i]
                    S[nst, b + 1] = qd0[i]
                    for k in range(_NC):
                        S[nst, b + 2 + k] = cf[i, k]
                        S[nst, b + 2 + _NC + k] = pp[i, k]
                nst += 1
    return nst


@njit(cache=True)
def general_steps(speed, t_end, h_force_vl, f_free, spp):
    """Uniform steps of a passage: ``h <= h_force_vl / V`` and ``spp`` samples per
    period of the fastest free vibration ``f_free`` [Hz]."""
    h = min(h_force_vl / speed, 1.0 / (spp * f_free))
    return max(int(math.ceil(t_end / h)), 8)


@njit(cache=True, _nrt=False)
def _grid_pass(speed, w, z, wd, R, n_out, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, ev,
               t_end, n_steps, Eu, q, qd, F0, F1, cf, pp, A0, A1, pv, ob, mx, hm, arg, S, rec_every,
               rec):
    """The loop of :func:`general_passage` (no allocation: compiled without reference counting,
    whose atomic operations on every array handed to a helper were a third of a passage);
    returns the count of stored candidates."""
    M = w.size
    dt = t_end / n_steps
    tiny = 1e-9 * dt
    nst = ZERO  # (int64 from the start: one compilation of the kernels it is passed to)
    ie = 0
    tc = 0.0
    for j in range(n_steps):
        t1g = t_end if j == n_steps - 1 else (j + 1) * dt
        while tc < t1g:
            # events closer than tiny to the interval's ends are taken at them: a sliver of an
            # interval would put h ~ 1e-17 into the Hermite coefficients (cancellation)
            at_event = tc == 0.0
            while ie < ev.size and ev[ie] <= tc + tiny:
                ie += 1
                at_event = True
            t1 = t1g
            if ie < ev.size and ev[ie] < t1g - tiny:
                t1 = ev[ie]
            h = t1 - tc
            how = _GIVEN if abs(h - dt) <= 1e-9 * dt else _COMPUTE
            _advance(at_event, tc, t1, how, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf,
                     w, z, wd, Eu, R, n_out, q, qd, F0, F1, cf, pp, A0, A1, pv, ob)
            nst = _candidates(h, pv, ob, n_out, R, mx, hm, arg, S, nst, q, qd, cf, pp, 0.0, h,
                              w, z, wd)
            for i in range(M):
                q[i] = A1[i, 0]
                qd[i] = A1[i, 1]
            tc = t1
        if rec_every > 0 and (j + 1) % rec_every == 0:
            rr = (j + 1) // rec_every
            rec[rr, 0] = ob[0, 0]
            rec[rr, 1] = ob[0, 2]
    return nst


@njit(cache=True)
def _uniform_passage(speed, omegas, zetas, R, n_out, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf,
                     t_end, n_steps, rec_every, rec, res):
    """:func:`general_passage` on the train's forcing table (:func:`train_table`)."""
    M = omegas.size
    nr = R.shape[0]
    w = omegas
    z = zetas
    wd = damped_frequencies(w, z)
    ev = tr_x / speed
    dt = t_end / n_steps
    Eu = np.empty((M, 4))
    fill_transitions(w, z, wd, dt, Eu)
    q = np.zeros(M)
    qd = np.zeros(M)
    F0 = np.zeros((3, M))
    F1 = np.zeros((3, M))
    cf = np.zeros((M, _NC))
    pp = np.zeros((M, _NC))
    A0 = np.zeros((M, 5))
    A1 = np.zeros((M, 5))
    pv = np.zeros((nr, 5))
    ob = np.zeros((nr, 5))
    mx = np.zeros(3)
    hm = np.zeros(3)
    arg = np.zeros(2, dtype=np.int64)
    S = np.zeros((STORE, 5 + _CW * M))
    nst = _grid_pass(speed, w, z, wd, R, n_out, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, ev,
                     t_end, n_steps, Eu, q, qd, F0, F1, cf, pp, A0, A1, pv, ob, mx, hm, arg, S,
                     rec_every, rec)
    nst = prune(S, nst, hm)
    _poly_flush(S, nst, w, z, wd, R, mx, arg)
    res[0] = mx[0]
    res[1] = mx[1]
    res[2] = mx[2]
    res[3] = arg[0]
    res[4] = arg[1]


@njit(cache=True)
def general_passage(speed, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx, seg_n,
                    seg_off, tab_phi, tab_dphi, tab_ddphi, t_end, n_steps, rec_every, rec, res):
    """Maxima over one passage of the linear outputs ``R @ q``, any mode shapes, into ``res``.

    ``R`` (rows, M): rows ``0 .. n_out - 1`` output points (deflection and acceleration), the
    others twist rows; ``res`` as in :func:`sine_passage_maxima`. ``n_steps`` uniform steps over
    ``[0, t_end]``, split at every axle crossing of every segment end; forcing quintic Hermite in
    time between breakpoints (from the train's table, :func:`train_table`), propagation exact
    (module docstring). When ``rec_every > 0``, ``w`` and ``w''`` of row 0 at every
    ``rec_every``-th grid time are written to ``rec[:, 0:2]``.
    """
    tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf = train_table(
        positions, loads, seg_a, seg_b, seg_dx, seg_n, seg_off, tab_phi, tab_dphi, tab_ddphi)
    _uniform_passage(speed, omegas, zetas, R, n_out, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf,
                     t_end, n_steps, rec_every, rec, res)


@njit(cache=True, _nrt=False)
def _amplitude(h, q0, qd0, pp, w, z, wd, i):
    """Bounds of ``|q|`` and ``|q''|`` of mode ``i`` over ``[0, h]`` from the start ``(q0, qd0)``
    and the particular quintic ``pp[i]``: ``|C| + max|p|`` and ``omega^2 |C| + max|p''|``, ``C``
    the complex amplitude of the damped free vibration (``|q^(k)_free| <= omega^k |C|``)."""
    hq = q0 - pp[i, 0]
    hv = qd0 - pp[i, 1]
    C = math.sqrt(hq * hq + ((hv + z[i] * w[i] * hq) / wd[i]) ** 2)
    p0, p1, p2 = abs(pp[i, 0]), abs(pp[i, 1]), abs(pp[i, 2])
    p3, p4, p5 = abs(pp[i, 3]), abs(pp[i, 4]), abs(pp[i, 5])
    a0 = C + p0 + h * (p1 + h * (p2 + h * (p3 + h * (p4 + h * p5))))
    a2 = w[i] * w[i] * C + 2.0 * p2 + h * (6.0 * p3 + h * (12.0 * p4 + h * 20.0 * p5))
    return a0, a2


@njit(cache=True, _nrt=False)
def _high_modes(tc, h, ns, how, Es, i0, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, w,
                z, wd, q, qd, F0, F1, Fa, Fb, cfs, pps, amp, A1):
    """Modes ``i >= i0`` over ``[tc, tc + h]`` in ``ns`` equal sub-intervals, each under the quintic
    of its own ends' forcing (the interval is longer than their forcing step; the same piece of the
    train's table throughout: no event inside). Their amplitudes, the largest over the
    sub-intervals (:func:`_amplitude`), go to ``amp``; their end derivatives to ``A1`` (from the
    end forcing ``F1``). ``how`` 1: ``Es`` is the transition over ``h / ns``. ``q, qd``: the start."""
    M = w.size
    hs = h / ns
    tm = tc + 0.5 * h
    for j in range(3):
        for i in range(i0, M):
            Fa[j, i] = F0[j, i]
    for i in range(i0, M):
        amp[i, 0] = 0.0
        amp[i, 1] = 0.0
        A1[i, 0] = q[i]
        A1[i, 1] = qd[i]
    for m in range(1, ns + 1):
        if m == ns:
            for j in range(3):
                for i in range(i0, M):
                    Fb[j, i] = F1[j, i]
        else:
            _table_forcing(tc + m * hs, tm, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf,
                           i0, Fb)
        _poly_coefficients(hs, Fa, Fb, w, z, cfs, pps, i0)
        for i in range(i0, M):
            a0, a2 = _amplitude(hs, A1[i, 0], A1[i, 1], pps, w, z, wd, i)
            amp[i, 0] = max(amp[i, 0], a0)
            amp[i, 1] = max(amp[i, 1], a2)
        for i in range(i0, M):
            qq, qv, _, _, _ = _poly_state(A1[i, 0], A1[i, 1], w, z, wd, cfs, pps, hs, Es, how, i)
            A1[i, 0] = qq
            A1[i, 1] = qv
        for j in range(3):
            for i in range(i0, M):
                Fa[j, i] = Fb[j, i]
    for i in range(i0, M):
        _derivatives(A1[i, 0], A1[i, 1], F1[0, i], F1[1, i], F1[2, i], w, z, A1, i)


@njit(cache=True, _nrt=False)
def _interval_bound(h, q0, qd0, pp, A0, A1, R, n_out, low, w, z, wd, amp, bnd, i_hi):
    """Bound of every row over an interval ``[0, h]``; per kind the largest over the rows into ``bnd``.

    Under the quintic forcing a mode is its quintic particular solution ``p`` plus a damped free
    vibration ``Re(C exp(lambda t))``, ``|lambda| = omega``, ``|C|`` from the start state:
    ``|q^(k)| <= omega^k |C| + max|p^(k)|`` over the whole interval, ``max|p^(k)|`` bounded by
    the sum of its coefficients' magnitudes times ``h`` to their powers. The low modes (``low``)
    enter through the cubic Hermite bound of their part of the row,
    ``max(|y0|, |y1|) + 4/27 h (|m0| + |m1|)``, plus its interpolation error
    ``h^4/384 max|y^(4)|`` (``omega^4 |C| + max|p''''|`` for a value, ``omega^6 |C|`` for an
    acceleration: ``p`` has no sixth derivative); the others by ``|C| + max|p|`` and
    ``omega^2 |C| + max|p''|`` (:func:`_amplitude`). The amplitudes of the modes from ``i_hi`` on
    are given in ``amp`` (the high modes advanced in sub-intervals, :func:`_high_modes`)."""
    M = w.size
    e4 = h ** 4 / 384.0
    for i in range(i_hi):
        if low[i]:
            hq = q0[i] - pp[i, 0]
            hv = qd0[i] - pp[i, 1]
            C = math.sqrt(hq * hq + ((hv + z[i] * w[i] * hq) / wd[i]) ** 2)
            w2 = w[i] * w[i]
            amp[i, 0] = e4 * (w2 * w2 * C + 24.0 * abs(pp[i, 4]) + 120.0 * h * abs(pp[i, 5]))
            amp[i, 1] = e4 * w2 * w2 * w2 * C
        else:
            amp[i, 0], amp[i, 1] = _amplitude(h, q0[i], qd0[i], pp, w, z, wd, i)
    for k in range(3):
        bnd[k] = 0.0
    for r in range(R.shape[0]):
        for kk in range(2 if r < n_out else 1):
            kind = kk if r < n_out else 2
            jj = 2 * kk
            y0 = 0.0
            m0 = 0.0
            y1 = 0.0
            m1 = 0.0
            extra = 0.0
            for i in range(M):
                c = R[r, i]
                if low[i]:
                    y0 += c * A0[i, jj]
                    m0 += c * A0[i, jj + 1]
                    y1 += c * A1[i, jj]
                    m1 += c * A1[i, jj + 1]
                extra += abs(c) * amp[i, kk]
            b = hermite_bound(h, y0, m0, y1, m1) + extra
            # a relative 1e-7 over the rounding of |C| where q0 and p0 nearly cancel
            bnd[kind] = max(bnd[kind], b * (1.0 + 1e-7))


@njit(cache=True, _nrt=False)
def _refine(t0, t1, q0, qd0, h_f, h_s, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, w, z,
            wd, E1, Ek, R, n_out, F0, F1, cf, pp, A0, A1, pv, ob, mx, hm, arg, S, nst):
    """Sample a kept interval ``[t0, t1]`` (no event inside; start state ``q0, qd0``, overwritten)
    in equal pieces of at most ``h_s`` (the forcing's step of every mode), each under the quintic
    of its ends' forcing, every ``h_f`` or less on the exact solution, and search every
    sub-interval for candidates; returns the store's count. The free transition to the ``k``-th
    sample of a piece is the ``k``-th power of the sub-step's (``Ek``, one multiplication of 2 x 2
    matrices per sample instead of an exponential, a cosine and a sine per mode; ``E1``: scratch)."""
    M = w.size
    h = t1 - t0
    npc = max(1, int(math.ceil(h / h_s - 1e-9)))
    hp = h / npc
    tm = 0.5 * (t0 + t1)
    _table_forcing(t0, tm, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, ZERO, F1)
    for pc in range(npc):
        ta = t0 + pc * hp
        tb = t1 if pc == npc - 1 else t0 + (pc + 1) * hp
        for j in range(3):
            for i in range(M):
                F0[j, i] = F1[j, i]
        _table_forcing(tb, tm, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, ZERO, F1)
        hpc = tb - ta
        _poly_coefficients(hpc, F0, F1, w, z, cf, pp, ZERO)
        for i in range(M):
            _derivatives(q0[i], qd0[i], F0[0, i], F0[1, i], F0[2, i], w, z, A0, i)
        _rows_obs(R, A0, pv, n_out)
        ns = max(1, int(math.ceil(hpc / h_f - 1e-9)))
        fill_transitions(w, z, wd, hpc / ns, E1)
        for i in range(M):
            for k in range(4):
                Ek[i, k] = E1[i, k]
        tprev = 0.0
        for sidx in range(1, ns + 1):
            tau = hpc if sidx == ns else sidx * (hpc / ns)
            for i in range(M):
                qq, qv, f, fd, fdd = _poly_state(q0[i], qd0[i], w, z, wd, cf, pp, tau, Ek, _GIVEN, i)
                _derivatives(qq, qv, f, fd, fdd, w, z, A1, i)
                compose_transitions(E1, Ek, i)
            _rows_obs(R, A1, ob, n_out)
            nst = _candidates(tau - tprev, pv, ob, n_out, R, mx, hm, arg, S, nst, q0, qd0, cf, pp,
                              tprev, hpc, w, z, wd)
            for r in range(R.shape[0]):
                for k in range(5):
                    pv[r, k] = ob[r, k]
            tprev = tau
        for i in range(M):
            q0[i] = A1[i, 0]
            qd0[i] = A1[i, 1]
    return nst


@njit(cache=True, _nrt=False)
def _coarse_pass(speed, w, z, wd, R, n_out, low, i0, h_hi, ns_reg, tr_x, tr_dx, tr_n, tr_off, tr_f,
                 tr_df, tr_ddf, ev, t_end, n_c, h_f, Eu, Es, q, qd, F0, F1, Fa, Fb, cf, pp, cfs, pps,
                 A0, A1, amp, pv, ob, mx, hm, arg, S, bnd, Tq, Tv, Tt, Tb):
    """Pass 1 of :func:`general_passage_maxima` on the coarse grid: samples, candidates of the
    short intervals, bounds and start states of the others (``Tq`` ... ``Tb``); returns
    ``(kept intervals, stored candidates)``. The modes from ``i0`` on (the high ones) are advanced
    in sub-intervals of at most ``h_hi`` [s], their forcing's step (:func:`_high_modes`; ``Es``:
    their transition over ``dt / ns_reg``)."""
    M = w.size
    dt = t_end / n_c
    tiny = 1e-9 * h_f
    n_iv = 0
    nst = ZERO
    ie = 0
    tc = 0.0
    for j in range(n_c):
        t1g = t_end if j == n_c - 1 else (j + 1) * dt
        while tc < t1g:
            at_event = tc == 0.0
            while ie < ev.size and ev[ie] <= tc + tiny:
                ie += 1
                at_event = True
            t1 = t1g
            if ie < ev.size and ev[ie] < t1g - tiny:
                t1 = ev[ie]
            h = t1 - tc
            how = _GIVEN if abs(h - dt) <= 1e-9 * dt else _COMPUTE
            _advance(at_event, tc, t1, how, speed, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf,
                     w, z, wd, Eu, R, n_out, q, qd, F0, F1, cf, pp, A0, A1, pv, ob)
            if h <= h_f * (1.0 + 1e-9):
                nst = _candidates(h, pv, ob, n_out, R, mx, hm, arg, S, nst, q, qd, cf, pp, 0.0, h,
                                  w, z, wd)
            else:
                i_hi = M
                ns = max(1, int(math.ceil(h / h_hi - 1e-9))) if i0 < M else 1
                if ns > 1:
                    how_s = _GIVEN if how == _GIVEN and ns == ns_reg else _COMPUTE
                    _high_modes(tc, h, ns, how_s, Es, i0, speed, tr_x, tr_dx, tr_n, tr_off, tr_f,
                                tr_df, tr_ddf, w, z, wd, q, qd, F0, F1, Fa, Fb, cfs, pps, amp, A1)
                    _rows_obs(R, A1, ob, n_out)
                    i_hi = i0
                _take_samples(pv, ob, n_out, mx, hm, arg)
                _interval_bound(h, q, qd, pp, A0, A1, R, n_out, low, w, z, wd, amp, bnd, i_hi)
                for i in range(M):
                    Tq[n_iv, i] = q[i]
                    Tv[n_iv, i] = qd[i]
                Tt[n_iv, 0] = tc
                Tt[n_iv, 1] = t1
                for k in range(3):
                    Tb[n_iv, k] = bnd[k]
                n_iv += 1
            for i in range(M):
                q[i] = A1[i, 0]
                qd[i] = A1[i, 1]
            tc = t1
    return n_iv, nst


@njit(cache=True, _nrt=False)
def _refine_pass(order, n_iv, nst, h_f, h_s, speed, w, z, wd, R, n_out, tr_x, tr_dx, tr_n, tr_off,
                 tr_f, tr_df, tr_ddf, E1, Ek, q0, qd0, F0, F1, cf, pp, A0, A1, pv, ob, mx, hm, arg, S,
                 Tq, Tv, Tt, Tb):
    """Pass 2 of :func:`general_passage_maxima`: the kept intervals in the given ``order``,
    refined where their bound reaches the margin of the estimates; returns the store's count."""
    M = w.size
    for jo in range(n_iv):
        j = order[jo]
        need = False
        for k in range(3):
            if Tb[j, k] > 0.0 and Tb[j, k] >= (1.0 - MARGIN) * hm[k]:
                need = True
        if not need:
            continue
        for i in range(M):
            q0[i] = Tq[j, i]
            qd0[i] = Tv[j, i]
        nst = _refine(Tt[j, 0], Tt[j, 1], q0, qd0, h_f, h_s, speed, tr_x, tr_dx, tr_n, tr_off, tr_f,
                      tr_df, tr_ddf, w, z, wd, E1, Ek, R, n_out, F0, F1, cf, pp, A0, A1, pv, ob, mx, hm,
                      arg, S, nst)
    return nst


@njit(cache=True, nogil=True)
def general_passage_maxima(speed, omegas, zetas, R, n_out, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df,
                           tr_ddf, t_end, mode_steps, spp, res):
    """Maxima over one passage of the linear outputs ``R @ q``, any mode shapes, into ``res``
    (as :func:`general_passage`), sampled finely only where the maxima may be; the forcing read
    from the train's table (:func:`train_table`).

    ``mode_steps[i]`` [m]: the distance the train may travel in one step of mode ``i``'s forcing
    (its own wavenumber ``k_i``, ``(k_i V h)^6 / 46080`` at the forcing tolerance). Fine step
    ``h_f``: every mode's forcing step and ``spp`` samples per period of the highest mode
    (:func:`general_steps`). The low modes (the leading ones up to :data:`_LOW` times the lowest
    frequency) set the coarse step ``h_c``: their own forcing step and ``spp`` samples per period
    of the highest of them. Where ``h_c`` is at least :data:`_SPLIT` times ``h_f``, the passage is
    first advanced on ``h_c`` (split at the events): the low modes under the quintic of the
    interval's ends, the high modes in equal sub-intervals of at most their own forcing step
    (:func:`_high_modes`; so every mode's forcing keeps its error bound and mode 1 is not
    sampled at the step of mode M's wavenumber). Every end is sampled (exact values) and every
    interval longer than ``h_f`` gets a rigorous bound of every row (:func:`_interval_bound`; the
    high modes by their largest amplitude over their sub-intervals); shorter ones are searched
    at once. Then the kept intervals are sampled on ``h_f`` from the exact solution inside them,
    in pieces of every mode's forcing step (:func:`_refine`; the forcing evaluated again at the
    pieces' ends: a model of the same error bound as pass 1's, which the bound's margin covers),
    in descending order of their bound relative to the largest estimate, and only where the
    bound reaches ``1 -`` :data:`MARGIN` of the estimate at that moment (branch and bound: an
    interval below cannot hold a value within the margin of the maximum); candidates and their
    exact location as in :func:`general_passage`. Otherwise :func:`general_passage` on ``h_f``.
    """
    M = omegas.size
    nr = R.shape[0]
    w = omegas
    z = zetas
    w_min = w.min()
    # the low modes: the leading ones up to _LOW times the lowest frequency
    i0 = 0
    while i0 < M and w[i0] <= _LOW * w_min:
        i0 += 1
    low = np.zeros(M, dtype=np.bool_)
    f_max = w.max() / (2 * math.pi)
    f_low = 0.0
    h_low = 1e300
    h_hi = 1e300
    for i in range(M):
        if i < i0:
            low[i] = True
            f_low = max(f_low, w[i] / (2 * math.pi))
            h_low = min(h_low, mode_steps[i])
        else:
            h_hi = min(h_hi, mode_steps[i])
    h_all = min(h_low, h_hi)
    n_f = general_steps(speed, t_end, h_all, f_max, spp)
    n_c = general_steps(speed, t_end, _COARSE_FORCING * h_low, f_low, spp)
    if n_f < _SPLIT * n_c:
        rec = np.zeros((1, 2))
        _uniform_passage(speed, omegas, zetas, R, n_out, tr_x, tr_dx, tr_n, tr_off, tr_f, tr_df,
                         tr_ddf, t_end, n_f, 0, rec, res)
        return
    h_f = t_end / n_f
    wd = damped_frequencies(w, z)
    ev = tr_x / speed
    dt = t_end / n_c
    Eu = np.empty((M, 4))
    fill_transitions(w, z, wd, dt, Eu)
    ns_reg = max(1, int(math.ceil(dt / (h_hi / speed) - 1e-9))) if i0 < M else 1
    Es = np.empty((M, 4))
    fill_transitions(w, z, wd, dt / ns_reg, Es)
    E1 = np.empty((M, 4))
    Ek = np.empty((M, 4))
    Fa = np.zeros((3, M))
    Fb = np.zeros((3, M))
    cfs = np.zeros((M, _NC))
    pps = np.zeros((M, _NC))
    q = np.zeros(M)
    qd = np.zeros(M)
    F0 = np.zeros((3, M))
    F1 = np.zeros((3, M))
    cf = np.zeros((M, _NC))
    pp = np.zeros((M, _NC))
    A0 = np.zeros((M, 5))
    A1 = np.zeros((M, 5))
    amp = np.zeros((M, 2))
    pv = np.zeros((nr, 5))
    ob = np.zeros((nr, 5))
    mx = np.zeros(3)
    hm = np.zeros(3)
    arg = np.zeros(2, dtype=np.int64)
    S = np.zeros((STORE, 5 + _CW * M))
    nmax = n_c + ev.size + 2
    Tq = np.empty((nmax, M))  # kept intervals: start state, times, bounds
    Tv = np.empty((nmax, M))
    Tt = np.empty((nmax, 2))
    Tb = np.empty((nmax, 3))
    bnd = np.zeros(3)
    n_iv, nst = _coarse_pass(speed, w, z, wd, R, n_out, low, i0, h_hi / speed, ns_reg, tr_x, tr_dx,
                             tr_n, tr_off, tr_f, tr_df, tr_ddf, ev, t_end, n_c, h_f, Eu, Es, q, qd,
                             F0, F1, Fa, Fb, cf, pp, cfs, pps, A0, A1, amp, pv, ob, mx, hm, arg, S,
                             bnd, Tq, Tv, Tt, Tb)
    # branch and bound: the kept intervals by descending bound relative to the estimates
    key = np.empty(n_iv)
    for j in range(n_iv):
        kmax = 0.0
        for k in range(3):
            if Tb[j, k] > 0.0:
                kmax = max(kmax, Tb[j, k] / hm[k] if hm[k] > 0.0 else 1e300)
        key[j] = -kmax
    order = np.argsort(key)
    nst = _refine_pass(order, n_iv, nst, h_f, h_all / speed, speed, w, z, wd, R, n_out, tr_x,
                       tr_dx, tr_n, tr_off, tr_f, tr_df, tr_ddf, E1, Ek, q, qd, F0, F1, cf, pp, A0, A1,
                       pv, ob, mx, hm, arg, S, Tq, Tv, Tt, Tb)
    nst = prune(S, nst, hm)
    _poly_flush(S, nst, w, z, wd, R, mx, arg)
    res[0] = mx[0]
    res[1] = mx[1]
    res[2] = mx[2]
    res[3] = arg[0]
    res[4] = arg[1]

