"""Mode files as finite-element programs write them, in every model.

Independent references:
* ``sin(i pi x / L)`` of a simply supported span: the file of its values at the nodes of a mesh
  (uniform or not, 6 significant digits) must reproduce the sine fast path of every model (travelling
  loads, SIM and DIM with exact kinematics, unilateral contact on a rough rail) within the
  interpolation accuracy stated in docs/structures.md;
* an FE Hermite beam written in the tests (``tests/_fe_beam.py``: two unequal spans, per-span mass,
  a middle elastic support) exported at its nodes: travelling loads on that file against the FE
  modal equations integrated by ``solve_ivp``; SIM on the file against SIM on the same beam's exact
  Euler-Bernoulli shapes (:class:`ContinuousBeam`);
* regression: the file that ``moving-loads`` accepts is no longer refused by SIM or DIM
  ("cannot be tabulated to 1e-07 with 262144 knots").
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _contact_helpers import sim_vehicle
from _fe_beam import FEBeam, fe_moving_loads

from trainbridge import AxleTrain, Bridge
from trainbridge.errors import InputError
from trainbridge.options import AnalysisOptions
from trainbridge.solvers import coupled, shapes
from trainbridge.solvers import moving_loads as ml
from trainbridge.solvers import unilateral as U
from trainbridge.structures import ContinuousBeam
from trainbridge.structures.modal import ModalBridge, read_modes_csv
from trainbridge.trains.eurostar import eurostar_dim, eurostar_sim

L = 25.0
FIG1 = Bridge(span=L, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)


def _sig6(a):
    return np.array([[float(f"{v:.6g}") for v in row] for row in np.atleast_2d(a)])


def _mesh(kind):
    """Node positions [m] on the 25 m span: uniform spacings, or graded (finer near the supports)."""
    if kind == "graded":  # 25 elements, 0.43 .. 1.38 m: 8.4 points per half wave of mode 3 on average
        s = np.linspace(0.0, 1.0, 26)
        return L * (s - 0.12 * np.sin(2 * math.pi * s) / (2 * math.pi) * 2.0)
    return np.linspace(0.0, L, int(round(L / kind)) + 1)


def _write(path, x, phi, sep=",", header=None, decimal_comma=False, comments=True):
    header = header or ["x [m]"] + [f"Eigenform {i + 1} uz" for i in range(phi.shape[1])]
    fmt = (lambda v: f"{v:.6g}".replace(".", ",")) if decimal_comma else (lambda v: f"{v:.6g}")
    lines = ["# exported by an FE program: vertical nodal displacements, mass-normalised"] if comments else []
    lines.append(sep.join(header))
    lines += [sep.join(fmt(v) for v in (xi, *p)) for xi, p in zip(x, phi)]
    path.write_text("\n".join(lines) + "\n")
    return path


def _sine_file_bridge(x, modes=3):
    phi = _sig6(np.sin(np.outer(x, np.arange(1, modes + 1)) * math.pi / L))
    return ModalBridge(x, phi, FIG1.frequencies[:modes], FIG1.modal_masses[:modes], damping=0.01)


def _close_rows(a, b, rel):
    for key, ref in b.items():
        if key.startswith("max") and isinstance(ref, float):
            assert a[key] == pytest.approx(ref, rel=rel), key


# -- reading ------------------------------------------------------------------------------
@pytest.mark.parametrize("sep, comma", [(",", False), (";", False), (";", True), ("\t", False), ("\t", True)])
def test_reader_takes_fe_exports(tmp_path, sep, comma):
    x = _mesh(0.5)
    phi = np.sin(np.outer(x, [1, 2]) * math.pi / L)
    f = _write(tmp_path / "m.txt", x + 1250.0, phi, sep=sep, decimal_comma=comma,
               header=["Node position", "Mode 1 (4.1 Hz)", "Mode 2"])
    xr, pr = read_modes_csv(f)
    assert xr == pytest.approx(x + 1250.0, abs=1e-2)  # a chainage, 6 digits
    assert pr == pytest.approx(phi, abs=5e-6)


@pytest.mark.parametrize("text, needle", [
    ("1.0,0.0\n2.0,0.5\n", "header"),                                # no header row
    ("x,a\n0,0\n1,0.5\n1,0.7\n2,0.5\n3,0\n", "increase"),            # repeated position
    ("x,a\n0,0\n1,0.5,0.1\n2,0.7\n3,0.5\n4,0\n", "line 3"),          # ragged row
    ("x,a\n0,0\n1,zero\n2,0.7\n3,0.5\n4,0\n", "not a number"),
    ("x,a\n0,0\n1,nan\n2,0.7\n3,0.5\n4,0\n", "finite"),
])
def test_reader_refusals_are_one_line(tmp_path, text, needle):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(InputError) as e:
        read_modes_csv(f)
    assert e.value.field == "bridge.file" and needle in str(e.value) and "\n" not in str(e.value)


def test_too_coarse_a_table_is_refused_by_every_model_alike(tmp_path):
    x = np.linspace(0.0, L, 9)  # 8 intervals: 2.7 per half wave of mode 3
    f = _write(tmp_path / "coarse.csv", x, np.sin(np.outer(x, [1, 2, 3]) * math.pi / L))
    with pytest.raises(InputError) as e:
        ModalBridge.from_csv(f, FIG1.frequencies, FIG1.modal_masses)
    assert e.value.field == "bridge.file" and "mode 3" in e.value.reason and "half wave" in e.value.reason
    ModalBridge.from_csv(f, FIG1.frequencies, FIG1.modal_masses, modes=2)  # mode 3 not kept: read


# -- one interpolant ---------------------------------------------------------------------
@pytest.mark.parametrize("spacing", [1.0, 0.5, 0.1, "graded"])
def test_one_interpolant_for_shapes_slopes_curvatures(spacing):
    """The kernels' table is the file's interpolant itself, and it is accurate as documented."""
    mb = _sine_file_bridge(_mesh(spacing))
    table = shapes.tabulate(mb)
    assert table.error == 0.0 and np.all(np.isin(table.knots, _mesh(spacing)))  # the file's own knots
    x = np.linspace(0.0, L, 4001)
    v, s, c = shapes.quintic_hermite(table.knots, table.phi, table.dphi, table.ddphi, x)
    for a, b in ((v, mb.shapes(x)), (s, mb.shape_slopes(x)), (c, mb.shape_curvatures(x))):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())
    k = np.arange(1, 4) * math.pi / L
    shape_err = np.abs(mb.shapes(x) - FIG1.shapes(x)).max()
    curv_err = (np.abs(mb.shape_curvatures(x) - FIG1.shape_curvatures(x)) / k**2).max()
    assert shape_err < 5e-5 and curv_err < 1e-2  # 8 points per half wave: 3.3e-5 and 7.2e-3 stated


# -- the sine span through every model ---------------------------------------------------------
SPEEDS = np.array([300.0, 415.0]) / 3.6


@pytest.mark.parametrize("spacing", [1.0, 0.1, "graded"])
@pytest.mark.parametrize("model", ["sim", "dim"])
def test_nodal_sine_file_in_sim_and_dim(spacing, model):
    """The issue's refusal: this file ran in moving-loads only. Now every model reads it."""
    veh = eurostar_dim() if model == "dim" else eurostar_sim()
    mb = _sine_file_bridge(_mesh(spacing))
    opts = AnalysisOptions(kinematics="exact")
    for a, b in zip(coupled.sweep_rows(mb, veh, SPEEDS, opts), coupled.sweep_rows(FIG1, veh, SPEEDS, opts)):
        _close_rows(a, b, 2e-4)


