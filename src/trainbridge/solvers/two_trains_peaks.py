"""The exact solution of two trains between the samples of their common grid, and its maxima.

Setting
-------
:mod:`trainbridge.solvers.two_trains` samples the summed modal coordinates ``q`` [m or rad] of
both trains on one time grid ``t_0 .. t_n`` [s] (each train's exact recurrence of the
travelling-loads solver). Every mode obeys

    q'' + 2 zeta omega q' + omega^2 q = f(t),

``f`` the modal force per unit modal mass of the axles of both trains [m/s^2], known exactly at
any instant (the shapes at the axles). The grid's ``q`` are values of the exact solution; this
module evaluates that solution between them.

Local solution
--------------
A *bracket* ``[t_a, t_b]`` (one or two grid steps) is cut at every instant an axle crosses a
support (where the forcing has kinks or jumps) and into pieces of at most :data:`PIECE` radians
of the fastest component (``rate``: the highest natural frequency or the fastest forcing
``k V``). On a piece of length ``tau`` the forcing of every mode is its Chebyshev interpolant of
degree :data:`DEGREE` in ``s = (t - t_0) / tau`` (about 1e-11 of the forcing on a piece of
0.5 rad), and ``q`` is the Taylor series in ``s`` of the exact solution under it
(:data:`TERMS` terms, remainder below ``0.5^24 / 24!``), so values and derivatives are exact at
any instant of the piece. The state at ``t_a`` is the grid's ``q(t_a)`` and the velocity that
gives the grid's ``q(t_b)`` at the other end: ``q(t_b)`` is affine in it with the slope
``e^(-zeta omega T) sin(omega_d T) / omega_d``, ``T = t_b - t_a``, positive and about ``T``
(the grid has many samples per period), so the velocity is well conditioned. The local solution
thus takes the grid's exact values at both ends and the exact forcing between; at the middle
sample of a two-step bracket it reproduces the grid to about 1e-9 (tests).

Maxima
------
For each output (rows ``R`` of deflection, acceleration or twist: ``R q`` or ``R q''``) the
candidates are the samples that are local maxima in time of ``|R q|`` and lie within
:data:`MARGIN` times the largest second difference of the samples below the largest sample: a
second difference is ``h^2 y''`` somewhere between its samples, and the largest value between
two samples exceeds the larger of them by at most ``h^2 / 8 max|y''|``, so the margin is about
four times the largest loss (a jump of ``q''`` only widens it). Candidates need the grid to
resolve the fastest component (3 samples span 36 degrees of it at 20 samples per period).
Around each candidate ``j`` the bracket ``[t_(j-1), t_(j+1)]`` holds the peak; every piece is
sampled at :data:`DENSE` points and the best is refined by Newton's iterations on the
derivative to :data:`ROOT_TOLERANCE` of the piece. Every value taken is a value of the exact
solution, so the maxima are never above it and below it only by the last step (a relative
``(1e-10 PIECE)^2``, nothing) or a missed peak, as for one train.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PIECE = 0.5
"""Largest length of a piece of the local solution [rad of the fastest component]."""

DEGREE = 8
"""Degree of the forcing's Chebyshev interpolant on a piece."""

TERMS = 24
"""Terms of the Taylor series of the solution on a piece."""

DENSE = 17
"""Points per piece where the outputs are evaluated before Newton's iterations."""

ROOT_TOLERANCE = 1e-10
"""Newton's iterations on the derivative stop at this step (fraction of the piece)."""

NEWTON_STEPS = 12
"""At most this many Newton iterations per peak (quadratic convergence: 4 to 6 suffice)."""

MARGIN = 0.5
"""Candidate peaks lie within this many largest second differences of the samples below the
largest sample (the loss between samples is at most an eighth of one: four times safe)."""

ROW_BLOCK = 16
"""Output rows read from the grid at a time (memory: grid samples x this many floats)."""


