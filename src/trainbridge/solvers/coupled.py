"""Coupled train-bridge time integration: permanent wheel-rail contact (paper Eq. 1-6).

Equations
---------
Bridge: any structure of the structure protocol (a simply supported span, a continuous deck,
modes from an FE program), M modes with modal masses ``m_i``:
``m_i (q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i) = sum_k phi_i(x_k) F_k`` over the axles on
the bridge, ``0 <= x_k = V t - d_k <= length``. Mode shapes: the sine recurrence when
``bridge.sine_span`` is set, else a Hermite table of the structure's shapes
(:mod:`trainbridge.solvers.shapes`, interpolation error below 1e-7 of each mode's maximum).
Vehicle over ``[z_t ; z_w]`` (:class:`~trainbridge.trains.vehicle.Vehicle`), from its static
equilibrium: ``M_tt z_t'' + C_tt z_t' + C_tw z_w' + K_tt z_t + K_tw z_w = 0``.
Contact forces (paper Eq. 6), compression positive:
``F = P - M_ww z_w'' - C_wt z_t' - C_ww z_w' - K_wt z_t - K_ww z_w``.
Permanent contact: ``z_w,k = A_k q + r(x_k)`` with ``A_k,i = phi_i(x_k)`` on the bridge and 0 on the
rigid track. Wheel kinematics ``"paper"`` (Eq. 5, default): ``z_w' = A q' + V r'``,
``z_w'' = A q'' + V^2 r''``; ``"exact"``: ``z_w' = A q' + V A' q + V r'``,
``z_w'' = A q'' + 2 V A' q' + V^2 A'' q + V^2 r''``. ``r`` is the rail
irregularity of ``options.track`` (zero for smooth rails). Signs: displacements and
accelerations positive downward.

Notes on the formulation:

* With the exact kinematics the wheel velocity jumps by ``V phi'(x) q`` where the deflected deck
  meets the rigid track (abutment kinks); the formula above gives ``z_w''`` without the Dirac
  impulse of that jump (as the paper states it), so contact forces stay finite. The physics of the
  kink is what the unilateral (Hertzian) contact model of :mod:`trainbridge.solvers.unilateral`
  resolves.
* A semi-sprung mass tied to its wheel by a spring follows the *true* wheel displacement
  ``A q``; only the wheel's own inertia and the damper velocity use the paper's Eq. 5. So the
  paper's SIM with a rigid suspension tends to a moving mass with the convective terms (tested).
* With a rail profile every vehicle component is integrated from ``t = 0``, starting at rest
  in its static equilibrium (no run-in on the approach track); a profile that is zero before
  the bridge (``x < 0``) avoids the start-up transient.

Integration
-----------
**Bridge modes: exact step** (default, :mod:`trainbridge.solvers._modal_propagator`). Over each
step every damped mode is advanced exactly under its modal force (particular solution plus the
damped free vibration), so no bridge frequency limits the step and no mode has a phase or
amplitude error. The modal force ``sum_k F_k phi_i(x_k)`` is a ramp between its end values plus a
known in-step correction: the shape along the travel of each wheel is the cubic Hermite of its
values and slopes at both step ends (the axle travel over a step is not short against the shapes'
wavelengths), the contact force linear with its change taken from the previous step; with
constant forces this reproduces the travelling-load solution to 1e-7. What remains is second
order in the step and comes from the vehicle: its Newmark step (the suspended masses) and the
wheels' inertia on the deck, whose force is linear over the step while the highest mode
oscillates (measured in ``docs/benchmarks.md``). The end state of mode ``i`` is affine in its
end force ``f_i``; the contact forces at the end of the step are affine in ``f`` through the wheel
kinematics and the condensed vehicle, so each step solves one M x M linear system for ``f``
(permanent contact is linear). The maxima of ``|w|`` and ``|w''|`` are read also inside the steps,
on the exact solution: each step is cut into read-out sub-intervals with ``omega_M h_sub <= 0.7``
(``omega_M`` the highest mode), sampled there, and every cubic Hermite extremum of the values and
their derivatives (velocity, jerk) within 1 % of the largest value so far is located by Newton
iterations on the exact solution. The contact-force ratios are read at the grid points and at the
extremum of the parabola through each axle's last three samples; the car-body accelerations on the
grid. ``_simulate``/``_sweep_rows`` with ``exact=False`` keep the previous bridge step below (a
bridge with a damping ratio of 1 or more always uses it).

**Vehicle: Newmark** average acceleration (trapezoidal rule; unconditionally stable, second
order, no numerical damping), acceleration form. The vehicle matrices are constant, so for every
independent component of the vehicle (a power car, an articulated ensemble, a SIM axle...)
the Newmark matrix ``M_tt + h/2 C_tt + h^2/4 K_tt`` is inverted once per step size and the
internal DOFs are condensed onto the wheels (Schur complement): a step costs a few
small matrix-vector products per component whose wheels can be on the bridge and one M x M
solve. Components not yet on the bridge are at rest (exactly, on smooth rails) and are
skipped; in sweeps, components that have left no longer act on the bridge and are skipped too.

**Newmark bridge step** (``exact=False``): the bridge modes on the same trapezoidal rule with
**pre-warped frequencies**: in each step the
modal stiffness and damping use ``omega_i' = (2/h) tan(omega_i h / 2)`` instead of ``omega_i``, so
that the discrete free vibration of every bare bridge mode has exactly the frequency ``omega_i``
(the bilinear transform with frequency pre-warping, i.e. Tustin's method with prewarping;
e.g. Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., 1998, ch. 6).
Since ``omega' = omega (1 + (omega h)^2/12 + O(h^4))`` the scheme stays second order and
unconditionally stable; its step must follow the highest bridge mode (80 steps per period), so
its cost grows as M^2 for M sine modes.

Every instant an axle crosses a support (entries, exits and the interior supports of a
continuous deck) is a grid point (event-aligned steps): between consecutive events the
interval is split into equal steps no longer than the base step, so the kinks of ``A(t)`` at the
abutments (and the jumps of the shapes' third derivative over interior supports) fall on step
boundaries and the scheme keeps its second order. The Newmark formulas are those of
:mod:`trainbridge.solvers._newmark` (shared with the unilateral solver), the vehicle's
components and highest frequency those of :mod:`trainbridge.solvers.condensation`.

The base time step (:func:`default_time_step`) follows the first bridge mode (the highest one
for the Newmark bridge step), the vehicle's highest frequency and the axle passage time over the
shortest span; ``options.time_step`` overrides it (absurdly large
or small steps raise ``InputError("analysis.time_step", ...)``).

Outputs: displacement and acceleration at ``x_out``, every axle's contact force; maxima from
``t = 0`` until two first-mode periods after the last axle leaves. Trains with car
bodies (``vehicle.carbody_cg``, DIM) also give ``max_carbody_acceleration``: the largest
``|z''|`` at the centre of gravity of any car body over the same window [m/s^2]. Unilateral contact
(``options.contact == "unilateral"``) is delegated to :mod:`trainbridge.solvers.unilateral`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .condensation import components, max_internal_frequency
from .shapes import check_structure, output_matrix, output_positions, tabulate, twist_rows
from .window import end_time, support_positions

STEPS_PER_PERIOD = 80
"""Base time steps per period of the highest frequency the step follows: the first bridge mode
(every bridge mode for the Newmark bridge step) and the vehicle with its wheels held fixed.
Chosen so that halving the default step changes the maximum bridge acceleration by well under
0.2 % and F/P by well under 0.002 (tests/test_coupled.py)."""

STEPS_PER_CROSSING = 60
"""Minimum number of base steps while one axle crosses the span (``L / V``)."""

PHASE_TOLERANCE = 0.1
"""Largest accumulated phase error [rad] of the first mode over the analysis window, estimated as
for the plain trapezoidal rule, which lags a free oscillation by about ``(omega h)^2 / 12`` rad per
radian (its period elongation; Hughes, *The Finite Element Method*, 2000, ch. 9):
``2 pi N (omega_1 h)^2 / 12`` over ``N`` first-mode cycles. The bridge frequencies are pre-warped
(see the module docstring), which removes that lag for the bare bridge modes; what remains comes
from the train's mass on the bridge, a fraction of it, so this loose bound only matters for very
long analysis windows."""

HIGHEST_MODE_PHASE = 1.0
"""With the exact modal step: largest ``omega_M h`` [rad] of the highest bridge mode (about 6 steps
per period). The modal forces are linear over a step while the wheels' inertia on the deck
carries every mode's oscillation: measured on the Fig. 1 deck with 6 modes (``omega_6 h = 2.8`` at
the first-mode step) the max acceleration was within -0.30..+0.50 % of the converged value,
-0.10..+0.17 % at ``omega_6 h = 1.4`` (docs/benchmarks.md). 3 sine modes of a deck stay below
1 rad at the first-mode step, so this bound costs nothing there."""

MIN_STEPS_PER_PERIOD = 8
"""A user time step with fewer steps than this per highest period (or per span crossing) is rejected."""

MAX_STEPS = 50_000_000
"""A passage needing more steps than this is rejected (time step too small)."""


# -- vehicle data for the kernels ---------------------------------------------------

def _pack(vehicle):
    """Padded per-component arrays for the numba kernels (cached on the vehicle)."""
    cached = getattr(vehicle, "_coupled_pack", None)
    if cached is not None:
        return cached
    comps = components(vehicle)
    nc = len(comps)
    ntm = max(1, max(len(t) for t, _ in comps))
    nwm = max(len(w) for _, w in comps)
    nt = vehicle.n_internal
    M, C, K = vehicle.mass, vehicle.damping_matrix, vehicle.stiffness
    comp_nt = np.zeros(nc, dtype=np.int64)
    comp_nw = np.zeros(nc, dtype=np.int64)
    comp_w = np.zeros((nc, nwm), dtype=np.int64)
    arrs = {key: np.zeros((nc, ntm, ntm)) for key in ("Mtt", "Ctt", "Ktt")}
    arrs.update({key: np.zeros((nc, ntm, nwm)) for key in ("Ctw", "Ktw")})
    arrs.update({key: np.zeros((nc, nwm, nwm)) for key in ("Mww", "Cww", "Kww")})
    for c, (ti, wi) in enumerate(comps):
        ti_a = np.array(ti, dtype=np.int64)
        wi_a = np.array(wi, dtype=np.int64)
        comp_nt[c] = len(ti)
        comp_nw[c] = len(wi)
        comp_w[c, : len(wi)] = wi_a
        g = wi_a + nt
        for key, A in (("Mtt", M), ("Ctt", C), ("Ktt", K)):
            arrs[key][c, : len(ti), : len(ti)] = A[np.ix_(ti_a, ti_a)]
        for key, A in (("Ctw", C), ("Ktw", K)):
            arrs[key][c, : len(ti), : len(wi)] = A[np.ix_(ti_a, g)]
        for key, A in (("Mww", M), ("Cww", C), ("Kww", K)):
            arrs[key][c, : len(wi), : len(wi)] = A[np.ix_(g, g)]
    # nonzero pattern of (C_tt, K_tt) per component, for the sparse products of every step
    nz = [np.argwhere((arrs["Ctt"][c] != 0.0) | (arrs["Ktt"][c] != 0.0)) for c in range(nc)]
    nzm = max(1, max(len(z) for z in nz))
    nz_n = np.array([len(z) for z in nz], dtype=np.int64)
    nz_i = np.zeros((nc, nzm), dtype=np.int64)
    nz_l = np.zeros((nc, nzm), dtype=np.int64)
    nz_c = np.zeros((nc, nzm))
    nz_k = np.zeros((nc, nzm))
    for c, z in enumerate(nz):
        if len(z):
            nz_i[c, : len(z)] = z[:, 0]
            nz_l[c, : len(z)] = z[:, 1]
            nz_c[c, : len(z)] = arrs["Ctt"][c][z[:, 0], z[:, 1]]
            nz_k[c, : len(z)] = arrs["Ktt"][c][z[:, 0], z[:, 1]]
    # car bodies per component: centre-of-gravity rows on the component's internal DOFs
    cgs = [[] for _ in range(nc)]
    for row in vehicle.carbody_cg:
        used = np.flatnonzero(row)
        for c, (ti, _) in enumerate(comps):
            if used.size and np.all(np.isin(used, ti)):
                cgs[c].append(row[np.array(ti, dtype=np.int64)])
                break
        else:  # pragma: no cover - a car body always belongs to one component
            raise InputError("vehicle.carbody_cg", "a car body spans several independent parts of the train")
    cg_n = np.array([len(r) for r in cgs], dtype=np.int64)
    cg = np.zeros((nc, max(1, int(cg_n.max(initial=0))), ntm))
    for c, rows in enumerate(cgs):
        for b, row in enumerate(rows):
            cg[c, b, : row.size] = row
    pack = (comp_nt, comp_nw, comp_w, arrs["Mtt"], arrs["Ctt"], arrs["Ktt"], arrs["Ctw"],
            arrs["Ktw"], arrs["Mww"], arrs["Cww"], arrs["Kww"], nz_n, nz_i, nz_l, nz_c, nz_k, cg_n, cg,
            *_patterns(arrs, cg, comp_nt, comp_nw))
    object.__setattr__(vehicle, "_coupled_pack", pack)
    return pack


def _index_lists(mask, out):
    """Row ``r`` of the boolean ``mask`` (..., n) as an index list: ``out[r, 0]`` the count, then
    the indices where ``mask`` is True, ascending."""
    for r in np.ndindex(mask.shape[:-1]):
        idx = np.flatnonzero(mask[r])
        out[r][0] = idx.size
        out[r][1: idx.size + 1] = idx


def _patterns(arrs, cg, comp_nt, comp_nw):
    """The nonzero patterns of the kernel's sparse products (``_coupled_kernels``), index lists
    (count first): the structural pattern of each component's Cholesky factor ``L`` of
    ``M_tt + h/2 C_tt + h^2/4 K_tt`` (any h), ``lpat[c, 0, i]`` the columns ``k < i`` of row ``i``,
    ``lpat[c, 1, i]`` the rows ``k > i`` of column ``i``; ``cgp[c, b]`` the DOFs of car body ``b``;
    ``twp[c, j]`` the DOFs with ``C_tw`` or ``K_tw`` nonzero at wheel ``j``. Outside them the
    products' terms are exact zeros (symbolic factorisation: the fill of the elimination)."""
    nc, ntm = arrs["Mtt"].shape[:2]
    nwm = arrs["Ctw"].shape[2]
    lpat = np.zeros((nc, 2, ntm, ntm + 1), dtype=np.int64)
    cgp = np.zeros((nc, cg.shape[1], ntm + 1), dtype=np.int64)
    twp = np.zeros((nc, nwm, ntm + 1), dtype=np.int64)
    for c in range(nc):
        nt, nw = int(comp_nt[c]), int(comp_nw[c])
        P = (arrs["Mtt"][c, :nt, :nt] != 0) | (arrs["Ctt"][c, :nt, :nt] != 0) | (arrs["Ktt"][c, :nt, :nt] != 0)
        P = np.tril(P | P.T)
        for k in range(nt):  # eliminating k fills every pair of the rows below it in column k
            rows = k + 1 + np.flatnonzero(P[k + 1:, k])
            P[np.ix_(rows, rows)] = True
        P = np.tril(P, -1)
        _index_lists(P, lpat[c, 0, :nt])
        _index_lists(P.T, lpat[c, 1, :nt])
        _index_lists(cg[c, :, :nt] != 0, cgp[c])
        tw = (arrs["Ctw"][c, :nt, :nw] != 0) | (arrs["Ktw"][c, :nt, :nw] != 0)
        _index_lists(tw.T, twp[c, :nw])
    return lpat, cgp, twp


