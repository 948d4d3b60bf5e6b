"""Numba kernels of the coupled train-bridge integration (see :mod:`trainbridge.solvers.coupled`).

Newmark average-acceleration (trapezoidal) scheme of :mod:`trainbridge.solvers._newmark`,
acceleration form, bridge modal frequencies pre-warped (``omega' = (2/h) tan(omega h / 2)``), with
the vehicle's internal DOFs condensed onto the bridge modes block by block:
the vehicle is split into independent components (power cars, articulated
ensembles, SIM axles...), each with constant matrices, so the Newmark
matrix ``S_tt = M_tt + h/2 C_tt + h^2/4 K_tt`` of every component is
inverted once per step size and the coupling goes only through the wheels
that are on the bridge (Schur complement on the M bridge modes). The vehicle's products of a step
run over the nonzeros of its matrices (packed ``C_tt``/``K_tt``, ``C_tw``/``K_tw``, the car-body
rows) and of the Cholesky factors, and over per-interval lists of the wheels on the bridge; a
skipped term is an exact zero and the order of the others is kept, so the results are unchanged.

Any structure of the structure protocol: mode shapes from :mod:`trainbridge.solvers.shapes`
(sine recurrence or Hermite table, evaluated by :func:`trainbridge.solvers._shape_kernels.evaluate`),
one modal mass per mode, the bridge from ``x = 0`` to ``x = length``, a grid event whenever an
axle crosses a support.

All arrays are SI; see the module docstring of ``coupled`` for the equations.

Layout: :func:`passage` runs the intervals and steps and calls one function per concern --
:func:`_bridge_tables` (exact modal step coefficients of a step size), :func:`_vehicle_matrices`
(which components are integrated, their Newmark factors and condensed wheel matrices),
:func:`_free_step` (the bridge modes' end states affine in their end forces), :func:`_wheel_forcing`
(mode shapes at the wheels, in-step force correction), :func:`_assemble` (vehicle predictors and
the condensed contact forces: the M x M system of the end modal forces), :func:`_vehicle_update`
(vehicle correctors, contact forces and their extrema), :func:`_read_outputs` (the maxima of the
bridge response, inside the steps with the exact modal step) and :func:`_end_of_step`; the
functions of a step are inlined into :func:`passage` (:data:`STEP_INLINE`). Related arrays travel
in tuples; :func:`workspace` allocates the work arrays in Python, so that the passage and its
functions allocate nothing and compile without reference counting (``_nrt=False``; only
:func:`time_grid` and :func:`grid_times`, called from Python, allocate).
"""

from __future__ import annotations

import math

import numpy as np

from ._compile import njit
from ._dense import solve_small as _solve_small
from ._modal_propagator import (
    MARGIN,
    SUB_STEP_PHASE,
    affine_step,
    cubic_extrema,
    locate,
    poly_derivs,
    poly_response,
    propagator,
    ramp_state,
    step_coefficients,
)
from ._newmark import correct_row, modal_step, predict, predict_row, prewarp
from ._shape_kernels import evaluate as _eval_shapes

SUMMARY = 10
"""Entries of a passage summary (see :func:`passage`)."""

STEP_INLINE = "always"
"""The functions of one step are inlined into :func:`passage` (numba IR): called, each call passes
its arrays' shapes, strides and pointers (some 2 500 words a step) and made the HSLM-A1 SIM sweep
1.45x slower (benchmarks/bench_sim_sweep.py)."""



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


