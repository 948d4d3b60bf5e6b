"""Static responses of a structure: a train crawling over it, and Load Model 71.

The structure is asked for its static influence line,
``structure.influence_deflection(x_read, x_load)`` (deflection [m] at ``x_read`` under a unit
load [N] at each ``x_load``, zero off the bridge), and for its ``length`` [m]. For
:class:`trainbridge.bridge.Bridge` that is the exact Euler-Bernoulli beam, not a modal sum.

Conventions: SI units (m, N); deflections positive downward; ``x`` from the entry abutment;
an axle train is given by ``positions`` (distance [m] of each axle behind the first) and
``loads`` [N].
"""

from __future__ import annotations

import numpy as np

from ..codes.en1991_2 import LM71_CENTRAL_HALF_WIDTH, LM71_DISTRIBUTED, LM71_POINT_LOAD, LM71_POINT_OFFSETS


def static_max_deflection(structure, train, x_out: float, resolution: float | None = None) -> float:
    """Largest static deflection [m] at ``x_out`` [m] as ``train`` (an AxleTrain) crawls over the structure.

    The front axle is placed every ``resolution`` [m] (default ``length/40``) and at every
    position that puts an axle over ``x_out``; the best eight positions are then refined
    twice, on grids 20 and 400 times finer. For a simply supported span the influence line
    is concave and C^1, so between axle entries and exits the total is a smooth concave
    function of the train's position and every maximum is smooth (entries and exits only
    add convex kinks): the coarse grid alone is within ``max|w''| h^2 / 2`` of the maximum
    and the refinement makes it exact to about 1e-8 in practice (tested against a 2 mm
    crawl on the textbook influence line).
    """
    L = structure.length
    d = np.asarray(train.positions)
    P = np.asarray(train.loads)
    h = L / 40.0 if resolution is None else float(resolution)

    def total(fronts):
        return structure.influence_deflection(x_out, fronts[:, None] - d[None, :]) @ P

    fronts = np.concatenate([np.arange(0.0, L + d[-1] + h, h), x_out + d])
    w = total(fronts)
    best = float(w.max())
    top = fronts[np.argsort(w)[-8:]]
    for width in (h, h / 20.0):  # zoom twice: steps h/20, then h/400
        fine = (top[:, None] + np.linspace(-width, width, 41)[None, :]).ravel()
        wf = total(fine)
        best = max(best, float(wf.max()))
        top = fine[np.argsort(wf)[-4:]]
    return best


LM71_LINE_STEP = 0.02
"""Largest step [m] of the influence line on which the 80 kN/m of LM71 is integrated."""


def lm71_max_deflection(structure, x_out: float, alpha: float = 1.0, resolution: float = 0.05) -> float:
    """Largest static deflection [m] at ``x_out`` [m] under Load Model 71 (EN 1991-2 6.3.2, Fig. 6.1).

    Four 250 kN point loads 1.6 m apart and 80 kN/m on both sides of the 6.4 m central
    zone, times the classification factor ``alpha``; the load group is moved along the
    structure every ``resolution`` [m]. The distributed load covers the parts of the
    structure outside the central zone where the influence line is positive (EN 1991-2
    6.3.2(3): applied where it is unfavourable; for a simply supported span, the whole
    length outside the central zone); it is integrated exactly up to the edges of the central
    zone on the influence line interpolated linearly between samples at most
    :data:`LM71_LINE_STEP` apart (at least 801; about 1e-6 of the distributed load's share
    from the interpolation: 2e-7 measured against adaptive quadrature on an eight-span deck).
    The point loads are kept as one group.
    """
    L = structure.length
    xs = np.linspace(0.0, L, max(801, int(np.ceil(L / LM71_LINE_STEP)) + 1))
    wi_pos = np.maximum(structure.influence_deflection(x_out, xs), 0.0)  # unfavourable parts only
    offsets = np.array(LM71_POINT_OFFSETS)
    a = LM71_CENTRAL_HALF_WIDTH
    centres = np.arange(-a, L + a + resolution, resolution)
    points = structure.influence_deflection(x_out, centres[:, None] + offsets[None, :]).sum(axis=1)
    outside = _integral_to(xs, wi_pos, L) - (_integral_to(xs, wi_pos, centres + a)
                                             - _integral_to(xs, wi_pos, centres - a))
    return alpha * float(np.max(LM71_POINT_LOAD * points + LM71_DISTRIBUTED * outside))


