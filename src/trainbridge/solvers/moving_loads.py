"""Travelling loads (TLM): exact modal response of any structure to constant moving axle loads.

Model (Frýba, *Vibration of solids and structures under moving
loads*, 1972, ch. 1; Yang, Yau & Hsu, Eng. Struct. 19 (1997) 936-944)
--------------------------------------------------------------------
Constant axle loads ``P_k`` move at speed ``V`` along the track; axle ``k``
is at ``x_k = V t - d_k`` and acts on the structure while
``0 <= x_k <= length``. Mode ``i`` (shape ``phi_i``, generalized mass
``M_i``, ``omega_i``, ``zeta_i``, read through the structure protocol) obeys

    q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i = f_i(t) = sum_k P_k phi_i(x_k) / M_i

Deflection ``w(x, t) = sum_i phi_i(x) q_i(t)``, acceleration
``w'' = sum_i phi_i(x) q_i''``. Conventions: SI units; loads and deflections
positive downward; ``t = 0`` when axle 1 enters; modal arrays ordered by
mode, shape ``(..., M)``; positions in metres carry ``_m`` in their names.

Sine modes (``structure.sine_span = L``, ``phi_i = sin(i pi x / L)``): each
axle's force is a sine pulse of the driving frequency ``Omega_i = i pi V / L``
and the response has a closed form (particular harmonic part + damped free
vibration), evaluated directly by :func:`modal_history` (histories, oracle)
and, in :func:`sweep_maxima`, by its exact discrete state transition from
sample to sample (the exit of an axle jumps the forcing's quadrature by
``(-1)^i``).

Any other shapes (``sine_span`` None): :func:`sweep_maxima` and
:func:`simulate` advance each mode exactly under the quintic Hermite
interpolant in time of its forcing, built from the exact ``f_i``, ``f_i'``
and ``f_i''`` at the ends of every step; steps are split wherever an axle
crosses a support (where shapes may have kinks). The interpolation error is at
most ``h^6/46080 max|d6 f_i/dt6| <= (k V h)^6/46080`` of the forcing, ``k`` the
largest shape wavenumber ``sqrt(max|phi''|/max|phi|)`` (:class:`ShapeTable`);
``h`` is chosen so that this bound is :data:`FORCING_TOLERANCE`. Measured on
sines through this path: maxima within 5e-6 of the closed form (tests).
Shapes are read from a table of values, slopes and curvatures per
support-to-support segment, interpolated by quintic Hermite polynomials.

Maxima (both paths): exact samples on a grid that follows the low modes and
at every event, and per interval a rigorous bound of each output (cubic Hermite
basis bound of the samples plus its interpolation error, plus the amplitudes of
the modes left off the grid). The intervals whose bound can reach the maxima
are then sampled at ``samples_per_period`` (default 6) per period of the
fastest component, highest bound first, and the interior extrema proposed by
the Hermite interpolant of exact values and derivatives (velocity, jerk) are
located on the exact solution by Newton iterations on its exact derivative
(the state at any instant of a step is known). Every value taken is a value of
the exact solution, so the maxima are never above the exact ones and below
them only by a missed extremum; docs/benchmarks.md has the errors measured
over whole HSLM-A envelopes. Modes whose shape vanishes at the output point
(even modes at midspan) are left out: they add nothing there.

Outputs (:func:`sweep_outputs`): an output matrix ``R`` (points x modes) gives the deflection
``R q`` and acceleration ``R q''`` at several points of the output line (``[output] positions``,
``[output] eccentricity``: ``w + y theta`` on the line ``y``); twist rows ``T`` give the deck twist
``s (theta(x + 1.5) - theta(x - 1.5))`` on the grid of
:func:`~trainbridge.structures.torsion.twist_grid`, located in time like a deflection. A deck
with torsion is loaded through its :class:`~trainbridge.structures.torsion.DeckLine` on the
train's track: shapes ``phi_i + e theta_j``, so each axle applies its force and its torque.
A simply supported torsional deck keeps the closed form (``sine_modes``: per-mode numbers and
amplitudes ``e``).

Cost: the fine sampling is needed only in the intervals whose bound reaches the maxima, so a
passage costs about the grid of the low modes times ``M`` plus those intervals (the sine path:
3 modes 1.45x one mode, 25 modes 43x; on the general path each mode's forcing keeps its own
step, from its own wavenumber: the high modes run in sub-intervals of it inside the low modes'
grid). The cost estimate counts the fine grid, on the safe side. Sweeps run
on one thread below :data:`PARALLEL_WORK` mode-steps per thread, where threads were measured not
to pay.

Undamped resonance of a sine mode (``zeta = 0`` and ``Omega = omega``,
``V = 2 i n0 L``) makes the harmonic particular solution singular; there the
mode's frequency is detuned to a relative 1e-8 from ``Omega`` (a response
error of order 1e-8 omega t, and rounding of order 1e-16/1e-8, both far
below any sampling error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..rows import make_row
from .window import end_time

SAMPLES_PER_PERIOD = 6
"""Default samples per period of the fastest response component in sweeps."""

HISTORY_SAMPLES_PER_PERIOD = 40
"""Default samples per period of the fastest component for time histories."""

FORCING_TOLERANCE = 1e-7
"""Any shapes: bound ``(k V h)^6 / 46080`` on the quintic Hermite forcing error, relative to the forcing."""

TABLE_RESOLUTION = 0.05
"""Any shapes: ``k dx`` of the shape table (quintic Hermite error ``(k dx)^6/46080 = 3e-13`` of the
shape; measured on a two-span deck: 3e-13 of the values, 2e-11 of the slopes, 3e-9 of the
curvatures)."""

PARALLEL_WORK = 1.0e6
"""Mode-steps of work per thread below which a sweep runs on one thread (measured, see docs/benchmarks.md)."""

_DETUNE = 1e-8


# ---------------------------------------------------------------------------
# helpers shared by both evaluations
# ---------------------------------------------------------------------------
def analysis_duration(structure, train, speed: float) -> float:
    """End of the analysis window ``t_end = (d_N + length)/V + 2/n0`` [s].

    ``d_N`` [m] is the last axle's distance behind the first, ``length`` the
    structure's extent along the track, ``n0`` its first frequency [Hz].
    """
    return end_time(structure, train.positions, speed)


def highest_frequency(structure, speed: float) -> float:
    """Fastest component of the TLM response [Hz].

    Free vibration of the highest mode rings at ``n_M``; the forced part of
    mode ``i`` at ``k_i V / (2 pi)`` with ``k_i`` the shape's wavenumber
    (``i pi / L`` for sine modes).
    """
    if structure.sine_span is not None:
        forced = structure.modes * speed / (2.0 * structure.sine_span)
    else:
        forced = shape_table(structure).wavenumber * speed / (2.0 * math.pi)
    return max(float(np.max(structure.frequencies)), forced)


def default_time_step(
    structure, speed: float, samples_per_period: int = HISTORY_SAMPLES_PER_PERIOD
) -> float:
    """Sampling step of a TLM history [s]: ``1 / (samples_per_period * highest_frequency)``."""
    return 1.0 / (samples_per_period * highest_frequency(structure, speed))


def _check_speed(speed) -> float:
    s = float(speed)
    if not math.isfinite(s) or s <= 0.0:
        raise InputError("speeds", f"speeds must be positive and finite, got {speed!r}")
    return s


def _modal_constants(bridge, speed):
    """Per-mode ``omega``, ``zeta``, driving ``Omega`` (detuned at undamped resonance)."""
    w = bridge.omegas.astype(float).copy()
    z = bridge.dampings.astype(float)
    W = np.arange(1, bridge.modes + 1) * math.pi * speed / bridge.sine_span
    den = (w**2 - W**2) ** 2 + (2 * z * w * W) ** 2
    bad = den < (2 * _DETUNE * w**2) ** 2
    w[bad] = W[bad] * np.where(w[bad] >= W[bad], 1.0 + _DETUNE, 1.0 - _DETUNE)
    return w, z, W.astype(float)


@dataclass(frozen=True)
class ShapeTable:
    """Mode shapes of any structure tabulated for the kernels (values and slopes per node).

    Segments run between consecutive supports (where shapes may have kinks);
    each is cut into ``seg_n`` equal cells of ``seg_dx`` [m]; node ``seg_off[s]
    + c`` of ``tab_phi``/``tab_dphi``/``tab_ddphi`` holds ``phi_i / M_i`` [1/kg],
    ``phi_i' / M_i`` [1/(kg m)] and ``phi_i'' / M_i`` [1/(kg m^2)]. ``wavenumber`` [1/m] is the largest
    ``sqrt(max|phi_i''| / max|phi_i|)``; ``step_length`` [m] the distance a
    train may travel in one step for the forcing bound :data:`FORCING_TOLERANCE`,
    ``mode_steps`` [m] the same per mode from its own wavenumber.
    """

    seg_a: np.ndarray
    seg_b: np.ndarray
    seg_dx: np.ndarray
    seg_n: np.ndarray
    seg_off: np.ndarray
    tab_phi: np.ndarray
    tab_dphi: np.ndarray
    tab_ddphi: np.ndarray
    wavenumber: float
    step_length: float
    mode_steps: np.ndarray

    def arrays(self) -> tuple:
        """The arrays in the order the kernels take them."""
        return (self.seg_a, self.seg_b, self.seg_dx, self.seg_n, self.seg_off, self.tab_phi,
                self.tab_dphi, self.tab_ddphi)


def _inside(a: float, b: float, n: int) -> np.ndarray:
    """``n + 1`` equally spaced points on ``[a, b]``, the end points moved inward by ``1e-10 (b - a)``
    so that shapes with a kink or jump at a support are read on this segment's side."""
    x = np.linspace(a, b, n + 1)
    x[0] += 1e-10 * (b - a)
    x[-1] -= 1e-10 * (b - a)
    return x


