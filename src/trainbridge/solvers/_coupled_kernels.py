"""Numba kernels of the coupled train-bridge integration (see :mod:`trainbridge.solvers.coupled`).

Newmark average-acceleration (trapezoidal) scheme of :mod:`trainbridge.solvers._newmark`,
acceleration form, bridge modal frequencies pre-warped (``omega' = (2/h) tan(omega h / 2)``), with
the vehicle's internal DOFs condensed onto the bridge modes block by block:
the vehicle is split into independent components (power cars, articulated
ensembles, SIM axles...), each with constant matrices, so the Newmark
matrix ``S_tt = M_tt + h/2 C_tt + h^2/4 K_tt`` of every component is
inverted once per step size and the coupling goes only through the wheels
that are on the bridge (Schur complement on the M bridge modes).

Any structure of the structure protocol: mode shapes from :mod:`trainbridge.solvers.shapes`
(sine recurrence or Hermite table, evaluated by :func:`trainbridge.solvers._shape_kernels.evaluate`),
one modal mass per mode, the bridge from ``x = 0`` to ``x = length``, a grid event whenever an
axle crosses a support.

All arrays are SI; see the module docstring of ``coupled`` for the equations.
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit
from ._modal_propagator import (
    MARGIN,
    SUB_STEP_PHASE,
    affine_step,
    cubic_extrema,
    locate,
    poly_derivs,
    poly_response,
    state_at,
    step_coefficients,
)
from ._newmark import correct_row, modal_step, predict, predict_row, prewarp
from ._shape_kernels import evaluate as _eval_shapes

SUMMARY = 10
"""Entries of a passage summary (see :func:`passage`)."""

FORCE_TREND = True
"""Exact modal step: the in-step force correction takes the contact force's change over the
step from the previous step (else the force is held at its start value in the correction)."""


@njit(cache=True, nogil=True)
def time_grid(d, supports, speed, t_end, h0):
    """Event-aligned time grid: every instant ``(d_k + s_j)/V`` when an axle crosses a support
    ``s_j`` (entry ``s = 0``, exit ``s = length``, interior supports) is a grid point.

    Between consecutive events the interval is cut into equal steps no longer
    than ``h0``. Returns ``(starts, steps, counts)``: interval start times [s],
    step sizes [s] and numbers of steps.
    """
    n = d.size
    ns = supports.size
    ev = np.empty(ns * n + 2)
    for j in range(ns):
        for k in range(n):
            ev[j * n + k] = (d[k] + supports[j]) / speed
    ev[ns * n] = 0.0
    ev[ns * n + 1] = t_end
    ev = np.sort(ev)
    tol = 1e-6 * h0
    starts = np.empty(ev.size)
    ends = np.empty(ev.size)
    m = 0
    last = 0.0
    for i in range(ev.size):
        e = ev[i]
        e = min(e, t_end)
        if e - last > tol:
            starts[m] = last
            ends[m] = e
            m += 1
            last = e
    if t_end - last > 0.0 and m > 0:  # a last sliver shorter than tol: extend the last interval
        ends[m - 1] = t_end
    steps = np.empty(m)
    counts = np.empty(m, dtype=np.int64)
    for i in range(m):
        dt = ends[i] - starts[i]
        c = int(math.ceil(dt / h0 - 1e-9))
        c = max(c, 1)
        counts[i] = c
        steps[i] = dt / c
    return starts[:m], steps, counts


@njit(cache=True)
def grid_times(starts, steps, counts):
    """All time points of a grid from :func:`time_grid` (t = 0 first)."""
    n = 1
    for i in range(counts.size):
        n += counts[i]
    t = np.empty(n)
    t[0] = 0.0
    j = 1
    for i in range(counts.size):
        for s in range(1, counts[i] + 1):
            if s == counts[i] and i + 1 < counts.size:
                t[j] = starts[i + 1]
            else:
                t[j] = starts[i] + s * steps[i]
            j += 1
    return t


@njit(cache=True)
def _cholesky(a, n, out, c):
    """Lower Cholesky factor of the leading n x n block of the SPD matrix ``a`` into ``out[c]``."""
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= out[c, j, k] * out[c, j, k]
        if s <= 0.0:
            s = 1e-300  # not SPD: cannot happen for M + h/2 C + h^2/4 K with M > 0
        d = math.sqrt(s)
        out[c, j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= out[c, i, k] * out[c, j, k]
            out[c, i, j] = s / d
        for i in range(j):
            out[c, i, j] = 0.0


@njit(cache=True)
def _chol_solve(lo, c, n, x):
    """Solve ``(L L^T) x = b`` in place (``x`` holds b on entry), ``L = lo[c]`` (n x n)."""
    for i in range(n):
        s = x[i]
        for k in range(i):
            s -= lo[c, i, k] * x[k]
        x[i] = s / lo[c, i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= lo[c, k, i] * x[k]
        x[i] = s / lo[c, i, i]


@njit(cache=True)
def _solve_small(a, b, n):
    """Solve the n x n system ``a x = b`` in place (Gaussian elimination, partial pivoting); returns b."""
    for col in range(n):
        p = col
        best = abs(a[col, col])
        for r in range(col + 1, n):
            if abs(a[r, col]) > best:
                best = abs(a[r, col])
                p = r
        if p != col:
            for j in range(n):
                tmp = a[col, j]
                a[col, j] = a[p, j]
                a[p, j] = tmp
            tmp = b[col]
            b[col] = b[p]
            b[p] = tmp
        piv = a[col, col]
        for r in range(col + 1, n):
            f = a[r, col] / piv
            if f != 0.0:
                for j in range(col, n):
                    a[r, j] -= f * a[col, j]
                b[r] -= f * b[col]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for j in range(r + 1, n):
            s -= a[r, j] * b[j]
        b[r] = s / a[r, r]
    return b


@njit(cache=True)
def parabola_extremum(a, b, y0, y1, y2, sgn):
    """Extremum of the parabola through ``(-a, y0), (0, y1), (b, y2)`` (``sgn`` -1: the smallest, +1:
    the largest value) on ``[-a, b]``: its vertex if that is an extremum of the kind, else ``y1``."""
    d1 = (y1 - y0) / a
    d2 = (y2 - y1) / b
    c2 = (d2 - d1) / (a + b)
    if sgn * c2 >= 0.0:
        return y1
    # p(t) = y1 + beta t + c2 t^2 with beta = d1 + c2 a
    beta = d1 + c2 * a
    t = -beta / (2.0 * c2)
    if t < -a or t > b:
        return y1
    return y1 + beta * t + c2 * t * t


@njit(cache=True, nogil=True)
def passage(starts, steps, counts, speed, length, omega, zeta, modal_masses, out_mat, twist_mat,
            sine_span, knots, tphi, tdphi, tddphi,
            d, loads, comp_nt, comp_nw, comp_w, Mtt, Ctt, Ktt, Ctw, Ktw, Mww, Cww, Kww,
            nz_n, nz_i, nz_l, nz_c, nz_k, cg_n, cg, exact, exact_modes, has_track, r0, r1, r2, keep_all,
            record, t_out, w_out, a_out, f_out, summary, states):
    """One passage. Fills the histories (if ``record``) and ``summary`` =
    [max |w|, max |w''|, min F/P, max F/P, axle of min (1-based), n_steps, max car-body |z''|,
    output point of max |w| (0-based), output point of max |w''|, max |twist|]
    (contact ratios over samples with the axle on the bridge, ``0 <= V t - d_k <= length``).

    ``out_mat`` (n_out, M): the deflection at output point ``j`` is ``out_mat[j] . q`` (maxima over
    all points; the histories are those of point 0); ``twist_mat`` (n_tw, M): the deck twist at the
    points of the twist grid (``n_tw = 0``: none).

    ``sine_span, knots, tphi, tdphi, tddphi``: the mode shapes (:class:`ShapeTable.kernel_args`).
    ``cg_n[c]`` car bodies of component ``c`` whose centre-of-gravity displacement is
    ``cg[c, b, :] @ z_t`` (component-local internal DOFs); their largest ``|acceleration|`` is
    summary[6] (over the steps where the component is integrated).

    ``r0, r1, r2`` [m, 1, 1/m]: rail irregularity r, r', r'' at every grid point
    and axle (used only when ``has_track``). ``keep_all``: integrate every
    component from t = 0 to the end (else a component is integrated only
    while one of its wheels can be on the bridge; before its first entry it
    is at rest exactly, after its last exit it no longer acts on the bridge).
    ``states`` (n_steps + 1, 2 M + 2 nc ntm), or a (1, 1) dummy: if large enough, the full state
    ``[q, q', z_t, z_t']`` (z_t padded per component) at every grid point.

    ``exact_modes``: the bridge modes are stepped exactly under modal forces linear over each step
    (:mod:`trainbridge.solvers._modal_propagator`), and the maxima of ``|w|`` and ``|w''|`` are read
    also inside every step, on the exact solution, where the cubic Hermite interpolant of the
    values and their derivatives (velocity, jerk) has an interior extremum. Otherwise the bridge
    modes use the Newmark step with pre-warped frequencies and the maxima are the grid samples.

    In-step force (exact modal step): the modal force of wheel ``k`` over a step is
    ``F_k(sigma) phi_i(x_k(sigma))``, ``sigma = s / h``. The ramp between the end values carries
    ``F phi`` at both ends; the rest is added as a known force that vanishes at both ends: the
    shape along the travel is the cubic Hermite of ``phi`` and ``h V phi'`` at both ends
    (``phi = lin + sigma (1 - sigma) (A (1 - sigma) + B sigma)``, ``A = h V phi'_0 - dphi``,
    ``B = dphi - h V phi'_1``), the force linear from ``F_0`` with its change over the previous
    step (``F_1 ~ F_0 + (F_0 - F_-1) h / h_prev``): ``F phi - lin(F phi) = sigma (1 - sigma)
    (-dF dphi + (F_0 (1 - sigma) + F_1 sigma)(A (1 - sigma) + B sigma))``. With constant forces
    this is the travelling-load problem, reproduced to 1e-7 (tests/test_coupled_exact.py).
    The contact-force ratios are also read between the grid points: the extremum of the
    parabola through the last three samples of each axle on the bridge.
    In both cases every step solves for the end-of-step modal forces ``f`` (each mode's end state
    is affine in its own end force): ``(I + sum_j a_j T_j) f = sum_j a_j g_j`` over the wheels on
    the bridge, ``g_j`` the contact force with ``f = 0`` and ``T_j`` its sensitivity to ``f``
    through the wheel kinematics and the condensed vehicle.
    """
    nm = omega.size
    nc = comp_nt.size
    ntm = Mtt.shape[1]
    nwm = Mww.shape[1]
    n_axles = d.size
    # component activity window
    t_in = np.empty(nc)
    t_outc = np.empty(nc)
    for c in range(nc):
        dmin = 1e300
        dmax = -1e300
        for j in range(comp_nw[c]):
            k = comp_w[c, j]
            dmin = min(dmin, d[k])
            dmax = max(dmax, d[k])
        t_in[c] = dmin / speed
        t_outc[c] = (dmax + length) / speed
    # state
    uq = np.zeros(nm)
    vq = np.zeros(nm)
    aq = np.zeros(nm)
    ut = np.zeros((nc, ntm))
    vt = np.zeros((nc, ntm))
    at = np.zeros((nc, ntm))
    # per step-size matrices
    Lf = np.zeros((nc, ntm, ntm))
    omw = np.zeros(nm)
    coef = np.zeros((nm, 8))
    onI = np.zeros((nc, nwm), dtype=np.bool_)
    W = np.zeros((nc, ntm, nwm))
    R = np.zeros((nc, nwm, ntm))
    CQ = np.zeros((nc, nwm, nwm))
    KQ = np.zeros((nc, nwm, nwm))
    Stmp = np.zeros((ntm, ntm))
    # the components integrated in the current interval, in increasing order
    alist = np.zeros(nc, dtype=np.int64)
    n_act = 0
    # work
    uqp = np.zeros(nm)
    vqp = np.zeros(nm)
    sysm = np.zeros((nm, nm))
    rhsq = np.zeros(nm)
    Aw = np.zeros((nc, nwm, nm))
    Bw = np.zeros((nc, nwm, nm))
    Dw = np.zeros((nc, nwm, nm))
    Z0 = np.zeros((nc, nwm, nm))
    Z1 = np.zeros((nc, nwm, nm))
    Z2 = np.zeros((nc, nwm, nm))
    U0 = np.zeros(nm)
    V0 = np.zeros(nm)
    A0 = np.zeros(nm)
    s0 = np.zeros(nm)
    s1 = np.zeros(nm)
    s2 = np.zeros(nm)
    f0 = np.zeros(nm)
    u_prev = np.zeros(nm)
    v_prev = np.zeros(nm)
    a_prev = np.zeros(nm)
    troots = np.zeros(4)
    # in-step force correction (exact modal step): shapes and slopes at the step start, last forces
    cpoly = np.zeros((nm, 5))
    ph0 = np.zeros((nc, nwm, nm))
    dph0 = np.zeros((nc, nwm, nm))
    dph1 = np.zeros((nc, nwm, nm))
    valid0 = np.zeros((nc, nwm), dtype=np.bool_)
    f_last = loads.copy()
    f_prev = loads.copy()
    f_prev2 = loads.copy()
    n_on = np.zeros(n_axles, dtype=np.int64)
    h_last = 1.0
    phs = np.zeros(nm)
    dphs = np.zeros(nm)
    # read-out sub-intervals per step (exact modal step): omega_M h_sub <= SUB_STEP_PHASE
    om_max = 0.0
    for i in range(nm):
        om_max = max(om_max, omega[i])
    h_max = 0.0
    for iv in range(counts.size):
        h_max = max(h_max, steps[iv])
    nsub = 1
    rd = np.zeros((int(math.ceil(om_max * h_max / SUB_STEP_PHASE)) + 2, nm, 4))
    # responses (q, q') from rest to the unit forces sigma^n, n = 1..4, at the read-out points of
    # a step (index nsub: the step end), per step size
    cresp = np.zeros((rd.shape[0], nm, 5, 2))
    unit = np.zeros(5)
    onw = np.zeros((nc, nwm), dtype=np.bool_)
    kin = np.zeros((nc, nwm), dtype=np.bool_)
    zp = np.zeros((nc, nwm))
    zdp = np.zeros((nc, nwm))
    zddp = np.zeros((nc, nwm))
    utp = np.zeros((nc, ntm))
    vtp = np.zeros((nc, ntm))
    rhst = np.zeros((nc, ntm))
    gw = np.zeros(nwm)
    ex = np.zeros(nm)
    y = np.zeros(ntm)
    zw = np.zeros(nwm)
    zdw = np.zeros(nwm)
    zddw = np.zeros(nwm)
    phi = np.zeros(nm)
    dphi = np.zeros(nm)
    ddphi = np.zeros(nm)
    diag = np.zeros(nm)
    max_cb = 0.0
    n_out = out_mat.shape[0]
    n_tw = twist_mat.shape[0]
    # the twist involves only the torsion modes: the columns of twist_mat that are not zero
    tcols = np.zeros(nm, dtype=np.int64)
    n_tc = 0
    for i in range(nm):
        for jt in range(n_tw):
            if twist_mat[jt, i] != 0.0:
                tcols[n_tc] = i
                n_tc += 1
                break
    j_w = 0
    j_a = 0
    max_tw = 0.0
    # outputs at t = 0 (everything at rest, axle 1 at the entry)
    max_w = 0.0
    max_a = 0.0
    min_fp = 1e300
    max_fp = -1e300
    min_axle = 0
    if record:
        t_out[0] = 0.0
        w_out[0] = 0.0
        a_out[0] = 0.0
        # every axle of a component that is not integrated carries its static load
        for s in range(f_out.shape[0]):
            for k in range(n_axles):
                f_out[s, k] = loads[k]
    # the front axle is on the bridge at t = 0 (x = 0): F = P
    for k in range(n_axles):
        if -d[k] >= 0.0:
            if 1.0 < min_fp:
                min_fp = 1.0
                min_axle = k + 1
            max_fp = max(max_fp, 1.0)
    istep = 0
    keep_states = states.shape[1] >= 2 * nm + 2 * nc * ntm
    for iv in range(counts.size):
        h = steps[iv]
        b = 0.25 * h * h
        g = 0.5 * h
        t0 = starts[iv]
        if exact_modes:
            step_coefficients(omega, zeta, modal_masses, h, coef)
            nsub = max(1, int(math.ceil(om_max * h / SUB_STEP_PHASE)))
            for n in range(1, 5):
                unit[n] = 1.0
                for k in range(1, nsub + 1):
                    for i in range(nm):
                        cq, cv, _ = poly_response(i, omega, zeta, modal_masses, unit, h, k * h / nsub)
                        cresp[k, i, n, 0] = cq
                        cresp[k, i, n, 1] = cv
                unit[n] = 0.0
        else:
            # pre-warped bridge frequencies: the trapezoidal rule then oscillates at exactly omega_i
            prewarp(omega, h, omw)
        # which components are integrated in this interval; their Newmark matrices for this h
        n_act = 0
        for c in range(nc):
            # before its first entry a component is at rest (exactly, on smooth rails); after its
            # last exit it no longer acts on the bridge
            act = has_track or (t_in[c] <= t0 + 0.5 * h and (keep_all or t0 < t_outc[c] - 0.5 * h))
            if not act:
                for j in range(comp_nw[c]):
                    valid0[c, j] = False
                continue
            alist[n_act] = c
            n_act += 1
            nt = comp_nt[c]
            nw = comp_nw[c]
            # wheels on the bridge in this interval (constant: entries and exits are grid points)
            tm = t0 + 0.5 * counts[iv] * h
            for j in range(nw):
                x = speed * tm - d[comp_w[c, j]]
                onI[c, j] = x >= 0.0 and x <= length
            for i in range(nt):
                for j in range(nt):
                    Stmp[i, j] = Mtt[c, i, j] + g * Ctt[c, i, j] + b * Ktt[c, i, j]
            if nt > 0:
                _cholesky(Stmp, nt, Lf, c)
            for i in range(nt):
                for j in range(nw):
                    W[c, i, j] = g * Ctw[c, i, j] + b * Ktw[c, i, j]
            # R = W^T S^-1 (rows of the wheels on the bridge), CQ = C_ww - R C_tw, KQ = K_ww - R K_tw
            for j in range(nw):
                if not onI[c, j]:
                    continue
                for i in range(nt):
                    y[i] = W[c, i, j]
                _chol_solve(Lf, c, nt, y)
                for i in range(nt):
                    R[c, j, i] = y[i]
            for j in range(nw):
                if not onI[c, j]:
                    continue
                for l in range(nw):
                    if not onI[c, l]:
                        continue
                    sc = Cww[c, j, l]
                    sk = Kww[c, j, l]
                    for i in range(nt):
                        sc -= R[c, j, i] * Ctw[c, i, l]
                        sk -= R[c, j, i] * Ktw[c, i, l]
                    CQ[c, j, l] = sc
                    KQ[c, j, l] = sk
        for sub in range(1, counts[iv] + 1):
            istep += 1
            t_start = t0 + (sub - 1) * h
            if sub == counts[iv] and iv + 1 < counts.size:
                t1 = starts[iv + 1]
            else:
                t1 = t0 + sub * h
            # every mode's end state as an affine function of its end force f:
            # q = U0 + s0 f, q' = V0 + s1 f, q'' = A0 + s2 f
            if exact_modes:
                for i in range(nm):
                    u_prev[i] = uq[i]
                    v_prev[i] = vq[i]
                    a_prev[i] = aq[i]
                affine_step(omega, zeta, modal_masses, coef, uq, vq, aq, f0, U0, V0, A0, s0, s1, s2)
            else:
                predict(uq, vq, aq, h, uqp, vqp)
                modal_step(modal_masses, zeta, omw, h, uqp, vqp, diag, rhsq)
                for i in range(nm):
                    s2[i] = 1.0 / diag[i]
                    A0[i] = rhsq[i] * s2[i]
                    U0[i] = uqp[i] + b * A0[i]
                    V0[i] = vqp[i] + g * A0[i]
                    s0[i] = b * s2[i]
                    s1[i] = g * s2[i]
            # mode shapes at the wheels on the bridge at the end of the step; with the exact modal
            # step, the in-step force correction (see the module docstring)
            if exact_modes:
                for i in range(nm):
                    for n in range(5):
                        cpoly[i, n] = 0.0
            hv = h * speed
            for ia in range(n_act):
                c = alist[ia]
                for j in range(comp_nw[c]):
                    if not onI[c, j]:
                        valid0[c, j] = False
                        continue
                    k = comp_w[c, j]
                    x = speed * t1 - d[k]
                    _eval_shapes(x, nm, sine_span, knots, tphi, tdphi, tddphi, phi, dphi, ddphi,
                                 exact or exact_modes)
                    for i in range(nm):
                        Aw[c, j, i] = phi[i]
                    if exact:
                        for i in range(nm):
                            Bw[c, j, i] = speed * dphi[i]
                            Dw[c, j, i] = speed * speed * ddphi[i]
                    if not exact_modes:
                        continue
                    for i in range(nm):
                        dph1[c, j, i] = dphi[i]
                    fa = f_last[k]
                    df = 0.0
                    if valid0[c, j]:
                        for i in range(nm):
                            phs[i] = ph0[c, j, i]
                            dphs[i] = dph0[c, j, i]
                        if FORCE_TREND:
                            df = (f_last[k] - f_prev[k]) * h / h_last
                    else:  # the wheel has just come onto the bridge (its last force: from its last passage
                        # on the bridge, or P; it multiplies a shape change of order (h V)^2 phi'' only)
                        x0 = min(max(speed * t_start - d[k], 0.0), length)
                        _eval_shapes(x0, nm, sine_span, knots, tphi, tdphi, tddphi, phs, dphs, ddphi, True)
                    fb = fa + df
                    for i in range(nm):
                        dp = phi[i] - phs[i]
                        sa = hv * dphs[i] - dp
                        sb = dp - hv * dphi[i]
                        e0 = fa * sa - df * dp
                        e1 = fa * (sb - 2.0 * sa) + fb * sa
                        e2 = fa * (sa - sb) + fb * (sb - sa)
                        cpoly[i, 1] += e0
                        cpoly[i, 2] += e1 - e0
                        cpoly[i, 3] += e2 - e1
                        cpoly[i, 4] -= e2
            if exact_modes:
                for i in range(nm):
                    cq = 0.0
                    cv = 0.0
                    for n in range(1, 5):
                        cq += cpoly[i, n] * cresp[nsub, i, n, 0]
                        cv += cpoly[i, n] * cresp[nsub, i, n, 1]
                    # the correction vanishes at the step end: q'' = -2 zeta omega q' - omega^2 q
                    U0[i] += cq
                    V0[i] += cv
                    A0[i] -= 2.0 * zeta[i] * omega[i] * cv + omega[i] * omega[i] * cq
            for i in range(nm):
                for j in range(nm):
                    sysm[i, j] = 0.0
                sysm[i, i] = 1.0
                rhsq[i] = 0.0
            for ia in range(n_act):
                c = alist[ia]
                nt = comp_nt[c]
                nw = comp_nw[c]
                predict_row(ut, vt, at, c, nt, h, utp, vtp)
                # wheel kinematics (predicted)
                for j in range(nw):
                    k = comp_w[c, j]
                    on = onI[c, j]
                    onw[c, j] = on
                    z = 0.0
                    zd = 0.0
                    zdd = 0.0
                    if on:
                        for i in range(nm):
                            pw = Aw[c, j, i]
                            z += pw * U0[i]
                            zd += pw * V0[i]
                            zdd += pw * A0[i]
                            Z0[c, j, i] = pw * s0[i]
                            Z1[c, j, i] = pw * s1[i]
                            Z2[c, j, i] = pw * s2[i]
                        if exact:
                            for i in range(nm):
                                bi = Bw[c, j, i]
                                di = Dw[c, j, i]
                                zd += bi * U0[i]
                                zdd += 2.0 * bi * V0[i] + di * U0[i]
                                Z1[c, j, i] += bi * s0[i]
                                Z2[c, j, i] += 2.0 * bi * s1[i] + di * s0[i]
                    if has_track:
                        z += r0[istep, k]
                        zd += speed * r1[istep, k]
                        zdd += speed * speed * r2[istep, k]
                    zp[c, j] = z
                    zdp[c, j] = zd
                    zddp[c, j] = zdd
                    kin[c, j] = on or has_track
                # vehicle right-hand side
                for i in range(nt):
                    rhst[c, i] = 0.0
                for e in range(nz_n[c]):
                    i = nz_i[c, e]
                    l = nz_l[c, e]
                    rhst[c, i] -= nz_c[c, e] * vtp[c, l] + nz_k[c, e] * utp[c, l]
                for j in range(nw):
                    if kin[c, j]:
                        for i in range(nt):
                            rhst[c, i] -= Ctw[c, i, j] * zdp[c, j] + Ktw[c, i, j] * zp[c, j]
                # wheels on the bridge: condensed forces and matrix
                for j in range(nw):
                    if not onw[c, j]:
                        continue
                    k = comp_w[c, j]
                    f = loads[k]
                    for l in range(nw):
                        if kin[c, l]:
                            f -= Mww[c, j, l] * zddp[c, l] + Cww[c, j, l] * zdp[c, l] + Kww[c, j, l] * zp[c, l]
                    for i in range(nt):
                        f -= Ctw[c, i, j] * vtp[c, i] + Ktw[c, i, j] * utp[c, i] + R[c, j, i] * rhst[c, i]
                    gw[j] = f
                    for i in range(nm):
                        rhsq[i] += Aw[c, j, i] * f
                    # sensitivity of this contact force to the end modal forces
                    for m in range(nm):
                        ex[m] = 0.0
                    for l in range(nw):
                        if not onw[c, l]:
                            continue
                        cm = Mww[c, j, l]
                        cc = CQ[c, j, l]
                        ck = KQ[c, j, l]
                        for m in range(nm):
                            ex[m] += cm * Z2[c, l, m] + cc * Z1[c, l, m] + ck * Z0[c, l, m]
                    for i in range(nm):
                        ai = Aw[c, j, i]
                        for m in range(nm):
                            sysm[i, m] += ai * ex[m]
            # end-of-step modal forces, then the bridge state
            if nm == 1:
                rhsq[0] = rhsq[0] / sysm[0, 0]
            else:
                _solve_small(sysm, rhsq, nm)
            for i in range(nm):
                fi = rhsq[i]
                uq[i] = U0[i] + s0[i] * fi
                vq[i] = V0[i] + s1[i] * fi
                aq[i] = A0[i] + s2[i] * fi
            # vehicle accelerations, wheel kinematics and contact forces
            for ia in range(n_act):
                c = alist[ia]
                nt = comp_nt[c]
                nw = comp_nw[c]
                for i in range(nt):
                    y[i] = rhst[c, i]
                for j in range(nw):
                    if not onw[c, j]:
                        continue
                    sv = 0.0
                    sd = 0.0
                    for m in range(nm):
                        sv += Z1[c, j, m] * rhsq[m]
                        sd += Z0[c, j, m] * rhsq[m]
                    for i in range(nt):
                        y[i] -= Ctw[c, i, j] * sv + Ktw[c, i, j] * sd
                if nt > 0:
                    _chol_solve(Lf, c, nt, y)
                correct_row(utp, vtp, y, c, nt, h, ut, vt, at)
                for bb in range(cg_n[c]):
                    s = 0.0
                    for i in range(nt):
                        s += cg[c, bb, i] * at[c, i]
                    max_cb = max(max_cb, abs(s))
                for j in range(nw):
                    k = comp_w[c, j]
                    z = 0.0
                    zd = 0.0
                    zdd = 0.0
                    if onw[c, j]:
                        for m in range(nm):
                            z += Aw[c, j, m] * uq[m]
                            zd += Aw[c, j, m] * vq[m]
                            zdd += Aw[c, j, m] * aq[m]
                            if exact:
                                zd += Bw[c, j, m] * uq[m]
                                zdd += 2.0 * Bw[c, j, m] * vq[m] + Dw[c, j, m] * uq[m]
                    if has_track:
                        z += r0[istep, k]
                        zd += speed * r1[istep, k]
                        zdd += speed * speed * r2[istep, k]
                    zw[j] = z
                    zdw[j] = zd
                    zddw[j] = zdd
                for j in range(nw):
                    if not (record or onw[c, j]):
                        continue
                    k = comp_w[c, j]
                    f = loads[k]
                    for l in range(nw):
                        if kin[c, l]:
                            f -= Mww[c, j, l] * zddw[l] + Cww[c, j, l] * zdw[l] + Kww[c, j, l] * zw[l]
                    for i in range(nt):
                        f -= Ctw[c, i, j] * vt[c, i] + Ktw[c, i, j] * ut[c, i]
                    if record:
                        f_out[istep, k] = f
                    if onw[c, j]:
                        f_prev2[k] = f_prev[k]
                        f_prev[k] = f_last[k]
                        f_last[k] = f
                        rr = f / loads[k]
                        if exact_modes:
                            n_on[k] += 1
                            if n_on[k] >= 3:
                                # extremum between the grid points: the parabola through the last three
                                rr = min(rr, parabola_extremum(h_last, h, f_prev2[k], f_prev[k], f, -1.0) / loads[k])
                                max_fp = max(max_fp, parabola_extremum(h_last, h, f_prev2[k], f_prev[k], f, 1.0)
                                             / loads[k])
                        if rr < min_fp:
                            min_fp = rr
                            min_axle = k + 1
                        max_fp = max(max_fp, rr)
                    else:
                        n_on[k] = 0
            # bridge response at the output points (linear functionals of q, q'')
            if exact_modes:
                # modal (q, q', q'', q''') at the read-out points inside the step (exact)
                hs = h / nsub
                for k in range(nsub + 1):
                    for i in range(nm):
                        if k == 0:
                            qq, qv, qa = u_prev[i], v_prev[i], a_prev[i]
                        elif k == nsub:
                            qq, qv, qa = uq[i], vq[i], aq[i]
                        else:
                            qq, qv, qa = state_at(i, omega, zeta, modal_masses, u_prev, v_prev, f0[i], rhsq[i], h,
                                                  k * hs)
                            cq = 0.0
                            cv = 0.0
                            pt = 0.0
                            rho = k / nsub
                            for n in range(4, 0, -1):
                                cq += cpoly[i, n] * cresp[k, i, n, 0]
                                cv += cpoly[i, n] * cresp[k, i, n, 1]
                                pt = (pt + cpoly[i, n]) * rho
                            qq += cq
                            qv += cv
                            qa += pt / modal_masses[i] - 2.0 * zeta[i] * omega[i] * cv - omega[i] * omega[i] * cq
                        p1, _ = poly_derivs(cpoly[i], k / nsub)
                        rd[k, i, 0] = qq
                        rd[k, i, 1] = qv
                        rd[k, i, 2] = qa
                        rd[k, i, 3] = ((rhsq[i] - f0[i] + p1) / (h * modal_masses[i])
                                        - 2.0 * zeta[i] * omega[i] * qa - omega[i] * omega[i] * qv)
            for jo in range(n_out):
                w = 0.0
                a = 0.0
                for i in range(nm):
                    w += out_mat[jo, i] * uq[i]
                    a += out_mat[jo, i] * aq[i]
                if abs(w) > max_w:
                    max_w = abs(w)
                    j_w = jo
                if abs(a) > max_a:
                    max_a = abs(a)
                    j_a = jo
                if record and jo == 0:
                    t_out[istep] = t1
                    w_out[istep] = w
                    a_out[istep] = a
                if not exact_modes:
                    continue
                # extrema inside the step: samples at the sub-points, then every cubic Hermite
                # candidate near the largest value located by Newton on the exact solution
                for k in range(1, nsub):
                    w = 0.0
                    a = 0.0
                    for i in range(nm):
                        w += out_mat[jo, i] * rd[k, i, 0]
                        a += out_mat[jo, i] * rd[k, i, 2]
                    if abs(w) > max_w:
                        max_w = abs(w)
                        j_w = jo
                    if abs(a) > max_a:
                        max_a = abs(a)
                        j_a = jo
                for k in range(1, nsub + 1):
                    for kind in range(2):
                        y0 = 0.0
                        m0 = 0.0
                        y1 = 0.0
                        m1 = 0.0
                        for i in range(nm):
                            o = out_mat[jo, i]
                            y0 += o * rd[k - 1, i, 2 * kind]
                            m0 += o * rd[k - 1, i, 2 * kind + 1]
                            y1 += o * rd[k, i, 2 * kind]
                            m1 += o * rd[k, i, 2 * kind + 1]
                        nr = cubic_extrema(hs, y0, m0, y1, m1, troots)
                        cur = max_w if kind == 0 else max_a
                        for r in range(nr):
                            if troots[2 * r + 1] < (1.0 - MARGIN) * cur:
                                continue
                            val = locate(out_mat[jo], omega, zeta, modal_masses, u_prev, v_prev, f0, rhsq, cpoly, h,
                                         (k - 1) * hs + troots[2 * r], (k - 1) * hs, k * hs, kind)
                            if kind == 0 and val > max_w:
                                max_w = val
                                j_w = jo
                            elif kind == 1 and val > max_a:
                                max_a = val
                                j_a = jo
                            cur = max_w if kind == 0 else max_a
            for jt in range(n_tw):
                tw = 0.0
                for c in range(n_tc):
                    i = tcols[c]
                    tw += twist_mat[jt, i] * uq[i]
                max_tw = max(max_tw, abs(tw))
            if exact_modes:
                # this step's end is the next one's start
                h_last = h
                for ia in range(n_act):
                    c = alist[ia]
                    for j in range(comp_nw[c]):
                        if onI[c, j]:
                            valid0[c, j] = True
                            for i in range(nm):
                                ph0[c, j, i] = Aw[c, j, i]
                                dph0[c, j, i] = dph1[c, j, i]
            if keep_states:
                for i in range(nm):
                    states[istep, i] = uq[i]
                    states[istep, nm + i] = vq[i]
                o = 2 * nm
                for c in range(nc):
                    for i in range(ntm):
                        states[istep, o + c * ntm + i] = ut[c, i]
                        states[istep, o + nc * ntm + c * ntm + i] = vt[c, i]
    summary[0] = max_w
    summary[1] = max_a
    summary[2] = min_fp
    summary[3] = max_fp
    summary[4] = min_axle
    summary[5] = istep
    summary[6] = max_cb
    summary[7] = j_w
    summary[8] = j_a
    summary[9] = max_tw
