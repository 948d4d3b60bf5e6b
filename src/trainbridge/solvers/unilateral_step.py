"""Time step of the unilateral contact model: resolve the wheel on its Hertz spring.

The default step is the smallest of 1/20 of the period of the stiffest wheel on its linearized
Hertz spring (so impacts are resolved; the wheel rings near 150 Hz), 1/40 of the period of the
highest bridge mode and of the vehicle with its wheels held, and the time to travel 1/200 of the
shortest span. A user step that does not resolve the wheel's ringing (``omega dt > 4``) is rejected.
Units: s, Hz, m/s.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .condensation import max_internal_frequency
from .unilateral_contact import DEFAULT_HERTZ_CONSTANT, wheel_frequencies
from .window import support_positions

STEPS_PER_HERTZ_PERIOD = 20
"""Time steps per period of the stiffest wheel on its Hertz spring (default step)."""


def default_time_step(bridge, vehicle, speed: float, c_h: float = DEFAULT_HERTZ_CONSTANT) -> float:
    """Default time step [s]: the smallest of

    * 1/20 of the period of the stiffest wheel on its Hertz spring (wheels with mass),
    * 1/40 of the period of the highest bridge mode,
    * 1/40 of the shortest period of the vehicle with its wheels held,
    * the time to travel 1/200 of the shortest span (support to support).
    """
    fw = wheel_frequencies(vehicle, c_h)
    fw = fw[np.isfinite(fw)]
    f_h = float(fw.max()) if fw.size else 0.0
    f_b = float(bridge.frequencies.max())
    f_v = max_internal_frequency(vehicle)
    cands = [float(np.diff(support_positions(bridge)).min()) / (200.0 * speed)]
    if f_h > 0:
        cands.append(1.0 / (STEPS_PER_HERTZ_PERIOD * f_h))
    cands.append(1.0 / (40.0 * f_b))
    if f_v > 0:
        cands.append(1.0 / (40.0 * f_v))
    return float(min(cands))



def time_step(bridge, vehicle, speed, options, c_h):
    """The step [s] of a passage: ``options.time_step`` (checked) or :func:`default_time_step`."""
    dt = (
        options.time_step
        if options.time_step is not None
        else default_time_step(bridge, vehicle, speed, c_h)
    )
    fw = wheel_frequencies(vehicle, c_h)
    fw = fw[np.isfinite(fw)]
    if fw.size and dt * 2 * math.pi * fw.max() > 4.0:
        raise InputError(
            "analysis.time_step",
            f"{dt:g} s does not resolve the wheel on its Hertz spring ({fw.max():.0f} Hz): use at most "
            f"{4.0 / (2 * math.pi * fw.max()):.3g} s",
        )
    return float(dt)