def vehicle_max_frequency(vehicle) -> float:
    """Highest natural frequency [Hz] of the vehicle with its wheels held fixed (0 if it has no internal DOF)."""
    return max_internal_frequency(vehicle)


def exact_modes(bridge) -> bool:
    """Whether the bridge modes are stepped exactly (every damping ratio below 1; else Newmark)."""
    return bool(np.all(np.asarray(bridge.dampings, dtype=float) < 1.0))


def _highest_frequency(bridge, vehicle, exact=None) -> float:
    """Highest frequency [Hz] the step must resolve: the vehicle's, and the highest bridge mode
    for the Newmark bridge step or only the first one for the exact modal step."""
    if exact is None:
        exact = exact_modes(bridge)
    f_bridge = float(bridge.first_frequency) if exact else float(bridge.frequencies.max())
    return max(f_bridge, vehicle_max_frequency(vehicle))


def default_time_step(bridge, vehicle, speed: float, exact=None) -> float:
    """Default base time step [s] of the coupled integration.

    ``h = min(1 / (STEPS_PER_PERIOD f_max), L / (STEPS_PER_CROSSING V), h_phase)`` with
    ``f_max`` [Hz] the larger of the first bridge frequency (with ``exact=False``, the Newmark
    bridge step: the highest bridge mode, ``M^2 n0`` for sine modes) and the highest frequency
    of the vehicle with its wheels held fixed (generalized eigenvalues of ``K_tt, M_tt``);
    ``L`` [m] the shortest span and ``V`` [m/s] the speed; with the exact modal step also
    ``h <= HIGHEST_MODE_PHASE / omega_M`` (the highest mode); ``h_phase`` keeps the
    accumulated phase error of the first mode over the ``N = t_end n0`` cycles of the analysis
    window below :data:`PHASE_TOLERANCE`: ``2 pi N (omega_1 h)^2 / 12 <= PHASE_TOLERANCE``.
    Steps between axle events are shortened so that each event falls on a step boundary (see
    the module docstring). ``exact``: the bridge step (default :func:`exact_modes`).
    """
    speed = float(speed)
    if not speed > 0.0 or not math.isfinite(speed):
        raise InputError("speeds", f"speed must be positive and finite, got {speed!r} m/s")
    f_max = _highest_frequency(bridge, vehicle, exact)
    omega1 = 2.0 * math.pi * bridge.first_frequency
    cycles = _t_end(bridge, vehicle, speed) * bridge.first_frequency
    h_phase = math.sqrt(12.0 * PHASE_TOLERANCE / (2.0 * math.pi * cycles)) / omega1
    h = min(1.0 / (STEPS_PER_PERIOD * f_max), _shortest_span(bridge) / (STEPS_PER_CROSSING * speed), h_phase)
    if exact if exact is not None else exact_modes(bridge):
        h = min(h, HIGHEST_MODE_PHASE / float(np.max(bridge.omegas)))
    return h


