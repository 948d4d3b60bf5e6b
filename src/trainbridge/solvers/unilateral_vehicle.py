"""The vehicle in the unilateral contact model: Newmark operators per vehicle group, initial state.

Vehicle DOFs ``u = [z_t ; z_w]`` (:class:`~trainbridge.trains.vehicle.Vehicle`, displacements
from the static equilibrium on rigid track, positive down), wheelsets free on their Hertz
springs: ``M u'' + C u' + K u = B (P - F)``. The vehicle groups are the connected components of
:func:`trainbridge.solvers.condensation.component_labels`, permuted to contiguous rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .condensation import component_labels
from .unilateral_contact import contact_stiffness


@dataclass
class _Prepared:
    """Per-group dense Newmark operators of the vehicle at one step (see :func:`prepare_vehicle`)."""

    perm: np.ndarray
    widx: np.ndarray
    q_off: np.ndarray
    q1: np.ndarray
    q2: np.ndarray
    h_off: np.ndarray
    hd: np.ndarray
    g: np.ndarray
    g_csr: tuple
    j_csr: tuple
    grp_row: np.ndarray
    grp_axle: np.ndarray


def groups(vehicle):
    """Vehicle groups (connected components of the matrices) in a DOF permutation.

    Returns ``(perm, grp_row, grp_axle)``: groups ordered front to rear occupy
    rows ``grp_row[c]..grp_row[c+1]-1`` of the permuted DOFs (reverse
    Cuthill-McKee inside each group) and axles ``grp_axle[c]..grp_axle[c+1]-1``.
    If the groups' axles are not contiguous, one group holds everything.
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    m, c, k = vehicle.mass, vehicle.damping_matrix, vehicle.stiffness
    pattern = csr_matrix(((np.abs(m) + np.abs(c) + np.abs(k)) > 0.0).astype(float))
    n_comp, labels = component_labels(vehicle)
    t = vehicle.n_internal
    wheel_label = labels[t:]
    order, axle_bounds, ok = [], [0], True
    seen = set()
    for lab in wheel_label:
        if lab not in seen:
            seen.add(lab)
            order.append(lab)
    for lab in order:
        ax = np.flatnonzero(wheel_label == lab)
        if ax[0] != axle_bounds[-1] or np.any(np.diff(ax) != 1):
            ok = False
            break
        axle_bounds.append(int(ax[-1]) + 1)
    if not ok:
        perm = np.asarray(reverse_cuthill_mckee(pattern, symmetric_mode=True))
        return (
            perm,
            np.array([0, vehicle.n_dofs], dtype=np.int64),
            np.array([0, vehicle.n_axles], dtype=np.int64),
        )
    order += [
        lab for lab in range(n_comp) if lab not in seen
    ]  # wheel-less components: never forced
    perm, rows = [], [0]
    for lab in order:
        dofs = np.flatnonzero(labels == lab)
        sub = pattern[dofs][:, dofs]
        perm.extend(dofs[np.asarray(reverse_cuthill_mckee(sub, symmetric_mode=True))])
        rows.append(len(perm))
    grp_row = np.array(rows[: len(axle_bounds)], dtype=np.int64)
    return np.array(perm), grp_row, np.array(axle_bounds, dtype=np.int64)


