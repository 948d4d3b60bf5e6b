"""Dimensional systems with given fundamental parameters, and back (generalized similarity).

The mapping is that of the paper's §3.1: a simply supported span kept to its first mode
``sin(pi x/L)`` (modal mass ``m L/2``), identical SIM axles at constant spacing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...errors import InputError, check_positive
from .parameters import DimensionlessParameters


@dataclass(frozen=True, eq=False)
class DimensionalSystem:
    """A dimensional bridge + SIM train + speed realising given fundamental parameters.

    Attributes
    ----------
    bridge : Bridge
        One-mode simply supported beam.
    positions : ndarray
        Axle distances ``(k-1) d`` [m].
    load : float
        Static axle load ``P`` [N].
    unsprung_mass, sprung_mass : float
        ``m_w`` and ``m_t`` [kg] per axle.
    suspension_stiffness, suspension_damping : float
        ``k_p`` [N/m] and ``c_p`` [N s/m] per axle.
    speed : float
        Train speed ``V = alpha n0 L`` [m/s].
    parameters : DimensionlessParameters
    """

    bridge: object
    positions: np.ndarray
    load: float
    unsprung_mass: float
    sprung_mass: float
    suspension_stiffness: float
    suspension_damping: float
    speed: float
    parameters: DimensionlessParameters

    @property
    def spacing(self) -> float:
        """Axle spacing ``d`` [m]."""
        return self.bridge.span / self.parameters.ld

    @property
    def delta(self) -> float:
        """Displacement scale ``P/(m L n0^2)`` [m]."""
        b = self.bridge
        return self.load / (b.mass_per_length * b.span * b.first_frequency**2)

    def vehicle(self, name: str = "dimensionless-sim"):
        """The SIM train as a :class:`~trainbridge.trains.vehicle.Vehicle` (via ``trains.sim.sim_train``)."""
        from ...trains.sim import sim_train

        n = self.positions.size
        return sim_train(
            name,
            self.positions,
            np.full(n, self.load),
            self.unsprung_mass,
            self.sprung_mass,
            self.suspension_stiffness,
            self.suspension_damping,
        )


def dimensional_system(
    params: DimensionlessParameters | None = None,
    *,
    span: float = 20.0,
    frequency: float = 5.0,
    mass_per_length: float = 15000.0,
    load: float | None = None,
    **kwargs,
) -> DimensionalSystem:
    """A dimensional system with the given fundamental parameters (inverse of that mapping).

    ``m_t = mu m L``, ``m_w = mu1 m_t``, ``k_p = m_t (2 pi eta n0)^2``,
    ``c_p = 4 pi zeta_t m_t eta n0``, ``d = L/ld``, ``V = alpha n0 L``; the
    bridge is a simply supported span with one mode and damping ``zeta``.
    ``load`` (``P`` [N]) defaults to ``2 (m_w + m_t) g``, i.e. a car-body share
    ``Q = (m_w + m_t) g``; it must be at least ``(m_w + m_t) g`` (SIM:
    ``P = (m_w + m_t) g + Q``, ``Q >= 0``). ``F/P`` does not depend on ``P``
    (it only scales the response).
    """
    from ...bridge import Bridge
    from ...units import GRAVITY

    if params is None:
        params = DimensionlessParameters(**kwargs)
    elif kwargs:
        params = replace(params, **kwargs)
    p = params
    bridge = Bridge(
        span=span, mass_per_length=mass_per_length, frequency=frequency, damping=p.zeta, modes=1
    )
    L, n0, m = bridge.span, bridge.first_frequency, bridge.mass_per_length
    m_t = p.mu * m * L
    m_w = p.mu1 * m_t
    if m_t <= 0.0:
        raise InputError("mu", "must be positive for a dimensional SIM train")
    n_t = p.eta * n0
    k_p = m_t * (2.0 * math.pi * n_t) ** 2
    c_p = 4.0 * math.pi * p.zeta_t * m_t * n_t
    weight = (m_w + m_t) * GRAVITY
    P = 2.0 * weight if load is None else check_positive("load", load)
    if P < weight * (1.0 - 1e-12):
        raise InputError("load", f"must be at least (m_w + m_t) g = {weight:.6g} N, got {P!r}")
    d = L / p.ld
    positions = np.arange(p.n_axles) * d
    return DimensionalSystem(
        bridge, positions, P, m_w, m_t, k_p, c_p, p.speed * n0 * L, replace(p, alpha=p.speed)
    )


def fundamental_parameters(
    span,
    mass_per_length,
    frequency,
    damping,
    spacing,
    speed,
    unsprung_mass,
    sprung_mass,
    suspension_stiffness,
    suspension_damping,
    n_axles,
) -> DimensionlessParameters:
    """The fundamental parameters of a dimensional system (paper §3.1).

    The system is a simply supported span of the given first frequency (its
    first mode only) crossed by ``n_axles`` identical SIM axles at ``spacing``.
    Units: span, spacing [m]; mass_per_length [kg/m]; frequency [Hz];
    speed [m/s]; masses [kg]; stiffness [N/m]; damping coefficient [N s/m].
    """
    n_t = math.sqrt(suspension_stiffness / sprung_mass) / (2.0 * math.pi)
    return DimensionlessParameters(
        eta=n_t / frequency,
        mu=sprung_mass / (mass_per_length * span),
        ld=span / spacing,
        mu1=unsprung_mass / sprung_mass,
        alpha=speed / (frequency * span),
        zeta=damping,
        zeta_t=suspension_damping / (4.0 * math.pi * sprung_mass * n_t),
        n_axles=n_axles,
    )