def _shortest_span(bridge) -> float:
    """Shortest distance between consecutive supports [m] (the span of a simply supported deck)."""
    return float(np.diff(support_positions(bridge)).min())


def _time_step(bridge, vehicle, speed, options, exact=None) -> float:
    h_def = default_time_step(bridge, vehicle, speed, exact)
    if options.time_step is None:
        return h_def
    h = float(options.time_step)
    f_max = _highest_frequency(bridge, vehicle, exact)
    if h > 1.0 / (MIN_STEPS_PER_PERIOD * f_max):
        raise InputError(
            "analysis.time_step",
            f"{h:g} s is too large: fewer than {MIN_STEPS_PER_PERIOD} steps per period of the highest "
            f"natural frequency of the model ({f_max:.4g} Hz); the default would be {h_def:.3g} s",
        )
    if h > _shortest_span(bridge) / (MIN_STEPS_PER_PERIOD * speed):
        raise InputError(
            "analysis.time_step",
            f"{h:g} s is too large: fewer than {MIN_STEPS_PER_PERIOD} steps while an axle crosses the "
            f"span at {speed * 3.6:.6g} km/h; the default would be {h_def:.3g} s",
        )
    return h


def _t_end(bridge, vehicle, speed) -> float:
    return end_time(bridge, vehicle.positions, speed)


