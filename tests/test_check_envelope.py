"""The envelope of the check: the rows of one sweep per reading point with the twist read once.

Reference written here: the loop of one sweep per reading point, each with every output of the
model (the deck twist included), merged as the check defines its rows (the row at the point of
the largest acceleration, ``dynamic_ratio`` the largest ratio over the points). The envelope of
:func:`trainbridge.analysis.check.envelope_rows` reads the twist in one sweep only; its rows
must equal the reference to 1e-12 on a bending deck, on a torsional deck (2 bending + 2 torsion
modes, e = 2.2 m, the deck of docs/torsion.md), on a torsional continuous deck (the general
path of the solver) and with the SIM; the check's result and report must not change.
"""

from __future__ import annotations

import numpy as np
import pytest

from trainbridge import Bridge
from trainbridge.analysis import check as check_module
from trainbridge.analysis.check import check, envelope_rows
from trainbridge.analysis.sweep import sweep
from trainbridge.options import AnalysisOptions
from trainbridge.solvers.static import static_max_deflection
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.torsion import TorsionalDeck
from trainbridge.trains.library import axle_train

L, MASS, N0, ZETA = 25.0, 22000.0, 6.0, 0.01
GJ, IP, E = 1.46e10, 112500.0, 2.2
FRACTIONS = (0.25, 0.5, 0.75)


def bending_deck(modes=3):
    return Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=ZETA, modes=modes)


def torsional_deck(bending=None):
    bending = bending or bending_deck(modes=2)
    return TorsionalDeck(bending, GJ, IP, 2, torsion_damping=ZETA).on_line(E)


def continuous_torsional_deck():
    beam = ContinuousBeam(spans=(15.0, 15.0), mass_per_length=MASS, bending_stiffness=8.0e9,
                          damping=ZETA, modes=3)
    return TorsionalDeck(beam, GJ, IP, 2, torsion_damping=ZETA).on_line(E)


def reference_rows(structure, trains, speeds, model, xs):
    """The old envelope: one sweep per point, each reading every output (twist included)."""
    length = float(structure.length)
    merged = None
    for x in xs:
        res = sweep(structure, list(trains), speeds, model, AnalysisOptions(position=x / length),
                    progress=False)
        rows = [dict(r) for r in res.rows]
        for r in rows:
            r["position_m"] = float(x)
            train = next(t for t in trains if t.name == r["train"])
            r["y_stat"] = static_max_deflection(structure, train, x)
            r["dynamic_ratio"] = r["max_displacement"] / r["y_stat"]
            r["at_w"] = float(x) / length
        if merged is None:
            merged = rows
            continue
        for i, r in enumerate(rows):
            ratio = max(merged[i]["dynamic_ratio"], r["dynamic_ratio"])
            disp = max(merged[i], r, key=lambda q: q["max_displacement"])
            disp = disp["max_displacement"], disp["at_w"]
            if r["max_acceleration"] > merged[i]["max_acceleration"]:
                merged[i] = r
            merged[i]["dynamic_ratio"] = ratio
            merged[i]["max_displacement"], merged[i]["at_w"] = disp
    out = []
    for r in merged:  # the fields in the order of the result rows, then the check's own
        at_w = r.pop("at_w")
        own = {k: r.pop(k) for k in ("position_m", "y_stat", "dynamic_ratio")}
        if len(xs) > 1:
            twist = {"max_twist": r.pop("max_twist")} if "max_twist" in r else {}
            at_a = own["position_m"] / length
            r.update(twist, max_displacement_position=at_w, max_acceleration_position=at_a,
                     position_of_max_acceleration=at_a)
        out.append({**r, **own})
    return out


def assert_same_rows(got, ref, twist_rel=1e-12):
    assert len(got) == len(ref)
    for g, r in zip(got, ref):
        assert list(g) == list(r)  # same fields, same order
        for k, v in r.items():
            if isinstance(v, float):
                rel = twist_rel if k == "max_twist" else 1e-12
                assert g[k] == pytest.approx(v, rel=rel, abs=1e-300), k
            else:
                assert g[k] == v, k


TRAINS = ("hslm-a1", "hslm-a6", "hslm-a9")
SPEEDS = np.array([150.0, 210.0, 270.0, 330.0, 360.0]) / 3.6
SIMPLE = [f * L for f in FRACTIONS]


# The general path (any shapes) integrates the modes some output reads and samples them on a grid
# set by those modes: a sweep over every point and the twist keeps the modes of all the points,
# the old sweep at one point only that point's. Its twist is then the same passage sampled on a
# finer grid, equal within the forcing tolerance of the solver (FORCING_TOLERANCE = 1e-7; 1e-8
# measured); on sine modes both grids are the same and so are the twists.
@pytest.mark.parametrize("make, xs, trains, speeds, twist_rel", [
    (bending_deck, SIMPLE, TRAINS, SPEEDS, 1e-12),
    (torsional_deck, SIMPLE, TRAINS, SPEEDS, 1e-12),
    # slower path: fewer passages; points in both spans
    (continuous_torsional_deck, [3.75, 7.5, 22.5], ("hslm-a4",), SPEEDS[[1, 3]], 1e-7),
], ids=["bending", "torsion", "continuous-torsion"])
def test_envelope_rows_equal_one_sweep_per_point(make, xs, trains, speeds, twist_rel):
    structure = make()
    trains = [axle_train(n) for n in trains]
    ref = reference_rows(structure, trains, speeds, "moving-loads", xs)
    got = envelope_rows(structure, trains, speeds, "moving-loads", AnalysisOptions(), xs)
    assert_same_rows(got, ref, twist_rel)
    twisted = structure.reads_twist
    assert all(("max_twist" in r) == twisted for r in got)



