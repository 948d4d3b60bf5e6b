"""A trivial bridge type for the registry test: a deck given by its sine modes' modal data.

The whole type is this module plus one ``register_bridge_type(...)`` call
(tests/test_registry.py): a table with the keys ``length`` [m], ``modal_mass``
[kg] (of every mode, ``int m phi^2 dx``), ``frequencies`` [Hz] and ``damping``,
and a structure satisfying :class:`trainbridge.structures.protocol.Structure`
(derived from its ``StructureBase``) with the shapes ``sin(i pi x / L)``.
"""

import math

import numpy as np

from trainbridge.fields import choice, number, numbers
from trainbridge.structures.protocol import StructureBase
from trainbridge.structures.tables import BridgeKeys, Damping


class SineModesTable(BridgeKeys):
    """``type = "sine-modes"``: a deck given by the modal data of its sine modes."""

    type: choice("bridge type", ["sine-modes"])
    length: number("length between the supports", "m", gt=0.0)
    modal_mass: number("modal mass of every mode", "kg", gt=0.0)
    frequencies: numbers("natural frequency of mode i = 1, 2...", "Hz", what="frequencies [Hz]",
                         gt=0.0)
    damping: Damping | None = None
    modes: int | None = None  # the factory passes it; the number of frequencies decides


class SineModes(StructureBase):
    """Modes ``sin(i pi x / L)`` with given frequencies and one modal mass (no torsion: the
    defaults of :class:`StructureBase` for the rest of the protocol)."""

    def __init__(self, length, modal_mass, frequencies, damping, modes=None):
        self.length = float(length)
        self._mass = float(modal_mass)
        self._f = np.asarray(frequencies, dtype=float)
        self.modes = self._f.size
        self._zeta = np.broadcast_to(np.asarray(damping, dtype=float), self._f.shape).copy()

    frequencies = property(lambda self: self._f.copy())
    omegas = property(lambda self: 2 * math.pi * self._f)
    dampings = property(lambda self: self._zeta.copy())
    modal_masses = property(lambda self: np.full(self.modes, self._mass))
    first_frequency = property(lambda self: float(self._f[0]))
    period = property(lambda self: 1.0 / float(self._f[0]))
    support_positions = property(lambda self: np.array([0.0, self.length]))
    sine_span = property(lambda self: self.length)

    def _sine(self, x, deriv):
        x = np.asarray(x, dtype=float)
        k = np.arange(1, self.modes + 1) * math.pi / self.length
        arg = x[..., None] * k
        out = [np.sin(arg), k * np.cos(arg), -k**2 * np.sin(arg)][deriv]
        on = (x >= 0.0) & (x <= self.length)
        return np.where(on[..., None], out, 0.0)

    def shapes(self, x):
        return self._sine(x, 0)

    def shape_slopes(self, x):
        return self._sine(x, 1)

    def shape_curvatures(self, x):
        return self._sine(x, 2)

    def influence_deflection(self, x_read, x_load):
        """Modal sum of the static deflection [m] under a unit load (exact as modes -> infinity)."""
        k = self.omegas**2 * self._mass  # modal stiffnesses [N/m]
        return np.sum(self.shapes(x_read) * self.shapes(x_load) / k, axis=-1)

    def replace(self, **changes):
        args = {"length": self.length, "modal_mass": self._mass, "frequencies": self._f,
                "damping": self._zeta, **changes}
        return SineModes(**args)
