"""A bridge given by its modes: tabulated shapes, frequencies and modal masses (FE export).

Conventions
-----------
* SI units: positions [m], frequencies [Hz], modal masses [kg].
* The table's positions run along the track; the bridge extends from the
  first position (the entry, ``x = 0`` for the solvers) to the last (the
  exit, ``x = length = positions[-1] - positions[0]``): positions are
  re-based, so a table in chainage works as it is.
* Shapes are vertical displacements at the rail, positive **downward**, in any
  scale; ``modal_masses[i]`` is the generalized mass ``int m phi_i^2 dx`` of
  column ``i`` *in that scale*.
* Between the tabulated points each shape is a quintic spline fitted
  separately on each span between supports (so that a kink at a support is
  kept): the interpolating spline of the values (scipy's
  ``make_interp_spline``, ``k = 5``, "not-a-knot" ends, which assume nothing
  about the supports), or, on a span tabulated more than twice
  :data:`LSQ_POINTS_PER_HALF_WAVE` intervals per half wave of its most wavy
  mode, the least-squares quintic on every few positions (the file's rounding
  over ``h^2`` would otherwise dominate the curvatures). The supports are the
  ends and every tabulated point where all the shapes kept vanish. Slopes and
  curvatures are the derivatives of that same spline; all three are zero off
  the bridge. This one spline is what every model uses: it is handed to the
  time-stepping kernels exactly (:meth:`ModalBridge.knot_table`, a piecewise
  quintic on its knots, which are file positions).
* Accuracy against the shapes the file was written from (a sine half wave at
  ``p`` equal intervals per half wave, 6 significant digits; largest error
  over the span relative to the mode's largest value, slope, curvature; in
  brackets the curvature away from the first and last interval):

  ====  ========  ========  ==========================
  p     shape     slope     curvature (interior)
  ====  ========  ========  ==========================
  4     3.0e-3    2.8e-2    1.7e-1 (6e-3)
  8     3.3e-5    6.0e-4    7.2e-3 (3e-4)
  16    7.5e-7    3.4e-5    1.0e-3 (7e-4)
  40    4.7e-7    5.4e-5    6.6e-3 (1e-3)
  160   2.7e-7    5.9e-6    6.7e-4 (2e-4)
  ====  ========  ========  ==========================

  A mode kept with fewer than :data:`MIN_POINTS_PER_HALF_WAVE` intervals in a
  half wave on a span is refused.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..inputfiles import MAX_PROFILE_BYTES, read_text
from ._checks import check_damping, check_modes
from .protocol import StructureBase

MAX_POSITION = 1e7
"""Largest |position| of a modes file [m] (10 000 km: beyond, no bridge and float trouble)."""
MAX_SHAPE = 1e100
"""Largest |mode shape value| of a modes file (any scale is allowed below it)."""
MIN_POINTS = 4
"""Positions needed in a modes file, and between two supports."""

MIN_POINTS_PER_HALF_WAVE = 4
"""A mode kept with fewer tabulated intervals per half wave is refused (too coarse to interpolate)."""

LSQ_POINTS_PER_HALF_WAVE = 12
"""Knot intervals per half wave of a least-squares fit (a span tabulated more than twice as finely)."""

DELIMITERS = (",", ";", "\t")
"""Column separators of a modes file (the first found in the header row is used)."""


class ModalBridge(StructureBase):
    """A bridge given by tabulated mode shapes, their frequencies and their modal masses.

    Immutable: build a changed copy with :meth:`replace`.

    Parameters
    ----------
    positions : array, shape (n,)
        Positions along the track [m], strictly increasing (entry first).
    shapes : array, shape (n, K)
        Mode shapes at ``positions``, one column per mode (downward positive).
    frequencies : array, shape (K,)
        Natural frequencies [Hz], positive and ascending.
    modal_masses : array, shape (K,)
        Generalized masses of the columns as given [kg], positive.
    damping : float or sequence of float
        Damping ratio: one value, or one per mode kept.
    modes : int, optional
        Keep only the first ``modes`` columns (default all).
    name : str
        A label (e.g. the file name).
    support_positions : array, optional
        Support positions [m] from the entry; by default the ends and every
        tabulated point where all shapes vanish (``|phi| <= 1e-9 max |phi|``).
    """

    _FIELDS = ("positions", "shapes", "frequencies", "modal_masses", "damping", "modes", "name",
               "support_positions")

    def __init__(self, positions, shapes, frequencies, modal_masses, damping=0.01, modes=None,
                 name="modes", support_positions=None):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        x = _array("bridge.positions", positions, 1)
        if x.size < MIN_POINTS:
            raise InputError(
                "bridge.positions", f"need at least {MIN_POINTS} positions, got {x.size}"
            )
        if np.any(np.diff(x) <= 0.0):
            k = int(np.flatnonzero(np.diff(x) <= 0.0)[0]) + 1
            raise InputError(
                "bridge.positions", f"positions must increase strictly (position {k + 1}: {x[k]!r})"
            )
        phi = _array("bridge.shapes", shapes, 2)
        if phi.shape[0] != x.size:
            raise InputError(
                "bridge.shapes", f"{phi.shape[0]} rows of shapes for {x.size} positions"
            )
        K = phi.shape[1]
        f = _array("bridge.frequencies", frequencies, 1)
        mm = _array("bridge.modal_masses", modal_masses, 1)
        for field_, a in (("bridge.frequencies", f), ("bridge.modal_masses", mm)):
            if a.size != K:
                raise InputError(field_, f"{a.size} values given for {K} mode shape columns")
            if np.any(a <= 0.0):
                raise InputError(field_, "all values must be positive")
        if np.any(np.diff(f) < 0.0):
            raise InputError("bridge.frequencies", "must be in ascending order (lowest mode first)")
        peak = np.max(np.abs(phi), axis=0)
        if np.any(peak == 0.0):
            i = int(np.flatnonzero(peak == 0.0)[0])
            raise InputError("bridge.shapes", f"mode shape column {i + 1} is zero everywhere")
        modes = K if modes is None else check_modes(modes)
        if modes > K:
            raise InputError(
                "bridge.modes", f"{modes} modes asked, the table has {K} shape columns"
            )
        if support_positions is not None:
            support_positions = _array("bridge.support_positions", support_positions, 1)
            support_positions.flags.writeable = False
        for a in (x, phi, f, mm):
            a.flags.writeable = False
        set_("_args", dict(positions=x, shapes=phi, frequencies=f, modal_masses=mm,
                           damping=check_damping(damping, modes), modes=modes, name=str(name),
                           support_positions=support_positions))
        set_("_knot_table", _knot_table(x - x[0], phi[:, :modes], self.support_positions))

    def __setattr__(self, name, value):
        raise AttributeError(f"ModalBridge is immutable; use replace({name}=...)")

    def __repr__(self):
        a = self._args
        return (f"ModalBridge(name={a['name']!r}, length={self.length:g}, modes={a['modes']}, "
                f"frequencies={np.round(self.frequencies, 4).tolist()})")

    @property
    def positions(self) -> np.ndarray:
        """Tabulated positions as given [m] (read-only)."""
        return self._args["positions"]

    @property
    def table(self) -> np.ndarray:
        """Tabulated shapes as given, every column [-] (read-only), shape ``(n, K)``."""
        return self._args["shapes"]

    @property
    def damping(self):
        """Damping ratio: one value, or a tuple per mode."""
        return self._args["damping"]

    @property
    def modes(self) -> int:
        """Number of modes kept ``M``."""
        return self._args["modes"]

    @property
    def name(self) -> str:
        """Label of the modes (e.g. the file name)."""
        return self._args["name"]

    @classmethod
    def from_csv(cls, path, frequencies, modal_masses, damping=0.01, modes=None, name=None):
        """Read the shapes from a modes file (see :func:`read_modes_csv`).

        A table the interpolation refuses is named as the file (``bridge.file``).
        """
        x, phi = read_modes_csv(path)
        try:
            return cls(x, phi, frequencies, modal_masses, damping, modes, name or Path(path).name)
        except InputError as e:
            if e.field in ("bridge.positions", "bridge.shapes"):
                raise InputError("bridge.file", f"{Path(path).name}: {e.reason}") from None
            raise

    def replace(self, **changes) -> "ModalBridge":
        """A copy with some constructor arguments changed (validated again)."""
        unknown = set(changes) - set(self._FIELDS)
        if unknown:
            raise TypeError(f"ModalBridge has no field {sorted(unknown)[0]!r}")
        return ModalBridge(**{**self._args, **changes})

    @property
    def max_modes(self) -> int:
        """The shape columns of the table: :meth:`replace` gives at most that many modes."""
        return int(np.shape(self._args["shapes"])[1])

    # -- structure protocol ----------------------------------------------------
    @property
    def length(self) -> float:
        """Extent along the track, last minus first position [m]."""
        return float(self.positions[-1] - self.positions[0])

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies of the modes kept [Hz], shape ``(M,)``."""
        return self._args["frequencies"][: self.modes].copy()

    @property
    def omegas(self) -> np.ndarray:
        """Circular natural frequencies [rad/s], shape ``(M,)``."""
        return 2.0 * math.pi * self.frequencies

    @property
    def dampings(self) -> np.ndarray:
        """Damping ratio of each mode, shape ``(M,)``."""
        return np.broadcast_to(np.asarray(self.damping, dtype=float), (self.modes,)).copy()

    @property
    def modal_masses(self) -> np.ndarray:
        """Generalized masses of the shapes kept [kg], shape ``(M,)``."""
        return self._args["modal_masses"][: self.modes].copy()

    @property
    def first_frequency(self) -> float:
        """Lowest natural frequency [Hz]."""
        return float(self._args["frequencies"][0])

    @property
    def period(self) -> float:
        """``1 / first_frequency`` [s]."""
        return 1.0 / self.first_frequency

    @property
    def sine_span(self) -> None:
        """Always ``None``: tabulated shapes take the solvers' general path."""
        return None

    @property
    def support_positions(self) -> np.ndarray:
        """Support positions from the entry [m]: given, or the ends and the shapes' common zeros."""
        if self._args["support_positions"] is not None:
            return self._args["support_positions"].copy()
        phi = self.table[:, : self.modes]
        zero = np.all(np.abs(phi) <= 1e-9 * np.max(np.abs(phi), axis=0), axis=1)
        x = self.positions - self.positions[0]
        return np.unique(np.concatenate(([0.0, self.length], x[zero])))

    def shapes(self, x) -> np.ndarray:
        """Interpolated mode shapes at ``x`` [m]: array ``x.shape + (M,)``, zero off the bridge."""
        return self._evaluate(x, 0)

    def shape_slopes(self, x) -> np.ndarray:
        """Slopes of the spline shapes [1/m]: array ``x.shape + (M,)``, zero off the bridge."""
        return self._evaluate(x, 1)

    def shape_curvatures(self, x) -> np.ndarray:
        """Curvatures of the spline shapes [1/m^2]: ``x.shape + (M,)``, zero off the bridge."""
        return self._evaluate(x, 2)

    def knot_table(self) -> tuple:
        """``(knots, phi, phi', phi'')`` at the file's positions from the entry, each (n, M).

        The shapes between two knots are the quintic Hermite interpolant of these values
        (:func:`trainbridge.structures.interpolation.quintic_hermite`): exactly the spline of each span.
        An interior support is a double knot (left-hand limits, then right-hand ones).
        """
        return tuple(a.copy() for a in self._knot_table)

    def influence_deflection(self, x_read, x_load) -> np.ndarray:
        """Static deflection [m] at ``x_read`` under a unit load [N] at ``x_load`` (modal sum).

        ``sum_i phi_i(x_read) phi_i(x_load) / (M_i omega_i^2)`` over the modes
        kept: a truncated sum, which converges from below to the true static
        influence line as modes are added (every term is positive on the
        diagonal); with the lowest modes of a deck the first term dominates.
        ``x_read`` and ``x_load`` broadcast.
        """
        xr, xl = np.broadcast_arrays(np.asarray(x_read, float), np.asarray(x_load, float))
        k = 1.0 / (self.modal_masses * self.omegas**2)
        return np.einsum("...i,...i,i->...", self.shapes(xr), self.shapes(xl), k)

    def _evaluate(self, x, deriv: int) -> np.ndarray:
        from .interpolation import quintic_hermite

        x = np.asarray(x, dtype=float)
        knots = self._knot_table[0]
        out = quintic_hermite(*self._knot_table, x)[deriv]
        off = (x < 0.0) | (x > knots[-1])
        return np.where(off[..., None], 0.0, out)


