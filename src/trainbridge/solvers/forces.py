"""Bending moment and shear force histories from the modal response (mode-acceleration method).

Method (Cornwell, Craig & Johnson, Earthquake Eng. Struct. Dyn. 11 (1983) 679-688;
Clough & Penzien, *Dynamics of structures*, 2nd ed., §13-4)
------------------------------------------------------------------------------
The modal sum of a moment, ``M(x, t) = sum_i m_i(x) q_i(t)`` with the modal
moment ``m_i = -EI phi_i''``, converges slowly under point loads (the static
part of the response is spread over all modes). The mode-acceleration method
keeps the static part exact: with ``f_i = sum_k F_k phi_i(x_k) / M_i`` the modal
forcing,

    M(x, t) = sum_k F_k(t) I_M(x, x_k(t)) + sum_i m_i(x) (q_i(t) - f_i(t) / omega_i^2)

where ``I_M`` is the exact static influence line of the moment
(:class:`~trainbridge.structures.influence.BeamInfluence`) and the modal sum
carries only the dynamic part ``q_i - f_i / omega_i^2 = -(q_i'' + 2 zeta_i omega_i
q_i') / omega_i^2``, which falls off as ``1 / omega_i^2`` faster than the plain
sum. Shear: the same with ``I_V`` and the modal shear ``v_i = m_i'``.

Modal coordinates of histories: the closed form of sine modes under constant loads
(:func:`~trainbridge.solvers.moving_loads.modal_history`); else the exact
response of each mode to its forcing interpolated linearly between the samples
of the time grid (first-order hold, ``scipy.signal.cont2discrete``), which is
what the contact forces of an interaction model are known as. Extrema of sweeps
of constant loads: :func:`passage_extrema`, located on the exact solution without a
history (kernel :mod:`~trainbridge.solvers._force_kernels`).

Conventions: SI units; loads, contact forces and deflections positive
downward; bending moment positive sagging (``M = -EI w''``); shear
``V = dM/dx``; ``x`` from the entry abutment; ``t = 0`` when axle 1 enters;
axle ``k`` at ``x_k = V t - d_k``, on the deck while ``0 <= x_k <= length``;
modal arrays ``(..., M)`` in mode order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..structures.influence import BeamInfluence

METHODS = ("mode-acceleration", "modal")
"""``mode-acceleration`` (exact static part, the default) or the plain ``modal`` sum (for comparison)."""

_SHEAR_STEP = 1e-6
"""Step of the central difference of the modal moments giving the modal shears, relative to the length."""


def unavailable_reason(structure) -> str | None:
    """Why the internal forces of ``structure`` cannot be computed (``None`` when they can)."""
    if BeamInfluence.of(structure) is not None or hasattr(structure, "modal_moments_at"):
        return None
    if hasattr(structure, "table") and hasattr(structure, "positions"):
        return ("modes from a file give no bending stiffness along the deck, so no bending moments "
                "(give the modal moments in a second file of the same form, bridge.moment_file)")
    return ("a deck with torsion modes (or another structure without one beam model along the "
            "track) gives no influence lines for the internal forces")


def unavailable(structure, model) -> str | None:
    """Why the load effects of ``structure`` under ``model`` (a registered model) cannot be
    computed, ``None`` when they can: a model without time histories, or no beam model."""
    if not model.histories:
        return f"model {model.name} gives envelope estimates only, no time history to take forces from"
    return unavailable_reason(structure)


@dataclass(frozen=True)
class ForceModel:
    """What the load effects of a structure are computed from: its static influence lines and its
    modal moments ``m_i(x) = -EI(x) phi_i''(x)`` [N m per unit modal coordinate]."""

    structure: object
    influence: BeamInfluence

    @classmethod
    def of(cls, structure) -> ForceModel:
        inf = BeamInfluence.of(structure)
        if inf is None:
            raise ValueError(unavailable_reason(structure))
        return cls(structure, inf)

    def _stiffness_at(self, x, side: int) -> np.ndarray:
        e, _ = self.influence._element(np.asarray(x, float), side)
        return self.influence.stiffness[e]

    def _inside(self, x, side: int) -> np.ndarray:
        """``x`` moved off a support by 1e-10 of the length onto the side read (curvatures may jump)."""
        x = np.asarray(x, float)
        eps = 1e-10 * self.influence.length
        at = np.isin(x, self.influence.nodes)
        x = np.where(at, x + side * eps, x)
        return np.clip(x, eps, self.influence.length - eps)

    def modal_moments(self, x, side: int = -1) -> np.ndarray:
        """``m_i(x) = -EI phi_i''(x)``, shape ``x.shape + (M,)``."""
        xs = self._inside(x, side)
        return -self._stiffness_at(xs, side)[..., None] * self.structure.shape_curvatures(xs)

    def modal_shears(self, x, side: int = -1) -> np.ndarray:
        """``v_i(x) = m_i'(x)`` by a central difference inside the span on the side read."""
        h = _SHEAR_STEP * self.influence.length
        xs = np.asarray(self._inside(x, side), float)
        xs = np.where(np.isin(np.asarray(x, float), self.influence.nodes), xs + side * 2 * h, xs)
        return (self.modal_moments(xs + h, side) - self.modal_moments(xs - h, side)) / (2 * h)


