"""Two trains on a deck of sine modes by the closed form, written for the tests (the oracle of
the per-mode propagation in :mod:`trainbridge.solvers.two_trains`).

Per mode group ``sin(n pi x / L)`` (bending, torsion), :func:`modal_history` of each train from
its entry time; a train in the opposite direction sees ``sin(n pi (L - u) / L) =
(-1)^(n+1) sin(n pi u / L)``, so its modal coordinates are the forward ones times ``(-1)^(n+1)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from trainbridge.solvers.moving_loads import modal_history
from trainbridge.solvers.two_trains import TwoTrackHistory, _runs


@dataclass(frozen=True)
class _Group:
    """Modes ``sin(n pi x / L)``, ``n = 1..K``, unit amplitude."""

    sine_span: float
    omegas: np.ndarray
    dampings: np.ndarray
    modal_masses: np.ndarray

    @property
    def modes(self):
        return int(self.omegas.size)


def closed_form_history(structure, first, second, speed, times):
    """``(q, qddot, parts)`` at ``times`` [s] (the module docstring), ``parts`` per train."""
    parts = []
    for run in _runs(structure, first, second, speed):  # entry times and directions
        line = run.line
        M = int(line.modes)
        Lg = float(line.length)
        if getattr(line, "sine_span", None) is not None:  # a plain span: sin(n pi x / L)
            n_all, amp = np.arange(1, M + 1), np.ones(M)
            groups = [np.arange(M)]
        else:
            _, n_all, amp = line.sine_modes
            mb = int(line.bending_modes)
            groups = [g for g in (np.arange(mb), np.arange(mb, M)) if g.size]
        om, ze, mm = (np.asarray(v, float) for v in (line.omegas, line.dampings, line.modal_masses))
        q = np.zeros((times.size, M))
        qdd = np.zeros_like(q)
        for idx in groups:
            n = np.asarray(n_all)[idx]
            assert np.array_equal(n, np.arange(1, idx.size + 1))
            qg, _, qddg = modal_history(_Group(Lg, om[idx], ze[idx], mm[idx]), run.train, run.speed,
                                        times - run.entry)
            f = np.asarray(amp)[idx] * ((-1.0) ** (n + 1) if run.opposite else 1.0)
            q[:, idx] = qg * f
            qdd[:, idx] = qddg * f
        parts.append((q, qdd))
    return sum(p[0] for p in parts), sum(p[1] for p in parts), parts




def closed_form_maxima_history(structure, first, second, speed, samples_per_period):
    """The closed-form history on the window of both trains (first entry to ``2 / n0`` after
    the last axle has left), ``samples_per_period`` per period of the fastest component."""
    runs = _runs(structure, first, second, speed)
    L = float(structure.length)
    t_end = max(r.entry + (float(np.max(r.train.positions)) + L) / r.speed for r in runs)
    t_end += 2.0 / float(structure.first_frequency)
    f_hi = max(max(float(np.max(r.line.frequencies)), int(r.line.modes) * r.speed / (2.0 * L)) for r in runs)
    times = np.linspace(0.0, t_end, math.ceil(t_end * f_hi * samples_per_period) + 1)
    q, qdd, parts = closed_form_history(structure, first, second, speed, times)
    return TwoTrackHistory(times, q, qdd, tuple(parts), structure)