@njit(cache=True, _nrt=False)
def _cholesky(a, n, out, c, pat):
    """Lower Cholesky factor ``L`` of the leading n x n block of the SPD matrix ``a`` into ``out[c]``;
    the products run over row ``j``'s structural nonzeros ``pat[c, 0, j]`` (``coupled._pack``: the
    other entries of ``L`` are exact zeros, so the factor is the dense loop's)."""
    for j in range(n):
        m = pat[c, 0, j, 0]
        s = a[j, j]
        for e in range(1, m + 1):
            k = pat[c, 0, j, e]
            s -= out[c, j, k] * out[c, j, k]
        if s <= 0.0:
            s = 1e-300  # not SPD: cannot happen for M + h/2 C + h^2/4 K with M > 0
        d = math.sqrt(s)
        out[c, j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for e in range(1, m + 1):
                k = pat[c, 0, j, e]
                s -= out[c, i, k] * out[c, j, k]
            out[c, i, j] = s / d
        for i in range(j):
            out[c, i, j] = 0.0


@njit(cache=True, _nrt=False, inline="always")
def _chol_solve(lo, pat, c, n, x):
    """Solve ``(L L^T) x = b`` in place (``x`` holds b on entry), ``L = lo[c]`` (n x n), over the
    structural nonzeros of ``L`` only (``pat``, ``coupled._pack``; in the same order as the dense solve:
    a skipped term is an exact zero, so the result is the dense solve's to the last bit)."""
    for i in range(n):
        s = x[i]
        for e in range(1, pat[c, 0, i, 0] + 1):
            k = pat[c, 0, i, e]
            s -= lo[c, i, k] * x[k]
        x[i] = s / lo[c, i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for e in range(1, pat[c, 1, i, 0] + 1):
            k = pat[c, 1, i, e]
            s -= lo[c, k, i] * x[k]
        x[i] = s / lo[c, i, i]


@njit(cache=True, _nrt=False, inline="always")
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


def workspace(omega, steps, nc, ntm, nwm, loads):
    """The work arrays of one passage, grouped as :func:`passage` takes them (allocated here, in
    Python, so that no kernel allocates)."""
    nm = omega.size
    n_axles = loads.size
    z = np.zeros
    om_max = float(np.max(omega)) if nm else 0.0
    h_max = float(np.max(steps)) if steps.size else 0.0
    n_read = int(math.ceil(om_max * h_max / SUB_STEP_PHASE)) + 2
    bridge = tuple(z(nm) for _ in range(6))  # q, q', q'' now and at the step start
    affine = tuple(z(nm) for _ in range(7))  # U0, V0, A0, s0, s1, s2, f0
    system = (z((nm, nm)), z(nm), z(nm), z(nm), z(nm), z(nm), z(nm))  # matrix, rhs / f, Newmark work
    tables = (z((nm, 8)), z((n_read, nm, 5, 2)), z((nm, 5)), z((n_read, nm, 4)), z(4), z(nm, dtype=np.int64),
              z((n_read, nm, 4)))
    comps = (z(nc, dtype=np.int64), z(nc), z(nc), z((nc, nwm), dtype=np.bool_), z((nc, ntm, ntm)),
             z((nc, ntm, nwm)), z((nc, nwm, ntm)), z((nc, nwm, nwm)), z((nc, nwm, nwm)), z((ntm, ntm)), z(ntm),
             z((nc, 2, nwm + 1), dtype=np.int64))  # ..., the wheels on the bridge and those with kinematics
    vehicle = tuple(z((nc, ntm)) for _ in range(6))  # z_t, z_t', z_t'', predictors, rhs
    wheels = tuple(z((nc, nwm, nm)) for _ in range(6))  # A, B, D and the sensitivities Z0, Z1, Z2
    kin = (z((nc, nwm)), z((nc, nwm)), z((nc, nwm)), z(nwm), z(nwm), z(nwm), z(nwm))
    force = (z((nm, 5)), z((nc, nwm, nm)), z((nc, nwm, nm)), z((nc, nwm, nm)), z((nc, nwm), dtype=np.bool_),
             loads.copy(), loads.copy(), loads.copy(), z(n_axles, dtype=np.int64))
    scratch = tuple(z(nm) for _ in range(5))  # phi, phi', phi'' at a wheel; phi, phi' at its step start
    return (bridge, affine, system, tables, comps, vehicle, wheels, kin, force, scratch)


@njit(cache=True, nogil=True, _nrt=False)
def _windows(d, comp_nw, comp_w, speed, length, t_in, t_out):
    """Time each component's first wheel enters and its last wheel leaves the bridge [s]."""
    for c in range(comp_nw.size):
        dmin = 1e300
        dmax = -1e300
        for j in range(comp_nw[c]):
            k = comp_w[c, j]
            dmin = min(dmin, d[k])
            dmax = max(dmax, d[k])
        t_in[c] = dmin / speed
        t_out[c] = (dmax + length) / speed


@njit(cache=True, nogil=True, _nrt=False)
def _twist_columns(twist_mat, tcols):
    """The columns of ``twist_mat`` that are not zero (the torsion modes) into ``tcols``; their number."""
    n_tc = 0
    for i in range(twist_mat.shape[1]):
        for jt in range(twist_mat.shape[0]):
            if twist_mat[jt, i] != 0.0:
                tcols[n_tc] = i
                n_tc += 1
                break
    return n_tc


@njit(cache=True, nogil=True, _nrt=False)
def _bridge_tables(modes, h, om_max, tables):
    """Exact modal step of length ``h``: the step coefficients, the responses (q, q') from rest
    to the unit forces sigma^n, n = 1..4, at the read-out points of a step (index nsub: its end)
    and the free-vibration propagator there; returns nsub, the read-out sub-intervals
    (omega_M h_sub <= SUB_STEP_PHASE)."""
    omega, zeta, masses = modes
    coef, cresp, unit, prop = tables[0], tables[1], tables[2], tables[6]
    nm = omega.size
    step_coefficients(omega, zeta, masses, h, coef)
    nsub = max(1, int(math.ceil(om_max * h / SUB_STEP_PHASE)))
    hs = h / nsub
    for k in range(1, nsub):
        for i in range(nm):
            wd, e, cs, sn = propagator(i, omega, zeta, k * hs)
            prop[k, i, 0] = wd
            prop[k, i, 1] = e
            prop[k, i, 2] = cs
            prop[k, i, 3] = sn
    for n in range(1, 5):
        for i in range(nm):
            unit[i, n] = 1.0
        for k in range(1, nsub + 1):
            for i in range(nm):
                cq, cv, _ = poly_response(i, omega, zeta, masses, unit, h, k * h / nsub)
                cresp[k, i, n, 0] = cq
                cresp[k, i, n, 1] = cv
        for i in range(nm):
            unit[i, n] = 0.0
    return nsub


@njit(cache=True, nogil=True, _nrt=False)
def _vehicle_matrices(veh, d, speed, length, t0, h, count, has_track, keep_all, comps, valid0):
    """The components integrated over the interval from ``t0`` (``count`` steps of ``h``) into the
    index list ``comps[0]`` (returns their number), the wheels on the bridge, each component's
    Cholesky factor of ``S_tt = M_tt + h/2 C_tt + h^2/4 K_tt`` and its condensed wheel matrices
    ``R = W^T S^-1``, ``CQ = C_ww - R C_tw``, ``KQ = K_ww - R K_tw`` (``W = h/2 C_tw + h^2/4 K_tw``)."""
    comp_nt, comp_nw, comp_w, Mtt, Ctt, Ktt, Ctw, Ktw = veh[0], veh[1], veh[2], veh[3], veh[4], veh[5], veh[6], veh[7]
    Cww, Kww = veh[9], veh[10]
    alist, t_in, t_out, onI, Lf, W, R, CQ, KQ, Stmp, y, wl = comps
    lpat = veh[18]
    b = 0.25 * h * h
    g = 0.5 * h
    n_act = 0
    for c in range(comp_nt.size):
        # before its first entry a component is at rest (exactly, on smooth rails); after its
        # last exit it no longer acts on the bridge
        act = has_track or (t_in[c] <= t0 + 0.5 * h and (keep_all or t0 < t_out[c] - 0.5 * h))
        if not act:
            for j in range(comp_nw[c]):
                valid0[c, j] = False
            continue
        alist[n_act] = c
        n_act += 1
        nt = comp_nt[c]
        nw = comp_nw[c]
        # wheels on the bridge in this interval (constant: entries and exits are grid points)
        tm = t0 + 0.5 * count * h
        # and their lists: wl[c, 0] the wheels on the bridge, wl[c, 1] those whose kinematics enter
        # the vehicle (on the bridge, or every wheel on a rail profile); the count at index 0
        n_on = 0
        n_kin = 0
        for j in range(nw):
            x = speed * tm - d[comp_w[c, j]]
            onI[c, j] = x >= 0.0 and x <= length
            if onI[c, j]:
                n_on += 1
                wl[c, 0, n_on] = j
            else:
                valid0[c, j] = False
            if onI[c, j] or has_track:
                n_kin += 1
                wl[c, 1, n_kin] = j
        wl[c, 0, 0] = n_on
        wl[c, 1, 0] = n_kin
        for i in range(nt):
            for j in range(nt):
                Stmp[i, j] = Mtt[c, i, j] + g * Ctt[c, i, j] + b * Ktt[c, i, j]
        if nt > 0:
            _cholesky(Stmp, nt, Lf, c, lpat)
        for i in range(nt):
            for j in range(nw):
                W[c, i, j] = g * Ctw[c, i, j] + b * Ktw[c, i, j]
        for j in range(nw):
            if not onI[c, j]:
                continue
            for i in range(nt):
                y[i] = W[c, i, j]
            _chol_solve(Lf, lpat, c, nt, y)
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
    return n_act


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _free_step(modes, exact_modes, h, coef, bridge, affine, system):
    """Every mode's end state as an affine function of its end force f: ``q = U0 + s0 f``,
    ``q' = V0 + s1 f``, ``q'' = A0 + s2 f`` (exact modal step, or the Newmark step with the
    pre-warped frequencies ``system[4]``)."""
    omega, zeta, masses = modes
    uq, vq, aq, u_prev, v_prev, a_prev = bridge
    U0, V0, A0, s0, s1, s2, f0 = affine
    rhsq, uqp, vqp, omw, diag = system[1], system[2], system[3], system[4], system[5]
    if exact_modes:
        for i in range(omega.size):
            u_prev[i] = uq[i]
            v_prev[i] = vq[i]
            a_prev[i] = aq[i]
        affine_step(omega, zeta, masses, coef, uq, vq, aq, f0, U0, V0, A0, s0, s1, s2)
        return
    b = 0.25 * h * h
    g = 0.5 * h
    predict(uq, vq, aq, h, uqp, vqp)
    modal_step(masses, zeta, omw, h, uqp, vqp, diag, rhsq)
    for i in range(omega.size):
        s2[i] = 1.0 / diag[i]
        A0[i] = rhsq[i] * s2[i]
        U0[i] = uqp[i] + b * A0[i]
        V0[i] = vqp[i] + g * A0[i]
        s0[i] = b * s2[i]
        s1[i] = g * s2[i]


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _wheel_forcing(comp_w, d, speed, length, shape, kin_exact, exact_modes, t_start, t1, h, h_last,
                   alist, n_act, comps, wheels, force, scratch):
    """Mode shapes at the wheels on the bridge at the step end (and, with the exact kinematics,
    ``V phi'``, ``V^2 phi''``); with the exact modal step, the in-step force correction ``cpoly``
    of every mode (see :func:`passage`)."""
    sine_span, knots, tphi, tdphi, tddphi = shape
    Aw, Bw, Dw = wheels[0], wheels[1], wheels[2]
    cpoly, ph0, dph0, dph1, valid0 = force[0], force[1], force[2], force[3], force[4]
    wl = comps[11]
    f_last, f_prev = force[5], force[6]
    phi, dphi, ddphi, phs, dphs = scratch
    nm = phi.size
    if exact_modes:
        for i in range(nm):
            for n in range(5):
                cpoly[i, n] = 0.0
    hv = h * speed
    for ia in range(n_act):
        c = alist[ia]
        for e in range(1, wl[c, 0, 0] + 1):  # the wheels on the bridge (the others: valid0 False)
            j = wl[c, 0, e]
            k = comp_w[c, j]
            x = speed * t1 - d[k]
            _eval_shapes(x, nm, sine_span, knots, tphi, tdphi, tddphi, phi, dphi, ddphi, kin_exact or exact_modes)
            for i in range(nm):
                Aw[c, j, i] = phi[i]
            if kin_exact:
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
                df = (f_last[k] - f_prev[k]) * h / h_last
            else:  # the wheel has just come onto the bridge (its last force: from its last passage
                # on the bridge, or P; it multiplies a shape change of order (h V)^2 phi'' only)
                x0 = min(max(speed * t_start - d[k], 0.0), length)
                # (exact_modes is True here: a run-time flag, not the literal, keeps one specialisation)
                _eval_shapes(x0, nm, sine_span, knots, tphi, tdphi, tddphi, phs, dphs, ddphi, exact_modes)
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


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _add_correction(modes, cresp, nsub, cpoly, affine):
    """The in-step force correction's response at the step end added to the affine end state (it
    vanishes at the step end: ``q'' = -2 zeta omega q' - omega^2 q``)."""
    omega, zeta = modes[0], modes[1]
    U0, V0, A0 = affine[0], affine[1], affine[2]
    for i in range(omega.size):
        cq = 0.0
        cv = 0.0
        for n in range(1, 5):
            cq += cpoly[i, n] * cresp[nsub, i, n, 0]
            cv += cpoly[i, n] * cresp[nsub, i, n, 1]
        U0[i] += cq
        V0[i] += cv
        A0[i] -= 2.0 * zeta[i] * omega[i] * cv + omega[i] * omega[i] * cq


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _assemble(veh, loads, speed, h, istep, kin_exact, has_track, track, alist, n_act, comps, vehicle, wheels,
              affine, kin, system):
    """Vehicle predictors, predicted wheel kinematics and the vehicle right-hand sides; for the
    wheels on the bridge the condensed contact forces with ``f = 0`` (into the rhs of the end modal
    forces) and their sensitivity to ``f`` (into the matrix): ``(I + sum_j a_j T_j) f = sum_j a_j g_j``."""
    comp_nt, comp_w = veh[0], veh[2]
    Ctw, Ktw, Mww, Cww, Kww = veh[6], veh[7], veh[8], veh[9], veh[10]
    nz_n, nz_i, nz_l, nz_c, nz_k = veh[11], veh[12], veh[13], veh[14], veh[15]
    r0, r1, r2 = track
    onI, R, CQ, KQ, wl = comps[3], comps[6], comps[7], comps[8], comps[11]
    twp = veh[20]
    ut, vt, at, utp, vtp, rhst = vehicle
    Aw, Bw, Dw, Z0, Z1, Z2 = wheels
    U0, V0, A0, s0, s1, s2 = affine[0], affine[1], affine[2], affine[3], affine[4], affine[5]
    zp, zdp, zddp = kin[0], kin[1], kin[2]
    sysm, rhsq, ex = system[0], system[1], system[6]
    nm = rhsq.size
    for i in range(nm):
        for j in range(nm):
            sysm[i, j] = 0.0
        sysm[i, i] = 1.0
        rhsq[i] = 0.0
    for ia in range(n_act):
        c = alist[ia]
        nt = comp_nt[c]
        predict_row(ut, vt, at, c, nt, h, utp, vtp)
        # wheel kinematics (predicted), of the wheels in wl[c, 1] (the others do not enter)
        for e in range(1, wl[c, 1, 0] + 1):
            j = wl[c, 1, e]
            k = comp_w[c, j]
            on = onI[c, j]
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
                if kin_exact:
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
        # vehicle right-hand side (the nonzeros of C_tt, K_tt row by row, summed in a register;
        # of C_tw, K_tw the nonzeros: a skipped term is an exact zero)
        for i in range(nt):
            rhst[c, i] = 0.0
        e = 0
        ne = nz_n[c]
        while e < ne:
            i = nz_i[c, e]
            s = 0.0
            while e < ne and nz_i[c, e] == i:
                l = nz_l[c, e]
                s -= nz_c[c, e] * vtp[c, l] + nz_k[c, e] * utp[c, l]
                e += 1
            rhst[c, i] = s
        for ej in range(1, wl[c, 1, 0] + 1):
            j = wl[c, 1, ej]
            for e in range(1, twp[c, j, 0] + 1):
                i = twp[c, j, e]
                rhst[c, i] -= Ctw[c, i, j] * zdp[c, j] + Ktw[c, i, j] * zp[c, j]
        # wheels on the bridge: condensed forces and matrix
        for ej in range(1, wl[c, 0, 0] + 1):
            j = wl[c, 0, ej]
            k = comp_w[c, j]
            f = loads[k]
            for el in range(1, wl[c, 1, 0] + 1):
                l = wl[c, 1, el]
                f -= Mww[c, j, l] * zddp[c, l] + Cww[c, j, l] * zdp[c, l] + Kww[c, j, l] * zp[c, l]
            for i in range(nt):
                f -= Ctw[c, i, j] * vtp[c, i] + Ktw[c, i, j] * utp[c, i] + R[c, j, i] * rhst[c, i]
            for i in range(nm):
                rhsq[i] += Aw[c, j, i] * f
            # sensitivity of this contact force to the end modal forces
            for m in range(nm):
                ex[m] = 0.0
            for el in range(1, wl[c, 0, 0] + 1):
                l = wl[c, 0, el]
                cm = Mww[c, j, l]
                cc = CQ[c, j, l]
                ck = KQ[c, j, l]
                for m in range(nm):
                    ex[m] += cm * Z2[c, l, m] + cc * Z1[c, l, m] + ck * Z0[c, l, m]
            for i in range(nm):
                ai = Aw[c, j, i]
                for m in range(nm):
                    sysm[i, m] += ai * ex[m]


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _solve_end_forces(system, affine, bridge):
    """The end-of-step modal forces (into ``rhsq``), then the bridge state at the step end."""
    sysm, rhsq = system[0], system[1]
    U0, V0, A0, s0, s1, s2 = affine[0], affine[1], affine[2], affine[3], affine[4], affine[5]
    uq, vq, aq = bridge[0], bridge[1], bridge[2]
    nm = rhsq.size
    if nm == 1:
        rhsq[0] = rhsq[0] / sysm[0, 0]
    else:
        _solve_small(sysm, rhsq, nm)
    for i in range(nm):
        fi = rhsq[i]
        uq[i] = U0[i] + s0[i] * fi
        vq[i] = V0[i] + s1[i] * fi
        aq[i] = A0[i] + s2[i] * fi


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _vehicle_update(veh, loads, speed, h, h_last, istep, kin_exact, exact_modes, has_track, record, track, f_out,
                    alist, n_act, comps, vehicle, wheels, bridge, rhsq, kin, force, summary):
    """Vehicle correctors, car-body accelerations, wheel kinematics and contact forces at the step
    end; their extrema into ``summary`` (contact ratios also between the grid points with the exact
    modal step: the parabola through each axle's last three samples)."""
    comp_nt, comp_nw, comp_w = veh[0], veh[1], veh[2]
    Ctw, Ktw, Mww, Cww, Kww = veh[6], veh[7], veh[8], veh[9], veh[10]
    cg_n, cg = veh[16], veh[17]
    r0, r1, r2 = track
    onI, Lf, y, wl = comps[3], comps[4], comps[10], comps[11]
    lpat, cgp, twp = veh[18], veh[19], veh[20]
    ut, vt, at, utp, vtp, rhst = vehicle
    Aw, Bw, Dw, Z0, Z1 = wheels[0], wheels[1], wheels[2], wheels[3], wheels[4]
    uq, vq, aq = bridge[0], bridge[1], bridge[2]
    zw, zdw, zddw = kin[4], kin[5], kin[6]
    f_last, f_prev, f_prev2, n_on = force[5], force[6], force[7], force[8]
    nm = rhsq.size
    for ia in range(n_act):
        c = alist[ia]
        nt = comp_nt[c]
        nw = comp_nw[c]
        for i in range(nt):
            y[i] = rhst[c, i]
        for ej in range(1, wl[c, 0, 0] + 1):
            j = wl[c, 0, ej]
            sv = 0.0
            sd = 0.0
            for m in range(nm):
                sv += Z1[c, j, m] * rhsq[m]
                sd += Z0[c, j, m] * rhsq[m]
            for e in range(1, twp[c, j, 0] + 1):
                i = twp[c, j, e]
                y[i] -= Ctw[c, i, j] * sv + Ktw[c, i, j] * sd
        if nt > 0:
            _chol_solve(Lf, lpat, c, nt, y)
        correct_row(utp, vtp, y, c, nt, h, ut, vt, at)
        for bb in range(cg_n[c]):
            s = 0.0
            for e in range(1, cgp[c, bb, 0] + 1):
                i = cgp[c, bb, e]
                s += cg[c, bb, i] * at[c, i]
            summary[6] = max(summary[6], abs(s))
        for ej in range(1, wl[c, 1, 0] + 1):
            j = wl[c, 1, ej]
            k = comp_w[c, j]
            z = 0.0
            zd = 0.0
            zdd = 0.0
            if onI[c, j]:
                for m in range(nm):
                    z += Aw[c, j, m] * uq[m]
                    zd += Aw[c, j, m] * vq[m]
                    zdd += Aw[c, j, m] * aq[m]
                    if kin_exact:
                        zd += Bw[c, j, m] * uq[m]
                        zdd += 2.0 * Bw[c, j, m] * vq[m] + Dw[c, j, m] * uq[m]
            if has_track:
                z += r0[istep, k]
                zd += speed * r1[istep, k]
                zdd += speed * speed * r2[istep, k]
            zw[j] = z
            zdw[j] = zd
            zddw[j] = zdd
        # the contact forces of the wheels on the bridge (with histories: of every wheel)
        for ej in range(nw if record else wl[c, 0, 0]):
            j = ej if record else wl[c, 0, ej + 1]
            k = comp_w[c, j]
            f = loads[k]
            for el in range(1, wl[c, 1, 0] + 1):
                l = wl[c, 1, el]
                f -= Mww[c, j, l] * zddw[l] + Cww[c, j, l] * zdw[l] + Kww[c, j, l] * zw[l]
            for e in range(1, twp[c, j, 0] + 1):
                i = twp[c, j, e]
                f -= Ctw[c, i, j] * vt[c, i] + Ktw[c, i, j] * ut[c, i]
            if record:
                f_out[istep, k] = f
            if onI[c, j]:
                f_prev2[k] = f_prev[k]
                f_prev[k] = f_last[k]
                f_last[k] = f
                rr = f / loads[k]
                if exact_modes:
                    n_on[k] += 1
                    if n_on[k] >= 3:
                        # extremum between the grid points: the parabola through the last three
                        rr = min(rr, parabola_extremum(h_last, h, f_prev2[k], f_prev[k], f, -1.0) / loads[k])
                        summary[3] = max(summary[3], parabola_extremum(h_last, h, f_prev2[k], f_prev[k], f, 1.0)
                                         / loads[k])
                if rr < summary[2]:
                    summary[2] = rr
                    summary[4] = k + 1
                summary[3] = max(summary[3], rr)
            else:
                n_on[k] = 0


@njit(cache=True, _nrt=False, inline="always")
def _keep_largest(summary, w, a, jo):
    """The largest |deflection| and |acceleration| so far (``summary[0]``, ``[1]``) and the output
    rows where they occur (``summary[7]``, ``[8]``), given row ``jo``'s values ``w`` and ``a``."""
    if abs(w) > summary[0]:
        summary[0] = abs(w)
        summary[7] = jo
    if abs(a) > summary[1]:
        summary[1] = abs(a)
        summary[8] = jo


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _read_outputs(modes, reads, exact_modes, record, hist, istep, t1, h, nsub, n_tc, tables, bridge, f0, rhsq,
                  cpoly, summary):
    """The bridge response at the output points (linear functionals of q, q''): maxima of ``|w|``,
    ``|w''|`` and their points into ``summary``, the first point's histories if ``record``, the
    largest twist; with the exact modal step also inside the step: samples at the read-out points,
    then every cubic Hermite candidate near the largest value located by Newton on the exact solution."""
    omega, zeta, masses = modes
    out_mat, twist_mat = reads
    t_out, w_out, a_out = hist[0], hist[1], hist[2]
    cresp, rd, troots, tcols, prop = tables[1], tables[3], tables[4], tables[5], tables[6]
    uq, vq, aq, u_prev, v_prev, a_prev = bridge
    nm = omega.size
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
                    qq, qv, qa = ramp_state(i, omega, zeta, masses, u_prev, v_prev, f0[i], rhsq[i], h, k * hs,
                                            prop[k, i, 0], prop[k, i, 1], prop[k, i, 2], prop[k, i, 3])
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
                    qa += pt / masses[i] - 2.0 * zeta[i] * omega[i] * cv - omega[i] * omega[i] * cq
                p1, _ = poly_derivs(cpoly, i, k / nsub)
                rd[k, i, 0] = qq
                rd[k, i, 1] = qv
                rd[k, i, 2] = qa
                rd[k, i, 3] = ((rhsq[i] - f0[i] + p1) / (h * masses[i])
                               - 2.0 * zeta[i] * omega[i] * qa - omega[i] * omega[i] * qv)
    for jo in range(out_mat.shape[0]):
        w = 0.0
        a = 0.0
        for i in range(nm):
            w += out_mat[jo, i] * uq[i]
            a += out_mat[jo, i] * aq[i]
        _keep_largest(summary, w, a, jo)
        if record and jo == 0:
            t_out[istep] = t1
            w_out[istep] = w
            a_out[istep] = a
        if not exact_modes:
            continue
        for k in range(1, nsub):
            w = 0.0
            a = 0.0
            for i in range(nm):
                w += out_mat[jo, i] * rd[k, i, 0]
                a += out_mat[jo, i] * rd[k, i, 2]
            _keep_largest(summary, w, a, jo)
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
                for r in range(nr):
                    if troots[2 * r + 1] < (1.0 - MARGIN) * summary[kind]:
                        continue
                    val = locate(out_mat, jo, omega, zeta, masses, u_prev, v_prev, f0, rhsq, cpoly, h,
                                 (k - 1) * hs + troots[2 * r], (k - 1) * hs, k * hs, kind)
                    if val > summary[kind]:
                        summary[kind] = val
                        summary[7 + kind] = jo
    for jt in range(twist_mat.shape[0]):
        tw = 0.0
        for c in range(n_tc):
            i = tcols[c]
            tw += twist_mat[jt, i] * uq[i]
        summary[9] = max(summary[9], abs(tw))


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _end_of_step(alist, n_act, wl, wheels, force):
    """Exact modal step: the shapes and slopes at this step's end are the next step's start values
    (of the wheels on the bridge, ``wl[c, 0]``)."""
    Aw = wheels[0]
    ph0, dph0, dph1, valid0 = force[1], force[2], force[3], force[4]
    nm = Aw.shape[2]
    for ia in range(n_act):
        c = alist[ia]
        for e in range(1, wl[c, 0, 0] + 1):
            j = wl[c, 0, e]
            valid0[c, j] = True
            for i in range(nm):
                ph0[c, j, i] = Aw[c, j, i]
                dph0[c, j, i] = dph1[c, j, i]


@njit(cache=True, nogil=True, _nrt=False, inline=STEP_INLINE)
def _store_state(states, istep, bridge, vehicle):
    """The full state ``[q, q', z_t, z_t']`` at grid point ``istep``."""
    uq, vq = bridge[0], bridge[1]
    ut, vt = vehicle[0], vehicle[1]
    nm = uq.size
    nc, ntm = ut.shape
    for i in range(nm):
        states[istep, i] = uq[i]
        states[istep, nm + i] = vq[i]
    o = 2 * nm
    for c in range(nc):
        for i in range(ntm):
            states[istep, o + c * ntm + i] = ut[c, i]
            states[istep, o + nc * ntm + c * ntm + i] = vt[c, i]


@njit(cache=True, nogil=True, _nrt=False)
def passage(grid, speed, length, modes, reads, shape, train, veh, flags, track, hist, summary, states, work):
    """One passage. Fills the histories ``hist = (t_out, w_out, a_out, f_out)`` (if ``record``) and ``summary`` =
    [max |w|, max |w''|, min F/P, max F/P, axle of min (1-based), n_steps, max car-body |z''|,
    output point of max |w| (0-based), output point of max |w''|, max |twist|]
    (contact ratios over samples with the axle on the bridge, ``0 <= V t - d_k <= length``).

    ``grid = (starts, steps, counts)`` (:func:`time_grid`), ``modes = (omega, zeta, modal_masses)``,
    ``reads = (out_mat, twist_mat)``, ``shape`` the mode shapes (:class:`ShapeTable.kernel_args`),
    ``train = (d, loads)``, ``veh`` the packed vehicle (``coupled._pack``), ``flags = (exact
    kinematics, exact_modes, has_track, keep_all, record)``, ``track = (r0, r1, r2)``, ``work`` the
    work arrays of :func:`workspace`.

    ``out_mat`` (n_out, M): the deflection at output point ``j`` is ``out_mat[j] . q`` (maxima over
    all points; the histories are those of point 0); ``twist_mat`` (n_tw, M): the deck twist at the
    points of the twist grid (``n_tw = 0``: none).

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
    starts, steps, counts = grid
    omega = modes[0]
    d, loads = train
    comp_nw = veh[1]
    kin_exact, exact_modes, has_track, keep_all, record = flags
    t_out, w_out, a_out, f_out = hist
    bridge, affine, system, tables, comps, vehicle, wheels, kin, force, scratch = work
    alist = comps[0]
    nm = omega.size
    n_axles = d.size
    _windows(d, comp_nw, veh[2], speed, length, comps[1], comps[2])
    # the twist involves only the torsion modes: the columns of twist_mat that are not zero
    n_tc = _twist_columns(reads[1], tables[5])
    om_max = 0.0
    for i in range(nm):
        om_max = max(om_max, omega[i])
    nsub = 1
    # maxima so far (see the docstring); outputs at t = 0: everything at rest, axle 1 at the entry
    for i in range(summary.size):
        summary[i] = 0.0
    summary[2] = 1e300
    summary[3] = -1e300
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
            if 1.0 < summary[2]:
                summary[2] = 1.0
                summary[4] = k + 1
            summary[3] = max(summary[3], 1.0)
    h_last = 1.0
    istep = 0
    keep_states = states.shape[1] >= 2 * nm + 2 * comp_nw.size * vehicle[0].shape[1]
    for iv in range(counts.size):
        h = steps[iv]
        t0 = starts[iv]
        if exact_modes:
            nsub = _bridge_tables(modes, h, om_max, tables)
        else:
            # pre-warped bridge frequencies: the trapezoidal rule then oscillates at exactly omega_i
            prewarp(omega, h, system[4])
        n_act = _vehicle_matrices(veh, d, speed, length, t0, h, counts[iv], has_track, keep_all, comps, force[4])
        for sub in range(1, counts[iv] + 1):
            istep += 1
            t_start = t0 + (sub - 1) * h
            if sub == counts[iv] and iv + 1 < counts.size:
                t1 = starts[iv + 1]
            else:
                t1 = t0 + sub * h
            _free_step(modes, exact_modes, h, tables[0], bridge, affine, system)
            _wheel_forcing(veh[2], d, speed, length, shape, kin_exact, exact_modes, t_start, t1, h, h_last,
                           alist, n_act, comps, wheels, force, scratch)
            if exact_modes:
                _add_correction(modes, tables[1], nsub, force[0], affine)
            _assemble(veh, loads, speed, h, istep, kin_exact, has_track, track, alist, n_act, comps, vehicle, wheels,
                      affine, kin, system)
            _solve_end_forces(system, affine, bridge)
            _vehicle_update(veh, loads, speed, h, h_last, istep, kin_exact, exact_modes, has_track, record, track,
                            f_out, alist, n_act, comps, vehicle, wheels, bridge, system[1], kin, force, summary)
            _read_outputs(modes, reads, exact_modes, record, hist, istep, t1, h, nsub, n_tc, tables, bridge,
                          affine[6], system[1], force[0], summary)
            if exact_modes:
                h_last = h
                _end_of_step(alist, n_act, comps[11], wheels, force)
            if keep_states:
                _store_state(states, istep, bridge, vehicle)
    summary[5] = istep
