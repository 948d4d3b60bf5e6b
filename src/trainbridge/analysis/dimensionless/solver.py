"""One dimensionless passage: the Newmark integration of the SIM equations.

Integrator: Newmark's average-acceleration rule (trapezoidal, gamma = 1/2,
beta = 1/4; second order, unconditionally stable for the frozen-coefficient
linear system), solved each step in O(N) by condensing the axle rows onto the
bridge row (the effective matrix has an arrow pattern). The kernel
(:mod:`._kernel`) is numba compiled with ``cache=True`` and imported only when
a passage is computed. DOF order: ``[xi, zbar_1, ..., zbar_N]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from .cost import DEFAULT_MAX_MEMORY, DEFAULT_MAX_WORK, check_cost
from .parameters import DEFAULT_STEPS_PER_PERIOD, DimensionlessParameters, _check_axle, _check_steps

_KERNEL = None


def _kernel():
    """The compiled Newmark kernel (numba imported lazily, compiled once and cached)."""
    global _KERNEL
    if _KERNEL is None:
        from ._kernel import newmark_sim

        _KERNEL = newmark_sim
    return _KERNEL


@dataclass(frozen=True, eq=False)
class DimensionlessResult:
    """Time history of one dimensionless passage.

    Attributes
    ----------
    parameters : DimensionlessParameters
        The parameters, with ``alpha`` the value actually used.
    tau : ndarray, shape (nt,)
        Dimensionless time ``n0 t`` [-]; 0 when axle 1 enters.
    xi : ndarray, shape (nt,)
        Dimensionless first-mode amplitude ``q/delta`` [-], downward positive.
    ratios : ndarray, shape (nt, N)
        Normalized contact forces ``F_k/P`` [-] (compression positive).
    on_bridge : ndarray of bool, shape (nt, N)
        Axle ``k`` on the bridge at ``tau`` (computed when first read).
    """

    parameters: DimensionlessParameters
    tau: np.ndarray
    xi: np.ndarray
    ratios: np.ndarray

    @cached_property
    def on_bridge(self) -> np.ndarray:
        """Boolean mask ``(nt, N)``: axle ``k`` on the bridge at ``tau``."""
        return _on_bridge(self.tau, self.parameters.entry_times(), self.alpha)

    @property
    def alpha(self) -> float:
        """Dimensionless speed used [-]."""
        return self.parameters.speed

    def axle_min_contact_force_ratio(self, axle: int) -> float:
        """Minimum ``F/P`` of axle ``axle`` (from 1) while it is on the bridge."""
        k = _check_axle(axle, self.parameters.n_axles) - 1
        on = _on_bridge(self.tau, self.parameters.entry_times()[k : k + 1], self.alpha)[:, 0]
        return float(np.min(self.ratios[on, k]))

    @property
    def min_contact_force_ratio(self) -> float:
        """Minimum ``F/P`` over all axles while on the bridge."""
        return float(np.min(self.ratios[self.on_bridge]))

    @property
    def max_response(self) -> float:
        """Largest ``|xi|`` of the passage (the bridge response) [-]."""
        return float(np.max(np.abs(self.xi)))

    def to_dataframe(self):
        """History as a pandas DataFrame: ``tau``, ``xi``, ``ratio_axle_k`` (NaN off the bridge)."""
        import pandas as pd

        data = {"tau": self.tau, "xi": self.xi}
        for k in range(self.parameters.n_axles):
            data[f"ratio_axle_{k + 1}"] = np.where(self.on_bridge[:, k], self.ratios[:, k], np.nan)
        return pd.DataFrame(data)


def _on_bridge(tau, tau_k, alpha):
    s = tau[:, None] - tau_k[None, :]
    return (s >= -1e-12) & (s <= 1.0 / alpha + 1e-12)


def simulate(
    params: DimensionlessParameters | None = None,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    until_axle: int | None = None,
    max_work: float = DEFAULT_MAX_WORK,
    max_memory: float = DEFAULT_MAX_MEMORY,
    **kwargs,
) -> DimensionlessResult:
    """Integrate the dimensionless SIM with the numba Newmark kernel.

    Parameters
    ----------
    params : DimensionlessParameters, optional
        The parameters; or give them as keywords (``eta=, mu=, ld=, ...``).
    steps_per_period : int
        Steps per period of the fastest uncoupled oscillator (default 100).
    until_axle : int, optional
        Stop when this axle leaves the bridge (default: the last axle).
    max_work, max_memory : float
        Limits of the estimated time steps x DOFs and of the memory of the
        histories [bytes], checked before the integration (see :mod:`.cost`).

    Returns
    -------
    DimensionlessResult
        Histories from ``tau = 0`` until the axle leaves the bridge.
    """
    if params is None:
        params = DimensionlessParameters(**kwargs)
    elif kwargs:
        params = replace(params, **kwargs)
    steps = _check_steps(steps_per_period)
    p = params
    alpha = p.speed
    tau_k = p.entry_times()
    last = p.n_axles if until_axle is None else _check_axle(until_axle, p.n_axles)
    check_cost(p, steps, last, max_work=max_work, max_memory=max_memory)
    tau_end = tau_k[last - 1] + 1.0 / alpha
    n_steps = int(math.ceil(tau_end / p.time_step(steps)))
    h = tau_end / n_steps
    xi, ratios = _kernel()(p.eta, p.mu, p.mu1, alpha, p.zeta, p.zeta_t, tau_k, h, n_steps)
    tau = np.arange(n_steps + 1) * h
    tau[-1] = tau_end
    p_used = replace(p, alpha=alpha)
    return DimensionlessResult(p_used, tau, xi, ratios)
