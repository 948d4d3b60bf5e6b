"""ERRI D214 simplified methods: DER and LIR envelope estimates (travelling loads).

Both methods (ERRI D214 Committee, *Rail bridges for speeds > 200 km/h*, Report RP9,
1999; J. Domínguez Barbero, PhD thesis, UPM Madrid 2001; J.M. Goicolea et al.,
"New dynamic analysis methods for railway bridges in codes IAPF and Eurocode 1",
2002; EN 1991-2 Annex E uses the same train "signature") split the response of a
simply supported span to a train of constant axle loads into

* a **bridge factor** ``A``: the free-vibration amplitude that one axle leaves behind
  when it has crossed the span, and
* a **train factor** ``G(lambda)`` (signature, aggressiveness): how the free vibrations of
  successive axles add up with the phase lag ``2 pi (d_i - d_k) / lambda``, where
  ``lambda = V / n`` is the wavelength of the excitation.

This module re-derives both factors from the modal equation rather than copying
the published constants, which could not be checked here; the structure is that of the
references:

* one axle ``P`` crossing a span ``L`` at speed ``V``, mode ``j``
  (``phi_j = sin(j pi x / L)``, modal mass ``M = m L / 2``, ``omega_j``, ``zeta``):
  the modal displacement after the axle has left is
  ``Im[ exp(-c (t - t_exit)) P J_j / (M omega_dj) ]`` with
  ``c = zeta omega_j - i omega_dj``, ``b = j pi V / L``, ``T = L / V`` and
  ``J_j = int_0^T exp(-c (T - s)) sin(b s) ds = b (exp(-c T) - (-1)^j) / (c^2 + b^2)``
  (exact, Duhamel integral). Undamped and for mode 1 this is the LIR bridge factor
  ``A(K) = K/(1 - K^2) sqrt(exp(-2 zeta pi / K) + 1 + 2 cos(pi / K) exp(-zeta pi / K))``
  of the references, ``K = V / (2 L n0)``, once multiplied by ``omega^2``.
* **LIR** (residual influence line): the free vibrations left by axles ``1..i`` add up
  exactly (linear, each decayed since its exit):
  ``G_i = | sum_{k<=i} P_k exp(-c (d_i - d_k) / V) |``, ``G = max_i G_i``.
  After the last axle has left this is the exact TLM free vibration; during the passage
  the forced response of the axles still on the span is neglected.
* **DER** (decomposition of the excitation at resonance): the train is treated as its
  resonant Fourier harmonic, the damping as an average over the train length:
  ``G_i = | sum_{k<=i} P_k exp(i 2 pi d_k / lambda) | (1 - exp(-2 pi zeta X_i/lambda)) / (2 pi zeta X_i / lambda)``,
  ``X_i = d_i``, with the undamped bridge factor. For a train of equal, equally spaced
  loads at resonance DER and LIR agree to second order in ``zeta``.

Estimates at the output point ``x_out``, every mode kept in the bridge (the references use
the fundamental mode only; here each mode is treated alike and their amplitudes are added,
an upper estimate):

* ``max_acceleration = sum_j omega_j^2 |phi_j(x_out)| |J_j| G_j / (M omega_dj)``;
* ``max_displacement = y_stat + sum_j |phi_j(x_out)| |J_j| G_j / (M omega_dj)``: the
  largest static deflection of the crawling train (exact beam formula) plus the
  free-vibration amplitude (an upper estimate of quasi-static plus resonant parts).

Rows follow the result row (docs/results.md) with contact-force fields 1.0,
``min_contact_force_axle`` 1, ``min_contact_force_ratio_filtered`` 1.0 and
``lift_off_duration`` 0.0 (no vehicle model).

Only one simply supported span (``structure.sine_span`` equal to its length): other
structures are refused with one line naming ``train.model`` (:func:`require_simply_supported`).

Units: SI (m, kg, s, N); speeds in m/s; deflections positive downward.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, check_array
from ..rows import make_row

METHODS = ("der", "lir")

_TINY_DAMPING = 1e-7
"""Damping used for DER's undamped bridge factor, to keep ``c^2 + b^2`` away from 0 at ``K = 1``."""


def require_simply_supported(structure) -> None:
    """Refuse structures other than one simply supported span (sine modes of modal mass ``m L / 2``).

    The DER and LIR envelopes of ERRI D214 are derived for simply supported spans (the
    bridge factor ``A`` is the Duhamel integral of one sine pulse and the exit phase
    ``(-1)^j``); no exact generalization to other shapes is claimed here.
    """
    L = structure.sine_span
    if L is None or not math.isclose(L, structure.length):
        raise InputError(
            "train.model",
            "the DER and LIR methods of ERRI D214 apply to simply supported spans only; "
            "use model = \"moving-loads\" for this bridge",
        )