def _check_steps(bridge, vehicle, speed, h):
    n = _t_end(bridge, vehicle, speed) / h + 2 * vehicle.n_axles
    if n > MAX_STEPS:
        raise InputError(
            "analysis.time_step",
            f"{h:g} s would need {n:.3g} steps at {speed * 3.6:.6g} km/h (limit {MAX_STEPS:g}); use a larger step",
        )


def _check_vehicle(vehicle):
    from ..trains.vehicle import Vehicle

    if not isinstance(vehicle, Vehicle):
        raise InputError("train.model", f"the coupled solver needs a Vehicle, got {type(vehicle).__name__}")
    nt = vehicle.n_internal
    if np.any(np.abs(vehicle.mass[:nt, nt:]) > 0.0):
        raise InputError("vehicle.mass", "wheelsets must not be coupled by inertia to internal DOFs (M_wt = 0)")


def _options(options):
    from ..options import AnalysisOptions

    return AnalysisOptions() if options is None else options


def _bridge_arrays(bridge, options):
    """``(omegas, dampings, modal_masses, out_mat, twist_mat, x_out, shape kernel args)`` of any structure.

    ``out_mat`` (n_out, M): the output functionals (:func:`~trainbridge.solvers.shapes.output_matrix`);
    ``twist_mat``: the deck twist rows (none without torsion); ``x_out`` [m] the first output point.
    """
    check_structure(bridge)
    x_out = float(output_positions(options)[0]) * float(bridge.length)
    return (np.ascontiguousarray(bridge.omegas, dtype=float), np.ascontiguousarray(bridge.dampings, dtype=float),
            np.ascontiguousarray(bridge.modal_masses, dtype=float), output_matrix(bridge, options),
            twist_rows(bridge), x_out, tabulate(bridge).kernel_args)


