"""The registries: a new model and a new bridge type are one module plus one entry each.

Each trivial addition is registered here and run through the case file, the
sweep and the JSON Schema without touching the package (docs/architecture.md
says which files a real addition touches).
"""

from __future__ import annotations

import numpy as np
import pytest

from trainbridge import AxleTrain, Bridge, InputError
from trainbridge.analysis.sweep import run_case, sweep
from trainbridge.io.case import parse_case
from trainbridge.io.schema import case_json_schema
from trainbridge.models import MODELS, Model, capabilities, get_model, register, unregister
from trainbridge.structures.tables import BridgeType, register_bridge_type, unregister_bridge_type

TRAIN = {"name": "eurostar"}


@pytest.fixture
def crawl_model():
    model = register(Model(
        name="quasi-static", aliases=("crawl",), train_kind="axles",
        sweep="_trivial_model:sweep_rows", passage=None, histories=False, contact_forces=False,
        contact_laws=("permanent",), description="quasi-static crawl (no dynamics)"))
    yield model
    unregister(model.name)


@pytest.fixture
def sine_modes_type():
    from _trivial_bridge import SineModesTable

    entry = register_bridge_type(BridgeType("sine-modes", SineModesTable,
                                            "_trivial_bridge:SineModes",
                                            "a deck given by the modal data of its sine modes"))
    yield entry
    unregister_bridge_type(entry.name)


def test_new_model_is_one_module_and_one_entry(crawl_model):
    # a single axle P on a simply supported span: max static midspan deflection P L^3 / (48 EI)
    span, ei, p = 20.0, 8.0e10, 2.0e5
    bridge = Bridge(span=span, mass_per_length=15000.0, bending_stiffness=ei, damping=0.02)
    rows = sweep(bridge, AxleTrain("one", [0.0], [p]), [50.0, 60.0], model="crawl",
                 progress=False).rows
    exact = p * span**3 / (48.0 * ei)
    assert [r["max_displacement"] for r in rows] == pytest.approx([exact, exact], rel=1e-6)
    assert all(r["max_acceleration"] == 0.0 for r in rows)
    # the case file takes its name, and the schema and the web page's list show it
    case = parse_case({"bridge": {"span": span, "mass_per_length": 15000.0, "bending_stiffness": ei,
                                  "damping": 0.02},
                       "train": {"name": "eurostar", "model": "Quasi-Static"},
                       "speeds": {"values": [200.0]}})
    assert case.model == "quasi-static"
    assert "quasi-static" in str(case_json_schema()) and "quasi-static" in capabilities()
    # capabilities default to none: torsion and several reading points are refused by name
    with pytest.raises(InputError) as e:
        parse_case({"bridge": {"span": span, "mass_per_length": 15000.0, "bending_stiffness": ei,
                               "damping": 0.02},
                    "train": {"name": "eurostar", "model": "crawl"}, "speeds": {"values": [200.0]},
                    "output": {"positions": [0.25, 0.5]}})
    assert e.value.field == "output.positions"
    assert e.value.reason.endswith("('quasi-static' reads one point)")
    assert "quasi-static" not in e.value.reason.split("(")[0]  # not among the models that can


def test_unregistered_model_is_gone():
    assert "quasi-static" not in MODELS
    with pytest.raises(InputError):
        get_model("crawl")


def test_new_bridge_type_is_one_module_and_one_entry(sine_modes_type):
    # the deck of modal data (L, M_i = m L / 2, f_i = i^2 f_1) is the simply supported span
    span, m, f1, zeta = 25.0, 22000.0, 6.0, 0.015
    base = {"train": TRAIN, "speeds": {"values": [280.0, 330.0, 385.0]}}
    sine = parse_case({"bridge": {"type": "sine-modes", "length": span, "modal_mass": m * span / 2,
                                  "frequencies": [f1, 4 * f1, 9 * f1], "damping": zeta}, **base})
    ss = parse_case({"bridge": {"span": span, "mass_per_length": m, "frequency": f1,
                                "damping": zeta, "modes": 3}, **base})
    assert np.allclose(sine.bridge.frequencies, ss.bridge.frequencies, rtol=1e-12)
    a, b = run_case(sine).rows, run_case(ss).rows
    for key in ("max_displacement", "max_acceleration"):
        assert [r[key] for r in a] == pytest.approx([r[key] for r in b], rel=1e-9)
    # its keys are checked, named and documented like the others
    with pytest.raises(InputError) as e:
        parse_case({"bridge": {"type": "sine-modes", "length": -1.0, "modal_mass": 1e5,
                               "frequencies": [5.0], "damping": 0.01}, **base})
    assert e.value.field == "bridge.length"
    with pytest.raises(InputError) as e:
        parse_case({"bridge": {"type": "sine-modes", "span": 20.0, "length": 20.0,
                               "modal_mass": 1e5, "frequencies": [5.0], "damping": 0.01}, **base})
    assert e.value.field == "bridge.span" and "'sine-modes' takes length" in e.value.reason
    assert "modal_mass" in str(case_json_schema())


