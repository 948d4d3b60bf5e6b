"""Modal bending moments of a deck given by its modes (``[bridge] moment_file``).

A mode file gives the shapes but not the bending stiffness along the deck, so it gives
no bending moments. ``moment_file`` is a second file of the same form
(``position,mode_1,mode_2,...``, the same positions and columns as the mode file): the
bending moment of each mode per unit modal coordinate [N m], sagging positive, as an
FE program exports it. Between the tabulated points each column is a cubic spline
("not-a-knot"); the shear per unit modal coordinate is its derivative [N].

With tabulated modes the moments are the modal sum ``M = sum_i m_i(x) q_i(t)`` with the
modes of the file: the static correction of the mode-acceleration method needs the
deck's flexibility, which a mode file does not hold.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .modal import ModalBridge, read_modes_csv


class ModalBridgeWithMoments(ModalBridge):
    """A :class:`~trainbridge.structures.modal.ModalBridge` with the modal moments of each column.

    ``moments`` (n, K) at the same positions as the shapes [N m per unit modal coordinate].
    """

    def __init__(self, base: ModalBridge, moments, field_: str = "bridge.moment_file"):
        args = dict(base._args)
        super().__init__(**args)
        m = np.asarray(moments, float)
        if m.ndim != 2 or m.shape != base.table.shape:
            raise InputError(field_, f"{m.shape[0] if m.ndim == 2 else '?'} rows x "
                             f"{m.shape[1] if m.ndim == 2 else '?'} moment columns do not match the mode "
                             f"file's {base.table.shape[0]} positions x {base.table.shape[1]} shape columns")
        if not np.all(np.isfinite(m)):
            raise InputError(field_, "all values must be finite")
        from scipy.interpolate import CubicSpline

        x = base.positions
        s = CubicSpline(x - x[0], m[:, : base.modes], axis=0, bc_type="not-a-knot", extrapolate=False)
        object.__setattr__(self, "_moment_table", m)
        object.__setattr__(self, "_moment_splines", (s, s.derivative(1)))

    @property
    def moment_table(self) -> np.ndarray:
        """The modal moments as given [N m], shape ``(n, K)``."""
        return self._moment_table

    def replace(self, **changes) -> ModalBridgeWithMoments:
        return ModalBridgeWithMoments(super().replace(**changes), self._moment_table)

    def modal_moments_at(self, x) -> np.ndarray:
        """``m_i(x)`` [N m per unit modal coordinate], shape ``x.shape + (M,)`` (0 off the deck)."""
        return np.nan_to_num(self._moment_splines[0](np.asarray(x, float)), nan=0.0)

    def modal_shears_at(self, x) -> np.ndarray:
        """``v_i(x) = m_i'(x)`` [N per unit modal coordinate]."""
        return np.nan_to_num(self._moment_splines[1](np.asarray(x, float)), nan=0.0)


def with_moment_file(bridge: ModalBridge, path, field_: str = "bridge.moment_file") -> ModalBridgeWithMoments:
    """``bridge`` with the modal moments read from ``path`` (checked against its mode file)."""
    x, m = read_modes_csv(path, field_)
    if x.size != bridge.positions.size or not np.allclose(x, bridge.positions, rtol=0.0, atol=1e-9):
        raise InputError(field_, f"its {x.size} positions are not those of the mode file "
                         f"({bridge.positions.size} positions)")
    return ModalBridgeWithMoments(bridge, m, field_)


def modal_bridge_from_files(path, moment_file=None, **keys):
    """The ``type = "modes"`` structure: mode shapes from ``path``, modal moments from ``moment_file``."""
    bridge = ModalBridge.from_csv(path, **keys)
    return with_moment_file(bridge, moment_file) if moment_file is not None else bridge