def output_extras(summary, positions, n_twist) -> dict:
    """Optional row fields from a summary: positions of the maxima (several output points), twist."""
    extra = {}
    if n_twist:
        extra["max_twist"] = float(summary[9])
    if len(positions) > 1:
        extra["max_displacement_position"] = float(positions[int(summary[7])])
        extra["max_acceleration_position"] = float(positions[int(summary[8])])
    return extra


def _track_arrays(track, times, speed, positions):
    x = speed * times[:, None] - positions[None, :]
    flat = x.ravel()
    r0 = np.ascontiguousarray(np.asarray(track.elevation(flat), dtype=float).reshape(x.shape))
    r1 = np.ascontiguousarray(np.asarray(track.slope(flat), dtype=float).reshape(x.shape))
    r2 = np.ascontiguousarray(np.asarray(track.curvature(flat), dtype=float).reshape(x.shape))
    for a in (r0, r1, r2):
        if not np.all(np.isfinite(a)):
            raise InputError("track.profile", "the rail profile gives non-finite values")
    return r0, r1, r2


# -- public API ---------------------------------------------------------------------

def simulate(bridge, vehicle, speed: float, options=None):
    """One passage of ``vehicle`` over ``bridge`` at ``speed`` [m/s]:
    a :class:`~trainbridge.passage_result.PassageResult`.

    The result holds time [s], displacement [m] and acceleration [m/s^2] at the output point
    (``options.position`` of the span) and ``contact_forces`` [N], shape ``(nt, n_axles)``, of every
    axle at every time (``F = P`` before an axle's vehicle reaches the bridge). Its ``extra``
    holds ``min_contact_force_ratio_filtered`` (= the raw minimum, permanent contact) and
    ``lift_off_duration`` (0.0), so that ``row()`` has the full contract.
    """
    return _simulate(bridge, vehicle, speed, options)


