"""Post-processing of unilateral-contact passages: filtered forces, flights, per-axle statistics.

Filtered contact force: a 4th-order Butterworth low-pass applied forward and backward (zero
phase), cut-off ``options.contact_filter_hz`` (default 20 Hz, UIC 518 / EN 14363). An axle is on
the bridge while ``0 <= V t - d_k <= length``; statistics [N, s, m] are taken over that time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..passage_result import PassageResult
from .unilateral_contact import filter_hz_of


@dataclass(frozen=True, eq=False, repr=False)  # the short repr of PassageResult
class UnilateralResult(PassageResult):
    """A :class:`PassageResult` with per-axle contact data of the unilateral model.

    Attributes
    ----------
    axle_contact : dict of ndarray, each of shape (n_axles,)
        ``min_force`` [N] raw minimum contact force on the bridge,
        ``min_force_ratio``, ``max_force_ratio``, ``min_force_ratio_filtered`` (F/P),
        ``unloading_ratio`` = max ``(P - F)/P`` raw (Delta Q / Q),
        ``unloading_ratio_filtered``,
        ``lift_off_time`` [s] start of the first flight on the bridge (nan if none),
        ``lift_off_position`` [m] position of the axle on the bridge then (nan),
        ``lift_off_duration`` [s] longest flight on the bridge (0 if none),
        ``lift_off_total`` [s] total flight time on the bridge.
    compression : ndarray, shape (nt, n_axles)
        Contact compressions ``delta`` [m] (negative: gap).
    filtered_forces : ndarray, shape (nt, n_axles)
        Low-pass filtered contact forces [N].
    stats : dict
        Solver statistics: ``time_step``, ``steps``, ``newton_iterations``, ``jacobian_refreshes``.
    """

    axle_contact: dict = field(default_factory=dict)
    compression: np.ndarray | None = None
    filtered_forces: np.ndarray | None = None
    stats: dict = field(default_factory=dict)

    # the on-bridge extrema are kept per axle by the solver: no (nt, n_axles) masks needed
    @property
    def min_contact_force_ratio(self) -> float:
        """Smallest ``F_k/P_k`` over all axles while on the bridge (never below 0)."""
        return float(np.nanmin(self.axle_contact["min_force_ratio"]))

    @property
    def max_contact_force_ratio(self) -> float:
        """Largest ``F_k/P_k`` over all axles while on the bridge."""
        return float(np.nanmax(self.axle_contact["max_force_ratio"]))

    @property
    def min_contact_force_axle(self) -> int:
        """Axle number (from 1) of the smallest ``F/P`` on the bridge."""
        r = self.axle_contact["min_force_ratio"]
        return int(np.argmin(np.where(np.isnan(r), np.inf, r))) + 1


# ---------------------------------------------------------------------------


def _butter(dt: float, cutoff_hz: float):
    from scipy.signal import butter

    key = (float(dt), float(cutoff_hz))
    sos = _SOS_CACHE.get(key)
    if sos is None:
        sos = butter(4, cutoff_hz, btype="low", fs=1.0 / dt, output="sos")
        if len(_SOS_CACHE) > 64:
            _SOS_CACHE.clear()
        _SOS_CACHE[key] = sos
    return sos


_SOS_CACHE: dict = {}


def lowpass(forces: np.ndarray, dt: float, cutoff_hz: float) -> np.ndarray:
    """Zero-phase 4th-order Butterworth low-pass of each column of ``forces`` (sampled every ``dt`` [s]).

    Returns the input unchanged when ``cutoff_hz`` is at or above the Nyquist frequency.
    """
    from scipy.signal import sosfiltfilt

    if cutoff_hz >= 0.5 / dt or forces.shape[0] < 30:
        return forces.copy()
    return sosfiltfilt(_butter(dt, cutoff_hz), forces, axis=0)


def flights(time, delta, t_on, t_off):
    """Intervals [s] with delta <= 0 (no contact) inside [t_on, t_off], crossings interpolated linearly."""
    out = []
    contact = delta > 0.0
    if contact.all():
        return out
    n = time.size
    i = 0
    while i < n:
        if contact[i]:
            i += 1
            continue
        j = i
        while j < n and not contact[j]:
            j += 1
        if i == 0:
            s = time[0]
        else:
            d1, d2 = delta[i - 1], delta[i]
            s = time[i - 1] + (time[i] - time[i - 1]) * d1 / (d1 - d2)
        if j >= n:
            e = time[-1]
        else:
            d1, d2 = delta[j - 1], delta[j]
            e = time[j - 1] + (time[j] - time[j - 1]) * d1 / (d1 - d2)
        s, e = max(s, t_on), min(e, t_off)
        if e > s:
            out.append((s, e))
        i = j
    return out


FILTER_MARGIN_PERIODS = 6.0
"""Filter window margin (cut-off periods) kept on both sides of each axle's time on the bridge."""


