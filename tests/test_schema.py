"""The case file's schema: the keys other parts rely on, messages naming the key, the JSON Schema."""

from __future__ import annotations

import math

import pytest

from trainbridge import InputError
from trainbridge.io.case import FatigueSpec, parse_case
from trainbridge.io.schema import case_json_schema, validate_case

BRIDGE = {"span": 25.0, "mass_per_length": 22000.0, "frequency": 6.0, "damping": 0.01}
TRAIN = {"name": "eurostar"}
SPEEDS = {"values": [300.0]}
FATIGUE = {
    "traffic": [{"train": "eurostar", "per_day": 12}, {"train": "ice2", "per_day": 3.5,
                                                      "speed_kmh": 250.0}],
    "design_life_years": 100,
    "section_modulus": 0.35,
    "detail_category": 71,
}


def refused(data, field, command="run"):
    with pytest.raises(InputError) as e:
        parse_case(data, command=command)
    assert e.value.field == field, str(e.value)
    return e.value.reason


def test_supports_take_a_spring_stiffness():
    cf = validate_case({"bridge": {"type": "continuous", "spans": [20.0, 20.0],
                                   "mass_per_length": 1e4, "bending_stiffness": 1e10,
                                   "supports": ["pinned", 1.2e9, " Fixed "], "damping": 0.02}})
    assert cf.bridge.supports == ("pinned", 1.2e9, "fixed")
    for bad, field in ((["pinned", -1.0, "pinned"], "bridge.supports[1]"),
                       (["pinned", "free", "pinned"], "bridge.supports[1]"),
                       (["pinned", True, "x"], "bridge.supports")):
        with pytest.raises(InputError) as e:
            validate_case({"bridge": {"type": "continuous", "spans": [20.0, 20.0],
                                      "mass_per_length": 1e4, "bending_stiffness": 1e10,
                                      "supports": bad}})
        assert e.value.field == field


def test_per_span_lists_on_every_bridge_type():
    one = parse_case({"bridge": {**BRIDGE, "mass_per_length": [22000.0]}, "train": TRAIN,
                      "speeds": SPEEDS})
    assert one.bridge.first_frequency == 6.0 and one.bridge_params["mass_per_length"] == 22000.0
    # EI given as a one-span list: f1 = pi / (2 L^2) sqrt(EI / m) (Euler-Bernoulli, pinned ends)
    ei = 1.2e11
    c = parse_case({"bridge": {"span": 25.0, "mass_per_length": [22000.0],
                               "bending_stiffness": [ei], "damping": 0.01},
                    "train": TRAIN, "speeds": SPEEDS})
    assert math.isclose(c.bridge.first_frequency, math.pi / (2 * 25.0**2) * math.sqrt(ei / 22000.0),
                        rel_tol=1e-12)
    assert "1 span" in refused({"bridge": {**BRIDGE, "mass_per_length": [1e4, 2e4]},
                                "train": TRAIN, "speeds": SPEEDS}, "bridge.mass_per_length")
    cont = validate_case({"bridge": {"type": "continuous", "spans": [20.0, 30.0],
                                     "mass_per_length": [1e4, 2e4], "bending_stiffness": 1e10}})
    assert cont.bridge.mass_per_length == (1e4, 2e4) and cont.bridge.bending_stiffness == 1e10


def test_moment_file_only_with_a_modes_file():
    modes = {"type": "modes", "file": "m.csv", "frequencies": [3.0], "modal_masses": [1e5],
             "damping": 0.01, "moment_file": "moments.csv"}
    assert validate_case({"bridge": modes}).bridge.moment_file == "moments.csv"
    reason = refused({"bridge": {**BRIDGE, "moment_file": "moments.csv"}, "train": TRAIN,
                      "speeds": SPEEDS}, "bridge.moment_file")
    assert "unknown key" in reason