def _knot_table(x, phi, supports) -> tuple:
    """Values, slopes and curvatures of the quintic spline of each span at its knots.

    ``supports`` [m] from the entry: those at tabulated positions split the table into spans
    fitted separately (a double knot at each interior one). A span tabulated more finely than
    :data:`LSQ_POINTS_PER_HALF_WAVE` intervals per half wave of its most wavy mode (twice over)
    is fitted by least squares on every few of its positions instead of interpolated: the
    rounding of the file's digits, divided by the spacing squared, would otherwise dominate the
    curvatures.
    """
    from scipy.interpolate import make_interp_spline, make_lsq_spline

    tol = 1e-9 * x[-1]
    cuts = [int(i) for i in np.flatnonzero(np.min(np.abs(x[:, None] - supports[None, :]), axis=1)
                                          <= tol)]
    cuts = sorted(set([0, x.size - 1] + cuts))
    parts = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        xs, ys = x[a:b + 1], phi[a:b + 1]
        if xs.size < MIN_POINTS:
            raise InputError(
                "bridge.positions",
                f"only {xs.size} positions between the supports at {x[a]:g} m and {x[b]:g} m from "
                f"the entry (all shapes vanish at both): at least {MIN_POINTS} needed",
            )
        target = LSQ_POINTS_PER_HALF_WAVE * _check_resolution(xs, ys, x[a])
        if xs.size - 1 > 2 * target:
            idx = np.unique(np.round(np.linspace(0, xs.size - 1, target + 1)).astype(int))
            knots = xs[idx]
            t = np.concatenate([np.full(6, knots[0]), knots[1:-1], np.full(6, knots[-1])])
            spline = make_lsq_spline(xs, ys, t, k=5, axis=0)
        else:
            knots = xs
            spline = make_interp_spline(xs, ys, k=5 if xs.size >= 6 else 3, axis=0)
        parts.append((knots, spline(knots), spline(knots, 1), spline(knots, 2)))
    return tuple(np.ascontiguousarray(np.concatenate([p[k] for p in parts])) for k in range(4))


