"""The full state history of a coupled passage, for tests of invariants (energy, closed forms).

The package's passage keeps only the output histories; the kernel also fills a state buffer when
one of the right size is handed to it. The buffer is sized here from a first passage (its time
grid) and the packed vehicle (components x DOFs); columns: ``q`` (M), ``q'`` (M), then per
component its DOFs and their rates.
"""

from __future__ import annotations

import numpy as np

from trainbridge.solvers import coupled


def simulate_with_states(bridge, vehicle, speed, options):
    """``(result, states)`` of one passage; ``states`` shape ``(nt, 2 M + 2 n_c n_m)``."""
    nt = coupled.simulate(bridge, vehicle, speed, options).time.size
    comp = coupled._pack(vehicle)[3]
    states = np.zeros((nt, 2 * int(bridge.modes) + 2 * comp.shape[0] * comp.shape[1]))
    result = coupled._simulate(bridge, vehicle, speed, options, states=states)
    return result, states
