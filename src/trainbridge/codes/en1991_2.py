"""EN 1991-2:2003 (traffic loads on bridges, railway part): the formulas of the dynamic check.

Pure functions of numbers: no bridge objects, no solvers. Each states its clause.

* damping lower limit by deck type and span -- 6.4.6.3.1, Table 6.6;
* additional damping ``Delta zeta`` for vehicle-bridge interaction -- 6.4.6.3.1(3), Eq. (6.13);
* speed range of the check, 40 m/s to 1.2 x the maximum line speed -- 6.4.6.2(1), (3);
* dynamic factors ``Phi_2`` and ``Phi_3`` -- 6.4.5.2, Eqs. (6.4), (6.5);
* ``phi'`` and ``phi''`` of real trains -- Annex C, Eqs. (C.1)-(C.6);
* limits of the first natural frequency -- 6.4.4, Fig. 6.10, Eqs. (6.1)-(6.3);
* Load Model 71 -- 6.3.2, Fig. 6.1;
* determinant length ``L_phi`` of continuous main girders -- 6.4.5.3, Table 6.2 case 5.2;
* which universal train applies -- 6.4.6.1.1, Table 6.4 (HSLM-B below 7 m).

What each formula was checked against is in :data:`VERIFICATION`: none could be checked
against the printed standard.

Conventions: SI units (m, s, N, Hz); damping as a ratio of critical (the standard tabulates
per cent); speeds in m/s except where a name ends in ``_kmh``; span ``L`` and determinant
length ``L_phi`` in m.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, check_positive
from ..units import kmh_to_ms, ms_to_kmh

DECKS = ("steel-composite", "prestressed-concrete", "filler-beam-reinforced-concrete")
"""Deck types of Table 6.6, as spelled in ``[check] deck``."""

MAINTENANCE = ("careful", "standard")
"""Track maintenance, 6.4.5.2(3): ``careful`` -> Phi_2 and phi''/2, ``standard`` -> Phi_3 and phi''."""

MIN_CHECK_SPEED = 40.0
"""Lowest speed of the check [m/s]: 6.4.6.2(3) "from 40 m/s up to the maximum design speed"."""

# Load Model 71, 6.3.2 and Fig. 6.1 (all values times the classification factor alpha):
LM71_POINT_LOAD = 250e3
"""Each of the four point loads [N]."""

LM71_POINT_OFFSETS = (-2.4, -0.8, 0.8, 2.4)
"""Positions of the point loads from the centre of the group [m] (1.6 m apart)."""

LM71_DISTRIBUTED = 80e3
"""Distributed load [N/m] on both sides of the central zone."""

LM71_CENTRAL_HALF_WIDTH = 3.2
"""Half length of the central zone [m] (6.4 m), which carries only the point loads."""

VERIFICATION = {
    "damping_table_6_6": (
        "EN 1991-2 Table 6.6 as transcribed from a secondary source; the same three expressions appear in an "
        "independent public implementation (Julia function ec1damping found with the search "
        "tool); not checked against the printed standard"
    ),
    "additional_damping_eq_6_13": (
        "transcribed from a secondary source and marked there 'to verify'; not checked against the standard: "
        "implemented as "
        "written, clipped at 0 (the expression turns negative just below 30 m, "
        "numerator root L = 29.2 m)"
    ),
    "dynamic_factors_phi2_phi3": (
        "EN 1991-2 6.4.5.2 Eqs. (6.4)/(6.5) as transcribed from a secondary source; not checked against the standard"
    ),
    "annex_c_real_trains": (
        "the worked example of the secondary source reproduced (L_phi 20 m, n0 5 Hz, 300 km/h -> phi' 0.6792, "
        "phi'' 0.0562), tested; the form 1 + phi = 1 + phi' + phi'' or 1 + phi' + 0.5 phi'' "
        "matches the text of the predecessor ENV 1991-3 found on eurocode.us; not checked "
        "against the printed Annex C"
    ),
    "frequency_limits_fig_6_10": (
        "transcribed from a secondary source and marked there 'to verify'; not checked against the standard "
        "(the curves are "
        "continuous at 20 m to 0.3 %, a consistency check that passes)"
    ),
    "determinant_length_table_6_2": (
        "EN 1991-2 Table 6.2 case 5.1 (simply supported: L_phi = L) and case 5.2 (continuous "
        "over n spans: L_phi = k L_m, L_m the mean span, k = 1.2, 1.3, 1.4, 1.5 for n = 2, 3, "
        "4, >= 5, and L_phi not less than the largest span) from memory of the standard and "
        "its commentaries; not checked against the printed table"
    ),
    "hslm_b_table_6_4": (
        "EN 1991-2 6.4.6.1.1 and Table 6.4: HSLM-B for simply supported spans below 7 m, "
        "HSLM-A (A1-A10) otherwise and for continuous structures, as restated in the brief of "
        "the standard's HSLM; N and d of HSLM-B read off the standard's figure by the user"
    ),
    "lm71_eq_6_14": (
        "LM71 (EN 1991-2 6.3.2, Fig. 6.1) and Eq. (6.14) from memory of the standard; not in "
        "the secondary source; informative only (not a pass/fail check)"
    ),
}
"""What each formula of this module was checked against (shown in the check's report)."""


def deck_type(deck: str) -> str:
    """``deck`` normalised to one of :data:`DECKS` (Table 6.6); InputError ``check.deck`` otherwise."""
    if not isinstance(deck, str) or deck.strip().lower() not in DECKS:
        raise InputError("check.deck", f"must be one of {', '.join(DECKS)}, got {deck!r}")
    return deck.strip().lower()


def maintenance_level(maintenance: str) -> str:
    """``maintenance`` if it is one of :data:`MAINTENANCE` (6.4.5.2(3)); InputError ``check.maintenance`` otherwise."""
    if maintenance not in MAINTENANCE:
        raise InputError("check.maintenance", f"must be one of {', '.join(MAINTENANCE)}, got {maintenance!r}")
    return maintenance


# -- damping, 6.4.6.3.1 -------------------------------------------------------------
def damping_lower_limit(deck: str, span: float) -> float:
    """Lower limit of the damping ratio ``zeta`` [-], EN 1991-2 6.4.6.3.1, Table 6.6.

    Table 6.6 (per cent, span ``L`` [m]): steel and composite ``0.5 + 0.125 (20 - L)``
    for L < 20 m, else 0.5; prestressed concrete ``1.0 + 0.07 (20 - L)``, else 1.0;
    filler beam and reinforced concrete ``1.5 + 0.07 (20 - L)``, else 1.5.
    Returned as a ratio (per cent / 100).
    """
    deck = deck_type(deck)
    span = check_positive("bridge.span", span)
    base, slope = {
        "steel-composite": (0.5, 0.125),
        "prestressed-concrete": (1.0, 0.07),
        "filler-beam-reinforced-concrete": (1.5, 0.07),
    }[deck]
    pct = base + slope * (20.0 - span) if span < 20.0 else base
    return pct / 100.0


def additional_damping(span: float) -> float:
    """Additional damping ``Delta zeta`` [-] for spans under 30 m, EN 1991-2 6.4.6.3.1(3), Eq. (6.13).

    ``Delta zeta (%) = (0.0187 L - 0.00064 L^2) / (1 - 0.0441 L - 0.0044 L^2 + 0.000255 L^3)``
    for ``L < 30 m`` (Fig. 6.15), 0 otherwise. It accounts for vehicle-bridge interaction
    when moving loads are used. The expression crosses zero at L = 29.2 m; it is
    clipped at 0 so that it never reduces the damping (marked "to verify" in the source it was transcribed from).
    """
    L = check_positive("bridge.span", span)
    if L >= 30.0:
        return 0.0
    pct = (0.0187 * L - 0.00064 * L**2) / (1.0 - 0.0441 * L - 0.0044 * L**2 + 0.000255 * L**3)
    return max(pct, 0.0) / 100.0


def design_damping(deck: str, span: float) -> float:
    """Damping ratio for the check when none is given [-]: Table 6.6 lower limit + ``Delta zeta``
    of Eq. (6.13), EN 1991-2 6.4.6.3.1(3)."""
    return damping_lower_limit(deck, span) + additional_damping(span)


# -- speeds, 6.4.6.2 ----------------------------------------------------------------
def max_design_speed(line_speed: float) -> float:
    """Maximum design speed [m/s] = 1.2 x maximum line speed [m/s], EN 1991-2 6.4.6.2(1)."""
    return 1.2 * check_positive("check.line_speed_kmh", line_speed)


def check_speeds(line_speed: float, step_kmh: float = 1.0) -> np.ndarray:
    """Speeds [m/s] of the check: 40 m/s (EN 1991-2 6.4.6.2(3)) to 1.2 x line speed (6.4.6.2(1)),
    ``step_kmh`` apart.

    Built as ``start + i * step`` in km/h and rounded to 1e-9 km/h; the maximum design
    speed is always the last value. If 1.2 x line speed is below 40 m/s (a case the
    standard's dynamic check hardly meets) the range starts at half the design speed.
    """
    vmax_kmh = round(ms_to_kmh(max_design_speed(line_speed)), 9)
    step_kmh = check_positive("check.speed_step_kmh", step_kmh)
    start = ms_to_kmh(MIN_CHECK_SPEED)
    if vmax_kmh <= start:
        start = 0.5 * vmax_kmh
    n = math.floor((vmax_kmh - start) / step_kmh + 1e-9)
    kmh = np.round(start + step_kmh * np.arange(n + 1), 9)
    if vmax_kmh - kmh[-1] > 1e-6:
        kmh = np.append(kmh, round(vmax_kmh, 9))
    return kmh_to_ms(kmh)


# -- dynamic factors, 6.4.5.2 and Annex C ----------------------------------------------
def phi2(l_phi: float) -> float:
    """Dynamic factor ``Phi_2`` for carefully maintained track, EN 1991-2 6.4.5.2 Eq. (6.4).

    ``1.44 / (sqrt(L_phi) - 0.2) + 0.82``, bounded to ``[1.00, 1.67]``; ``L_phi`` [m].
    """
    L = check_positive("bridge.span", l_phi)
    return float(min(max(1.44 / (math.sqrt(L) - 0.2) + 0.82, 1.0), 1.67))


def phi3(l_phi: float) -> float:
    """Dynamic factor ``Phi_3`` for standard maintenance, EN 1991-2 6.4.5.2 Eq. (6.5).

    ``2.16 / (sqrt(L_phi) - 0.2) + 0.73``, bounded to ``[1.00, 2.00]``; ``L_phi`` [m].
    """
    L = check_positive("bridge.span", l_phi)
    return float(min(max(2.16 / (math.sqrt(L) - 0.2) + 0.73, 1.0), 2.0))


def phi_static(l_phi: float, maintenance: str = "careful") -> float:
    """``Phi_2`` (``maintenance="careful"``) or ``Phi_3`` (``"standard"``), EN 1991-2 6.4.5.2(3)."""
    return phi2(l_phi) if maintenance_level(maintenance) == "careful" else phi3(l_phi)


def phi_prime(speed, l_phi: float, n0: float):
    """``phi'`` of EN 1991-2 Annex C (Eqs. (C.1)-(C.6) as transcribed from a secondary source) for a real
    train at ``speed`` [m/s].

    ``K = v / (2 L_phi n0)``; ``phi' = K / (1 - K + K^4)`` for ``K < 0.76``, else 1.325.
    Accepts scalars or arrays of speed.
    """
    v = np.asarray(speed, dtype=float)
    K = v / (2.0 * l_phi * n0)
    out = np.where(K < 0.76, K / (1.0 - K + K**4), 1.325)
    return float(out) if out.ndim == 0 else out


def phi_double_prime(speed, l_phi: float, n0: float):
    """``phi''`` of EN 1991-2 Annex C (track irregularities) at ``speed`` [m/s],
    never negative.

    ``phi'' = (alpha/100) [56 exp(-(L_phi/10)^2) + 50 (L_phi n0 / 80 - 1) exp(-(L_phi/20)^2)]``,
    ``alpha = v/22`` for ``v <= 22 m/s``, else 1.
    """
    v = np.asarray(speed, dtype=float)
    alpha = np.where(v <= 22.0, v / 22.0, 1.0)
    L = l_phi
    val = alpha / 100.0 * (
        56.0 * math.exp(-((L / 10.0) ** 2)) + 50.0 * (L * n0 / 80.0 - 1.0) * math.exp(-((L / 20.0) ** 2))
    )
    out = np.maximum(val, 0.0)
    return float(out) if out.ndim == 0 else out


def real_train_factor(speed, l_phi: float, n0: float, maintenance: str = "careful"):
    """``1 + phi`` of EN 1991-2 Annex C: ``1 + phi' + phi''/2`` (careful) or
    ``1 + phi' + phi''`` (standard maintenance)."""
    w = 0.5 if maintenance_level(maintenance) == "careful" else 1.0
    return 1.0 + phi_prime(speed, l_phi, n0) + w * phi_double_prime(speed, l_phi, n0)


# -- determinant length, 6.4.5.3 ----------------------------------------------------
L_PHI_FACTORS = ((2, 1.2), (3, 1.3), (4, 1.4), (5, 1.5))
"""(number of spans n, factor k) of EN 1991-2 Table 6.2 case 5.2: ``L_phi = k L_m``; k = 1.5 for n >= 5."""


def determinant_length(spans) -> float:
    """Determinant length ``L_phi`` [m] of a main girder, EN 1991-2 6.4.5.3, Table 6.2.

    One span (case 5.1, simply supported): ``L_phi = L``. A girder continuous over ``n``
    spans (case 5.2): ``L_phi = k L_m`` with ``L_m`` the mean span and ``k`` from
    :data:`L_PHI_FACTORS` (1.2, 1.3, 1.4, 1.5 for 2, 3, 4, >= 5 spans), but not less than
    the largest span ``max L_i``.
    """
    L = np.asarray(spans, dtype=float).ravel()
    if L.size == 0 or not np.all(np.isfinite(L)) or np.any(L <= 0.0):
        raise InputError("bridge.spans", f"expected positive span lengths, got {spans!r}")
    n = L.size
    if n == 1:
        return float(L[0])
    k = dict(L_PHI_FACTORS)[min(n, 5)]
    return float(max(k * L.mean(), L.max()))


HSLM_B_MAX_SPAN = 7.0
"""HSLM-B replaces HSLM-A for simply supported spans below this length [m] (EN 1991-2 Table 6.4)."""


def needs_hslm_b(span: float, simply_supported: bool) -> bool:
    """True when EN 1991-2 Table 6.4 requires HSLM-B instead of HSLM-A: a simply supported
    span ``span`` [m] below 7 m. Continuous structures always take HSLM-A."""
    return bool(simply_supported) and check_positive("bridge.span", span) < HSLM_B_MAX_SPAN


# -- frequency limits, 6.4.4 ----------------------------------------------------------
def frequency_limits(span: float) -> tuple[float, float] | None:
    """Lower and upper limits of the first natural frequency [Hz], EN 1991-2 6.4.4, Fig. 6.10.

    Upper ``94.76 L^-0.748`` (Eq. 6.1); lower ``80 / L`` for 4 <= L <= 20 m (Eq. 6.2) and
    ``23.58 L^-0.592`` for 20 < L <= 100 m (Eq. 6.3). ``None`` outside 4-100 m, where the
    figure does not apply. (Marked "to verify" in the source it was transcribed from.)
    """
    L = check_positive("bridge.span", span)
    if L < 4.0 or L > 100.0:
        return None
    upper = 94.76 * L**-0.748
    lower = 80.0 / L if L <= 20.0 else 23.58 * L**-0.592
    return float(lower), float(upper)


def frequency_limit_curves(n: int = 200) -> dict:
    """The two curves of EN 1991-2 Fig. 6.10 over 4-100 m: ``{"span", "lower", "upper"}`` arrays
    of ``n`` spans [m] (geometric spacing) and limits [Hz] from :func:`frequency_limits`."""
    spans = np.geomspace(4.0, 100.0, n)
    lims = np.array([frequency_limits(x) for x in spans])
    return {"span": spans, "lower": lims[:, 0], "upper": lims[:, 1]}
