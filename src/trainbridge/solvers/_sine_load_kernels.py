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

Outputs: rows ``R[r] @ q`` of an output matrix (output points, then twist rows), each sampled and
bounded on its own; the result holds the maxima over the points, the twist and the points' indices.

Maxima, in two passes. **Pass 1** advances the exact solution over a grid and every event
(axle entry or exit) and keeps the state at the start of every interval. The end of every
interval is an exact sample of every output point (maxima of ``w`` and ``w''``), and every
interval gets a rigorous bound of ``|w|`` and ``|w''|`` over the output rows and of the twist:
the cubic Hermite basis bound of the sampled signal (``max(|y0|, |y1|) + 4/27 h (|m0| + |m1|)``,
slopes: velocity for ``w``, jerk for ``w''``), plus its interpolation error
``h^4/384 max|y^(4)|``, plus the amplitude of every mode left out of the samples. Between events
a mode is a damped free vibration ``Re(C exp(lambda t))``, ``|lambda| = omega``, plus a harmonic
``Re(D exp(i Omega t))``, so ``|q^(k)| <= omega^k |C| + Omega^k |D|`` over the whole interval
(:func:`_amplitudes`). The twist rows get one common bound, the triangle inequality over the
modes with each mode's largest coefficient; only where it can reach the largest twist sampled so
far (which only grows) are the rows themselves sampled and bounded, each by the largest value of
its Hermite cubic plus the interpolation error. The twist rows read the torsion modes only and
sample those up to :data:`_LOW` times the lowest *torsion* frequency (on a simply supported deck
both torsion modes of two), not the deck's lowest.

**Pass 2** takes the intervals in decreasing order of their bounds. An interval whose bound is
below the largest exact value found so far cannot hold the maximum and is skipped; the others are
sampled at the step of the highest mode (:func:`_refine`), and in every sub-interval whose own
bound can reach the maximum the interior extrema of the Hermite interpolant are located on the
**exact** solution by Newton iterations on its derivative (:func:`_locate`). Every value taken is
a value of the exact solution: the maxima are never above the exact ones, and a maximum is missed
only if Newton started at the Hermite extremum does not reach it. An interval of many fine steps
(at least :data:`_NEST` squared: many modes) is refined in two levels (:func:`_refine_nested`):
about ``sqrt`` of them intermediate steps bound it on the modes they resolve, the others by their
amplitudes, and only the intermediate steps whose bound can reach the maximum are sampled finely.

The grid: with sine modes the frequencies grow as ``i^2``. The grid follows the low modes
(:data:`_LOW`) when the highest mode would need :data:`_SPLIT` times more points; the others
then enter pass 1 by their amplitudes only.

Speed: the hot loops touch arrays only by indexing and call scalar helpers. An array handed to
a compiled helper costs two atomic reference-count operations per call; in the first version
they were 70 % of a 1-mode passage (perf: ``NRT_incref``/``NRT_decref``). A sweep runs
:func:`sine_passages` (the passage in a loop over a chunk of speeds), which releases the GIL:
chunks of speeds run on Python threads (:func:`trainbridge.solvers._compile.in_threads`) from the
one compiled body, no parallel twin of it.
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit
from ._kernel_blocks import (
    NEWTON,
    ZERO,
    free_transition,
    hermite_bound,
    hermite_extrema,
    newton_take,
)

_DETUNE = 1e-8
_LOW = 2.0
"""Sine modes: modes up to this times the lowest frequency set the sampling grid; the others are
bounded by their amplitudes and sampled finely only where they may reach the maxima."""
_SPLIT = 1.5
"""The split applies when the fine grid has at least this many points per coarse one."""
_NEST = 4
"""An interval of at least this squared many fine steps is refined in two levels (nested grids)."""
_FEW_TWIST = 16
"""Up to this many twist rows are sampled in the first pass, each with its own bound; more share
one bound (the triangle inequality over the modes) and are sampled in the second pass only."""


