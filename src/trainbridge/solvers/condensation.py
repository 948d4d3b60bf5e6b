"""Vehicle structure shared by the interaction solvers: independent components, highest frequency.

A :class:`~trainbridge.trains.vehicle.Vehicle` over ``[z_t ; z_w]`` usually falls
apart into independent blocks: a power car, an articulated ensemble, a SIM axle. Each block is
a connected component of the nonzero pattern of its mass, damping and stiffness matrices; the
solvers condense and integrate them block by block, and skip a block while none of its wheels
can be on the bridge.
"""

from __future__ import annotations

import math

import numpy as np


def component_labels(vehicle):
    """``(n_components, labels)``: the component of each DOF (scipy connected components)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    pattern = (vehicle.mass != 0.0) | (vehicle.damping_matrix != 0.0) | (vehicle.stiffness != 0.0)
    n, labels = connected_components(csr_matrix(pattern.astype(float)), directed=False)
    return int(n), labels


def components(vehicle) -> list[tuple[list[int], list[int]]]:
    """Independent blocks that touch the rail: ``[(internal DOF indices, axle indices), ...]``.

    Indices ascending inside a block; blocks ordered by their first axle. A block without a
    wheel never interacts with the bridge and is left out.
    """
    _, labels = component_labels(vehicle)
    nt = vehicle.n_internal
    out = []
    for lab in np.unique(labels):
        members = np.flatnonzero(labels == lab)
        w_idx = [int(i) - nt for i in members if i >= nt]
        if not w_idx:
            continue
        out.append(([int(i) for i in members if i < nt], w_idx))
    out.sort(key=lambda c: min(c[1]))
    return out


def max_internal_frequency(vehicle) -> float:
    """Highest natural frequency [Hz] of the vehicle with its wheels held fixed (0 without internal DOFs).

    Generalized eigenvalues of ``(K_tt, M_tt)``; cached on the vehicle.
    """
    cached = getattr(vehicle, "_max_frequency", None)
    if cached is not None:
        return cached
    nt = vehicle.n_internal
    if nt == 0:
        f = 0.0
    else:
        from scipy.linalg import eigh

        lam = eigh(vehicle.stiffness[:nt, :nt], vehicle.mass[:nt, :nt], eigvals_only=True)
        f = float(math.sqrt(max(lam.max(), 0.0)) / (2.0 * math.pi))
    object.__setattr__(vehicle, "_max_frequency", f)
    return f
