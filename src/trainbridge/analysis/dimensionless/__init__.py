"""Dimensionless simplified interaction model (SIM), paper §3.1 (docs/interaction.md).

The structure is, by definition, **one simply supported span kept to its first
mode** ``sin(pi x/L)``: the generalized similarity of the paper (Museros,
Castillo-Linares & Alarcón 2004, §3.1, after Museros & Alarcón, CST 2002)
rests on it, and no other structure enters this package (bridges of other
shapes go through :func:`trainbridge.passage` and :func:`trainbridge.sweep`).
A train of ``N`` identical SIM axles (unsprung mass ``m_w``, primary
suspension ``k_p, c_p``, semi-sprung mass ``m_t``, static load ``P``) at
constant spacing ``d`` crosses the span (``L``, mass per length ``m``, first
frequency ``n0``, damping ``zeta``). The normalized contact force ``F_k/P``
then depends only on the fundamental parameters ``eta, mu, mu1, L/d, alpha,
zeta, zeta_t, N`` (:mod:`.parameters`).

Equations, with ``tau = n0 t``, ``xi = q/delta``,
``delta = P/(m L n0^2)``, ``zbar_k = z_t,k/delta`` and ``' = d/dtau``::

    xi'' + 4 pi zeta xi' + 4 pi^2 xi = 2 sum_k phi_k F_k/P
    zbar_k'' + 4 pi zeta_t eta (zbar_k' - phi_k xi') + 4 pi^2 eta^2 (zbar_k - phi_k xi) = 0
    F_k/P = 1 - mu (mu1 phi_k xi'' + zbar_k'')

``phi_k(tau) = sin(pi alpha (tau - tau_k))`` while axle ``k`` is on the bridge
(``0 <= tau - tau_k <= 1/alpha``), else 0; ``tau_k = (k - 1)/(alpha ld)``.
The wheels follow the deck with the paper's kinematics (Eq. 5, convective
terms neglected). First resonance: ``V = n0 d``, i.e. ``alpha = 1/ld``.

Conventions: deflections (``xi``, ``zbar``) positive downward, measured from
the unloaded bridge and from the train's static equilibrium on rigid track;
contact force positive in compression; axles numbered from 1 (front).
DOF order of the integrator: ``[xi, zbar_1, ..., zbar_N]``.

Modules, by concern:

* :mod:`.parameters` -- the fundamental parameters, the paper's values, the
  range where the model holds;
* :mod:`.cost` -- work and memory of a call, estimated and bounded before it runs;
* :mod:`.solver` -- one passage (Newmark average acceleration, numba kernel
  :mod:`._kernel`);
* :mod:`.search` -- the minimum contact force of one axle, optionally at the
  searched resonance peak (the paper's quantity);
* :mod:`.similarity` -- dimensional systems with given parameters, and back.
"""

from .cost import DEFAULT_MAX_MEMORY, DEFAULT_MAX_WORK, Cost, check_cost, estimate
from .parameters import (
    DEFAULT_STEPS_PER_PERIOD,
    MODEL_RANGES,
    PAPER_AXLES,
    PAPER_ETA,
    PAPER_LD,
    PAPER_MU,
    PAPER_MU1,
    PAPER_ZETA,
    PAPER_ZETA_T,
    DimensionlessParameters,
)

# input checks shared with the study layer (analysis/study/*_case.py reads them from here);
# private, so re-exported by name rather than through __all__
from .parameters import _check_axle as _check_axle
from .parameters import _check_steps as _check_steps
from .parameters import _is_integer as _is_integer
from .search import SEARCH_TARGETS, ContactMinimum, contact_minimum, min_contact_force_ratio
from .similarity import DimensionalSystem, dimensional_system, fundamental_parameters
from .solver import DimensionlessResult, simulate

__all__ = [
    "DEFAULT_MAX_MEMORY",
    "DEFAULT_MAX_WORK",
    "DEFAULT_STEPS_PER_PERIOD",
    "MODEL_RANGES",
    "PAPER_AXLES",
    "PAPER_ETA",
    "PAPER_LD",
    "PAPER_MU",
    "PAPER_MU1",
    "PAPER_ZETA",
    "PAPER_ZETA_T",
    "SEARCH_TARGETS",
    "ContactMinimum",
    "Cost",
    "DimensionalSystem",
    "DimensionlessParameters",
    "DimensionlessResult",
    "check_cost",
    "contact_minimum",
    "dimensional_system",
    "estimate",
    "fundamental_parameters",
    "min_contact_force_ratio",
    "simulate",
]