def _monomial_matrix() -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev nodes ``s_k`` in (0, 1) and the matrix taking the values there to the monomial
    coefficients in ``s`` of the interpolant of degree :data:`DEGREE`."""
    from numpy.polynomial import Chebyshev, Polynomial
    from numpy.polynomial import chebyshev as cheb

    k = np.arange(DEGREE + 1)
    x = np.cos(math.pi * (k + 0.5) / (DEGREE + 1))
    mono = np.zeros((DEGREE + 1, DEGREE + 1))
    for j in range(DEGREE + 1):
        c = Chebyshev.basis(j, domain=[0.0, 1.0]).convert(kind=Polynomial, domain=[0.0, 1.0],
                                                          window=[0.0, 1.0]).coef
        mono[:c.size, j] = c
    return 0.5 * (x + 1.0), mono @ np.linalg.inv(cheb.chebvander(x, DEGREE))


_NODES, _TO_MONOMIALS = _monomial_matrix()


@dataclass(frozen=True)
class LocalSolution:
    """The exact modal solution on the pieces of some brackets.

    Attributes
    ----------
    start, length : ndarray (P,)
        Start [s] and length [s] of each piece.
    coefficients : ndarray (P, M, TERMS)
        Taylor coefficients of ``q`` in ``s = (t - start) / length`` per piece and mode.
    first : ndarray (B + 1,)
        Pieces ``first[b] .. first[b + 1] - 1`` make up bracket ``b``.
    """

    start: np.ndarray
    length: np.ndarray
    coefficients: np.ndarray
    first: np.ndarray

    def acceleration_coefficients(self) -> np.ndarray:
        """Taylor coefficients of ``q''`` in ``s`` per piece and mode, ``(P, M, TERMS - 2)``."""
        n = np.arange(TERMS - 2)
        scale = (n + 2) * (n + 1) / self.length[:, None, None] ** 2
        return self.coefficients[:, :, 2:] * scale

    def at(self, t, derivative: int = 0) -> np.ndarray:
        """``q`` (``derivative`` 0) or ``q''`` (2) at times ``t`` [s], ``(nt, M)``; the pieces must be
        in time order (brackets that do not overlap), an instant between two pieces is read on the
        later one."""
        t = np.asarray(t, float)
        p = np.clip(np.searchsorted(self.start, t, side="right") - 1, 0, self.start.size - 1)
        s = (t - self.start[p]) / self.length[p]
        c = self.coefficients if derivative == 0 else self.acceleration_coefficients()
        return _horner(c[p], s[:, None])


def _horner(c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``sum_n c[..., n] s^n`` (``s`` broadcast against ``c[..., 0]``)."""
    y = np.zeros(np.broadcast_shapes(c.shape[:-1], np.shape(s)))
    for n in range(c.shape[-1] - 1, -1, -1):
        y = y * s + c[..., n]
    return y


def _pieces(brackets, events, rate):
    """Start and length of the pieces of each bracket ``(t_a, t_b)`` [s], and the index of each
    bracket's first piece (one more entry: the total)."""
    starts, lengths, first = [], [], [0]
    for ta, tb in brackets:
        tiny = 1e-9 * (tb - ta)
        cuts = np.concatenate([[ta], events[(events > ta + tiny) & (events < tb - tiny)], [tb]])
        count = 0
        for a, b in zip(cuts[:-1], cuts[1:]):
            m = max(1, int(math.ceil(rate * (b - a) / PIECE)))
            starts.append(a + (b - a) * np.arange(m) / m)
            lengths.append(np.full(m, (b - a) / m))
            count += m
        first.append(first[-1] + count)
    return np.concatenate(starts), np.concatenate(lengths), np.asarray(first)


def _taylor(forcing_coefficients, tau, omegas, zetas):
    """Taylor coefficients in ``s`` of three solutions on each piece: zero start state under the
    forcing, and the free vibrations from ``(q, q') = (1, 0)`` and ``(0, 1)``, ``(3, P, M, TERMS)``."""
    P, M, _ = forcing_coefficients.shape
    c = np.zeros((3, P, M, TERMS))
    c[1, :, :, 0] = 1.0
    c[2, :, :, 1] = tau[:, None]
    wt = omegas[None, :] * tau[:, None]
    damp = 2.0 * zetas[None, :] * wt
    stiff = wt * wt
    load = forcing_coefficients * (tau * tau)[:, None, None]
    for n in range(TERMS - 2):
        rhs = -damp * (n + 1) * c[:, :, :, n + 1] - stiff * c[:, :, :, n]
        if n <= DEGREE:
            rhs[0] += load[:, :, n]
        c[:, :, :, n + 2] = rhs / ((n + 2) * (n + 1))
    return c