def _simulate(bridge, vehicle, speed, options, exact=None, states=None):
    """One passage; ``exact=False`` forces the Newmark bridge step (default: :func:`exact_modes`).
    ``states``: an optional ``(nt, 2 M + 2 n_c n_m)`` buffer (``n_c`` vehicle components of at
    most ``n_m`` DOFs, :func:`_pack`) that the kernel fills with the modal coordinates, their
    rates and each component's DOFs and rates at every time; a smaller buffer is left as it is."""
    from ..passage_result import PassageResult
    from . import _coupled_kernels as K

    options = _options(options)
    if options.contact == "unilateral":
        from . import unilateral

        return unilateral.simulate(bridge, vehicle, speed, options)
    _check_vehicle(vehicle)
    speed = float(speed)
    exact = exact_modes(bridge) if exact is None else bool(exact)
    h0 = _time_step(bridge, vehicle, speed, options, exact)
    _check_steps(bridge, vehicle, speed, h0)
    t_end = _t_end(bridge, vehicle, speed)
    d = np.ascontiguousarray(vehicle.positions, dtype=float)
    P = np.ascontiguousarray(vehicle.loads, dtype=float)
    starts, steps, counts = K.time_grid(d, support_positions(bridge), speed, t_end, h0)
    times = K.grid_times(starts, steps, counts)
    nt = times.size
    has_track = options.track is not None
    if has_track:
        r0, r1, r2 = _track_arrays(options.track, times, speed, d)
    else:
        r0 = r1 = r2 = np.zeros((1, 1))
    omega, zeta, mb, out_mat, twist_mat, x_out, shape_args = _bridge_arrays(bridge, options)
    t_out = np.zeros(nt)
    w_out = np.zeros(nt)
    a_out = np.zeros(nt)
    f_out = np.zeros((nt, vehicle.n_axles))
    summary = np.zeros(K.SUMMARY)
    pack = _pack(vehicle)
    if states is None:
        states = np.zeros((1, 1))
    K.passage((starts, steps, counts), speed, float(bridge.length), (omega, zeta, mb), (out_mat, twist_mat),
              shape_args, (d, P), pack, (options.kinematics == "exact", exact, has_track, True, True), (r0, r1, r2),
              (t_out, w_out, a_out, f_out), summary, states, _workspace(K, omega, steps, pack, P))
    result = PassageResult(
        train=vehicle.name,
        model=vehicle.model,
        speed=speed,
        position_m=x_out,
        time=t_out,
        displacement=w_out,
        acceleration=a_out,
        axle_loads=P.copy(),
        axle_positions=d.copy(),
        span=float(bridge.length),
        contact_forces=f_out,
    )
    min_fp = result.min_contact_force_ratio
    if exact:
        # the contact-force ratios are also read between the grid points (as in the sweep rows)
        min_fp = float(summary[2])
        result.extra.update({"min_contact_force_ratio": min_fp, "max_contact_force_ratio": float(summary[3]),
                             "min_contact_force_axle": int(summary[4])})
    result.extra.update({"min_contact_force_ratio_filtered": min_fp, "lift_off_duration": 0.0})
    if _has_carbodies(vehicle):
        result.extra["max_carbody_acceleration"] = float(summary[6])
    positions = output_positions(options)
    if positions.size > 1 or exact:
        # the histories are at the first point and on the grid; the maxima over all points and, with
        # the exact modal step, also inside the steps
        result.extra.update({"max_displacement": float(summary[0]), "max_acceleration": float(summary[1])})
    result.extra.update(output_extras(summary, positions, twist_mat.shape[0]))
    return result


