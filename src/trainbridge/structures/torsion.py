"""Uniform (St-Venant) torsion of a deck with fork supports, and the deck seen from a track line.

Model
-----
The deck rotates by ``theta(x, t)`` [rad] about its axis (the centre line of the
cross-section, ``y = 0``); a point of the deck at transverse offset ``y`` [m]
moves down by ``w(x, t) + y theta(x, t)``. Sign convention: ``y`` positive on
one side of the deck axis (the side of the first track), ``theta`` positive
when that side goes down, so a downward load ``P`` at ``y = e`` applies the
torque ``P e`` (positive). Uniform torsion (no warping), torsional stiffness
``GJ`` [N m^2] and polar mass moment ``I_p`` [kg m^2/m] constant along the deck:

    I_p theta'' - GJ theta_xx = t(x, t)        (t: torque per length [N m/m])

with **fork supports** (``theta = 0``) at every support of the bending
structure. The spans then vibrate in torsion independently: on the span
``[a, b]`` of length ``l = b - a`` the modes are
``theta_n(x) = sin(n pi (x - a) / l)`` (zero outside the span), with
``omega_n = (n pi / l) sqrt(GJ / I_p)`` and modal mass ``int I_p theta_n^2 dx =
I_p l / 2``. The ``torsion_modes`` lowest of them over all spans are kept,
ordered by frequency (spans in the direction of travel for equal
frequencies). For one simply supported span these are ``sin(i pi x / L)``,
``i = 1..T``.

The deck seen from a line
-------------------------
A :class:`TorsionalDeck` holds the bending structure (a
:class:`~trainbridge.bridge.Bridge` or a
:class:`~trainbridge.structures.continuous.ContinuousBeam`) and its torsion
modes. :meth:`TorsionalDeck.on_line` gives the :class:`DeckLine` view: the
structure protocol with the ``M`` bending modes followed by the ``T``
torsion modes (DOF order ``[q_1..q_M, q_theta_1..q_theta_T]``), the shape of
torsion mode ``j`` being ``e theta_j(x)`` for the line at eccentricity ``e``.
A train running on that line sees exactly these shapes: its axle force
``P`` enters mode ``j`` as ``e theta_j(x_k) P`` (the torque ``P e``), and the
wheel follows ``w + e theta``. So every solver works on the view unchanged.
The response on another line ``y`` is read with :meth:`DeckLine.line_shapes`.

Frequencies are ascending within each group (bending, torsion), not over
the whole list; ``first_frequency`` is the first **bending** frequency (the
``n0`` of EN 1991-2 and of the analysis window), even when a torsion mode is
lower.

Deck twist (EN 1990 A2.4.4.2.2)
-------------------------------
The twist of the track over ``3 m`` with gauge ``s = 1.435 m`` is
``s (theta(x + 1.5) - theta(x - 1.5))`` [m over 3 m], ``theta = 0`` off the
deck. :func:`twist_grid` places the points ``x`` where it is read and
:func:`max_twist` takes its largest magnitude for any rotation field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_finite, check_positive
from ._checks import check_damping, check_modes
from .protocol import StructureBase

GAUGE = 1.435
"""Track gauge s [m] (standard gauge), the lever arm of the twist."""

TWIST_BASE = 3.0
"""Length of track over which the twist is measured [m] (EN 1990 A2.4.4.2.2)."""

TWIST_TOLERANCE = 1e-4
"""Relative bound on the grid's underestimate of the twist of the highest torsion wave kept:
grid spacing ``h`` with ``(k h)^2 / 8 <= TWIST_TOLERANCE`` (``k`` the largest torsion wave number)."""


# -- torsion modes ------------------------------------------------------------------

def torsion_modes_on(supports, n_modes: int, torsional_stiffness: float, polar_mass_moment: float):
    """The ``n_modes`` lowest torsion modes of a deck with fork supports at ``supports``.

    Parameters
    ----------
    supports : array_like
        Support positions [m], ascending, first 0, last the deck length.
    n_modes : int
    torsional_stiffness, polar_mass_moment : float
        ``GJ`` [N m^2], ``I_p`` [kg m^2/m].

    Returns
    -------
    start, end : ndarray, shape (T,)
        The span ``[start, end]`` [m] of each mode.
    numbers : ndarray of int, shape (T,)
        Half-waves ``n`` of each mode on its span.
    omegas : ndarray, shape (T,)
        ``(n pi / l) sqrt(GJ / I_p)`` [rad/s], ascending.
    """
    sup = np.asarray(supports, dtype=float)
    spans = np.diff(sup)
    c = math.sqrt(torsional_stiffness / polar_mass_moment)  # torsion wave speed [m/s]
    cand = [(n * math.pi / l * c, j, n) for j, l in enumerate(spans) for n in range(1, n_modes + 1)]
    cand.sort(key=lambda t: (t[0], t[1]))
    chosen = cand[:n_modes]
    j = np.array([t[1] for t in chosen], dtype=int)
    return (sup[j], sup[j + 1], np.array([t[2] for t in chosen], dtype=int),
            np.array([t[0] for t in chosen], dtype=float))


@dataclass(frozen=True, eq=False)
class TorsionalDeck:
    """A bending structure with uniform torsion and fork supports at every support.

    Parameters
    ----------
    bending : Bridge or ContinuousBeam
        The vertical bending model (its supports are the fork supports).
    torsional_stiffness : float
        ``GJ`` [N m^2].
    polar_mass_moment : float
        ``I_p`` [kg m^2/m], mass moment of inertia per length about the deck axis.
    torsion_modes : int
        Number of torsion modes ``T`` kept (the lowest).
    torsion_damping : float or sequence of float
        Damping ratio of every torsion mode, or one per torsion mode.
    half_width : float or None
        Half-width of the deck [m]: eccentricities beyond it are refused.
    """

    bending: object
    torsional_stiffness: float
    polar_mass_moment: float
    torsion_modes: int
    torsion_damping: float | tuple = 0.01
    half_width: float | None = None

    def __post_init__(self):
        set_ = lambda name, v: object.__setattr__(self, name, v)  # noqa: E731
        set_("torsional_stiffness", check_positive("bridge.torsional_stiffness", self.torsional_stiffness))
        set_("polar_mass_moment", check_positive("bridge.polar_mass_moment", self.polar_mass_moment))
        set_("torsion_modes", check_modes(self.torsion_modes, "bridge.torsion_modes"))
        set_("torsion_damping", check_damping(self.torsion_damping, self.torsion_modes, "bridge.damping"))
        if self.half_width is not None:
            set_("half_width", check_positive("bridge.half_width", self.half_width))
        start, end, numbers, omegas = torsion_modes_on(
            self.support_positions, self.torsion_modes, self.torsional_stiffness, self.polar_mass_moment)
        set_("_start", start)
        set_("_end", end)
        set_("_numbers", numbers)
        set_("_omegas", omegas)

    # -- geometry -------------------------------------------------------------
    @property
    def length(self) -> float:
        """Extent along the track [m]."""
        return float(self.bending.length)

    @property
    def support_positions(self) -> np.ndarray:
        """Support positions [m] (bending supports and fork supports)."""
        s = np.asarray(self.bending.support_positions, dtype=float)
        return np.unique(np.concatenate([[0.0, self.length], s[(s > 0.0) & (s < self.length)]]))

    # -- torsion modes ----------------------------------------------------------
    @property
    def torsion_omegas(self) -> np.ndarray:
        """Circular frequencies of the torsion modes [rad/s], ascending, shape (T,)."""
        return self._omegas.copy()

    @property
    def torsion_frequencies(self) -> np.ndarray:
        """Frequencies of the torsion modes [Hz], shape (T,)."""
        return self._omegas / (2.0 * math.pi)

    @property
    def torsion_dampings(self) -> np.ndarray:
        """Damping ratios of the torsion modes, shape (T,)."""
        return np.broadcast_to(np.asarray(self.torsion_damping, float), (self.torsion_modes,)).copy()

    @property
    def torsion_modal_masses(self) -> np.ndarray:
        """``int I_p theta_j^2 dx = I_p l / 2`` [kg m^2], shape (T,)."""
        return 0.5 * self.polar_mass_moment * (self._end - self._start)

    @property
    def torsion_wavenumbers(self) -> np.ndarray:
        """``n pi / l`` of each torsion mode [1/m], shape (T,)."""
        return self._numbers * math.pi / (self._end - self._start)

    @property
    def torsion_sine(self) -> tuple | None:
        """``(L, numbers)`` when the torsion modes are ``sin(n pi x / L)`` on one span, else None."""
        if self.support_positions.size == 2:
            return self.length, self._numbers.copy()
        return None

    def _rot(self, x, deriv: int) -> np.ndarray:
        x = np.asarray(x, dtype=float)[..., None]
        k = self.torsion_wavenumbers
        u = k * (x - self._start)
        # a mode lives on [start, end); the last span also owns its exit end
        inside = (x >= self._start) & ((x < self._end) | ((x == self._end) & (self._end >= self.length)))
        f = (np.sin(u), k * np.cos(u), -(k**2) * np.sin(u))[deriv]
        return np.where(inside, f, 0.0)

    def rotations(self, x) -> np.ndarray:
        """Torsion mode shapes ``theta_j(x)`` [rad per unit modal coordinate]: ``x.shape + (T,)``.

        At an interior support the value is 0 from both sides; the slope and
        curvature there are those of the span that starts at it.
        """
        return self._rot(x, 0)

    def rotation_slopes(self, x) -> np.ndarray:
        """``d theta_j / dx`` [1/m], ``x.shape + (T,)``."""
        return self._rot(x, 1)

    def rotation_curvatures(self, x) -> np.ndarray:
        """``d2 theta_j / dx2`` [1/m^2], ``x.shape + (T,)``."""
        return self._rot(x, 2)

    def static_rotation(self, x, x_load, torque: float = 1.0) -> np.ndarray:
        """Exact static rotation [rad] at ``x`` under a point torque [N m] at ``x_load``.

        Each span between fork supports is a torsion bar held at both ends:
        ``theta = T (x - a)(b - xi) / (GJ l)`` for ``x <= xi`` (and symmetric),
        zero in the other spans. ``x`` and ``x_load`` broadcast.
        """
        x, xi = np.broadcast_arrays(np.asarray(x, float), np.asarray(x_load, float))
        sup = self.support_positions
        j = np.clip(np.searchsorted(sup, xi, side="right") - 1, 0, sup.size - 2)
        a, b = sup[j], sup[j + 1]
        lo, hi = np.minimum(x, xi), np.maximum(x, xi)
        g = (lo - a) * (b - hi) / (b - a)
        same = (x >= a) & (x <= b) & (xi >= 0.0) & (xi <= self.length)
        return np.where(same, torque * g / self.torsional_stiffness, 0.0)

    # -- views ----------------------------------------------------------------
    def on_line(self, eccentricity: float, field: str = "train.eccentricity") -> "DeckLine":
        """The deck seen by a train on the line at ``eccentricity`` [m] from the deck axis."""
        return DeckLine(self, check_eccentricity(self, eccentricity, field))


def check_eccentricity(structure, value, field: str) -> float:
    """A finite eccentricity [m], within the deck's half-width when one is given."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InputError(field, f"expected a number of metres, got {value!r}")
    e = check_finite(field, value)
    hw = getattr(structure, "half_width", None)
    if hw is not None and abs(e) > hw:
        raise InputError(field, f"|{e:g}| m lies outside the deck (half-width {hw:g} m)")
    return float(e)


