"""numba kernels of the travelling-loads solver on sine modes (see :mod:`trainbridge.solvers.moving_loads`).

Imported only when a sweep runs, so ``import trainbridge`` stays fast.

Exact-in-time recurrence of the modal equations
``q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i = f_i(t)``, ``f_i`` the modal
force per unit modal mass, for **sine modes** (``phi_i = sin(i pi x / L)``):
``f_i`` is a sum of sinusoids of frequency ``Omega_i = i pi V / L``; state
``(q, qd, u, v)`` with ``u = f_i`` and ``v = u' / Omega``. Between events
``(u, v)`` rotates by ``Omega tau``; ``q`` is the particular part
``alpha u + beta v`` plus the damped free vibration of the remainder. At an axle
entry ``v`` jumps by ``+c_i P_k``; at its exit (``sin(i pi) = 0``) by
``-(-1)^i c_i P_k``. Any other shapes: :mod:`trainbridge.solvers._general_load_kernels`.

Outputs: rows ``R[r] @ q`` of an output matrix (output points, then twist rows), each with its
own candidates; the result holds the maxima over the points, the twist and the points' indices.

Maxima: the output is sampled on the grid and at every event. In every
interval the cubic Hermite interpolant of the exact values and derivatives
(velocity for ``w``, jerk for ``w''``) points at the interior extrema; each
candidate that may matter is then located on the **exact** solution by Newton
iterations on its derivative (the exact state at any instant of the interval
is known), so a located peak carries no interpolation error. Every value
taken is a value of the exact solution: the maxima are never above the
exact ones and below them only by a missed extremum. Candidates whose interval cannot reach
the margin (``max(|y0|, |y1|) + 4/27 h (|m0| + |m1|)``, the bound of the Hermite basis) are not
searched; a store that pruning cannot halve (a steady response) is located at once.

Sine modes, many of them: the grid follows the low modes (:data:`_LOW`); over each coarse
interval a bound of every row (the low modes' Hermite bound and interpolation error plus each
high mode's amplitude, :func:`_coarse_reaches`) decides whether the interval can hold a value
within the margin of the maxima; only those intervals are rolled back and sampled on the fine
grid of the highest mode, with the candidates above. The coarse samples are exact values too.

Speed: the hot loops touch arrays only by indexing and call scalar helpers. An array handed to
a compiled helper costs two atomic reference-count operations per call; in the first version
they were 70 % of a 1-mode passage (perf: ``NRT_incref``/``NRT_decref``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ._extrema_kernels import _MARGIN, _NEWTON, _SETTLED, _STORE, _hermite2, _prune

_DETUNE = 1e-8
_LOW = 2.0
"""Sine modes: modes up to this times the lowest frequency set the sampling grid; the others are
bounded by their amplitudes and sampled finely only where they may reach the maxima."""
_SPLIT = 12
"""The split applies when the fine grid has at least this many points per coarse one (measured:
at 3 modes, 9 per coarse point, the bound refined too often to pay: 0.38 against 0.31 ms)."""


@njit(cache=True, inline="always")
def _prop(q, qd, u, v, w, z, wd, W, al, be, tau):
    """One mode ``tau`` after the state ``(q, qd, u, v)``, exactly: ``(q, qd, u, v)`` then (scalars)."""
    hq = q - (al * u + be * v)
    hv = qd - W * (al * v - be * u)
    e = math.exp(-z * w * tau)
    c = math.cos(wd * tau)
    s = math.sin(wd * tau)
    r = z * w / wd
    nq = e * ((c + r * s) * hq + s / wd * hv)
    nv = e * (-w * w * s / wd * hq + (c - r * s) * hv)
    cr = math.cos(W * tau)
    sr = math.sin(W * tau)
    nu = u * cr + v * sr
    nw = v * cr - u * sr
    return nq + al * nu + be * nw, nv + W * (al * nw - be * nu), nu, nw


@njit(cache=True, inline="always")
def _derivs(q, qd, u, v, w, z, W):
    """Modal ``(q'', q''', q'''')`` of one mode from its state (scalars)."""
    zw = 2.0 * z * w
    w2 = w * w
    qa = u - zw * qd - w2 * q
    qj = W * v - zw * qa - w2 * qd
    qs = -W * W * u - zw * qj - w2 * qa
    return qa, qj, qs


@njit(cache=True)
def _sine_locate(S, k, w, z, wd, W, al, be, R, mx, arg):
    """Newton on the exact derivative for stored candidate ``k`` (row ``S[k]``: tau in
    ``[-h, 0]`` before the stored END state, h, estimate, kind, row, then q, qd, u, v per mode;
    the exact transition holds backward too). Every value taken updates ``mx``/``arg``."""
    M = w.size
    tau = S[k, 0]
    h = S[k, 1]
    kind = int(S[k, 3])
    row = int(S[k, 4])
    j = 0 if kind != 1 else 2  # kind 0 (w), 2 (twist): value and velocity; kind 1: w'' and w'''
    for _ in range(_NEWTON + 1):
        y0 = 0.0
        y1 = 0.0
        y2 = 0.0
        y3 = 0.0
        y4 = 0.0
        for i in range(M):
            b = 5 + 4 * i
            if tau != 0.0:
                qq, qv, nu, nw = _prop(S[k, b], S[k, b + 1], S[k, b + 2], S[k, b + 3], w[i], z[i],
                                       wd[i], W[i], al[i], be[i], tau)
            else:
                qq, qv, nu, nw = S[k, b], S[k, b + 1], S[k, b + 2], S[k, b + 3]
            qa, qj, qs = _derivs(qq, qv, nu, nw, w[i], z[i], W[i])
            c = R[row, i]
            y0 += c * qq
            y1 += c * qv
            y2 += c * qa
            y3 += c * qj
            y4 += c * qs
        if j == 0:
            y, yd, ydd = y0, y1, y2
        else:
            y, yd, ydd = y2, y3, y4
        if abs(y) > mx[kind]:
            mx[kind] = abs(y)
            if kind < 2:
                arg[kind] = row
        if ydd == 0.0 or yd * yd <= _SETTLED * abs(y * ydd):
            return
        tau = min(max(tau - yd / ydd, -h), 0.0)


@njit(cache=True)
def _flush(S, n, w, z, wd, W, al, be, R, mx, arg):
    """Locate the ``n`` stored candidates on the exact solution; returns 0."""
    for k in range(n):
        _sine_locate(S, k, w, z, wd, W, al, be, R, mx, arg)
    return 0


@njit(cache=True)
def _transitions(w, z, wd, W, dt):
    """Per mode the free transition over ``dt`` and the rotation of ``(u, v)``: ``(M, 6)``."""
    M = w.size
    E = np.empty((M, 6))
    for i in range(M):
        e = math.exp(-z[i] * w[i] * dt)
        c = math.cos(wd[i] * dt)
        s = math.sin(wd[i] * dt)
        r = z[i] * w[i] / wd[i]
        E[i, 0] = e * (c + r * s)
        E[i, 1] = e * s / wd[i]
        E[i, 2] = -w[i] * w[i] * e * s / wd[i]
        E[i, 3] = e * (c - r * s)
        E[i, 4] = math.cos(W[i] * dt)
        E[i, 5] = math.sin(W[i] * dt)
    return E


@njit(cache=True)
def _rows_now(X, D, R, ob):
    """Per row the value, velocity, acceleration and jerk of ``R[r] @ q`` from ``X`` and ``D``."""
    for r in range(R.shape[0]):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        for i in range(X.shape[0]):
            c = R[r, i]
            a0 += c * X[i, 0]
            a1 += c * X[i, 1]
            a2 += c * D[i, 0]
            a3 += c * D[i, 1]
        ob[r, 0] = a0
        ob[r, 1] = a1
        ob[r, 2] = a2
        ob[r, 3] = a3


@njit(cache=True)
def _coarse_reaches(X0, X, D, R, n_out, low, w, z, wd, W, al, be, h, amp, mx, hm, arg):
    """Whether some row may reach ``(1 - _MARGIN)`` of its kind's estimate inside a coarse interval.

    Bound per row: the cubic Hermite bound of the low modes' signal, plus its interpolation error
    ``h^4/384 max|y^(4)|``, plus the high modes' amplitudes. Between events a mode moves as a
    damped free vibration ``Re(C exp(lambda t))``, ``|lambda| = omega``, plus a harmonic
    ``Re(D exp(i Omega t))``: ``|q^(k)| <= omega^k |C| + Omega^k |D|`` over the whole interval,
    ``|C|`` and ``|D|`` from the start state. The end samples (exact values) update the maxima
    and the estimates."""
    M = w.size
    e4 = h ** 4 / 384.0
    for i in range(M):
        q, qd, u, v = X0[i, 0], X0[i, 1], X0[i, 2], X0[i, 3]
        hq = q - (al[i] * u + be[i] * v)
        hv = qd - W[i] * (al[i] * v - be[i] * u)
        C = math.sqrt(hq * hq + ((hv + z[i] * w[i] * hq) / wd[i]) ** 2)
        Dm = math.sqrt(al[i] * al[i] + be[i] * be[i]) * math.sqrt(u * u + v * v)
        w2 = w[i] * w[i]
        W2 = W[i] * W[i]
        if low[i]:
            amp[i, 0] = e4 * (w2 * w2 * C + W2 * W2 * Dm)
            amp[i, 1] = e4 * (w2 * w2 * w2 * C + W2 * W2 * W2 * Dm)
        else:
            amp[i, 0] = C + Dm
            amp[i, 1] = w2 * C + W2 * Dm
    reach = False
    for r in range(R.shape[0]):
        for kk in range(2 if r < n_out else 1):
            kind = kk if r < n_out else 2
            y0 = 0.0
            m0 = 0.0
            y1 = 0.0
            m1 = 0.0
            ye = 0.0
            extra = 0.0
            for i in range(M):
                c = R[r, i]
                if kk == 0:
                    ye += c * X[i, 0]
                else:
                    ye += c * D[i, 0]
                if low[i]:
                    if kk == 0:
                        y0 += c * X0[i, 0]
                        m0 += c * X0[i, 1]
                        y1 += c * X[i, 0]
                        m1 += c * X[i, 1]
                    else:
                        zw = 2.0 * z[i] * w[i]
                        qa = X0[i, 2] - zw * X0[i, 1] - w[i] * w[i] * X0[i, 0]
                        y0 += c * qa
                        m0 += c * (W[i] * X0[i, 3] - zw * qa - w[i] * w[i] * X0[i, 1])
                        y1 += c * D[i, 0]
                        m1 += c * D[i, 1]
                extra += abs(c) * amp[i, kk]
            ye = abs(ye)  # the end sample, an exact value
            if ye > mx[kind]:
                mx[kind] = ye
                if kind < 2:
                    arg[kind] = r
            if ye > hm[kind]:
                hm[kind] = ye
            bound = max(abs(y0), abs(y1)) + (4.0 / 27.0) * h * (abs(m0) + abs(m1)) + extra
            if bound >= (1.0 - _MARGIN) * hm[kind]:
                reach = True
    return reach


@njit(cache=True)
def sine_steps(speed, positions, span, nums, omegas, tail, spp):
    """Number of uniform steps of a sine-mode passage (the cost estimate of a sweep)."""
    t_end = (positions[positions.size - 1] + span) / speed + tail
    fmax = max(omegas.max() / (2 * math.pi), nums.max() * speed / (2 * span))
    return max(int(math.ceil(t_end * spp * fmax)), 8)


@njit(cache=True)
def sine_passage_maxima(speed, positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out,
                        tail, spp, res):
    """Maxima over one passage of the linear outputs ``R @ q`` of sine modes, into ``res``.

    ``nums``: mode numbers ``n_i`` (float; shapes ``sin(n_i pi x / L)`` on the train's line,
    amplitudes folded into ``inv_mass``: the modal force of a load ``P`` is
    ``inv_mass_i P sin(n_i pi x / L)``). ``R`` (rows, M): rows ``0 .. n_out - 1`` are output points
    (deflection ``R[r] @ q``, acceleration ``R[r] @ q''``), the others twist rows (``R[r] @ q``).
    ``res``: max |w|, max |w''| over the output rows, max |twist| (0 without twist rows), and the
    rows where the first two occur. Sampled ``spp`` times per period of the fastest component and
    at every axle entry/exit; extrema between samples located on the exact solution.
    """
    M = omegas.size
    nr = R.shape[0]
    n_ax = positions.size
    w = omegas.copy()
    z = zetas
    W = np.empty(M)
    for i in range(M):
        W[i] = nums[i] * math.pi * speed / span
        den = (w[i] ** 2 - W[i] ** 2) ** 2 + (2 * z[i] * w[i] * W[i]) ** 2
        if den < (2 * _DETUNE * w[i] ** 2) ** 2:
            w[i] = W[i] * (1.0 + _DETUNE if w[i] >= W[i] else 1.0 - _DETUNE)
    wd = np.empty(M)
    al = np.empty(M)
    be = np.empty(M)
    sgn = np.empty(M)  # v jump factor at an exit: -(-1)^n = +1 for odd n
    for i in range(M):
        wd[i] = w[i] * math.sqrt(1.0 - z[i] * z[i])
        den = (w[i] ** 2 - W[i] ** 2) ** 2 + (2 * z[i] * w[i] * W[i]) ** 2
        al[i] = (w[i] ** 2 - W[i] ** 2) / den
        be[i] = -2.0 * z[i] * w[i] * W[i] / den
        sgn[i] = 1.0 if int(nums[i]) % 2 == 1 else -1.0
    t_cross = span / speed
    t_end = (positions[n_ax - 1] + span) / speed + tail
    fmax = max(w.max() / (2 * math.pi), nums.max() * speed / (2 * span))
    n_fine = max(int(math.ceil(t_end * spp * fmax)), 8)
    # split: the grid follows the low modes; an interval is refined to the fine grid only where
    # the low modes' bound plus the high modes' amplitudes can reach the maxima
    low = np.empty(M, dtype=np.bool_)
    wmin = w.min()
    flow = 0.0
    for i in range(M):
        low[i] = w[i] <= _LOW * wmin
        if low[i]:
            flow = max(flow, w[i] / (2 * math.pi), nums[i] * speed / (2 * span))
    n_steps = max(int(math.ceil(t_end * spp * flow)), 8)
    split = n_fine >= _SPLIT * n_steps
    if not split:
        n_steps = n_fine
    dt = t_end / n_steps
    nsub = max(1, int(math.ceil(n_fine / n_steps - 1e-9)))
    E = _transitions(w, z, wd, W, dt)
    Ef = _transitions(w, z, wd, W, dt / nsub)
    amp = np.zeros((M, 2))  # per mode: bounds of the value and of the acceleration terms
    X0 = np.zeros((M, 4))
    pv0 = np.zeros((nr, 4))
    refining = False
    t_ref0 = 0.0
    t_ref1 = 0.0
    js = 0
    ns_r = 1
    X = np.zeros((M, 4))  # state q, qd, u, v per mode
    D = np.zeros((M, 3))  # q'', q''', q'''' per mode at the current instant
    ob = np.zeros((nr, 4))  # per row: y, y', y'', y''' now
    pv = np.zeros((nr, 4))  # the same at the interval's start (right-hand limits)
    mx = np.zeros(3)  # maxima of exact values: w, w'', twist
    hm = np.zeros(3)  # largest estimates (samples and Hermite extrema)
    arg = np.zeros(2, dtype=np.int64)
    # twist rows read lazily (unsplit grid): skipped over an interval where the bound
    # sum_i max_r |R[r, i]| (|q_i| at both ends + 4/27 h |q_i'| at both ends) cannot reach the
    # margin, the rule each row applies to itself (triangle inequality); their start values are
    # then formed from the state saved at the interval's start when they are needed
    lazy = (not split) and nr > n_out
    rmax = np.zeros(M)
    for r in range(n_out, nr):
        for i in range(M):
            rmax[i] = max(rmax[i], abs(R[r, i]))
    Xs = np.zeros((M, 4))
    Ds = np.zeros((M, 3))
    width = 5 + 4 * M
    S = np.zeros((_STORE, width))  # stored candidates: tau, h, estimate, kind, row, end state
    nst = 0
    tc = 0.0
    ie = 0  # next axle to enter
    ix = 0  # next axle to leave
    jg = 1  # next grid point
    first = True
    while True:
        # events at tc (axle 1 enters at t = 0): jumps of v, then right-hand limits
        jumped = first
        first = False
        while True:
            te_in = positions[ie] / speed if ie < n_ax else 1e300
            te_out = positions[ix] / speed + t_cross if ix < n_ax else 1e300
            if min(te_in, te_out) > tc:
                break
            if te_in <= te_out:
                for i in range(M):
                    X[i, 3] += inv_mass[i] * loads[ie]
                ie += 1
            else:
                for i in range(M):
                    X[i, 3] += sgn[i] * inv_mass[i] * loads[ix]
                ix += 1
            jumped = True
        if jumped:
            for i in range(M):
                D[i, 0], D[i, 1], D[i, 2] = _derivs(X[i, 0], X[i, 1], X[i, 2], X[i, 3], w[i], z[i], W[i])
            for r in range(n_out if lazy else nr):
                a0 = 0.0
                a1 = 0.0
                a2 = 0.0
                a3 = 0.0
                for i in range(M):
                    c = R[r, i]
                    a0 += c * X[i, 0]
                    a1 += c * X[i, 1]
                    a2 += c * D[i, 0]
                    a3 += c * D[i, 1]
                pv[r, 0] = a0
                pv[r, 1] = a1
                pv[r, 2] = a2
                pv[r, 3] = a3
        else:
            for r in range(n_out if lazy else nr):
                for k in range(4):
                    pv[r, k] = ob[r, k]
        if lazy:
            for i in range(M):
                for k in range(4):
                    Xs[i, k] = X[i, k]
                for k in range(3):
                    Ds[i, k] = D[i, k]
        if tc >= t_end:
            break
        if refining:
            # next point of the fine grid over the interval being refined
            js += 1
            t1 = t_ref1 if js >= ns_r else t_ref0 + js * ((t_ref1 - t_ref0) / ns_r)
            h = t1 - tc
            Eh = Ef
            hE = dt / nsub
        else:
            # next instant: the next grid point or the next event, whichever comes first
            tg = t_end if jg >= n_steps else jg * dt
            te_in = positions[ie] / speed if ie < n_ax else 1e300
            te_out = positions[ix] / speed + t_cross if ix < n_ax else 1e300
            t1 = min(tg, te_in, te_out)
            if t1 >= tg:
                jg += 1
            h = t1 - tc
            Eh = E
            hE = dt
            if split:
                for i in range(M):
                    for k in range(4):
                        X0[i, k] = X[i, k]
                for r in range(nr):
                    for k in range(4):
                        pv0[r, k] = pv[r, k]
        if abs(h - hE) <= 1e-12 * hE:
            for i in range(M):
                q, qd, u, v = X[i, 0], X[i, 1], X[i, 2], X[i, 3]
                hq = q - (al[i] * u + be[i] * v)
                hv = qd - W[i] * (al[i] * v - be[i] * u)
                nq = Eh[i, 0] * hq + Eh[i, 1] * hv
                nv = Eh[i, 2] * hq + Eh[i, 3] * hv
                nu = u * Eh[i, 4] + v * Eh[i, 5]
                nw = v * Eh[i, 4] - u * Eh[i, 5]
                X[i, 0] = nq + al[i] * nu + be[i] * nw
                X[i, 1] = nv + W[i] * (al[i] * nw - be[i] * nu)
                X[i, 2] = nu
                X[i, 3] = nw
        else:
            for i in range(M):
                X[i, 0], X[i, 1], X[i, 2], X[i, 3] = _prop(X[i, 0], X[i, 1], X[i, 2], X[i, 3], w[i], z[i],
                                                           wd[i], W[i], al[i], be[i], h)
        for i in range(M):
            D[i, 0], D[i, 1], D[i, 2] = _derivs(X[i, 0], X[i, 1], X[i, 2], X[i, 3], w[i], z[i], W[i])
        if split and not refining:
            if _coarse_reaches(X0, X, D, R, n_out, low, w, z, wd, W, al, be, h, amp, mx, hm, arg):
                # roll back and sample this interval on the fine grid
                for i in range(M):
                    for k in range(4):
                        X[i, k] = X0[i, k]
                for r in range(nr):
                    for k in range(4):
                        ob[r, k] = pv0[r, k]
                refining = True
                t_ref0 = tc
                t_ref1 = t1
                js = 0
                ns_r = max(1, int(math.ceil(h / (dt / nsub) - 1e-9)))
                continue
            tc = t1
            _rows_now(X, D, R, ob)
            continue
        tc = t1
        if refining and js >= ns_r:
            refining = False
        # samples and Hermite candidates of every row over [tc - h, tc]
        skip_tw = False
        if lazy:
            b0 = 0.0
            b1 = 0.0
            bv = 0.0
            for i in range(M):
                b0 += rmax[i] * abs(Xs[i, 0])
                b1 += rmax[i] * abs(X[i, 0])
                bv += rmax[i] * (abs(Xs[i, 1]) + abs(X[i, 1]))
            skip_tw = h > 0.0 and max(b0, b1) + (4.0 / 27.0) * h * bv < (1.0 - _MARGIN) * hm[2]
        for r in range(nr):
            if r >= n_out and lazy:
                if skip_tw:
                    continue
                a0 = 0.0
                a1 = 0.0
                a2 = 0.0
                a3 = 0.0
                for i in range(M):
                    c = R[r, i]
                    a0 += c * Xs[i, 0]
                    a1 += c * Xs[i, 1]
                    a2 += c * Ds[i, 0]
                    a3 += c * Ds[i, 1]
                pv[r, 0] = a0
                pv[r, 1] = a1
                pv[r, 2] = a2
                pv[r, 3] = a3
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            for i in range(M):
                c = R[r, i]
                a0 += c * X[i, 0]
                a1 += c * X[i, 1]
                a2 += c * D[i, 0]
                a3 += c * D[i, 1]
            ob[r, 0] = a0
            ob[r, 1] = a1
            ob[r, 2] = a2
            ob[r, 3] = a3
            for kk in range(2 if r < n_out else 1):
                kind = kk if r < n_out else 2
                j = 2 * kk
                y = abs(ob[r, j])
                if y > mx[kind]:
                    mx[kind] = y
                    if kind < 2:
                        arg[kind] = r
                if y > hm[kind]:
                    hm[kind] = y
                # |p| <= max(|y0|, |y1|) + (4/27) h (|m0| + |m1|) (bounds of the Hermite basis)
                bound = max(abs(pv[r, j]), y) + (4.0 / 27.0) * h * (abs(pv[r, j + 1]) + abs(ob[r, j + 1]))
                if h <= 0.0 or bound < (1.0 - _MARGIN) * hm[kind]:
                    continue
                nroot, tau1, val1, tau2, val2 = _hermite2(h, pv[r, j], pv[r, j + 1], ob[r, j], ob[r, j + 1])
                for c in range(nroot):
                    tau = tau1 if c == 0 else tau2
                    val = val1 if c == 0 else val2
                    if val > hm[kind]:
                        hm[kind] = val
                    if val < (1.0 - _MARGIN) * hm[kind]:
                        continue
                    if nst == _STORE:
                        nst = _prune(S, nst, hm)
                        if 2 * nst > _STORE:  # a steady response keeps them all: locate them now
                            nst = _flush(S, nst, w, z, wd, W, al, be, R, mx, arg)
                    S[nst, 0] = tau - h
                    S[nst, 1] = h
                    S[nst, 2] = val
                    S[nst, 3] = kind
                    S[nst, 4] = r
                    for i in range(M):
                        for k in range(4):
                            S[nst, 5 + 4 * i + k] = X[i, k]
                    nst += 1
    nst = _prune(S, nst, hm)
    _flush(S, nst, w, z, wd, W, al, be, R, mx, arg)
    res[0] = mx[0]
    res[1] = mx[1]
    res[2] = mx[2]
    res[3] = arg[0]
    res[4] = arg[1]


@njit(cache=True, parallel=True)
def sine_sweep_parallel(speeds, positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out, tail, spp, out):
    """Fill ``out[s, :]`` with the passage maxima at every speed (threads over speeds)."""
    for s in prange(speeds.size):
        sine_passage_maxima(speeds[s], positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out,
                            tail, spp, out[s])


@njit(cache=True)
def sine_sweep_serial(speeds, positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out, tail, spp, out):
    """As :func:`sine_sweep_parallel`, on the calling thread (small sweeps)."""
    for s in range(speeds.size):
        sine_passage_maxima(speeds[s], positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out,
                            tail, spp, out[s])