def _has_carbodies(vehicle) -> bool:
    """Rows carry ``max_carbody_acceleration`` for DIM trains: the SIM has no car bodies."""
    return vehicle.model == "dim" and vehicle.carbody_cg.shape[0] > 0


def _workspace(K, omega, steps, pack, loads):
    """The passage kernel's work arrays for this vehicle (component counts and sizes from ``pack``)."""
    comp_nt, Mtt, Mww = pack[0], pack[3], pack[8]
    return K.workspace(omega, steps, comp_nt.size, Mtt.shape[1], Mww.shape[1], loads)


def _row(vehicle, speed, summ, positions, n_twist):
    from ..rows import make_row

    extra = {"max_carbody_acceleration": summ[6]} if _has_carbodies(vehicle) else {}
    extra.update(output_extras(summ, positions, n_twist))
    return make_row(vehicle.name, speed, *summ[:4], int(summ[4]), **extra)


def sweep_rows(bridge, vehicle, speeds, options=None, progress=None) -> list[dict]:
    """Result rows (contract) of ``vehicle`` at every speed of ``speeds`` [m/s].

    No histories are stored; speeds run in parallel (threads, one passage each) on smooth rails. Row
    fields: ``train, speed_kmh, max_displacement, max_acceleration, min_contact_force_ratio,
    max_contact_force_ratio, min_contact_force_axle, min_contact_force_ratio_filtered`` (= the raw
    minimum for permanent contact) and ``lift_off_duration`` (0.0). ``progress(done, total)`` is
    called as passages finish if given.
    """
    return _sweep_rows(bridge, vehicle, speeds, options, progress)