def test_every_point_in_one_passage_on_a_continuous_deck():
    """The general path (shapes other than sines): the rows of one passage reading the six
    points (the deflection over the static deflection as the second set of outputs) against one
    sweep per point, within the solver's forcing tolerance (1e-7; the grids differ)."""
    beam = ContinuousBeam(spans=(15.0, 20.0), mass_per_length=MASS, bending_stiffness=1.0e10,
                          damping=ZETA, modes=5)
    xs = [3.75, 7.5, 11.25, 20.0, 25.0, 30.0]
    trains = [axle_train(n) for n in ("hslm-a2", "hslm-a7")]
    ref = reference_rows(beam, trains, SPEEDS[[0, 2, 4]], "moving-loads", xs)
    got = envelope_rows(beam, trains, SPEEDS[[0, 2, 4]], "moving-loads", AnalysisOptions(), xs)
    assert len(got) == len(ref)
    for g, r in zip(got, ref):
        assert list(g) == list(r)
        for k, v in r.items():
            if isinstance(v, float) and k.endswith("position") or k == "position_m":
                assert g[k] == v, k
            elif isinstance(v, float):
                assert g[k] == pytest.approx(v, rel=1e-7), k
            else:
                assert g[k] == v, k


def test_envelope_rows_with_the_sim_read_the_twist_once():
    structure = torsional_deck()
    from trainbridge.trains.resolve import resolve_train

    trains = [resolve_train("eurostar", "sim")]
    speeds = np.array([300.0]) / 3.6
    xs = [0.25 * L, 0.5 * L]
    ref = reference_rows(structure, trains, speeds, "sim", xs)
    got = envelope_rows(structure, trains, speeds, "sim", AnalysisOptions(), xs)
    assert_same_rows(got, ref)


def test_without_twist_hides_only_the_twist():
    structure = torsional_deck()
    view = structure.without_twist()
    assert structure.reads_twist and not view.reads_twist and view.torsion
    x = np.linspace(0.0, L, 7)
    np.testing.assert_array_equal(view.shapes(x), structure.shapes(x))
    np.testing.assert_array_equal(view.modal_masses, structure.modal_masses)
    for a, b in zip(view.sine_modes, structure.sine_modes):
        np.testing.assert_array_equal(a, b)
    one = sweep(view, "hslm-a1", SPEEDS, progress=False).rows
    full = sweep(structure, "hslm-a1", SPEEDS, progress=False).rows
    assert all("max_twist" not in r for r in one)
    for a, b in zip(one, full):
        assert a["max_displacement"] == pytest.approx(b["max_displacement"], rel=1e-12)
        assert a["max_acceleration"] == pytest.approx(b["max_acceleration"], rel=1e-12)


def test_check_result_and_report_unchanged(monkeypatch):
    """The whole check on the torsional deck with the new envelope and with the old loop."""
    from trainbridge.io.report import render_report

    kw = dict(bridge=torsional_deck(), line_speed=300 / 3.6, deck="prestressed-concrete",
              track="ballasted", speed_step_kmh=40.0, history=False, trains=("hslm-a1", "hslm-a8"),
              positions=FRACTIONS)
    new = check(**kw)

    def old(structure, trains, speeds, model, options, xs, progress=False):
        return reference_rows(structure, trains, speeds, model, xs)

    monkeypatch.setattr(check_module, "envelope_rows", old)
    ref = check(**kw)
    assert_same_rows(new.rows, ref.rows)
    a, b = new.to_dict(), ref.to_dict()
    assert a.keys() == b.keys()
    for k in a:
        if k == "rows":
            continue
        if isinstance(a[k], float):
            assert a[k] == pytest.approx(b[k], rel=1e-12), k
        else:
            assert a[k] == b[k], k
    assert new.info["twist"] == ref.info["twist"] or (
        new.info["twist"]["dynamic"] == pytest.approx(ref.info["twist"]["dynamic"], rel=1e-12))
    assert render_report(new) == render_report(ref)


@pytest.mark.parametrize("make, model, sweeps", [
    (bending_deck, "moving-loads", 1),  # every point in one passage
    (torsional_deck, "moving-loads", 4),  # one sweep per point, and the twist's own
    (torsional_deck, "sim", 3),  # the twist read in the first point's sweep
], ids=["bending", "torsion", "torsion-sim"])
def test_passages_computed_counts_every_sweep(monkeypatch, make, model, sweeps):
    """The report's "passages computed" is the number of passages the sweeps of the envelope
    actually ran, counted here at the sweep itself."""
    import trainbridge.analysis.sweep as sweep_module
    from trainbridge.trains.resolve import resolve_train

    calls = []
    real = sweep_module.sweep

    def counting(structure, trains, speeds, *args, **kwargs):
        calls.append(len(trains) * np.size(speeds))
        return real(structure, trains, speeds, *args, **kwargs)

    def counting_outputs(structure, train, speeds, *args, **kwargs):
        calls.append(np.size(speeds))
        return real_outputs(structure, train, speeds, *args, **kwargs)

    if model == "moving-loads":  # every passage of travelling loads, counted at the solver
        import trainbridge.solvers.moving_loads as ml

        real_outputs = ml.sweep_outputs
        monkeypatch.setattr(ml, "sweep_outputs", counting_outputs)
    else:
        monkeypatch.setattr(sweep_module, "sweep", counting)
    structure = make()
    trains = [resolve_train("eurostar", model)] if model == "sim" else [axle_train("hslm-a1")]
    speeds = np.array([250.0, 300.0]) / 3.6
    xs = [f * L for f in FRACTIONS]
    rows = envelope_rows(structure, trains, speeds, model, AnalysisOptions(), xs)
    assert sum(calls) == len(rows) * sweeps
    assert check_module.envelope_sweeps(structure, model, xs) == sweeps
