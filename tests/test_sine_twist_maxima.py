"""Deck twist of travelling loads on sine modes: the maxima are exact samples.

The sine kernel reads the twist rows only where their bound can reach the largest twist found
(one bound shared by the rows first, then each row's Hermite bound on the torsion modes' own
samples). Whatever it skips, its maximum must stay a value of the exact solution: never above
the twist of an independent solve_ivp integration sampled every 20 us over the same rows, and
never below it by more than that sampling loses, ``(omega dt)^2 / 8`` of the fastest torsion mode.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _modal_reference import modal_ivp

from trainbridge import Bridge
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import moving_loads as ml
from trainbridge.solvers.shapes import output_matrix, twist_rows
from trainbridge.structures.torsion import TorsionalDeck, twist_matrix
from trainbridge.trains.library import hslm_a

DT = 2e-5


def view(tmodes):
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=2)
    return TorsionalDeck(b, 1.46e10, 112500.0, tmodes, torsion_damping=0.01).on_line(2.2)


@pytest.mark.parametrize("tmodes, kmh, train", [(2, 250.0, 1), (2, 389.0, 1), (2, 330.0, 7), (3, 300.0, 4)])
def test_twist_maximum_is_an_exact_sample(tmodes, kmh, train):
    deck = view(tmodes)
    tr = hslm_a(train)
    V = kmh / 3.6
    rows = output_matrix(deck, AnalysisOptions())
    got = ml.sweep_outputs(deck, tr, [V], rows, twist_rows(deck))[0, 2]
    t = np.arange(0.0, ml.analysis_duration(deck, tr, V), DT)
    q, _, _ = modal_ivp(deck, tr, V, t)
    ref = np.abs(q @ twist_matrix(deck).T).max()  # every row of the twist grid
    w_fast = (tmodes * math.pi / 25.0) * math.sqrt(1.46e10 / 112500.0)
    loss = (w_fast * DT) ** 2 / 8
    assert ref * (1 - 1e-8) <= got <= ref * (1 + loss + 1e-8)


def _closed_form_maxima(b, tr, V):
    """max |w|, |w''| at midspan of the package's numpy closed form (independent of the kernels):
    a scan 8 times per period of the fastest mode (it loses at most 1 - cos(pi/8) = 7.6 % of that
    mode's amplitude), then every 1 us within one scan step of every sample within 10 % of the
    largest, and at the axle events there (a peak of w'' may sit on a kink of the jerk)."""
    t_end = ml.analysis_duration(b, tr, V)
    step = 1.0 / (8 * ml.highest_frequency(b, V))
    tc = np.arange(0.0, t_end, step)
    out = []
    coarse = [np.abs(y) for y in ml.response(b, tr, V, tc)]
    events = np.concatenate([tr.positions / V, (tr.positions + b.span) / V])
    for kind, y in enumerate(coarse):
        near = np.flatnonzero(y >= 0.9 * y.max())
        t = np.unique(np.concatenate([np.arange(tc[p] - step, tc[p] + step, 1e-6) for p in near]
                                     + [events[np.abs(events - tc[p]) <= step] for p in near]))
        out.append(max(np.abs(ml.response(b, tr, V, t[(t >= 0) & (t <= t_end)])[kind]).max(), y.max()))
    return out


@pytest.mark.parametrize("kmh, train", [(389.0, 1)])  # resonance of mode 1: the slow reference stays short
def test_many_modes_maxima_are_exact_samples(kmh, train):
    """25 sine modes (13 act at midspan, up to 3750 Hz): the nested refinement keeps exact maxima."""
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=25)
    tr = hslm_a(train)
    V = kmh / 3.6
    d, a = ml.sweep_maxima(b, tr, [V])
    ref_d, ref_a = _closed_form_maxima(b, tr, V)
    # every 1 us the 3750 Hz mode loses at most (omega dt)^2 / 8 = 6.9e-5 of its own amplitude
    assert ref_d * (1 - 1e-9) <= d[0] <= ref_d * (1 + 1e-6)
    assert ref_a * (1 - 1e-9) <= a[0] <= ref_a * (1 + 1e-4)