def axle_forces(time, speed, axle_positions, loads, contact_forces, length):
    """Axle positions ``x_k(t)`` [m] ``(nt, n)`` and the forces on the deck [N] (0 off it)."""
    t = np.asarray(time, float)
    x = speed * t[:, None] - np.asarray(axle_positions, float)[None, :]
    F = (np.broadcast_to(np.asarray(loads, float), x.shape) if contact_forces is None
         else np.asarray(contact_forces, float))
    on = (x >= 0.0) & (x <= length)
    return x, np.where(on, F, 0.0)


def modal_forcing(structure, x, F) -> np.ndarray:
    """``f_i(t) = sum_k F_k phi_i(x_k) / M_i`` [m/s^2], shape ``(nt, M)``."""
    on = F != 0.0
    f = np.zeros((x.shape[0], structure.modes))
    rows, cols = np.nonzero(on)
    if rows.size:
        phi = structure.shapes(x[rows, cols])  # (n_on, M)
        np.add.at(f, rows, phi * F[rows, cols][:, None])
    return f / np.asarray(structure.modal_masses, float)[None, :]


def first_order_hold(omegas, zetas, time, forcing) -> np.ndarray:
    """Modal coordinates ``q_i`` from rest under ``forcing`` (nt, M) linear between samples.

    ``q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i = f_i``, exact for a forcing linear in
    each step of ``time`` (uniform: ``scipy.signal`` filter; else the matrix exponential
    of each step, all at once).
    """
    t = np.asarray(time, float)
    dt = np.diff(t)
    if np.allclose(dt, dt[0], rtol=1e-9, atol=0.0):
        from scipy import signal  # (an import of a second or so: only where it is used)

        q = np.zeros_like(forcing)
        for i, (w, z) in enumerate(zip(np.asarray(omegas, float), np.asarray(zetas, float))):
            A = np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]])
            Ad, Bd, Cd, Dd, _ = signal.cont2discrete(
                (A, np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]), np.zeros((1, 1))), float(dt[0]), method="foh")
            b, a = signal.ss2tf(Ad, Bd, Cd, Dd)
            q[:, i] = signal.lfilter(b[0], a, forcing[:, i])
        return q
    return _first_order_hold_steps(np.asarray(omegas, float), np.asarray(zetas, float), dt, forcing)


