"""Unilateral (Hertzian) wheel-rail contact: the wheel may leave the rail.

Model
-----
Bridge: any structure of the structure protocol, modal masses ``m_i``,
``m_i (q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i) = sum_k phi_i(x_k) F_k`` over the axles on
the bridge (``0 <= x_k <= length``); shapes from :mod:`trainbridge.solvers.shapes` (sine
recurrence or Hermite table).
Vehicle: the linear system of :class:`~trainbridge.trains.vehicle.Vehicle`
over ``u = [z_t ; z_w]``, with the wheelsets as free DOFs,
``M u'' + C u' + K u = B (P - F)`` (``B`` puts axle k's force on its wheel DOF;
displacements from the static equilibrium on rigid track, positive down).
Contact: a Hertzian spring between wheel and rail,

    F_k = C_H delta_k^{3/2} if delta_k > 0, else 0 (the wheel flies),
    delta_k = z_w,k - w(x_k, t) - r(x_k) + delta0_k,  delta0_k = (P_k / C_H)^{2/3},

with ``w`` the bridge deflection (0 off the bridge: rigid track), ``r`` the
rail profile (:mod:`trainbridge.track`, 0 for smooth rails) and ``delta0`` the
static compression, so that ``F = P`` at rest. Contact forces are positive in
compression and never negative.

Default Hertz constant: ``C_H = G^{-3/2}`` with
``G = 3.86 R^{-0.115} 10^-8 m/N^{2/3}`` for a conical wheel tread on a rail
(Jenkins et al. 1974, "The effect of track and vehicle parameters on
wheel/rail vertical dynamic forces", Railway Engineering Journal 3:2-16; as
used in W. Zhai, *Vehicle-Track Coupled Dynamics*, Springer 2020, ch. 2),
wheel rolling radius ``R = 0.46 m`` (920 mm new wheels, Eurostar/TGV class):
``C_H = 1.154e11 N/m^1.5``. With a 1900 kg wheelset and P = 143 kN the
linearized contact stiffness ``k_H = 1.5 C_H^{2/3} P^{1/3}`` is 1.9e9 N/m and
the wheel rings at about 160 Hz.

Filtered contact force: a 4th-order Butterworth low-pass applied forward and
backward (zero phase), cut-off ``options.contact_filter_hz``, default 20 Hz:
the cut-off of the vertical wheel force Q in the running-safety assessment of
UIC 518 / EN 14363 (assessment quantities table, Q filtered at 20 Hz).

Integration
-----------
Newmark average acceleration (trapezoidal, unconditionally stable for the
linear part, second order; :mod:`trainbridge.solvers._newmark`, bridge frequencies pre-warped
as in the permanent-contact solver) on the full system; at each step the nonlinear
contact law is solved for the compressions ``delta`` with the vehicle and
bridge condensed onto the wheels:
``delta = delta* - S F(delta)``, ``S = G + A^T diag(1/k_hat) A`` where
``G = B^T K_hat^{-1} B`` is the vehicle's wheel compliance and the second term
the bridge's. Newton iterations with a line search (Jacobian ``I + S dF/ddelta``,
switched from a constant chord Jacobian to the true one when convergence slows),
tolerance 1e-6 of the static compression, started from the forces
extrapolated from the last two steps. The wheels' coupling through the vehicle
within a step (off-diagonal G, ~1e-6 of its diagonal) is lagged and refreshed
per vehicle group when a bound on its error exceeds 0.5 % of the tolerance.
The vehicle's effective stiffness ``K_hat`` is block diagonal over the vehicle
groups; per group the dense Newmark operators ``K_hat^-1 M``, ``K_hat^-1 C``,
``K_hat^-1 B`` are formed once per step size (vectorized column updates) and the
kernel is numba (``@njit(cache=True, nogil=True)``). Each vehicle group (a
connected component of the vehicle's matrices) is integrated only while it
matters: on smooth rails it is exactly at rest until its first axle reaches
the bridge; in sweeps it is dropped a filter margin after its last axle has
left it. The time step defaults to 1/20 of the period of the stiffest wheel
on its Hertz spring (see :func:`default_time_step`), so impacts are resolved.
See ``docs/contact-and-track.md`` for the verification and the limitations.

Modules: the contact law and its defaults in :mod:`~trainbridge.solvers.unilateral_contact`,
the step in :mod:`~trainbridge.solvers.unilateral_step`, the vehicle operators in
:mod:`~trainbridge.solvers.unilateral_vehicle`, the post-processing in
:mod:`~trainbridge.solvers.unilateral_post`; this module drives a passage and a sweep.

Initial state: the train in quasi-static equilibrium on the rail at t = 0
(smooth rails: the static equilibrium on rigid track, all zeros).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..rows import OPTIONAL_FIELDS, ROW_FIELDS
from .shapes import check_structure, output_matrix, tabulate, twist_rows
from .unilateral_contact import (  # noqa: F401 - the public names of the model live here too
    DEFAULT_FILTER_HZ,
    DEFAULT_HERTZ_CONSTANT,
    WHEEL_RADIUS,
    contact_stiffness,
    filter_hz_of,
    hertz_constant,
    hertz_of,
    wheel_frequencies,
)
from .unilateral_post import FILTER_MARGIN_PERIODS, UnilateralResult, lowpass, make_result, postprocess  # noqa: F401
from .unilateral_step import STEPS_PER_HERTZ_PERIOD, default_time_step, time_step  # noqa: F401
from .unilateral_vehicle import initial_state, prepare_vehicle
from .window import end_time

NEWTON_TOLERANCE = 1e-6
"""Newton tolerance on the contact compressions, as a fraction of the smallest static
compression (contact-force error about 1.5e-6 P)."""


EXTRAPOLATE_PREDICTOR = True
"""Newton starts each step from the contact forces extrapolated linearly, ``2 F_n - F_n-1``."""


def _check(bridge, vehicle, speed):
    from ..trains.vehicle import Vehicle

    if not isinstance(vehicle, Vehicle):
        raise InputError(
            "train.model", "unilateral contact needs an interaction model (sim or dim)"
        )
    if not (isinstance(speed, (int, float, np.floating)) and math.isfinite(speed) and speed > 0):
        raise InputError("speeds", f"speed must be positive and finite, got {speed!r}")
    check_structure(bridge)


def _integrate(bridge, vehicle, speed, options, store_states=False, cache=None, truncate=False):
    """Run the kernel; returns a dict of raw arrays (time, disp, acc, delta, forces, states...).

    The time grid is ``t_n = n dt`` up to the first ``t_n >= t_end``.
    ``cache`` (a dict) keeps the vehicle factorization between calls with the same step.
    Vehicle groups are integrated from the time their first axle reaches the
    bridge (on smooth rails they are exactly at rest before); with
    ``truncate`` they stop :data:`FILTER_MARGIN_PERIODS` filter periods after
    their last axle has left it (their later forces stay frozen: they no
    longer affect the bridge or the results on it).
    """
    from . import _unilateral_kernels as K

    _check(bridge, vehicle, speed)
    c_h = hertz_of(options)
    dt = time_step(bridge, vehicle, speed, options, c_h)
    t_end = end_time(bridge, vehicle.positions, speed)
    nt = int(math.ceil(t_end / dt - 1e-9)) + 1
    key = (dt, c_h)
    if cache is not None and key in cache:
        prep = cache[key]
    else:
        prep = prepare_vehicle(vehicle, dt, c_h)
        if cache is not None:
            cache[key] = prep
    loads = vehicle.loads.astype(float)
    delta0 = (loads / c_h) ** (2.0 / 3.0)
    time = dt * np.arange(nt)
    na = vehicle.n_axles
    profile = options.track
    if profile is not None:
        x = speed * time[:, None] - vehicle.positions[None, :]
        rail = np.ascontiguousarray(np.asarray(profile.elevation(x), dtype=float))
    else:
        rail = np.zeros((0, na))  # smooth rails (the kernel reads no rail)
    u0, v0, a0 = initial_state(vehicle, speed, profile, c_h, delta0)
    perm = prep.perm
    u, v, a = u0[perm].copy(), v0[perm].copy(), a0[perm].copy()
    nm = bridge.modes
    q = np.zeros(nm)
    qd = np.zeros(nm)
    qdd = np.zeros(nm)
    out_mat = output_matrix(bridge, options)
    twist_mat = twist_rows(bridge)
    disp = np.empty((nt, out_mat.shape[0]))
    acc = np.empty((nt, out_mat.shape[0]))
    twist = np.zeros(nt)
    delta_hist = np.empty((nt, na))
    force_hist = np.empty((nt, na))
    delta_hist[0] = u0[vehicle.n_internal :] + delta0 - (rail[0] if rail.shape[0] else 0.0)
    ns = nt if store_states else 0
    u_hist = np.zeros((ns, vehicle.n_dofs))
    v_hist = np.zeros((ns, vehicle.n_dofs))
    q_hist = np.zeros((ns, nm))
    qd_hist = np.zeros((ns, nm))
    tol = NEWTON_TOLERANCE * float(delta0.min())
    # car bodies (DIM): centre-of-gravity rows over the permuted DOFs
    cg = np.asarray(vehicle.carbody_cg, dtype=float) if _has_carbodies(vehicle) else np.zeros((0, 0))
    cg_rows = np.zeros((cg.shape[0], vehicle.n_dofs))
    cg_rows[:, : cg.shape[1]] = cg
    cg_rows = np.ascontiguousarray(cg_rows[:, perm])
    cb_max = np.zeros(1)
    ax0, ax1 = prep.grp_axle[:-1], prep.grp_axle[1:]
    d = vehicle.positions
    if profile is None:
        grp_t0 = d[ax0] / speed - 2.0 * dt  # at rest until the first axle reaches the bridge
    else:
        grp_t0 = np.full(ax0.size, -1.0)
    if truncate:
        grp_t1 = (
            (d[ax1 - 1] + bridge.length) / speed
            + FILTER_MARGIN_PERIODS / filter_hz_of(options)
            + 2.0 * dt
        )
    else:
        grp_t1 = np.full(ax0.size, np.inf)
    grp_t0 = np.maximum.accumulate(grp_t0)
    grp_t1 = np.maximum.accumulate(grp_t1)
    status, iters, refreshes, crefresh = K.integrate(
        nt,
        dt,
        float(speed),
        float(bridge.length),
        np.ascontiguousarray(bridge.modal_masses, dtype=float),
        np.ascontiguousarray(bridge.omegas, dtype=float),
        np.ascontiguousarray(bridge.dampings, dtype=float),
        out_mat,
        twist_mat,
        *tabulate(bridge).kernel_args,
        prep.q_off,
        prep.q1,
        prep.q2,
        prep.h_off,
        prep.hd,
        prep.widx,
        prep.g,
        *prep.g_csr,
        *prep.j_csr,
        prep.grp_row,
        prep.grp_axle,
        grp_t0.astype(float),
        grp_t1.astype(float),
        loads,
        delta0,
        c_h,
        vehicle.positions.astype(float),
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
        EXTRAPOLATE_PREDICTOR,
    )
    if status:
        raise InputError(
            "analysis.time_step",
            f"Newton iteration of the contact forces failed at t = {status * dt:.6g} s; try a smaller step",
        )
    out = {
        "max_carbody_acceleration": float(cb_max[0]) if cg_rows.shape[0] else None,
        "time": time,
        "dt": dt,
        "disp": disp,
        "acc": acc,
        "twist": twist if twist_mat.shape[0] else None,
        "delta": delta_hist,
        "forces": force_hist,
        "c_h": c_h,
        "delta0": delta0,
        "stats": {
            "time_step": dt,
            "steps": nt - 1,
            "newton_iterations": int(iters),
            "jacobian_refreshes": int(refreshes),
            "coupling_refreshes": int(crefresh),
        },
    }
    if store_states:
        inv = np.empty_like(perm)
        inv[perm] = np.arange(perm.size)
        out.update(u=u_hist[:, inv], v=v_hist[:, inv], q=q_hist, qd=qd_hist)
    return out


# ---------------------------------------------------------------------------
# post-processing


def simulate(bridge, vehicle, speed, options=None) -> UnilateralResult:
    """One passage with unilateral Hertzian contact.

    Parameters
    ----------
    bridge : Bridge
    vehicle : Vehicle
        Interaction model (SIM or DIM); its wheelset DOFs become free DOFs on Hertz springs.
    speed : float
        Train speed [m/s].
    options : AnalysisOptions, optional
        ``hertz_constant`` [N/m^1.5], ``contact_filter_hz`` [Hz], ``time_step`` [s],
        ``position`` (fraction of the bridge length), ``track`` (rail profile or None).
        ``kinematics`` is irrelevant here: the wheel's motion is a DOF.

    Returns
    -------
    UnilateralResult
        ``contact_forces`` (nt, n_axles) [N], never negative;
        ``extra`` holds ``min_contact_force_ratio_filtered`` and ``lift_off_duration``;
        per-axle data in ``axle_contact``.
    """
    options = _default_options(options)
    raw = _integrate(bridge, vehicle, speed, options)
    filt, axle, extra = postprocess(bridge, vehicle, speed, options, raw)
    return make_result(bridge, vehicle, speed, options, raw, filt, axle, extra)


def _has_carbodies(vehicle) -> bool:
    """DIM trains with car bodies: their rows carry ``max_carbody_acceleration``."""
    return vehicle.model == "dim" and np.asarray(vehicle.carbody_cg).shape[0] > 0


def _default_options(options):
    from ..options import AnalysisOptions

    return AnalysisOptions(contact="unilateral") if options is None else options


def sweep_rows(bridge, vehicle, speeds, options=None, progress=None, workers=None) -> list[dict]:
    """Result rows (fields) for each speed [m/s], without keeping histories.

    The vehicle factorization is shared between speeds with the same step;
    filtered forces are computed on each axle's time on the bridge only
    (plus :data:`FILTER_MARGIN_PERIODS` cut-off periods each side). Speeds run
    in ``workers`` threads (default: the number of CPUs; the numba kernel
    releases the GIL). ``progress(done, total)`` is called after each speed
    when given, in speed order.
    """
    import os
    from concurrent.futures import ThreadPoolExecutor

    options = _default_options(options)
    speeds = [float(s) for s in np.atleast_1d(speeds)]
    if not speeds:
        return []
    cache = {}
    c_h = hertz_of(options)
    _check(bridge, vehicle, speeds[0])
    dt0 = time_step(bridge, vehicle, speeds[0], options, c_h)
    cache[(dt0, c_h)] = prepare_vehicle(vehicle, dt0, c_h)

    def one(s):
        # car bodies are followed to the end of the window, as in permanent contact
        raw = _integrate(bridge, vehicle, s, options, cache=cache, truncate=not _has_carbodies(vehicle))
        filt, axle, extra = postprocess(bridge, vehicle, s, options, raw, full_filter=False)
        row = make_result(bridge, vehicle, s, options, raw, filt, axle, extra).row()
        return {key: row[key] for key in ROW_FIELDS + OPTIONAL_FIELDS if key in row}

    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    n_workers = max(1, min(int(n_workers), len(speeds)))
    rows = []
    if n_workers == 1:
        for i, s in enumerate(speeds):
            rows.append(one(s))
            if progress is not None:
                progress(i + 1, len(speeds))
        return rows
    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        for i, row in enumerate(pool.map(one, speeds)):
            rows.append(row)
            if progress is not None:
                progress(i + 1, len(speeds))
    return rows
