"""The time history of one passage, as every solver returns it: :class:`PassageResult`.

Time ``t = 0`` when axle 1 enters the bridge; displacements and accelerations
positive downward; contact forces compression positive (the conventions of
the package docstring). Its :meth:`~PassageResult.row` is the result row of
:mod:`trainbridge.rows`.

Data layer: solvers build it, analyses and io read it; plotting is imported
only by :meth:`~PassageResult.plot`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .rows import make_row, speed_kmh


@dataclass(frozen=True, eq=False)
class PassageResult:
    """Time history of one passage.

    Attributes
    ----------
    train : str
        Train name.
    model : str
        Model name (see :mod:`trainbridge.models`).
    speed : float
        Train speed [m/s].
    position_m : float
        Output point ``x_out`` [m] from the entry abutment (``position`` is the
        same point as a fraction of the bridge length).
    time : ndarray, shape (nt,)
        Time [s], ``t = 0`` when axle 1 enters the bridge.
    displacement : ndarray, shape (nt,)
        Deflection ``w(x_out, t)`` [m], positive downward.
    acceleration : ndarray, shape (nt,)
        Acceleration ``w''(x_out, t)`` [m/s^2], positive downward.
    axle_loads : ndarray, shape (n_axles,)
        Static axle loads ``P_k`` [N].
    axle_positions : ndarray, shape (n_axles,)
        Distance ``d_k`` of each axle behind axle 1 [m].
    span : float
        Bridge length ``L`` [m], entry to exit (to know when an axle is on the bridge).
    contact_forces : ndarray, shape (nt, n_axles), or None
        Wheel-rail contact forces ``F_k(t)`` [N], compression positive;
        ``None`` for constant axle loads (``F = P``).
    extra : dict
        Row fields a model computes itself (e.g. ``lift_off_duration``), put
        in :meth:`row` as they are.
    effects : dict
        Further history columns, name (SI unit in it) -> array (nt,): the bending
        moments and shear forces of ``[output] forces``.
    """

    train: str
    model: str
    speed: float
    position_m: float
    time: np.ndarray
    displacement: np.ndarray
    acceleration: np.ndarray
    axle_loads: np.ndarray
    axle_positions: np.ndarray
    span: float
    contact_forces: np.ndarray | None = None
    extra: dict = field(default_factory=dict)
    effects: dict = field(default_factory=dict)

    @property
    def position(self) -> float:
        """Output point as a fraction of the bridge length."""
        return self.position_m / self.span

    @property
    def speed_kmh(self) -> float:
        """Train speed [km/h], as in the row."""
        return speed_kmh(self.speed)

    # -- contact forces ------------------------------------------------------
    @property
    def on_bridge(self) -> np.ndarray:
        """Boolean mask ``(nt, n_axles)``: axle k is on the bridge at time t."""
        x = self.speed * self.time[:, None] - self.axle_positions[None, :]
        tol = 1e-9 * self.span  # entry/exit instants computed as V t - d carry rounding errors
        return (x >= -tol) & (x <= self.span + tol)

    @property
    def contact_force_ratios(self) -> np.ndarray:
        """Normalized contact forces ``F_k / P_k``, shape ``(nt, n_axles)`` (1 for TLM)."""
        if self.contact_forces is None:
            return np.ones((self.time.size, self.axle_loads.size))
        return self.contact_forces / self.axle_loads[None, :]

    @cached_property
    def _axle_extremes(self) -> tuple[np.ndarray, np.ndarray]:
        """Smallest and largest ``F_k/P_k`` of every axle while on the bridge, computed once
        (``+inf`` and ``-inf`` for an axle never on it)."""
        on = self.on_bridge
        r = self.contact_force_ratios
        return (np.fmin.reduce(np.where(on, r, np.inf), axis=0),
                np.fmax.reduce(np.where(on, r, -np.inf), axis=0))

    @property
    def min_contact_force_ratio(self) -> float:
        """Smallest ``F_k/P_k`` over all axles while on the bridge."""
        if self.contact_forces is None:
            return 1.0
        return _finite(self._axle_extremes[0].min())

    @property
    def max_contact_force_ratio(self) -> float:
        """Largest ``F_k/P_k`` over all axles while on the bridge."""
        if self.contact_forces is None:
            return 1.0
        return _finite(self._axle_extremes[1].max())

    @property
    def min_contact_force_axle(self) -> int:
        """Axle number (from 1) where the minimum contact force occurs (1 for TLM)."""
        if self.contact_forces is None:
            return 1
        return int(np.argmin(self._axle_extremes[0])) + 1

    def axle_min_contact_force_ratio(self, axle: int) -> float:
        """Minimum ``F/P`` of axle number ``axle`` (from 1) while on the bridge."""
        if self.contact_forces is None:
            return 1.0
        return _finite(self._axle_extremes[0][axle - 1])

    # -- bridge response -----------------------------------------------------
    @property
    def max_displacement(self) -> float:
        """Maximum of ``|w(x_out, t)|`` [m]."""
        return float(np.max(np.abs(self.displacement)))

    @property
    def max_acceleration(self) -> float:
        """Maximum of ``|w''(x_out, t)|`` [m/s^2]."""
        return float(np.max(np.abs(self.acceleration)))

    # -- export --------------------------------------------------------------
    def row(self) -> dict:
        """The result row (:mod:`trainbridge.rows`): maxima of this passage."""
        fields = {
            "max_displacement": self.max_displacement,
            "max_acceleration": self.max_acceleration,
            "min_contact_force_ratio": self.min_contact_force_ratio,
            "max_contact_force_ratio": self.max_contact_force_ratio,
            "min_contact_force_axle": self.min_contact_force_axle,
        }
        fields.update(self.extra)  # a model's own filtered minimum, lift-off, optional fields
        return make_row(self.train, self.speed, **fields)

    def columns(self) -> dict:
        """The history as named columns (SI units in the names), in CSV order."""
        data = {
            "time_s": self.time,
            "displacement_m": self.displacement,
            "acceleration_m_s2": self.acceleration,
        }
        if self.contact_forces is not None:
            for k in range(self.contact_forces.shape[1]):
                data[f"contact_force_axle_{k + 1}_N"] = self.contact_forces[:, k]
        data.update(self.effects)
        return data

    def to_dict(self) -> dict:
        """JSON-ready: model, train, speed, output point, the row and the history columns."""
        return {
            "model": self.model,
            "train": self.train,
            "speed_kmh": self.speed_kmh,
            "position": self.position,
            "position_m": float(self.position_m),
            "row": self.row(),
            "history": {k: np.asarray(v, float).tolist() for k, v in self.columns().items()},
        }

    def to_dataframe(self):
        """Time history as a pandas DataFrame: the columns of :meth:`columns`."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def to_csv(self, path) -> None:
        """Write the history as CSV: a header, then one line per time step (10 digits).

        Columns ``time_s, displacement_m, acceleration_m_s2`` and, when the model
        computes them, one ``contact_force_axle_<k>_N`` per axle, then the load
        effects (``bending_moment_Nm``, ``shear_force_N``) with ``[output] forces``. ``OSError`` if
        ``path`` cannot be written.
        """
        cols = self.columns()
        np.savetxt(
            path, np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols),
            comments="", fmt="%.10g",
        )

    def plot(self, ax=None, **kwargs):
        """Plot displacement and acceleration against time (:mod:`trainbridge.plotting.passage`)."""
        from .plotting.passage import plot_passage

        return plot_passage(self, ax=ax, **kwargs)

    def plot_contact_forces(self, axles=None, ax=None, **kwargs):
        """Plot ``F/P`` of ``axles`` (from 1) against time (:mod:`trainbridge.plotting.contact`)."""
        from .plotting.contact import plot_contact_forces

        return plot_contact_forces(self, axles=axles, ax=ax, **kwargs)

    def __repr__(self):
        return (
            f"{type(self).__name__}({self.train!r}, {self.model!r}, {self.speed_kmh:g} km/h, "
            f"x = {self.position_m:g} m; {self.time.size} steps, max |w| {self.max_displacement:.4g} m, "
            f"max |a| {self.max_acceleration:.4g} m/s2, min F/P {self.min_contact_force_ratio:.4g})"
        )


def _finite(x) -> float:
    """``x`` as a float, NaN for the infinities that stand for "never on the bridge"."""
    return float(x) if np.isfinite(x) else float("nan")
