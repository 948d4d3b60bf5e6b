"""An independent finite-element Euler-Bernoulli beam for the tests.

Cubic Hermite elements (DOFs ``w, dw/dx`` at each node, ``w`` positive
downward), consistent mass, ``w = 0`` at every support and ``dw/dx = 0`` at a
``"fixed"`` one, a spring ``k`` [N/m] on ``w`` at a support given as a number; eigenpairs by
``scipy.linalg.eigh``. Shares nothing with ``trainbridge.structures``: it is the reference the exact modes and, later,
the general-shape solvers are checked against.

``fe_moving_loads`` integrates the FE model under travelling axle loads
(SPEC convention: axle ``k`` at ``x_k = V t - d_k``, on the deck while
``0 <= x_k <= length``), truncated to its lowest modes, by ``solve_ivp``.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from scipy.integrate import solve_ivp


class FEBeam:
    """Assembled FE model of a continuous beam.

    Parameters
    ----------
    spans : sequence of float
        Span lengths [m].
    m, EI : float or sequence of float
        Mass per length [kg/m] and bending stiffness [N m^2], one or one per span.
    supports : sequence of str or float, optional
        ``"pinned"`` / ``"fixed"`` / a vertical spring stiffness [N/m] per support
        (default all pinned).
    elements_per_span : int
        Elements in every span.
    """

    def __init__(self, spans, m, EI, supports=None, elements_per_span=40):
        spans = np.asarray(spans, float)
        n = len(spans)
        m = np.broadcast_to(np.asarray(m, float), (n,))
        EI = np.broadcast_to(np.asarray(EI, float), (n,))
        supports = supports or ["pinned"] * (n + 1)
        ne = elements_per_span
        nodes = [0.0]
        el_m, el_EI = [], []
        support_nodes = [0]
        for j in range(n):
            x0 = nodes[-1]
            nodes += list(x0 + spans[j] * np.arange(1, ne + 1) / ne)
            el_m += [m[j]] * ne
            el_EI += [EI[j]] * ne
            support_nodes.append(len(nodes) - 1)
        self.nodes = np.array(nodes)
        self.length = float(self.nodes[-1])
        ndof = 2 * len(nodes)
        K = np.zeros((ndof, ndof))
        Mm = np.zeros((ndof, ndof))
        for e in range(len(nodes) - 1):
            h = self.nodes[e + 1] - self.nodes[e]
            ke = el_EI[e] / h**3 * np.array(
                [[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                 [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]
            )
            me = el_m[e] * h / 420.0 * np.array(
                [[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                 [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]]
            )
            d = slice(2 * e, 2 * e + 4)
            K[d, d] += ke
            Mm[d, d] += me
        springs = [(s, float(kind)) for s, kind in zip(support_nodes, supports) if not isinstance(kind, str)]
        for s, k in springs:
            K[2 * s, 2 * s] += k
        fixed_dofs = [2 * s for s, kind in zip(support_nodes, supports) if isinstance(kind, str)]
        fixed_dofs += [2 * s + 1 for s, kind in zip(support_nodes, supports) if kind == "fixed"]
        self.free = np.setdiff1d(np.arange(ndof), fixed_dofs)
        self.K = K[np.ix_(self.free, self.free)]
        self.M = Mm[np.ix_(self.free, self.free)]
        self.ndof = ndof

    def modes(self, count):
        """Lowest ``count`` circular frequencies [rad/s] and mass-normalised full DOF vectors."""
        w2, v = scipy.linalg.eigh(self.K, self.M, subset_by_index=[0, count - 1])
        full = np.zeros((self.ndof, count))
        full[self.free] = v
        return np.sqrt(w2), full

    def interpolate(self, dofs, x):
        """Hermite interpolation of DOF vectors ``dofs`` (ndof, k) at ``x``: (len(x), k).

        Zero off the beam.
        """
        x = np.atleast_1d(np.asarray(x, float))
        e = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, len(self.nodes) - 2)
        h = self.nodes[e + 1] - self.nodes[e]
        xi = (x - self.nodes[e]) / h
        N = np.stack(
            [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
             3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2)], -1
        )
        idx = 2 * e[:, None] + np.arange(4)[None, :]
        out = np.einsum("pa,pak->pk", N, dofs[idx])
        out[(x < 0.0) | (x > self.length)] = 0.0
        return out


def fe_moving_loads(spans, m, EI, supports, damping, axle_positions, loads, speed, x_out, t_end,
                    modes=None, elements_per_span=40, t_eval=None, rtol=1e-10):
    """Travelling axle loads on the FE beam, truncated to its lowest modes, by ``solve_ivp``.

    Parameters
    ----------
    spans, m, EI, supports
        The beam (see :class:`FEBeam`).
    damping : float or sequence of float
        Modal damping ratio, one or one per mode.
    axle_positions : sequence of float
        Distances ``d_k`` [m] of the axles behind the first (``d_1 = 0``).
    loads : sequence of float
        Axle loads ``P_k`` [N], downward.
    speed : float
        Train speed [m/s].
    x_out : float
        Reading position [m] from the entry.
    t_end : float
        End of the integration [s] (``t = 0`` when axle 1 enters).
    modes : int, optional
        FE modes kept (default: ``len(damping)`` for a list, else 1).
    t_eval : array, optional
        Output times [s] (default 4001 points on ``[0, t_end]``).

    Returns
    -------
    times, displacement [m], acceleration [m/s^2] at ``x_out`` (arrays).
    """
    d = np.asarray(axle_positions, float)
    P = np.asarray(loads, float)
    if modes is None:
        modes = len(damping) if np.ndim(damping) else 1
    beam = FEBeam(spans, m, EI, supports, elements_per_span)
    om, vecs = beam.modes(modes)  # mass-normalised: modal mass 1
    zeta = np.broadcast_to(np.asarray(damping, float), (modes,))
    phi_out = beam.interpolate(vecs, [x_out])[0]

    def forcing(t):
        x = speed * t - d
        return beam.interpolate(vecs, x).T @ P  # zero for axles off the deck

    def rhs(t, y):
        q, v = y[:modes], y[modes:]
        return np.concatenate([v, forcing(t) - 2 * zeta * om * v - om**2 * q])

    if t_eval is None:
        t_eval = np.linspace(0.0, t_end, 4001)
    # the forcing has kinks where an axle enters or leaves and at element ends:
    # integrate piecewise between axle events, steps no longer than an element transit
    events = np.unique(np.concatenate([[0.0, t_end], d / speed, (d + beam.length) / speed]))
    events = events[(events >= 0.0) & (events <= t_end)]
    h_el = np.min(np.diff(beam.nodes))
    y = np.zeros(2 * modes)
    ts, qs, acc = [], [], []
    for t0, t1 in zip(events[:-1], events[1:]):
        last = t1 == events[-1]
        sel = t_eval[(t_eval >= t0) & ((t_eval <= t1) if last else (t_eval < t1))]
        pts = np.unique(np.concatenate([sel, [t1]]))  # t1 too: the next piece starts from it
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=1e-14,
                        max_step=h_el / speed, t_eval=pts)
        if not sol.success:
            raise RuntimeError(sol.message)
        y = sol.y[:, -1]
        keep = np.isin(sol.t, sel)
        for t, col in zip(sol.t[keep], sol.y.T[keep]):
            ts.append(t)
            qs.append(col[:modes] @ phi_out)
            acc.append(rhs(t, col)[modes:] @ phi_out)
    return np.array(ts), np.array(qs), np.array(acc)