def _integral_to(xs, f, x) -> np.ndarray:
    """``int_{xs[0]}^{x} f`` of ``f`` [values at the sorted ``xs``] interpolated linearly, exact for
    that interpolant; ``x`` is clipped to ``[xs[0], xs[-1]]``."""
    dx = np.diff(xs)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * dx)])
    x = np.clip(np.asarray(x, float), xs[0], xs[-1])
    k = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
    h = x - xs[k]
    fx = f[k] + (f[k + 1] - f[k]) * h / dx[k]
    return cum[k] + 0.5 * (f[k] + fx) * h


# -- deck twist under static torques (uniform torsion, fork supports) ----------------------------
#
# With fork supports (theta = 0 at every support) the spans twist independently: on the span
# [a, b] (l = b - a) GJ theta'' = -m_t(x), theta(a) = theta(b) = 0, whose Green's function is the
# string's G(u, xi) = (min(u, xi) - a)(b - max(u, xi)) / (GJ l) (``TorsionalDeck.static_rotation``).
# For a fixed reading point G is linear in xi between the supports and u, so the twist
# s (theta(x + 1.5) - theta(x - 1.5)) under a load at xi is piecewise linear in xi with breaks at
# the supports and x +- 1.5: integrals of it over a distributed load are exact on those breaks.


def _twist_breaks(deck, x) -> np.ndarray:
    """Points [m] where the twist influence of each reading point ``x`` [m] bends: ``x.shape + (K,)``,
    sorted along the last axis, clipped to the deck (repeated points give empty pieces)."""
    from ..structures.torsion import TWIST_BASE

    hb = 0.5 * TWIST_BASE
    L = float(deck.length)
    x = np.asarray(x, float)[..., None]
    sup = np.broadcast_to(np.asarray(deck.support_positions, float), x.shape[:-1] + (len(deck.support_positions),))
    pts = np.concatenate([sup, x - hb, x + hb], axis=-1)
    return np.sort(np.clip(pts, 0.0, L), axis=-1)


def twist_influence(deck, x_read, x_load, eccentricity: float = 1.0) -> np.ndarray:
    """Twist [m over 3 m] at ``x_read`` [m] under a unit downward load [N] at ``x_load`` [m] on the
    line ``eccentricity`` [m] (torque ``eccentricity`` N m): ``s e (G(x + 1.5, xi) - G(x - 1.5, xi))``,
    zero off the deck; ``x_read`` and ``x_load`` broadcast. ``deck``: a TorsionalDeck (or a
    DeckLine, whose deck is used)."""
    from ..structures.torsion import GAUGE, TWIST_BASE

    d = getattr(deck, "deck", deck)
    hb = 0.5 * TWIST_BASE
    x, xi = np.broadcast_arrays(np.asarray(x_read, float), np.asarray(x_load, float))
    on = (xi >= 0.0) & (xi <= d.length)
    g = d.static_rotation(x + hb, xi) - d.static_rotation(x - hb, xi)
    return np.where(on, GAUGE * eccentricity * g, 0.0)