@njit(cache=True, inline="always")
def _prop(q, qd, u, v, w, z, wd, W, al, be, tau):
    """One mode ``tau`` after the state ``(q, qd, u, v)``, exactly: ``(q, qd, u, v)`` then (scalars)."""
    hq = q - (al * u + be * v)
    hv = qd - W * (al * v - be * u)
    e11, e12, e21, e22 = free_transition(w, z, wd, tau)
    nq = e11 * hq + e12 * hv
    nv = e21 * hq + e22 * hv
    cr = math.cos(W * tau)
    sr = math.sin(W * tau)
    nu = u * cr + v * sr
    nw = v * cr - u * sr
    return nq + al * nu + be * nw, nv + W * (al * nw - be * nu), nu, nw


@njit(cache=True, inline="always")
def _step(q, qd, u, v, e0, e1, e2, e3, cr, sr, al, be, W):
    """One mode over a step whose free transition ``(e0, e1; e2, e3)`` and rotation ``(cr, sr)``
    of ``(u, v)`` are tabulated (:func:`_fill_transitions`), exactly: ``(q, qd, u, v)`` (scalars)."""
    hq = q - (al * u + be * v)
    hv = qd - W * (al * v - be * u)
    nq = e0 * hq + e1 * hv
    nv = e2 * hq + e3 * hv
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
def _locate(X0, h, tau, row, kind, w, z, wd, W, al, be, R, mx, arg):
    """Newton on the exact derivative of row ``row`` from ``tau`` in ``[0, h]`` after the state
    ``X0`` (M, 4); kind 0 (w) and 2 (twist): value and velocity; kind 1: w'' and w'''. Every value
    taken updates ``mx``/``arg``."""
    M = w.size
    for _ in range(NEWTON + 1):
        y0 = 0.0
        y1 = 0.0
        y2 = 0.0
        y3 = 0.0
        y4 = 0.0
        for i in range(M):
            qq, qv, nu, nw = _prop(X0[i, 0], X0[i, 1], X0[i, 2], X0[i, 3], w[i], z[i], wd[i], W[i],
                                   al[i], be[i], tau)
            qa, qj, qs = _derivs(qq, qv, nu, nw, w[i], z[i], W[i])
            c = R[row, i]
            y0 += c * qq
            y1 += c * qv
            y2 += c * qa
            y3 += c * qj
            y4 += c * qs
        tau = newton_take(kind, row, y0, y1, y2, y3, y4, tau, h, mx, arg)
        if tau < 0.0:
            return


@njit(cache=True)
def _transitions(w, z, wd, W, dt):
    """Per mode the free transition over ``dt`` and the rotation of ``(u, v)``: ``(M, 6)``."""
    M = w.size
    E = np.empty((M, 6))
    _fill_transitions(w, z, wd, W, dt, E)
    return E


@njit(cache=True)
def _fill_transitions(w, z, wd, W, dt, E):
    """Per mode the damped free transition over ``dt`` into ``E[i, 0:4]`` and the rotation of
    ``(u, v)`` into ``E[i, 4:6]``."""
    for i in range(w.size):
        E[i, 0], E[i, 1], E[i, 2], E[i, 3] = free_transition(w[i], z[i], wd[i], dt)
        E[i, 4] = math.cos(W[i] * dt)
        E[i, 5] = math.sin(W[i] * dt)


@njit(cache=True, inline="always")
def _amplitudes(q, qd, u, v, w, z, wd, W, al, be):
    """``(|C|, |D|)``: amplitude of the damped free vibration and of the harmonic of one mode over
    an interval without events, from its state at the start (scalars). ``|q^(k)| <= omega^k |C|
    + Omega^k |D|`` over the whole interval (``|lambda| = omega``; the free part only decays)."""
    hq = q - (al * u + be * v)
    hv = qd - W * (al * v - be * u)
    C = math.sqrt(hq * hq + ((hv + z * w * hq) / wd) ** 2)
    Dm = math.sqrt(al * al + be * be) * math.sqrt(u * u + v * v)
    return C, Dm


@njit(cache=True)
def sine_steps(speed, positions, span, nums, omegas, tail, spp):
    """Number of uniform steps of a sine-mode passage (the cost estimate of a sweep)."""
    t_end = (positions[positions.size - 1] + span) / speed + tail
    fmax = max(omegas.max() / (2 * math.pi), nums.max() * speed / (2 * span))
    return max(int(math.ceil(t_end * spp * fmax)), 8)


