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
* Between the tabulated points each shape is a cubic spline ("not-a-knot" end
  conditions, which assume nothing about the supports), so slopes and
  curvatures exist; all three are zero off the bridge. The interpolation
  error is ``O(h^4)`` in the shapes and ``O(h^2)`` in the curvatures for a
  spacing ``h``: tabulate at least 20 points per half wave of the highest mode.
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
        from scipy.interpolate import CubicSpline

        s = CubicSpline(x - x[0], phi[:, :modes], axis=0, bc_type="not-a-knot", extrapolate=False)
        set_("_splines", (s, s.derivative(1), s.derivative(2)))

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
        """Read the shapes from a modes file (see :func:`read_modes_csv`)."""
        x, phi = read_modes_csv(path)
        return cls(x, phi, frequencies, modal_masses, damping, modes, name or Path(path).name)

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
        x = np.asarray(x, dtype=float)
        out = self._splines[deriv](x)
        return np.nan_to_num(out, nan=0.0)  # extrapolate=False: NaN off the bridge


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
    """Read a modes file: header ``position,mode_1,mode_2,...``, then one row per position.

    Blank lines and lines starting with ``#`` are skipped. Positions [m] must
    increase strictly; every value must be a finite number; every row must
    have as many values as the header.

    Returns
    -------
    positions : ndarray, shape (n,)
        As in the file [m].
    shapes : ndarray, shape (n, K)
        One column per mode.
    """
    p = Path(path)
    text = read_text(p, field_, MAX_PROFILE_BYTES)  # bounded: a device or a pipe is refused
    rows = [
        (n, r) for n, r in enumerate(csv.reader(text.splitlines()), start=1)
        if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")
    ]
    if not rows:
        raise InputError(field_, f"{p.name}: empty modes file")
    n0, header = rows[0]
    header = [h.strip().lower() for h in header]
    if not header[0].startswith("position") or len(header) < 2:
        raise InputError(
            field_,
            f"{p.name} line {n0}: expected a header 'position,mode_1,...', "
            f"got {','.join(header)!r}",
        )
    width = len(header)
    data = []
    for n, r in rows[1:]:
        if len(r) != width:
            raise InputError(
                field_, f"{p.name} line {n}: {len(r)} values, the header has {width} columns"
            )
        vals = []
        for c in r:
            try:
                v = float(c)
            except ValueError:
                raise InputError(
                    field_, f"{p.name} line {n}: not a number: {c.strip()!r}"
                ) from None
            if not math.isfinite(v):
                raise InputError(field_, f"{p.name} line {n}: not a finite number: {c.strip()!r}")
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
