"""numba kernels of the travelling-loads solver for any mode shapes (see
:mod:`trainbridge.solvers.moving_loads`; the maxima follow the rules stated in
:mod:`trainbridge.solvers._moving_loads_kernels`).

Between two samples (and events: every axle crossing every support, where the shapes have
kinks and the forcing a slope jump) the modal force per unit modal mass ``f_i`` is replaced by
its cubic Hermite interpolant in time from the exact values and slopes
``f_i``, ``f_i' = V sum_k P_k phi_i'(x_k) / M_i`` at both ends (interpolation error
``h^4/384 max|f_i''''|``); under that cubic the oscillator is advanced exactly (polynomial
particular solution + damped free vibration). The shapes are read from a table of values and
slopes per support-to-support segment, interpolated by cubic Hermite polynomials.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ._extrema_kernels import _MARGIN, _NEWTON, _SETTLED, _STORE, _hermite2, _prune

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
_COARSE_FORCING = 0.6
"""The coarse grid's step is this fraction of the forcing's step ``h_force_vl / V``."""


# ---------------------------------------------------------------------------
# any shapes: exact propagation under cubic Hermite forcing
# ---------------------------------------------------------------------------
@njit(cache=True)
def _segment_of(x, seg_a, seg_b):
    """Index of the support-to-support segment holding ``x``, or -1 off the structure."""
    if x < seg_a[0] or x > seg_b[seg_b.size - 1]:
        return -1
    for s in range(seg_a.size):
        if x <= seg_b[s]:
            return s
    return seg_a.size - 1


@njit(cache=True)
def _add_axle(x, s, load, speed, seg_a, seg_dx, seg_n, seg_off, tab_phi, tab_dphi, f, fd):
    """Add the modal force of one axle at ``x`` [m] on segment ``s`` to ``f`` and its time slope to ``fd``.

    ``tab_phi[node, i]``, ``tab_dphi[node, i]``: shape values and slopes divided by ``M_i``.
    """
    dx = seg_dx[s]
    n = seg_n[s]
    c = int((x - seg_a[s]) / dx)
    if c < 0:
        c = 0
    elif c > n - 1:
        c = n - 1
    r = (x - seg_a[s]) / dx - c
    r2 = r * r
    r3 = r2 * r
    h00 = 2 * r3 - 3 * r2 + 1.0
    h10 = (r3 - 2 * r2 + r) * dx
    h01 = -2 * r3 + 3 * r2
    h11 = (r3 - r2) * dx
    d00 = (6 * r2 - 6 * r) / dx
    d10 = 3 * r2 - 4 * r + 1.0
    d01 = (-6 * r2 + 6 * r) / dx
    d11 = 3 * r2 - 2 * r
    k0 = seg_off[s] + c
    k1 = k0 + 1
    pv = load * speed
    for i in range(f.size):
        y0 = tab_phi[k0, i]
        y1 = tab_phi[k1, i]
        m0 = tab_dphi[k0, i]
        m1 = tab_dphi[k1, i]
        f[i] += load * (h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1)
        fd[i] += pv * (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1)


@njit(cache=True)
def _forcing_ends(t0, t1, speed, positions, loads, first, seg_a, seg_b, seg_dx, seg_n, seg_off,
                  tab_phi, tab_dphi, f0, fd0, f1, fd1):
    """Modal forces and their slopes at both ends of ``[t0, t1]`` (one-sided: each axle's
    segment is the one holding it at mid-interval). ``first`` is the first axle that may be
    on the structure; returns the updated value."""
    length = seg_b[seg_b.size - 1]
    for i in range(f0.size):
        f0[i] = 0.0
        fd0[i] = 0.0
        f1[i] = 0.0
        fd1[i] = 0.0
    tm = 0.5 * (t0 + t1)
    while first < positions.size and speed * tm - positions[first] > length:
        first += 1
    k = first
    while k < positions.size:
        xm = speed * tm - positions[k]
        if xm < seg_a[0]:
            break
        s = _segment_of(xm, seg_a, seg_b)
        if s >= 0:
            _add_axle(speed * t0 - positions[k], s, loads[k], speed, seg_a, seg_dx, seg_n,
                      seg_off, tab_phi, tab_dphi, f0, fd0)
            _add_axle(speed * t1 - positions[k], s, loads[k], speed, seg_a, seg_dx, seg_n,
                      seg_off, tab_phi, tab_dphi, f1, fd1)
        k += 1
    return first


@njit(cache=True)
def _ends(at_event, t0, t1, speed, positions, loads, first, seg_a, seg_b, seg_dx, seg_n, seg_off,
          tab_phi, tab_dphi, f0, fd0, f1, fd1):
    """:func:`_forcing_ends`, reusing the previous interval's end values as this start's where
    ``t0`` is no event (the same axles on the same segments at the same instant: the same
    numbers); at an event the one-sided values differ and both ends are evaluated."""
    if at_event:
        return _forcing_ends(t0, t1, speed, positions, loads, first, seg_a, seg_b, seg_dx, seg_n,
                             seg_off, tab_phi, tab_dphi, f0, fd0, f1, fd1)
    length = seg_b[seg_b.size - 1]
    for i in range(f0.size):
        f0[i] = f1[i]
        fd0[i] = fd1[i]
        f1[i] = 0.0
        fd1[i] = 0.0
    tm = 0.5 * (t0 + t1)
    while first < positions.size and speed * tm - positions[first] > length:
        first += 1
    k = first
    while k < positions.size:
        xm = speed * tm - positions[k]
        if xm < seg_a[0]:
            break
        s = _segment_of(xm, seg_a, seg_b)
        if s >= 0:
            _add_axle(speed * t1 - positions[k], s, loads[k], speed, seg_a, seg_dx, seg_n,
                      seg_off, tab_phi, tab_dphi, f1, fd1)
        k += 1
    return first


@njit(cache=True)
def _poly_coefficients(h, f0, fd0, f1, fd1, w, z, cf, pp):
    """Cubic Hermite forcing ``cf[i, 0:4]`` on ``[0, h]`` and its particular solution ``pp[i, 0:4]``."""
    for i in range(w.size):
        a = f0[i]
        b = fd0[i]
        c2 = (3.0 * (f1[i] - a) / h - 2.0 * b - fd1[i]) / h
        c3 = (2.0 * (a - f1[i]) / h + b + fd1[i]) / (h * h)
        cf[i, 0] = a
        cf[i, 1] = b
        cf[i, 2] = c2
        cf[i, 3] = c3
        w2 = w[i] * w[i]
        zw = 2.0 * z[i] * w[i]
        p3 = c3 / w2
        p2 = (c2 - 3.0 * zw * p3) / w2
        p1 = (b - 2.0 * zw * p2 - 6.0 * p3) / w2
        p0 = (a - zw * p1 - 2.0 * p2) / w2
        pp[i, 0] = p0
        pp[i, 1] = p1
        pp[i, 2] = p2
        pp[i, 3] = p3


@njit(cache=True, inline="always")
def _taylor_state(q0, qd0, w, z, c0, c1, c2, c3, tau):
    """Exact ``(q, qd)`` of one mode ``tau`` after ``(q0, qd0)`` under the forcing
    ``c0 + c1 t + c2 t^2 + c3 t^3``, by the Taylor series of the solution (scalars).

    Used where ``w h <`` :data:`_SHORT`: there the polynomial particular solution loses
    ``1 / (w h)^3`` of its digits to cancellation (an interval of 1e-12 s between two axles at the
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
        else:
            g = 0.0
        dn = g - zw * dm1 - w2 * dm2
        qd += fac * tau * dn / (n - 1)
        fac = fac * tau / (n - 1)
        q += fac * tau * dn / n
        dm2 = dm1
        dm1 = dn
    return q, qd


@njit(cache=True)
def _poly_state(q0, qd0, w, z, wd, cf, pp, tau, E, how, i):
    """Exact ``(q, qd, f, f', f'')`` of mode ``i`` at ``tau`` into the interval.

    ``how``: 0 at ``tau = 0``; 1 with the free transition ``(p11, p12, p21, p22)``
    over ``tau`` given in ``E[i]``; 2 computes it here. Below ``w tau <`` :data:`_SHORT` the
    Taylor series instead (``pp`` unused)."""
    f = cf[i, 0] + tau * (cf[i, 1] + tau * (cf[i, 2] + tau * cf[i, 3]))
    fd = cf[i, 1] + tau * (2.0 * cf[i, 2] + 3.0 * tau * cf[i, 3])
    fdd = 2.0 * cf[i, 2] + 6.0 * tau * cf[i, 3]
    if w[i] * tau < _SHORT:
        q, qd = _taylor_state(q0[i], qd0[i], w[i], z[i], cf[i, 0], cf[i, 1], cf[i, 2], cf[i, 3], tau)
        return q, qd, f, fd, fdd
    if how == 0:
        e11, e12, e21, e22 = 1.0, 0.0, 0.0, 1.0
    elif how == 1:
        e11, e12, e21, e22 = E[i, 0], E[i, 1], E[i, 2], E[i, 3]
    else:
        e = math.exp(-z[i] * w[i] * tau)
        c = math.cos(wd[i] * tau)
        s = math.sin(wd[i] * tau)
        r = z[i] * w[i] / wd[i]
        e11 = e * (c + r * s)
        e12 = e * s / wd[i]
        e21 = -w[i] * w[i] * e * s / wd[i]
        e22 = e * (c - r * s)
    hq = q0[i] - pp[i, 0]
    hv = qd0[i] - pp[i, 1]
    p = pp[i, 0] + tau * (pp[i, 1] + tau * (pp[i, 2] + tau * pp[i, 3]))
    pd = pp[i, 1] + tau * (2.0 * pp[i, 2] + 3.0 * tau * pp[i, 3])
    q = e11 * hq + e12 * hv + p
    qd = e21 * hq + e22 * hv + pd
    return q, qd, f, fd, fdd


@njit(cache=True)
def _poly_locate_stored(S, k, w, z, wd, R, mx, arg):
    """Newton on the exact derivative for stored candidate ``k`` (row ``S[k]``: tau in ``[0, h]``,
    h, estimate, kind, row, then per mode q0, qd0, the forcing's 4 and the particular part's 4
    coefficients at the interval's start). Every value taken updates ``mx``/``arg``."""
    M = w.size
    tau = S[k, 0]
    h = S[k, 1]
    kind = int(S[k, 3])
    row = int(S[k, 4])
    for _ in range(_NEWTON + 1):
        y0 = 0.0
        y1 = 0.0
        y2 = 0.0
        y3 = 0.0
        y4 = 0.0
        for i in range(M):
            b = 5 + 10 * i
            c0, c1, c2, c3 = S[k, b + 2], S[k, b + 3], S[k, b + 4], S[k, b + 5]
            if w[i] * tau < _SHORT:
                q, qd = _taylor_state(S[k, b], S[k, b + 1], w[i], z[i], c0, c1, c2, c3, tau)
            else:
                e = math.exp(-z[i] * w[i] * tau)
                c = math.cos(wd[i] * tau)
                s = math.sin(wd[i] * tau)
                r = z[i] * w[i] / wd[i]
                p0, p1, p2, p3 = S[k, b + 6], S[k, b + 7], S[k, b + 8], S[k, b + 9]
                hq = S[k, b] - p0
                hv = S[k, b + 1] - p1
                q = e * (c + r * s) * hq + e * s / wd[i] * hv + p0 + tau * (p1 + tau * (p2 + tau * p3))
                qd = (-w[i] * w[i] * e * s / wd[i] * hq + e * (c - r * s) * hv
                      + p1 + tau * (2.0 * p2 + 3.0 * tau * p3))
            f = c0 + tau * (c1 + tau * (c2 + tau * c3))
            fd = c1 + tau * (2.0 * c2 + 3.0 * tau * c3)
            fdd = 2.0 * c2 + 6.0 * tau * c3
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
        if kind != 1:
            y, yd, ydd = y0, y1, y2
        else:
            y, yd, ydd = y2, y3, y4
        if abs(y) > mx[kind]:
            mx[kind] = abs(y)
            if kind < 2:
                arg[kind] = row
        if ydd == 0.0 or yd * yd <= _SETTLED * abs(y * ydd):
            return
        tau = min(max(tau - yd / ydd, 0.0), h)


@njit(cache=True)
def _poly_flush(S, n, w, z, wd, R, mx, arg):
    """Locate the ``n`` stored candidates on the exact solution; returns 0."""
    for k in range(n):
        _poly_locate_stored(S, k, w, z, wd, R, mx, arg)
    return 0


@njit(cache=True)
def _rows_obs(R, A, ob):
    """``ob[r, k] = R[r] . A[:, k]`` for the 5 modal derivatives ``A`` (M, 5)."""
    for r in range(R.shape[0]):
        for k in range(5):
            acc = 0.0
            for i in range(A.shape[0]):
                acc += R[r, i] * A[i, k]
            ob[r, k] = acc


@njit(cache=True)
def general_passage(speed, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx, seg_n,
                    seg_off, tab_phi, tab_dphi, t_end, n_steps, rec_every, rec, res):
    """Maxima over one passage of the linear outputs ``R @ q``, any mode shapes, into ``res``.

    ``R`` (rows, M): rows ``0 .. n_out - 1`` output points (deflection and acceleration), the
    others twist rows; ``res`` as in :func:`sine_passage_maxima`. ``n_steps`` uniform steps over
    ``[0, t_end]``, split at every axle crossing of every segment end; forcing cubic Hermite in
    time between breakpoints, propagation exact (module docstring). When ``rec_every > 0``,
    ``w`` and ``w''`` of row 0 at every ``rec_every``-th grid time are written to ``rec[:, 0:2]``.
    """
    M = omegas.size
    nr = R.shape[0]
    n_ax = positions.size
    n_sup = seg_a.size + 1
    w = omegas
    z = zetas
    wd = np.empty(M)
    for i in range(M):
        wd[i] = w[i] * math.sqrt(1.0 - z[i] * z[i])
    # events: every axle over every segment end
    ev = np.empty(n_ax * n_sup)
    for k in range(n_ax):
        for s in range(n_sup):
            xs = seg_a[s] if s < seg_a.size else seg_b[seg_b.size - 1]
            ev[k * n_sup + s] = (positions[k] + xs) / speed
    ev = np.sort(ev)
    dt = t_end / n_steps
    tiny = 1e-9 * dt
    Eu = np.empty((M, 4))
    for i in range(M):
        e = math.exp(-z[i] * w[i] * dt)
        c = math.cos(wd[i] * dt)
        s = math.sin(wd[i] * dt)
        r = z[i] * w[i] / wd[i]
        Eu[i, 0] = e * (c + r * s)
        Eu[i, 1] = e * s / wd[i]
        Eu[i, 2] = -w[i] * w[i] * e * s / wd[i]
        Eu[i, 3] = e * (c - r * s)
    q = np.zeros(M)
    qd = np.zeros(M)
    f0 = np.zeros(M)
    fd0 = np.zeros(M)
    f1 = np.zeros(M)
    fd1 = np.zeros(M)
    cf = np.zeros((M, 4))
    pp = np.zeros((M, 4))
    A = np.zeros((M, 5))
    pv = np.zeros((nr, 5))
    ob = np.zeros((nr, 5))
    mx = np.zeros(3)
    hm = np.zeros(3)
    arg = np.zeros(2, dtype=np.int64)
    S = np.zeros((_STORE, 5 + 10 * M))
    nst = 0
    first = 0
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
            first = _ends(at_event, tc, t1, speed, positions, loads, first, seg_a, seg_b, seg_dx,
                          seg_n, seg_off, tab_phi, tab_dphi, f0, fd0, f1, fd1)
            _poly_coefficients(h, f0, fd0, f1, fd1, w, z, cf, pp)
            # modal derivatives at the start (right-hand limits) and at the end (left-hand limits)
            for i in range(M):
                zw = 2.0 * z[i] * w[i]
                w2 = w[i] * w[i]
                qa = f0[i] - zw * qd[i] - w2 * q[i]
                qj = fd0[i] - zw * qa - w2 * qd[i]
                A[i, 0] = q[i]
                A[i, 1] = qd[i]
                A[i, 2] = qa
                A[i, 3] = qj
                A[i, 4] = 2.0 * cf[i, 2] - zw * qj - w2 * qa
            _rows_obs(R, A, pv)
            how = 1 if abs(h - dt) <= 1e-9 * dt else 2
            for i in range(M):
                qq, qv, _, _, _ = _poly_state(q, qd, w, z, wd, cf, pp, h, Eu, how, i)
                zw = 2.0 * z[i] * w[i]
                w2 = w[i] * w[i]
                qa = f1[i] - zw * qv - w2 * qq
                qj = fd1[i] - zw * qa - w2 * qv
                A[i, 0] = qq
                A[i, 1] = qv
                A[i, 2] = qa
                A[i, 3] = qj
                A[i, 4] = 2.0 * cf[i, 2] + 6.0 * h * cf[i, 3] - zw * qj - w2 * qa
            _rows_obs(R, A, ob)
            for r in range(nr):
                for kk in range(2 if r < n_out else 1):
                    kind = kk if r < n_out else 2
                    jj = 2 * kk
                    for y in (abs(pv[r, jj]), abs(ob[r, jj])):
                        if y > mx[kind]:
                            mx[kind] = y
                            if kind < 2:
                                arg[kind] = r
                        if y > hm[kind]:
                            hm[kind] = y
                    bound = (max(abs(pv[r, jj]), abs(ob[r, jj]))
                             + (4.0 / 27.0) * h * (abs(pv[r, jj + 1]) + abs(ob[r, jj + 1])))
                    if h <= 0.0 or bound < (1.0 - _MARGIN) * hm[kind]:
                        continue
                    nroot, tau1, val1, tau2, val2 = _hermite2(h, pv[r, jj], pv[r, jj + 1], ob[r, jj],
                                                              ob[r, jj + 1])
                    for c in range(nroot):
                        tau = tau1 if c == 0 else tau2
                        val = val1 if c == 0 else val2
                        if val > hm[kind]:
                            hm[kind] = val
                        if val < (1.0 - _MARGIN) * hm[kind]:
                            continue
                        if nst == _STORE:
                            nst = _prune(S, nst, hm)
                            if 2 * nst > _STORE:  # a steady response keeps them all: locate now
                                nst = _poly_flush(S, nst, w, z, wd, R, mx, arg)
                        S[nst, 0] = tau
                        S[nst, 1] = h
                        S[nst, 2] = val
                        S[nst, 3] = kind
                        S[nst, 4] = r
                        for i in range(M):
                            b = 5 + 10 * i
                            S[nst, b] = q[i]
                            S[nst, b + 1] = qd[i]
                            for k in range(4):
                                S[nst, b + 2 + k] = cf[i, k]
                                S[nst, b + 6 + k] = pp[i, k]
                        nst += 1
            for i in range(M):
                q[i] = A[i, 0]
                qd[i] = A[i, 1]
            tc = t1
        if rec_every > 0 and (j + 1) % rec_every == 0:
            rr = (j + 1) // rec_every
            rec[rr, 0] = ob[0, 0]
            rec[rr, 1] = ob[0, 2]
    nst = _prune(S, nst, hm)
    _poly_flush(S, nst, w, z, wd, R, mx, arg)
    res[0] = mx[0]
    res[1] = mx[1]
    res[2] = mx[2]
    res[3] = arg[0]
    res[4] = arg[1]


@njit(cache=True)
def general_steps(speed, t_end, h_force_vl, f_free, spp):
    """Uniform steps of a passage: ``h <= h_force_vl / V`` and ``spp`` samples per
    period of the fastest free vibration ``f_free`` [Hz]."""
    h = min(h_force_vl / speed, 1.0 / (spp * f_free))
    return max(int(math.ceil(t_end / h)), 8)


@njit(cache=True)
def _transition(w, z, wd, dt, E):
    """Per mode the damped free transition ``(p11, p12, p21, p22)`` over ``dt`` into ``E``."""
    for i in range(w.size):
        e = math.exp(-z[i] * w[i] * dt)
        c = math.cos(wd[i] * dt)
        s = math.sin(wd[i] * dt)
        r = z[i] * w[i] / wd[i]
        E[i, 0] = e * (c + r * s)
        E[i, 1] = e * s / wd[i]
        E[i, 2] = -w[i] * w[i] * e * s / wd[i]
        E[i, 3] = e * (c - r * s)


@njit(cache=True)
def _derivatives(q, qd, f0, fd0, cf, w, z, A):
    """Modal ``q`` and its first four derivatives at an interval's start into ``A`` (M, 5)."""
    for i in range(w.size):
        zw = 2.0 * z[i] * w[i]
        w2 = w[i] * w[i]
        qa = f0[i] - zw * qd[i] - w2 * q[i]
        qj = fd0[i] - zw * qa - w2 * qd[i]
        A[i, 0] = q[i]
        A[i, 1] = qd[i]
        A[i, 2] = qa
        A[i, 3] = qj
        A[i, 4] = 2.0 * cf[i, 2] - zw * qj - w2 * qa


@njit(cache=True)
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


@njit(cache=True)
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
            bound = (max(abs(pv[r, jj]), abs(ob[r, jj]))
                     + (4.0 / 27.0) * h * (abs(pv[r, jj + 1]) + abs(ob[r, jj + 1])))
            if h <= 0.0 or bound < (1.0 - _MARGIN) * hm[kind]:
                continue
            nroot, tau1, val1, tau2, val2 = _hermite2(h, pv[r, jj], pv[r, jj + 1], ob[r, jj],
                                                      ob[r, jj + 1])
            for c in range(nroot):
                tau = tau1 if c == 0 else tau2
                val = val1 if c == 0 else val2
                if val > hm[kind]:
                    hm[kind] = val
                if val < (1.0 - _MARGIN) * hm[kind]:
                    continue
                if nst == _STORE:
                    nst = _prune(S, nst, hm)
                    if 2 * nst > _STORE:  # a steady response keeps them all: locate now
                        nst = _poly_flush(S, nst, w, z, wd, R, mx, arg)
                S[nst, 0] = toff + tau
                S[nst, 1] = hs
                S[nst, 2] = val
                S[nst, 3] = kind
                S[nst, 4] = r
                for i in range(M):
                    b = 5 + 10 * i
                    S[nst, b] = q0[i]
                    S[nst, b + 1] = qd0[i]
                    for k in range(4):
                        S[nst, b + 2 + k] = cf[i, k]
                        S[nst, b + 6 + k] = pp[i, k]
                nst += 1
    return nst


@njit(cache=True)
def _interval_bound(h, q0, qd0, pp, A0, A1, R, n_out, low, w, z, wd, amp, bnd):
    """Bound of every row over an interval ``[0, h]``; per kind the largest over the rows into ``bnd``.

    Under the cubic forcing a mode is its cubic particular solution ``p`` plus a damped free
    vibration ``Re(C exp(lambda t))``, ``|lambda| = omega``, ``|C|`` from the start state:
    ``|q^(k)| <= omega^k |C| + max|p^(k)|`` over the whole interval. The low modes (``low``)
    enter through the cubic Hermite bound of their part of the row,
    ``max(|y0|, |y1|) + 4/27 h (|m0| + |m1|)``, plus its interpolation error
    ``h^4/384 max|y^(4)|`` (``p`` has no fourth derivative: ``omega^4 |C|`` for a value,
    ``omega^6 |C|`` for an acceleration); the others by ``|C| + max|p|`` and
    ``omega^2 |C| + max|p''|``."""
    M = w.size
    e4 = h ** 4 / 384.0
    for i in range(M):
        hq = q0[i] - pp[i, 0]
        hv = qd0[i] - pp[i, 1]
        C = math.sqrt(hq * hq + ((hv + z[i] * w[i] * hq) / wd[i]) ** 2)
        w2 = w[i] * w[i]
        if low[i]:
            amp[i, 0] = e4 * w2 * w2 * C
            amp[i, 1] = e4 * w2 * w2 * w2 * C
        else:
            amp[i, 0] = C + abs(pp[i, 0]) + h * (abs(pp[i, 1]) + h * (abs(pp[i, 2]) + h * abs(pp[i, 3])))
            amp[i, 1] = w2 * C + 2.0 * abs(pp[i, 2]) + 6.0 * h * abs(pp[i, 3])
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
            b = max(abs(y0), abs(y1)) + (4.0 / 27.0) * h * (abs(m0) + abs(m1)) + extra
            # a relative 1e-7 over the rounding of |C| where q0 and p0 nearly cancel
            bnd[kind] = max(bnd[kind], b * (1.0 + 1e-7))


@njit(cache=True)
def general_passage_maxima(speed, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                           seg_n, seg_off, tab_phi, tab_dphi, t_end, h_force_vl, spp, res):
    """Maxima over one passage of the linear outputs ``R @ q``, any mode shapes, into ``res``
    (as :func:`general_passage`), sampled finely only where the maxima may be.

    Fine step ``h_f``: the forcing's ``h_force_vl / V`` and ``spp`` samples per period of the
    highest mode (:func:`general_steps`). Where the step of the forcing and of the low modes
    (up to :data:`_LOW` times the lowest frequency), ``h_c``, is at least :data:`_SPLIT` times
    longer, the passage is first advanced on ``h_c`` (split at the events; the same exact
    propagation under the same cubic forcing, whose step is unchanged): every end is sampled
    (exact values) and every interval longer than ``h_f`` gets a rigorous bound of every row
    (:func:`_interval_bound`); shorter ones are searched at once. Then the kept intervals are
    sampled on ``h_f`` from the exact solution inside them (only their end forcing is evaluated
    again), in descending order of their bound relative to the largest estimate, and only where
    the bound reaches ``1 -`` :data:`_MARGIN` of the estimate at that moment (branch and bound:
    an interval below cannot hold a value within the margin of the maximum); candidates and
    their exact location as in :func:`general_passage`. Otherwise :func:`general_passage`.
    """
    M = omegas.size
    nr = R.shape[0]
    n_ax = positions.size
    n_sup = seg_a.size + 1
    w = omegas
    z = zetas
    f_max = 0.0
    w_min = w.min()
    f_low = 0.0
    low = np.empty(M, dtype=np.bool_)
    for i in range(M):
        f_max = max(f_max, w[i] / (2 * math.pi))
        low[i] = w[i] <= _LOW * w_min
        if low[i]:
            f_low = max(f_low, w[i] / (2 * math.pi))
    n_f = general_steps(speed, t_end, h_force_vl, f_max, spp)
    n_c = general_steps(speed, t_end, _COARSE_FORCING * h_force_vl, f_low, spp)
    if n_f < _SPLIT * n_c:
        rec = np.zeros((1, 2))
        general_passage(speed, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                        seg_n, seg_off, tab_phi, tab_dphi, t_end, n_f, 0, rec, res)
        return
    h_f = t_end / n_f
    wd = np.empty(M)
    for i in range(M):
        wd[i] = w[i] * math.sqrt(1.0 - z[i] * z[i])
    ev = np.empty(n_ax * n_sup)
    for k in range(n_ax):
        for s in range(n_sup):
            xs = seg_a[s] if s < seg_a.size else seg_b[seg_b.size - 1]
            ev[k * n_sup + s] = (positions[k] + xs) / speed
    ev = np.sort(ev)
    dt = t_end / n_c
    tiny = 1e-9 * h_f
    Eu = np.empty((M, 4))
    _transition(w, z, wd, dt, Eu)
    q = np.zeros(M)
    qd = np.zeros(M)
    f0 = np.zeros(M)
    fd0 = np.zeros(M)
    f1 = np.zeros(M)
    fd1 = np.zeros(M)
    cf = np.zeros((M, 4))
    pp = np.zeros((M, 4))
    A0 = np.zeros((M, 5))
    A1 = np.zeros((M, 5))
    amp = np.zeros((M, 2))
    pv = np.zeros((nr, 5))
    ob = np.zeros((nr, 5))
    mx = np.zeros(3)
    hm = np.zeros(3)
    arg = np.zeros(2, dtype=np.int64)
    S = np.zeros((_STORE, 5 + 10 * M))
    nmax = n_c + ev.size + 2
    Tq = np.empty((nmax, M))  # kept intervals: start state, times, first axle, bounds
    Tv = np.empty((nmax, M))
    Tt = np.empty((nmax, 2))
    Tf = np.empty(nmax, dtype=np.int64)
    Tb = np.empty((nmax, 3))
    bnd = np.zeros(3)
    n_iv = 0
    nst = 0
    first = 0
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
            first0 = first
            first = _ends(at_event, tc, t1, speed, positions, loads, first, seg_a, seg_b, seg_dx,
                          seg_n, seg_off, tab_phi, tab_dphi, f0, fd0, f1, fd1)
            _poly_coefficients(h, f0, fd0, f1, fd1, w, z, cf, pp)
            _derivatives(q, qd, f0, fd0, cf, w, z, A0)
            _rows_obs(R, A0, pv)
            how = 1 if abs(h - dt) <= 1e-9 * dt else 2
            for i in range(M):
                qq, qv, _, _, _ = _poly_state(q, qd, w, z, wd, cf, pp, h, Eu, how, i)
                zw = 2.0 * z[i] * w[i]
                w2 = w[i] * w[i]
                qa = f1[i] - zw * qv - w2 * qq
                qj = fd1[i] - zw * qa - w2 * qv
                A1[i, 0] = qq
                A1[i, 1] = qv
                A1[i, 2] = qa
                A1[i, 3] = qj
                A1[i, 4] = 2.0 * cf[i, 2] + 6.0 * h * cf[i, 3] - zw * qj - w2 * qa
            _rows_obs(R, A1, ob)
            if h <= h_f * (1.0 + 1e-9):
                nst = _candidates(h, pv, ob, n_out, R, mx, hm, arg, S, nst, q, qd, cf, pp, 0.0, h,
                                  w, z, wd)
            else:
                _take_samples(pv, ob, n_out, mx, hm, arg)
                _interval_bound(h, q, qd, pp, A0, A1, R, n_out, low, w, z, wd, amp, bnd)
                for i in range(M):
                    Tq[n_iv, i] = q[i]
                    Tv[n_iv, i] = qd[i]
                Tt[n_iv, 0] = tc
                Tt[n_iv, 1] = t1
                Tf[n_iv] = first0
                for k in range(3):
                    Tb[n_iv, k] = bnd[k]
                n_iv += 1
            for i in range(M):
                q[i] = A1[i, 0]
                qd[i] = A1[i, 1]
            tc = t1
    # branch and bound: the kept intervals by descending bound relative to the estimates
    key = np.empty(n_iv)
    for j in range(n_iv):
        kmax = 0.0
        for k in range(3):
            if Tb[j, k] > 0.0:
                kmax = max(kmax, Tb[j, k] / hm[k] if hm[k] > 0.0 else 1e300)
        key[j] = -kmax
    order = np.argsort(key)
    q0 = np.zeros(M)
    qd0 = np.zeros(M)
    for jo in range(n_iv):
        j = order[jo]
        need = False
        for k in range(3):
            if Tb[j, k] > 0.0 and Tb[j, k] >= (1.0 - _MARGIN) * hm[k]:
                need = True
        if not need:
            continue
        t0 = Tt[j, 0]
        t1 = Tt[j, 1]
        h = t1 - t0
        _forcing_ends(t0, t1, speed, positions, loads, Tf[j], seg_a, seg_b, seg_dx, seg_n,
                      seg_off, tab_phi, tab_dphi, f0, fd0, f1, fd1)
        _poly_coefficients(h, f0, fd0, f1, fd1, w, z, cf, pp)
        for i in range(M):
            q0[i] = Tq[j, i]
            qd0[i] = Tv[j, i]
        _derivatives(q0, qd0, f0, fd0, cf, w, z, A0)
        _rows_obs(R, A0, pv)
        ns = max(1, int(math.ceil(h / h_f - 1e-9)))
        tprev = 0.0
        for sidx in range(1, ns + 1):
            tau = h if sidx == ns else sidx * (h / ns)
            for i in range(M):
                qq, qv, f, fd, fdd = _poly_state(q0, qd0, w, z, wd, cf, pp, tau, Eu, 2, i)
                zw = 2.0 * z[i] * w[i]
                w2 = w[i] * w[i]
                qa = f - zw * qv - w2 * qq
                qj = fd - zw * qa - w2 * qv
                A1[i, 0] = qq
                A1[i, 1] = qv
                A1[i, 2] = qa
                A1[i, 3] = qj
                A1[i, 4] = fdd - zw * qj - w2 * qa
            _rows_obs(R, A1, ob)
            nst = _candidates(tau - tprev, pv, ob, n_out, R, mx, hm, arg, S, nst, q0, qd0, cf, pp,
                              tprev, h, w, z, wd)
            for r in range(nr):
                for k in range(5):
                    pv[r, k] = ob[r, k]
            tprev = tau
    nst = _prune(S, nst, hm)
    _poly_flush(S, nst, w, z, wd, R, mx, arg)
    res[0] = mx[0]
    res[1] = mx[1]
    res[2] = mx[2]
    res[3] = arg[0]
    res[4] = arg[1]


@njit(cache=True)
def _general_one(s, speeds, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx, seg_n,
                 seg_off, tab_phi, tab_dphi, tail, h_force_vl, f_free, spp, out):
    V = speeds[s]
    t_end = (positions[positions.size - 1] + seg_b[seg_b.size - 1]) / V + tail
    general_passage_maxima(V, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                           seg_n, seg_off, tab_phi, tab_dphi, t_end, h_force_vl, spp, out[s])


@njit(cache=True, parallel=True)
def general_sweep_parallel(speeds, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                           seg_n, seg_off, tab_phi, tab_dphi, tail, h_force_vl, f_free, spp, out):
    """Passage maxima at every speed, any mode shapes (threads over speeds)."""
    for s in prange(speeds.size):
        _general_one(s, speeds, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                     seg_n, seg_off, tab_phi, tab_dphi, tail, h_force_vl, f_free, spp, out)


@njit(cache=True)
def general_sweep_serial(speeds, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                         seg_n, seg_off, tab_phi, tab_dphi, tail, h_force_vl, f_free, spp, out):
    """As :func:`general_sweep_parallel`, on the calling thread."""
    for s in range(speeds.size):
        _general_one(s, speeds, positions, loads, omegas, zetas, R, n_out, seg_a, seg_b, seg_dx,
                     seg_n, seg_off, tab_phi, tab_dphi, tail, h_force_vl, f_free, spp, out)
