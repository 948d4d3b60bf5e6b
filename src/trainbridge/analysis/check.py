"""Eurocode dynamic check of a railway deck (EN 1991-2:2003, EN 1990:2002/A1:2005 Annex A2).

:func:`check` runs the HSLM-A envelope over the speed range of the standard and compares
the results with the limits. The formulas, each with its clause, are in
:mod:`trainbridge.codes.en1991_2` and :mod:`trainbridge.codes.en1990_a2`; the static
deflections (static crawl of each train, LM71) in :mod:`trainbridge.solvers.static`; the
result in :mod:`trainbridge.analysis.check_result`.

The steps:

* damping: the given one, or the lower limit of EN 1991-2 Table 6.6 + ``Delta zeta``
  (6.4.6.3.1(3), Eq. (6.13));
* modes: every mode with frequency up to max(30 Hz, 1.5 n0, n3) -- EN 1990 A2.4.4.2.1(4)P;
* speeds: 40 m/s to the maximum design speed 1.2 x the maximum line speed -- EN 1991-2
  6.4.6.2(1) and (3);
* ``deck_acceleration``: the largest deck acceleration against 3.5 m/s^2 (ballasted track)
  or 5 m/s^2 (direct fastening) -- EN 1990 A2.4.4.2.1(4)P;
* ``dynamic_factor``: ``1 + phi'_dyn``, ``phi'_dyn = max |y_dyn / y_stat| - 1``, against
  ``Phi_2`` or ``Phi_3`` with determinant length ``L_phi = L`` for a simply supported main
  girder (Table 6.2, case 5.1) -- EN 1991-2 6.4.6.5(3), 6.4.5.2;
* ``frequency_lower_limit``, ``frequency_upper_limit``: EN 1991-2 6.4.4, Fig. 6.10;
* ``lm71_deflection``: LM71 x Phi deflection against L/600 -- EN 1990 A2.4.4.2.3(1);
  the end rotations under LM71 x Phi are computed and reported without a verdict (the
  limits of EN 1991-2 6.5.4.5.2 could not be cited);
* passenger comfort (optional): car-body acceleration of the Eurostar DIM and the simplified
  L/delta criterion -- EN 1990 A2.4.4.3;
* informative: Annex C ``1 + phi`` of real trains, and the Eq. (6.14) comparison of
  ``(1 + phi'_dyn + phi''/2) HSLM`` with ``Phi x LM71`` (6.4.6.5(3), 6.3.2, alpha = 1).

What each formula was checked against is in :data:`VERIFICATION` (repeated in the report):
none could be checked against the printed standard.

Conventions: SI units (m, kg, s, N, Hz); damping as a ratio of critical; speeds in m/s
except the ``*_kmh`` fields; deflections positive downward; ``x`` from the entry support.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..codes import deformation, en1991_2
from ..codes.comfort import ARRANGEMENT_FACTORS, comfort_level, deflection_ratio_limit
from ..codes.comfort import acceleration_limit as comfort_limit
from ..codes.en1990_a2 import acceleration_limit, frequency_cutoff, modes_required, track_form
from ..codes.en1991_2 import (
    additional_damping,
    check_speeds,
    damping_lower_limit,
    deck_type,
    design_damping,
    determinant_length,
    frequency_limit_curves,
    frequency_limits,
    maintenance_level,
    max_design_speed,
    needs_hslm_b,
    phi2,
    phi3,
    phi_double_prime,
    phi_static,
    real_train_factor,
)
from ..errors import InputError, check_finite, check_positive
from ..models import get_model
from ..solvers.static import lm71_max_deflection
from ..units import kmh_to_ms, ms_to_kmh
from .check_result import Check, CheckResult
from .check_twist import has_torsion, twist_verification

HSLM_A_NAMES = tuple(f"hslm-a{i}" for i in range(1, 11))
"""The ten HSLM-A trains of EN 1991-2 6.4.6.1.1 and Annex E."""

_STATED = {
    "damping_table_6_6": (
        "EN 1991-2 Table 6.6 lower limits of damping: the expressions as commonly published (the "
        "same three appear in an independent public implementation); not compared with the "
        "printed table"
    ),
    "additional_damping_eq_6_13": (
        "EN 1991-2 6.4.6.3.1(3) Eq. (6.13) as commonly published, to be confirmed; not compared "
        "with the printed standard; clipped at 0 (the expression turns negative just below 30 m)"
    ),
    "dynamic_factors_phi2_phi3": (
        "EN 1991-2 6.4.5.2 Eqs. (6.4), (6.5) as commonly published; not compared with the "
        "printed standard"
    ),
    "annex_c_real_trains": (
        "EN 1991-2 Annex C: a worked example (L_phi 20 m, n0 5 Hz, 300 km/h: phi' 0.6792, "
        "phi'' 0.0562) is reproduced in the tests; 1 + phi = 1 + phi' + phi'' (or + 0.5 phi'') "
        "matches the text of the predecessor ENV 1991-3; not compared with the printed Annex C"
    ),
    "frequency_limits_fig_6_10": (
        "EN 1991-2 6.4.4, Fig. 6.10, Eqs. (6.1)-(6.3) as commonly published, to be confirmed; not "
        "compared with the printed standard (the two lower curves meet at 20 m to 0.3 %)"
    ),
    "acceleration_limits": (
        "EN 1990 A2.4.4.2.1(4)P: 3.5 m/s^2 ballasted, 5 m/s^2 direct fastening, the recommended "
        "values as commonly quoted; not compared with the printed standard"
    ),
    "modes_and_speeds": (
        "frequencies up to max(30 Hz, 1.5 n0, n3) (EN 1990 A2.4.4.2.1(4)P) and speeds to 1.2 x "
        "the line speed (EN 1991-2 6.4.6.2(1)) as commonly quoted; the 40 m/s start of the speed "
        "range (6.4.6.2(3)) from memory of the standard; none compared with the printed text"
    ),
    "lm71_eq_6_14": (
        "LM71 (EN 1991-2 6.3.2, Fig. 6.1: four 250 kN loads 1.6 m apart, 80 kN/m outside the "
        "central 6.4 m) and Eq. (6.14) from memory of the standard; Eq. (6.14) informative only"
    ),
    "determinant_length_table_6_2": (
        "EN 1991-2 Table 6.2 case 5.1 (L_phi = L) and case 5.2 (n continuous spans: k L_m, k = "
        "1.2, 1.3, 1.4, 1.5 for n = 2, 3, 4, >= 5, not less than the largest span) from memory "
        "of the standard and its commentaries; not compared with the printed table"
    ),
    "hslm_b_table_6_4": (
        "EN 1991-2 6.4.6.1.1 and Table 6.4: HSLM-B for simply supported spans below 7 m, HSLM-A "
        "otherwise, as commonly quoted; N and d of HSLM-B are read off the standard's figure by "
        "the user (no public tabulation of that figure was found)"
    ),
}
"""The rules of the check in engineering words: what each value rests on."""

_VERIFICATION_ORDER = (
    "damping_table_6_6",
    "additional_damping_eq_6_13",
    "dynamic_factors_phi2_phi3",
    "annex_c_real_trains",
    "frequency_limits_fig_6_10",
    "acceleration_limits",
    "modes_and_speeds",
    "lm71_eq_6_14",
    "determinant_length_table_6_2",
    "hslm_b_table_6_4",
)
VERIFICATION = {k: _STATED[k] for k in _VERIFICATION_ORDER}
VERIFICATION.update({
    "deflection_l_600": (
        "EN 1990 A2.4.4.2.3(1) L/600 under LM71 x Phi (alpha = 1), as commonly quoted; not "
        "checked against the printed standard; the LM71 deflection itself is tested against "
        "5 q L^4 / 384 EI plus the point loads' closed form"
    ),
    "comfort_a2_4_4_3": (
        "EN 1990 A2.4.4.3.1 Table A2.9 (b_v 1.0 / 1.3 / 2.0 m/s^2) and the A2.4.4.3.2 factors "
        "(0.7, 0.9, / b_v) as commonly quoted; not checked against the printed standard; the "
        "L/delta of Fig. A2.3 is the value the user read off the figure"
    ),
    "sleeper_distribution": (
        "EN 1991-2 6.3.6.1, Fig. 6.4: a text of the clause (numbered 6.3.5 there) says a wheel "
        "load may be distributed over three rail support points and that this applies to LM71 "
        "and SW; the shares P/4, P/2, P/4 are those of the figure as commonly quoted; using it "
        "for the dynamic trains is the designer's choice, applied only when the case asks for it"
    ),
    "deck_twist": (
        "EN 1990 A2.4.4.2.2(2)P: the recommended twist limits 4.5 / 3.0 / 1.5 mm over 3 m by line "
        "speed as commonly quoted (a National Annex may give others); not compared with the "
        "printed standard"
    ),
    "end_rotations": (
        "EN 1991-2 6.5.4.5.2 (rotation and vertical displacement of deck ends, referred to from "
        "EN 1990 A2.4.4.2.3): the limit values could not be read in any source available, so no "
        "verdict is given; the LM71 x Phi (alpha = 1) rotation is computed from the structure's "
        "influence line and tested against q L^3 / 24 EI and the point loads' closed form"
    ),
    "comfort_screening": (
        "car-body acceleration: every speed first with the modes below the vehicle's highest "
        "natural frequency; the speeds within 5 % of that maximum again with every mode; the "
        "value reported is a passage with every mode (all speeds again if the two differ by "
        "more than 2.5 % there)"
    ),
})
"""What each formula of the check was checked against (shown in the report)."""

LIMIT_BASIS = {
    "deck_acceleration": "acceleration_limits",
    "dynamic_factor": "dynamic_factors_phi2_phi3",
    "frequency_lower_limit": "frequency_limits_fig_6_10",
    "frequency_upper_limit": "frequency_limits_fig_6_10",
    "lm71_deflection": "deflection_l_600",
    "deck_twist": "deck_twist",
    "comfort_carbody_acceleration": "comfort_a2_4_4_3",
    "comfort_deflection": "comfort_a2_4_4_3",
}
"""Check name -> the entry of :data:`VERIFICATION` its limit rests on (the report's column)."""


def _model_capabilities(model: str) -> tuple[bool, bool]:
    """``(interaction, histories)`` of a sweep model: whether it models vehicle-bridge
    interaction (then no Delta zeta) and whether it gives time histories (the figure of the
    governing passage)."""
    spec = get_model(model, "model")
    return spec.train_kind != "axles", spec.histories


def check(
    case=None,
    *,
    bridge=None,
    line_speed: float | None = None,
    deck: str | None = None,
    track: str | None = None,
    options=None,
    damping: float | None = None,
    maintenance: str = "careful",
    speed_step_kmh: float = 1.0,
    trains=HSLM_A_NAMES,
    model: str = "moving-loads",
    history: bool = True,
    progress: bool = False,
    real_trains=(),
    positions=None,
    hslm_b=None,
    load_distribution: str = "point",
    sleeper_spacing: float | None = None,
    comfort: bool = False,
    comfort_level: str = "very good",
    comfort_deflection_ratio: float | None = None,
    comfort_speed_step_kmh: float = 5.0,
    max_work: float | None = None,
    max_memory: float | None = None,
) -> CheckResult:
    """Eurocode dynamic check of a deck (any structure) under the HSLM envelope and real trains.

    Either ``case`` (a :class:`trainbridge.io.case.Case` with a ``[check]`` table) or
    ``bridge`` + ``line_speed`` [m/s] + ``deck`` + ``track``.

    Parameters
    ----------
    bridge : Bridge, ContinuousBeam or ModalBridge
        The deck; its ``damping`` is used only when ``damping`` is given or the case gave one.
        Its modes are raised until every frequency up to max(30 Hz, 1.5 n0, n3) is included
        (EN 1990 A2.4.4.2.1(4)P).
    line_speed : float
        Maximum line speed at the site [m/s].
    deck : str
        One of :data:`~trainbridge.codes.en1991_2.DECKS` (Table 6.6).
    track : str
        One of :data:`~trainbridge.codes.en1990_a2.TRACKS` (acceleration limit).
    damping : float or sequence, optional
        Damping ratio to use (one per mode allowed; then ``CheckResult.damping`` is the
        first mode's); ``None`` -> Table 6.6 lower limit + Delta zeta (without Delta zeta
        for the interaction models "sim" and "dim", whose effect it approximates). For a
        deck of several spans the span of Table 6.6 is the one giving the lowest damping.
    maintenance : {"careful", "standard"}
        Selects Phi_2 / phi''/2 or Phi_3 / phi'' (EN 1991-2 6.4.5.2(3)).
    speed_step_kmh : float
        Speed increment [km/h] of the sweep from 40 m/s to 1.2 x line speed.
    trains : sequence of str
        Universal trains (default the ten HSLM-A, EN 1991-2 6.4.6.1.1); replaced by HSLM-B
        for a simply supported span below 7 m (Table 6.4).
    model : str
        Sweep model (default travelling loads, as EN 1991-2 6.4.6.3.1(3) assumes for Delta zeta).
    history : bool
        Keep the time history of the governing passage (one more passage) for the figures
        and the report; ``False`` skips it.
    real_trains : sequence of str
        Real trains of the library run over the same speeds beside the universal trains.
    positions : sequence of float, optional
        Where the response is read, as fractions of the bridge length; default the
        ``options.position`` for one simply supported span, else the midpoint and the
        quarter points of every span.
    hslm_b : (int, float), optional
        ``(N, d)`` of HSLM-B read off EN 1991-2's figure for the span; required when
        HSLM-B applies.
    load_distribution : {"point", "sleepers"}
        ``"sleepers"``: each axle load spread over three sleepers (EN 1991-2 6.3.6.1).
    sleeper_spacing : float, optional
        Sleeper spacing [m] (default 0.6).
    comfort : bool
        Passenger comfort (EN 1990 A2.4.4.3) from DIM passages of the Eurostar up to the
        line speed (speeds screened with the lowest modes, the governing ones recomputed with
        every mode: :func:`comfort_carbody`).
    comfort_level : str
        Required comfort level ("very good", "good", "acceptable").
    comfort_deflection_ratio : float, optional
        ``L/delta`` read off EN 1990 Fig. A2.3 for the span and line speed: the simplified
        criterion against the LM71 x Phi deflection.
    comfort_speed_step_kmh : float
        Speed increment [km/h] of the DIM passages of the comfort check.

    max_work, max_memory : float, optional
        Limits of the estimated cost of the whole check, refused before it runs
        (:func:`~trainbridge.analysis.check_cost.check_cost`, docs/limits.md).

    Returns
    -------
    CheckResult
    """
    job = plan_check(
        case, bridge=bridge, line_speed=line_speed, deck=deck, track=track, options=options,
        damping=damping, maintenance=maintenance, speed_step_kmh=speed_step_kmh, trains=trains,
        model=model, history=history, real_trains=real_trains, positions=positions, hslm_b=hslm_b,
        load_distribution=load_distribution, sleeper_spacing=sleeper_spacing, comfort=comfort,
        comfort_level=comfort_level, comfort_deflection_ratio=comfort_deflection_ratio,
        comfort_speed_step_kmh=comfort_speed_step_kmh)
    from .check_cost import check_within_limits

    check_within_limits(job, max_work=max_work, max_memory=max_memory)  # before the long work
    if job.n_speeds > job.speeds.size:  # planned on a sample: the speeds now
        job = dataclasses.replace(job, speeds=check_speeds(job.line_speed, job.speed_step_kmh))

    # the planned job, by the names the rest of the check uses
    (bridge, line_speed, deck, track, options, maintenance, model, comfort, comfort_level,
     comfort_deflection_ratio, comfort_speed_step_kmh, speed_step_kmh, ignored, spans, simply,
     l_phi, length, xs, names, real_names, use_b, hslm_b, train_objs, distributed, histories,
     n0, n3, n_modes, modes_source, zeta, source, b, speeds) = (
        job.bridge, job.line_speed, job.deck, job.track, job.options, job.maintenance,
        job.model, job.comfort, job.comfort_level, job.comfort_deflection_ratio,
        job.comfort_speed_step_kmh, job.speed_step_kmh, job.ignored, job.spans, job.simply,
        job.l_phi, job.length, job.xs, job.names, job.real_names, job.use_b, job.hslm_b,
        job.train_objs, job.distributed, job.histories, job.n0, job.n3, job.n_modes,
        job.modes_source, job.zeta, job.source, job.b, job.speeds)
    rows = envelope_rows(b, train_objs, speeds, model, options, xs, progress)
    if not rows:
        raise InputError("check", "the sweep returned no results")
    gov = max(rows, key=lambda r: r["max_acceleration"])
    ratios = [r["dynamic_ratio"] for r in rows if r["dynamic_ratio"] is not None]
    phi_dyn = max(max(ratios) - 1.0, 0.0) if ratios else 0.0
    gov_disp = max(rows, key=lambda r: r["dynamic_ratio"] or 0.0)

    a_lim = acceleration_limit(track)
    phi_s = phi_static(l_phi, maintenance)
    phi_name = "Phi_2" if maintenance == "careful" else "Phi_3"
    vmax = max_design_speed(line_speed)
    where = f" at x = {gov['position_m']:.4g} m" if len(xs) > 1 else ""
    checks = [
        Check(
            "deck_acceleration",
            gov["max_acceleration"],
            a_lim,
            gov["max_acceleration"] <= a_lim,
            f"EN 1990 A2.4.4.2.1(4)P ({track} track), frequencies up to max(30 Hz, 1.5 n0, n3)",
            note=f"{gov['train']} at {gov['speed_kmh']:.6g} km/h{where}",
        ),
        Check(
            "dynamic_factor",
            1.0 + phi_dyn,
            phi_s,
            1.0 + phi_dyn <= phi_s,
            f"EN 1991-2 6.4.6.5(3): 1 + phi'_dyn against {phi_name} of 6.4.5.2 Eq. "
            + ("(6.4)" if maintenance == "careful" else "(6.5)"),
            note=(
                "fail means the dynamic analysis, not Phi x LM71, governs the design load "
                f"effects (largest ratio: {gov_disp['train']} at {gov_disp['speed_kmh']:.6g} km/h)"
            ),
        ),
    ]
    not_applicable = []
    limits = frequency_limits(spans[0]) if simply else None
    if limits is not None:
        lo, hi = limits
        checks.append(
            Check("frequency_lower_limit", n0, lo, n0 >= lo, "EN 1991-2 6.4.4, Fig. 6.10 lower limit Eq. (6.2)/(6.3)",
                  note="below it the dynamic factor Phi does not cover the dynamic effects (6.4.4)")
        )
        checks.append(
            Check("frequency_upper_limit", n0, hi, n0 <= hi, "EN 1991-2 6.4.4, Fig. 6.10 upper limit Eq. (6.1)",
                  note="above it track irregularities govern and a dynamic analysis is required (6.4.4)")
        )
    elif not simply:
        not_applicable.append(
            ("frequency limits", "EN 1991-2 6.4.4, Fig. 6.10",
             "the limits of Fig. 6.10 hold for simply supported spans only; not applicable to this structure")
        )

    # deformation: vertical deflection under LM71 x Phi, EN 1990 A2.4.4.2.3
    lm71 = lm71_deflections(b, xs)
    span_of = span_index(b, xs)
    ratios_600 = [(lm71[i] * phi_s) / deformation.deflection_limit(spans[span_of[i]]) for i in range(len(xs))]
    k600 = int(np.argmax(ratios_600))
    d_val, d_lim = lm71[k600] * phi_s, deformation.deflection_limit(spans[span_of[k600]])
    checks.append(
        Check("lm71_deflection", d_val, d_lim, d_val <= d_lim,
              f"EN 1990 A2.4.4.2.3(1): LM71 x {phi_name} (alpha = 1) deflection at most L/600",
              note=f"at x = {xs[k600]:.4g} m in a span of {spans[span_of[k600]]:g} m")
    )
    rotations = lm71_end_rotations(b, phi_s)
    theta = max(rotations.values())
    not_applicable.append(
        ("end rotations", "EN 1991-2 6.5.4.5.2 / EN 1990 A2.4.4.2.3",
         f"computed, no verdict: largest LM71 x {phi_name} (alpha = 1) end rotation {theta:.4g} rad "
         f"({', '.join(f'{k} {v:.4g}' for k, v in rotations.items())}); the standard's limits for "
         "deck-end rotations and displacements could not be read from its text in any available source")
    )
    twist, twist_info = twist_verification(b, rows, train_objs, line_speed, phi_s, phi_name)
    if twist is not None:
        checks.append(twist)
    else:
        not_applicable.append(
            ("deck twist", "EN 1990 A2.4.4.2.2", "not checked: the structure has no torsion modes")
        )

    comfort_info = None
    if comfort or comfort_deflection_ratio is not None:
        comfort_checks, comfort_info = comfort_verification(
            b, spans, line_speed, options, comfort, comfort_level, comfort_deflection_ratio,
            comfort_speed_step_kmh, max(lm71) * phi_s, progress,
        )
        checks += comfort_checks

    # informative: Annex C and the Eq. (6.14) comparison of load effects with LM71
    w = 0.5 if maintenance == "careful" else 1.0
    phi_pp = phi_double_prime(vmax, l_phi, n0)
    y_hslm = max(r["y_stat"] for r in rows if r["train"] in names) if names else 0.0
    y_lm71 = lm71[0] if len(xs) == 1 else max(lm71)
    info = {
        "span": spans[0] if len(spans) == 1 else max(spans),
        "first_frequency": n0,
        "mass_per_length": getattr(b, "mass_per_length", None),
        "position": xs[0],
        "line_speed_kmh": ms_to_kmh(line_speed),
        "deck": deck,
        "track": track,
        "maintenance": maintenance,
        "damping_source": source,
        "frequency_cutoff": frequency_cutoff(n0, n3),
        "modes_source": modes_source,
        "modes_case": int(bridge.modes),
        "modes_required": int(job.required),
        "frequencies": [float(f) for f in b.frequencies],
        "speed_range_kmh": [float(ms_to_kmh(speeds[0])), float(ms_to_kmh(speeds[-1]))],
        "speed_step_kmh": float(speed_step_kmh),
        "n_passages": len(rows) * envelope_sweeps(b, model, xs),
        "model": model,
        "phi2": phi2(l_phi),
        "phi3": phi3(l_phi),
        "phi_double_prime": phi_pp,
        "frequency_limits": limits,
        "governing_displacement_train": gov_disp["train"],
        "governing_displacement_speed_kmh": gov_disp["speed_kmh"],
        "y_stat_hslm_max": y_hslm,
        "y_stat_lm71": y_lm71,
        "eq_6_14_dynamic": (1.0 + phi_dyn + w * phi_pp) * y_hslm,
        "eq_6_14_static": phi_s * y_lm71,
        "real_train_factor_at_vmax": real_train_factor(vmax, l_phi, n0, maintenance),
        "verification": dict(VERIFICATION),
        "ignored_tables": ignored,
        # beyond one simply supported span
        "structure": type(bridge).__name__,
        "spans": [float(x) for x in spans],
        "length": length,
        "simply_supported": simply,
        "l_phi": l_phi,
        "l_phi_source": ("EN 1991-2 Table 6.2 case 5.1 (L_phi = L)" if len(spans) == 1 else
                         f"EN 1991-2 Table 6.2 case 5.2 ({len(spans)} continuous spans: k L_m, not less than max L_i)"),
        "positions": [float(x) for x in xs],
        "governing_position": float(gov["position_m"]),
        "universal_trains": "HSLM-B (EN 1991-2 6.4.6.1.1, Table 6.4: simply supported span below 7 m)"
        if use_b else "HSLM-A (EN 1991-2 6.4.6.1.1, Table 6.4)",
        "hslm_b": list(hslm_b) if use_b else None,
        "real_trains": real_names,
        "real_trains_note": (
            "real trains run over the same speeds as the universal trains, up to 1.2 x the line "
            "speed (EN 1991-2 6.4.6.2(1)): at least the range the standard asks for"
            if real_names else ""
        ),
        "load_distribution": (
            "axle loads distributed over three sleepers (P/4, P/2, P/4, EN 1991-2 6.3.6.1), "
            "as asked in [track] load_distribution"
            if distributed else "point loads (no distribution by rails and sleepers)"
        ),
        "lm71_deflection_by_position": [float(v) for v in lm71],
        "lm71_end_rotations": {k: float(v) for k, v in rotations.items()},
        "not_applicable": not_applicable,
        "limit_basis": {c.name: LIMIT_BASIS[c.name] for c in checks if c.name in LIMIT_BASIS},
        "comfort": comfort_info,
        "twist": twist_info,
    }
    if getattr(options, "forces", False):  # [output] forces: phi'dyn of the moments, 6.4.6.5(3)
        from .load_effects import check_load_effects

        info["load_effects"] = check_load_effects(b, train_objs, speeds, model, options, phi_s, w * phi_pp)
    governing = None
    if histories:
        from .passage import passage

        gt = next(t for t in train_objs if t.name == gov["train"])
        opt = _at(options, gov["position_m"], length)
        governing = passage(b, gt, kmh_to_ms(float(gov["speed_kmh"])), model, opt)
    return CheckResult(
        damping=zeta if np.ndim(zeta) == 0 else float(zeta[0]),
        damping_source=source,
        modes=n_modes,
        modes_source=modes_source,
        max_speed_kmh=round(float(ms_to_kmh(vmax)), 9),
        max_acceleration=float(gov["max_acceleration"]),
        acceleration_limit=a_lim,
        governing_train=gov["train"],
        governing_speed_kmh=float(gov["speed_kmh"]),
        phi_dyn=float(phi_dyn),
        checks=checks,
        rows=rows,
        info=info,
        bridge=b,
        options=_at(options, gov["position_m"], length),
        history=governing,
        frequency_curves=frequency_limit_curves(),
        trains=[t.name for t in train_objs],
    )


def plan_check(
    case=None,
    *,
    bridge=None,
    line_speed: float | None = None,
    deck: str | None = None,
    track: str | None = None,
    options=None,
    damping: float | None = None,
    maintenance: str = "careful",
    speed_step_kmh: float = 1.0,
    trains=HSLM_A_NAMES,
    model: str = "moving-loads",
    history: bool = True,
    real_trains=(),
    positions=None,
    hslm_b=None,
    load_distribution: str = "point",
    sleeper_spacing: float | None = None,
    comfort: bool = False,
    comfort_level: str = "very good",
    comfort_deflection_ratio: float | None = None,
    comfort_speed_step_kmh: float = 5.0,
) -> CheckJob:
    """The job of :func:`check` before anything long runs: every input validated, the trains
    (HSLM-A or HSLM-B, the real trains, sleepers), the structure with the check's modes and
    damping, the speeds and the reading points. The arguments are those of :func:`check`;
    :func:`~trainbridge.analysis.check_cost.check_cost` estimates the job from it."""
    from ..options import AnalysisOptions
    from ..trains.library import axle_train, expand_names

    extra = {}
    if case is not None:
        bridge, line_speed, deck, track, options, damping, extra = _from_case(case, damping)
        ignored = [t for t, present in (("[speeds]", case.speeds is not None),) if present]
        if case.train_specs and not ("hslm-b" in case.train_specs and len(case.train_specs) == 1):
            ignored.append("[train]")
        real_trains = extra.get("trains", real_trains)
        positions = extra.get("positions", positions)
        hslm_b = extra.get("hslm_b", hslm_b)
        load_distribution = extra.get("load_distribution", load_distribution)
        sleeper_spacing = extra.get("sleeper_spacing", sleeper_spacing)
        comfort = extra.get("comfort", comfort)
        comfort_level = extra.get("comfort_level", comfort_level)
        comfort_deflection_ratio = extra.get("comfort_deflection_ratio", comfort_deflection_ratio)
        position_given = extra.get("output_position_given", False)
    else:
        ignored = []
        position_given = options is not None and float(options.position) != 0.5
    if bridge is None:
        raise InputError("bridge", "no bridge given")
    line, bridge = (bridge, bridge.bending) if bridge.torsion else (None, bridge)
    if line_speed is None:
        raise InputError("check.line_speed_kmh", "missing")
    line_speed = check_positive("check.line_speed_kmh", line_speed)
    deck, track = deck_type(deck), track_form(track)
    maintenance_level(maintenance)
    if comfort or comfort_deflection_ratio is not None:
        comfort_limit(comfort_level)
    options = options if options is not None else AnalysisOptions()
    positions, positions_field = _check_fractions(positions, options)
    if positions is None and not 0.0 < options.position < 1.0:
        raise InputError("output.position", f"the check needs a point inside the span, got {options.position!r}")

    spans = structure_spans(bridge)
    simply = is_simply_supported(bridge)
    if comfort_deflection_ratio is not None:  # bad input before the long work
        deflection_ratio_limit(comfort_deflection_ratio, max(spans), _arrangement(spans), comfort_limit(comfort_level))
    l_phi = determinant_length(spans)
    length = float(bridge.length)
    xs = reading_positions(bridge, options.position, positions, positions_field, position_given)

    # the universal trains of Table 6.4 (HSLM-B below 7 m) and the real trains
    names = expand_names(list(trains))
    use_b = tuple(trains) == HSLM_A_NAMES and needs_hslm_b(spans[0], simply)
    if use_b:
        if hslm_b is None:
            raise InputError(
                "train.hslm_b_forces",
                f"the {spans[0]:g} m simply supported span needs HSLM-B (EN 1991-2 6.4.6.1.1, "
                "Table 6.4): give hslm_b_forces (N) and hslm_b_spacing (d, m) read off the "
                "standard's HSLM-B figure for this span",
            )
        names = ["hslm-b"]
    real_names = [n for n in expand_names(list(real_trains))] if real_trains else []
    train_objs = []
    for n in names + real_names:
        if n == "hslm-b":
            train_objs.append(axle_train("hslm-b", span=spans[0], forces=hslm_b[0], spacing=hslm_b[1]))
        else:
            train_objs.append(axle_train(n))
    distributed = load_distribution == "sleepers"
    if distributed:
        from ..trains.distribution import distribute

        train_objs = distribute(train_objs, model, "sleepers", sleeper_spacing)
    elif load_distribution != "point":
        raise InputError("track.load_distribution", f'must be "point" or "sleepers", got {load_distribution!r}')

    interaction, histories = _model_capabilities(model)
    histories = histories and bool(history)
    if bridge.shape_kind == "sine":
        n0, n3 = bridge.first_frequency, None  # n3 = 9 n0 for sine modes
        required = modes_required(n0)
        n_modes = max(bridge.modes, required)
        probe = bridge.replace(damping=0.0, modes=n_modes)
    else:
        probe = enough_modes(bridge)
        n_modes = probe.modes
        n0, n3 = float(probe.frequencies[0]), float(probe.frequencies[2])
        required = modes_up_to(probe.frequencies, frequency_cutoff(n0, n3))
    modes_source = modes_basis(bridge.modes, required, n_modes, frequency_cutoff(n0, n3))
    zeta_span = _damping_span(deck, spans, interaction)
    zeta, source = _damping(damping, deck, zeta_span, n0, n_modes, interaction, model)
    if len(spans) > 1 and damping is None:
        source += f"; span {zeta_span:g} m, the span of the deck giving the lowest value"
    b = probe.replace(damping=zeta)
    if line is not None:  # the deck with torsion again, seen from the loaded track
        b = _on_line_of(line, b, zeta)
    if getattr(options, "forces", False):  # phi'dyn of the moments asked for: possible, or refused now
        from .load_effects import unavailable

        why = unavailable(b, get_model(model))
        if why is not None:
            raise InputError("output.forces", f"no phi'dyn of the bending moments for this check: {why}")

    speeds, n_speeds = _planned_speeds(line_speed, speed_step_kmh)
    return CheckJob(bridge=bridge, line=line, line_speed=line_speed, deck=deck, track=track,
                    options=options, maintenance=maintenance, model=model, history=history,
                    comfort=comfort, comfort_level=comfort_level,
                    comfort_deflection_ratio=comfort_deflection_ratio,
                    comfort_speed_step_kmh=comfort_speed_step_kmh, speed_step_kmh=speed_step_kmh,
                    ignored=ignored, spans=spans, simply=simply, l_phi=l_phi, length=length, xs=xs,
                    names=names, real_names=real_names, use_b=use_b, hslm_b=hslm_b,
                    train_objs=train_objs, distributed=distributed, interaction=interaction,
                    histories=histories, n0=n0, n3=n3, n_modes=n_modes, required=required,
                    modes_source=modes_source, zeta=zeta, source=source, b=b, speeds=speeds,
                    n_speeds=n_speeds)


PLANNED_SPEEDS = 100_000
"""Most speeds :func:`plan_check` builds; beyond, a sample of them stands for all in the estimate
(the check builds them once the estimate is within the limits)."""


def _planned_speeds(line_speed: float, step_kmh: float):
    """``(speeds, n)``: the check's speeds [m/s] (:func:`~trainbridge.codes.en1991_2.check_speeds`)
    and how many there are; above :data:`PLANNED_SPEEDS` an even sample of 200 of them."""
    vmax = round(ms_to_kmh(max_design_speed(line_speed)), 9)
    step = check_positive("check.speed_step_kmh", step_kmh)
    start = ms_to_kmh(en1991_2.MIN_CHECK_SPEED)
    start = start if vmax > start else 0.5 * vmax
    n = math.floor((vmax - start) / step + 1e-9) + 2  # the design speed may be one more
    if n <= PLANNED_SPEEDS:
        v = check_speeds(line_speed, step_kmh)
        return v, int(v.size)
    return kmh_to_ms(np.linspace(start, vmax, 200)), int(n)


@dataclass(frozen=True, eq=False)
class CheckJob:
    """What :func:`check` computes, planned by :func:`plan_check` (SI units; ``speeds`` [m/s],
    ``xs`` the reading points [m]; ``b`` the structure as analysed, ``bridge`` as given, ``line``
    the deck with torsion seen from the loaded track or None)."""

    bridge: object
    line: object
    line_speed: object
    deck: object
    track: object
    options: object
    maintenance: object
    model: object
    history: object
    comfort: object
    comfort_level: object
    comfort_deflection_ratio: object
    comfort_speed_step_kmh: object
    speed_step_kmh: object
    ignored: object
    spans: object
    simply: object
    l_phi: object
    length: object
    xs: object
    names: object
    real_names: object
    use_b: object
    hslm_b: object
    train_objs: object
    distributed: object
    interaction: object
    histories: object
    n0: object
    n3: object
    n_modes: object
    required: object
    modes_source: object
    zeta: object
    source: object
    b: object
    speeds: object
    n_speeds: object


# -- structure geometry --------------------------------------------------------------
def structure_spans(structure) -> list[float]:
    """Span lengths [m] between consecutive supports, entry to exit."""
    return [float(x) for x in structure.span_lengths]


def is_simply_supported(structure) -> bool:
    """True for one span pinned at both ends (a Bridge, or a one-span pinned ContinuousBeam).

    A ``"modes"`` bridge is never taken as simply supported: its supports are not known."""
    return tuple(structure.support_kinds or ()) == ("pinned", "pinned")


def _check_fractions(positions, options):
    """``(fractions, field)``: the reading points the check was given, as fractions of the
    bridge length, and the key that gave them (``[check] positions`` or ``[output] positions``);
    ``(None, None)`` when neither was given. Both given: the check reads every point of both
    (their union, sorted), so that neither set is half used."""
    given = getattr(options, "positions", None)
    if positions is not None and given is not None:
        for values, field in ((positions, "check.positions"), (given, "output.positions")):
            if not values or any(not 0.0 < float(p) < 1.0 for p in values):
                raise InputError(field, "the check needs fractions of the bridge length inside (0, 1), "
                                        f"got {list(values)!r}")
        union = sorted({float(p) for p in positions} | {float(p) for p in given})
        return union, "check.positions"
    if positions is not None:
        return positions, "check.positions"
    if given is not None:
        return given, "output.positions"
    return None, None


def reading_positions(structure, position: float, positions=None, field: str | None = None,
                      position_given: bool = False) -> list[float]:
    """Positions [m] where the response is read (see :func:`check`).

    ``positions`` (fractions of the length, from ``field``): exactly those points. Otherwise
    ``position`` for one simply supported span; for any other deck the midpoint and quarter
    points of every span, with ``position`` added when it was given (``position_given``)."""
    L = float(structure.length)
    if positions is not None:
        field = field or "check.positions"
        xs = [float(p) * L for p in positions]
        if not xs or any(not 0.0 < p < 1.0 for p in positions):
            raise InputError(field, "the check needs fractions of the bridge length inside (0, 1), "
                                    f"got {list(positions)!r}")
        return xs
    if is_simply_supported(structure) and len(structure_spans(structure)) == 1:
        return [position * L]
    sup = np.asarray(structure.support_positions, dtype=float)
    out = []
    for a, c in zip(sup[:-1], sup[1:]):
        out += [float(a + f * (c - a)) for f in (0.25, 0.5, 0.75)]
    x = float(position) * L
    if position_given and not np.any(np.isclose(out, x, rtol=0.0, atol=1e-9 * L)):
        out = sorted(out + [x])
    return out


def modes_up_to(frequencies, cutoff: float) -> int:
    """Number of the modes of ``frequencies`` [Hz] (ascending) up to ``cutoff`` [Hz], at least 3
    (n3 enters the cut-off)."""
    return max(3, int(np.searchsorted(np.asarray(frequencies, dtype=float), cutoff, side="right")))


def modes_basis(case_modes: int, required: int, used: int, cutoff: float) -> str:
    """Which modes the check keeps and why, in one phrase (text, JSON and report)."""
    rule = f"EN 1990 A2.4.4.2.1(4)P asks for the {required} up to {cutoff:.4g} Hz"
    if used == case_modes:
        return f"the case's {used} modes ({rule})"
    return f"{used} modes: {rule}, more than the case's {case_modes}"


def span_index(structure, xs) -> list[int]:
    """Index of the span holding each position."""
    sup = np.asarray(structure.support_positions, dtype=float)
    return [int(np.clip(np.searchsorted(sup, x, side="right") - 1, 0, len(sup) - 2)) for x in xs]


MAX_CHECK_MODES = 60
"""Bound on the modes the check adds to reach the frequency cut-off."""


def enough_modes(structure):
    """The structure with every mode up to max(30 Hz, 1.5 n0, n3) (EN 1990 A2.4.4.2.1(4)P),
    rebuilt with more modes as needed (at most :data:`MAX_CHECK_MODES`)."""
    s = structure
    m = s.modes
    while True:
        f = np.asarray(s.frequencies)
        n3 = float(f[2]) if f.size >= 3 else None
        cut = frequency_cutoff(float(f[0]), n3) if n3 is not None else None
        if cut is not None and f[-1] > cut:
            # never fewer than the structure's own modes: the case asked for them
            keep = max(structure.modes, modes_up_to(f, cut))
            return s if keep == s.modes else s.replace(modes=keep, damping=0.0)
        if m >= MAX_CHECK_MODES or s.max_modes is not None:
            if cut is not None and f[-1] >= cut:
                return s
            raise InputError(
                "bridge.modes",
                f"the {s.modes} modes reach {f[-1]:.4g} Hz, the check needs every mode up to "
                f"{cut if cut else 30:.4g} Hz (EN 1990 A2.4.4.2.1(4)P): "
                + ("give more modes" if s.max_modes is None else
                   "export the modes up to the first one above it (that mode shows none is missing)"),
            )
        m = min(2 * m + 2, MAX_CHECK_MODES)
        s = structure.replace(modes=m, damping=0.0)


def _arrangement(spans) -> str:
    """Arrangement of EN 1990 A2.4.4.3.2 for the deck: one span, two or three-plus continuous spans."""
    n = len(spans)
    return "single-span" if n == 1 else ("continuous-2" if n == 2 else "continuous-3-or-more")


def _damping_span(deck, spans, interaction) -> float:
    """The span of Table 6.6 for the deck: the one giving the lowest damping."""
    f = damping_lower_limit if interaction else design_damping
    return min(spans, key=lambda L: f(deck, L))


def _at(options, x, length):
    """``options`` reading at ``x`` [m]."""
    import dataclasses

    extra = {"positions": None} if "positions" in {f.name for f in dataclasses.fields(options)} else {}
    return dataclasses.replace(options, position=float(x) / float(length), **extra)


# -- the envelope over trains, speeds and reading points ------------------------------
def envelope_rows(structure, trains, speeds, model, options, xs, progress=False) -> list[dict]:
    """One row per train and speed: the sweep row with the largest acceleration over the reading
    points ``xs`` [m], with ``position_m`` [m] of that point, ``y_stat`` [m] (static crawl of the
    same train there) and ``dynamic_ratio`` = max over the points of ``max |w| / y_stat``.
    With several points ``max_displacement`` is the largest over them and the row gains the
    points of both maxima (``max_displacement_position``, ``max_acceleration_position``,
    ``position_of_max_acceleration``: fractions of the length).

    Travelling loads on a deck without torsion: every point in one passage per train and speed
    (:func:`_rows_in_one_pass`). Otherwise one sweep per reading point; on a deck with torsion
    the twist (a few hundred rows read at every sample, the expensive part) is read in one sweep
    only: with travelling loads one more sweep over all the points at once (the twist on the
    grid of the finest of the points' sweeps), the sweeps per point on ``structure.without_twist()``;
    with the other models the sweep at the first point (a passage does not depend on where it
    is read). The rows equal those of one sweep per point with the twist in each: to 1e-12
    (tested); on shapes other than sines the twist to the solver's forcing tolerance (1e-8
    measured: the sweep over all points keeps the modes of all of them, whose grid is finer
    than that of a point that does not read some of them).
    """
    from ..solvers.static import static_max_deflection

    if _one_pass(structure, model, xs):
        return _rows_in_one_pass(structure, trains, speeds, options, xs, progress)
    L = float(structure.length)
    twist_once = has_torsion(structure) and len(xs) > 1
    separate = _twist_swept_apart(structure, model, xs)
    merged, twist = None, None
    for k, x in enumerate(xs):
        s = structure.without_twist() if twist_once and (separate or k > 0) else structure
        rows = _sweep_rows(s, trains, speeds, model, _at(options, x, L), progress)
        if twist_once and not separate and k == 0:
            twist = [r["max_twist"] for r in rows]
        y = {t.name: static_max_deflection(structure, t, x) for t in trains}
        for r in rows:
            r["position_m"] = float(x)
            r["y_stat"] = y[r["train"]]
            r["dynamic_ratio"] = r["max_displacement"] / r["y_stat"] if r["y_stat"] > 0.0 else None
            if len(xs) > 1:
                r["max_displacement_position"] = r["max_acceleration_position"] = float(x) / L
        if merged is None:
            merged = rows
            continue
        for i, r in enumerate(rows):
            m = merged[i]
            ratio = max([v for v in (m["dynamic_ratio"], r["dynamic_ratio"]) if v is not None], default=None)
            disp = max((m, r), key=lambda q: q["max_displacement"])
            disp = (disp["max_displacement"], disp["max_displacement_position"])
            if r["max_acceleration"] > m["max_acceleration"]:
                merged[i] = m = r
            m["dynamic_ratio"] = ratio
            m["max_displacement"], m["max_displacement_position"] = disp
    merged = merged or []
    if separate:
        twist = _twist_all_points(structure, trains, speeds, model, options, xs, progress)
    if twist is not None:
        merged = [dict(r, max_twist=float(tw)) for r, tw in zip(merged, twist)]
    if len(xs) > 1:
        merged = [_ordered(dict(r, position_of_max_acceleration=r["max_acceleration_position"]))
                  for r in merged]
    return merged


def _one_pass(structure, model, xs) -> bool:
    """True when :func:`envelope_rows` reads every point in one passage (travelling loads, a deck
    without torsion, several points)."""
    return len(xs) > 1 and not has_torsion(structure) and get_model(model, "model").name == "moving-loads"


def _rows_in_one_pass(structure, trains, speeds, options, xs, progress=False) -> list[dict]:
    """The rows of :func:`envelope_rows` from one passage per train and speed that reads every
    point: the deflection and acceleration rows of the points, and as a second set of outputs
    (the solver's twist rows, whose largest ``|row @ q|`` it locates like a deflection) the
    deflection rows divided by each point's static deflection of the train, whose largest value
    is ``dynamic_ratio`` itself (max over time and points of ``|w_j| / y_stat,j``). Every value is
    an exact maximum of the solver, as the sweep per point gives it."""
    import dataclasses

    from ..solvers.moving_loads import sweep_outputs, tlm_row
    from ..solvers.shapes import output_matrix
    from ..solvers.static import static_max_deflection
    from .progress import make_progress

    L = float(structure.length)
    fractions = tuple(float(x) / L for x in xs)
    R = output_matrix(structure, dataclasses.replace(options, positions=fractions))
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    bar = make_progress(progress, len(trains) * v.size, "moving-loads")
    rows = []
    try:
        for j, t in enumerate(trains):
            y = np.array([static_max_deflection(structure, t, x) for x in xs])
            loaded = y > 0.0
            ratio_rows = R[loaded] / y[loaded, None] if loaded.any() else None
            for start in range(0, v.size, 64):
                part = v[start:start + 64]
                for s, o in zip(part, sweep_outputs(structure, t, part, R, ratio_rows)):
                    ia, iw = int(o[4]), int(o[3])
                    r = tlm_row(t.name, s, o[0], o[1], max_displacement_position=fractions[iw],
                                max_acceleration_position=fractions[ia])
                    r.update(position_m=float(xs[ia]), y_stat=float(y[ia]),
                             dynamic_ratio=float(o[2]) if ratio_rows is not None else None)
                    rows.append(r)
                if bar is not None:
                    bar.set(j * v.size + min(start + 64, v.size))
    finally:
        if bar is not None:
            bar.close()
    return rows


def _twist_swept_apart(structure, model, xs) -> bool:
    """True when :func:`envelope_rows` reads the twist in a sweep of its own (travelling loads
    on a deck with torsion, several reading points)."""
    return has_torsion(structure) and len(xs) > 1 and get_model(model, "model").name == "moving-loads"


def envelope_sweeps(structure, model, xs) -> int:
    """Sweeps of the whole envelope :func:`envelope_rows` computes: one per reading point, plus
    the twist's own one where it is read apart; one in all when every point is read in one
    passage."""
    if _one_pass(structure, model, xs):
        return 1
    return len(xs) + int(_twist_swept_apart(structure, model, xs))


def _sweep_rows(structure, trains, speeds, model, options, progress) -> list[dict]:
    """The rows of one sweep of every train at every speed, as mutable dicts."""
    from .sweep import sweep

    res = sweep(structure, list(trains), speeds, model, options, progress=progress)
    return [dict(r) for r in getattr(res, "rows", res)]


def _twist_all_points(structure, trains, speeds, model, options, xs, progress) -> list[float]:
    """``max_twist`` of every passage of the envelope (train, then speed) from one sweep read at
    every point at once (``[output] positions``)."""
    import dataclasses

    L = float(structure.length)
    opts = dataclasses.replace(_at(options, xs[0], L), positions=tuple(float(x) / L for x in xs))
    return [r["max_twist"] for r in _sweep_rows(structure, trains, speeds, model, opts, progress)]


def _ordered(row: dict) -> dict:
    """``row`` with its fields in the order of the result rows (:data:`~trainbridge.rows.ROW_FIELDS`,
    then the optional fields, then the check's own)."""
    from ..rows import OPTIONAL_FIELDS, ROW_FIELDS

    order = [k for k in ROW_FIELDS + OPTIONAL_FIELDS if k in row]
    return {**{k: row[k] for k in order}, **{k: v for k, v in row.items() if k not in order}}


def lm71_deflections(structure, xs) -> list[float]:
    """LM71 (alpha = 1) static deflection [m] at each reading point."""
    return [lm71_max_deflection(structure, x) for x in xs]


END_ROTATION_STEP = 1e-4
"""Step of the finite difference of the influence line at a deck end, as a fraction of the length."""


class _EndRotationInfluence:
    """Influence line of the rotation [rad per N] of the deck at one end, for the LM71 placement of
    :func:`~trainbridge.solvers.static.lm71_max_deflection` (read at ``x = 0``).

    From the structure's static influence line: ``theta = w(eps) / eps`` at the entry and
    ``w(L - eps) / eps`` at the exit (``w = 0`` on the support, ``eps = END_ROTATION_STEP L``).
    At a pinned end the bending moment and so ``w''`` vanish, ``w(eps) = theta eps + O(eps^3)``:
    the relative error is of order ``eps^2`` (1e-8). Positive: the deck end turns towards
    the span under a downward load (magnitude of the slope)."""

    def __init__(self, structure, end: str):
        self.structure = structure
        self.length = float(structure.length)
        self.eps = END_ROTATION_STEP * self.length
        self.x = self.eps if end == "entry" else self.length - self.eps

    def influence_deflection(self, x_read, x_load):
        del x_read  # one reading: the end of the deck
        return self.structure.influence_deflection(self.x, x_load) / self.eps


def lm71_end_rotations(structure, factor: float = 1.0, samples: int = 4001) -> dict:
    """Largest rotation [rad] of the deck at its entry and exit ends under LM71 (alpha = 1) times
    ``factor`` (the dynamic factor Phi), EN 1991-2 6.3.2 placed where it is unfavourable.

    For a simply supported span under a uniform load ``q`` over the whole span this is
    ``q L^3 / (24 EI)``; the point loads add ``P a (L - a)(2L - a) / (6 L EI)`` each (``a`` from
    the end). The rotation influence line (:class:`_EndRotationInfluence`) is sampled at
    ``samples`` points; the distributed load covers the parts outside the 6.4 m central zone
    where it is positive, integrated by the trapezoidal rule with the zone's ends interpolated
    in the cumulative integral; the group is placed every 0.05 m and the best placements refined
    twice on grids 20 and 400 times finer (the total is smooth in the placement near its
    maximum). Returns ``{"entry": theta, "exit": theta}``.
    """
    from ..codes.en1991_2 import LM71_CENTRAL_HALF_WIDTH, LM71_DISTRIBUTED, LM71_POINT_LOAD, LM71_POINT_OFFSETS

    L = float(structure.length)
    xs = np.linspace(0.0, L, int(samples))
    offsets = np.array(LM71_POINT_OFFSETS)
    a = LM71_CENTRAL_HALF_WIDTH
    out = {}
    for end in ("entry", "exit"):
        inf = _EndRotationInfluence(structure, end)
        pos = np.maximum(inf.influence_deflection(0.0, xs), 0.0)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (pos[1:] + pos[:-1]) * np.diff(xs))])

        def total(c):
            points = LM71_POINT_LOAD * inf.influence_deflection(0.0, c[:, None] + offsets).sum(axis=1)
            central = np.interp(c + a, xs, cum) - np.interp(c - a, xs, cum)
            return points + LM71_DISTRIBUTED * (cum[-1] - central)

        h = 0.05
        c = np.arange(-a, L + a + h, h)
        t = total(c)
        best = float(t.max())
        top = c[np.argsort(t)[-8:]]
        for width in (h, h / 20.0):
            fine = (top[:, None] + np.linspace(-width, width, 41)[None, :]).ravel()
            tf = total(fine)
            best = max(best, float(tf.max()))
            top = fine[np.argsort(tf)[-4:]]
        out[end] = float(factor) * best
    return out


