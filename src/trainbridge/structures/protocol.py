"""The structure protocol: what every solver may read from a bridge.

A solver reads a bridge only through these attributes and methods, so that a
simply supported span (:class:`trainbridge.bridge.Bridge`), a continuous beam
(:class:`~trainbridge.structures.continuous.ContinuousBeam`) and modes exported
from a finite-element program (:class:`~trainbridge.structures.modal.ModalBridge`)
are interchangeable.

Conventions
-----------
* SI units: positions [m], frequencies [Hz], masses [kg].
* ``x`` runs along the track from the entry abutment (``x = 0``) to the exit
  (``x = length``); every shape is zero outside ``[0, length]`` (the track off
  the bridge is rigid).
* Deflections positive **downward**; a unit load is 1 N acting downward.
* Mode ``i`` (0-based in arrays) has shape ``phi_i(x)``, circular frequency
  ``omega_i`` and generalized mass ``M_i = int m phi_i^2 dx``, so that the modal
  equations read ``M_i (q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i) =
  sum_k phi_i(x_k) F_k`` and the deflection is ``w(x, t) = sum_i phi_i(x) q_i(t)``.
  Modes are ordered by ascending frequency.

Every structure class of trainbridge derives from :class:`StructureBase`, which
gives the members a structure without torsion has by default (no twist, shapes
the same on every line across the deck, supports of unknown kind). Solvers and
analyses read these members; they never probe a structure with ``hasattr`` or
``isinstance``.

Shape kinds (:attr:`Structure.shape_kind`):

* ``"sine"``: mode ``i`` is exactly ``sin(i pi x / L)`` on ``[0, L]``
  (:attr:`~Structure.sine_span` is ``L``): the closed-form fast paths;
* ``"sines"``: mode ``k`` is ``a_k sin(n_k pi x / L)`` (:attr:`~Structure.sine_modes`),
  e.g. the bending and torsion modes of a simply supported torsional deck;
* ``"tabulated"``: any other shapes, tabulated by the solvers.
"""

from __future__ import annotations