def shape_table(structure, keep=None) -> ShapeTable:
    """Tabulate the shapes of ``structure`` (the modes selected by the mask ``keep``)."""
    L = float(structure.length)
    sup = np.asarray(structure.support_positions, dtype=float)
    sup = np.unique(np.concatenate([[0.0, L], sup[(sup > 0.0) & (sup < L)]]))
    M = structure.modes
    keep = np.ones(M, bool) if keep is None else np.asarray(keep, bool)
    masses = np.asarray(structure.modal_masses, dtype=float)[keep]
    n_pre = max(200, 40 * M)
    peak = np.zeros(keep.sum())
    curv = np.zeros(keep.sum())
    for a, b in zip(sup[:-1], sup[1:]):
        x = _inside(a, b, n_pre)
        peak = np.maximum(peak, np.abs(structure.shapes(x)[:, keep]).max(axis=0))
        curv = np.maximum(curv, np.abs(structure.shape_curvatures(x)[:, keep]).max(axis=0))
    k_modes = np.maximum(np.sqrt(curv / np.maximum(peak, 1e-300)), math.pi / L)
    k = float(k_modes.max())
    seg_n = np.array([max(16, int(math.ceil((b - a) * k / TABLE_RESOLUTION)))
                      for a, b in zip(sup[:-1], sup[1:])], dtype=np.int64)
    seg_off = np.concatenate([[0], np.cumsum(seg_n + 1)[:-1]]).astype(np.int64)
    phis, slopes, curvatures = [], [], []
    for a, b, n in zip(sup[:-1], sup[1:], seg_n):
        x = _inside(a, b, int(n))
        # read at x, carried back to the node by Taylor (the end nodes lie 1e-10 of the segment
        # inside it: read as they were, the offset shows in the curvature divided by dx^2)
        d = (np.linspace(a, b, int(n) + 1) - x)[:, None]
        phi, dphi, ddphi = (np.asarray(f(x), dtype=float)[:, keep] / masses for f in
                            (structure.shapes, structure.shape_slopes, structure.shape_curvatures))
        phis.append(phi + d * dphi + 0.5 * d * d * ddphi)
        slopes.append(dphi + d * ddphi)
        curvatures.append(ddphi)
    return ShapeTable(
        seg_a=np.ascontiguousarray(sup[:-1]),
        seg_b=np.ascontiguousarray(sup[1:]),
        seg_dx=np.ascontiguousarray((sup[1:] - sup[:-1]) / seg_n),
        seg_n=seg_n,
        seg_off=seg_off,
        tab_phi=np.ascontiguousarray(np.vstack(phis)),
        tab_dphi=np.ascontiguousarray(np.vstack(slopes)),
        tab_ddphi=np.ascontiguousarray(np.vstack(curvatures)),
        wavenumber=k,
        step_length=(46080.0 * FORCING_TOLERANCE) ** (1.0 / 6.0) / k,
        mode_steps=np.ascontiguousarray((46080.0 * FORCING_TOLERANCE) ** (1.0 / 6.0) / k_modes),
    )