@dataclass(frozen=True, eq=False)
class DeckLine(StructureBase):
    """The structure protocol of a :class:`TorsionalDeck` seen from the line ``y = eccentricity``.

    Modes: the ``M`` bending modes, then the ``T`` torsion modes with shapes
    ``eccentricity * theta_j``. See the module docstring. ``twist``: the solvers read
    the deck twist (False: :meth:`without_twist`, the same modes and loads).
    """

    deck: TorsionalDeck
    eccentricity: float
    twist: bool = True

    torsion = True

    @property
    def reads_twist(self) -> bool:
        return self.twist

    def without_twist(self) -> "DeckLine":
        """The same deck and line, the twist not read (the sweeps whose twist is read elsewhere)."""
        return DeckLine(self.deck, self.eccentricity, twist=False)

    @property
    def support_kinds(self) -> tuple | None:
        return self.bending.support_kinds

    @property
    def max_modes(self) -> int | None:
        """Most bending modes :meth:`replace` can give."""
        return self.bending.max_modes

    # -- protocol -------------------------------------------------------------
    @property
    def bending(self):
        """The bending structure."""
        return self.deck.bending

    @property
    def length(self) -> float:
        return self.deck.length

    @property
    def span(self) -> float:
        """The bending structure's ``span`` (one span), else the length [m] (backwards compatibility)."""
        return float(getattr(self.bending, "span", self.length))

    @property
    def modes(self) -> int:
        return int(self.bending.modes) + self.deck.torsion_modes

    @property
    def bending_modes(self) -> int:
        """``M``: the first ``M`` modes are the bending modes."""
        return int(self.bending.modes)

    @property
    def omegas(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.bending.omegas, float), self.deck.torsion_omegas])

    @property
    def frequencies(self) -> np.ndarray:
        return self.omegas / (2.0 * math.pi)

    @property
    def dampings(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.bending.dampings, float), self.deck.torsion_dampings])

    @property
    def modal_masses(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.bending.modal_masses, float), self.deck.torsion_modal_masses])

    @property
    def first_frequency(self) -> float:
        """First bending frequency [Hz] (n0; the analysis window), see the module docstring."""
        return float(self.bending.first_frequency)

    @property
    def period(self) -> float:
        return 1.0 / self.first_frequency

    @property
    def support_positions(self) -> np.ndarray:
        return self.deck.support_positions

    @property
    def sine_span(self) -> None:
        """Always None: the modes are not ``sin(i pi x / L)``, i = 1..M (see :attr:`sine_modes`)."""
        return None

    @property
    def half_width(self) -> float | None:
        return self.deck.half_width

    @property
    def sine_modes(self) -> tuple | None:
        """``(L, numbers, amplitudes)`` when mode ``k`` is ``amplitudes[k] sin(numbers[k] pi x / L)``.

        Set for a simply supported span (sine bending and torsion modes): the
        sine fast paths of the kernels take per-mode numbers and amplitudes.
        """
        b = self.bending
        ts = self.deck.torsion_sine
        if getattr(b, "sine_span", None) is None or ts is None:
            return None
        n = np.concatenate([np.arange(1, b.modes + 1), ts[1]]).astype(float)
        a = np.concatenate([np.ones(b.modes), np.full(self.deck.torsion_modes, self.eccentricity)])
        return float(b.sine_span), n, a

    def _stack(self, x, bend, rot, y):
        x = np.asarray(x, dtype=float)
        return np.concatenate([np.asarray(bend(x), float), y * rot(x)], axis=-1)

    def shapes(self, x) -> np.ndarray:
        return self._stack(x, self.bending.shapes, self.deck.rotations, self.eccentricity)

    def shape_slopes(self, x) -> np.ndarray:
        return self._stack(x, self.bending.shape_slopes, self.deck.rotation_slopes, self.eccentricity)

    def shape_curvatures(self, x) -> np.ndarray:
        return self._stack(x, self.bending.shape_curvatures, self.deck.rotation_curvatures, self.eccentricity)

    def influence_deflection(self, x_read, x_load) -> np.ndarray:
        """Static deflection [m] on this line at ``x_read`` under a unit load on it at ``x_load``."""
        e = self.eccentricity
        return (np.asarray(self.bending.influence_deflection(x_read, x_load), float)
                + e * e * self.deck.static_rotation(x_read, x_load))

    # -- other lines, twist -------------------------------------------------------
    def line_shapes(self, x, y: float) -> np.ndarray:
        """Vertical displacement on the line ``y`` [m] per modal coordinate: ``x.shape + (M + T,)``."""
        return self._stack(x, self.bending.shapes, self.deck.rotations, float(y))

    def twist_shapes(self, x) -> np.ndarray:
        """``s (theta_j(x + 1.5) - theta_j(x - 1.5))`` per modal coordinate (zero for bending modes)."""
        x = np.asarray(x, dtype=float)
        h = 0.5 * TWIST_BASE
        tw = GAUGE * (self.deck.rotations(x + h) - self.deck.rotations(x - h))
        return np.concatenate([np.zeros(x.shape + (self.bending_modes,)), tw], axis=-1)

    def on_line(self, eccentricity: float, field: str = "output.eccentricity") -> "DeckLine":
        """The same deck seen from another line."""
        return self.deck.on_line(eccentricity, field)

    def replace(self, **changes):
        """A copy with bending fields changed (e.g. ``damping``)."""
        import dataclasses

        return DeckLine(dataclasses.replace(self.deck, bending=self.bending.replace(**changes)),
                        self.eccentricity, self.twist)


