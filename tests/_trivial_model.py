"""A trivial model for the registry test: the quasi-static crawl (no dynamics).

The whole model is this module plus one ``models.register(Model(...))`` call
(tests/test_registry.py): rows with the largest static deflection at the reading
point as the train crawls over the deck, and no acceleration.
"""

import numpy as np

from trainbridge.rows import make_row


def sweep_rows(bridge, train, speeds, options, progress=None):
    """One row per speed [m/s]: max static deflection [m] at ``options.position``, acceleration 0."""
    x_read = options.position * bridge.length
    fronts = np.linspace(0.0, bridge.length + train.positions[-1], 2001)  # front axle positions [m]
    x_axles = fronts[:, None] - np.asarray(train.positions)[None, :]
    w = (bridge.influence_deflection(x_read, x_axles) * np.asarray(train.loads)).sum(axis=1)
    top = float(np.max(np.abs(w)))
    return [make_row(train.name, v, top, 0.0) for v in speeds]
