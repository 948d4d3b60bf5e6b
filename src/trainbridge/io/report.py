"""Self-contained HTML report of a Eurocode dynamic check (figures inline as base64 PNG).

One file, no external resources: open it anywhere, mail it, archive it. The report shows
the inputs, the verdict of every check with its clause, the governing train and speed,
the figures of :mod:`trainbridge.plotting.check`, and what each formula was (and was
not) verified against (:data:`trainbridge.analysis.check.VERIFICATION`).

It reads a :class:`~trainbridge.analysis.check_result.CheckResult` and nothing else: the
figures come as PNG bytes from :func:`trainbridge.plotting.check.check_figures_png`.
"""

from __future__ import annotations

import base64
import html
import json


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.5g}"
    if isinstance(x, (list, tuple)):
        return ", ".join(_fmt(v) for v in x)
    return html.escape(str(x))


_CSS = """
body{font-family:sans-serif;max-width:60em;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em}
td,th{border:1px solid #bbb;padding:0.25em 0.6em;text-align:left;font-size:0.92em}
th{background:#eee}.pass{color:#070;font-weight:bold}.fail{color:#b00;font-weight:bold}
.verdict{font-size:1.4em;padding:0.4em 0.8em;display:inline-block;border:2px solid}
img{max-width:100%}code{background:#f4f4f4}
"""


