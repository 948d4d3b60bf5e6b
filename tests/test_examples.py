"""examples/: the case files parse, and the numbers docs/structures.md quotes from them hold."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _fe_beam import fe_moving_loads

import trainbridge as tb
from trainbridge.io.case import load_case

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_three_span_case_and_its_documented_peak():
    case = load_case(EXAMPLES / "three_span.toml")
    deck = case.bridge
    assert deck.length == 50.0 and deck.modes == 6 and list(deck.support_positions) == [0, 15, 35, 50]
    assert len(case.trains) == 10 and case.speeds_kmh[0] == 150.0 and case.speeds_kmh[-1] == 420.0
    assert case.options.position == 0.5
    # docs/structures.md: the central span's largest acceleration, HSLM-A9 at 315 km/h ...
    a9 = [t for t in case.trains if t.name == "hslm-a9"]
    res = tb.sweep(deck, a9, [315.0 / 3.6], case.model, case.options, progress=False)
    assert res.max_acceleration[0, 0] == pytest.approx(4.1132, abs=5e-5)
    # the same passage on the finite-element beam written in the tests (6 modes, solve_ivp,
    # sampled every 0.25 ms): the documented number is the deck's, not only the code's
    V = 315.0 / 3.6
    t_end = (a9[0].positions[-1] + deck.length) / V + 2.0 / deck.frequencies[0]
    _, _, acc = fe_moving_loads([15.0, 20.0, 15.0], 12000.0, 2.0e10, None, 0.02, a9[0].positions,
                                a9[0].loads, V, 25.0, t_end, modes=6,
                                t_eval=np.arange(0.0, t_end, 2.5e-4))
    assert np.abs(acc).max() == pytest.approx(4.1132, rel=2e-3)
    # ... near the second resonance of mode 1 under a coach length of 26 m: V = n1 D / 2
    assert 3.6 * deck.frequencies[0] * 26.0 / 2 == pytest.approx(314.3, abs=0.05)
    assert np.isclose(3.6 * deck.frequencies[1] * 18.0 / 2, 356.2, atol=0.05)  # mode 2, HSLM-A1