def _first_order_hold_steps(omegas, zetas, dt, forcing) -> np.ndarray:
    """The same on a non-uniform grid, step by step: with ``x = [q, q']``, ``A`` the
    oscillator's matrix, ``B = [0, 1]``, ``Phi = exp(A dt)`` (closed form below critical
    damping, else ``scipy.linalg.expm``):
    ``x_{n+1} = Phi x_n + A^-1 (Phi - I) B f_n + (A^-2 (Phi - I) - dt A^-1) B (f_{n+1} - f_n) / dt``."""
    nt = forcing.shape[0]
    q = np.zeros((nt, omegas.size))
    eye = np.eye(2)
    for i, (w, z) in enumerate(zip(omegas, zetas)):
        A = np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]])
        if z < 1.0:
            sig, wd = z * w, w * np.sqrt(1.0 - z * z)
            e, c, s_ = np.exp(-sig * dt), np.cos(wd * dt), np.sin(wd * dt)
            Phi = np.empty((dt.size, 2, 2))
            Phi[:, 0, 0] = e * (c + sig / wd * s_)
            Phi[:, 0, 1] = e * s_ / wd
            Phi[:, 1, 0] = -e * w * w / wd * s_
            Phi[:, 1, 1] = e * (c - sig / wd * s_)
        else:
            from scipy.linalg import expm

            Phi = np.array([expm(A * h) for h in dt])
        Ainv = np.linalg.inv(A)
        G1 = np.einsum("ij,njk->nik", Ainv, Phi - eye)[:, :, 1]  # times B = [0, 1]
        G2 = (np.einsum("ij,njk->nik", Ainv @ Ainv, Phi - eye)[:, :, 1]
              - dt[:, None] * Ainv[None, :, 1])
        f = forcing[:, i]
        drive = G1 * f[:-1, None] + G2 * (np.diff(f) / dt)[:, None]
        x0, x1 = 0.0, 0.0
        out = q[:, i]
        P = Phi.tolist()
        d = drive.tolist()
        for n in range(nt - 1):
            (p00, p01), (p10, p11) = P[n]
            x0, x1 = p00 * x0 + p01 * x1 + d[n][0], p10 * x0 + p11 * x1 + d[n][1]
            out[n + 1] = x0
    return q


def modal_coordinates(structure, train, speed, time, x, F, constant_loads: bool) -> np.ndarray:
    """``q(t)`` (nt, M): closed form for sine modes under constant loads, else first-order hold."""
    if constant_loads and structure.sine_span is not None:
        from .moving_loads import modal_history

        return modal_history(structure, train, speed, time)[0]
    return first_order_hold(structure.omegas, structure.dampings, time, modal_forcing(structure, x, F))


@dataclass(frozen=True)
class LoadEffects:
    """Bending moments [N m] and shear forces [N] at reading points over time.

    ``moment[:, j]`` at ``points_m[j]``; ``shear`` is the larger in magnitude of the two
    sides where a point is a support (the sign kept), shape ``(nt, n_points)``.
    """

    points_m: np.ndarray
    moment: np.ndarray
    shear: np.ndarray

    @property
    def max_bending_moment(self) -> float:
        return float(self.moment.max())

    @property
    def min_bending_moment(self) -> float:
        return float(self.moment.min())

    @property
    def max_shear_force(self) -> float:
        return float(np.abs(self.shear).max())

    def row_fields(self) -> dict:
        """The optional row fields of the load effects."""
        return {"max_bending_moment": self.max_bending_moment,
                "min_bending_moment": self.min_bending_moment,
                "max_shear_force": self.max_shear_force}


