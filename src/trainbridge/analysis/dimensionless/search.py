"""The paper's quantity: the minimum contact force of one axle, optionally at the resonance peak."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ...errors import InputError, check_positive
from .cost import DEFAULT_MAX_MEMORY, DEFAULT_MAX_WORK, GOLDEN_STEPS, check_cost
from .parameters import (
    DEFAULT_STEPS_PER_PERIOD,
    MODEL_RANGES,
    PAPER_AXLES,
    PAPER_MU1,
    PAPER_ZETA,
    PAPER_ZETA_T,
    DimensionlessParameters,
    _check_axle,
    _check_steps,
    _is_integer,
)
from .solver import simulate

SEARCH_TARGETS = ("response", "contact")


@dataclass(frozen=True)
class ContactMinimum:
    """Minimum normalized contact force of one axle, and how it was obtained.

    Attributes
    ----------
    min_contact_force_ratio : float
        Minimum ``F/P`` of ``axle`` while on the bridge, at ``alpha`` [-].
    axle : int
        Axle analysed (from 1).
    alpha : float
        Dimensionless speed used [-].
    resonance_alpha : float
        First-resonance value ``1/ld`` [-].
    max_response : float
        Largest ``|xi|`` until ``axle`` leaves the bridge [-].
    search : float or None
        Relative half-width of the searched window of ``alpha`` (None: no search).
    search_target : str or None
        ``"response"`` (alpha of the largest bridge response, the resonance
        peak) or ``"contact"`` (alpha of the smallest contact force).
    window_min_contact_force_ratio : float or None
        Smallest ``F/P`` of ``axle`` over every alpha evaluated in the window.
    evaluations : int
        Passages integrated.
    """

    min_contact_force_ratio: float
    axle: int
    alpha: float
    resonance_alpha: float
    max_response: float
    search: float | None = None
    search_target: str | None = None
    window_min_contact_force_ratio: float | None = None
    evaluations: int = 1
    parameters: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-ready dict (keys first)."""
        out = {
            "min_contact_force_ratio": self.min_contact_force_ratio,
            "axle": self.axle,
            "alpha": self.alpha,
        }
        if self.search is not None:
            out.update(
                resonance_alpha=self.resonance_alpha,
                search=self.search,
                search_target=self.search_target,
                window_min_contact_force_ratio=self.window_min_contact_force_ratio,
                max_response=self.max_response,
            )
        return out


def _evaluate(p, alpha, axle, steps, limits):
    r = simulate(replace(p, alpha=alpha), steps_per_period=steps, until_axle=axle, **limits)
    return r.axle_min_contact_force_ratio(axle), float(np.max(np.abs(r.xi))), r