from typing import ClassVar, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Structure(Protocol):
    """A bridge seen by the solvers: its extent, its modes and its static influence line.

    Attributes
    ----------
    length : float
        Extent along the track, entry abutment ``x = 0`` to exit ``x = length`` [m].
    modes : int
        Number of modes ``M`` kept.
    frequencies : ndarray, shape (M,)
        Natural frequencies [Hz], ascending.
    omegas : ndarray, shape (M,)
        Circular natural frequencies [rad/s].
    dampings : ndarray, shape (M,)
        Damping ratio of each mode.
    modal_masses : ndarray, shape (M,)
        Generalized masses ``int m phi_i^2 dx`` [kg] of the shapes as returned
        by :meth:`shapes` (not necessarily ``m L / 2``, not equal across modes).
    first_frequency : float
        Lowest natural frequency [Hz].
    period : float
        ``1 / first_frequency`` [s].
    support_positions : ndarray
        Positions of the supports along the track [m] (span ends of a continuous deck).
    sine_span : float or None
        ``L`` when mode ``i`` is exactly ``sin(i pi x / L)``, ``i = 1..M``, on
        ``[0, L]`` (closed-form fast paths apply), else ``None``.
    sine_modes : tuple or None
        ``(L, numbers, amplitudes)`` when mode ``k`` is ``amplitudes[k] sin(numbers[k] pi x / L)``.
    shape_kind : str
        ``"sine"``, ``"sines"`` or ``"tabulated"`` (module docstring).
    torsion : bool
        The modes include torsion modes (a deck seen from one line across it).
    reads_twist : bool
        The solvers read the deck twist (``max_twist``) from :meth:`twist_shapes`.
    span_lengths : ndarray
        Lengths between consecutive supports [m].
    support_kinds : tuple or None
        Kind of each support from the entry (``"pinned"``, ``"fixed"`` or a spring
        stiffness [N/m]), ``None`` when unknown (modes from a file).
    max_modes : int or None
        Most modes :meth:`replace` can give (``None``: as many as asked).
    """

    length: float
    modes: int

    @property
    def frequencies(self) -> np.ndarray: ...

    @property
    def omegas(self) -> np.ndarray: ...

    @property
    def dampings(self) -> np.ndarray: ...

    @property
    def modal_masses(self) -> np.ndarray: ...

    @property
    def first_frequency(self) -> float: ...

    @property
    def period(self) -> float: ...

    @property
    def support_positions(self) -> np.ndarray: ...

    @property
    def sine_span(self) -> float | None: ...

    @property
    def sine_modes(self) -> tuple | None: ...

    @property
    def shape_kind(self) -> str: ...

    torsion: bool
    reads_twist: bool

    @property
    def span_lengths(self) -> np.ndarray: ...

    @property
    def support_kinds(self) -> tuple | None: ...

    @property
    def max_modes(self) -> int | None: ...

    def shapes(self, x) -> np.ndarray:
        """Mode shapes at ``x`` [m] (any shape): array ``x.shape + (M,)``, zero off the bridge."""
        ...

    def shape_slopes(self, x) -> np.ndarray:
        """``dphi_i/dx`` at ``x`` [1/m]: array ``x.shape + (M,)``, zero off the bridge."""
        ...

    def shape_curvatures(self, x) -> np.ndarray:
        """``d2phi_i/dx2`` at ``x`` [1/m^2]: array ``x.shape + (M,)``, zero off the bridge."""
        ...

    def influence_deflection(self, x_read, x_load) -> np.ndarray:
        """Static deflection [m] at ``x_read`` under a unit load [N] at ``x_load``.

        ``x_read`` and ``x_load`` [m] broadcast against each other; the result
        has their broadcast shape and is zero for a load or a reading point off
        the bridge.
        """
        ...

    def line_shapes(self, x, y: float) -> np.ndarray:
        """Vertical displacement on the line ``y`` [m] across the deck per modal coordinate."""
        ...

    def twist_shapes(self, x) -> np.ndarray:
        """Deck twist over 3 m of track per modal coordinate at ``x``: ``x.shape + (M,)``."""
        ...

    def without_twist(self) -> "Structure":
        """The same structure with :attr:`reads_twist` False (same modes and loads)."""
        ...

    def replace(self, **changes) -> "Structure":
        """A copy with constructor arguments changed (``modes``, ``damping``...), validated again."""
        ...


class StructureBase:
    """The defaults of the protocol: a structure without torsion.

    Subclasses provide the modal data and shapes (``length``, ``modes``, ``frequencies``,
    ``omegas``, ``dampings``, ``modal_masses``, ``support_positions``, ``sine_span``,
    ``shapes``, ``shape_slopes``, ``shape_curvatures``, ``influence_deflection``,
    ``replace``) and override what differs.
    """

    torsion: ClassVar[bool] = False
    reads_twist: ClassVar[bool] = False

    @property
    def sine_modes(self) -> tuple | None:
        """``(L, 1..M, ones)`` for sine modes, else ``None``."""
        L = self.sine_span
        if L is None:
            return None
        m = int(self.modes)
        return float(L), np.arange(1.0, m + 1.0), np.ones(m)

    @property
    def shape_kind(self) -> str:
        if self.sine_span is not None:
            return "sine"
        return "sines" if self.sine_modes is not None else "tabulated"

    @property
    def span_lengths(self) -> np.ndarray:
        sup = np.asarray(self.support_positions, dtype=float)
        return np.diff(sup) if sup.size >= 2 else np.array([float(self.length)])

    @property
    def support_kinds(self) -> tuple | None:
        return None

    @property
    def max_modes(self) -> int | None:
        return None

    def line_shapes(self, x, y: float) -> np.ndarray:
        """Without torsion every line across the deck moves alike: :meth:`shapes`."""
        return self.shapes(x)

    def twist_shapes(self, x) -> np.ndarray:
        """Without torsion the deck does not twist: zeros."""
        return np.zeros(np.shape(x) + (int(self.modes),))

    def without_twist(self):
        return self

