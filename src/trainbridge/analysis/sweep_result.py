"""The result of a speed sweep: :class:`SweepResult`, rows of maxima per train and speed.

Rows are those of :mod:`trainbridge.rows` (train-major: every speed of the first
train, then the next train). Plotting is imported only by :meth:`SweepResult.plot`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..codes.en1990_a2 import BALLASTED_LIMIT
from ..rows import speed_kmh


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Maxima of a speed sweep over one or several trains.

    Attributes
    ----------
    model : str
    trains : tuple of str
        Train names, in sweep order.
    speeds : ndarray, shape (n_speeds,)
        Speeds [m/s].
    rows : list of dict
        One row per train and speed (train-major), fields of :mod:`trainbridge.rows`.
    """

    model: str
    trains: tuple
    speeds: np.ndarray
    rows: list

    # -- named arrays ----------------------------------------------------------
    def field(self, name: str) -> np.ndarray:
        """Values of row field ``name`` as an array of shape ``(n_trains, n_speeds)``."""
        if name not in self.rows[0]:
            raise KeyError(name)
        return np.array([r[name] for r in self.rows], dtype=float).reshape(len(self.trains), -1)

    @property
    def speeds_kmh(self) -> np.ndarray:
        """Speeds [km/h]."""
        return np.array([speed_kmh(v) for v in self.speeds], dtype=float)

    @property
    def max_displacement(self) -> np.ndarray:
        """Maximum ``|w|`` [m] per train and speed, shape ``(n_trains, n_speeds)``."""
        return self.field("max_displacement")

    @property
    def max_acceleration(self) -> np.ndarray:
        """Maximum ``|w''|`` [m/s^2] per train and speed, shape ``(n_trains, n_speeds)``."""
        return self.field("max_acceleration")

    @property
    def min_contact_force_ratio(self) -> np.ndarray:
        """Minimum ``F/P`` per train and speed, shape ``(n_trains, n_speeds)``."""
        return self.field("min_contact_force_ratio")

    def for_train(self, name: str) -> dict:
        """Arrays of one train: ``speeds`` [m/s], ``speeds_kmh`` and every numeric row field."""
        try:
            j = self.trains.index(name)
        except ValueError:
            raise KeyError(f"no train {name!r} in this sweep ({', '.join(self.trains)})") from None
        out = {"speeds": self.speeds, "speeds_kmh": self.speeds_kmh}
        for k in self.rows[0]:
            if k not in ("train", "speed_kmh"):
                out[k] = self.field(k)[j]
        return out

    # -- envelope over trains --------------------------------------------------
    @property
    def envelope_displacement(self) -> np.ndarray:
        """Maximum over trains of ``max_displacement`` per speed [m]."""
        return self.max_displacement.max(axis=0)

    @property
    def envelope_acceleration(self) -> np.ndarray:
        """Maximum over trains of ``max_acceleration`` per speed [m/s^2]."""
        return self.max_acceleration.max(axis=0)

    @property
    def envelope_min_contact_force_ratio(self) -> np.ndarray:
        """Minimum over trains of ``min_contact_force_ratio`` per speed."""
        return self.min_contact_force_ratio.min(axis=0)

    def governing(self, field: str = "max_acceleration") -> dict:
        """Row where ``field`` is largest (smallest for ``min_*`` fields)."""
        a = self.field(field).ravel()
        k = int(np.argmin(a)) if field.startswith("min_") else int(np.argmax(a))
        return self.rows[k]

    @property
    def governing_train(self) -> str:
        """Train with the largest acceleration."""
        return self.governing()["train"]

    @property
    def governing_speed_kmh(self) -> float:
        """Speed [km/h] of the largest acceleration."""
        return self.governing()["speed_kmh"]

    @property
    def governing_speed(self) -> float:
        """Speed [m/s] of the largest acceleration."""
        return self.governing_speed_kmh / 3.6

    # -- export ----------------------------------------------------------------
    def to_dict(self) -> dict:
        """The object ``trainbridge run --json`` prints: ``{"model": ..., "results": rows}``."""
        return {"model": self.model, "results": [dict(r) for r in self.rows]}

    to_json_dict = to_dict  # the former name

    def to_json(self, **kwargs) -> str:
        """:meth:`to_dict` as a JSON string (``json.dumps`` keywords pass through)."""
        import json

        return json.dumps(self.to_dict(), **kwargs)

    def to_dataframe(self):
        """All rows as a pandas DataFrame (one row per train and speed)."""
        import pandas as pd

        return pd.DataFrame(self.rows)

    def to_csv(self, path) -> None:
        """Write the rows as CSV: a header of the row fields, then one line per train and speed.

        Numbers are written with ``repr`` (every digit kept). ``OSError`` if ``path``
        cannot be written.
        """
        import csv

        fields = list(self.rows[0]) if self.rows else []
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.DictWriter(fh, fieldnames=fields, lineterminator="\n")
            w.writeheader()
            w.writerows(self.rows)

    def plot(self, ax=None, limit: float | None = BALLASTED_LIMIT, **kwargs):
        """Max acceleration against speed per train, the envelope and the ``limit`` line [m/s^2]."""
        from ..plotting.envelope import plot_envelope

        return plot_envelope(self, ax=ax, limit=limit, **kwargs)

    def save_plot(self, path, limit: float | None = BALLASTED_LIMIT) -> None:
        """Write the acceleration and displacement envelopes to an image file ``path``."""
        from ..plotting.envelope import save_envelope

        save_envelope(self, path, limit=limit)

    def __len__(self):
        return len(self.rows)

    def __repr__(self):
        g = self.governing()
        return (
            f"SweepResult({self.model!r}, {len(self.trains)} trains x {self.speeds.size} speeds; "
            f"max acceleration {g['max_acceleration']:.4g} m/s2 by {g['train']} at {g['speed_kmh']:g} km/h)"
        )