def prepare_vehicle(vehicle, dt: float, c_h: float) -> _Prepared:
    """Per vehicle group, the dense Newmark operators of the vehicle at step ``dt``.

    With ``K_hat = K + 2C/dt + 4M/dt^2`` (Newmark average acceleration) the vehicle
    update is ``u_n+1 = Q1 x1 + Q2 x2 + H (P - F)``, ``x1 = a0 u + a2 v + a``,
    ``x2 = a1 u + v``, ``Q1 = K_hat^-1 M``, ``Q2 = K_hat^-1 C``, ``H = K_hat^-1 B``
    (``a0 = 4/dt^2``, ``a1 = 2/dt``, ``a2 = 4/dt``). All are block diagonal over the
    vehicle groups; each group's blocks are stored dense, column-major (contiguous
    column updates vectorize: a few hundred ns per step for a 50-DOF articulated
    ensemble, against several microseconds for sparse triangular solves and products).
    Also the wheel compliance ``G = B^T K_hat^-1 B`` and the chord Jacobian.
    """
    from scipy.sparse import csr_matrix

    m, c, k = vehicle.mass, vehicle.damping_matrix, vehicle.stiffness
    khat = k + (2.0 / dt) * c + (4.0 / dt**2) * m
    perm, grp_row, grp_axle = groups(vehicle)
    kp = khat[np.ix_(perm, perm)]
    mp = m[np.ix_(perm, perm)]
    cp = c[np.ix_(perm, perm)]
    n = kp.shape[0]
    inv_perm = np.empty_like(perm)
    inv_perm[perm] = np.arange(n)
    widx = inv_perm[vehicle.n_internal + np.arange(vehicle.n_axles)].astype(np.int64)
    ng = grp_row.size - 1
    q_off = np.zeros(ng + 1, dtype=np.int64)
    h_off = np.zeros(ng + 1, dtype=np.int64)
    q1, q2, hd = [], [], []
    sol = np.zeros((n, vehicle.n_axles))  # K_hat^-1 B: exactly zero outside each wheel's group
    from scipy.linalg import cho_factor, cho_solve

    for g_ in range(ng):
        r0, r1 = grp_row[g_], grp_row[g_ + 1]
        a0_, a1_ = grp_axle[g_], grp_axle[g_ + 1]
        blk = kp[r0:r1, r0:r1]
        try:
            fac = cho_factor(blk, lower=True)
        except np.linalg.LinAlgError:
            raise InputError(
                "train",
                "the vehicle's effective stiffness is singular: every DOF needs mass or a spring",
            ) from None
        q1.append(cho_solve(fac, mp[r0:r1, r0:r1]).ravel(order="F"))
        q2.append(cho_solve(fac, cp[r0:r1, r0:r1]).ravel(order="F"))
        e = np.zeros((r1 - r0, a1_ - a0_))
        e[widx[a0_:a1_] - r0, np.arange(a1_ - a0_)] = 1.0
        hb = cho_solve(fac, e)
        sol[r0:r1, a0_:a1_] = hb
        hd.append(hb.ravel(order="F"))
        q_off[g_ + 1] = q_off[g_] + (r1 - r0) ** 2
        h_off[g_ + 1] = h_off[g_] + (r1 - r0) * (a1_ - a0_)
    # rows outside the groups (wheel-less components) are never integrated, but K_hat must be
    # positive definite there too
    if grp_row[-1] < n:
        try:
            np.linalg.cholesky(kp[grp_row[-1] :, grp_row[-1] :])
        except np.linalg.LinAlgError:
            raise InputError(
                "train",
                "the vehicle's effective stiffness is singular: every DOF needs mass or a spring",
            ) from None

    def csr(a):
        return (a.indptr.astype(np.int64), a.indices.astype(np.int64), a.data.astype(float))

    g = np.ascontiguousarray(sol[widx, :])  # wheel compliance G = B^T K_hat^-1 B
    g = 0.5 * (g + g.T)
    # chord Jacobian (I + G D0)^-1, D0 = static contact stiffness. G is strongly diagonal
    # (off-diagonal terms, through the suspensions, are ~1e-6 of the diagonal at these steps),
    # so its diagonal is kept: it only sets the convergence rate, not the solution.
    d0 = contact_stiffness(vehicle.loads, c_h)
    j0 = np.diag(1.0 / (1.0 + np.diag(g) * d0))

    def cat(parts):
        return np.concatenate(parts) if parts else np.zeros(0)

    return _Prepared(
        perm,
        widx,
        q_off,
        cat(q1),
        cat(q2),
        h_off,
        cat(hd),
        g,
        csr(csr_matrix(g)),
        csr(csr_matrix(j0)),
        grp_row,
        grp_axle,
    )


def initial_state(vehicle, speed, profile, c_h, delta0):
    """Quasi-static equilibrium of the train on the rail at t = 0 (zeros on a smooth rail)."""
    n = vehicle.n_dofs
    t = vehicle.n_internal
    u = np.zeros(n)
    v = np.zeros(n)
    a = np.zeros(n)
    if profile is None:
        return u, v, a
    x0 = -vehicle.positions
    r0 = np.asarray(profile.elevation(x0), dtype=float)
    s0 = np.asarray(profile.slope(x0), dtype=float)
    if not np.any(r0) and not np.any(s0):
        return u, v, a
    k, c, m = vehicle.stiffness, vehicle.damping_matrix, vehicle.mass
    loads = vehicle.loads
    force = loads.copy()
    for _ in range(20):
        delta = (np.maximum(force, 0.0) / c_h) ** (2.0 / 3.0)
        zw = r0 + delta - delta0
        zt = np.linalg.solve(k[:t, :t], -k[:t, t:] @ zw) if t else np.zeros(0)
        new = loads - (k[t:, :t] @ zt + k[t:, t:] @ zw)
        if np.max(np.abs(new - force)) < 1e-9 * loads.max():
            force = new
            break
        force = new
    u[:t], u[t:] = zt, zw
    v[t:] = speed * s0
    if t:
        v[:t] = np.linalg.solve(k[:t, :t], -k[:t, t:] @ v[t:])
    rhs = -(c @ v + k @ u)
    rhs[t:] += loads - np.maximum(force, 0.0)
    massive = np.diag(m) > 0.0
    if np.any(massive):
        a[massive] = np.linalg.solve(m[np.ix_(massive, massive)], rhs[massive])
    return u, v, a