def contact_minimum(
    eta,
    mu,
    mu1=PAPER_MU1,
    ld=1.0,
    alpha=None,
    zeta=PAPER_ZETA,
    zeta_t=PAPER_ZETA_T,
    n_axles=PAPER_AXLES,
    axle=None,
    *,
    search: float | None = None,
    search_target: str = "response",
    search_points: int = 21,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    max_work: float = DEFAULT_MAX_WORK,
    max_memory: float = DEFAULT_MAX_MEMORY,
) -> ContactMinimum:
    """Minimum ``F/P`` of one axle while on the bridge, optionally at the resonance peak.

    Parameters
    ----------
    eta, mu, mu1, ld, alpha, zeta, zeta_t, n_axles
        Fundamental parameters (see :class:`DimensionlessParameters`);
        ``alpha=None`` takes the first resonance ``1/ld``.
    axle : int, optional
        Axle analysed (from 1); default the last one (the paper's axle 15).
    search : float, optional
        If given, search ``alpha`` in the window ``a0 (1 -/+ search)`` around
        ``a0`` (``alpha`` if given, else ``1/ld``): ``search_points`` evenly
        spaced values, then a golden-section refinement around the best one.
        The interaction lowers the coupled frequency, so the true resonance
        peak lies slightly below ``1/ld`` (paper §4 likewise scans speeds
        around ``V = n0 d``).
    search_target : {"response", "contact"}
        Which alpha the search keeps: the largest bridge response ``max|xi|``
        (the resonance peak, default) or the smallest ``F/P`` of ``axle``.
    search_points : int
        Evenly spaced evaluations of the window before refinement.
    steps_per_period : int
        Time steps per period of the fastest oscillator.
    max_work, max_memory : float
        Limits of the estimated time steps x DOFs of all passages and of the
        memory of one passage [bytes], checked before any passage (see :mod:`.cost`).
    """
    p = DimensionlessParameters(
        eta=eta, mu=mu, ld=ld, mu1=mu1, alpha=alpha, zeta=zeta, zeta_t=zeta_t, n_axles=n_axles
    )
    axle = p.n_axles if axle is None else _check_axle(axle, p.n_axles)
    steps = _check_steps(steps_per_period)
    limits = dict(max_work=max_work, max_memory=max_memory)
    a0 = p.speed
    if search is None:
        check_cost(p, steps, axle, **limits)
        fmin, resp, _ = _evaluate(p, a0, axle, steps, limits)
        return ContactMinimum(fmin, axle, a0, p.resonance_alpha, resp, parameters=p.as_dict())

    w = check_positive("search", search)
    if w >= 1.0:
        raise InputError("search", f"relative half-width must be below 1, got {search!r}")
    if search_target not in SEARCH_TARGETS:
        raise InputError(
            "search_target", f"must be one of {', '.join(SEARCH_TARGETS)}, got {search_target!r}"
        )
    if not _is_integer(search_points) or search_points < 3:
        raise InputError("search_points", f"must be an integer >= 3, got {search_points!r}")
    top, hi = a0 * (1.0 + w), MODEL_RANGES["alpha"][1]
    if top > hi:
        raise InputError(
            "search",
            f"the searched window reaches alpha = {top:.6g}, beyond {hi:g} where the model holds",
        )
    check_cost(p, steps, axle, w, int(search_points), **limits)
    cache: dict[float, tuple[float, float]] = {}

    def score(a):
        if a not in cache:
            f, r, _ = _evaluate(p, a, axle, steps, limits)
            cache[a] = (f, r)
        f, r = cache[a]
        return -r if search_target == "response" else f  # minimise

    grid = np.linspace(a0 * (1.0 - w), a0 * (1.0 + w), int(search_points))
    scores = [score(float(a)) for a in grid]
    i = int(np.argmin(scores))
    lo = float(grid[max(i - 1, 0)])
    hi = float(grid[min(i + 1, grid.size - 1)])
    # golden-section refinement inside the bracketing interval
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    for _ in range(GOLDEN_STEPS):
        if score(c) < score(d):
            hi, d = d, c
            c = hi - g * (hi - lo)
        else:
            lo, c = c, d
            d = lo + g * (hi - lo)
    best = min(cache, key=score)
    f, r = cache[best]
    window_min = min(v[0] for v in cache.values())
    return ContactMinimum(
        f,
        axle,
        best,
        p.resonance_alpha,
        r,
        search=w,
        search_target=search_target,
        window_min_contact_force_ratio=window_min,
        evaluations=len(cache),
        parameters=replace(p, alpha=best).as_dict(),
    )


def min_contact_force_ratio(
    eta,
    mu,
    mu1=PAPER_MU1,
    ld=1.0,
    alpha=None,
    zeta=PAPER_ZETA,
    zeta_t=PAPER_ZETA_T,
    n_axles=PAPER_AXLES,
    axle=None,
    **kwargs,
) -> float:
    """Minimum ``F/P`` of ``axle`` (default the last) while on the bridge [-].

    Default ``alpha`` is the first resonance ``d/L``; keywords of
    :func:`contact_minimum` (``search=``, ...) are accepted, and then the value
    at the alpha found is returned (use :func:`contact_minimum` to know it).
    """
    return contact_minimum(
        eta, mu, mu1, ld, alpha, zeta, zeta_t, n_axles, axle, **kwargs
    ).min_contact_force_ratio
