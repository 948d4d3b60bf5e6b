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

from trainbridge import Bridge
from trainbridge.solvers import moving_loads as ml
from trainbridge.solvers.shapes import output_matrix, twist_rows
from trainbridge.options import AnalysisOptions
from trainbridge.structures.torsion import TorsionalDeck, twist_matrix
from trainbridge.trains.library import hslm_a
from _modal_reference import modal_ivp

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