def load_effects(structure, train, speed: float, time, points_m, contact_forces=None,
                 method: str = "mode-acceleration", modes: int | None = None) -> LoadEffects:
    """Moments and shears at ``points_m`` [m] during the passage of ``train`` at ``speed`` [m/s].

    Parameters
    ----------
    structure : Bridge or ContinuousBeam (a structure with a beam model)
    train : AxleTrain (``positions`` [m], ``loads`` [N])
    time : array, shape (nt,)
        Uniform time grid [s] from ``t = 0``.
    contact_forces : array (nt, n_axles), optional
        Wheel-rail forces of an interaction model [N]; default the static loads.
    method : {"mode-acceleration", "modal"}
    modes : int, optional
        Use only the first ``modes`` modes (default all).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    t = np.asarray(time, float)
    pts = np.atleast_1d(np.asarray(points_m, float))
    x, F = axle_forces(t, speed, train.positions, train.loads, contact_forces, structure.length)
    q = modal_coordinates(structure, train, speed, t, x, F, contact_forces is None)
    if BeamInfluence.of(structure) is None and hasattr(structure, "modal_moments_at"):
        return _tabulated(structure, q[:, : structure.modes if modes is None else int(modes)], pts)
    fm = ForceModel.of(structure)
    M = structure.modes if modes is None else int(modes)
    q = q[:, :M]
    if method == "mode-acceleration":
        f = modal_forcing(structure, x, F)[:, :M]
        q = q - f / np.asarray(structure.omegas, float)[None, :M] ** 2
    on = F != 0.0
    moment = np.zeros((t.size, pts.size))
    shear = np.zeros((t.size, pts.size))
    for j, p in enumerate(pts):
        moment[:, j] = q @ fm.modal_moments(np.array(p), -1)[:M]
        if method == "mode-acceleration":
            moment[:, j] += _static(fm.influence.line(p, "moment"), x, F, on)
        sides = (-1, 1) if np.isin(p, fm.influence.nodes[1:-1]) else ((1,) if p <= 0.0 else (-1,))
        best = None
        for side in sides:
            v = q @ fm.modal_shears(np.array(p), side)[:M]
            if method == "mode-acceleration":
                v += _static(fm.influence.line(p, "shear", side), x, F, on)
            best = v if best is None or np.abs(v).max() > np.abs(best).max() else best
        shear[:, j] = best
    return LoadEffects(pts, moment, shear)


def _tabulated(structure, q, pts) -> LoadEffects:
    """Modal sums ``sum_i m_i(x) q_i`` of a deck with tabulated modal moments (no influence line)."""
    M = q.shape[1]
    moment = q @ structure.modal_moments_at(pts)[:, :M].T
    shear = q @ structure.modal_shears_at(pts)[:, :M].T
    return LoadEffects(pts, moment, shear)


def _static(line, x, F, on) -> np.ndarray:
    """``sum_k F_k I(x_k)`` per instant of the axles on the deck."""
    out = np.zeros(x.shape[0])
    rows, cols = np.nonzero(on)
    if rows.size:
        np.add.at(out, rows, F[rows, cols] * line(x[rows, cols]))
    return out


def static_crawl(structure, train, points_m, step: float = 0.05) -> LoadEffects:
    """Static load effects of ``train`` moved across the deck in steps of ``step`` [m] (M_stat).

    ``time`` of the result is the distance travelled by axle 1 [m].
    """
    pts = np.atleast_1d(np.asarray(points_m, float))
    if BeamInfluence.of(structure) is None and hasattr(structure, "modal_moments_at"):
        s = np.arange(0.0, train.positions[-1] + structure.length + step, step)
        x, F = axle_forces(s, 1.0, train.positions, train.loads, None, structure.length)
        q = modal_forcing(structure, x, F) / np.asarray(structure.omegas, float)[None, :] ** 2
        return _tabulated(structure, q, pts)  # the static response of the file's modes
    fm = ForceModel.of(structure)
    s = np.arange(0.0, train.positions[-1] + structure.length + step, step)
    # and every instant an axle stands on a reading point or a support (the peaks of the lines)
    marks = np.concatenate([pts, fm.influence.nodes])
    s = np.unique(np.concatenate([s, (marks[:, None] + np.asarray(train.positions)[None, :]).ravel()]))
    x, F = axle_forces(s, 1.0, train.positions, train.loads, None, structure.length)
    on = F != 0.0
    moment = np.column_stack([_static(fm.influence.line(p, "moment"), x, F, on) for p in pts])
    shear = []
    for p in pts:
        sides = (-1, 1) if np.isin(p, fm.influence.nodes[1:-1]) else ((1,) if p <= 0.0 else (-1,))
        cand = [_static(fm.influence.line(p, "shear", sd), x, F, on) for sd in sides]
        shear.append(max(cand, key=lambda v: np.abs(v).max()))
    return LoadEffects(pts, moment, np.column_stack(shear))


def lm71_moment(structure, x_read: float, sign: int = 1, resolution: float = 0.05) -> float:
    """Extreme static bending moment [N m] at ``x_read`` [m] under LM71 (alpha = 1, EN 1991-2
    6.3.2, Fig. 6.1): the largest sagging (``sign`` +1) or most hogging (``sign`` -1, a
    negative number) moment.

    Four 250 kN loads 1.6 m apart moved every ``resolution`` [m]; 80 kN/m outside the 6.4 m
    central zone wherever the influence line has the sign sought (6.3.2(3): where it is
    unfavourable), integrated on the line sampled every 0.05 m or finer (trapezoidal rule).
    """
    from ..codes.en1991_2 import (
        LM71_CENTRAL_HALF_WIDTH,
        LM71_DISTRIBUTED,
        LM71_POINT_LOAD,
        LM71_POINT_OFFSETS,
    )

    inf = ForceModel.of(structure).influence
    line = inf.line(float(x_read), "moment")
    L = inf.length
    xs = np.unique(np.concatenate([np.linspace(0.0, L, max(801, int(L / 0.05) + 1)), inf.nodes, [x_read]]))
    part = np.maximum(sign * line(xs), 0.0)
    offsets = np.array(LM71_POINT_OFFSETS)
    a = LM71_CENTRAL_HALF_WIDTH
    centres = np.arange(-a, L + a + resolution, resolution)
    group = sign * LM71_POINT_LOAD * line(centres[:, None] + offsets[None, :]).sum(axis=1)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (part[1:] + part[:-1]) * np.diff(xs))])
    total = cum[-1]
    inside = np.interp(centres + a, xs, cum) - np.interp(centres - a, xs, cum)
    best = float(np.max(group + LM71_DISTRIBUTED * (total - inside)))
    return sign * max(best, 0.0)


SAMPLES_PER_PERIOD = 8
"""Samples per period of the fastest component where :func:`passage_extrema` refines (the grid of
the Hermite proposals; the extrema themselves are located on the exact solution)."""

COARSE_SAMPLES = 6.0
"""Samples per period of the first mode's fastest component on the grid of the first pass of
:func:`passage_extrema` (besides the events), where every interval is bounded."""

FORCING_TOLERANCE = 1e-7
"""Any shapes in :func:`passage_extrema`: bound ``(k V h)^4 / 384`` of the cubic Hermite forcing
error relative to the forcing (``k`` a mode's wavenumber, ``h`` the step)."""


def _sides(fm, p) -> tuple:
    """The sides a shear is read on at ``p``: both over an interior support, else inside the deck."""
    return (-1, 1) if np.isin(p, fm.influence.nodes[1:-1]) else ((1,) if p <= 0.0 else (-1,))


def _influence_table(lines, xb) -> np.ndarray:
    """``coef[r, b, 0:4]``: influence line ``r`` on the piece ``[xb[b], xb[b + 1]]`` as the cubic
    ``c0 + c1 u + c2 u^2 + c3 u^3`` of ``u = (x - xb[b]) / ell_b`` (exact: the lines are cubic
    between supports and the reading point), from its values at four points inside the piece."""
    u = 0.5 - 0.5 * np.cos(np.pi * (np.arange(4) + 0.5) / 4)  # Chebyshev points of (0, 1)
    V = np.vander(u, 4, increasing=True)
    x = xb[:-1, None] + np.diff(xb)[:, None] * u[None, :]  # (nb, 4)
    return np.stack([np.linalg.solve(V, line(x).T).T for line in lines])


@dataclass(frozen=True)
class ExtremaPlan:
    """What :func:`passage_extrema` needs of a structure and its reading points, built once for
    every passage of a sweep: the outputs (a moment and one shear per side at each point), their
    modal coefficients ``R`` (outputs x modes) and influence lines as cubics on the pieces between
    the breakpoints ``xb`` (supports and reading points)."""

    structure: object
    points_m: np.ndarray
    owner: tuple  # (point index, 0 moment / 1 shear) of every output
    R: np.ndarray
    xb: np.ndarray
    coef: np.ndarray
    sine: bool
    k_modes: np.ndarray | None  # wavenumbers [1/m] of the modes (any shapes)
    table: tuple | None  # the arrays of the shape table the forcing is read from (any shapes)

    @classmethod
    def of(cls, structure, points_m) -> ExtremaPlan:
        from .moving_loads import FORCING_TOLERANCE as TABLE_TOLERANCE
        from .moving_loads import shape_table

        fm = ForceModel.of(structure)
        pts = np.atleast_1d(np.asarray(points_m, float))
        L = float(structure.length)
        lines, rows, owner = [], [], []
        for j, p in enumerate(pts):
            lines.append(fm.influence.line(p, "moment"))
            rows.append(fm.modal_moments(np.array(p), -1))
            owner.append((j, 0))
            for side in _sides(fm, p):
                lines.append(fm.influence.line(p, "shear", side))
                rows.append(fm.modal_shears(np.array(p), side))
                owner.append((j, 1))
        xb = np.unique(np.concatenate([fm.influence.nodes, np.clip(pts, 0.0, L)]))
        sine = structure.sine_span is not None and abs(float(structure.sine_span) - L) <= 1e-12 * L
        k_modes = table = None
        if not sine:  # the shape table, and the wavenumbers behind its steps
            tab = shape_table(structure)
            k_modes = (46080.0 * TABLE_TOLERANCE) ** (1.0 / 6.0) / tab.mode_steps
            table = tab.arrays()
        return cls(structure, pts, tuple(owner), np.ascontiguousarray(np.array(rows, float).reshape(
            len(rows), structure.modes)), np.ascontiguousarray(xb),
            np.ascontiguousarray(_influence_table(lines, xb)), sine, k_modes, table)

    def extrema(self, train, speed: float, samples_per_period: int = SAMPLES_PER_PERIOD,
                coarse: float = COARSE_SAMPLES) -> LoadEffects:
        """:func:`passage_extrema` of ``train`` at ``speed`` [m/s]."""
        return self.sweep(train, [speed], samples_per_period, coarse)[0]

    def sweep(self, train, speeds, samples_per_period: int = SAMPLES_PER_PERIOD,
              coarse: float = COARSE_SAMPLES) -> list[LoadEffects]:
        """:func:`passage_extrema` of ``train`` at every speed [m/s], the speeds on numba's threads."""
        from . import _force_kernels as k
        from ._compile import in_threads
        from .moving_loads import _particular, analysis_duration

        st = self.structure
        L = float(st.length)
        v = np.atleast_1d(np.asarray(speeds, float))
        d = np.ascontiguousarray(train.positions, float)
        P = np.ascontiguousarray(train.loads, float)
        M = int(st.modes)
        cm = 1.0 / np.asarray(st.modal_masses, float)
        absolute = np.array([what == 1 for _, what in self.owner])
        ell = np.ascontiguousarray(np.diff(self.xb))
        t_ends = np.array([analysis_duration(st, train, float(s)) for s in v])
        res = np.zeros((v.size, self.R.shape[0], 2))
        spp = int(samples_per_period)
        if self.sine:
            W, Z, OM = (np.ascontiguousarray(a) for a in _sine_constants(st, v))
            AL, BE = (np.ascontiguousarray(a) for a in _particular(W, Z, OM))
            tab = _no_table(M)

            def one(j):  # forcing in closed form (kind 0), coarse grid on the first mode
                wmax = np.maximum(W[j], OM[j])
                t, event = k.event_grid(float(t_ends[j]), 2.0 * math.pi / (wmax[0] * float(coarse)), self.xb, d,
                                        float(v[j]))
                k.passage_extrema(0, t, event, float(v[j]), d, P, L, W[j], Z[j], OM[j], cm, AL[j], BE[j], tab,
                                  self.R, self.xb, ell, self.coef, wmax, absolute, spp, res[j])
        else:
            w, z = np.asarray(st.omegas, float), np.asarray(st.dampings, float)
            zero = np.zeros(M)

            def one(j):  # forcing by cubic Hermite on the shape table (kind 1)
                V = float(v[j])
                wmax = np.maximum(w, self.k_modes * V)
                h_force = (384.0 * FORCING_TOLERANCE) ** 0.25 / (float(self.k_modes.max()) * V)
                h = min(2.0 * np.pi / (float(wmax[0]) * float(coarse)), h_force)
                t, event = k.event_grid(float(t_ends[j]), h, self.xb, d, V)
                k.passage_extrema(1, t, event, V, d, P, L, w, z, zero, cm, zero, zero, self.table, self.R,
                                  self.xb, ell, self.coef, wmax, absolute, spp, res[j])
        # the kernel releases the GIL: the speeds on numba's threads, each writing its own row
        in_threads(one, v.size)
        return [self._effects(r) for r in res]

    def _effects(self, res) -> LoadEffects:
        """The :class:`LoadEffects` (largest and smallest value per point) of the kernel's extrema."""
        n = self.points_m.size
        moment = np.zeros((2, n))
        shear = np.zeros((2, n))
        for (j, what), (hi, lo) in zip(self.owner, res):
            if what == 0:
                moment[:, j] = hi, lo
            elif max(hi, -lo) >= np.abs(shear[:, j]).max():
                shear[:, j] = hi, lo
        return LoadEffects(self.points_m, moment, shear)


def passage_extrema(structure, train, speed: float, points_m,
                    samples_per_period: int = SAMPLES_PER_PERIOD, coarse: float = COARSE_SAMPLES) -> LoadEffects:
    """The extrema of the moments and shears at ``points_m`` [m] over a passage of constant axle
    loads at ``speed`` [m/s] (sweeps), located on the exact solution without building a history
    (:class:`ExtremaPlan` keeps what does not change with the speed).

    Window ``[0, t_end]`` of the deflection (:func:`~trainbridge.solvers.moving_loads.analysis_duration`).
    Sine modes: the exact closed form; other shapes: the exact response to the cubic Hermite
    interpolant in time of each mode's forcing, the step bounded so that the interpolation error
    is :data:`FORCING_TOLERANCE` of the forcing. A first pass takes the exact values at every
    event (an axle entering, leaving, or on a reading point or support: both sides) and
    ``coarse`` samples per period of the first mode's fastest component, and bounds every output
    over every interval (:func:`~trainbridge.solvers._force_kernels._grid_pass`); the intervals
    whose bound reaches the extremes found are sampled at ``samples_per_period`` per period of
    the fastest component and their interior extrema located by Newton iterations on the exact
    derivative. Every value is a value of the exact solution: the extrema are never beyond the
    exact ones, and below them only by an extremum inside a refined interval that no cubic
    Hermite interpolant of its samples proposes (docs/forces-and-fatigue.md).

    The result has two rows: the largest and the smallest value at each point; ``shear`` those of
    the side with the larger ``|V|`` where a point is a support.
    """
    return ExtremaPlan.of(structure, points_m).extrema(train, speed, samples_per_period, coarse)


def _no_table(M: int) -> tuple:
    """The shape table's place in :func:`passage_extrema` for sine modes (not read there), of the
    types of a real one, so that both kinds run the one compiled kernel."""
    none = np.zeros(1)
    idx = np.zeros(1, np.int64)
    return (none, none, none, idx, idx, np.zeros((1, M)), np.zeros((1, M)), np.zeros((1, M)))


def _sine_constants(structure, speeds) -> tuple:
    """``omega``, ``zeta`` and the driving ``Omega = i pi V / L`` of sine modes at every speed,
    shape ``(n_speeds, M)``; the speeds of an undamped resonance take the detuned constants of
    :func:`~trainbridge.solvers.moving_loads._modal_constants`."""
    from .moving_loads import _DETUNE, _modal_constants

    M = int(structure.modes)
    w = np.broadcast_to(np.asarray(structure.omegas, float), (speeds.size, M)).copy()
    z = np.broadcast_to(np.asarray(structure.dampings, float), (speeds.size, M)).copy()
    W = np.outer(speeds, np.arange(1, M + 1) * np.pi / float(structure.sine_span))
    den = (w**2 - W**2) ** 2 + (2 * z * w * W) ** 2
    for j in np.flatnonzero(np.any(den < (2 * _DETUNE * w**2) ** 2, axis=1)):
        w[j], z[j], W[j] = _modal_constants(structure, float(speeds[j]))
    return w, z, W


