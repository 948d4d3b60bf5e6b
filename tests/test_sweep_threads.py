"""Travelling-load sweeps on threads: one compiled passage body, whatever the number of threads.

A sweep calls its kernel (``nogil``: a chunk of speeds on the sine path, one speed on the
any-shape path) from Python threads (:func:`trainbridge.solvers._compile.in_threads`). Checked
here: the threaded sweep gives the same bits as the same speeds one after the other on the calling
thread (sine path and any-shape path), every speed is computed once, an error in a passage
reaches the caller, and the threaded rows stay exact maxima of the closed form (sampled 1 000
times a period here, independently of the kernels).
"""

from __future__ import annotations

import threading

import numpy as np
import pytest
from test_moving_loads_general import SineShapes

from trainbridge import Bridge
from trainbridge.solvers import moving_loads as ml
from trainbridge.solvers._compile import in_threads
from trainbridge.trains.library import hslm_a

DECK = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)


def test_every_index_once_on_several_threads_and_errors_reach_the_caller():
    seen = []
    lock = threading.Lock()

    def one(i):
        with lock:
            seen.append(i)

    calls = []
    in_threads(one, 101, 3, progress=lambda done, total: calls.append((done, total)))
    assert sorted(seen) == list(range(101))
    assert calls == [(i, 101) for i in range(1, 102)]

    def bad(i):
        if i == 7:
            raise ValueError("passage 7")

    with pytest.raises(ValueError, match="passage 7"):
        in_threads(bad, 20, 2)


def _forced_threads(monkeypatch, structure, train, v, threads):
    """``sweep_outputs`` with the thread count forced (not left to the work estimate)."""
    monkeypatch.setattr(ml, "_threads", lambda work, n: threads)
    return ml.sweep_outputs(structure, train, v, structure.shapes(np.array([12.5, 6.25])))


@pytest.mark.parametrize("path", ["sine", "any shapes"])
def test_threaded_sweep_is_bit_identical_to_the_serial_one(monkeypatch, path):
    structure = DECK if path == "sine" else SineShapes(DECK)
    v = np.linspace(150.0, 420.0, 19 if path == "sine" else 7) / 3.6
    for n in (1, 4):
        tr = hslm_a(n)
        serial = _forced_threads(monkeypatch, structure, tr, v, 1)
        threaded = _forced_threads(monkeypatch, structure, tr, v, 2)
        assert np.array_equal(serial, threaded)
        assert np.all(serial[:, :2] > 0.0)


def test_threaded_rows_are_exact_maxima_of_the_closed_form(monkeypatch):
    """At midspan: never above the closed form's maximum sampled finely (every value the kernel
    takes is a value of the exact solution), below it by at most the sampling's own error."""
    tr = hslm_a(2)
    v = np.array([200.0, 280.0, 360.0]) / 3.6
    monkeypatch.setattr(ml, "_threads", lambda work, n: 2)
    d, a = ml.sweep_maxima(DECK, tr, v)
    phi = DECK.shapes(np.array([12.5]))[0]
    for V, dk, ak in zip(v, d, a):
        t_end = ml.analysis_duration(DECK, tr, V)
        t = np.linspace(0.0, t_end, int(t_end * 1000 * DECK.frequencies.max()) + 1)
        q, _, qdd = ml.modal_history(DECK, tr, V, t)
        ref_d, ref_a = np.abs(q @ phi).max(), np.abs(qdd @ phi).max()
        assert ref_d * (1 - 1e-5) <= dk <= ref_d * (1 + 1e-5)
        assert ref_a * (1 - 1e-5) <= ak <= ref_a * (1 + 1e-5)