def postprocess(bridge, vehicle, speed, options, raw, full_filter=True):
    """Per-axle contact statistics on the bridge; filtered forces.

    With ``full_filter=False`` only each axle's time on the bridge (plus a
    margin of :data:`FILTER_MARGIN_PERIODS` cut-off periods) is filtered, and
    the returned filtered array is None (sweeps).
    """
    delta = raw["delta"]
    forces = raw["forces"]
    time = raw["time"]
    dt = raw["dt"]
    loads = vehicle.loads
    fc = filter_hz_of(options)
    nt, na = forces.shape
    i_on = np.ceil(vehicle.positions / speed / dt - 1e-9).astype(int)
    i_off = np.floor((vehicle.positions + bridge.length) / speed / dt + 1e-9).astype(int)
    i_off = np.minimum(i_off, nt - 1)
    filt = lowpass(forces, dt, fc) if full_filter else None
    margin = int(math.ceil(FILTER_MARGIN_PERIODS / (fc * dt)))
    if filt is None:
        # one filter call on every axle's window (same length for all axles): rows w0_k + j
        on = np.maximum(i_off - i_on, -1)
        width = int(on.max()) + 1 + 2 * margin if na else 0
        w0 = np.clip(i_on - margin, 0, max(nt - width, 0))
        rows = np.minimum(w0[None, :] + np.arange(width)[:, None], nt - 1)
        windows = lowpass(forces[rows, np.arange(na)[None, :]], dt, fc)
    min_force = np.full(na, np.nan)
    max_force = np.full(na, np.nan)
    min_ratio_f = np.full(na, np.nan)
    lo_time = np.full(na, np.nan)
    lo_pos = np.full(na, np.nan)
    lo_dur = np.zeros(na)
    lo_tot = np.zeros(na)
    for k in range(na):
        a, b = i_on[k], i_off[k]
        if b < a:
            continue
        min_force[k] = forces[a : b + 1, k].min()
        max_force[k] = forces[a : b + 1, k].max()
        if filt is not None:
            fk = filt[a : b + 1, k]
        else:
            fk = windows[a - w0[k] : b + 1 - w0[k], k]
        min_ratio_f[k] = fk.min() / loads[k]
        if min_force[k] > 0.0:
            continue
        t_on = vehicle.positions[k] / speed
        t_off = (vehicle.positions[k] + bridge.length) / speed
        fl = flights(time, delta[:, k], t_on, t_off)
        if fl:
            lo_time[k] = fl[0][0]
            lo_pos[k] = speed * fl[0][0] - vehicle.positions[k]
            lens = [e - s for s, e in fl]
            lo_dur[k] = max(lens)
            lo_tot[k] = sum(lens)
    min_ratio = min_force / loads
    axle = {
        "min_force": min_force,
        "min_force_ratio": min_ratio,
        "max_force_ratio": max_force / loads,
        "min_force_ratio_filtered": min_ratio_f,
        "unloading_ratio": 1.0 - min_ratio,
        "unloading_ratio_filtered": 1.0 - min_ratio_f,
        "lift_off_time": lo_time,
        "lift_off_position": lo_pos,
        "lift_off_duration": lo_dur,
        "lift_off_total": lo_tot,
    }
    mf = float(np.nanmin(min_ratio_f)) if np.any(np.isfinite(min_ratio_f)) else 1.0
    extra = {
        "min_contact_force_ratio_filtered": mf,
        "lift_off_duration": float(lo_dur.max()) if na else 0.0,
    }
    return filt, axle, extra


def make_result(bridge, vehicle, speed, options, raw, filt, axle, extra):
    """The :class:`UnilateralResult`: histories at the first output point, maxima over all of them."""
    from .shapes import output_positions

    disp, acc = raw["disp"], raw["acc"]
    extra = dict(extra)
    positions = output_positions(options)
    if raw.get("twist") is not None:
        extra["max_twist"] = float(np.max(raw["twist"]))
    if raw.get("max_carbody_acceleration") is not None:
        extra["max_carbody_acceleration"] = raw["max_carbody_acceleration"]
    if positions.size > 1:
        ad, aa = np.abs(disp).max(axis=0), np.abs(acc).max(axis=0)
        extra.update({"max_displacement": float(ad.max()), "max_acceleration": float(aa.max()),
                      "max_displacement_position": float(positions[int(np.argmax(ad))]),
                      "max_acceleration_position": float(positions[int(np.argmax(aa))])})
    return UnilateralResult(
        train=vehicle.name,
        model=vehicle.model,
        speed=float(speed),
        position_m=float(positions[0]) * bridge.length,
        time=raw["time"],
        displacement=disp[:, 0],
        acceleration=acc[:, 0],
        axle_loads=vehicle.loads,
        axle_positions=vehicle.positions,
        span=bridge.length,
        contact_forces=raw["forces"],
        extra=extra,
        axle_contact=axle,
        compression=raw["delta"],
        filtered_forces=filt,
        stats=raw["stats"],
    )