def _on_line_of(line, bending, zeta):
    """``line`` (a DeckLine) with the bending structure ``bending`` of the check; the torsion
    modes take the check's damping when it is one value."""
    import dataclasses

    from ..structures.torsion import DeckLine

    deck = dataclasses.replace(line.deck, bending=bending,
                               torsion_damping=zeta if np.ndim(zeta) == 0 else line.deck.torsion_damping)
    return DeckLine(deck, line.eccentricity)


COMFORT_SCREEN_MARGIN = 0.05
"""Speeds whose screened car-body acceleration is within this fraction of the screened maximum
are recomputed with every mode of the check (see :func:`comfort_carbody`)."""

COMFORT_SCREEN_TOLERANCE = 0.025
"""Largest relative difference between the screened and the full car-body acceleration at the
recomputed speeds; above it every speed is recomputed with every mode."""


def comfort_screen_structure(structure, vehicle_frequency: float):
    """The structure with its modes up to ``vehicle_frequency`` [Hz] (at least one), or None when
    that keeps every mode or the structure cannot be rebuilt with the same lowest modes."""
    f = np.asarray(structure.frequencies, dtype=float)
    k = max(1, int(np.searchsorted(f, vehicle_frequency, side="right")))
    if k >= f.size:
        return None
    z = np.asarray(structure.dampings, dtype=float)
    damping = float(z[0]) if np.all(z[:k] == z[0]) else tuple(float(v) for v in z[:k])
    try:
        screen = structure.replace(modes=k, damping=damping)
    except (InputError, TypeError, ValueError):
        return None
    same = np.allclose(np.asarray(screen.frequencies, dtype=float), f[:k], rtol=1e-9)
    return screen if same else None