def _sweep_rows(bridge, vehicle, speeds, options=None, progress=None, exact=None) -> list[dict]:
    """:func:`sweep_rows`; ``exact=False`` forces the Newmark bridge step (default: :func:`exact_modes`)."""
    from . import _coupled_kernels as K

    options = _options(options)
    if options.contact == "unilateral":
        from . import unilateral

        return unilateral.sweep_rows(bridge, vehicle, speeds, options, progress)
    _check_vehicle(vehicle)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.ndim != 1 or speeds.size == 0:
        raise InputError("speeds", "no speed given")
    if not np.all(np.isfinite(speeds)) or np.any(speeds <= 0.0):
        raise InputError("speeds", "speeds must be positive and finite")
    exact = exact_modes(bridge) if exact is None else bool(exact)
    h0s = np.array([_time_step(bridge, vehicle, v, options, exact) for v in speeds])
    for v, h in zip(speeds, h0s):
        _check_steps(bridge, vehicle, v, h)
    t_ends = np.array([_t_end(bridge, vehicle, v) for v in speeds])
    d = np.ascontiguousarray(vehicle.positions, dtype=float)
    P = np.ascontiguousarray(vehicle.loads, dtype=float)
    omega, zeta, mb, out_mat, twist_mat, _, shape_args = _bridge_arrays(bridge, options)
    positions = output_positions(options)
    n_tw = twist_mat.shape[0]
    supports = support_positions(bridge)
    pack = _pack(vehicle)
    total = speeds.size
    if options.track is not None:
        # irregular rails: the profile is sampled in Python, one passage at a time
        rows = []
        for i, v in enumerate(speeds):
            rows.append(_simulate(bridge, vehicle, v, options, exact).row())
            if progress is not None:
                progress(i + 1, total)
        return rows
    out = np.zeros((total, K.SUMMARY))
    length = float(bridge.length)
    kin_exact = options.kinematics == "exact"
    keep_all = _has_carbodies(vehicle)
    dummy1, dummy2 = np.zeros(1), np.zeros((1, 1))

    def one(i):
        # the passage of simulate() (same compiled overload: no histories, smooth rails)
        v = float(speeds[i])
        starts, steps, counts = K.time_grid(d, supports, v, float(t_ends[i]), float(h0s[i]))
        K.passage((starts, steps, counts), v, length, (omega, zeta, mb), (out_mat, twist_mat), shape_args, (d, P),
                  pack, (kin_exact, exact, False, keep_all, False), (dummy2, dummy2, dummy2),
                  (dummy1, dummy1, dummy1, dummy2), out[i], dummy2, _workspace(K, omega, steps, pack, P))

    # the passage kernel releases the GIL: one passage per speed on numba's threads, not a
    # parallel (prange) twin of it, which compiled the whole passage a second time
    from ._compile import in_threads

    in_threads(one, total, progress=progress)
    return [_row(vehicle, v, out[i], positions, n_tw) for i, v in enumerate(speeds)]