@pytest.mark.parametrize("spacing", [1.0, "graded"])
def test_nodal_sine_file_in_moving_loads(spacing):
    from trainbridge.trains.library import hslm_a

    mb = _sine_file_bridge(_mesh(spacing))
    d, a = ml.sweep_maxima(mb, hslm_a(4), SPEEDS, position_m=0.5 * L)
    d0, a0 = ml.sweep_maxima(FIG1, hslm_a(4), SPEEDS, position_m=0.5 * L)
    np.testing.assert_allclose(d, d0, rtol=2e-4)
    np.testing.assert_allclose(a, a0, rtol=2e-4)


def test_nodal_sine_file_unilateral_on_a_rough_rail():
    from trainbridge.track import random_profile

    veh = sim_vehicle([0.0, 3.0, 18.7, 21.7], 150e3, 1800.0, 2500.0, 3.5e6, 1.5e4)
    opts = AnalysisOptions(contact="unilateral", track=random_profile("german-low", seed=3))
    a = U.simulate(_sine_file_bridge(_mesh(1.0)), veh, 100.0, opts)
    b = U.simulate(FIG1, veh, 100.0, opts)
    assert np.abs(a.displacement - b.displacement).max() < 2e-4 * np.abs(b.displacement).max()
    assert np.abs(a.contact_forces - b.contact_forces).max() < 2e-4 * veh.loads.max()


