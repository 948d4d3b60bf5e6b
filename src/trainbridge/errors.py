"""Errors raised for bad input.

Every validation failure raises :class:`InputError` naming the offending field
and the reason; the CLI prints it as one line and exits with status 2.
"""

from __future__ import annotations

import math
import threading
from contextlib import contextmanager

import numpy as np


class InputError(ValueError):
    """Bad input: ``field`` names what is wrong, ``reason`` says why."""

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")


class Stopped(Exception):
    """The work was asked to stop (:func:`stoppable`): its client left, the server stops."""


_STOP = threading.local()


@contextmanager
def stoppable(event: threading.Event):
    """Within this block (in this thread), long loops of the library stop once ``event``
    is set, raising :class:`Stopped` (see :func:`check_stop`)."""
    previous = getattr(_STOP, "event", None)
    _STOP.event = event
    try:
        yield
    finally:
        _STOP.event = previous


def check_stop() -> None:
    """Raise :class:`Stopped` if the work of this thread was asked to stop (cheap)."""
    event = getattr(_STOP, "event", None)
    if event is not None and event.is_set():
        raise Stopped()


def check_finite(field: str, value) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    if isinstance(value, bool):
        raise InputError(field, f"expected a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(field, f"expected a number, got {value!r}") from None
    if not math.isfinite(x):
        raise InputError(field, f"must be finite, got {value!r}")
    return x


def check_positive(field: str, value) -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0."""
    x = check_finite(field, value)
    if x <= 0.0:
        raise InputError(field, f"must be positive, got {value!r}")
    return x


def check_nonnegative(field: str, value) -> float:
    """Return ``value`` as a float, or raise unless it is finite and >= 0."""
    x = check_finite(field, value)
    if x < 0.0:
        raise InputError(field, f"must not be negative, got {value!r}")
    return x


def check_array(field: str, values, *, positive=False, nonnegative=False) -> np.ndarray:
    """Return a 1-D float array, raising on non-numeric, NaN, inf or sign violations."""
    try:
        a = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise InputError(field, f"expected a list of numbers, got {values!r}") from None
    if a.ndim != 1:
        raise InputError(field, "expected a one-dimensional list of numbers")
    if not np.all(np.isfinite(a)):
        raise InputError(field, "all values must be finite (found NaN or infinity)")
    if positive and np.any(a <= 0.0):
        raise InputError(field, "all values must be positive")
    if nonnegative and np.any(a < 0.0):
        raise InputError(field, "no value may be negative")
    return a
