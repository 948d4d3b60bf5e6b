"""Results of the Eurocode dynamic check: one verdict (:class:`Check`) and the whole outcome
(:class:`CheckResult`).

A CheckResult carries everything its figures and its report show (the sweep rows with their
static deflections, the governing passage's time history, the Fig. 6.10 curves, the
informative values), so that :mod:`trainbridge.plotting.check` and :mod:`trainbridge.io.report`
read data and never run a solver.

Conventions: SI units (m, s, m/s^2) except the ``*_kmh`` fields; deflections positive downward.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, eq=False)
class Check:
    """One verdict: ``value`` against ``limit``, ``passed`` and the clause it comes from."""

    name: str
    value: float
    limit: float
    passed: bool
    clause: str
    note: str = ""

    def to_dict(self) -> dict:
        """The entry of ``checks`` in ``trainbridge check --json``, exactly these fields."""
        return {
            "name": self.name,
            "value": float(self.value),
            "limit": float(self.limit),
            "pass": bool(self.passed),
            "clause": self.clause,
        }


@dataclass(frozen=True, eq=False)
class CheckResult:
    """Outcome of :func:`trainbridge.analysis.check.check`.

    Attributes
    ----------
    damping : float
        Damping ratio used [-] (given, or Table 6.6 + Delta zeta).
    damping_source : str
        Where ``damping`` came from.
    modes : int
        Number of modes used: at least the case's, and every mode up to max(30 Hz, 1.5 n0, n3).
    modes_source : str
        Which modes those are and why (the case's, or more for EN 1990 A2.4.4.2.1(4)P).
    max_speed_kmh : float
        Maximum design speed [km/h].
    max_acceleration : float
        Largest deck acceleration over trains and speeds [m/s^2].
    acceleration_limit : float
        EN 1990 A2.4.4.2.1 limit [m/s^2].
    governing_train, governing_speed_kmh
        Train and speed of ``max_acceleration``.
    phi_dyn : float
        ``phi'_dyn = max |y_dyn / y_stat| - 1`` over the trains and speeds [-].
    checks : list of Check
    rows : list of dict
        Sweep rows (the result-row fields of ``trainbridge run``), one per train and speed,
        at the reading point ``position_m`` [m] of the largest acceleration, with ``y_stat``
        [m], the static deflection of the same train there, and ``dynamic_ratio``, the
        largest ``max_displacement / y_stat`` over the reading points (``None`` where no
        static deflection is positive).
    info : dict
        Informative quantities (Phi_2, Phi_3, phi'', frequency limits, LM71 comparison,
        bridge data, verification notes).
    bridge : Bridge
        The bridge as analysed (damping and modes of the check).
    options : AnalysisOptions
    history : PassageResult or None
        Time history of the governing train at the governing speed; ``None`` for models
        without time histories (the ERRI D214 estimates).
    frequency_curves : dict
        The limits of EN 1991-2 Fig. 6.10 over 4-100 m: arrays ``span`` [m], ``lower``,
        ``upper`` [Hz].
    trains : list of str
        Names of every train the envelope ran (universal and real trains).
    """

    damping: float
    damping_source: str
    modes: int
    max_speed_kmh: float
    max_acceleration: float
    acceleration_limit: float
    governing_train: str
    governing_speed_kmh: float
    phi_dyn: float
    checks: list
    rows: list
    info: dict = field(default_factory=dict)
    bridge: object = None
    options: object = None
    history: object = None
    frequency_curves: dict = field(default_factory=dict)
    trains: list = field(default_factory=list)
    modes_source: str = ""

    @property
    def passed(self) -> bool:
        """True when every check passes."""
        return all(c.passed for c in self.checks)

    def __repr__(self) -> str:
        verdict = "pass" if self.passed else "FAIL"
        return (
            f"CheckResult({verdict}: max acceleration {self.max_acceleration:.4g} m/s2 "
            f"(limit {self.acceleration_limit:g}) by {self.governing_train} at "
            f"{self.governing_speed_kmh:.6g} km/h, 1 + phi'_dyn {1.0 + self.phi_dyn:.4g}, "
            f"{len(self.checks)} checks, {len(self.rows)} passages)"
        )

    def to_dict(self) -> dict:
        """The object printed by ``trainbridge check --json``: exactly its keys, in its order."""
        return {
            "damping": float(self.damping),
            "modes": int(self.modes),
            "max_speed_kmh": float(self.max_speed_kmh),
            "max_acceleration": float(self.max_acceleration),
            "acceleration_limit": float(self.acceleration_limit),
            "governing_train": self.governing_train,
            "governing_speed_kmh": float(self.governing_speed_kmh),
            "phi_dyn": float(self.phi_dyn),
            "checks": [c.to_dict() for c in self.checks],
            "pass": self.passed,
            "trains": list(self.trains),
            "modes_source": self.modes_source,
            "positions_m": [float(x) for x in self.info.get("positions", [])],
        }

    def to_json(self, **kwargs) -> str:
        """:meth:`to_dict` as a JSON string."""
        return json.dumps(self.to_dict(), **kwargs)

    def to_dataframe(self):
        """The sweep rows (with ``y_stat`` and ``dynamic_ratio``) as a pandas DataFrame, one row per train and speed."""
        import pandas as pd

        return pd.DataFrame(self.rows)

    def envelope(self) -> dict:
        """Per train: arrays ``speed_kmh``, ``max_acceleration``, ``max_displacement``, ``y_stat``."""
        out: dict = {}
        for r in self.rows:
            e = out.setdefault(r["train"],
                               {"speed_kmh": [], "max_acceleration": [], "max_displacement": [], "y_stat": []})
            for k in e:
                e[k].append(r[k])
        return {t: {k: np.asarray(v) for k, v in e.items()} for t, e in out.items()}

    def governing_passage(self):
        """Time history (PassageResult) of the governing train at the governing speed, or None."""
        return self.history

    def plot(self, path=None):
        """Figures of the check (see :mod:`trainbridge.plotting.check`); returns the figures."""
        from ..plotting.check import plot_check

        return plot_check(self, path)

    def write_report(self, path) -> None:
        """Write the self-contained HTML report (see :mod:`trainbridge.io.report`)."""
        from ..io.report import write_report

        write_report(self, path)
