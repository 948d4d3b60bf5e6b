"""Static influence lines of bending moment, shear force and deflection of a beam on supports.

The deck is an Euler-Bernoulli beam over consecutive spans (``EI`` constant in
each span) on point supports at the span ends; a support is ``"pinned"``
(deflection held), ``"fixed"`` (deflection and rotation held) or elastic (a
vertical spring of stiffness ``k`` [N/m], given as a number).

Method (stiffness method, exact): the nodes are the supports, two DOFs each
(deflection ``w`` and rotation ``theta = dw/dx``). A unit load at ``a`` inside a
span is carried by the clamped-clamped span (closed form) plus the nodal loads
``N(a)`` of the cubic Hermite functions (the clamped span's end reactions); the
nodal displacements ``K^-1 N(a)`` then give the whole beam. Inside a span the
unloaded beam is exactly cubic, so the moment and shear of every load position
are exact (no discretisation).

Conventions: SI units; ``x`` from the entry support; loads and deflections
positive **downward**; bending moment positive **sagging** (``M = -EI w''``);
shear ``V = dM/dx`` (positive on the left of a section when the resultant of the
forces on its left acts upward: ``+P b / L`` left of a load on a simple span).
DOF order: ``[w_0, theta_0, w_1, theta_1, ...]`` support by support.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

SUPPORT_KINDS = ("pinned", "fixed")
"""Rigid support kinds; a number is a vertical spring [N/m]."""


def _support(kind, field: str):
    """``("pinned" | "fixed", None)`` or ``("spring", k)`` of one support entry."""
    if isinstance(kind, str):
        key = kind.strip().lower()
        if key in SUPPORT_KINDS:
            return key, None
        raise InputError(field, f"unknown support kind {kind!r} (pinned, fixed or a spring stiffness in N/m)")
    if isinstance(kind, bool):
        raise InputError(field, f"expected a support kind or a spring stiffness in N/m, got {kind!r}")
    try:
        k = float(kind)
    except (TypeError, ValueError):
        raise InputError(field, f"expected a support kind or a spring stiffness in N/m, got {kind!r}") from None
    if not math.isfinite(k) or k <= 0.0:
        raise InputError(field, f"a spring stiffness must be positive and finite [N/m], got {kind!r}")
    return "spring", k


class BeamInfluence:
    """Exact static influence lines of a continuous beam (springs included).

    Parameters
    ----------
    spans : sequence of float
        Span lengths [m], entry to exit.
    bending_stiffness : float or sequence of float
        ``EI`` [N m^2], one value or one per span.
    supports : sequence, optional
        ``len(spans) + 1`` entries: ``"pinned"``, ``"fixed"`` or a spring
        stiffness [N/m]; default all pinned.
    """

    def __init__(self, spans, bending_stiffness, supports=None):
        L = np.atleast_1d(np.asarray(spans, dtype=float))
        if L.size == 0 or not np.all(np.isfinite(L)) or np.any(L <= 0.0):
            raise InputError("bridge.spans", f"span lengths must be positive, got {spans!r}")
        EI = np.broadcast_to(np.asarray(bending_stiffness, dtype=float), L.shape).copy()
        if not np.all(np.isfinite(EI)) or np.any(EI <= 0.0):
            raise InputError("bridge.bending_stiffness", f"must be positive, got {bending_stiffness!r}")
        n = L.size
        sup = ["pinned"] * (n + 1) if supports is None else list(supports)
        if len(sup) != n + 1:
            raise InputError("bridge.supports", f"{len(sup)} supports given for {n} spans (need {n + 1})")
        kinds = [_support(s, "bridge.supports") for s in sup]
        self.spans = L
        self.stiffness = EI
        self.supports = tuple(k if k != "spring" else v for k, v in kinds)
        self.nodes = np.concatenate([[0.0], np.cumsum(L)])
        self.length = float(self.nodes[-1])
        K = np.zeros((2 * n + 2, 2 * n + 2))
        for e in range(n):
            d = slice(2 * e, 2 * e + 4)
            K[d, d] += _element_stiffness(L[e], EI[e])
        held = []
        for j, (kind, k) in enumerate(kinds):
            if kind == "spring":
                K[2 * j, 2 * j] += k
            else:
                held.append(2 * j)
                if kind == "fixed":
                    held.append(2 * j + 1)
        free = np.setdiff1d(np.arange(2 * n + 2), held)
        Kf = K[np.ix_(free, free)]
        if free.size and np.linalg.cond(Kf) > 1e14:
            raise InputError("bridge.supports", "the supports do not hold the deck (a mechanism)")
        flex = np.zeros_like(K)
        if free.size:
            flex[np.ix_(free, free)] = np.linalg.inv(Kf)
        self._flex = flex  # nodal displacements per unit nodal load (K^-1 on the free DOFs)

    @classmethod
    def of(cls, structure):
        """The influence lines of a simply supported :class:`~trainbridge.bridge.Bridge` or a
        :class:`~trainbridge.structures.continuous.ContinuousBeam`; ``None`` for structures
        without a beam model (tabulated modes, torsion decks)."""
        spans = getattr(structure, "spans", None)
        if spans is not None and hasattr(structure, "bending_stiffness") and hasattr(structure, "supports"):
            return cls(spans, structure.bending_stiffness, structure.supports)
        if structure.sine_span is not None and hasattr(structure, "stiffness"):
            return cls([structure.span], structure.stiffness)
        return None

    # -- locating points ----------------------------------------------------
    def _element(self, x, side: int):
        """Span index and local coordinate of ``x``; ``side`` -1 reads a node on the span to its
        left, +1 on the span to its right (the ends always inside the deck)."""
        x = np.asarray(x, dtype=float)
        if side < 0:
            e = np.searchsorted(self.nodes, x, side="left") - 1
        else:
            e = np.searchsorted(self.nodes, x, side="right") - 1
        e = np.clip(e, 0, self.spans.size - 1)
        return e, x - self.nodes[e]

    def _nodal(self, x_load):
        """Nodal loads of unit loads at ``x_load``: DOF indices (..., 4) and values (..., 4)."""
        e, s = self._element(x_load, +1)
        ell = self.spans[e]
        xi = s / ell
        N = np.stack([1 - 3 * xi**2 + 2 * xi**3, ell * (xi - 2 * xi**2 + xi**3),
                      3 * xi**2 - 2 * xi**3, ell * (-(xi**2) + xi**3)], axis=-1)
        dofs = 2 * e[..., None] + np.arange(4)
        return e, s, dofs, N

    # -- influence lines ----------------------------------------------------
    def moment(self, x_read, x_load, side: int = -1) -> np.ndarray:
        """Sagging moment [N m] at ``x_read`` under a unit downward load [N] at ``x_load``.

        Arrays broadcast; a load off the deck gives 0.
        """
        return self._effect(x_read, x_load, side, "moment")

    def shear(self, x_read, x_load, side: int = -1) -> np.ndarray:
        """Shear force ``V = dM/dx`` [N] at ``x_read`` (``side`` -1: just left of it, +1: right)."""
        return self._effect(x_read, x_load, side, "shear")

    def deflection(self, x_read, x_load) -> np.ndarray:
        """Deflection [m] (downward) at ``x_read`` under a unit load at ``x_load``."""
        return self._effect(x_read, x_load, -1, "deflection")

    def _effect(self, x_read, x_load, side, what):
        xr, xl = np.broadcast_arrays(np.asarray(x_read, float), np.asarray(x_load, float))
        out = np.zeros(xr.shape)
        for x in np.unique(xr):
            sel = xr == x
            out[sel] = self.line(float(x), what, side)(xl[sel])
        return out

    def line(self, x_read: float, what: str = "moment", side: int = -1):
        """The influence line of ``what`` (``"moment"``, ``"shear"``, ``"deflection"``) at
        ``x_read`` [m]: a function of the load positions [m] (0 off the deck)."""
        er, sr = self._element(np.clip(float(x_read), 0.0, self.length), side)
        er, sr = int(er), float(sr)
        ell, EI = float(self.spans[er]), float(self.stiffness[er])
        xi = sr / ell
        if what == "moment":
            B = -EI / ell**2 * np.array([-6 + 12 * xi, ell * (-4 + 6 * xi), 6 - 12 * xi, ell * (-2 + 6 * xi)])
        elif what == "shear":
            B = -EI / ell**3 * np.array([12.0, 6 * ell, -12.0, 6 * ell])
        elif what == "deflection":
            B = np.array([1 - 3 * xi**2 + 2 * xi**3, ell * (xi - 2 * xi**2 + xi**3),
                          3 * xi**2 - 2 * xi**3, ell * (-(xi**2) + xi**3)])
        else:
            raise ValueError(f"unknown load effect {what!r}")
        h = B @ self._flex[2 * er : 2 * er + 4, :]  # effect at x_read per unit nodal load

        def evaluate(x_load):
            xl = np.asarray(x_load, dtype=float)
            on = (xl >= 0.0) & (xl <= self.length)
            el, sl, dofs, N = self._nodal(np.clip(xl, 0.0, self.length))
            out = np.einsum("...i,...i->...", h[dofs], N)
            same = on & (el == er)
            if np.any(same):
                a = sl[same]
                out[same] += _clamped(what, sr, a, ell - a, ell, EI, side)
            return np.where(on, out, 0.0)

        return evaluate


def _element_stiffness(ell: float, EI: float) -> np.ndarray:
    """Stiffness of a span on ``[w1, theta1, w2, theta2]`` (cubic Hermite, exact)."""
    return EI / ell**3 * np.array([
        [12.0, 6 * ell, -12.0, 6 * ell],
        [6 * ell, 4 * ell**2, -6 * ell, 2 * ell**2],
        [-12.0, -6 * ell, 12.0, -6 * ell],
        [6 * ell, 2 * ell**2, -6 * ell, 4 * ell**2],
    ])


def _clamped(what, s, a, b, ell, EI, side):
    """Load effect at ``s`` of a clamped-clamped span ``ell`` under a unit load at ``a`` (``b = ell - a``).

    Fixed-end reaction ``R_A = b^2 (3a + b) / ell^3``, fixed-end (hogging) moment
    ``a b^2 / ell^2``; deflection of the clamped beam (Roark, Table 8.1 case 1d)."""
    RA = b**2 * (3 * a + b) / ell**3
    MA = -a * b**2 / ell**2
    past = (s > a) if side < 0 else (s >= a)
    if what == "moment":
        return MA + RA * s - np.where(past, s - a, 0.0)
    if what == "shear":
        return RA - np.where(past, 1.0, 0.0)
    left = s <= a
    sl = np.where(left, s, ell - s)
    al, bl = np.where(left, a, b), np.where(left, b, a)
    return bl**2 * sl**2 * (3 * al * ell - (3 * al + bl) * sl) / (6.0 * EI * ell**3)