# -- the twist grid -------------------------------------------------------------------

def twist_grid(length: float, supports, wavenumber: float) -> np.ndarray:
    """Points ``x`` [m] where the twist ``s (theta(x + 1.5) - theta(x - 1.5))`` is read.

    The twist is nonzero for ``-1.5 < x < length + 1.5``; it has kinks where
    ``x +- 1.5`` crosses a support, so those points are on the grid, and
    between them the spacing is at most ``h = sqrt(8 TWIST_TOLERANCE) / k``
    (``k`` [1/m] the largest torsion wave number): for one torsion wave the
    largest sampled value is then at most ``(k h)^2 / 8 = TWIST_TOLERANCE``
    below the true maximum.
    """
    hb = 0.5 * TWIST_BASE
    sup = np.asarray(supports, dtype=float)
    brk = np.unique(np.concatenate([sup - hb, sup + hb]))
    brk = brk[(brk >= -hb) & (brk <= length + hb)]
    h = math.sqrt(8.0 * TWIST_TOLERANCE) / max(float(wavenumber), 1e-12)
    pts = [np.linspace(a, b, max(1, int(math.ceil((b - a) / h))) + 1)[:-1] for a, b in zip(brk[:-1], brk[1:])]
    return np.concatenate(pts + [brk[-1:]])