def _positive_part(j0, j1, dx):
    """``int max(J, 0)`` over a linear piece of length ``dx`` with end values ``j0``, ``j1``."""
    both = (j0 >= 0.0) & (j1 >= 0.0)
    cross = (j0 > 0.0) != (j1 > 0.0)
    jp = np.maximum(j0, j1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tri = np.where(cross, jp * jp / (2.0 * np.abs(j1 - j0)) * dx, 0.0)
    return np.where(both, 0.5 * (j0 + j1) * dx, tri)


def _positive_part_cumulative(nodes, vals, xs) -> np.ndarray:
    """``int_{nodes[..., 0]}^{xs} max(J, 0)``, ``J`` linear between ``nodes`` (values ``vals``), exact.

    ``nodes``, ``vals``: ``(n, K)`` sorted rows; ``xs``: ``(n, q)``; returns ``(n, q)``."""
    seg = np.diff(nodes, axis=-1)
    cum = np.concatenate([np.zeros(nodes.shape[:-1] + (1,)),
                          np.cumsum(_positive_part(vals[..., :-1], vals[..., 1:], seg), axis=-1)], axis=-1)
    xs = np.clip(xs, nodes[..., :1], nodes[..., -1:])
    k = np.clip((nodes[:, None, :] <= xs[:, :, None]).sum(axis=-1) - 1, 0, nodes.shape[-1] - 2)
    take = lambda a, kk: np.take_along_axis(a, kk, axis=-1)  # noqa: E731
    n0, v0, v1, sk = take(nodes, k), take(vals, k), take(vals, k + 1), take(seg, k)
    dx = xs - n0
    jx = v0 + (v1 - v0) * np.where(sk > 0.0, dx / np.where(sk > 0.0, sk, 1.0), 0.0)
    return take(cum, k) + _positive_part(v0, jx, dx)


def lm71_twist(deck, x_read, centre, eccentricity: float, sign: float = 1.0,
               alpha: float = 1.0) -> np.ndarray:
    """Twist [m over 3 m] under LM71 on the track ``eccentricity`` [m], times ``sign``.

    ``x_read`` (n,) reading points and ``centre`` (q,) centres of the point-load group [m]: the
    result is ``(n, q)``. The 80 kN/m acts outside the central zone where it adds to the twist
    of sign ``sign`` (EN 1991-2 6.3.2(3)), so the result is the twist times ``sign`` of the most
    unfavourable arrangement for that sign. Times ``alpha``.
    """
    d = getattr(deck, "deck", deck)
    L = float(d.length)
    x = np.atleast_1d(np.asarray(x_read, float))
    c = np.atleast_1d(np.asarray(centre, float))
    nodes = _twist_breaks(d, x)
    J = sign * twist_influence(d, x[:, None], nodes, eccentricity)
    a = LM71_CENTRAL_HALF_WIDTH
    total = _positive_part_cumulative(nodes, J, np.full((x.size, 1), L))
    cc = np.broadcast_to(c, (x.size, c.size))
    inside = _positive_part_cumulative(nodes, J, cc + a) - _positive_part_cumulative(nodes, J, cc - a)
    offs = np.asarray(LM71_POINT_OFFSETS)
    pts = sign * twist_influence(d, x[:, None, None], c[None, :, None] + offs, eccentricity).sum(axis=-1)
    return alpha * (LM71_POINT_LOAD * pts + LM71_DISTRIBUTED * (total - inside))


def lm71_max_twist(deck, eccentricity: float, alpha: float = 1.0, resolution: float = 0.05):
    """Largest deck twist [m over 3 m] under Load Model 71 on the track at ``eccentricity`` [m].

    Uniform torsion with fork supports, exact (module comment above): each axle load ``P`` at
    ``e`` is the torque ``P e``; the four 250 kN point loads as one group at every centre
    ``c`` on a ``resolution`` [m] grid from ``-3.2 m`` to ``L + 3.2 m``, the 80 kN/m outside the
    6.4 m central zone where it adds to the twist (EN 1991-2 6.3.2(3)), the twist read on the
    same grid of points ``x`` from ``-1.5 m`` to ``L + 1.5 m``, both signs; the best pairs are then
    refined twice on grids 20 and 400 times finer. Times ``alpha``.

    Returns
    -------
    twist : float
        [m over 3 m], not negative.
    x_read, centre : float
        Where the twist is read and where the point loads stand [m].
    """
    from ..structures.torsion import TWIST_BASE

    d = getattr(deck, "deck", deck)
    L = float(d.length)
    hb, a = 0.5 * TWIST_BASE, LM71_CENTRAL_HALF_WIDTH
    h = float(resolution)
    xs = np.arange(-hb, L + hb + h, h)
    cs = np.arange(-a, L + a + h, h)
    cands = []
    for sign in (1.0, -1.0):
        t = lm71_twist(d, xs, cs, eccentricity, sign, alpha)
        for flat in np.argsort(t, axis=None)[-4:]:
            i, k = np.unravel_index(flat, t.shape)
            cands.append((float(t[i, k]), float(xs[i]), float(cs[k]), sign))
    cands.sort(reverse=True)
    best = cands[0]
    for t0, x0, c0, sg in cands:
        for width in (h, h / 20.0):  # zoom twice: steps h/20, then h/400
            fx = x0 + np.linspace(-width, width, 41)
            fc = c0 + np.linspace(-width, width, 41)
            t = lm71_twist(d, fx, fc, eccentricity, sg, alpha)
            i, k = np.unravel_index(int(np.argmax(t)), t.shape)
            if t[i, k] > t0:
                t0, x0, c0 = float(t[i, k]), float(fx[i]), float(fc[k])
        if t0 > best[0]:
            best = (t0, x0, c0, sg)
    return max(best[0], 0.0), best[1], best[2]
