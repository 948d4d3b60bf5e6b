"""Vehicle assembly (bodies, suspensions, articulations), Eurostar DIM/SIM, SIM trains, DIM files.

References: Eurostar static axle loads of SPEC §4 (from paper Table 1 by the lever rule) and the
total mass 698.5 t; half-bogie masses of the paper's SIM rule (§1); lever-rule statics; rigid-body
kinematics; closed-form frequencies of a car-body on springs.
"""

import dataclasses
import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from _contract import EUROSTAR_AXLE_LOADS_KN_SPEC

from trainbridge import InputError
from trainbridge.trains import eurostar_data as E
from trainbridge.trains.assembly import Assembly, articulated_ensemble, conventional_car
from trainbridge.trains.dim_files import load_dim_train
from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim
from trainbridge.trains.library import eurostar
from trainbridge.trains.sim import sim_from_dim, sim_train
from trainbridge.units import GRAVITY

DOCS = Path(__file__).resolve().parents[1] / "docs" / "train-files.md"

# SPEC §4: static axle loads [kN] of axles 1-24 (25-48 repeat the pattern)
SPEC_LOADS_KN = EUROSTAR_AXLE_LOADS_KN_SPEC


@pytest.fixture(scope="module")
def dim():
    return eurostar_dim()


def test_eurostar_dim_static_loads_match_spec_table(dim):
    assert dim.n_axles == 48
    assert dim.n_internal == 2 * 6 + 2 * (10 + 20)  # power cars 6 DOFs, ensembles 10 + 20 DOFs
    assert np.allclose(dim.loads[:24] / 1e3, SPEC_LOADS_KN, atol=0.05)
    # axles 25-44 (ensemble 2) repeat axles 5-24, axles 45-48 (rear power car) repeat 1-4
    assert np.allclose(dim.loads[24:44], dim.loads[4:24], rtol=1e-12)
    assert np.allclose(dim.loads[44:], dim.loads[:4], rtol=1e-12)
    assert dim.loads.sum() / GRAVITY / 1e3 == pytest.approx(698.5, abs=0.05)  # SPEC §4 total mass
    lib = eurostar()
    assert np.allclose(dim.loads, lib.loads, rtol=1e-12)
    assert np.allclose(dim.positions, lib.positions, atol=1e-12)
    assert dim.positions[-1] == pytest.approx(386.67, abs=1e-9)  # SPEC §4: axle 48 at 386.67 m


def test_eurostar_dim_matrices_are_symmetric_and_positive(dim):
    for a in (dim.mass, dim.damping_matrix, dim.stiffness):
        assert np.allclose(a, a.T)
    assert np.all(np.linalg.eigvalsh(dim.mass[: dim.n_internal, : dim.n_internal]) > 0)
    assert np.all(np.linalg.eigvalsh(dim.stiffness) > -1e-6 * np.abs(dim.stiffness).max())
    # wheel mass block diagonal with the wheelset masses; no inertial wheel coupling
    nt = dim.n_internal
    assert np.allclose(np.diag(dim.mass)[nt:nt + 4], 1700.0)  # paper Table 1: power-car wheelset
    assert np.all(dim.mass[:nt, nt:] == 0.0)


def test_eurostar_sim_by_the_paper_rule(dim):
    sim = eurostar_sim()
    assert sim.n_internal == 48 and sim.model == "sim"
    mt = np.diag(sim.mass)[:48]
    assert np.allclose(mt[:6], 1100.0)  # power and first car bogies (Table 1): 2200 kg / 2
    assert np.allclose(mt[6:22], 1450.0)  # intermediate/last bogies (Table 1): 2900 kg / 2
    assert np.allclose(sim.loads, dim.loads, rtol=1e-12)
    k = np.diag(sim.stiffness)[:48]
    # paper Table 1 primary stiffness per axle: power/first car 2.6e6, last car 1.32e6 N/m
    assert np.allclose(k[:6], 2.6e6) and np.allclose(k[22:24], 1.32e6)
    # the half-bogie suspension frequency of the intermediate axles: sqrt(2e6 / 1450) / 2 pi
    assert math.sqrt(k[10] / mt[10]) / (2 * math.pi) == pytest.approx(5.91, abs=0.01)


def test_quarter_car_matrices():
    v = sim_train("qc", [0.0, 5.0], [150e3, 140e3], 1900.0, 1450.0, 2e6, 1.2e4)
    assert v.n_internal == 2
    M = np.diag([1450.0, 1450.0, 1900.0, 1900.0])
    assert np.allclose(v.mass, M)
    k = 2e6
    Kref = np.array([[k, 0, -k, 0], [0, k, 0, -k], [-k, 0, k, 0], [0, -k, 0, k]])
    assert np.allclose(v.stiffness, Kref)
    assert np.allclose(v.damping_matrix, Kref * 1.2e4 / 2e6)
    assert np.allclose(v.loads, [150e3, 140e3])
    # zero sprung mass: no internal DOF; zero unsprung mass accepted
    v0 = sim_train("m", [0.0, 3.0], 100e3, 0.0, [0.0, 500.0], [0.0, 1e6], 0.0)
    assert v0.n_internal == 1 and np.allclose(v0.loads, 100e3)