def deck_twist_grid(structure) -> np.ndarray:
    """:func:`twist_grid` of a :class:`DeckLine` or :class:`TorsionalDeck`."""
    deck = getattr(structure, "deck", structure)
    return twist_grid(deck.length, deck.support_positions, float(deck.torsion_wavenumbers.max()))


def twist_matrix(structure) -> np.ndarray:
    """Twist per modal coordinate at the points of :func:`deck_twist_grid`: ``(n_grid, M + T)``.

    A structure without torsion gives a ``(0, M)`` matrix (no twist).
    """
    if not structure.reads_twist:
        return np.zeros((0, int(structure.modes)))
    return np.ascontiguousarray(structure.twist_shapes(deck_twist_grid(structure)), dtype=float)


def max_twist(rotation, length: float, supports=None, wavenumber: float | None = None,
              gauge: float = GAUGE) -> float:
    """Largest ``|s (theta(x + 1.5) - theta(x - 1.5))|`` [m over 3 m] of a rotation field.

    Parameters
    ----------
    rotation : callable
        ``theta(x)`` [rad], vectorized over an array ``x`` [m], zero off the deck
        (values outside ``[0, length]`` are set to zero here), e.g. a static
        rotation (:meth:`TorsionalDeck.static_rotation`) or a modal sum at one instant.
    length : float
        Deck length [m].
    supports : array_like, optional
        Support positions [m] (default the two ends): kinks of the field.
    wavenumber : float, optional
        Largest wave number of the field [1/m] for the grid spacing (default
        ``pi / 3 m``: spacing 0.027 m).
    gauge : float
        Lever arm ``s`` [m], default :data:`GAUGE`.
    """
    sup = np.array([0.0, length]) if supports is None else np.asarray(supports, float)
    k = math.pi / TWIST_BASE if wavenumber is None else float(wavenumber)
    x = twist_grid(float(length), sup, k)
    hb = 0.5 * TWIST_BASE

    def theta(u):
        return np.where((u >= 0.0) & (u <= length), np.asarray(rotation(u), float), 0.0)

    return float(np.max(np.abs(gauge * (theta(x + hb) - theta(x - hb)))))


def on_line(structure, eccentricity: float, field: str = "train.eccentricity"):
    """``structure`` seen from the line at ``eccentricity`` [m].

    A deck with torsion modes gives its :class:`DeckLine`; a structure without
    torsion is the same from every line (the eccentricity has no effect) and is
    returned as it is, after the half-width check.
    """
    if hasattr(structure, "on_line"):
        return structure.on_line(eccentricity, field)
    check_eccentricity(structure, eccentricity, field)
    return structure