# -- an FE beam exported at its nodes ----------------------------------------------------------
SPANS, MASS, STIFF = [18.0, 24.0], [12000.0, 15000.0], 2.4e10
SUPPORTS = ["pinned", 2.0e9, "pinned"]


def _fe_file(tmp_path, modes=3, elements=36):
    fe = FEBeam(SPANS, MASS, STIFF, SUPPORTS, elements)
    om, vecs = fe.modes(modes)  # mass-normalised: modal mass 1 kg
    phi = vecs[0::2] * 1e3  # a scale of the FE program: modal masses 1e-6 kg... given below
    f = _write(tmp_path / "fe_modes.csv", fe.nodes, _sig6(phi), sep=";")
    mb = ModalBridge.from_csv(f, om / (2 * math.pi), np.full(modes, 1e6), damping=0.02)
    return fe, om, mb


def test_fe_mode_file_moving_loads_against_solve_ivp(tmp_path):
    fe, om, mb = _fe_file(tmp_path)
    train = AxleTrain(positions=[0.0, 3.0, 14.0, 17.0], loads=[170e3] * 4, name="four axles")
    V, x_out = 70.0, 9.0
    t_end = (17.0 + fe.length) / V + 0.3
    t, w_ref, a_ref = fe_moving_loads(SPANS, MASS, STIFF, SUPPORTS, 0.02, train.positions, train.loads, V,
                                      x_out, t_end, modes=3, elements_per_span=36)
    d, a = ml.sweep_maxima(mb, train, [V], position_m=x_out)
    assert d[0] == pytest.approx(np.abs(w_ref).max(), rel=1e-4)
    assert a[0] == pytest.approx(np.abs(a_ref).max(), rel=1e-3)


@pytest.mark.parametrize("model", ["sim", "dim"])
def test_fe_mode_file_sim_dim_against_exact_shapes(tmp_path, model):
    fe, om, mb = _fe_file(tmp_path, elements=48)
    exact = ContinuousBeam(SPANS, MASS, STIFF, supports=SUPPORTS, damping=0.02, modes=3)
    assert om == pytest.approx(exact.omegas, rel=1e-5)  # the FE model is the same beam
    veh = eurostar_dim() if model == "dim" else eurostar_sim()
    x_out = 0.5 * SPANS[0] / fe.length
    opts = AnalysisOptions(kinematics="exact", position=x_out)
    # the two sets of shapes are scaled differently: compare physical maxima only
    a = coupled.sweep_rows(mb.replace(frequencies=exact.frequencies), veh, [80.0], opts)[0]
    b = coupled.sweep_rows(exact, veh, [80.0], opts)[0]
    for key in ("max_displacement", "max_acceleration", "max_contact_force_ratio"):
        assert a[key] == pytest.approx(b[key], rel=5e-4), key


def test_fe_export_example_and_its_documented_accuracy():
    """examples/fe_modes_two_span.toml: the numbers docs/structures.md quotes from it."""
    from pathlib import Path

    from trainbridge.io.case import load_case
    from trainbridge.trains.library import hslm_a

    case = load_case(Path(__file__).resolve().parent.parent / "examples" / "fe_modes_two_span.toml")
    mb = case.bridge
    assert isinstance(mb, ModalBridge) and mb.modes == 4 and mb.length == pytest.approx(42.0)
    assert len(case.trains) == 10 and mb.frequencies[-1] < 30.0
    exact = ContinuousBeam([18.0, 24.0], [12000.0, 15000.0], 2.4e10, supports=["pinned", 2.0e9, "pinned"],
                           damping=0.02, modes=4)
    assert mb.frequencies == pytest.approx(exact.frequencies, rel=2.5e-6)
    v = np.array([150.0, 220.0, 300.0]) / 3.6
    for n in (1, 10):
        d, a = ml.sweep_maxima(mb, hslm_a(n), v, position_m=9.0)
        d0, a0 = ml.sweep_maxima(exact, hslm_a(n), v, position_m=9.0)
        np.testing.assert_allclose(d, d0, rtol=2.0e-5)
        np.testing.assert_allclose(a, a0, rtol=1.2e-4)
