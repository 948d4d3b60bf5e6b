"""Structures beyond one simply supported span: exact continuous-beam modes, tabulated modes.

References, none read from the code under test:
* closed forms of beam vibration (Blevins, "Formulas for natural frequency and
  mode shape", 1979, Table 8-1): clamped-clamped ``cos(bL) cosh(bL) = 1``,
  ``bL = 4.7300``; two equal pinned spans: mode 2 is a pinned-clamped span,
  ``tan(bL) = tanh(bL)``, ``bL = 3.9266``;
* two equal spans under a point load: three-moment equation (Clapeyron),
  support moment ``P a b (L + a) / (4 L^2)``, and the AISC Steel Construction
  Manual beam diagram "two equal spans, concentrated load at centre of one
  span": deflection at the load ``23 P L^3 / (1536 EI)``;
* an independent Hermite finite-element beam (tests/_fe_beam.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _fe_beam import FEBeam, fe_moving_loads

from trainbridge import Bridge, InputError
from trainbridge.io.case import load_case
from trainbridge.structures import (
    ContinuousBeam,
    ModalBridge,
    Structure,
    bridge_from_table,
    read_modes_csv,
)

M, EI = 15000.0, 3.0e10


def _root(f, a, b):
    """Plain bisection of a sign change of ``f`` on ``[a, b]`` (independent of the library)."""
    fa = f(a)
    for _ in range(200):
        c = 0.5 * (a + b)
        if (f(c) > 0) == (fa > 0):
            a, fa = c, f(c)
        else:
            b = c
    return 0.5 * (a + b)


def _mass_and_stiffness(beam, m, EI_, n=300):
    """``int m phi_i phi_j`` and ``int EI phi_i'' phi_j''`` (Gauss-Legendre, ``n`` per span)."""
    xg, wg = np.polynomial.legendre.leggauss(n)
    Mm = Km = 0.0
    for j, (x0, x1) in enumerate(zip(beam.support_positions[:-1], beam.support_positions[1:])):
        x = x0 + 0.5 * (xg + 1) * (x1 - x0)
        w = 0.5 * wg * (x1 - x0)
        x = np.clip(x, x0 + 1e-12, x1 - 1e-12)  # stay inside span j (curvature jumps at supports)
        ph, cu = beam.shapes(x), beam.shape_curvatures(x)
        Mm = Mm + np.einsum("g,gi,gj->ij", w * np.atleast_1d(m)[j % np.size(m)], ph, ph)
        Km = Km + np.einsum("g,gi,gj->ij", w * np.atleast_1d(EI_)[j % np.size(EI_)], cu, cu)
    return Mm, Km


# -- closed forms ---------------------------------------------------------------
def test_two_equal_pinned_spans():
    single = ContinuousBeam([20.0], M, EI, modes=1)
    two = ContinuousBeam([20.0, 20.0], M, EI, modes=2)
    assert two.frequencies[0] == pytest.approx(single.frequencies[0], rel=1e-12)
    ratio = two.frequencies[1] / two.frequencies[0]
    assert ratio == pytest.approx((3.9266 / math.pi) ** 2, rel=5e-5)
    bl = _root(lambda b: math.tan(b) - math.tanh(b), 3.5, 4.5)  # pinned-clamped root, 3.926602...
    assert two.frequencies[1] / two.frequencies[0] == pytest.approx((bl / math.pi) ** 2, rel=1e-12)
    # mode 1 is the single-span sine on both spans, antisymmetric about the middle support
    x = np.linspace(0.0, 40.0, 801)
    np.testing.assert_allclose(two.shapes(x)[:, 0], np.sin(math.pi * x / 20.0), atol=1e-10)
    assert two.sine_span is None and two.length == 40.0
    np.testing.assert_array_equal(two.support_positions, [0.0, 20.0, 40.0])


def test_clamped_clamped_span():
    pinned = ContinuousBeam([20.0], M, EI, modes=1)
    cc = ContinuousBeam([20.0], M, EI, supports=["fixed", "fixed"], modes=3)
    ratio = cc.frequencies[0] / pinned.frequencies[0]
    assert ratio == pytest.approx((4.7300 / math.pi) ** 2, rel=5e-5)
    roots = [_root(lambda b: math.cos(b) * math.cosh(b) - 1.0, a, b)
             for a, b in ((4.0, 5.5), (7.0, 8.5), (10.5, 11.5))]
    np.testing.assert_allclose(cc.frequencies / pinned.frequencies[0],
                               (np.array(roots) / math.pi) ** 2, rtol=1e-12)
    x = np.array([0.0, 20.0])
    np.testing.assert_allclose(cc.shapes(x), 0.0, atol=1e-12)
    np.testing.assert_allclose(cc.shape_slopes(x), 0.0, atol=1e-12)
    # normalisation: max |phi| = 1, mode 1 at midspan (symmetric) positive
    assert cc.shapes(10.0)[0] == pytest.approx(1.0, abs=1e-12)


def test_pinned_single_span_equals_bridge():
    L, m, ei = 25.0, 22000.0, 1.2e10
    c = ContinuousBeam([L], m, ei, damping=0.02, modes=6)
    b = Bridge(span=L, mass_per_length=m, bending_stiffness=ei, damping=0.02, modes=6)
    x = np.linspace(-1.0, L + 1.0, 2001)
    k = 6 * math.pi / L
    np.testing.assert_allclose(c.frequencies, b.frequencies, rtol=1e-9)
    np.testing.assert_allclose(c.omegas, b.omegas, rtol=1e-9)
    np.testing.assert_allclose(c.modal_masses, b.modal_masses, rtol=1e-9)
    np.testing.assert_allclose(c.shapes(x), b.shapes(x), atol=1e-9)
    np.testing.assert_allclose(c.shape_slopes(x), b.shape_slopes(x), atol=1e-9 * k)
    np.testing.assert_allclose(c.shape_curvatures(x), b.shape_curvatures(x), atol=1e-9 * k**2)
    np.testing.assert_array_equal(c.dampings, b.dampings)
    assert c.first_frequency == pytest.approx(b.first_frequency, rel=1e-12)
    assert c.period == pytest.approx(b.period, rel=1e-12)
    assert isinstance(c, Structure)


def test_shapes_vectorised_any_shape():
    c = ContinuousBeam([12.0, 18.0], M, EI, modes=3)
    x = np.linspace(-2.0, 32.0, 24).reshape(2, 3, 4)
    for f in (c.shapes, c.shape_slopes, c.shape_curvatures):
        out = f(x)
        assert out.shape == (2, 3, 4, 3)
        np.testing.assert_array_equal(out.reshape(-1, 3)[(x.ravel() < 0) | (x.ravel() > 30)], 0.0)
    assert c.shapes(5.0).shape == (3,)


# -- orthogonality and the FE reference -------------------------------------------
def test_orthogonality_unequal_spans():
    """int m phi_i phi_j = delta_ij M_i and int EI phi_i'' phi_j'' = delta_ij M_i omega_i^2."""
    spans, m = [14.0, 23.0, 17.0, 9.0], (9000.0, 14000.0, 12000.0, 7000.0)
    ei = (1.5e10, 4e10, 2.5e10, 8e9)
    sup = ["pinned", "pinned", "fixed", "pinned", "fixed"]
    c = ContinuousBeam(spans, m, ei, supports=sup, modes=10)
    Mm, Km = _mass_and_stiffness(c, m, ei)
    d = np.sqrt(np.diag(Mm))
    np.testing.assert_allclose(Mm / np.outer(d, d), np.eye(10), atol=1e-10)
    np.testing.assert_allclose(np.diag(Mm), c.modal_masses, rtol=1e-10)
    np.testing.assert_allclose(np.diag(Km) / np.diag(Mm), c.omegas**2, rtol=1e-9)
    dk = np.sqrt(np.diag(Km))
    np.testing.assert_allclose(Km / np.outer(dk, dk), np.eye(10), atol=1e-9)
    assert np.all(np.diff(c.frequencies) > 0)


def test_fe_eigenvalues_converge_to_exact():
    """Hermite FE frequencies converge from above at order h^4 to the exact ones (none missed)."""
    spans, m, ei = [15.0, 20.0, 15.0], (12000.0, 14000.0, 12000.0), (2e10, 3e10, 2e10)
    sup = ["fixed", "pinned", "pinned", "pinned"]
    c = ContinuousBeam(spans, m, ei, supports=sup, modes=8)
    errs = []
    for ne in (4, 8, 16, 32):
        om, _ = FEBeam(spans, m, ei, sup, ne).modes(8)
        errs.append(om / c.omegas - 1.0)
    errs = np.array(errs)
    assert np.all(errs > 0)  # consistent mass: upper bounds, so no exact root is missed
    order = -np.polyfit(np.log([4, 8, 16, 32]), np.log(errs), 1)[0]
    assert np.all(order > 3.8) and np.all(order < 4.2)
    assert np.max(errs[-1]) < 1e-5


def test_multiple_roots_from_a_fixed_interior_support():
    """A fixed interior support decouples equal spans: double roots, shapes orthogonal."""
    c = ContinuousBeam([20.0, 20.0], M, EI, supports=["pinned", "fixed", "pinned"], modes=6)
    f = c.frequencies
    np.testing.assert_allclose(f[0::2], f[1::2], rtol=1e-12)
    om, _ = FEBeam([20.0, 20.0], M, EI, ["pinned", "fixed", "pinned"], 32).modes(6)
    np.testing.assert_allclose(om, c.omegas, rtol=1e-5)
    Mm, _ = _mass_and_stiffness(c, M, EI)
    d = np.sqrt(np.diag(Mm))
    np.testing.assert_allclose(Mm / np.outer(d, d), np.eye(6), atol=1e-10)


def test_long_high_modes_stay_finite():
    c = ContinuousBeam([30.0, 60.0, 30.0], 20000.0, 5e10, modes=30)
    x = np.linspace(0.0, 120.0, 5001)
    phi = c.shapes(x)
    assert np.all(np.isfinite(phi)) and np.max(np.abs(phi)) == pytest.approx(1.0, abs=1e-6)
    om, _ = FEBeam([30.0, 60.0, 30.0], 20000.0, 5e10, None, 40).modes(30)
    err = om / c.omegas - 1.0  # FE upper bounds (up to the FE eigensolver's rounding, ~1e-7)
    assert np.all(err > -1e-7) and np.all(err < 2e-3)
    Mm, Km = _mass_and_stiffness(c, 20000.0, 5e10, n=200)  # Rayleigh quotients of the exact shapes
    np.testing.assert_allclose(np.diag(Km) / np.diag(Mm), c.omegas**2, rtol=1e-12)


# -- statics ----------------------------------------------------------------------
@pytest.mark.parametrize("a", [3.0, 10.0, 16.5])
def test_two_span_point_load_three_moment(a):
    L, P = 20.0, 1.0
    c = ContinuousBeam([L, L], M, EI)
    b = L - a
    MB = P * a * b * (L + a) / (4 * L**2)  # hogging support moment (Clapeyron)
    x1 = np.linspace(0.0, L, 41)
    ss = np.where(x1 <= a, P * b * x1 * (L**2 - b**2 - x1**2),
                  P * a * (L - x1) * (L**2 - a**2 - (L - x1) ** 2)) / (6 * EI * L)
    w1 = ss - MB * x1 * (L**2 - x1**2) / (6 * EI * L)
    np.testing.assert_allclose(c.influence_deflection(x1, a), w1, rtol=1e-10, atol=1e-22)
    u = np.linspace(0.0, L, 41)  # span 2, measured from the far end support
    w2 = -MB * u * (L**2 - u**2) / (6 * EI * L)
    np.testing.assert_allclose(c.influence_deflection(2 * L - u, a), w2, rtol=1e-10, atol=1e-22)


def test_two_span_aisc_and_clamped_midspan():
    L, P = 20.0, 2.0e5
    c = ContinuousBeam([L, L], M, EI)
    w = P * c.influence_deflection(L / 2, L / 2)
    assert w == pytest.approx(23 * P * L**3 / (1536 * EI), rel=1e-12)
    cc = ContinuousBeam([L], M, EI, supports=["fixed", "fixed"])
    assert cc.influence_deflection(L / 2, L / 2) == pytest.approx(L**3 / (192 * EI), rel=1e-12)
    b = Bridge(span=L, mass_per_length=M, bending_stiffness=EI)
    ss = ContinuousBeam([L], M, EI)
    w = ss.influence_deflection(L / 2, L / 2)
    assert w == pytest.approx(b.static_midspan_deflection(1.0), rel=1e-12)


def test_influence_line_against_fe_statics_and_reciprocity():
    spans, m, ei = [15.0, 20.0, 15.0], 12000.0, (2e10, 3e10, 2e10)
    sup = ["fixed", "pinned", "pinned", "pinned"]
    c = ContinuousBeam(spans, m, ei, supports=sup)
    fe = FEBeam(spans, m, ei, sup, 20)  # loads at nodes: FE statics are exact at the nodes
    K = fe.K
    nodes = fe.nodes
    loads = [7, 23, 41]  # node indices inside spans 1, 2 and 3
    for n in loads:
        f = np.zeros(fe.ndof)
        f[2 * n] = 1.0
        u = np.zeros(fe.ndof)
        u[fe.free] = np.linalg.solve(K, f[fe.free])
        w = c.influence_deflection(nodes, nodes[n])
        np.testing.assert_allclose(w, u[0::2], rtol=1e-9, atol=1e-20)
    x = np.linspace(0.0, 50.0, 37)
    G = c.influence_deflection(x[:, None], x[None, :])
    np.testing.assert_allclose(G, G.T, atol=1e-12 * np.max(np.abs(G)))
    assert c.influence_deflection(-1.0, 10.0) == 0.0 and c.influence_deflection(10.0, 51.0) == 0.0


def test_mass_per_length_at():
    c = ContinuousBeam([10.0, 5.0], (1000.0, 2000.0), EI)
    m = c.mass_per_length_at([-1.0, 3.0, 12.0, 16.0])
    np.testing.assert_array_equal(m, [0.0, 1000.0, 2000.0, 0.0])
    assert c.total_mass == 20000.0


# -- tabulated modes --------------------------------------------------------------
def _write_sine_modes(path, L, modes, n=801, offset=0.0):
    x = np.linspace(0.0, L, n)
    k = np.arange(1, modes + 1) * math.pi / L
    phi = np.sin(np.outer(x, k))
    rows = ["position," + ",".join(f"mode_{i + 1}" for i in range(modes))]
    rows += [",".join(f"{v:.17g}" for v in (xi + offset, *p)) for xi, p in zip(x, phi)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_modes_csv_round_trip_equals_bridge(tmp_path):
    L, m, n0 = 25.0, 22000.0, 6.0
    b = Bridge(span=L, mass_per_length=m, frequency=n0, damping=0.01, modes=3)
    f = _write_sine_modes(tmp_path / "modes.csv", L, 3, offset=100.0)  # chainage 100 m .. 125 m
    mb = ModalBridge.from_csv(f, b.frequencies, b.modal_masses, damping=0.01)
    assert mb.length == pytest.approx(L, rel=1e-15) and mb.sine_span is None
    x = np.linspace(-1.0, L + 1.0, 1003)
    h, k = L / 800, 3 * math.pi / L
    # cubic spline: O(h^4) in the shapes, O(h^3) in slopes, O(h^2) in curvatures
    np.testing.assert_allclose(mb.shapes(x), b.shapes(x), atol=(h * k) ** 4)
    np.testing.assert_allclose(mb.shape_slopes(x), b.shape_slopes(x), atol=k * (h * k) ** 3)
    np.testing.assert_allclose(
        mb.shape_curvatures(x), b.shape_curvatures(x), atol=k**2 * (h * k) ** 2
    )
    np.testing.assert_allclose(mb.frequencies, b.frequencies, rtol=1e-15)
    np.testing.assert_allclose(mb.modal_masses, b.modal_masses, rtol=1e-15)
    np.testing.assert_allclose(mb.support_positions, [0.0, L])
    # truncated modal sum below the exact static deflection, close with 3 modes (1/81 + 1/625 ...)
    exact = b.static_midspan_deflection(1.0)
    w = mb.influence_deflection(L / 2, L / 2)
    assert w < exact and w == pytest.approx(exact * (1 + 1 / 81) * 96 / math.pi**4, rel=1e-6)
    assert isinstance(mb, Structure)
    two = mb.replace(modes=2)
    assert two.modes == 2 and two.shapes(3.0).shape == (2,)


def test_modes_case_file_and_continuous_case_file(tmp_path, write_case):
    _write_sine_modes(tmp_path / "modes.csv", 20.0, 2)
    ref = Bridge(span=20.0, mass_per_length=10000.0, frequency=5.0, modes=2)
    c = load_case(write_case(f"""
        [bridge]
        type = "modes"
        file = "modes.csv"
        frequencies = [{ref.frequencies[0]}, {ref.frequencies[1]}]
        modal_masses = [1.0e5, 1.0e5]
        damping = 0.02
        [train]
        name = "hslm-a1"
        [speeds]
        values = [300.0]
        """))
    assert isinstance(c.bridge, ModalBridge) and c.bridge.modes == 2
    assert c.bridge_with_damping(0.03).damping == 0.03
    c = load_case(write_case("""
        [bridge]
        type = "continuous"
        spans = [15.0, 20.0, 15.0]
        mass_per_length = 12000.0
        bending_stiffness = 2.0e10
        supports = ["pinned", "pinned", "pinned", "pinned"]
        damping = 0.02
        modes = 6
        [train]
        name = "hslm-a1"
        [speeds]
        values = [300.0]
        """))
    assert isinstance(c.bridge, ContinuousBeam) and c.bridge.modes == 6 and c.bridge.length == 50.0
    assert c.bridge_params["type"] == "continuous"


def test_check_may_omit_damping_for_every_type(write_case):
    c = load_case(write_case("""
        [bridge]
        type = "continuous"
        spans = [15.0, 20.0]
        mass_per_length = 12000.0
        bending_stiffness = 2.0e10
        """), command="check")
    assert c.bridge is None
    assert isinstance(c.bridge_with_damping(0.01), ContinuousBeam)


# -- bad input ----------------------------------------------------------------------
CONT = {"type": "continuous", "spans": [15.0, 20.0], "mass_per_length": 12000.0,
        "bending_stiffness": 2.0e10, "damping": 0.02}


@pytest.mark.parametrize(
    "change, field",
    [
        ({"spans": []}, "bridge.spans"),
        ({"spans": 15.0}, "bridge.spans"),
        ({"spans": [15.0, -2.0]}, "bridge.spans"),
        ({"spans": [15.0, 0.0]}, "bridge.spans"),
        ({"spans": [15.0, "x"]}, "bridge.spans"),
        ({"bending_stiffness": 0.0}, "bridge.bending_stiffness"),
        ({"bending_stiffness": [2e10, -1.0]}, "bridge.bending_stiffness"),
        ({"bending_stiffness": [2e10, 2e10, 2e10]}, "bridge.bending_stiffness"),
        ({"mass_per_length": -1.0}, "bridge.mass_per_length"),
        ({"mass_per_length": [1.0]}, "bridge.mass_per_length"),
        ({"supports": ["pinned", "pinned"]}, "bridge.supports"),
        ({"supports": ["pinned", "roller", "pinned"]}, "bridge.supports[1]"),
        ({"supports": ["pinned", 0.0, "pinned"]}, "bridge.supports[1]"),
        ({"supports": ["pinned", "pinned", -1.2e9]}, "bridge.supports[2]"),
        ({"supports": [float("nan"), "pinned", "pinned"]}, "bridge.supports[0]"),
        ({"supports": ["pinned", float("inf"), "pinned"]}, "bridge.supports[1]"),
        ({"supports": ["pinned", True, "pinned"]}, "bridge.supports"),
        ({"supports": ["pinned", [1e9], "pinned"]}, "bridge.supports"),
        ({"supports": "pinned"}, "bridge.supports"),
        ({"damping": 1.5}, "bridge.damping"),
        ({"damping": [0.01, 0.02]}, "bridge.damping"),
        ({"modes": 0}, "bridge.modes"),
        ({"span": 20.0}, "bridge.span"),
        ({"type": "arch"}, "bridge.type"),
    ],
)
def test_bad_continuous_input_named(change, field):
    with pytest.raises(InputError) as e:
        bridge_from_table({**CONT, **change})
    assert e.value.field == field
    assert "\n" not in str(e.value)


def test_missing_continuous_key_named():
    for k in ("spans", "mass_per_length", "bending_stiffness"):
        t = dict(CONT)
        del t[k]
        with pytest.raises(InputError) as e:
            bridge_from_table(t)
        assert e.value.field == f"bridge.{k}"


GOOD = "position,mode_1,mode_2\n0,0,0\n1,0.5,0.8\n2,1,0\n3,0.5,-0.8\n4,0,0\n"


@pytest.mark.parametrize(
    "text, change, field",
    [
        (None, {}, "bridge.file"),  # missing file
        ("position,mode_1,mode_2\n0,0,0\n2,0.5,0.8\n1,1,0\n3,0.5,-0.8\n4,0,0\n", {}, "bridge.file"),
        ("position,mode_1,mode_2\n0,0,0\n1,0.5,0.8\n1,1,0\n3,0.5,-0.8\n4,0,0\n", {}, "bridge.file"),
        (GOOD.replace("0.5,0.8", "0.5,abc"), {}, "bridge.file"),
        (GOOD.replace("0.5,0.8", "0.5,nan"), {}, "bridge.file"),
        (GOOD.replace("2,1,0", "2,1"), {}, "bridge.file"),
        (GOOD.replace("position", "x"), {}, "bridge.file"),
        ("", {}, "bridge.file"),
        (GOOD, {"frequencies": [3.0]}, "bridge.frequencies"),
        (GOOD, {"frequencies": [3.0, -4.0]}, "bridge.frequencies"),
        (GOOD, {"frequencies": [5.0, 4.0]}, "bridge.frequencies"),
        (GOOD, {"modal_masses": [1e5, 1e5, 1e5]}, "bridge.modal_masses"),
        (GOOD, {"modal_masses": [1e5, 0.0]}, "bridge.modal_masses"),
        (GOOD, {"modes": 3}, "bridge.modes"),
        (GOOD, {"file": 3}, "bridge.file"),
        (GOOD, {"spans": [3.0]}, "bridge.spans"),
    ],
)
def test_bad_modes_input_named(tmp_path, text, change, field):
    if text is not None:
        (tmp_path / "m.csv").write_text(text)
    t = {"type": "modes", "file": "m.csv", "frequencies": [3.0, 4.0],
         "modal_masses": [1e5, 1e5], "damping": 0.01, **change}
    with pytest.raises(InputError) as e:
        bridge_from_table(t, tmp_path)
    assert e.value.field == field
    assert "\n" not in str(e.value)


def test_read_modes_csv_skips_comments(tmp_path):
    p = tmp_path / "m.csv"
    p.write_text("# exported\n" + GOOD + "\n")
    x, phi = read_modes_csv(p)
    np.testing.assert_array_equal(x, [0, 1, 2, 3, 4])
    assert phi.shape == (5, 2)


def test_cli_names_the_field(tmp_path, write_case):
    from _cli import run_trainbridge

    case = write_case("""
        [bridge]
        type = "continuous"
        spans = [15.0, 20.0]
        mass_per_length = 12000.0
        bending_stiffness = 2.0e10
        supports = ["pinned", "pinned"]
        damping = 0.02
        [train]
        name = "hslm-a1"
        [speeds]
        values = [300.0]
        """)
    r = run_trainbridge("run", str(case))
    assert r.returncode == 2
    assert "bridge.supports" in r.stderr and "Traceback" not in r.stderr


# -- the FE moving-load helper itself ------------------------------------------------
def test_fe_moving_loads_matches_sine_modal_reference():
    """On one pinned span the FE helper agrees with the sine-mode DOP853 reference."""
    from types import SimpleNamespace

    from _modal_reference import modal_ivp

    L, m, ei, v = 20.0, 10000.0, 1.0e10, 60.0
    b = Bridge(span=L, mass_per_length=m, bending_stiffness=ei, damping=0.02, modes=2)
    train = SimpleNamespace(positions=np.array([0.0, 3.0, 17.0]), loads=np.full(3, 1.7e5))
    t_end = (17.0 + L) / v + 0.3
    t = np.linspace(0.0, t_end, 601)
    q, _, qdd = modal_ivp(b, train, v, t)
    phi = b.shapes(L / 2)
    ts, w, a = fe_moving_loads([L], m, ei, None, [0.02, 0.02], train.positions, train.loads, v,
                               L / 2, t_end, elements_per_span=20, t_eval=t)
    np.testing.assert_allclose(ts, t)
    np.testing.assert_allclose(w, q @ phi, atol=2e-5 * np.max(np.abs(q @ phi)))
    np.testing.assert_allclose(a, qdd @ phi, atol=2e-4 * np.max(np.abs(qdd @ phi)))