def test_fatigue_table_parsed_into_a_spec():
    c = parse_case({"bridge": BRIDGE, "fatigue": FATIGUE, "train": {"model": "tlm"}},
                   command="fatigue")
    assert isinstance(c.fatigue, FatigueSpec)
    assert [(t.train, t.per_day, t.speed_kmh) for t in c.fatigue.traffic] == [
        ("eurostar", 12.0, None), ("ice2", 3.5, 250.0)]
    assert (c.fatigue.design_life_years, c.fatigue.section_modulus, c.fatigue.detail_category) == (
        100.0, 0.35, 71.0)
    assert c.speeds is None and c.trains == [] and c.model == "moving-loads"
    assert parse_case({"bridge": BRIDGE, "fatigue": FATIGUE}, command="fatigue").fatigue is not None


@pytest.mark.parametrize("change, field, words", [
    (lambda d: d["fatigue"].pop("section_modulus"), "fatigue.section_modulus", "section modulus"),
    (lambda d: d["fatigue"].__setitem__("detail_category", -71), "fatigue.detail_category",
     "positive"),
    (lambda d: d["fatigue"]["traffic"][1].__setitem__("per_day", -1), "fatigue.traffic[1].per_day",
     "negative"),
    (lambda d: d["fatigue"]["traffic"][0].__setitem__("train", "tgv-z"),
     "fatigue.traffic[0].train", "tgv-z"),
    (lambda d: d["fatigue"]["traffic"][0].__setitem__("trains", 3), "fatigue.traffic[0].trains",
     "unknown key"),
    (lambda d: d["fatigue"].__setitem__("traffic", []), "fatigue.traffic", "non-empty"),
    (lambda d: d.__setitem__("speeds", SPEEDS), "speeds", "not used"),
    (lambda d: d.__setitem__("train", {"model": "sim", "name": "eurostar"}), "train.name",
     "only [train] model"),
    (lambda d: d["bridge"].pop("damping"), "bridge.damping", "missing"),
    (lambda d: d.pop("fatigue"), "fatigue", "needs a [fatigue] table"),
    (lambda d: d.__setitem__("output", {"positions": [0.25, 0.5]}), "output.positions",
     "one point"),
])
def test_fatigue_bad_input_names_the_key(change, field, words):
    import copy

    data = copy.deepcopy({"bridge": BRIDGE, "fatigue": FATIGUE})
    change(data)
    assert words in refused(data, field, command="fatigue")


def test_fatigue_table_refused_by_run_and_check():
    assert "trainbridge fatigue" in refused(
        {"bridge": BRIDGE, "train": TRAIN, "speeds": SPEEDS, "fatigue": FATIGUE}, "fatigue")
    assert "trainbridge fatigue" in refused({"bridge": BRIDGE, "fatigue": FATIGUE}, "fatigue",
                                            command="check")


def test_json_schema_describes_the_contract():
    s = case_json_schema()
    assert set(s["properties"]) == {"bridge", "train", "speeds", "output", "analysis", "track",
                                    "check", "fatigue"}
    text = str(s)
    for key in ("moment_file", "section_modulus", "detail_category", "per_day", "supports"):
        assert key in text


def test_key_reference_in_docs_is_in_sync():
    from pathlib import Path

    from trainbridge.io.case_reference import key_reference

    doc = Path(__file__).resolve().parents[1] / "docs" / "case-file.md"
    assert doc.read_text() == key_reference(), (
        "docs/case-file.md is out of date: python -m trainbridge.io.case_reference > docs/case-file.md")
    text = key_reference()
    for key in ("`span`", "`supports`", "`moment_file`", "[fatigue.traffic[i]]", "`per_day`",
                "`line_speed_kmh`", "[train.second]"):
        assert key in text


def test_a_key_of_another_bridge_type_without_type_names_that_type():
    """``spans`` without ``type`` reads as a simply supported span: the message says which type takes
    the key; with a ``type`` given it lists that type's keys only."""
    deck = {"spans": [24.0, 24.0], "mass_per_length": 1.5e4, "bending_stiffness": 3.2e10, "damping": 0.01}
    reason = refused({"bridge": deck, "train": TRAIN, "speeds": SPEEDS}, "bridge.spans")
    assert 'type = "continuous"' in reason and "'simply-supported'" in reason
    reason = refused({"bridge": {**BRIDGE, "type": "simply-supported", "spans": [24.0]}, "train": TRAIN,
                      "speeds": SPEEDS}, "bridge.spans")
    assert "continuous" not in reason and "type 'simply-supported' takes span" in reason