def comfort_carbody(structure, speeds, options, progress=False, train: str = "eurostar") -> dict:
    """Largest car-body vertical acceleration b_v [m/s^2] of the DIM of ``train`` over ``speeds`` [m/s].

    Every mode of the structure counts for the value returned; to save passages the speeds are
    first screened with the modes up to the vehicle's highest natural frequency (wheels held
    fixed: 12.5 Hz for the Eurostar), which do not shorten the time step of the interaction
    model, and only the speeds within :data:`COMFORT_SCREEN_MARGIN` of the screened maximum are
    recomputed with every mode. The returned value is always one of these full passages. If at
    those speeds the screened and full values differ by more than
    :data:`COMFORT_SCREEN_TOLERANCE`, every speed is recomputed with every mode.

    Returns ``{"carbody_acceleration", "speed_kmh", "n_passages", "full_passages",
    "screen_modes", "screen_difference"}`` (``screen_modes`` None: no screening).
    """
    from ..solvers.coupled import vehicle_max_frequency
    from ..trains.resolve import resolve_train
    from .sweep import sweep

    def b_v(struct, v):
        res = sweep(struct, [vehicle], v, "dim", options, progress=progress)
        return np.array([r["max_carbody_acceleration"] for r in getattr(res, "rows", res)])

    vehicle = resolve_train(train, "dim")
    speeds = np.asarray(speeds, dtype=float)
    screen = comfort_screen_structure(structure, vehicle_max_frequency(vehicle))
    idx, diff, n = np.arange(speeds.size), None, 0
    if screen is not None:
        bs = b_v(screen, speeds)
        n += speeds.size
        idx = np.flatnonzero(bs >= (1.0 - COMFORT_SCREEN_MARGIN) * bs.max())
    bf = b_v(structure, speeds[idx])
    n += idx.size
    if screen is not None:
        diff = float(np.max(np.abs(bs[idx] / bf - 1.0)))
        if diff > COMFORT_SCREEN_TOLERANCE:
            idx = np.arange(speeds.size)
            bf = b_v(structure, speeds)
            n += speeds.size
    top = int(np.argmax(bf))
    return {"carbody_acceleration": float(bf[top]), "speed_kmh": float(ms_to_kmh(speeds[idx[top]])),
            "n_passages": n, "full_passages": int(idx.size),
            "screen_modes": None if screen is None else int(screen.modes), "screen_difference": diff}