@njit(cache=True)
def _refine(X0, hf, ns, r0, r1, n_out, need, w, z, wd, W, al, be, R, Et, Xs, Xe, Dd, amp, prow, erow,
            mx, arg):
    """Sample an interval without events from its start state ``X0`` at ``ns`` steps ``hf``
    (transitions ``Et``) for rows ``r0 .. r1 - 1`` and the kinds flagged in ``need``; in every
    sub-interval whose bound can reach the maximum of its kind, the Hermite extrema are located
    on the exact solution (:func:`_locate`). Bound of a row over a sub-interval: its cubic Hermite
    basis bound plus the interpolation error ``hf^4/384 max|y^(4)|``, per mode
    ``omega^4 |C| + Omega^4 |D|`` (:func:`_amplitudes`; ``^6`` for the acceleration)."""
    M = w.size
    e4 = hf ** 4 / 384.0
    for i in range(M):
        q, qd, u, v = X0[i, 0], X0[i, 1], X0[i, 2], X0[i, 3]
        C, Dm = _amplitudes(q, qd, u, v, w[i], z[i], wd[i], W[i], al[i], be[i])
        w4 = w[i] ** 4
        W4 = W[i] ** 4
        amp[i, 0] = e4 * (w4 * C + W4 * Dm)
        amp[i, 1] = e4 * (w4 * w[i] * w[i] * C + W4 * W[i] * W[i] * Dm)
        for k in range(4):
            Xe[i, k] = X0[i, k]
        qa, qj, _ = _derivs(q, qd, u, v, w[i], z[i], W[i])
        Dd[i, 0] = qa
        Dd[i, 1] = qj
    for r in range(r0, r1):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        x0 = 0.0
        x1 = 0.0
        for i in range(M):
            c = R[r, i]
            a0 += c * Xe[i, 0]
            a1 += c * Xe[i, 1]
            a2 += c * Dd[i, 0]
            a3 += c * Dd[i, 1]
            x0 += abs(c) * amp[i, 0]
            x1 += abs(c) * amp[i, 1]
        prow[r, 0] = a0
        prow[r, 1] = a1
        prow[r, 2] = a2
        prow[r, 3] = a3
        erow[r, 0] = x0
        erow[r, 1] = x1
        for kk in range(2 if r < n_out else 1):  # the start is an exact value too
            kind = kk if r < n_out else 2
            y = abs(prow[r, 2 * kk])
            if need[kind] and y > mx[kind]:
                mx[kind] = y
                if kind < 2:
                    arg[kind] = r
    for s in range(ns):
        for i in range(M):
            q, qd, u, v = Xe[i, 0], Xe[i, 1], Xe[i, 2], Xe[i, 3]
            Xs[i, 0] = q
            Xs[i, 1] = qd
            Xs[i, 2] = u
            Xs[i, 3] = v
            nq, nv, nu, nw = _step(q, qd, u, v, Et[i, 0], Et[i, 1], Et[i, 2], Et[i, 3], Et[i, 4],
                                   Et[i, 5], al[i], be[i], W[i])
            Xe[i, 0] = nq
            Xe[i, 1] = nv
            Xe[i, 2] = nu
            Xe[i, 3] = nw
            qa, qj, _ = _derivs(nq, nv, nu, nw, w[i], z[i], W[i])
            Dd[i, 0] = qa
            Dd[i, 1] = qj
        for r in range(r0, r1):
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            for i in range(M):
                c = R[r, i]
                a0 += c * Xe[i, 0]
                a1 += c * Xe[i, 1]
                a2 += c * Dd[i, 0]
                a3 += c * Dd[i, 1]
            for kk in range(2 if r < n_out else 1):
                kind = kk if r < n_out else 2
                if not need[kind]:
                    continue
                j = 2 * kk
                y0 = prow[r, j]
                m0 = prow[r, j + 1]
                y1 = a0 if kk == 0 else a2
                m1 = a1 if kk == 0 else a3
                err = erow[r, kk]
                if abs(y1) > mx[kind]:
                    mx[kind] = abs(y1)
                    if kind < 2:
                        arg[kind] = r
                bound = hermite_bound(hf, y0, m0, y1, m1) + err
                if bound < mx[kind]:
                    continue
                nroot, tau1, val1, tau2, val2 = hermite_extrema(hf, y0, m0, y1, m1)
                for c2 in range(nroot):
                    tau = tau1 if c2 == 0 else tau2
                    val = val1 if c2 == 0 else val2
                    if val + err >= mx[kind]:
                        _locate(Xs, hf, tau, r, kind, w, z, wd, W, al, be, R, mx, arg)
            prow[r, 0] = a0
            prow[r, 1] = a1
            prow[r, 2] = a2
            prow[r, 3] = a3