def _particular(w, z, W):
    """Coefficients ``(alpha, beta)`` with ``q_p = alpha u + beta v`` for unit forcing."""
    den = (w**2 - W**2) ** 2 + (2 * z * w * W) ** 2
    return (w**2 - W**2) / den, -2 * z * w * W / den


def _free_transition(w, z, tau):
    """Entries ``(p11, p12, p21, p22)`` of the damped oscillator's ``exp(A tau)``."""
    wd = w * np.sqrt(1.0 - z**2)
    e = np.exp(-z * w * tau)
    c = np.cos(wd * tau)
    s = np.sin(wd * tau)
    p11 = e * (c + z * w / wd * s)
    p12 = e * s / wd
    p21 = -(w**2) * e * s / wd
    p22 = e * (c - z * w / wd * s)
    return p11, p12, p21, p22


# ---------------------------------------------------------------------------
# closed form on a time grid (numpy)
# ---------------------------------------------------------------------------
def modal_history(bridge, train, speed: float, times) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact modal response to travelling loads at the given times.

    Parameters
    ----------
    bridge : Bridge
    train : AxleTrain (or anything with ``positions`` [m] and ``loads`` [N])
    speed : float
        Train speed ``V`` [m/s].
    times : array_like, shape (nt,)
        Times [s], ``t = 0`` when axle 1 enters the bridge.

    Returns
    -------
    q, qdot, qddot : ndarray, shape (nt, M)
        Modal displacements [m], velocities [m/s] and accelerations [m/s^2].
    """
    if bridge.sine_span is None:
        raise ValueError("modal_history is the closed form of sine modes; this structure has other shapes")
    V = _check_speed(speed)
    t = np.asarray(times, dtype=float)
    w, z, W = _modal_constants(bridge, V)
    alpha, beta = _particular(w, z, W)
    c = 1.0 / np.asarray(bridge.modal_masses, dtype=float)
    T = bridge.sine_span / V
    q = np.zeros(t.shape + (bridge.modes,))
    qd = np.zeros_like(q)
    force = np.zeros_like(q)
    # state at the end of a unit pulse (tau = T), same for every axle
    p11, p12, p21, p22 = _free_transition(w, z, T)
    sT, cT = np.sin(W * T), np.cos(W * T)
    h0, hd0 = -beta, -alpha * W  # homogeneous part cancels the particular at tau = 0
    qT = alpha * sT + beta * cT + p11 * h0 + p12 * hd0
    qdT = alpha * W * cT - beta * W * sT + p21 * h0 + p22 * hd0
    for dk, pk in zip(np.asarray(train.positions, float), np.asarray(train.loads, float)):
        tau = t - dk / V
        during = (tau >= 0.0) & (tau <= T)
        after = tau > T
        if np.any(during):
            tt = tau[during][:, None]
            s, co = np.sin(W * tt), np.cos(W * tt)
            a11, a12, a21, a22 = _free_transition(w, z, tt)
            q[during] += c * pk * (alpha * s + beta * co + a11 * h0 + a12 * hd0)
            qd[during] += c * pk * (alpha * W * co - beta * W * s + a21 * h0 + a22 * hd0)
            force[during] += c * pk * s
        if np.any(after):
            tt = tau[after][:, None] - T
            a11, a12, a21, a22 = _free_transition(w, z, tt)
            q[after] += c * pk * (a11 * qT + a12 * qdT)
            qd[after] += c * pk * (a21 * qT + a22 * qdT)
    qdd = force - 2 * z * w * qd - w**2 * q
    return q, qd, qdd


def _general_history(structure, train, speed: float, n: int, position_m: float, row=None):
    """Deflection and acceleration at ``position_m`` (or of the output row ``row``, shape (M,)) on
    ``n + 1`` equal steps over ``[0, t_end]``, any shapes: the sweep's recurrence with ``sub``
    sub-steps per output step."""
    V = _check_speed(speed)
    t_end = analysis_duration(structure, train, V)
    phi = _output_shape(structure, position_m) if row is None else np.asarray(row, dtype=float)
    rows = np.ascontiguousarray(phi[None, :])
    table = shape_table(structure)
    k = _get_general_kernels()
    f_free = float(np.max(structure.frequencies))
    fine = k.general_steps(V, t_end, table.step_length, f_free, SAMPLES_PER_PERIOD)
    sub = max(1, -(-fine // n))
    rec = np.zeros((n + 1, 2))
    k.general_passage(
        V,
        np.ascontiguousarray(train.positions, dtype=float),
        np.ascontiguousarray(train.loads, dtype=float),
        np.ascontiguousarray(structure.omegas, dtype=float),
        np.ascontiguousarray(structure.dampings, dtype=float),
        rows,
        1,
        *table.arrays(),
        t_end,
        n * sub,
        sub,
        rec,
        np.zeros(5),
    )
    return rec[:, 0], rec[:, 1]


def response(structure, train, speed: float, times, position_m: float | None = None, row=None):
    """Deflection [m] and acceleration [m/s^2] at ``position_m`` [m] (default mid-length).

    ``row`` (shape (M,)), if given, is the output functional instead of the shapes at
    ``position_m`` (e.g. a point on another track line, ``line_shapes``).

    Sine modes: the closed form at any ``times``. Other shapes: ``times`` must
    be the equal steps ``linspace(0, t_end, n + 1)`` of :func:`analysis_duration`
    (the exact recurrence, see :func:`sweep_maxima`).

    Returns ``(displacement, acceleration)``, each of shape ``(nt,)``.
    """
    x = 0.5 * structure.length if position_m is None else float(position_m)
    t = np.asarray(times, dtype=float)
    if structure.sine_span is None:
        n = t.size - 1
        t_end = analysis_duration(structure, train, _check_speed(speed))
        if n < 1 or not np.allclose(t, np.linspace(0.0, t_end, n + 1), rtol=0, atol=1e-9 * t_end):
            raise ValueError("for these mode shapes the times must be linspace(0, t_end, n + 1)")
        return _general_history(structure, train, speed, n, x, row)
    phi = structure.shapes(np.array([x]))[0] if row is None else np.asarray(row, dtype=float)
    q, _, qdd = modal_history(structure, train, speed, t)
    return q @ phi, qdd @ phi


def simulate(structure, train, speed: float, options=None):
    """Time history of one passage under travelling loads.

    Parameters
    ----------
    structure : Bridge or any structure of the protocol
    train : AxleTrain
    speed : float
        Train speed [m/s].
    options : AnalysisOptions, optional
        ``position`` (fraction of the length) and ``time_step`` [s] are used;
        the default step samples the fastest component 40 times per period.

    Returns
    -------
    PassageResult
        ``contact_forces`` is ``None`` (``F = P``); the grid runs from 0 to
        ``t_end = (d_N + length)/V + 2/n0``.
    """
    from ..options import AnalysisOptions
    from ..passage_result import PassageResult

    opts = options or AnalysisOptions()
    V = _check_speed(speed)
    t_end = analysis_duration(structure, train, V)
    dt = opts.time_step or default_time_step(structure, V)
    n = max(int(math.ceil(t_end / dt - 1e-9)), 2)
    t = np.linspace(0.0, t_end, n + 1)
    from .shapes import output_matrix, output_positions

    # the history at the first output point, on the output line (its shapes read exactly)
    x_out = float(output_positions(opts)[0]) * structure.length
    w, a = response(structure, train, V, t, x_out, output_matrix(structure, opts)[0])
    return PassageResult(
        train=train.name,
        model="moving-loads",
        speed=V,
        position_m=x_out,
        time=t,
        displacement=w,
        acceleration=a,
        axle_loads=np.asarray(train.loads, float),
        axle_positions=np.asarray(train.positions, float),
        span=structure.length,
        contact_forces=None,
        extra={"min_contact_force_ratio_filtered": 1.0, "lift_off_duration": 0.0},
    )


# ---------------------------------------------------------------------------
# fast sweep maxima (numba)
# ---------------------------------------------------------------------------
def _get_kernels():
    """The sine-mode numba kernels, compiled (or loaded from cache) on first use."""
    from . import _sine_load_kernels as k

    return k


def _get_general_kernels():
    """The any-shape numba kernels, compiled (or loaded from cache) on first use."""
    from . import _general_load_kernels as k

    return k


def _check_speeds(speeds) -> np.ndarray:
    v = np.ascontiguousarray(np.atleast_1d(np.asarray(speeds, dtype=float)))
    if v.size == 0:
        raise InputError("speeds", "no speed given")
    if not np.all(np.isfinite(v)) or np.any(v <= 0.0):
        raise InputError("speeds", "speeds must be positive and finite")
    return v


def _output_shape(structure, position_m):
    x = 0.5 * structure.length if position_m is None else float(position_m)
    return np.ascontiguousarray(structure.shapes(np.array([x]))[0], dtype=float)


def _active(rows) -> np.ndarray:
    """Modes that some output row reads (the others add nothing to the outputs)."""
    a = np.abs(np.atleast_2d(np.asarray(rows, dtype=float))).max(axis=0)
    keep = a > 1e-12 * max(float(a.max()), 1e-300)
    if not keep.any():
        keep[0] = True
    return keep


def _threads(work: float, n_speeds: int) -> int:
    """Threads for a sweep of ``work`` mode-steps: one below :data:`PARALLEL_WORK` a thread, else
    as many as pay, at most numba's number of threads and the number of speeds."""
    import numba

    return int(min(numba.get_num_threads(), n_speeds, max(1, work // PARALLEL_WORK)))


def sweep_maxima(
    structure,
    train,
    speeds,
    position_m: float | None = None,
    samples_per_period: int = SAMPLES_PER_PERIOD,
):
    """Maxima of ``|w|`` [m] and ``|w''|`` [m/s^2] at ``position_m`` for each speed.

    Sine modes (``structure.sine_span`` set): the exact closed-form recurrence
    between axle events. Any other shapes: exact propagation under the cubic
    Hermite interpolant of the forcing in time (:func:`general_step_length`).
    Both sample ``samples_per_period`` times per period of the fastest
    component plus every event, and locate each extremum between samples on
    the exact solution (module docstring). Speeds run on threads when the
    sweep is large enough for that to pay.

    Parameters
    ----------
    structure : Bridge or any structure of the protocol
    train : AxleTrain
    speeds : array_like
        Train speeds [m/s], positive.
    position_m : float, optional
        Output point [m] from the entry abutment (default mid-length).
    samples_per_period : int
        Samples per period of the fastest component, at least 4.

    Returns
    -------
    max_displacement, max_acceleration : ndarray, shape (n_speeds,)
    """
    rows = _output_shape(structure, position_m)[None, :]
    out = sweep_outputs(structure, train, speeds, rows, None, samples_per_period)
    return out[:, 0].copy(), out[:, 1].copy()


def _sine_modes(structure):
    """``(L, numbers, amplitudes)`` of sine modes ``a_i sin(n_i pi x / L)`` on the train's line, or None."""
    if structure.sine_span is not None:
        M = int(structure.modes)
        return float(structure.sine_span), np.arange(1, M + 1, dtype=float), np.ones(M)
    sm = structure.sine_modes
    if sm is None:
        return None
    L, nums, amps = sm
    return float(L), np.asarray(nums, dtype=float), np.asarray(amps, dtype=float)


def sweep_outputs(structure, train, speeds, rows, twist=None,
                  samples_per_period: int = SAMPLES_PER_PERIOD) -> np.ndarray:
    """Passage maxima of linear outputs of the modal coordinates at each speed.

    Parameters
    ----------
    structure : Bridge or any structure of the protocol (the loads act on its shapes)
    train : AxleTrain
    speeds : array_like
        Train speeds [m/s], positive.
    rows : array_like, shape (n_out, M)
        Output points: deflection ``rows[j] @ q`` [m], acceleration ``rows[j] @ q''``.
    twist : array_like, shape (n_twist, M), optional
        Twist rows (:func:`~trainbridge.solvers.shapes.twist_rows`): ``|twist[g] @ q|``.
    samples_per_period : int
        Samples per period of the fastest component, at least 4.

    Returns
    -------
    ndarray, shape (n_speeds, 5)
        max |w| and max |w''| over the output points, max |twist| (0 without twist rows), and
        the indices of the output points where the first two occur (as floats).
    """
    v = _check_speeds(speeds)
    if int(samples_per_period) < 4:
        raise InputError("samples_per_period", "must be at least 4")
    spp = int(samples_per_period)
    M = int(structure.modes)
    out_rows = np.asarray(rows, dtype=float).reshape(-1, M)
    tw = np.zeros((0, M)) if twist is None else np.asarray(twist, dtype=float).reshape(-1, M)
    R_all = np.vstack([out_rows, tw])
    sine = _sine_modes(structure)
    keep = _active(R_all)
    if sine is not None:
        keep &= sine[2] != 0.0
        if not keep.any():
            keep[0] = True
    R = np.ascontiguousarray(R_all[:, keep])
    n_out = out_rows.shape[0]
    pos = np.ascontiguousarray(train.positions, dtype=float)
    loads = np.ascontiguousarray(train.loads, dtype=float)
    omegas = np.ascontiguousarray(np.asarray(structure.omegas, float)[keep])
    zetas = np.ascontiguousarray(np.asarray(structure.dampings, float)[keep])
    tail = 2.0 / structure.first_frequency
    out = np.zeros((v.size, 5))
    work_rows = omegas.size * (1.0 + 0.5 * R.shape[0])
    if sine is not None:
        k = _get_kernels()
        L, nums, amps = sine
        nums = np.ascontiguousarray(nums[keep])
        inv_mass = np.ascontiguousarray(amps[keep] / np.asarray(structure.modal_masses, float)[keep])
        steps = sum(k.sine_steps(s, pos, L, nums, omegas, tail, spp) for s in v)
        _sine_sweep(v, pos, loads, L, nums, inv_mass, omegas, zetas, R, n_out, tail, spp, out,
                    _threads(steps * work_rows, v.size))
        return out
    k = _get_general_kernels()
    table = shape_table(structure, keep)
    f_free = float(omegas.max() / (2.0 * math.pi))
    steps = 0
    for s in v:
        t_end = analysis_duration(structure, train, s)
        steps += k.general_steps(s, t_end, table.step_length, f_free, spp)
    _general_sweep(v, pos, loads, omegas, zetas, R, n_out, table, tail, table.mode_steps, spp, out,
                   _threads(3 * steps * work_rows, v.size))
    return out


def _sine_sweep(v, pos, loads, L, nums, inv_mass, omegas, zetas, R, n_out, tail, spp, out, threads):
    """Sine modes: the passage maxima at every speed of ``v`` into ``out[i]`` on ``threads``
    threads, in chunks of speeds (the kernel releases the GIL; one compiled body whatever the
    threads): one chunk on one thread, else about eight a thread, taken as threads come free."""
    from ._compile import in_threads

    k = _get_kernels()
    n = v.size
    size = n if threads <= 1 else max(1, -(-n // (8 * threads)))
    starts = list(range(0, n, size))

    def chunk(c):
        a = starts[c]
        k.sine_passages(v, a, min(n, a + size), pos, loads, L, nums, inv_mass, omegas, zetas, R, n_out, tail,
                        spp, out)

    in_threads(chunk, len(starts), threads)


def _general_sweep(v, pos, loads, omegas, zetas, R, n_out, table, tail, mode_steps, spp, out, threads):
    """Any shapes: the passage maxima at every speed of ``v`` into ``out[i]`` on ``threads``
    threads, the train's forcing table (:class:`ShapeTable` ``table``) built once for all;
    ``mode_steps`` [m] the forcing step of each mode (``table.mode_steps``)."""
    from ._compile import in_threads

    k = _get_general_kernels()
    tr = k.train_table(pos, loads, *table.arrays())
    extent = pos[-1] + table.seg_b[-1]
    speeds = v.tolist()

    def one(i):
        V = speeds[i]
        k.general_passage_maxima(V, omegas, zetas, R, n_out, *tr, extent / V + tail, mode_steps, spp,
                                 out[i])

    in_threads(one, len(speeds), threads)


def tlm_row(
    train_name: str, speed: float, max_displacement: float, max_acceleration: float, **optional
) -> dict:
    """A result row of the contract for travelling loads (F = P)."""
    return make_row(train_name, speed, max_displacement, max_acceleration, **optional)


def _row_extras(summary, positions, n_twist) -> dict:
    """Optional row fields: ``max_twist`` (torsion), the points of the maxima (several points)."""
    extra = {}
    if n_twist:
        extra["max_twist"] = float(summary[2])
    if len(positions) > 1:
        extra["max_displacement_position"] = float(positions[int(summary[3])])
        extra["max_acceleration_position"] = float(positions[int(summary[4])])
    return extra


def sweep_rows(bridge, train, speeds, options=None, progress=None, chunk: int = 64) -> list[dict]:
    """Rows of the contract for one train at every speed [m/s] (the MODELS entry).

    The loads act on ``bridge`` (for a deck with torsion, the :class:`DeckLine` of the train's
    track); the response is read at ``options.positions`` (or ``position``) on the line
    ``options.output_eccentricity`` (default the loaded one); rows of a deck with torsion carry
    ``max_twist``, rows of several points the points of the maxima (fractions of the length).
    ``progress(done, total)`` is called after each chunk of speeds if given.
    """
    from ..options import AnalysisOptions
    from .shapes import output_matrix, output_positions, twist_rows

    opts = options or AnalysisOptions()
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    positions = output_positions(opts)
    rows_out = output_matrix(bridge, opts)
    twist = twist_rows(bridge)
    rows = []
    for start in range(0, v.size, chunk):
        part = v[start : start + chunk]
        summ = sweep_outputs(bridge, train, part, rows_out, twist)
        rows += [tlm_row(train.name, s, o[0], o[1], **_row_extras(o, positions, twist.shape[0]))
                 for s, o in zip(part, summ)]
        if progress is not None:
            progress(min(start + chunk, v.size), v.size)
    return rows