def test_lever_rule_statics_of_a_conventional_car():
    car = dataclasses.replace(E.POWER_CAR, front_arm=5.0, rear_arm=10.0)
    asm = Assembly("car")
    conventional_car(asm, "c", 1.5, car)
    v = asm.build()
    g = GRAVITY
    front = (car.body_mass * 10.0 / 15.0 + car.bogie_mass + 2 * car.wheelset_mass) * g / 2
    rear = (car.body_mass * 5.0 / 15.0 + car.bogie_mass + 2 * car.wheelset_mass) * g / 2
    assert np.allclose(v.loads, [front, front, rear, rear], rtol=1e-12)
    assert np.allclose(v.positions, [0.0, 3.0, 15.0, 18.0])


def test_car_body_bounce_and_pitch_frequencies():
    """Nearly massless bogies: the car-body rests on springs k = 1/(1/k_s + 1/(2 k_p)) at +/- a;
    bounce sqrt(2 k / m_c), pitch sqrt(2 k a^2 / J_c)."""
    car = dataclasses.replace(E.POWER_CAR, primary_stiffness=1e8, bogie_mass=1.0, bogie_inertia=1.0)
    asm = Assembly("car")
    conventional_car(asm, "c", 1.5, car)
    v = asm.build()
    nt = v.n_internal
    from scipy.linalg import eigh

    lam = eigh(v.stiffness[:nt, :nt], v.mass[:nt, :nt], eigvals_only=True)
    f = np.sqrt(lam[:2]) / (2 * math.pi)
    k = 1.0 / (1.0 / car.secondary_stiffness + 1.0 / (2 * car.primary_stiffness))
    mc, jc, a = car.body_mass, car.body_inertia, car.front_arm
    expected = sorted([math.sqrt(2 * k / mc), math.sqrt(2 * k * a * a / jc)])
    assert f == pytest.approx(np.array(expected) / (2 * math.pi), rel=1e-4)


def test_articulation_shares_the_joint_and_statics_are_lever_rule():
    cars = [E.FIRST_CAR, E.INTERMEDIATE_CAR, E.LAST_CAR]
    bogies = [E.FIRST_CAR, E.INTERMEDIATE_CAR, E.INTERMEDIATE_CAR, E.LAST_CAR]
    asm = Assembly("ens")
    bodies = articulated_ensemble(asm, "e", 1.5, cars, bogies)
    v = asm.build()
    # 3 bodies x 2 DOFs - 2 joints + 4 bogies x 2 DOFs
    assert v.n_internal == 3 * 2 - 2 + 8
    # joint compatibility: the full-DOF displacement of the two points above bogie 2 coincide
    *_, names, _, _ = asm.full_matrices()
    T, _ = asm.transformation(len(names))
    centre = 1.5 + 18.7
    g1 = asm._row(bodies[0].at(centre), len(names))
    g2 = asm._row(bodies[1].at(centre), len(names))
    assert np.allclose((g1 - g2) @ T, 0.0)
    # statics: each body's weight split by the lever rule on its two joints
    share = np.zeros(4)
    for j, car in enumerate(cars):
        span = car.front_arm + car.rear_arm
        share[j] += car.body_mass * car.rear_arm / span
        share[j + 1] += car.body_mass * car.front_arm / span
    ref = [(share[i] + b.bogie_mass + 2 * b.wheelset_mass) * GRAVITY / 2 for i, b in enumerate(bogies)]
    assert np.allclose(v.loads, np.repeat(ref, 2), rtol=1e-12)


def test_sim_from_dim_of_a_custom_car():
    asm = Assembly("car")
    conventional_car(asm, "c", 1.5, E.INTERMEDIATE_CAR)
    dimv = asm.build()
    simv = sim_from_dim(dimv)
    assert np.allclose(simv.loads, dimv.loads)
    assert np.allclose(np.diag(simv.mass)[:4], E.INTERMEDIATE_CAR.bogie_mass / 2)


def test_bad_inputs_raise_input_errors():
    with pytest.raises(InputError) as e:
        sim_train("x", [0.0, 5.0], 10e3, 1900.0, 1450.0, 2e6, 0.0)
    assert e.value.field == "train.loads"  # load smaller than the weight of the masses
    with pytest.raises(InputError) as e:
        sim_train("x", [0.0, 5.0], 150e3, [1900.0] * 3, 1450.0, 2e6, 0.0)
    assert e.value.field == "train.unsprung_mass"
    with pytest.raises(InputError) as e:
        sim_train("x", [0.0], 150e3, 1900.0, 1450.0, 0.0, 0.0)
    assert e.value.field == "train.suspension_stiffness"
    with pytest.raises(InputError) as e:
        sim_train("x", [0.0], 150e3, -1.0, 1450.0, 2e6, 0.0)
    assert e.value.field == "train.unsprung_mass"
    asm = Assembly("mech")
    asm.wheelset(1000.0, 0.0)
    asm.rigid_body("loose", 1000.0, 100.0, 0.0)
    with pytest.raises(InputError, match="mechanism"):
        asm.build()
    with pytest.raises(InputError):
        Assembly("a").rigid_body("b", -1.0, 1.0, 0.0)