@njit(cache=True)
def _refine_nested(X0, h, ns, hsub, spp, n_out, need, w, z, wd, W, al, be, R, EA, Et, XA, XB, LA, PA,
                   Xs, Xe, Dd, amp, prow, erow, mx, arg):
    """The output rows over an interval without events that needs ``ns`` fine steps, in two levels:
    ``na ~ sqrt(ns)`` intermediate steps sampled on the modes they resolve (``omega h_a <= 2 pi /
    spp``; the others by their amplitudes from the start state ``X0``: without events a mode's free
    amplitude only decays and its harmonic's is constant), then the fine sampling (:func:`_refine`)
    only of the intermediate steps whose bound can reach the maximum. Every intermediate sample is
    an exact value (all modes are advanced). ``XA``, ``XB``, ``LA`` (M, 3), ``PA`` (rows, 6): scratch."""
    M = w.size
    na = int(math.ceil(math.sqrt(ns)))
    ha = h / na
    nf = max(1, int(math.ceil(ha / hsub - 1e-9)))
    hf = ha / nf
    _fill_transitions(w, z, wd, W, ha, EA)
    _fill_transitions(w, z, wd, W, hf, Et)
    wcut = 2.0 * math.pi / (spp * ha)
    e4 = ha ** 4 / 384.0
    for i in range(M):
        C, Dm = _amplitudes(X0[i, 0], X0[i, 1], X0[i, 2], X0[i, 3], w[i], z[i], wd[i], W[i], al[i], be[i])
        w2 = w[i] * w[i]
        W2 = W[i] * W[i]
        if max(w[i], W[i]) <= wcut:  # resolved: sampled, with the Hermite interpolation error
            LA[i, 0] = e4 * (w2 * w2 * C + W2 * W2 * Dm)
            LA[i, 1] = e4 * (w2 * w2 * w2 * C + W2 * W2 * W2 * Dm)
            LA[i, 2] = 1.0
        else:
            LA[i, 0] = C + Dm
            LA[i, 1] = w2 * C + W2 * Dm
            LA[i, 2] = 0.0
        for k in range(4):
            XA[i, k] = X0[i, k]
    for r in range(n_out):  # per row: the resolved y, y', y'', y-jerk at the step's start, bound terms
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        x0 = 0.0
        x1 = 0.0
        for i in range(M):
            c = R[r, i]
            x0 += abs(c) * LA[i, 0]
            x1 += abs(c) * LA[i, 1]
            if LA[i, 2] != 0.0:
                qa, qj, _ = _derivs(XA[i, 0], XA[i, 1], XA[i, 2], XA[i, 3], w[i], z[i], W[i])
                a0 += c * XA[i, 0]
                a1 += c * XA[i, 1]
                a2 += c * qa
                a3 += c * qj
        PA[r, 0] = a0
        PA[r, 1] = a1
        PA[r, 2] = a2
        PA[r, 3] = a3
        PA[r, 4] = x0
        PA[r, 5] = x1
    for s in range(na):
        for i in range(M):
            nq, nv, nu, nw = _step(XA[i, 0], XA[i, 1], XA[i, 2], XA[i, 3], EA[i, 0], EA[i, 1], EA[i, 2],
                                   EA[i, 3], EA[i, 4], EA[i, 5], al[i], be[i], W[i])
            XB[i, 0] = nq
            XB[i, 1] = nv
            XB[i, 2] = nu
            XB[i, 3] = nw
        deep = False
        for r in range(n_out):
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            a3 = 0.0
            f0 = 0.0
            f2 = 0.0
            for i in range(M):
                c = R[r, i]
                qa, qj, _ = _derivs(XB[i, 0], XB[i, 1], XB[i, 2], XB[i, 3], w[i], z[i], W[i])
                f0 += c * XB[i, 0]
                f2 += c * qa
                if LA[i, 2] != 0.0:
                    a0 += c * XB[i, 0]
                    a1 += c * XB[i, 1]
                    a2 += c * qa
                    a3 += c * qj
            if need[0] and abs(f0) > mx[0]:  # exact samples
                mx[0] = abs(f0)
                arg[0] = r
            if need[1] and abs(f2) > mx[1]:
                mx[1] = abs(f2)
                arg[1] = r
            b0 = hermite_bound(ha, PA[r, 0], PA[r, 1], a0, a1) + PA[r, 4]
            b1 = hermite_bound(ha, PA[r, 2], PA[r, 3], a2, a3) + PA[r, 5]
            if (need[0] and b0 >= mx[0]) or (need[1] and b1 >= mx[1]):
                deep = True
            PA[r, 0] = a0
            PA[r, 1] = a1
            PA[r, 2] = a2
            PA[r, 3] = a3
        if deep:
            _refine(XA, hf, nf, ZERO, n_out, n_out, need, w, z, wd, W, al, be, R, Et, Xs, Xe, Dd, amp, prow,
                    erow, mx, arg)
        for i in range(M):
            for k in range(4):
                XA[i, k] = XB[i, k]


