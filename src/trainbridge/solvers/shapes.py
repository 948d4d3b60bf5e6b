"""Mode shapes for the time-stepping kernels: the sine recurrence or a Hermite table.

Every solver reads a bridge through the structure protocol (``length``, ``shapes``,
``shape_slopes``, ``shape_curvatures``, ``support_positions``, ``sine_span``). The numba kernels
cannot call Python methods, so a structure is handed to them as a :class:`ShapeTable`:

* **sine fast path** (``bridge.sine_span`` not None, or ``bridge.sine_modes`` of a torsional deck
  seen from a track line): ``phi_k = a_k sin(n_k pi x / L)``, evaluated by the Chebyshev recurrence
  inside the kernel (no table; ``knots`` then holds the numbers ``n_k`` and ``phi[0]`` the
  amplitudes ``a_k``: ``n_k = k``, ``a_k = 1`` for a simply supported span);
* **general path**: values ``phi``, slopes ``phi'`` and curvatures ``phi''`` tabulated at knots.
  Between knots the shapes are the quintic Hermite interpolant of the three, and ``phi'``,
  ``phi''`` its derivatives (one interpolant: the kinematics' slopes and curvatures are those of
  the shapes the loads are applied to). Errors: ``O(h^6)`` on ``phi``, ``O(h^5)`` on ``phi'``,
  ``O(h^4)`` on ``phi''`` for a knot spacing ``h``.

  A structure that is itself a piecewise quintic on knots of its own (a modes file,
  :class:`~trainbridge.structures.modal.ModalBridge`) gives its table through
  ``knot_table()``: the kernels then evaluate exactly the structure's shapes (error 0). Any other
  structure is tabulated at knots uniform inside each span between consecutive supports
  (supports are knots: the third derivative of a continuous beam's modes jumps there), the knot
  spacing refined (halved) until, at the midpoint and quarter points of every interval, the
  interpolated ``phi``, ``phi'``, ``phi''`` differ from the structure's own functions by at most
  :data:`SHAPE_TOLERANCE` times each mode's largest ``|phi|``, ``|phi'|``, ``|phi''|`` (the
  measured error is kept in :attr:`ShapeTable.error`). That is four orders of magnitude below the
  time integration's own error (about 1e-3 of the maxima at the default step).

Shapes with a kink at an interior support (torsion modes of a continuous deck, zero on the other
spans) or a jump of curvature (a change of bending stiffness, a fixed support) get a double knot
there: the first holds the left-hand values, the second the right-hand ones (the kernels'
``searchsorted(side="right")`` never picks the zero-length interval).

Output functionals: :func:`output_matrix` gives the rows ``c_j`` of the linear functionals
``y_j = c_j . q`` that are read at every step (deflection at the output points on the output line;
``y_j'' = c_j . q''`` is the acceleration), :func:`twist_rows` those of the deck twist.

Units: x [m], phi [-] (any normalization: the modal masses go with it), phi' [1/m],
phi'' [1/m^2]. Deflections positive downward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..structures.interpolation import quintic_hermite  # noqa: F401  (the numpy twin of the kernels)
from .window import support_positions

SHAPE_TOLERANCE = 1e-7
"""Largest interpolation error of the tabulated phi, phi', phi'', relative to each mode's maximum."""

MIN_INTERVALS = 32
"""Intervals of the first, coarsest table over the whole length (at least 4 per span)."""

MAX_KNOTS = 1 << 18
"""A table that would need more knots is rejected (shapes too rough to tabulate)."""


@dataclass(frozen=True, eq=False)
class ShapeTable:
    """Mode shapes in the form the kernels take.

    Attributes
    ----------
    length : float
        Extent of the bridge [m]; shapes are zero outside ``[0, length]``.
    sine_span : float
        ``L`` of the sine fast path, or 0.0 for the tabulated shapes.
    knots : ndarray, shape (n,)
        Knot positions [m] (a dummy ``[0]`` on the sine path).
    phi, dphi, ddphi : ndarray, shape (n, M)
        Shape values, slopes [1/m] and curvatures [1/m^2] at the knots (dummies on the sine path).
    error : float
        Largest measured interpolation error relative to each mode's maximum (0 on the sine path).
    """

    length: float
    sine_span: float
    knots: np.ndarray
    phi: np.ndarray
    dphi: np.ndarray
    ddphi: np.ndarray
    error: float = 0.0

    @property
    def kernel_args(self) -> tuple:
        """``(sine_span, knots, phi, dphi, ddphi)`` for :func:`trainbridge.solvers._shape_kernels.evaluate`."""
        return (self.sine_span, self.knots, self.phi, self.dphi, self.ddphi)


def _knots(supports, per_span) -> np.ndarray:
    parts = [np.linspace(a, b, n + 1)[:-1] for a, b, n in zip(supports[:-1], supports[1:], per_span)]
    return np.ascontiguousarray(np.concatenate(parts + [supports[-1:]]))


def _table_error(bridge, knots, phi, dphi, ddphi) -> float:
    a, b = knots[:-1], knots[1:]
    x = np.concatenate([a + 0.25 * (b - a), a + 0.5 * (b - a), a + 0.75 * (b - a)])
    v, s, c = quintic_hermite(knots, phi, dphi, ddphi, x)
    err = 0.0
    for approx, exact, tab in ((v, bridge.shapes(x), phi), (s, bridge.shape_slopes(x), dphi),
                               (c, bridge.shape_curvatures(x), ddphi)):
        scale = np.maximum(np.abs(tab).max(axis=0), np.abs(exact).max(axis=0))
        scale = np.where(scale > 0.0, scale, 1.0)
        err = max(err, float(np.max(np.abs(approx - exact) / scale)))
    return err


def tabulate(bridge) -> ShapeTable:
    """The :class:`ShapeTable` of ``bridge`` (cached on the object when it allows it).

    Uses the sine fast path when ``bridge.sine_span`` is not None; the structure's own
    ``knot_table()`` when it has one (exact); otherwise refines a knot table until the
    interpolation error is at most :data:`SHAPE_TOLERANCE`.
    """
    cached = getattr(bridge, "_shape_table", None)
    if isinstance(cached, ShapeTable):
        return cached
    length = float(bridge.length)
    sine = bridge.sine_span
    sine_modes = bridge.sine_modes if sine is None else None
    if sine is not None or sine_modes is not None:
        if sine is not None:
            numbers, amps = np.arange(1.0, bridge.modes + 1.0), np.ones(bridge.modes)
        else:
            sine, numbers, amps = sine_modes
        if abs(float(sine) - length) > 1e-12 * length:
            raise InputError("bridge.length", "a sine-mode structure must have sine_span equal to its length")
        dummy = np.zeros((1, 1))
        table = ShapeTable(length, float(sine), np.ascontiguousarray(numbers, dtype=float),
                           np.ascontiguousarray(np.asarray(amps, dtype=float)[None, :]), dummy, dummy, 0.0)
    elif hasattr(bridge, "knot_table"):
        knots, phi, dphi, ddphi = (np.ascontiguousarray(a, dtype=float) for a in bridge.knot_table())
        table = ShapeTable(length, 0.0, knots, phi, dphi, ddphi, 0.0)
    else:
        sup = support_positions(bridge)
        spans = np.diff(sup)
        per_span = np.maximum(4, np.ceil(MIN_INTERVALS * spans / length).astype(int))
        kinks = _kinked_supports(bridge, sup)
        while True:
            knots = _knots(sup, per_span)
            phi, dphi, ddphi = (np.ascontiguousarray(np.asarray(f(knots), dtype=float)) for f in
                                (bridge.shapes, bridge.shape_slopes, bridge.shape_curvatures))
            if kinks.size:
                knots, phi, dphi, ddphi = _double_knots(bridge, knots, phi, dphi, ddphi, kinks)
            # the protocol gives zero outside [0, length]: take the one-sided values at the ends
            for arr, fn in ((phi, bridge.shapes), (dphi, bridge.shape_slopes), (ddphi, bridge.shape_curvatures)):
                eps = 1e-12 * length
                arr[0] = np.asarray(fn(np.array([eps])))[0] if not np.any(arr[0]) else arr[0]
                arr[-1] = np.asarray(fn(np.array([length - eps])))[0] if not np.any(arr[-1]) else arr[-1]
            if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(dphi)) and np.all(np.isfinite(ddphi))):
                raise InputError("bridge.modes", "the mode shapes give non-finite values")
            err = _table_error(bridge, knots, phi, dphi, ddphi)
            if err <= SHAPE_TOLERANCE:
                break
            if 2 * knots.size > MAX_KNOTS:
                raise InputError("bridge.modes", f"the mode shapes cannot be tabulated to {SHAPE_TOLERANCE:g} "
                                 f"with {MAX_KNOTS} knots (error {err:.2g}): are they smooth?")
            per_span = 2 * per_span
        table = ShapeTable(length, 0.0, knots, phi, dphi, ddphi, err)
    try:
        object.__setattr__(bridge, "_shape_table", table)
    except (AttributeError, TypeError):  # pragma: no cover - objects with __slots__
        pass
    return table


def _kinked_supports(bridge, sup) -> np.ndarray:
    """Interior supports where a shape's slope or curvature jumps (left and right limits differ).

    The slope of torsion modes of a continuous deck; the curvature where the bending stiffness
    changes or the support is fixed.
    """
    inner = sup[1:-1]
    if inner.size == 0:
        return inner
    eps = 1e-9 * float(bridge.length)
    probe = np.linspace(0.0, float(bridge.length), 257)
    jump = np.zeros(inner.size, dtype=bool)
    for f in (bridge.shape_slopes, bridge.shape_curvatures):
        left = np.asarray(f(inner - eps), dtype=float)
        right = np.asarray(f(inner + eps), dtype=float)
        scale = np.abs(np.asarray(f(probe))).max(axis=0)
        jump |= np.any(np.abs(left - right) > 1e-4 * np.where(scale > 0.0, scale, 1.0), axis=1)
    return inner[jump]


def _double_knots(bridge, knots, phi, dphi, ddphi, kinks):
    """Insert a second knot at each kinked support: left-hand limits first, right-hand second."""
    eps = 1e-12 * float(bridge.length)
    idx = np.searchsorted(knots, kinks)
    left = [np.asarray(f(kinks - eps), dtype=float) for f in
            (bridge.shapes, bridge.shape_slopes, bridge.shape_curvatures)]
    right = [np.asarray(f(kinks + eps), dtype=float) for f in
             (bridge.shapes, bridge.shape_slopes, bridge.shape_curvatures)]
    out = []
    for arr, lv, rv in zip((phi, dphi, ddphi), left, right):
        a = arr.copy()
        a[idx] = rv
        out.append(np.ascontiguousarray(np.insert(a, idx, lv, axis=0)))
    return (np.ascontiguousarray(np.insert(knots, idx, kinks)), *out)


def output_positions(options) -> np.ndarray:
    """Output points as fractions of the bridge length: ``options.positions`` or ``(position,)``."""
    pos = getattr(options, "positions", None)
    return np.asarray(pos if pos else (options.position,), dtype=float)


def output_matrix(bridge, options) -> np.ndarray:
    """Rows ``c_j`` (shape ``(n_out, M)``): the deflection at output point ``j`` is ``c_j . q``.

    The points are :func:`output_positions` of the bridge length, on the line
    ``options.output_eccentricity`` (a :class:`~trainbridge.structures.torsion.DeckLine`;
    ``None``: the loaded line, i.e. the structure's own shapes). Exact shapes, not interpolated.
    """
    x = output_positions(options) * float(bridge.length)
    y = getattr(options, "output_eccentricity", None)
    if y is not None:
        c = bridge.line_shapes(x, float(y))
    else:
        c = bridge.shapes(x)
    return np.ascontiguousarray(np.asarray(c, dtype=float).reshape(x.size, int(bridge.modes)))


def twist_rows(bridge) -> np.ndarray:
    """Rows of the deck twist whose largest ``|row @ q|`` is the largest twist over the deck,
    shape ``(n, M)`` (``(0, M)``: no torsion).

    The rows of the twist grid (:func:`trainbridge.structures.torsion.twist_matrix`) reduced to
    those that can be the largest for some modal state (:func:`governing_rows`).
    """
    from ..structures.torsion import twist_matrix

    return governing_rows(twist_matrix(bridge))


GOVERNING_MAX_RANK = 8
"""Above this many independent columns the rows are kept as they are (the hull grows costly)."""


def governing_rows(rows) -> np.ndarray:
    """The rows ``a_r`` that attain ``max_r |a_r . q|`` for some ``q``.

    ``max_r |a_r . q|`` is the support function of the convex hull of ``{a_r, -a_r}`` in the
    direction ``q``; a linear function takes its maximum over a polytope at a vertex, so the
    hull's vertices give the same maximum as all the rows, for every ``q`` (to rounding). The
    rows are first written in the basis of their own span (singular vectors), where the hull is
    full-dimensional. With rank 1 one row remains; above :data:`GOVERNING_MAX_RANK`, or if the
    hull cannot be formed, all rows are kept.
    """
    a = np.ascontiguousarray(np.asarray(rows, dtype=float))
    n = a.shape[0]
    if n <= 2:
        return a
    _, sv, vt = np.linalg.svd(a, full_matrices=False)
    if not sv[0] > 0.0:
        return a[:1]
    k = int(np.sum(sv > 1e-12 * sv[0]))
    p = a @ vt[:k].T
    if k == 1:
        return a[[int(np.argmax(np.abs(p[:, 0])))]]
    if k > GOVERNING_MAX_RANK:
        return a
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(np.vstack([p, -p]))
    except (QhullError, ValueError):
        return a
    keep = np.unique(hull.vertices % n)
    return np.ascontiguousarray(a[keep])


def check_structure(bridge) -> None:
    """Protocol attributes the interaction solvers need, with one clear error if one is wrong."""
    m = int(bridge.modes)
    for name in ("frequencies", "dampings", "modal_masses"):
        a = np.asarray(getattr(bridge, name), dtype=float)
        if a.shape != (m,) or not np.all(np.isfinite(a)):
            raise InputError(f"bridge.{name}", f"expected {m} finite values, got shape {a.shape}")
    if np.any(np.asarray(bridge.modal_masses) <= 0.0):
        raise InputError("bridge.modal_masses", "modal masses must be positive")
    if not (float(bridge.length) > 0.0 and math.isfinite(float(bridge.length))):
        raise InputError("bridge.length", f"must be positive, got {bridge.length!r}")