def local_solution(time, q, brackets, forcing, events, omegas, zetas, rate) -> LocalSolution:
    """The exact solution on ``brackets`` (pairs of grid indices ``(a, b)``, ``a < b``).

    Parameters
    ----------
    time, q : ndarray (nt,), (nt, M)
        The grid [s] and the exact modal coordinates there.
    forcing : callable
        ``forcing(t)`` -> ``(t.size, M)``, the modal force per unit modal mass at times ``t``.
    events : ndarray
        Instants [s] where an axle crosses a support.
    omegas, zetas : ndarray (M,)
    rate : float
        Fastest component [rad/s].
    """
    brackets = np.asarray(brackets, dtype=int).reshape(-1, 2)
    omegas = np.asarray(omegas, float)
    zetas = np.asarray(zetas, float)
    start, length, first = _pieces(time[brackets], np.asarray(events, float), rate)
    nodes = (start[:, None] + length[:, None] * _NODES[None, :]).ravel()
    f = np.asarray(forcing(nodes), float).reshape(start.size, DEGREE + 1, -1)
    fc = np.einsum("kd,pdm->pmk", _TO_MONOMIALS, f)
    parts = _taylor(fc, length, omegas, zetas)
    B = brackets.shape[0]
    count = np.diff(first)
    n = np.arange(TERMS)
    # state at each piece start, affine in the unknown start velocity x: (q, q') = alpha + x beta
    alpha = np.stack([q[brackets[:, 0]], np.zeros((B, omegas.size))])
    beta = np.stack([np.zeros((B, omegas.size)), np.ones((B, omegas.size))])
    fixed = np.empty((start.size, omegas.size, TERMS))
    slope = np.empty_like(fixed)
    for k in range(int(count.max())):
        b = np.flatnonzero(count > k)
        p = first[b] + k
        fixed[p] = parts[0, p] + alpha[0, b, :, None] * parts[1, p] + alpha[1, b, :, None] * parts[2, p]
        slope[p] = beta[0, b, :, None] * parts[1, p] + beta[1, b, :, None] * parts[2, p]
        for state, c in ((alpha, fixed[p]), (beta, slope[p])):
            state[0, b] = c.sum(axis=-1)
            state[1, b] = (c * n).sum(axis=-1) / length[p, None]
    x = (q[brackets[:, 1]] - alpha[0]) / beta[0]
    bracket = np.repeat(np.arange(B), count)
    return LocalSolution(start, length, fixed + x[bracket, :, None] * slope, first)


def polynomial_maxima(c: np.ndarray) -> np.ndarray:
    """Largest ``|y(s)| = |sum_n c[i, n] s^n|`` over ``0 <= s <= 1`` for each row ``i``: a dense
    sampling at :data:`DENSE` points, then Newton's iterations on ``y'(s) = 0`` from the best of
    them (kept within its two neighbours, stopped at :data:`ROOT_TOLERANCE`); the largest value
    taken."""
    n = np.arange(c.shape[1])
    d1 = c[:, 1:] * n[1:]
    d2 = d1[:, 1:] * n[1:-1]
    s = np.linspace(0.0, 1.0, DENSE)
    dense = np.abs(_horner(c[:, None, :], s[None, :]))
    k = np.argmax(dense, axis=1)
    best = dense[np.arange(c.shape[0]), k]
    lo, hi, x = s[np.maximum(k - 1, 0)], s[np.minimum(k + 1, DENSE - 1)], s[k]
    for _ in range(NEWTON_STEPS):
        y, y1, y2 = _horner(c, x), _horner(d1, x), _horner(d2, x)
        towards = y * y2 < 0.0  # a maximum of |y| ahead: y'' against y
        step = np.where(towards, -y1 / np.where(towards, y2, 1.0), 0.0)
        x = np.clip(x + step, lo, hi)
        best = np.maximum(best, np.abs(_horner(c, x)))
        if np.all(np.abs(step) <= ROOT_TOLERANCE):
            break
    return best