def _doc_tomls():
    text = DOCS.read_text()
    return [tomllib.loads(block) for block in re.findall(r"```toml\n(.*?)```", text, re.DOTALL)]


def test_dim_file_of_the_docs_is_the_builtin_eurostar(dim):
    data = _doc_tomls()[0]
    v = load_dim_train(data, "eurostar.toml")
    assert v.name == "eurostar"
    for key in ("mass", "damping_matrix", "stiffness"):
        assert np.allclose(getattr(v, key), getattr(dim, key), rtol=1e-12, atol=1e-9)
    assert np.allclose(v.loads, dim.loads, rtol=1e-12)
    assert np.allclose(v.positions, dim.positions, atol=1e-9)
    # and the SIM derived from it is the built-in SIM
    assert np.allclose(sim_from_dim(v).mass, eurostar_sim().mass)


def test_dim_file_conventional_repeat_and_errors():
    data = {"name": "two", "cars": [{"type": "conventional", "count": 2, "gap": 5.0, "body_mass": 40000.0,
                                     "body_inertia": 1.5e6, "front_arm": 8.75, "rear_arm": 8.75,
                                     "bogie": {"mass": 3000.0, "inertia": 3000.0, "wheelbase": 2.5,
                                               "wheelset_mass": 1800.0, "primary_stiffness": 1.2e6,
                                               "primary_damping": 1e4, "secondary_stiffness": 5e5,
                                               "secondary_damping": 2e4}}]}
    v = load_dim_train(data)
    assert v.n_axles == 8
    assert np.allclose(v.positions, [0, 2.5, 17.5, 20.0, 25.0, 27.5, 42.5, 45.0])
    assert np.allclose(v.loads, (20000.0 + 3000.0 + 3600.0) * GRAVITY / 2)
    bad = dict(data, cars=[dict(data["cars"][0], spam=1)])
    with pytest.raises(InputError, match="spam"):
        load_dim_train(bad)
    bad = dict(data, cars=[dict(data["cars"][0], bogie=dict(data["cars"][0]["bogie"], primary_stiffness=-1.0))])
    with pytest.raises(InputError) as e:
        load_dim_train(bad)
    assert e.value.field == "train.cars[0].bogie.primary_stiffness"
    with pytest.raises(InputError) as e:
        load_dim_train({"name": "x", "cars": [{"type": "tram"}]})
    assert e.value.field == "train.cars[0].type"
    with pytest.raises(InputError) as e:
        load_dim_train({"name": "x", "cars": []})
    assert e.value.field == "train.cars"


def test_random_consists_statics_and_symmetry():
    """Property (hypothesis): for random articulated ensembles the static loads sum to the total
    weight, every load is the lever-rule share, and the matrices are symmetric, K and C PSD."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    # car-bodies longer than a bogie wheelbase (3 m), so that wheels stay in bogie order
    car = st.tuples(st.floats(2.5, 15.0), st.floats(2.5, 15.0), st.floats(5e3, 6e4), st.floats(1e5, 2e6))

    @settings(max_examples=25, deadline=None)
    @given(st.lists(car, min_size=1, max_size=5), st.floats(1e3, 4e3), st.floats(0.0, 2.5e3))
    def check(cars, mb, mw):
        cols = [dataclasses.replace(E.INTERMEDIATE_CAR, front_arm=a, rear_arm=b, body_mass=m, body_inertia=j)
                for a, b, m, j in cars]
        bog = dataclasses.replace(E.INTERMEDIATE_CAR, bogie_mass=mb, wheelset_mass=mw)
        asm = Assembly("r")
        articulated_ensemble(asm, "e", 1.5, cols, [bog] * (len(cols) + 1))
        v = asm.build()
        total = sum(c.body_mass for c in cols) + (len(cols) + 1) * (mb + 2 * mw)
        assert v.loads.sum() == pytest.approx(total * GRAVITY, rel=1e-9)
        share = np.zeros(len(cols) + 1)
        for j, c in enumerate(cols):
            span = c.front_arm + c.rear_arm
            share[j] += c.body_mass * c.rear_arm / span
            share[j + 1] += c.body_mass * c.front_arm / span
        ref = np.repeat((share + mb + 2 * mw) * GRAVITY / 2, 2)
        assert np.allclose(v.loads, ref, rtol=1e-8)
        for a in (v.mass, v.damping_matrix, v.stiffness):
            assert np.allclose(a, a.T)
        for a in (v.damping_matrix, v.stiffness):
            assert np.linalg.eigvalsh(a).min() > -1e-8 * np.abs(a).max()

    check()