def _check_resolution(xs, ys, start) -> int:
    """The most half waves of a mode on the span; refuse fewer than MIN_POINTS_PER_HALF_WAVE
    intervals per half wave."""
    most = 1
    for i in range(ys.shape[1]):
        col = ys[:, i]
        big = col[np.abs(col) > 1e-3 * float(np.abs(col).max())]
        half_waves = 1 + int(np.count_nonzero(np.diff(np.sign(big))))
        per = (xs.size - 1) / half_waves
        if per < MIN_POINTS_PER_HALF_WAVE and np.any(big):
            raise InputError(
                "bridge.shapes",
                f"mode {i + 1} has {half_waves} half waves on the span from {start:g} m with "
                f"{xs.size} positions ({per:.1f} intervals per half wave): tabulate at least "
                f"{MIN_POINTS_PER_HALF_WAVE} per half wave (8 or more for a shape within 1e-4)",
            )
        most = max(most, half_waves)
    return most


def _array(field_: str, values, ndim: int) -> np.ndarray:
    try:
        a = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field_, "expected numbers") from None
    if ndim == 1:
        a = np.atleast_1d(a)
    elif a.ndim == 1:
        a = a[:, None]
    if a.ndim != ndim:
        raise InputError(field_, f"expected a {ndim}-dimensional table of numbers")
    if not np.all(np.isfinite(a)):
        raise InputError(field_, "all values must be finite (found NaN or infinity)")
    return a