@dataclass(frozen=True)
class Output:
    """Rows ``R`` (n_r, M) read from ``q`` (``derivative`` 0) or ``q''`` (2)."""

    rows: np.ndarray
    derivative: int


def sampled_candidates(samples, rows, n) -> tuple[float, int, np.ndarray, np.ndarray, float]:
    """The largest ``|samples|`` of an output and its row, and the candidate peaks.

    ``samples(r0, r1)`` gives the output rows ``r0 .. r1 - 1`` on the grid (``(n + 1, r1 - r0)``).
    Returns ``(largest, row, j, r, margin)``: the candidates' sample indices ``j`` and rows ``r``
    (local maxima in time within ``margin`` of the largest, module docstring)."""
    top, row, margin = 0.0, 0, 0.0
    peaks = []
    for r0 in range(0, rows, ROW_BLOCK):
        y = samples(r0, min(rows, r0 + ROW_BLOCK))
        a = np.abs(y)
        if n >= 2:
            margin = max(margin, float(np.abs(y[2:] - 2.0 * y[1:-1] + y[:-2]).max()))
        m = a.max(axis=0)
        if m.max() > top:
            top, row = float(m.max()), r0 + int(np.argmax(m))
        pad = np.full((1, a.shape[1]), -1.0)
        left = np.vstack([pad, a[:-1]])
        right = np.vstack([a[1:], pad])
        j, r = np.nonzero((a >= left) & (a >= right) & (a > 0.0))
        peaks.append((j, r + r0, a[j, r]))
    j = np.concatenate([p[0] for p in peaks])
    r = np.concatenate([p[1] for p in peaks])
    v = np.concatenate([p[2] for p in peaks])
    keep = v >= top - MARGIN * margin
    return top, row, j[keep], r[keep], MARGIN * margin


def exact_maxima(time, q, qddot, outputs, forcing, events, omegas, zetas, rate):
    """Largest ``|R q|`` or ``|R q''|`` of each output over the window, and the row where it occurs.

    The samples of the grid and, around every candidate peak, the exact solution between them
    (module docstring). Returns ``[(value, row), ...]`` in the order of ``outputs``.
    """
    n = time.size - 1
    found = []
    for out in outputs:
        source = q if out.derivative == 0 else qddot
        R = np.asarray(out.rows, float)
        top, row, j, r, _ = sampled_candidates(lambda a, b: source @ R[a:b].T, R.shape[0], n)
        found.append((top, row, j, r))
    js = np.unique(np.concatenate([f[2] for f in found]))
    if js.size == 0:
        return [(f[0], f[1]) for f in found]
    brackets = np.stack([np.maximum(js - 1, 0), np.minimum(js + 1, n)], axis=1)
    sol = local_solution(time, q, brackets, forcing, events, omegas, zetas, rate)
    acc = sol.acceleration_coefficients() if any(o.derivative for o in outputs) else None
    polys, owner, rows_of = [], [], []
    for k, (out, (_, _, j, r)) in enumerate(zip(outputs, found)):
        coef = acc if out.derivative else sol.coefficients
        b = np.searchsorted(js, j)
        count = sol.first[b + 1] - sol.first[b]
        cand = np.repeat(np.arange(j.size), count)
        piece = sol.first[b][cand] + np.arange(cand.size) - np.repeat(np.cumsum(count) - count, count)
        R = np.asarray(out.rows, float)
        poly = np.einsum("cm,cmn->cn", R[r[cand]], coef[piece])
        polys.append(np.pad(poly, ((0, 0), (0, TERMS - poly.shape[1]))))
        owner.append(np.full(cand.size, k))
        rows_of.append(r[cand])
    value = polynomial_maxima(np.concatenate(polys))
    owner, rows_of = np.concatenate(owner), np.concatenate(rows_of)
    result = []
    for k, (top, row, _, _) in enumerate(found):
        mine = np.flatnonzero(owner == k)
        if mine.size and value[mine].max() > top:
            best = mine[np.argmax(value[mine])]
            top, row = float(value[best]), int(rows_of[best])
        result.append((top, row))
    return result