@njit(cache=True)
def _second_pass(nint, B, H, ST, split, hsub, Ef, spp, n_out, has_tw, w, z, wd, W, al, be, R, mx,
                 arg):
    """Pass 2 of :func:`sine_passage_maxima`: the ``nint`` intervals of pass 1 (bounds ``B``,
    lengths ``H``, start states ``ST``) whose bound can reach the maxima ``mx``, in decreasing order
    of the bound (a bound below the largest exact value found cannot hold the maximum), sampled
    finely (:func:`_refine`, :func:`_refine_nested`; ``Ef``: the transitions over ``hsub``)."""
    M = w.size
    nr = R.shape[0]
    Et = np.empty((M, 6))
    Xs = np.empty((M, 4))
    Xe = np.empty((M, 4))
    Dd = np.empty((M, 2))
    amp = np.empty((M, 2))
    prow = np.empty((nr, 4))
    erow = np.empty((nr, 2))
    need = np.zeros(3, dtype=np.bool_)
    EA = np.empty((M, 6))
    XA = np.empty((M, 4))
    XB = np.empty((M, 4))
    LA = np.empty((M, 3))
    PA = np.empty((max(n_out, 1), 6))
    for part in range(2):
        if part == 1 and not has_tw:
            break
        if part == 0 and n_out == 0:
            continue
        ncand = 0
        for n in range(nint):
            if part == 0:
                if B[n, 0] >= mx[0] or B[n, 1] >= mx[1]:
                    ncand += 1
            elif B[n, 2] > 0.0 and B[n, 2] >= mx[2]:
                ncand += 1
        cand = np.empty(ncand, dtype=np.int64)
        key = np.empty(ncand)
        k = 0
        for n in range(nint):
            if part == 0:
                if B[n, 0] >= mx[0] or B[n, 1] >= mx[1]:
                    cand[k] = n
                    key[k] = -max(B[n, 0] / max(mx[0], 1e-300), B[n, 1] / max(mx[1], 1e-300))
                    k += 1
            elif B[n, 2] > 0.0 and B[n, 2] >= mx[2]:
                cand[k] = n
                key[k] = -B[n, 2]
                k += 1
        order = np.argsort(key)
        for o in range(ncand):
            n = cand[order[o]]
            if part == 0:
                need[0] = B[n, 0] >= mx[0]
                need[1] = B[n, 1] >= mx[1]
                need[2] = False
                if not (need[0] or need[1]):
                    continue
                r0 = 0
                r1 = n_out
            else:
                if B[n, 2] < mx[2]:
                    break
                need[0] = False
                need[1] = False
                need[2] = True
                r0 = n_out
                r1 = nr
            h = H[n]
            ns = max(1, int(math.ceil(h / hsub - 1e-9))) if split else 1
            if part == 0 and ns >= _NEST * _NEST:
                _refine_nested(ST[n], h, ns, hsub, spp, n_out, need, w, z, wd, W, al, be, R, EA, Et, XA, XB,
                               LA, PA, Xs, Xe, Dd, amp, prow, erow, mx, arg)
                continue
            hf = h / ns
            if abs(hf - hsub) <= 1e-12 * hsub:
                for i in range(M):
                    for kk in range(6):
                        Et[i, kk] = Ef[i, kk]
            else:
                _fill_transitions(w, z, wd, W, hf, Et)
            _refine(ST[n], hf, ns, r0, r1, n_out, need, w, z, wd, W, al, be, R, Et, Xs, Xe, Dd, amp,
                    prow, erow, mx, arg)