def render_report(result) -> str:
    """The HTML text of the report for ``result`` (a :class:`~trainbridge.analysis.check_result.CheckResult`)."""
    from ..plotting.check import check_figures_png

    info = result.info
    ok = result.passed
    out = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        "<title>trainbridge Eurocode dynamic check</title>",
        f"<style>{_CSS}</style></head><body>",
        "<h1>Eurocode dynamic check (EN 1991-2, EN 1990 A2)</h1>",
        f"<p class='verdict {'pass' if ok else 'fail'}'>{'PASS' if ok else 'FAIL'}</p>",
        "<h2>Deck and situation</h2><table>",
    ]
    rows = [
        ("span L [m]", info["span"]),
        ("mass per length [kg/m]", info["mass_per_length"]),
        ("first natural frequency n0 [Hz]", info["first_frequency"]),
        ("output point x [m]", info["position"]),
        ("deck type (Table 6.6)", info["deck"]),
        ("track", info["track"]),
        ("track maintenance", info["maintenance"]),
        ("maximum line speed [km/h]", info["line_speed_kmh"]),
        ("maximum design speed 1.2 x line speed [km/h] (EN 1991-2 6.4.6.2(1))", result.max_speed_kmh),
        ("speeds checked [km/h]",
         f"{info['speed_range_kmh'][0]:.6g} to {info['speed_range_kmh'][1]:.6g}, step {info['speed_step_kmh']:g}"),
        ("damping ratio used", result.damping),
        ("damping source", result.damping_source),
        ("frequency cut-off max(30 Hz, 1.5 n0, n3) [Hz] (EN 1990 A2.4.4.2.1(4)P)", info["frequency_cutoff"]),
        ("modes used / their frequencies [Hz]",
         f"{result.modes} ({info.get('modes_source', '')}): {_fmt(info['frequencies'])}"),
        ("model / passages computed", f"{info['model']} / {info['n_passages']}"),
    ]
    rows += [
        ("structure / spans [m]", f"{info.get('structure', '')}: {_fmt(info.get('spans', [info['span']]))}"),
        ("determinant length L_φ [m]",
         f"{info.get('l_phi', info['span']):.5g} ({info.get('l_phi_source', 'EN 1991-2 Table 6.2 case 5.1')})"),
        ("response read at x [m] (envelope over these points)", info.get("positions", [info["position"]])),
        ("universal trains", info.get("universal_trains", "HSLM-A")),
        ("real trains", ", ".join(info.get("real_trains") or []) or "none asked for"),
        ("load distribution", info.get("load_distribution", "point loads")),
    ]
    if info.get("real_trains_note"):
        rows.append(("speeds of the real trains", info["real_trains_note"]))
    if info.get("hslm_b"):
        rows.append(("HSLM-B N / d [m] (read off the standard's figure by the user)", info["hslm_b"]))
    if info.get("ignored_tables"):
        rows.append(("tables of the case not used by the check", ", ".join(info["ignored_tables"])))
    out += [f"<tr><th>{html.escape(k)}</th><td>{_fmt(v)}</td></tr>" for k, v in rows]
    out.append("</table><h2>Checks</h2><table><tr><th>check</th><th>value</th><th>limit</th><th>verdict</th>"
               "<th>clause</th><th>note</th><th>what the limit rests on</th></tr>")
    basis = info.get("limit_basis", {})
    for c in result.checks:
        cls = "pass" if c.passed else "fail"
        rests = info["verification"].get(basis.get(c.name, ""), "")
        out.append(
            f"<tr><td>{html.escape(c.name)}</td><td>{_fmt(float(c.value))}</td><td>{_fmt(float(c.limit))}</td>"
            f"<td class='{cls}'>{'pass' if c.passed else 'FAIL'}</td><td>{html.escape(c.clause)}</td>"
            f"<td>{html.escape(c.note)}</td><td>{html.escape(rests)}</td></tr>"
        )
    for name, clause, why in info.get("not_applicable", []):
        out.append(f"<tr><td>{html.escape(name)}</td><td colspan='2'></td><td>not applicable</td>"
                   f"<td>{html.escape(clause)}</td><td colspan='2'>{html.escape(why)}</td></tr>")
    if info["frequency_limits"] is None and info.get("simply_supported", True):
        out.append("<tr><td colspan='7'>Fig. 6.10 frequency limits not checked: span outside 4-100 m.</td></tr>")
    out.append("</table>")
    out.append("<h2>Governing results</h2><table>")
    gov = [
        ("max deck acceleration [m/s²]", result.max_acceleration),
        ("governing train / speed [km/h]", f"{result.governing_train} / {result.governing_speed_kmh:.6g}"),
        ("φ'dyn = max y_dyn/y_stat − 1 (EN 1991-2 6.4.6.5(3))", result.phi_dyn),
        ("largest amplification: train / speed [km/h]",
         f"{info['governing_displacement_train']} / {info['governing_displacement_speed_kmh']:.6g}"),
        ("Φ2 Eq. (6.4) / Φ3 Eq. (6.5)", f"{info['phi2']:.4f} / {info['phi3']:.4f}"),
        ("φ'' (Annex C) at the design speed", info["phi_double_prime"]),
        ("largest static HSLM deflection at x [m]", info["y_stat_hslm_max"]),
        ("static LM71 deflection at x, α = 1 [m]", info["y_stat_lm71"]),
        ("Eq. (6.14): (1 + φ'dyn + φ''/2 or φ'') × y_stat,HSLM [m]", info["eq_6_14_dynamic"]),
        ("Eq. (6.14): Φ × y_stat,LM71 [m]", info["eq_6_14_static"]),
        ("Annex C real-train factor 1 + φ at the design speed", info["real_train_factor_at_vmax"]),
    ]
    out += [f"<tr><th>{html.escape(k)}</th><td>{_fmt(v)}</td></tr>" for k, v in gov]
    out.append("</table><p>The Eq. (6.14) rows are informative: the design load effect is the larger of the two.</p>")
    tw = info.get("twist")
    if tw:
        out.append("<h2>Deck twist (EN 1990 A2.4.4.2.2)</h2><table>")
        trows = [
            ("loaded track: eccentricity from the deck axis [m]", tw["eccentricity"]),
            (f"LM71 (α = 1), static [m over 3 m], read at x = {tw['lm71_read_at_m']:.4g} m", tw["lm71"]),
            (f"LM71 × {tw['phi_name']} = {tw['phi']:.4g} × LM71 [m over 3 m]", tw["lm71_phi"]),
            (f"governing passages, exact histories [m over 3 m] ({tw['dynamic_where']})", tw["dynamic"]),
            ("limit for the line speed [m over 3 m] (A2.4.4.2.2(2)P)", tw["limit"]),
            ("governs", "LM71 × " + tw["phi_name"] if tw["governs"] == "LM71" else "the passages"),
        ]
        trows += [(f"{p['train']} at {p['speed_kmh']:.6g} km/h [m over 3 m]", p["max_twist"]) for p in tw["passages"]]
        out += [f"<tr><th>{html.escape(k)}</th><td>{_fmt(v)}</td></tr>" for k, v in trows]
        out.append(f"</table><p>{html.escape(tw['total_twist_note'])}; {html.escape(tw['double_track_note'])}; "
                   f"{html.escape(tw['sampling'])}.</p>")
    cf = info.get("comfort")
    if cf:
        out.append("<h2>Passenger comfort (EN 1990 A2.4.4.3)</h2><p>")
        if "carbody_acceleration" in cf:
            out.append(
                f"Car-body vertical acceleration b_v = {cf['carbody_acceleration']:.4g} m/s² "
                f"({cf['train']} at {cf['speed_kmh']:.6g} km/h, {cf['n_passages']} passages of the "
                f"vehicle-bridge interaction model with the car bodies modelled): level "
                f"<b>{html.escape(cf['level'])}</b>; required {html.escape(cf['level_required'])}. ")
            if cf.get("screen_modes"):
                out.append(
                    f"The {cf['n_speeds']} speeds were screened with the lowest {cf['screen_modes']} "
                    f"mode(s) and {cf['full_passages']} of them recomputed with every mode of the "
                    f"check; b_v is from those (screened and full values differ by at most "
                    f"{100 * cf['screen_difference']:.2g} % there). ")
        if "ratio_limit" in cf:
            out.append(
                f"Simplified criterion: L/δ from Fig. A2.3 given as {cf['figure_ratio']:g}, "
                f"arrangement {html.escape(cf['arrangement'])}, required L/δ ≥ {cf['ratio_limit']:.4g}. ")
        out.append("A model with one sprung mass per axle has no car body: its masses are not "
                   "car bodies and it does not give b_v; trains without a full vehicle model are "
                   "covered only by the simplified deflection criterion.</p>")
    out.append("<h2>Figures</h2>")
    for png in check_figures_png(result):
        out.append(f"<p><img alt='figure' src='data:image/png;base64,{base64.b64encode(png).decode('ascii')}'></p>")
    out.append("<h2>What was verified</h2><p>No formula could be checked against the printed "
               "standard. What each one was checked against:</p><table>")
    for k, v in info["verification"].items():
        out.append(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>")
    out.append("</table><h2>JSON</h2><pre>")
    out.append(html.escape(json.dumps(result.to_dict(), indent=2)))
    out.append("</pre><p>Generated by trainbridge.</p></body></html>")
    return "\n".join(out)


def write_report(result, path) -> None:
    """Write :func:`render_report` of ``result`` to ``path`` (UTF-8)."""
    from ..errors import InputError

    text = render_report(result)
    try:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        raise InputError("--report", f"cannot write {path}: {exc.strerror or exc}") from None