def read_modes_csv(path, field_: str = "bridge.file") -> tuple[np.ndarray, np.ndarray]:
    """Read a modes file as finite-element programs export it.

    A header row of column names (any names: the first column is the position
    along the track [m], every other column one mode shape), then one row per
    position. Columns are separated by commas, semicolons or tabs (the first of
    these found in the header row); with semicolons or tabs a decimal comma is
    read as a decimal point (``0,5`` is 0.5). Blank lines and lines starting
    with ``#`` are skipped; empty trailing cells (a separator at the end of
    every line) are dropped. Positions must increase strictly (a chainage is
    re-based by :class:`ModalBridge`); every value must be a finite number;
    every row must have as many values as the header.

    Returns
    -------
    positions : ndarray, shape (n,)
        As in the file [m].
    shapes : ndarray, shape (n, K)
        One column per mode.
    """
    p = Path(path)
    text = read_text(p, field_, MAX_PROFILE_BYTES)  # bounded: a device or a pipe is refused
    lines = [(n, line) for n, line in enumerate(text.lstrip("\ufeff").splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise InputError(field_, f"{p.name}: empty modes file")
    n0, head = lines[0]
    sep = next((d for d in DELIMITERS if d in head), None)
    if sep is None:
        raise InputError(field_, f"{p.name} line {n0}: expected a header row of column names "
                         f"separated by commas, semicolons or tabs, got {head.strip()[:60]!r}")
    decimal_comma = sep != ","
    rows = [(n, _cells(line, sep)) for n, line in lines]
    header = rows[0][1]
    if len(header) < 2:
        raise InputError(field_, f"{p.name} line {n0}: the header names {len(header)} column: "
                         "need the position and at least one mode")
    if all(_number(c, decimal_comma) is not None for c in header):
        raise InputError(field_, f"{p.name} line {n0}: expected a header row of column names "
                         f"(position, then one per mode), got numbers {sep.join(header)[:60]!r}")
    width = len(header)
    data = []
    for n, r in rows[1:]:
        if len(r) != width:
            raise InputError(
                field_, f"{p.name} line {n}: {len(r)} values, the header has {width} columns"
            )
        vals = []
        for c in r:
            v = _number(c, decimal_comma)
            if v is None:
                raise InputError(field_, f"{p.name} line {n}: not a number: {c!r}")
            if not math.isfinite(v):
                raise InputError(field_, f"{p.name} line {n}: not a finite number: {c!r}")
            vals.append(v)
        data.append(vals)
    if len(data) < MIN_POINTS:
        raise InputError(
            field_, f"{p.name}: need at least {MIN_POINTS} rows of positions, got {len(data)}"
        )
    a = np.array(data)
    x = a[:, 0]
    for col, limit, what in ((slice(0, 1), MAX_POSITION, "a position beyond"),
                             (slice(1, None), MAX_SHAPE, "a mode shape value beyond")):
        big = np.flatnonzero(np.any(np.abs(a[:, col]) > limit, axis=1))
        if big.size:
            raise InputError(field_, f"{p.name} line {rows[1 + big[0]][0]}: {what} ±{limit:g} "
                                     "(the products of the modal sums would overflow)")
    bad = np.flatnonzero(np.diff(x) <= 0.0)
    if bad.size:
        n = rows[1 + bad[0] + 1][0]
        raise InputError(
            field_,
            f"{p.name} line {n}: positions must increase strictly "
            f"({x[bad[0] + 1]!r} after {x[bad[0]]!r})",
        )
    return x, a[:, 1:]


def _cells(line: str, sep: str) -> list:
    """The stripped cells of a line (quotes removed), empty trailing cells dropped."""
    cells = [c.strip().strip('"').strip("'").strip() for c in next(csv.reader([line], delimiter=sep))]
    while cells and not cells[-1]:
        cells.pop()
    return cells


def _number(cell: str, decimal_comma: bool):
    """The number in ``cell``, or None (``1,5`` is 1.5 when ``decimal_comma``)."""
    if decimal_comma and "," in cell and "." not in cell:
        cell = cell.replace(",", ".")
    try:
        return float(cell)
    except ValueError:
        return None