def comfort_verification(structure, spans, line_speed, options, dim, level, figure_ratio,
                         step_kmh, lm71_phi_deflection, progress=False):
    """Passenger comfort, EN 1990 A2.4.4.3: checks and informative data.

    ``dim``: car-body acceleration of the Eurostar DIM from 40 m/s to the line speed
    (A2.4.4.3.1, :func:`comfort_carbody`); ``figure_ratio``: the simplified L/delta criterion
    (A2.4.4.3.2) against ``lm71_phi_deflection`` [m]."""
    checks, info = [], {"level_required": level}
    b_lim = comfort_limit(level)
    if dim:
        vmax_kmh = ms_to_kmh(line_speed)
        start = min(ms_to_kmh(en1991_2.MIN_CHECK_SPEED), 0.5 * vmax_kmh)
        kmh = np.append(np.arange(start, vmax_kmh, step_kmh), vmax_kmh)
        got = comfort_carbody(structure, kmh_to_ms(kmh), options, progress)
        bv = got["carbody_acceleration"]
        info.update(carbody_acceleration=bv, level=comfort_level(bv), train="eurostar",
                    speed_kmh=got["speed_kmh"], n_passages=got["n_passages"],
                    full_passages=got["full_passages"], screen_modes=got["screen_modes"],
                    screen_difference=got["screen_difference"], n_speeds=int(kmh.size))
        checks.append(Check(
            "comfort_carbody_acceleration", bv, b_lim, bv <= b_lim,
            f"EN 1990 A2.4.4.3.1, Table A2.9: car-body vertical acceleration b_v, level {level!r}",
            note=f"level {comfort_level(bv)}: eurostar (vehicle-bridge interaction model) at "
                 f"{got['speed_kmh']:.6g} km/h",
        ))
    if figure_ratio is not None:
        arrangement = _arrangement(spans)
        L = max(spans)
        ratio = deflection_ratio_limit(figure_ratio, L, arrangement, b_lim)
        lim = L / ratio
        checks.append(Check(
            "comfort_deflection", lm71_phi_deflection, lim, lm71_phi_deflection <= lim,
            f"EN 1990 A2.4.4.3.2: LM71 x Phi deflection against L/delta = {ratio:.4g} "
            f"(Fig. A2.3 value {figure_ratio:g} given, x {ARRANGEMENT_FACTORS[arrangement]:g} for "
            f"{arrangement}, / b_v {b_lim:g})",
        ))
        info.update(figure_ratio=figure_ratio, arrangement=arrangement, ratio_limit=ratio)
    return checks, info