def single_axle_factor(bridge, speeds, mode: int, damping: float) -> np.ndarray:
    """``|J_j| / (M omega_dj)`` [m/N]: free-vibration amplitude of mode ``mode`` left by a unit axle load.

    ``speeds`` [m/s] array; ``damping`` the ratio used in the Duhamel kernel.
    """
    V = np.asarray(speeds, dtype=float)
    L = bridge.span
    omega = bridge.omegas[mode - 1]
    z = max(damping, _TINY_DAMPING)
    wd = omega * math.sqrt(1.0 - z * z)
    c = z * omega - 1j * wd
    b = mode * math.pi * V / L
    T = L / V
    J = b * (np.exp(-c * T) - (-1.0) ** mode) / (c * c + b * b)
    return np.abs(J) / (bridge.modal_mass * wd)


def signature(train, speeds, frequency: float, damping: float, method: str, last: bool = False) -> np.ndarray:
    """Train factor ``G`` [N] of ``method`` ("der" or "lir") for a mode of ``frequency`` [Hz].

    ``G = max_i G_i`` over the axles, see the module docstring; with ``last=True`` the
    value ``G_N`` when the last axle leaves (for LIR: the exact residual vibration of the
    whole train). ``speeds`` [m/s] array.
    """
    V = np.asarray(speeds, dtype=float)
    d = np.asarray(train.positions, dtype=float)
    P = np.asarray(train.loads, dtype=float)
    omega = 2.0 * math.pi * frequency
    if method == "lir":
        wd = omega * math.sqrt(1.0 - damping * damping)
        c = damping * omega - 1j * wd
        S = np.zeros(V.shape, dtype=complex)
        G = np.zeros(V.shape)
        prev = 0.0
        for dk, pk in zip(d, P):
            S = S * np.exp(-c * (dk - prev) / V) + pk
            prev = dk
            G = np.maximum(G, np.abs(S))
        return np.abs(S) if last else G
    if method == "der":
        k = omega / V  # 2 pi / lambda [1/m]
        S = np.zeros(V.shape, dtype=complex)
        G = np.zeros(V.shape)
        for dk, pk in zip(d, P):
            S = S + pk * np.exp(1j * k * dk)
            x = damping * k * dk  # 2 pi zeta X_i / lambda
            avg = np.where(x > 1e-12, -np.expm1(-x) / np.where(x > 1e-12, x, 1.0), 1.0)
            G = np.maximum(G, np.abs(S) * avg)
        return np.abs(S) * avg if last else G
    raise InputError("train.model", f"unknown simplified method {method!r}; use 'der' or 'lir'")


def estimate(bridge, train, speeds, position: float = 0.5, method: str = "lir", y_stat: float | None = None):
    """DER or LIR estimates at each speed.

    Parameters
    ----------
    bridge : Bridge
    train : AxleTrain
    speeds : array_like
        Speeds [m/s], positive.
    position : float
        Output point as a fraction of the span.
    method : {"der", "lir"}
    y_stat : float, optional
        Largest static deflection at the output point [m]; computed when ``None``.

    Returns
    -------
    dict of ndarray
        ``max_acceleration`` [m/s^2], ``max_displacement`` [m], ``free_vibration`` [m]
        (the dynamic amplitude without the static part).
    """
    if method not in METHODS:
        raise InputError("train.model", f"unknown simplified method {method!r}; use 'der' or 'lir'")
    require_simply_supported(bridge)
    V = check_array("speeds.values", speeds, positive=True)
    x_out = position * bridge.span
    shape = np.abs(bridge.shapes(np.array([x_out]))[0])
    acc = np.zeros(V.shape)
    disp = np.zeros(V.shape)
    zetas = bridge.dampings
    for j in range(1, bridge.modes + 1):
        if shape[j - 1] < 1e-12:
            continue
        zeta = float(zetas[j - 1])
        a_fac = single_axle_factor(bridge, V, j, zeta if method == "lir" else 0.0)
        G = signature(train, V, float(bridge.frequencies[j - 1]), zeta, method)
        amp = shape[j - 1] * a_fac * G
        disp += amp
        acc += bridge.omegas[j - 1] ** 2 * amp
    if y_stat is None:
        from .static import static_max_deflection

        y_stat = static_max_deflection(bridge, train, x_out)
    return {"max_acceleration": acc, "max_displacement": y_stat + disp, "free_vibration": disp}


def sweep_rows(bridge, axle_train, speeds, options=None, progress=False, method: str = "der") -> list[dict]:
    """Rows of the sweep contract for ``model = "der"`` / ``"lir"`` (called by the MODELS registry).

    ``speeds`` [m/s]; ``options`` an :class:`~trainbridge.options.AnalysisOptions`
    (only ``position`` is used). One row per speed, in the given order.
    """
    require_simply_supported(bridge)
    position = 0.5 if options is None else options.position
    V = check_array("speeds.values", speeds, positive=True)
    est = estimate(bridge, axle_train, V, position, method)
    rows = []
    for i, v in enumerate(V):
        rows.append(make_row(axle_train.name, v, est["max_displacement"][i], est["max_acceleration"][i]))
    return rows