def test_capabilities_of_the_registered_models():
    caps = capabilities()
    assert list(caps) == list(MODELS)
    # linear in the train (two trains superpose) only for constant axle loads with a time history
    assert [n for n, c in caps.items() if c["superposable"]] == ["moving-loads"]
    # the ERRI estimates read one point of a deck without torsion
    for name in ("der", "lir"):
        assert not caps[name]["torsion"] and not caps[name]["reading_points"]
    for name in ("moving-loads", "sim", "dim"):
        assert caps[name]["torsion"] and caps[name]["reading_points"]
    assert caps["sim"]["contact_laws"] == ["permanent", "unilateral"]


def test_version_is_the_distribution_version(capsys):
    import tomllib
    from pathlib import Path

    from trainbridge.cli import main

    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    project = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())
    assert capsys.readouterr().out.strip() == f"trainbridge {project['project']['version']}"


def test_every_structure_satisfies_the_protocol():
    from _trivial_bridge import SineModes

    from trainbridge.structures import ContinuousBeam, Structure
    from trainbridge.structures.torsion import TorsionalDeck

    ss = Bridge(span=20.0, mass_per_length=1e4, frequency=5.0, damping=0.01, modes=2)
    cb = ContinuousBeam(spans=(10.0, 12.0), mass_per_length=1e4, bending_stiffness=5e9,
                        supports=("pinned", "fixed", "pinned"), damping=0.01, modes=2)
    line = TorsionalDeck(ss, 1e10, 5e4, 2, half_width=3.0).on_line(1.5)
    sm = SineModes(20.0, 1e5, [5.0, 20.0], 0.01)
    for s, kind, kinds in ((ss, "sine", ("pinned", "pinned")), (cb, "tabulated", cb.supports),
                           (line, "sines", ("pinned", "pinned")), (sm, "sine", None)):
        assert isinstance(s, Structure)
        assert s.shape_kind == kind and s.support_kinds == kinds
        assert np.allclose(np.sum(s.span_lengths), s.length)
    assert [s.torsion for s in (ss, cb, line, sm)] == [False, False, True, False]
    # twist: read on the deck line, not on its view without twist (same modes), none elsewhere
    x = np.linspace(0.0, 20.0, 9)
    assert line.reads_twist and not line.without_twist().reads_twist
    assert np.array_equal(line.without_twist().shapes(x), line.shapes(x))
    assert line.without_twist().replace(damping=0.02).reads_twist is False
    assert not np.any(ss.twist_shapes(x)) and np.any(line.twist_shapes(x))
    # on a deck without torsion every line across it moves alike
    assert np.array_equal(ss.line_shapes(x, 2.0), ss.shapes(x))


def test_web_model_lists_follow_the_registry_at_call_time(crawl_model):
    """The case builder's choices are read when asked, so a model registered after import shows."""
    from trainbridge.web import engine

    assert "quasi-static" in engine.models()
    assert "quasi-static" not in engine.history_models() and "quasi-static" not in engine.contact_models()
    assert {"sim", "dim"} <= set(engine.contact_models()) and "moving-loads" in engine.history_models()
    unregister("quasi-static")
    try:
        assert "quasi-static" not in engine.models()
    finally:
        register(crawl_model)


def test_web_acceleration_limits_are_the_en1990_values():
    """EN 1990 A2.4.4.2.1(4)P: 3.5 m/s^2 on ballasted track, 5 m/s^2 with direct fastening."""
    from trainbridge.web import engine

    assert engine.acceleration_limits() == {"ballasted": 3.5, "direct-fastening": 5.0}