def _damping(damping, deck, span, n0, n_modes, interaction, model):
    """Damping ratio(s) of the check and where they come from (EN 1991-2 6.4.6.3.1)."""
    if damping is None and interaction:
        # Delta zeta stands in for vehicle-bridge interaction: not added when it is modelled
        zeta = damping_lower_limit(deck, span)
        source = f"EN 1991-2 Table 6.6 ({deck}); no Delta zeta: interaction is modelled ({model})"
    elif damping is None:
        zeta = design_damping(deck, span)
        source = (
            f"EN 1991-2 Table 6.6 ({deck}) {100 * damping_lower_limit(deck, span):.4g} % "
            f"+ Delta zeta Eq. (6.13) {100 * additional_damping(span):.4g} %"
        )
    elif np.ndim(damping) == 0:
        zeta = check_finite("bridge.damping", damping)
        source = "given in [bridge] damping (Table 6.6 and Delta zeta not applied)"
    else:
        zeta = tuple(check_finite("bridge.damping", z) for z in damping)
        if len(zeta) != n_modes:
            raise InputError(
                "bridge.damping",
                f"{len(zeta)} per-mode values given, but the check needs {n_modes} modes "
                f"(frequencies up to {frequency_cutoff(n0):g} Hz, EN 1990 A2.4.4.2.1(4)P)",
            )
        source = "given per mode in [bridge] damping (Table 6.6 and Delta zeta not applied)"
    return zeta, source


