"""Simply supported Euler-Bernoulli beam by modal superposition.

Conventions
------------------------
* SI units: span [m], mass per length [kg/m], bending stiffness [N m^2],
  frequencies [Hz], circular frequencies [rad/s].
* ``x`` is measured from the left (entry) support, ``0 <= x <= L``.
* Deflections are positive **downward**, measured from the unloaded beam.
* Mode ``i`` (1-based) has shape ``phi_i(x) = sin(i pi x / L)``, modal mass
  ``m L / 2`` and circular frequency ``omega_i = (i pi / L)^2 sqrt(EI / m)``;
  hence ``EI = m (2 L^2 n0 / pi)^2`` for a first frequency ``n0``.
* Modal coordinates are ordered by mode number: ``q = [q_1, ..., q_M]``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError, check_finite, check_positive
from .structures.protocol import StructureBase


@dataclass(frozen=True)
class Bridge(StructureBase):
    """A simply supported beam, given by its first frequency *or* its stiffness.

    Parameters
    ----------
    span : float
        Span ``L`` between supports [m].
    mass_per_length : float
        Mass per unit length ``m`` [kg/m].
    frequency : float, optional
        First natural frequency ``n0`` [Hz]. Exactly one of ``frequency`` and
        ``bending_stiffness`` must be given.
    bending_stiffness : float, optional
        Bending stiffness ``EI`` [N m^2].
    damping : float or sequence of float
        Damping ratio of critical: one value for every mode, or one per mode.
    modes : int
        Number of bending modes ``M`` kept in the modal superposition.

    Examples
    --------
    >>> b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01)
    >>> round(b.frequencies[0], 6)
    6.0
    """

    span: float
    mass_per_length: float
    frequency: float | None = None
    bending_stiffness: float | None = None
    damping: float | tuple[float, ...] = 0.01
    modes: int = 1

    def __post_init__(self):
        set_ = lambda name, v: object.__setattr__(self, name, v)  # noqa: E731
        set_("span", check_positive("bridge.span", self.span))
        set_("mass_per_length", check_positive("bridge.mass_per_length", self.mass_per_length))
        if (self.frequency is None) == (self.bending_stiffness is None):
            raise InputError(
                "bridge.frequency",
                "give exactly one of frequency and bending_stiffness",
            )
        if self.frequency is not None:
            set_("frequency", check_positive("bridge.frequency", self.frequency))
        else:
            set_(
                "bending_stiffness",
                check_positive("bridge.bending_stiffness", self.bending_stiffness),
            )
        if isinstance(self.modes, bool) or not isinstance(self.modes, (int, np.integer)):
            raise InputError("bridge.modes", f"must be a positive integer, got {self.modes!r}")
        if self.modes < 1:
            raise InputError("bridge.modes", f"must be at least 1, got {self.modes!r}")
        set_("modes", int(self.modes))
        if np.ndim(self.damping) == 0:
            z = check_finite("bridge.damping", self.damping)
            zetas = (z,)
        else:
            zetas = tuple(check_finite("bridge.damping", z) for z in self.damping)
            if len(zetas) != self.modes:
                raise InputError(
                    "bridge.damping",
                    f"{len(zetas)} per-mode values given for {self.modes} modes",
                )
        for z in zetas:
            if not 0.0 <= z < 1.0:
                raise InputError("bridge.damping", f"must lie in [0, 1), got {z!r}")
        set_("damping", zetas[0] if np.ndim(self.damping) == 0 else zetas)

    # -- derived properties -------------------------------------------------
    @property
    def first_frequency(self) -> float:
        """First natural frequency ``n0`` [Hz]."""
        if self.frequency is not None:
            return self.frequency
        return math.pi / (2.0 * self.span**2) * math.sqrt(self.bending_stiffness / self.mass_per_length)

    @property
    def stiffness(self) -> float:
        """Bending stiffness ``EI`` [N m^2]."""
        if self.bending_stiffness is not None:
            return self.bending_stiffness
        return self.mass_per_length * (2.0 * self.span**2 * self.frequency / math.pi) ** 2

    @property
    def modal_mass(self) -> float:
        """Modal mass of every mode, ``m L / 2`` [kg]."""
        return 0.5 * self.mass_per_length * self.span

    # -- structure protocol (every solver reads a bridge through these) ---
    @property
    def length(self) -> float:
        """Extent of the bridge along the track, entry abutment (x = 0) to exit [m]."""
        return self.span

    @property
    def modal_masses(self) -> np.ndarray:
        """Generalized mass ``int m phi_i^2 dx`` of each mode [kg], shape ``(M,)``."""
        return np.full(self.modes, self.modal_mass)

    @property
    def support_positions(self) -> np.ndarray:
        """Positions of the supports along the track [m]."""
        return np.array([0.0, self.span])

    @property
    def sine_span(self) -> float | None:
        """``L`` when mode ``i`` is exactly ``sin(i pi x / L)`` on ``[0, L]`` (closed-form fast paths), else None."""
        return self.span

    @property
    def support_kinds(self) -> tuple:
        """Both ends pinned."""
        return ("pinned", "pinned")

    @property
    def mode_numbers(self) -> np.ndarray:
        """Mode numbers ``1..M``."""
        return np.arange(1, self.modes + 1)

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies ``n_i = i^2 n0`` [Hz], shape ``(M,)``."""
        return self.mode_numbers**2 * self.first_frequency

    @property
    def omegas(self) -> np.ndarray:
        """Circular natural frequencies ``omega_i`` [rad/s], shape ``(M,)``."""
        return 2.0 * math.pi * self.frequencies

    @property
    def dampings(self) -> np.ndarray:
        """Damping ratio of each mode, shape ``(M,)``."""
        return np.broadcast_to(np.asarray(self.damping, dtype=float), (self.modes,)).copy()

    @property
    def period(self) -> float:
        """First-mode period ``1 / n0`` [s]."""
        return 1.0 / self.first_frequency

    def static_midspan_deflection(self, load: float) -> float:
        """Exact Euler-Bernoulli midspan deflection ``P L^3 / (48 EI)`` [m] under a central point load ``load`` [N]."""
        return load * self.span**3 / (48.0 * self.stiffness)

    def influence_deflection(self, x_read, x_load) -> np.ndarray:
        """Exact static deflection [m] at ``x_read`` [m] under a unit load [N] at ``x_load`` [m].

        Euler-Bernoulli simply supported beam (e.g. Timoshenko & Young, *Theory of
        Structures*): for ``x <= b``, ``w = (L - b) x (L^2 - (L - b)^2 - x^2) / (6 L EI)``,
        mirrored for ``x > b``. Not truncated to modes. ``x_read`` and ``x_load`` broadcast
        against each other; zero for a load or a reading point off the bridge.
        """
        L, EI = self.span, self.stiffness
        x = np.asarray(x_read, dtype=float)
        b = np.asarray(x_load, dtype=float)
        left = (L - b) * x * (L**2 - (L - b) ** 2 - x**2) / (6.0 * L * EI)
        right = b * (L - x) * (L**2 - b**2 - (L - x) ** 2) / (6.0 * L * EI)
        w = np.where(x <= b, left, right)
        return np.where((b >= 0.0) & (b <= L) & (x >= 0.0) & (x <= L), w, 0.0)

    # -- mode shapes ---------------------------------------------------------
    def shapes(self, x) -> np.ndarray:
        """Mode shapes at positions ``x`` [m]: array of shape ``x.shape + (M,)``.

        Positions outside ``[0, L]`` give zero (the track off the bridge is rigid).
        """
        x = np.asarray(x, dtype=float)
        k = self.mode_numbers * math.pi / self.span
        phi = np.sin(x[..., None] * k)
        inside = (x >= 0.0) & (x <= self.span)
        return np.where(inside[..., None], phi, 0.0)

    def shape_slopes(self, x) -> np.ndarray:
        """First derivative ``dphi_i/dx`` at ``x`` [1/m], zero off the bridge."""
        x = np.asarray(x, dtype=float)
        k = self.mode_numbers * math.pi / self.span
        d = k * np.cos(x[..., None] * k)
        inside = (x >= 0.0) & (x <= self.span)
        return np.where(inside[..., None], d, 0.0)

    def shape_curvatures(self, x) -> np.ndarray:
        """Second derivative ``d2phi_i/dx2`` at ``x`` [1/m^2], zero off the bridge."""
        x = np.asarray(x, dtype=float)
        k = self.mode_numbers * math.pi / self.span
        d = -(k**2) * np.sin(x[..., None] * k)
        inside = (x >= 0.0) & (x <= self.span)
        return np.where(inside[..., None], d, 0.0)

    def replace(self, **changes) -> "Bridge":
        """A copy with some fields changed (validated again).

        Changing ``bending_stiffness`` clears ``frequency`` and vice versa.
        """
        if "bending_stiffness" in changes and "frequency" not in changes:
            changes["frequency"] = None
        if "frequency" in changes and "bending_stiffness" not in changes:
            changes["bending_stiffness"] = None
        return dataclasses.replace(self, **changes)
