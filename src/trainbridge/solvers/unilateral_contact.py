"""Hertzian wheel-rail contact law of the unilateral model, its defaults and its frequencies.

``F = C_H delta^{3/2}`` for a compression ``delta > 0``, ``F = 0`` otherwise (the wheel flies);
contact forces positive in compression [N], compressions [m], ``C_H`` [N/m^1.5].

Default Hertz constant: ``C_H = G^{-3/2}`` with ``G = 3.86 R^{-0.115} 10^-8 m/N^{2/3}`` for a
conical wheel tread on a rail (Jenkins et al. 1974, "The effect of track and vehicle parameters
on wheel/rail vertical dynamic forces", Railway Engineering Journal 3:2-16; as used in W. Zhai,
*Vehicle-Track Coupled Dynamics*, Springer 2020, ch. 2), wheel rolling radius ``R = 0.46 m``
(920 mm new wheels, Eurostar/TGV class): ``C_H = 1.154e11 N/m^1.5``.

Filtered contact force: cut-off ``options.contact_filter_hz``, default 20 Hz, the cut-off of the
vertical wheel force Q in the running-safety assessment of UIC 518 / EN 14363 (assessment
quantities table, Q filtered at 20 Hz).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

WHEEL_RADIUS = 0.46
"""Default wheel rolling radius [m] used for the default Hertz constant."""


def hertz_constant(radius: float = WHEEL_RADIUS) -> float:
    """Hertz constant ``C_H`` [N/m^1.5] of a wheel of rolling radius ``radius`` [m] on a rail.

    ``C_H = G^{-3/2}``, ``G = 3.86 R^{-0.115} 10^-8`` m/N^(2/3) (Jenkins et al.
    1974, conical tread; Zhai 2020, ch. 2).
    """
    if not radius > 0.0:
        raise InputError(
            "analysis.hertz_constant", f"wheel radius must be positive, got {radius!r}"
        )
    g = 3.86e-8 * radius ** (-0.115)
    return g ** (-1.5)


DEFAULT_HERTZ_CONSTANT = hertz_constant(WHEEL_RADIUS)
"""Default ``C_H`` [N/m^1.5]: new 920 mm wheel on a standard rail, about 1.154e11."""

DEFAULT_FILTER_HZ = 20.0
"""Default low-pass cut-off [Hz] for filtered contact forces (UIC 518 / EN 14363: Q at 20 Hz)."""


def contact_stiffness(load, c_h: float = DEFAULT_HERTZ_CONSTANT):
    """Linearized Hertz stiffness ``dF/ddelta = 1.5 C_H^{2/3} P^{1/3}`` [N/m] at the static load ``load`` [N]."""
    return 1.5 * c_h ** (2.0 / 3.0) * np.asarray(load, dtype=float) ** (1.0 / 3.0)


def wheel_frequencies(vehicle, c_h: float = DEFAULT_HERTZ_CONSTANT) -> np.ndarray:
    """``sqrt(k_H / m_w) / 2 pi`` [Hz] per axle (the wheel on its Hertz spring; inf for massless wheels)."""
    mw = np.diag(vehicle.mass)[vehicle.n_internal :]
    kh = contact_stiffness(vehicle.loads, c_h)
    with np.errstate(divide="ignore"):
        return np.where(mw > 0.0, np.sqrt(kh / np.where(mw > 0.0, mw, 1.0)) / (2 * math.pi), np.inf)


def hertz_of(options) -> float:
    """The Hertz constant [N/m^1.5] of ``options`` (the default when not given)."""
    return (
        DEFAULT_HERTZ_CONSTANT if options.hertz_constant is None else float(options.hertz_constant)
    )


def filter_hz_of(options) -> float:
    """The contact-force filter cut-off [Hz] of ``options`` (the default when not given)."""
    return (
        DEFAULT_FILTER_HZ if options.contact_filter_hz is None else float(options.contact_filter_hz)
    )