def _from_case(case, damping):
    """Pull bridge, line speed [m/s], deck, track, options and damping out of a Case
    (:func:`trainbridge.io.case.load_case` with ``command="check"``)."""
    table = getattr(case, "check", None)
    if not table:
        raise InputError("check", "the case file has no [check] table (line_speed_kmh, deck, track)")
    for key in ("line_speed_kmh", "deck", "track"):
        if key not in table:
            raise InputError(f"check.{key}", "missing in [check]")
    line_speed = kmh_to_ms(check_positive("check.line_speed_kmh", table["line_speed_kmh"]))
    given = case.bridge_params.get("damping")
    if damping is None:
        damping = given
    bridge = case.bridge if case.bridge is not None else case.bridge_with_damping(0.0)
    extra = {k: table[k] for k in ("trains", "positions", "comfort", "comfort_level",
                                   "comfort_deflection_ratio") if k in table}
    raw = getattr(case, "raw", None) or {}
    extra["output_position_given"] = "position" in (raw.get("output") or {})
    tt = raw.get("train") or {}
    if "hslm_b_forces" in tt and "hslm_b_spacing" in tt:
        extra["hslm_b"] = (tt["hslm_b_forces"], float(tt["hslm_b_spacing"]))
    tr = raw.get("track") or {}
    if "load_distribution" in tr:
        extra["load_distribution"] = tr["load_distribution"]
    if "sleeper_spacing" in tr:
        extra["sleeper_spacing"] = float(tr["sleeper_spacing"])
    return bridge, line_speed, table["deck"], table["track"], case.options, damping, extra
