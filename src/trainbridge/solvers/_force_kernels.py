"""numba kernel of the exact extrema of bending moments and shear forces in a passage of constant
axle loads (:func:`trainbridge.solvers.forces.passage_extrema`).

Output ``r`` (a moment or a shear at a reading point) by mode acceleration:
``y_r(t) = sum_k P_k I_r(x_k(t)) + sum_i R[r, i] (q_i(t) - f_i(t) / omega_i^2)``, with ``I_r`` the
static influence line, a cubic of the load position on every piece between breakpoints (supports
and reading points), given as ``coef[r, b, 0:4]`` in ``u = (x - xb[b]) / ell[b]``.

The time grid holds every event (an axle entering, leaving or crossing a breakpoint): inside an
interval the static part is a cubic in time and each mode's forcing is smooth. Modal forcing of
an interval (``kind``):

* 0, sine modes ``sin(n_i pi x / L)``: ``f_i = A_i sin(Omega_i t) + B_i cos(Omega_i t)`` exactly,
  the particular response harmonic (``alpha f + beta g``, ``g`` the forcing in quadrature);
* 1, any shapes: the cubic Hermite interpolant of the exact ``f_i, f_i'`` at the ends of the
  interval (given, one-sided at events), the particular response a cubic polynomial.

Either way the state of every mode at any instant of an interval is the particular response plus
the damped free vibration from the interval's start (exact under that forcing). Pass 1
(:func:`_grid_pass`) advances the state over a grid of the first mode plus every event, takes
the exact values at both ends of every interval (one-sided: the static part of the interval's
own pieces, so a shear jump at an event is seen from both sides) and bounds every output over
every interval. Pass 2 refines only the intervals whose bound reaches the extremes found
(:func:`_refine`: samples per period of the fastest component, and the interior extrema the
cubic Hermite interpolant of each sub-interval proposes located by Newton iterations on the
exact ``y' = 0`` with the exact ``y''``, :func:`_newton`). Every value taken is a value of the
exact solution. Damping below critical (``zeta < 1``) is assumed.
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit

NEWTON_STEPS = 12
"""Newton iterations at most per located extremum."""

PROPOSAL_BAND = 0.05
"""Hermite proposals of a refined interval are located when they lie within this fraction of the
range (largest minus smallest value found) of the extreme found (the interpolant's error there,
at most ``(2 pi / spp)^4 / 384`` of each mode's amplitude, is far smaller)."""

RESOLVED = 1.6
"""A mode enters the Hermite interpolant of an interval of length ``h`` where ``wmax_i h`` is at
most this (about four samples a period: interpolation error at most ``1.6^4/384 = 1.7 %`` of its
amplitude, counted in the bound); faster modes are bounded by their amplitude."""


@njit(cache=True, inline="always", _nrt=False)
def _on_range(t, speed, d, length):
    """Axles ``lo <= k < hi`` on the deck at ``t`` (positions ``d`` non-decreasing)."""
    n = d.size
    lo, hi = 0, n
    # hi: first axle not yet on (V t - d_k < 0); lo: first axle not yet off (V t - d_k <= L)
    a, b = 0, n
    while a < b:
        m = (a + b) // 2
        if speed * t - d[m] >= 0.0:
            a = m + 1
        else:
            b = m
    hi = a
    a, b = 0, n
    while a < b:
        m = (a + b) // 2
        if speed * t - d[m] > length:
            a = m + 1
        else:
            b = m
    lo = a
    return lo, hi


@njit(cache=True, inline="always", _nrt=False)
def _piece(x, xb):
    """Index of the piece ``[xb[b], xb[b + 1]]`` holding ``x``."""
    nb = xb.size - 1
    b = 0
    while b < nb - 1 and x > xb[b + 1]:
        b += 1
    return b


@njit(cache=True, inline="always", _nrt=False)
def _sine_coefficients(lo, hi, d, loads, speed, Om, cm, A, B):
    """``A_i, B_i`` of the forcing ``A sin(Omega t) + B cos(Omega t)`` of the axles ``lo..hi-1``."""
    for i in range(Om.size):
        a = 0.0
        b = 0.0
        for k in range(lo, hi):
            ph = Om[i] * d[k] / speed
            a += loads[k] * math.cos(ph)
            b -= loads[k] * math.sin(ph)
        A[i] = cm[i] * a
        B[i] = cm[i] * b


@njit(cache=True, inline="always", _nrt=False)
def _cubic_particular(f0, fd0, f1, fd1, h, w, z, P, i):
    """Forcing ``c0 + c1 tau + c2 tau^2 + c3 tau^3`` (cubic Hermite on ``[0, h]``) into ``P[i, 0:4]``
    and its polynomial particular response into ``P[i, 4:8]``."""
    s = (f1 - f0) / h
    c0, c1 = f0, fd0
    c2 = (3.0 * s - 2.0 * fd0 - fd1) / h
    c3 = (fd0 + fd1 - 2.0 * s) / (h * h)
    w2 = w * w
    a3 = c3 / w2
    a2 = (c2 - 6.0 * z * w * a3) / w2
    a1 = (c1 - 4.0 * z * w * a2 - 6.0 * a3) / w2
    a0 = (c0 - 2.0 * z * w * a1 - 2.0 * a2) / w2
    P[i, 0], P[i, 1], P[i, 2], P[i, 3] = c0, c1, c2, c3
    P[i, 4], P[i, 5], P[i, 6], P[i, 7] = a0, a1, a2, a3


@njit(cache=True, inline="always", _nrt=False)
def _start(kind, T0, q, qd, n, Om, al, be, A, B, P, H0):
    """The free vibration at the start ``T0`` of interval ``n`` (state minus the particular response)
    of every mode into ``H0[i, 0:2]``."""
    for i in range(H0.shape[0]):
        if kind == 0:
            s0, c0 = math.sin(Om[i] * T0), math.cos(Om[i] * T0)
            f0, g0 = A[i] * s0 + B[i] * c0, A[i] * c0 - B[i] * s0
            H0[i, 0] = q[n, i] - (al[i] * f0 + be[i] * g0)
            H0[i, 1] = qd[n, i] - Om[i] * (al[i] * g0 - be[i] * f0)
        else:
            H0[i, 0] = q[n, i] - P[i, 4]
            H0[i, 1] = qd[n, i] - P[i, 5]


@njit(cache=True, inline="always", _nrt=False)
def _mode_at(kind, i, T, tau, h0, hd0, w, z, Om, al, be, A, B, P, S):
    """State of mode ``i`` at ``tau`` into an interval (absolute time ``T``) whose free vibration
    starts at ``(h0, hd0)``: ``S[0:5] = q, q', f, f', f''`` (``P[i]``: the cubic forcing and
    response, kind 1)."""
    if kind == 0:
        s1, c1 = math.sin(Om * T), math.cos(Om * T)
        f, g = A * s1 + B * c1, A * c1 - B * s1
        qp, qpd = al * f + be * g, Om * (al * g - be * f)
        fd, fdd = Om * g, -Om * Om * f
    else:
        qp = P[i, 4] + tau * (P[i, 5] + tau * (P[i, 6] + tau * P[i, 7]))
        qpd = P[i, 5] + tau * (2.0 * P[i, 6] + tau * 3.0 * P[i, 7])
        f = P[i, 0] + tau * (P[i, 1] + tau * (P[i, 2] + tau * P[i, 3]))
        fd = P[i, 1] + tau * (2.0 * P[i, 2] + tau * 3.0 * P[i, 3])
        fdd = 2.0 * P[i, 2] + 6.0 * tau * P[i, 3]
    e0, e1, e2, e3 = _transition(w, z, tau)
    S[0] = qp + e0 * h0 + e1 * hd0
    S[1] = qpd + e2 * h0 + e3 * hd0
    S[2] = f
    S[3] = fd
    S[4] = fdd


@njit(cache=True, inline="always", _nrt=False)
def _static(t, tm, speed, d, loads, lo, hi, xb, ell, coef, out):
    """Static part of every output at ``t`` and its first two time derivatives into ``out[r, 0:3]``,
    each axle on the piece it holds at ``tm`` (the interval's middle: one-sided at events)."""
    nr = coef.shape[0]
    for r in range(nr):
        out[r, 0] = 0.0
        out[r, 1] = 0.0
        out[r, 2] = 0.0
    for k in range(lo, hi):
        b = _piece(speed * tm - d[k], xb)
        inv = 1.0 / ell[b]
        u = (speed * t - d[k] - xb[b]) * inv
        p0 = loads[k]
        p1 = p0 * speed * inv
        p2 = p1 * speed * inv
        for r in range(nr):
            c1, c2, c3 = coef[r, b, 1], coef[r, b, 2], coef[r, b, 3]
            out[r, 0] += p0 * (coef[r, b, 0] + u * (c1 + u * (c2 + u * c3)))
            out[r, 1] += p1 * (c1 + u * (2.0 * c2 + u * 3.0 * c3))
            out[r, 2] += p2 * (2.0 * c2 + 6.0 * u * c3)


@njit(cache=True, inline="always", _nrt=False)
def _table_at(x, s, tab, M, F, col, factor):
    """``F[i, col] += factor phi_i(x) / M_i`` and ``F[i, col + 1] += factor phi_i'(x) / M_i`` from the
    quintic Hermite shape table ``tab`` (the arrays of
    :class:`~trainbridge.solvers.moving_loads.ShapeTable`, in order) on its segment ``s``."""
    seg_a, seg_dx, seg_n, seg_off = tab[0], tab[2], tab[3], tab[4]
    phi, dphi, ddphi = tab[5], tab[6], tab[7]
    dx = seg_dx[s]
    c = min(max(int((x - seg_a[s]) / dx), 0), seg_n[s] - 1)
    u = (x - seg_a[s]) / dx - c
    j = seg_off[s] + c
    u2 = u * u
    u3 = u2 * u
    u4 = u3 * u
    u5 = u4 * u
    h0 = 1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5
    h1 = u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5
    h2 = 0.5 * (u2 - 3.0 * u3 + 3.0 * u4 - u5)
    h3 = 10.0 * u3 - 15.0 * u4 + 6.0 * u5
    h4 = -4.0 * u3 + 7.0 * u4 - 3.0 * u5
    h5 = 0.5 * (u3 - 2.0 * u4 + u5)
    g0 = -30.0 * u2 + 60.0 * u3 - 30.0 * u4
    g1 = 1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4
    g2 = 0.5 * (2.0 * u - 9.0 * u2 + 12.0 * u3 - 5.0 * u4)
    g4 = -12.0 * u2 + 28.0 * u3 - 15.0 * u4
    g5 = 0.5 * (3.0 * u2 - 8.0 * u3 + 5.0 * u4)
    for i in range(M):
        y0, y1 = phi[j, i], phi[j + 1, i]
        m0, m1 = dphi[j, i] * dx, dphi[j + 1, i] * dx
        k0, k1 = ddphi[j, i] * dx * dx, ddphi[j + 1, i] * dx * dx
        F[i, col] += factor * (y0 * h0 + m0 * h1 + k0 * h2 + y1 * h3 + m1 * h4 + k1 * h5)
        F[i, col + 1] += factor * (y0 * g0 + m0 * g1 + k0 * g2 - y1 * g0 + m1 * g4 + k1 * g5) / dx


@njit(cache=True, _nrt=False)
def _interval_forcing(kind, n, lo, hi, t, d, loads, speed, Om, cm, w, z, tab, Fa, A, B, P):
    """The forcing of interval ``n`` of every mode: ``A, B`` (sine) or, any shapes, its values and
    slopes at both ends into ``Fa[i, 0:4]`` (each axle read on the segment it holds in the
    interval's middle) and the cubic forcing and response into ``P[i]``."""
    if kind == 0:
        _sine_coefficients(lo, hi, d, loads, speed, Om, cm, A, B)
        return
    M = w.size
    seg_b = tab[1]
    for i in range(M):
        for c in range(4):
            Fa[i, c] = 0.0
    tm = 0.5 * (t[n] + t[n + 1])
    for k in range(lo, hi):
        xm = speed * tm - d[k]
        s = 0
        while s < seg_b.size - 1 and xm > seg_b[s]:
            s += 1
        _table_at(speed * t[n] - d[k], s, tab, M, Fa, 0, loads[k])
        _table_at(speed * t[n + 1] - d[k], s, tab, M, Fa, 2, loads[k])
    h = t[n + 1] - t[n]
    for i in range(M):
        Fa[i, 1] *= speed
        Fa[i, 3] *= speed
        _cubic_particular(Fa[i, 0], Fa[i, 1], Fa[i, 2], Fa[i, 3], h, w[i], z[i], P, i)


@njit(cache=True, _nrt=False)
def _outputs(kind, T, tau, tm, H0, speed, d, loads, lo, hi, w, z, Om, al, be, A, B, P, R, xb, ell, coef,
             Y, S, st):
    """``Y[r, 0:3] = y, y', y''`` of every output at ``T`` (``tau`` into an interval whose free
    vibration starts at ``H0``, :func:`_start`)."""
    M = w.size
    for r in range(R.shape[0]):
        Y[r, 0] = 0.0
        Y[r, 1] = 0.0
        Y[r, 2] = 0.0
    for i in range(M):
        _mode_at(kind, i, T, tau, H0[i, 0], H0[i, 1], w[i], z[i], Om[i], al[i], be[i], A[i], B[i], P, S)
        qdd = S[2] - 2.0 * z[i] * w[i] * S[1] - w[i] * w[i] * S[0]
        w2 = w[i] * w[i]
        r0, r1, r2 = S[0] - S[2] / w2, S[1] - S[3] / w2, qdd - S[4] / w2
        for r in range(R.shape[0]):
            Y[r, 0] += R[r, i] * r0
            Y[r, 1] += R[r, i] * r1
            Y[r, 2] += R[r, i] * r2
    _static(T, tm, speed, d, loads, lo, hi, xb, ell, coef, st)
    for r in range(R.shape[0]):
        Y[r, 0] += st[r, 0]
        Y[r, 1] += st[r, 1]
        Y[r, 2] += st[r, 2]


@njit(cache=True, inline="always", _nrt=False)
def _hermite_proposals(h, y0, s0, y1, s1, prop):
    """Interior stationary points of the cubic Hermite through ``(0, y0, s0)``, ``(h, y1, s1)``:
    ``prop[j] = (tau, value, kind)`` (kind +1 maximum, -1 minimum); returns their number."""
    # H'(tau) = s0 + 2 c2 tau + 3 c3 tau^2
    sl = (y1 - y0) / h
    c2 = (3.0 * sl - 2.0 * s0 - s1) / h
    c3 = (s0 + s1 - 2.0 * sl) / (h * h)
    a, b, c = 3.0 * c3, 2.0 * c2, s0
    r0 = -1.0
    r1 = -1.0
    if abs(a) * h < 1e-14 * (abs(b) + abs(c) / h + 1e-300):
        if b != 0.0:
            r0 = -c / b
    else:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            sq = math.sqrt(disc)
            qq = -0.5 * (b + (sq if b >= 0.0 else -sq))
            if qq != 0.0:
                r0 = qq / a
                r1 = c / qq
    m = 0
    for tau in (r0, r1):
        if 0.0 < tau < h:
            curv = 2.0 * c2 + 6.0 * c3 * tau
            prop[m, 0] = tau
            prop[m, 1] = y0 + tau * (s0 + tau * (c2 + tau * c3))
            prop[m, 2] = -1.0 if curv > 0.0 else 1.0
            m += 1
    return m


@njit(cache=True, inline="always", _nrt=False)
def _transition(w, z, h):
    """Entries ``(p11, p12, p21, p22)`` of the damped oscillator's ``exp(A h)``."""
    wd = w * math.sqrt(1.0 - z * z)
    e = math.exp(-z * w * h)
    c, s = math.cos(wd * h), math.sin(wd * h)
    return e * (c + z * w / wd * s), e * s / wd, -e * w * w / wd * s, e * (c - z * w / wd * s)


@njit(cache=True, _nrt=False)
def _grid_pass(kind, t, event, speed, d, loads, length, w, z, Om, cm, al, be, tab, Fa, R, xb,
               ell, coef, wmax, q, qd, res, env, A, B, P, Es, rot, rho, ap, inv_wd, Y0, Y1, Sp, err, sn, cn, prop):
    """Pass 1: the modal state at every grid instant into ``q, qd``, the exact values at the ends of
    every interval into ``res``, and bounds of every output over every interval into ``env[n, r]``
    (largest, smallest).

    Bound of an interval of length ``h``: the cubic Hermite interpolant of the exact values and
    slopes of the static part and of the modes with ``wmax_i h <= RESOLVED`` (its extremes),
    widened by its interpolation error ``h^4/384 max|y^(4)|`` with
    ``|R[r, i]| (omega_i^4 a_h + Omega_i^4 a_p)`` per mode (``a_h`` the envelope of the damped free
    vibration at the start, ``a_p`` the amplitude of the forced part; the static part is a cubic
    in time between events, interpolated exactly), and by ``|R[r, i]| (a_h + a_p)`` of the other
    modes, left out of the interpolant. At an instant that is no event (``event[n]`` False) the
    static part is the same from both sides."""
    nt = t.size
    M = w.size
    nr = R.shape[0]
    for i in range(M):
        sn[i] = 0.0
        cn[i] = 1.0
        inv_wd[i] = 1.0 / (w[i] * math.sqrt(1.0 - z[i] * z[i]))
    h_std = t[1] - t[0]
    for i in range(M):
        Es[i, 0], Es[i, 1], Es[i, 2], Es[i, 3] = _transition(w[i], z[i], h_std)
        rot[i, 0] = math.cos(Om[i] * h_std)
        rot[i, 1] = math.sin(Om[i] * h_std)
        if kind == 0:
            rho[i] = math.sqrt((al[i] - 1.0 / (w[i] * w[i])) ** 2 + be[i] ** 2)
    plo, phi = -1, -1
    lo, hi = 0, 0
    for n in range(nt - 1):
        h = t[n + 1] - t[n]
        tm = 0.5 * (t[n] + t[n + 1])
        while hi < d.size and speed * tm - d[hi] >= 0.0:  # the axles on the deck (tm increases)
            hi += 1
        while lo < hi and speed * tm - d[lo] > length:
            lo += 1
        if kind == 0:
            if lo != plo or hi != phi:
                _sine_coefficients(lo, hi, d, loads, speed, Om, cm, A, B)
                for i in range(M):  # amplitude of the forced part, and its fourth derivative
                    ap[i, 0] = rho[i] * math.sqrt(A[i] * A[i] + B[i] * B[i])
                    ap[i, 1] = Om[i] * Om[i] * Om[i] * Om[i] * ap[i, 0]
        else:
            _interval_forcing(kind, n, lo, hi, t, d, loads, speed, Om, cm, w, z, tab, Fa, A, B, P)
            for i in range(M):  # the forced part is a cubic in time: bounded by its coefficients
                a_p = 0.0
                hj = 1.0
                for j in range(4):
                    a_p += abs(P[i, 4 + j] - P[i, j] / (w[i] * w[i])) * hj
                    hj *= h
                ap[i, 0] = a_p
                ap[i, 1] = 0.0
        plo, phi = lo, hi
        std = abs(h - h_std) <= 1e-12 * h_std
        h4 = h * h * h * h / 384.0
        for r in range(nr):
            for j in range(3):
                Y0[r, j] = 0.0
                Y1[r, j] = 0.0
            err[r] = 0.0
        for i in range(M):
            if kind == 0:
                f0, g0 = A[i] * sn[i] + B[i] * cn[i], A[i] * cn[i] - B[i] * sn[i]
                if std and not event[n + 1]:
                    s1 = sn[i] * rot[i, 0] + cn[i] * rot[i, 1]
                    c1 = cn[i] * rot[i, 0] - sn[i] * rot[i, 1]
                else:
                    s1, c1 = math.sin(Om[i] * t[n + 1]), math.cos(Om[i] * t[n + 1])
                sn[i], cn[i] = s1, c1
                f1, g1 = A[i] * s1 + B[i] * c1, A[i] * c1 - B[i] * s1
                fd0, fd1 = Om[i] * g0, Om[i] * g1
                qp0, qpd0 = al[i] * f0 + be[i] * g0, Om[i] * (al[i] * g0 - be[i] * f0)
                qp1, qpd1 = al[i] * f1 + be[i] * g1, Om[i] * (al[i] * g1 - be[i] * f1)
            else:
                f0, fd0, f1, fd1 = Fa[i, 0], Fa[i, 1], Fa[i, 2], Fa[i, 3]
                qp0, qpd0 = P[i, 4], P[i, 5]
                qp1 = P[i, 4] + h * (P[i, 5] + h * (P[i, 6] + h * P[i, 7]))
                qpd1 = P[i, 5] + h * (2.0 * P[i, 6] + h * 3.0 * P[i, 7])
            if std:
                e0, e1, e2, e3 = Es[i, 0], Es[i, 1], Es[i, 2], Es[i, 3]
            else:
                e0, e1, e2, e3 = _transition(w[i], z[i], h)
            h0, hd0 = q[n, i] - qp0, qd[n, i] - qpd0
            q[n + 1, i] = qp1 + e0 * h0 + e1 * hd0
            qd[n + 1, i] = qpd1 + e2 * h0 + e3 * hd0
            # envelope of the damped free vibration e^(-sigma t) (C1 cos + C2 sin): |C|
            a_h = math.sqrt(h0 * h0 + ((hd0 + z[i] * w[i] * h0) * inv_wd[i]) ** 2)
            w2 = w[i] * w[i]
            v0, s0 = q[n, i] - f0 / w2, qd[n, i] - fd0 / w2
            v1, s1 = q[n + 1, i] - f1 / w2, qd[n + 1, i] - fd1 / w2
            if wmax[i] * h <= RESOLVED:
                e_mode = h4 * (w2 * w2 * a_h + ap[i, 1])
                for r in range(nr):
                    Y0[r, 1] += R[r, i] * v0
                    Y0[r, 2] += R[r, i] * s0
                    Y1[r, 1] += R[r, i] * v1
                    Y1[r, 2] += R[r, i] * s1
            else:
                e_mode = a_h + ap[i, 0]
            for r in range(nr):
                Y0[r, 0] += R[r, i] * v0
                Y1[r, 0] += R[r, i] * v1
                err[r] += abs(R[r, i]) * e_mode
        if n == 0 or event[n]:
            _static(t[n], tm, speed, d, loads, lo, hi, xb, ell, coef, Sp)
        for r in range(nr):
            Y0[r, 0] += Sp[r, 0]
            Y0[r, 1] += Sp[r, 0]
            Y0[r, 2] += Sp[r, 1]
        _static(t[n + 1], tm, speed, d, loads, lo, hi, xb, ell, coef, Sp)
        for r in range(nr):
            Y1[r, 0] += Sp[r, 0]
            Y1[r, 1] += Sp[r, 0]
            Y1[r, 2] += Sp[r, 1]
            res[r, 0] = max(res[r, 0], Y0[r, 0], Y1[r, 0])
            res[r, 1] = min(res[r, 1], Y0[r, 0], Y1[r, 0])
            m = _hermite_proposals(h, Y0[r, 1], Y0[r, 2], Y1[r, 1], Y1[r, 2], prop)
            hi_, lo_ = max(Y0[r, 1], Y1[r, 1]), min(Y0[r, 1], Y1[r, 1])
            for j in range(m):
                hi_ = max(hi_, prop[j, 1])
                lo_ = min(lo_, prop[j, 1])
            env[n, r, 0] = hi_ + err[r]
            env[n, r, 1] = lo_ - err[r]


@njit(cache=True, _nrt=False)
def _newton(kind, n, tau, h, tm, lo, hi, t, speed, d, loads, w, z, Om, al, be, A, B, P, R, xb, ell,
            coef, H0, r, res, S, st, Ye):
    """Newton iterations on ``y_r' = 0`` from ``tau`` inside ``[0, h]`` of interval ``n``, every
    value evaluated (exact) into ``res[r]``."""
    for _ in range(NEWTON_STEPS):
        _outputs(kind, t[n] + tau, tau, tm, H0, speed, d, loads, lo, hi, w, z, Om, al, be, A, B, P, R,
                 xb, ell, coef, Ye, S, st)
        res[r, 0] = max(res[r, 0], Ye[r, 0])
        res[r, 1] = min(res[r, 1], Ye[r, 0])
        if Ye[r, 2] == 0.0:
            return
        new = min(max(tau - Ye[r, 1] / Ye[r, 2], 0.0), h)
        if abs(new - tau) <= 1e-13 * h:
            return
        tau = new


@njit(cache=True, _nrt=False)
def _refine(kind, n, ns, t, speed, d, loads, length, w, z, Om, cm, al, be, tab, Fa, R, xb,
            ell, coef, q, qd, res, absolute, A, B, P, H0, S, st, Ya, Yb, Ye, prop):
    """Interval ``n`` in ``ns`` equal sub-intervals: exact values at their ends, and every interior
    extremum the cubic Hermite of a sub-interval proposes within :data:`PROPOSAL_BAND` of the range
    of the extremes found located by :func:`_newton`."""
    nr = R.shape[0]
    tm = 0.5 * (t[n] + t[n + 1])
    H = t[n + 1] - t[n]
    lo, hi = _on_range(tm, speed, d, length)
    _interval_forcing(kind, n, lo, hi, t, d, loads, speed, Om, cm, w, z, tab, Fa, A, B, P)
    _start(kind, t[n], q, qd, n, Om, al, be, A, B, P, H0)
    _outputs(kind, t[n], 0.0, tm, H0, speed, d, loads, lo, hi, w, z, Om, al, be, A, B, P, R, xb, ell,
             coef, Ya, S, st)
    for j in range(ns):
        ta = j * H / ns
        tb = H if j == ns - 1 else (j + 1) * H / ns
        _outputs(kind, t[n] + tb, tb, tm, H0, speed, d, loads, lo, hi, w, z, Om, al, be, A, B, P, R, xb,
                 ell, coef, Yb, S, st)
        for r in range(nr):
            res[r, 0] = max(res[r, 0], Yb[r, 0])
            res[r, 1] = min(res[r, 1], Yb[r, 0])
            band = PROPOSAL_BAND * (res[r, 0] - res[r, 1])
            top, bottom = res[r, 0], res[r, 1]
            if absolute[r]:
                top = max(res[r, 0], -res[r, 1])
                bottom = -top
            m = _hermite_proposals(tb - ta, Ya[r, 0], Ya[r, 1], Yb[r, 0], Yb[r, 1], prop)
            for k in range(m):
                if (prop[k, 2] > 0.0 and prop[k, 1] >= top - band) or (
                        prop[k, 2] < 0.0 and prop[k, 1] <= bottom + band):
                    _newton(kind, n, ta + prop[k, 0], H, tm, lo, hi, t, speed, d, loads, w, z, Om, al, be, A,
                            B, P, R, xb, ell, coef, H0, r, res, S, st, Ye)
        for r in range(nr):
            Ya[r, 0] = Yb[r, 0]
            Ya[r, 1] = Yb[r, 1]


@njit(cache=True, nogil=True)
def passage_extrema(kind, t, event, speed, d, loads, length, w, z, Om, cm, al, be, tab, R,
                    xb, ell, coef, wmax, absolute, spp, res):
    """Largest and smallest value of every output over the passage into ``res[r, 0:2]``.

    ``t``: the coarse grid (every event, flagged in ``event``, and samples of the slow modes);
    ``Om, cm, al, be``: sine modes' driving frequencies, ``1 / M_i`` and particular coefficients
    (kind 0); ``tab``: the arrays of the shape table
    (:class:`~trainbridge.solvers.moving_loads.ShapeTable`, kind 1); ``wmax[i]``: the fastest
    component of mode ``i`` [rad/s]; ``absolute[r]``: only ``|y_r|`` is wanted (shears). Every
    interval whose bound (:func:`_grid_pass`) reaches the extremes found so far is refined: ``spp``
    samples per period of the fastest component and Newton on every Hermite proposal
    (:func:`_refine`). Returns the number of intervals refined.
    """
    nt = t.size
    M = w.size
    nr = R.shape[0]
    q = np.zeros((nt, M))
    qd = np.zeros((nt, M))
    A = np.zeros(M)
    B = np.zeros(M)
    P = np.zeros((M, 8))
    Fa = np.zeros((M, 4))
    S = np.zeros(5)
    st = np.zeros((nr, 3))
    env = np.zeros((nt - 1, nr, 2))
    prop = np.zeros((2, 3))
    for r in range(nr):
        res[r, 0] = -np.inf
        res[r, 1] = np.inf
    _grid_pass(kind, t, event, speed, d, loads, length, w, z, Om, cm, al, be, tab, Fa, R, xb, ell,
               coef, wmax, q, qd, res, env, A, B, P, np.zeros((M, 4)), np.zeros((M, 2)), np.zeros(M),
               np.zeros((M, 2)), np.zeros(M),
               np.zeros((nr, 3)), np.zeros((nr, 3)), np.zeros((nr, 3)), np.zeros(nr), np.zeros(M), np.ones(M),
               prop)
    H0 = np.zeros((M, 2))
    Ya = np.zeros((nr, 3))
    Yb = np.zeros((nr, 3))
    Ye = np.zeros((nr, 3))
    fast = 0.0
    for i in range(M):
        fast = max(fast, wmax[i])
    refined = 0
    for n in range(nt - 1):
        need = False
        for r in range(nr):
            if absolute[r]:
                top = max(res[r, 0], -res[r, 1])
                need = need or env[n, r, 0] >= top or env[n, r, 1] <= -top
            else:
                need = need or env[n, r, 0] >= res[r, 0] or env[n, r, 1] <= res[r, 1]
        if need:
            ns = max(1, int(math.ceil((t[n + 1] - t[n]) * fast * spp / (2.0 * math.pi))))
            _refine(kind, n, ns, t, speed, d, loads, length, w, z, Om, cm, al, be, tab, Fa, R,
                    xb, ell, coef, q, qd, res, absolute, A, B, P, H0, S, st, Ya, Yb, Ye, prop)
            refined += 1
    return refined


@njit(cache=True, nogil=True)
def event_grid(t_end, h, xb, d, speed):
    """Equal steps of at most ``h`` over ``[0, t_end]`` and the events inside (axle ``k`` on the
    breakpoint ``xb[b]`` at ``(xb[b] + d[k]) / V``), merged where closer than 1e-9 h (the merged
    instant flagged as an event): ``(t, event)``."""
    n_u = max(1, int(math.ceil(t_end / h)))
    n_e = xb.size * d.size
    t = np.empty(n_u + 1 + n_e)
    tag = np.zeros(n_u + 1 + n_e, np.bool_)
    for j in range(n_u + 1):
        t[j] = t_end * j / n_u
    m = n_u + 1
    for b in range(xb.size):
        for k in range(d.size):
            te = (xb[b] + d[k]) / speed
            if 0.0 < te < t_end:
                t[m] = te
                tag[m] = True
                m += 1
    order = np.argsort(t[:m], kind="mergesort")
    out_t = np.empty(m)
    out_e = np.zeros(m, np.bool_)
    c = -1
    for j in range(m):
        tj = t[order[j]]
        if c < 0 or tj - out_t[c] > 1e-9 * h:
            c += 1
            out_t[c] = tj
        out_e[c] = out_e[c] or tag[order[j]]
    return out_t[: c + 1], out_e[: c + 1]
