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
from trainbridge.solvers.two_trains import _runs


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


def _window(structure, first, second, speed):
    """The window of both trains (first entry to ``2 / n0`` after the last axle has left) [s] and
    the fastest component [Hz]: the highest natural frequency or driving frequency ``n V / 2 L``."""
    runs = _runs(structure, first, second, speed)
    L = float(structure.length)
    t_end = max(r.entry + (float(np.max(r.train.positions)) + L) / r.speed for r in runs)
    t_end += 2.0 / float(structure.first_frequency)
    f_hi = max(max(float(np.max(r.line.frequencies)), int(r.line.modes) * r.speed / (2.0 * L)) for r in runs)
    return t_end, f_hi


def closed_form_maxima(structure, first, second, speed, rows, twist=None,
                       levels=((32, 0.03), (640, 1e-4), (20000, 0.0))):
    """Reference maxima ``[(max |rows q|, row), (max |rows q''|, row), (max |twist q|, row)]``
    [m, m/s^2, m] by the closed form, sampled in levels ``(samples per period of the fastest
    component, nearness)``: the whole window at the first level, then at each next level the two
    steps around every sample within its nearness of the largest so far (32 per period is at most
    (pi/32)^2/2 = 4.8e-3 of a component low, 640 1.2e-5; the last level, 20 000, 1.2e-8), and at
    every axle entry and exit (where the acceleration has corners)."""
    t_end, f_hi = _window(structure, first, second, speed)
    L = float(structure.length)
    events = np.concatenate([r.entry + np.concatenate([d, d + L]) / r.speed
                             for r in _runs(structure, first, second, speed)
                             for d in [np.asarray(r.train.positions, float)]])
    events = events[(events > 0.0) & (events < t_end)]
    outputs = [(rows, 0), (rows, 1)] + ([(twist, 0)] if twist is not None else [])
    top = [np.zeros(np.asarray(r, float).shape[0]) for r, _ in outputs]
    t = np.linspace(0.0, t_end, math.ceil(t_end * f_hi * levels[0][0]) + 1)
    for level, (spp, near) in enumerate(levels):
        q, qdd, _ = closed_form_history(structure, first, second, speed, t)
        ys = [np.abs((q, qdd)[k] @ np.asarray(r, float).T) for r, k in outputs]
        top = [np.maximum(m, y.max(axis=0)) for m, y in zip(top, ys)]
        if level + 1 == len(levels):
            if events.size:
                q, qdd, _ = closed_form_history(structure, first, second, speed, events)
                ys = [np.abs((q, qdd)[k] @ np.asarray(r, float).T) for r, k in outputs]
                top = [np.maximum(m, y.max(axis=0)) for m, y in zip(top, ys)]
            break
        h = 1.0 / (f_hi * spp)
        n = 2 * levels[level + 1][0] // spp + 1
        j = np.unique(np.concatenate([np.nonzero(y >= (1.0 - near) * m.max())[0] for y, m in zip(ys, top)]))
        t = np.unique(np.concatenate([np.linspace(max(t[k] - h, 0.0), min(t[k] + h, t_end), n) for k in j]))
    return [(float(m.max()), int(np.argmax(m))) for m in top]
