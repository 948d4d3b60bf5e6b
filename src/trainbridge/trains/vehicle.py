"""Vehicles of the interaction models: linear mass-spring-damper systems.

DOF order: ``[z_t ; z_w]``: the ``n_internal`` internal DOFs
(car-body and bogie bounce and pitch, SIM semi-sprung masses) first, then one
vertical DOF per wheelset, axles front to rear. Displacements are positive
downward and measured from the train's static equilibrium on rigid track;
pitch rotations are positive nose-down (front end moving down). Static axle
loads ``P_k`` [N] are the forces the wheelsets press on a rigid rail in that
equilibrium.

The contact force of wheelset ``k`` (paper Eq. 6) is
``F = P - M_ww z_w'' - C_wt z_t' - C_ww z_w' - K_wt z_t - K_ww z_w``,
assuming no inertial coupling ``M_wt`` between wheelsets and internal DOFs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .axles import AxleTrain


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A train as one linear system over ``[z_t ; z_w]``.

    Parameters
    ----------
    name : str
        Train name.
    mass, damping_matrix, stiffness : ndarray, shape (n, n)
        Symmetric mass [kg, kg m^2], viscous damping [N s/m] and stiffness [N/m]
        matrices, ``n = n_internal + n_axles`` (``damping_matrix`` is the matrix ``C``;
        "damping" alone is a damping ratio elsewhere in the package).
    n_internal : int
        Number of internal DOFs ``z_t`` (the first rows).
    positions : ndarray, shape (n_axles,)
        Distance ``d_k`` of each wheelset behind the first [m].
    loads : ndarray, shape (n_axles,)
        Static axle loads ``P_k`` [N].
    model : str
        ``"sim"`` or ``"dim"`` (or another label for user vehicles).
    dof_names : tuple of str
        Optional name of each DOF, for diagnostics.
    carbody_cg : ndarray, shape (n_carbodies, n_internal), optional
        Vertical displacement of the centre of gravity of each car body (power and passenger
        cars, not bogies) as a combination of the internal DOFs, ``z_cg = carbody_cg @ z_t``
        (a row is not a unit vector when articulations eliminate a car body's bounce).
        Empty (0 rows) when the train has no car bodies (SIM).
    """

    name: str
    mass: np.ndarray
    damping_matrix: np.ndarray
    stiffness: np.ndarray
    n_internal: int
    positions: np.ndarray
    loads: np.ndarray
    model: str = "dim"
    dof_names: tuple = field(default=())
    carbody_cg: np.ndarray | None = None

    def __post_init__(self):
        axles = AxleTrain(self.name, self.positions, self.loads)  # validates layout
        n = self.n_internal + axles.n_axles
        for label in ("mass", "damping_matrix", "stiffness"):
            a = np.array(getattr(self, label), dtype=float)
            if a.shape != (n, n):
                raise InputError(f"vehicle.{label}", f"expected shape {(n, n)}, got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise InputError(f"vehicle.{label}", "must be finite")
            if not np.allclose(a, a.T, rtol=1e-10, atol=1e-9 * max(1.0, np.abs(a).max())):
                raise InputError(f"vehicle.{label}", "must be symmetric")
            a.setflags(write=False)
            object.__setattr__(self, label, a)
        if np.any(np.diag(self.mass)[: self.n_internal] <= 0.0):
            raise InputError("vehicle.mass", "every internal DOF needs a positive mass")
        if np.any(np.diag(self.mass) < 0.0):
            raise InputError("vehicle.mass", "masses must not be negative")
        cg = np.zeros((0, self.n_internal)) if self.carbody_cg is None else np.array(self.carbody_cg, dtype=float)
        if cg.ndim != 2 or cg.shape[1] != self.n_internal or not np.all(np.isfinite(cg)):
            raise InputError("vehicle.carbody_cg",
                             f"expected finite rows of {self.n_internal} values, got shape {cg.shape}")
        cg.setflags(write=False)
        object.__setattr__(self, "carbody_cg", cg)
        object.__setattr__(self, "positions", axles.positions)
        object.__setattr__(self, "loads", axles.loads)

    @property
    def n_axles(self) -> int:
        """Number of wheelsets."""
        return int(self.positions.size)

    @property
    def n_dofs(self) -> int:
        """Total number of DOFs ``n_internal + n_axles``."""
        return self.n_internal + self.n_axles

    @property
    def axles(self) -> AxleTrain:
        """The travelling-loads view of this vehicle (same positions and loads)."""
        return AxleTrain(self.name, self.positions, self.loads)

    @property
    def total_mass(self) -> float:
        """Total translational mass [kg], from the static loads (``sum P / g``)."""
        from ..units import GRAVITY

        return float(self.loads.sum() / GRAVITY)

    def blocks(self, matrix: str):
        """The ``(tt, tw, wt, ww)`` blocks of ``"mass"``, ``"damping_matrix"`` or ``"stiffness"``."""
        a = getattr(self, matrix)
        t = self.n_internal
        return a[:t, :t], a[:t, t:], a[t:, :t], a[t:, t:]
