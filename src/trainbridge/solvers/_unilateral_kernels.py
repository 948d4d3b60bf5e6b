"""Numba kernel of the unilateral (Hertzian) wheel-rail contact solver.

Imported only by :mod:`trainbridge.solvers.unilateral` (numba is loaded lazily).
Unknowns and conventions are described there. Everything here is in SI units.

Vehicle DOFs are permuted so that each *vehicle group* (a connected component
of the vehicle's matrices: a power car, an articulated ensemble, a SIM axle)
occupies a contiguous range of rows, groups ordered front to rear, and each
group's wheels a contiguous range of axles. A group is integrated only while
it is *active*, between ``grp_t0`` and ``grp_t1``: before its first axle
reaches the bridge on smooth rails it is exactly at rest (F = P), and after
its last axle has left the bridge (plus a margin, in sweeps) it no longer
affects the bridge nor the results. The active groups are a contiguous range.
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit
from ._dense import solve_small
from ._newmark import correct, correct_from_displacement, modal_step, predict, prewarp
from ._shape_kernels import evaluate as _eval_shapes

SMALL_GROUP = 8
"""Groups with fewer rows are updated with plain index loops (slicing costs more than it saves)."""


@njit(cache=True)
def _group_predictor(q_off, q1, q2, grp_row, x1, x2, y, c0, c1):
    """``y = Q1 x1 + Q2 x2`` on the rows of groups ``c0 <= c < c1``; group ``c``'s blocks are
    dense, column-major, at ``q_off[c]`` (column updates: contiguous, vectorized)."""
    for c in range(c0, c1):
        r0 = grp_row[c]
        nc = grp_row[c + 1] - r0
        off = q_off[c]
        if nc < SMALL_GROUP:
            for i in range(nc):
                s = 0.0
                for j in range(nc):
                    s += q1[off + j * nc + i] * x1[r0 + j] + q2[off + j * nc + i] * x2[r0 + j]
                y[r0 + i] = s
            continue
        yv = y[r0 : r0 + nc]  # slices: indices known non-negative, the loops vectorize
        yv[:] = 0.0
        for j in range(nc):
            xa = x1[r0 + j]
            xb = x2[r0 + j]
            qa = q1[off + j * nc : off + (j + 1) * nc]
            qb = q2[off + j * nc : off + (j + 1) * nc]
            for i in range(nc):
                yv[i] += qa[i] * xa + qb[i] * xb


@njit(cache=True)
def _predictor_inputs(u, v, a, x1, x2, a0, a1, a2):
    """``x1 = a0 u + a2 v + a``, ``x2 = a1 u + v`` (on slices: the loop vectorizes)."""
    for j in range(u.size):
        x1[j] = a0 * u[j] + a2 * v[j] + a[j]
        x2[j] = a1 * u[j] + v[j]


@njit(cache=True)
def _group_forces(h_off, hd, grp_row, grp_axle, f, y, c0, c1):
    """``y += H f`` on the rows of groups ``c0 <= c < c1`` (``H = K_hat^-1 B``, dense blocks
    column-major at ``h_off[c]``, one column per axle of the group)."""
    for c in range(c0, c1):
        r0 = grp_row[c]
        nc = grp_row[c + 1] - r0
        k0 = grp_axle[c]
        off = h_off[c]
        if nc < SMALL_GROUP:
            for kk in range(grp_axle[c + 1] - k0):
                fk = f[k0 + kk]
                for i in range(nc):
                    y[r0 + i] += hd[off + kk * nc + i] * fk
            continue
        yv = y[r0 : r0 + nc]
        for kk in range(grp_axle[c + 1] - k0):
            fk = f[k0 + kk]
            hk = hd[off + kk * nc : off + (kk + 1) * nc]
            for i in range(nc):
                yv[i] += hk[i] * fk


@njit(cache=True)
def _residual_lagged(delta, dstar, gdiag, goff, a_mat, khat, ch, force, res, tmp_m, w0, w1, k0, k1):
    """``res = delta - dstar + S F(delta)`` for wheels ``w0 <= k < w1``,
    ``S = G + A^T diag(1/khat) A``, with ``G F = diag(G) F + goff``: the coupling between wheels
    through the vehicle (``goff``, off-diagonal part of G times F) is given, not recomputed.
    Fills ``force``. Axles ``k0 <= k < k1`` are on the bridge (other columns of A are 0).
    Returns the max norm of the residual."""
    nm = khat.size
    for k in range(w0, w1):
        d = delta[k]
        force[k] = ch * d * math.sqrt(d) if d > 0.0 else 0.0
    for i in range(nm):
        s = 0.0
        for k in range(k0, k1):
            s += a_mat[i, k] * force[k]
        tmp_m[i] = s / khat[i]
    nrm = 0.0
    for k in range(w0, w1):
        s = delta[k] - dstar[k] + gdiag[k] * force[k] + goff[k]
        if k >= k0 and k < k1:
            for i in range(nm):
                s += a_mat[i, k] * tmp_m[i]
        res[k] = s
        if abs(s) > nrm:
            nrm = abs(s)
    return nrm


@njit(cache=True)
def _offdiag_product(g_ptr, g_idx, g_val, force, goff, w0, w1):
    """``goff[k] = sum_{j != k} G[k, j] F_j`` (G in CSR) for wheels ``w0 <= k < w1``;
    returns the largest change."""
    change = 0.0
    for k in range(w0, w1):
        s = 0.0
        for p in range(g_ptr[k], g_ptr[k + 1]):
            j = g_idx[p]
            if j != k:
                s += g_val[p] * force[j]
        if abs(s - goff[k]) > change:
            change = abs(s - goff[k])
        goff[k] = s
    return change


@njit(cache=True)
def _jacobian_inverse(delta, g, a_mat, khat, ch, jinv, w0, w1):
    """``jinv[:m, :m] = (I + S D)^-1`` over wheels ``w0..w1-1`` (m = w1 - w0), ``D = diag(dF/ddelta)``."""
    m = w1 - w0
    nm = khat.size
    jac = np.empty((m, m))
    for jj in range(m):
        j = w0 + jj
        d = delta[j]
        dj = 1.5 * ch * math.sqrt(d) if d > 0.0 else 0.0
        for kk in range(m):
            k = w0 + kk
            s = g[k, j]
            for i in range(nm):
                s += a_mat[i, k] * a_mat[i, j] / khat[i]
            jac[kk, jj] = s * dj
        jac[jj, jj] += 1.0
    _invert(jac, jinv, m)


@njit(cache=True, _nrt=False)
def _store_row(hist, n, x):
    """``hist[n, :] = x``, as a loop: numba compiles a slice copy with its shape-mismatch message."""
    for i in range(x.size):
        hist[n, i] = x[i]


@njit(cache=True)
def _invert(a, inv, m):
    """``inv[:m, :m] = a^-1``, a column at a time with the kernels' small dense solver (Gaussian
    elimination, partial pivoting: :func:`._dense.solve_small`, the coupled models' own). Only the
    full Newton step needs it, after four chord iterations failed; ``a = I + S D`` is a few dozen
    wheels at most and far from singular."""
    work = np.empty((m, m))
    col = np.empty(m)
    for j in range(m):
        for r in range(m):  # (loops, not slice copies: see _store_row)
            col[r] = 0.0
            for c in range(m):
                work[r, c] = a[r, c]
        col[j] = 1.0
        solve_small(work, col, m)
        for i in range(m):
            inv[i, j] = col[i]


@njit(cache=True, nogil=True)
def _outputs(out_mat, twist_mat, q, qdd, disp, acc, twist, n):
    """Output functionals at step ``n``: deflections, accelerations and the largest |twist|."""
    nm = q.size
    for j in range(out_mat.shape[0]):
        dsum = 0.0
        asum = 0.0
        for i in range(nm):
            dsum += out_mat[j, i] * q[i]
            asum += out_mat[j, i] * qdd[i]
        disp[n, j] = dsum
        acc[n, j] = asum
    tmax = 0.0
    for j in range(twist_mat.shape[0]):
        t = 0.0
        for i in range(nm):
            t += twist_mat[j, i] * q[i]
        tmax = max(tmax, abs(t))
    twist[n] = tmax


@njit(cache=True, nogil=True)
def integrate(
    nt,
    dt,
    speed,
    length,
    modal_masses,
    omegas,
    zetas,
    out_mat,
    twist_mat,
    sine_span,
    knots,
    tphi,
    tdphi,
    tddphi,
    q_off,
    q1,
    q2,
    h_off,
    hd,
    widx,
    g,
    g_ptr,
    g_idx,
    g_val,
    j_ptr,
    j_idx,
    j_val,
    grp_row,
    grp_axle,
    grp_t0,
    grp_t1,
    loads,
    delta0,
    ch,
    positions,
    rail,
    u,
    v,
    a,
    q,
    qd,
    qdd,
    disp,
    acc,
    twist,
    delta_hist,
    force_hist,
    u_hist,
    v_hist,
    q_hist,
    qd_hist,
    cg_rows,
    cb_max,
    tol,
    extrapolate,
):
    """Advance the coupled system ``nt - 1`` steps of Newmark average acceleration.

    State arrays ``u, v, a`` (vehicle, permuted DOFs) and ``q, qd, qdd``
    (bridge modes) hold the initial state and are overwritten. The bridge: ``modal_masses``,
    ``omegas`` (pre-warped here), ``zetas`` per mode, ``out_mat`` (n_out, M) the output
    functionals (deflection at output point j: ``out_mat[j] . q``), ``twist_mat`` (n_tw, M) the deck
    twist rows (n_tw = 0: none), shapes ``sine_span, knots, tphi, tdphi, tddphi`` (a ShapeTable's
    kernel_args). ``rail[n, k]`` is ``r(x_k(t_n))`` (an empty array, shape (0, n_axles), for smooth rails).
    Outputs: ``disp[n, j]``, ``acc[n, j]`` at output point j, ``twist[n]`` the largest
    ``|twist|`` over the twist grid (0 without torsion),
    ``delta_hist[n, k]`` contact compressions and ``force_hist[n, k]``
    contact forces (frozen at their last value once the axle's group is no
    longer integrated);
    ``u_hist``... filled when their first dimension is ``nt``. ``extrapolate``: Newton starts
    from ``2 F_n - F_n-1`` (else from ``F_n``). ``cg_rows`` (n_bodies, n_dofs, permuted DOFs): the
    car bodies' centre-of-gravity rows; ``cb_max[0]`` receives the largest ``|cg . u''|`` over the
    steps (each vehicle group while it is integrated).

    ``g`` is the dense wheel compliance ``B^T K_hat^-1 B`` and ``g_*`` the
    same in CSR; ``j_*`` (CSR) is the chord Jacobian inverse (constant, diagonal);
    ``q1, q2`` hold each group's dense ``K_hat^-1 M``, ``K_hat^-1 C`` (column-major, from
    ``q_off[c]``) and ``hd`` its ``K_hat^-1 B`` (from ``h_off[c]``). Group ``c`` has rows
    ``grp_row[c]..grp_row[c+1]-1``, axles ``grp_axle[c]..grp_axle[c+1]-1`` and
    is integrated for ``grp_t0[c] <= t <= grp_t1[c]`` (both non-decreasing in c).

    Returns ``(status, iterations, refreshes, coupling_refreshes)``: status 0 = success, else
    the 1-based step at which Newton failed; ``coupling_refreshes`` counts the recomputations
    of the lagged wheel-wheel coupling ``G_off F``.
    """
    na = loads.size
    nm = omegas.size
    ng = grp_t0.size
    a0 = 4.0 / (dt * dt)
    a1 = 2.0 / dt
    a2 = 4.0 / dt
    # bridge modes: Newmark with pre-warped frequencies; per step diag a' = rhsb + A F, so the
    # new displacement is q* + A F / khat with khat = diag / (dt^2/4) (the modal stiffness)
    omw = np.empty(nm)
    prewarp(omegas, dt, omw)
    bcoef = 0.25 * dt * dt
    diag = np.empty(nm)
    rhsb = np.empty(nm)
    qp = np.empty(nm)
    qdp = np.empty(nm)
    qdd_new = np.empty(nm)
    khat = np.empty(nm)
    zero = np.zeros(nm)
    modal_step(modal_masses, zetas, omw, dt, zero, zero, diag, rhsb)
    for i in range(nm):
        khat[i] = diag[i] / bcoef
    phis = np.empty(nm)
    dphis = np.empty(nm)
    store = u_hist.shape[0] == nt
    nv = u.size

    tmp_v = np.empty(nv)
    rhs = np.empty(nv)
    y = np.empty(nv)
    a_mat = np.zeros((nm, na))
    dstar = np.empty(na)
    delta = np.empty(na)
    dnew = np.empty(na)
    force = np.empty(na)
    res = np.empty(na)
    res_new = np.empty(na)
    step = np.empty(na)
    tmp_m = np.empty(nm)
    qfree = np.empty(nm)
    jinv = np.eye(na)
    gp = np.zeros(na)
    for k in range(na):
        for p in range(g_ptr[k], g_ptr[k + 1]):
            gp[k] += g_val[p] * loads[g_idx[p]]
    fvec = np.empty(na)
    gdiag = np.zeros(na)
    jdiag = np.zeros(na)
    for k in range(na):
        for p in range(g_ptr[k], g_ptr[k + 1]):
            if g_idx[p] == k:
                gdiag[k] = g_val[p]
        for p in range(j_ptr[k], j_ptr[k + 1]):
            if j_idx[p] == k:
                jdiag[k] = j_val[p]
    goff = np.zeros(na)
    fref = np.empty(na)  # the forces goff was computed with
    gmax = np.zeros(
        ng
    )  # max_k sum_j |G_off[k, j]| over group c: |goff error| <= gmax max|F - fref|
    for c in range(ng):
        for k in range(grp_axle[c], grp_axle[c + 1]):
            rs = 0.0
            for p in range(g_ptr[k], g_ptr[k + 1]):
                if g_idx[p] != k:
                    rs += abs(g_val[p])
            gmax[c] = max(gmax[c], rs)
    fprev = np.empty(na)
    fpred = np.empty(na)
    smooth = rail.shape[0] == 0  # smooth rails: r = 0 everywhere

    # initial outputs
    # run-time integers and flags, not literals: a literal would compile a second specialisation
    first = np.int64(0)
    _outputs(out_mat, twist_mat, q, qdd, disp, acc, twist, first)
    for k in range(na):  # (loops, not slice copies: see _store_row)
        delta[k] = delta_hist[0, k]
        d = delta[k]
        force[k] = ch * d * math.sqrt(d) if d > 0.0 else 0.0
        force_hist[0, k] = force[k]
    _offdiag_product(g_ptr, g_idx, g_val, force, goff, first, na)
    for k in range(na):
        fprev[k] = force[k]
        fref[k] = force[k]
    if store:
        _store_row(u_hist, 0, u)
        _store_row(v_hist, 0, v)
        _store_row(q_hist, 0, q)
        _store_row(qd_hist, 0, qd)

    iterations = 0
    refreshes = 0
    goff_refreshes = 0
    k0 = 0  # axles k0 <= k < k1 are on the bridge (positions are sorted)
    k1 = 0
    c_lo = 0  # active groups c_lo <= c < c_hi
    c_hi = 0
    for n in range(nt - 1):
        t1 = (n + 1) * dt
        # active groups, rows and wheels
        while c_hi < ng and grp_t0[c_hi] <= t1:
            c_hi += 1
        while c_lo < c_hi and grp_t1[c_lo] < t1:  # done: its forces stay frozen from now on
            c_lo += 1
        r0, r1 = grp_row[c_lo], grp_row[c_hi]
        w0, w1 = grp_axle[c_lo], grp_axle[c_hi]
        # mode shapes at the wheels on the bridge (zero elsewhere)
        for k in range(k0, k1):
            for i in range(nm):
                a_mat[i, k] = 0.0
        while k1 < na and speed * t1 - positions[k1] >= 0.0:
            k1 += 1
        while k0 < k1 and speed * t1 - positions[k0] > length:
            k0 += 1
        for k in range(k0, k1):
            x = speed * t1 - positions[k]
            _eval_shapes(x, nm, sine_span, knots, tphi, tdphi, tddphi, phis, dphis, dphis, np.bool_(False))
            for i in range(nm):
                a_mat[i, k] = phis[i]
        if w0 < w1:
            # vehicle predictor: y = K_hat^-1 [M (a0 u + a2 v + a) + C (a1 u + v)] = Q1 x1 + Q2 x2
            _predictor_inputs(u[r0:r1], v[r0:r1], a[r0:r1], tmp_v[r0:r1], rhs[r0:r1], a0, a1, a2)
            _group_predictor(q_off, q1, q2, grp_row, tmp_v, rhs, y, c_lo, c_hi)
        # bridge predictor: the displacement without contact forces
        predict(q, qd, qdd, dt, qp, qdp)
        modal_step(modal_masses, zetas, omw, dt, qp, qdp, diag, rhsb)
        for i in range(nm):
            qfree[i] = qp[i] + bcoef * rhsb[i] / diag[i]
        if w0 < w1:
            for k in range(w0, w1):
                wf = 0.0
                if k >= k0 and k < k1:
                    for i in range(nm):
                        wf += a_mat[i, k] * qfree[i]
                dstar[k] = y[widx[k]] + gp[k] - wf + delta0[k]
                if not smooth:
                    dstar[k] -= rail[n + 1, k]
            # initial guess: the predicted contact forces Fp on the predicted motion,
            # delta = delta* - S Fp, Fp = 2 F_n - F_n-1 (F_n when `extrapolate` is off).
            # The wheels' coupling through the vehicle (off-diagonal G, ~1e-6 of the diagonal)
            # is lagged: goff = G_off F from the last evaluation, refreshed after convergence.
            for k in range(w0, w1):
                fp = force[k]
                if extrapolate:
                    fp = 2.0 * force[k] - fprev[k]
                fpred[k] = fp
                fprev[k] = force[k]
                delta[k] = dstar[k] - gdiag[k] * fp - goff[k]
            for i in range(nm):
                s = 0.0
                for k in range(k0, k1):
                    s += a_mat[i, k] * fpred[k]
                tmp_m[i] = s / khat[i]
            for k in range(k0, k1):
                s = 0.0
                for i in range(nm):
                    s += a_mat[i, k] * tmp_m[i]
                delta[k] -= s
            nrm = _residual_lagged(
                delta, dstar, gdiag, goff, a_mat, khat, ch, force, res, tmp_m, w0, w1, k0, k1
            )
            converged = nrm <= tol
            it = 0
            full = False
            while True:
                if converged:
                    # The lagged coupling, group by group (a group's result does not depend on
                    # which other groups are integrated): its error at the converged forces is
                    # at most gmax_c max|F - fref| (bound). Refreshed for the next steps when the
                    # bound exceeds 0.5 % of the tolerance; if it exceeds 5 %, this step is
                    # solved again with the refreshed coupling.
                    worst = 0.0
                    for c in range(c_lo, c_hi):
                        dfm = 0.0
                        for k in range(grp_axle[c], grp_axle[c + 1]):
                            dfm = max(dfm, abs(force[k] - fref[k]))
                        bound = gmax[c] * dfm
                        if bound > 0.005 * tol:
                            worst = max(worst, bound)
                            _offdiag_product(
                                g_ptr, g_idx, g_val, force, goff, grp_axle[c], grp_axle[c + 1]
                            )
                            goff_refreshes += 1
                            for k in range(grp_axle[c], grp_axle[c + 1]):
                                fref[k] = force[k]
                    if worst <= 0.05 * tol:
                        break
                    nrm = _residual_lagged(
                        delta,
                        dstar,
                        gdiag,
                        goff,
                        a_mat,
                        khat,
                        ch,
                        force,
                        res,
                        tmp_m,
                        w0,
                        w1,
                        k0,
                        k1,
                    )
                    converged = nrm <= tol
                    continue
                it += 1
                if it > 80:
                    return n + 1, iterations, refreshes, goff_refreshes
                if it > 4:  # chord iterations too slow (impacts, large steps): true Newton
                    _jacobian_inverse(delta, g, a_mat, khat, ch, jinv, w0, w1)
                    refreshes += 1
                    full = True
                if full:
                    for kk in range(w1 - w0):
                        s = 0.0
                        for jj in range(w1 - w0):
                            s += jinv[kk, jj] * res[w0 + jj]
                        step[w0 + kk] = s
                else:
                    for k in range(w0, w1):
                        step[k] = jdiag[k] * res[k]
                lam = 1.0
                nrm_new = nrm
                for ls in range(30):
                    for k in range(w0, w1):
                        dnew[k] = delta[k] - lam * step[k]
                    nrm_new = _residual_lagged(
                        dnew,
                        dstar,
                        gdiag,
                        goff,
                        a_mat,
                        khat,
                        ch,
                        force,
                        res_new,
                        tmp_m,
                        w0,
                        w1,
                        k0,
                        k1,
                    )
                    if nrm_new < nrm or nrm_new <= tol:
                        break
                    lam *= 0.5
                smax = 0.0
                for k in range(w0, w1):
                    if abs(lam * step[k]) > smax:
                        smax = abs(lam * step[k])
                    delta[k] = dnew[k]
                    res[k] = res_new[k]
                nrm = nrm_new
                converged = nrm <= tol or smax <= tol
            iterations += it
            # contact forces at the converged state
            for k in range(w0, w1):
                d = delta[k]
                force[k] = ch * d * math.sqrt(d) if d > 0.0 else 0.0
            # vehicle update: u = K_hat^-1 rhs + (K_hat^-1 B)(P - F)
            for k in range(w0, w1):
                fvec[k] = loads[k] - force[k]
            _group_forces(h_off, hd, grp_row, grp_axle, fvec, y, c_lo, c_hi)
            correct_from_displacement(y[r0:r1], u[r0:r1], v[r0:r1], a[r0:r1], dt)
        # bridge update
        for i in range(nm):
            s = 0.0
            for k in range(k0, k1):
                s += a_mat[i, k] * force[k]
            qdd_new[i] = (rhsb[i] + s) / diag[i]
        correct(qp, qdp, qdd_new, dt, q, qd, qdd)
        _outputs(out_mat, twist_mat, q, qdd, disp, acc, twist, n + 1)
        for bb in range(cg_rows.shape[0]):
            s = 0.0
            for i in range(nv):
                s += cg_rows[bb, i] * a[i]
            cb_max[0] = max(cb_max[0], abs(s))
        for k in range(na):
            delta_hist[n + 1, k] = delta[k]
            force_hist[n + 1, k] = force[k]
        if store:
            _store_row(u_hist, n + 1, u)
            _store_row(v_hist, n + 1, v)
            _store_row(q_hist, n + 1, q)
            _store_row(qd_hist, n + 1, qd)
    return 0, iterations, refreshes, goff_refreshes