@njit(cache=True)
def sine_passage_maxima(speed, positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out,
                        tail, spp, res):
    """Maxima over one passage of the linear outputs ``R @ q`` of sine modes, into ``res``.

    ``nums``: mode numbers ``n_i`` (float; shapes ``sin(n_i pi x / L)`` on the train's line,
    amplitudes folded into ``inv_mass``: the modal force of a load ``P`` is
    ``inv_mass_i P sin(n_i pi x / L)``). ``R`` (rows, M): rows ``0 .. n_out - 1`` are output points
    (deflection ``R[r] @ q``, acceleration ``R[r] @ q''``), the others twist rows (``R[r] @ q``).
    ``res``: max |w|, max |w''| over the output rows, max |twist| (0 without twist rows), and the
    rows where the first two occur. Module docstring: the grid, the bounds and the two passes.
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
    t_in = np.empty(n_ax)
    for k in range(n_ax):
        t_in[k] = positions[k] / speed
    t_cross = span / speed
    t_end = (positions[n_ax - 1] + span) / speed + tail
    fmax = max(w.max() / (2 * math.pi), nums.max() * speed / (2 * span))
    n_fine = max(int(math.ceil(t_end * spp * fmax)), 8)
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
        for i in range(M):
            low[i] = True
    dt = t_end / n_steps
    nsub = max(1, int(math.ceil(n_fine / n_steps - 1e-9))) if split else 1
    hsub = dt / nsub
    E = _transitions(w, z, wd, W, dt)
    Ef = _transitions(w, z, wd, W, hsub)
    ext = np.empty((M, 3))  # per mode: the terms of |w|, |w''| and the twist bounds
    # ---- pass 1: the exact solution on the grid and at every event; a bound per interval
    cap = n_steps + 2 * n_ax + 2
    ST = np.empty((cap + 1, M, 4))  # state at the start of every interval (right-hand limit)
    H = np.empty(cap)
    B = np.zeros((cap, 3))  # bounds of |w|, |w''| over the output rows, of the twist (common)
    rmax = np.zeros(M)
    for r in range(n_out, nr):
        for i in range(M):
            rmax[i] = max(rmax[i], abs(R[r, i]))
    has_tw = nr > n_out
    tcol = np.empty(M, dtype=np.int64)  # the modes the twist rows read (the torsion modes)
    ntc = 0
    wtw = 1e300
    for i in range(M):
        if rmax[i] > 0.0:
            tcol[ntc] = i
            ntc += 1
            wtw = min(wtw, w[i])
    # the twist rows sample the modes up to _LOW times their own lowest (not the deck's lowest)
    lowtw = np.empty(M, dtype=np.bool_)
    outm = np.zeros(M, dtype=np.bool_)  # modes some output row reads (their w'' is needed)
    for i in range(M):
        lowtw[i] = low[i] or w[i] <= _LOW * wtw * (1.0 + 1e-9)
        for r in range(n_out):
            outm[i] = outm[i] or R[r, i] != 0.0
    X = np.zeros((M, 4))
    D = np.zeros((M, 2))
    pl = np.zeros((nr, 4))  # per row at the interval's start: low-mode y, y', y'', y'''
    few_tw = nr - n_out <= _FEW_TWIST  # twist rows sampled in pass 1, each with its own bound
    mx = np.zeros(3)
    arg = np.zeros(2, dtype=np.int64)
    tw_kept = True  # pl holds the twist rows at the interval's start
    nint = ZERO  # (int64 from the start: one compilation of _second_pass)
    tc = 0.0
    ie = 0
    ix = 0
    jg = 1
    first = True
    while True:
        jumped = first
        first = False
        while True:
            te_in = t_in[ie] if ie < n_ax else 1e300
            te_out = t_in[ix] + t_cross if ix < n_ax else 1e300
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
                qa, qj, _ = _derivs(X[i, 0], X[i, 1], X[i, 2], X[i, 3], w[i], z[i], W[i])
                D[i, 0] = qa
                D[i, 1] = qj
            for r in range(n_out):
                a0 = 0.0
                a1 = 0.0
                a2 = 0.0
                a3 = 0.0
                for i in range(M):
                    if low[i]:
                        c = R[r, i]
                        a0 += c * X[i, 0]
                        a1 += c * X[i, 1]
                        a2 += c * D[i, 0]
                        a3 += c * D[i, 1]
                pl[r, 0] = a0
                pl[r, 1] = a1
                pl[r, 2] = a2
                pl[r, 3] = a3
        for i in range(M):
            for k in range(4):
                ST[nint, i, k] = X[i, k]
        if tc >= t_end:
            break
        tg = t_end if jg >= n_steps else jg * dt
        te_in = t_in[ie] if ie < n_ax else 1e300
        te_out = t_in[ix] + t_cross if ix < n_ax else 1e300
        t1 = min(tg, te_in, te_out)
        if t1 >= tg:
            jg += 1
        h = t1 - tc
        H[nint] = h
        e4 = h ** 4 / 384.0
        # per mode: the bound terms over this interval (from the start state), then the step
        b_tw = 0.0
        for i in range(M):
            q, qd, u, v = X[i, 0], X[i, 1], X[i, 2], X[i, 3]
            C, Dm = _amplitudes(q, qd, u, v, w[i], z[i], wd[i], W[i], al[i], be[i])
            if abs(h - dt) <= 1e-12 * dt:
                X[i, 0], X[i, 1], X[i, 2], X[i, 3] = _step(q, qd, u, v, E[i, 0], E[i, 1], E[i, 2], E[i, 3],
                                                           E[i, 4], E[i, 5], al[i], be[i], W[i])
            else:
                X[i, 0], X[i, 1], X[i, 2], X[i, 3] = _prop(q, qd, u, v, w[i], z[i], wd[i], W[i],
                                                           al[i], be[i], h)
            if outm[i]:
                qa, qj, _ = _derivs(X[i, 0], X[i, 1], X[i, 2], X[i, 3], w[i], z[i], W[i])
                D[i, 0] = qa
                D[i, 1] = qj
            w2 = w[i] * w[i]
            W2 = W[i] * W[i]
            e0 = e4 * (w2 * w2 * C + W2 * W2 * Dm)
            if low[i]:
                a0 = e0
                a1 = e4 * (w2 * w2 * w2 * C + W2 * W2 * W2 * Dm)
            else:
                a0 = C + Dm
                a1 = w2 * C + W2 * Dm
            if lowtw[i]:
                bq = hermite_bound(h, q, qd, X[i, 0], X[i, 1]) + e0
                ext[i, 2] = e0
            else:
                bq = C + Dm
                ext[i, 2] = bq
            b_tw += rmax[i] * bq
            ext[i, 0] = a0  # the high modes' amplitudes, the low modes' interpolation errors
            ext[i, 1] = a1
        B[nint, 2] = b_tw
        b0 = 0.0
        b1 = 0.0
        for r in range(n_out):
            f0 = 0.0
            f2 = 0.0
            l0 = 0.0
            l1 = 0.0
            l2 = 0.0
            l3 = 0.0
            x0 = 0.0
            x1 = 0.0
            for i in range(M):
                c = R[r, i]
                f0 += c * X[i, 0]
                f2 += c * D[i, 0]
                x0 += abs(c) * ext[i, 0]
                x1 += abs(c) * ext[i, 1]
                if low[i]:
                    l0 += c * X[i, 0]
                    l1 += c * X[i, 1]
                    l2 += c * D[i, 0]
                    l3 += c * D[i, 1]
            if abs(f0) > mx[0]:
                mx[0] = abs(f0)
                arg[0] = r
            if abs(f2) > mx[1]:
                mx[1] = abs(f2)
                arg[1] = r
            b0 = max(b0, hermite_bound(h, pl[r, 0], pl[r, 1], l0, l1) + x0)
            b1 = max(b1, hermite_bound(h, pl[r, 2], pl[r, 3], l2, l3) + x1)
            pl[r, 0] = l0
            pl[r, 1] = l1
            pl[r, 2] = l2
            pl[r, 3] = l3
        B[nint, 0] = b0
        B[nint, 1] = b1
        if has_tw and few_tw and b_tw >= mx[2]:
            # the rows only where the common bound can reach the largest twist sampled so far
            # (it only grows); their values at the start from the stored state if not kept
            if not tw_kept:
                for r in range(n_out, nr):
                    l0 = 0.0
                    l1 = 0.0
                    for j in range(ntc):
                        i = tcol[j]
                        if lowtw[i]:
                            c = R[r, i]
                            l0 += c * ST[nint, i, 0]
                            l1 += c * ST[nint, i, 1]
                    pl[r, 0] = l0
                    pl[r, 1] = l1
            tw_kept = True
            bt = 0.0
            for r in range(n_out, nr):
                f0 = 0.0
                l0 = 0.0
                l1 = 0.0
                x0 = 0.0
                for j in range(ntc):
                    i = tcol[j]
                    c = R[r, i]
                    f0 += c * X[i, 0]
                    x0 += abs(c) * ext[i, 2]
                    if lowtw[i]:
                        l0 += c * X[i, 0]
                        l1 += c * X[i, 1]
                if abs(f0) > mx[2]:
                    mx[2] = abs(f0)
                y0 = pl[r, 0]
                m0 = pl[r, 1]
                br = hermite_bound(h, y0, m0, l0, l1) + x0
                if br >= mx[2]:  # the largest |value| of the Hermite cubic, its interpolation error
                    nroot, _, v1, _, v2 = hermite_extrema(h, y0, m0, l0, l1)
                    pm = max(abs(y0), abs(l0))
                    if nroot > 0:
                        pm = max(pm, v1)
                    if nroot > 1:
                        pm = max(pm, v2)
                    br = min(br, pm * (1.0 + 1e-12) + x0)
                bt = max(bt, br)
                pl[r, 0] = l0
                pl[r, 1] = l1
            B[nint, 2] = min(b_tw, bt)
        else:
            tw_kept = False
        nint += 1
        tc = t1
    # ---- pass 2: intervals whose bound can reach the maxima, in decreasing order of the bound
    _second_pass(nint, B, H, ST, split, hsub, Ef, spp, n_out, has_tw, w, z, wd, W, al, be, R, mx,
                 arg)
    res[0] = mx[0]
    res[1] = mx[1]
    res[2] = mx[2]
    res[3] = arg[0]
    res[4] = arg[1]


@njit(cache=True, nogil=True)
def sine_passages(speeds, first, stop, positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out,
                  tail, spp, out):
    """:func:`sine_passage_maxima` at the speeds ``speeds[first:stop]`` into ``out[first:stop]``.

    The one sweep kernel: a sweep calls it once on the calling thread, or once per chunk of
    speeds from several Python threads (it releases the GIL). A call per chunk, not per speed:
    Python's call of a kernel of 13 arguments (a few microseconds) was 6 % of the HSLM-A envelope
    of three sine modes, this loop costs 1.6 s of compiling (docs/benchmarks.md)."""
    for s in range(first, stop):
        sine_passage_maxima(speeds[s], positions, loads, span, nums, inv_mass, omegas, zetas, R, n_out,
                            tail, spp, out[s])
