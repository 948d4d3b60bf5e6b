"""Elastic supports (a vertical spring stiffness in ``supports``) of a continuous beam.

Independent references:
* an FE Hermite beam with the springs on its vertical DOFs (``tests/_fe_beam.py``), whose
  frequencies converge to the exact ones from above;
* limits: a very stiff spring is a pinned support, a very soft one a free end (pinned-free span:
  ``tan(lambda L) = tanh(lambda L)``, roots 3.9266, 7.0686, 10.2102, plus a rigid rotation at
  ``omega^2 = 3 k / (m L)``);
* statics: two spans ``L`` on a middle spring ``k``, i.e. a simply supported beam ``2 L``
  propped at its centre: under a load ``P`` at the centre ``w = P f / (1 + k f)``,
  ``f = (2L)^3 / (48 EI)``; under a load at the middle of the first span the centre deflection is
  ``11 P L^3 / (96 EI) / (1 + k f)`` (Maxwell, with ``P x (3 l^2 - 4 x^2) / (48 EI)``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _fe_beam import FEBeam
from scipy.optimize import brentq

from trainbridge.errors import InputError
from trainbridge.structures.continuous import ContinuousBeam, _dynamic_coefficients, _element
from trainbridge.structures.factory import bridge_from_table

L, M, EI = 20.0, 15000.0, 3.0e10


@pytest.mark.parametrize("spans, m, ei, supports", [
    ([20.0, 24.0, 20.0], [12000.0, 14000.0, 12000.0], [2.0e10, 2.5e10, 2.0e10],
     ["pinned", 1.2e9, 1.2e9, "pinned"]),
    ([20.0, 24.0], 15000.0, 3.0e10, [5e8, "pinned", 2e9]),
    ([20.0, 20.0, 20.0], 15000.0, 3.0e10, ["fixed", 1e9, 4e8, "pinned"]),
    ([25.0], 15000.0, 3.0e10, [1e8, 3e8]),  # floating on two springs: two rigid modes
])
def test_spring_modes_against_fe_beam(spans, m, ei, supports):
    exact = ContinuousBeam(spans, m, ei, supports=supports, modes=6)
    errs = []
    for ne in (16, 32):
        om, _ = FEBeam(spans, m, ei, supports, ne).modes(6)
        errs.append(om / exact.omegas - 1.0)
    assert np.all(errs[1] >= -1e-9)  # FE frequencies are upper bounds: no root missed
    assert np.max(errs[1]) < 5e-5  # up to lambda L ~ 17 with 32 elements
    order = np.log2(errs[0] / errs[1])  # Hermite elements: frequencies converge at order 4
    assert np.all((order > 3.7) & (order < 4.3)), order


def test_spring_shapes_against_fe_beam():
    spans, m, sup = [20.0, 24.0, 20.0], [12000.0, 14000.0, 12000.0], ["pinned", 1.2e9, 1.2e9, "pinned"]
    exact = ContinuousBeam(spans, m, 2.2e10, supports=sup, modes=4)
    fe = FEBeam(spans, m, 2.2e10, sup, 48)
    _, vecs = fe.modes(4)
    x = np.linspace(0.0, exact.length, 641)
    ph = fe.interpolate(vecs, x)
    ex = exact.shapes(x)
    for i in range(4):
        a = ph[:, i] * (ex[:, i] @ ph[:, i]) / (ph[:, i] @ ph[:, i])
        assert np.max(np.abs(a - ex[:, i])) < 1e-5
    # the springs move: the shapes do not vanish there
    assert np.all(np.abs(exact.shapes(np.array([20.0, 44.0]))).max(axis=1) > 1e-2)
    # modal masses: quadrature of the FE-interpolated shapes, exact ones scaled alike
    w = np.where(x <= 20.0, 12000.0, np.where(x <= 44.0, 14000.0, 12000.0))
    mm = np.trapezoid(w[:, None] * ex**2, x, axis=0)
    assert mm == pytest.approx(exact.modal_masses, rel=1e-4)


def test_dynamic_stiffness_against_condensed_fe():
    """The exact 4x4 span stiffness equals a fine FE span condensed to its end DOFs."""
    fe = FEBeam([L], M, EI, None, 200)
    n = fe.nodes.size
    K = np.zeros((2 * n, 2 * n))
    Mm = np.zeros_like(K)
    for e in range(n - 1):
        h = fe.nodes[e + 1] - fe.nodes[e]
        ke = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                   [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
        me = M * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                     [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += ke
        Mm[2 * e:2 * e + 4, 2 * e:2 * e + 4] += me
    b = [0, 1, 2 * n - 2, 2 * n - 1]
    i = [k for k in range(2 * n) if k not in b]
    for lam in (0.01, 0.5, 2.0, 6.0, 9.0):
        om = (lam / L) ** 2 * math.sqrt(EI / M)
        D = K - om**2 * Mm
        S = D[np.ix_(b, b)] - D[np.ix_(b, i)] @ np.linalg.solve(D[np.ix_(i, i)], D[np.ix_(i, b)])
        ex = _element(_dynamic_coefficients(np.array(lam)), EI, L)
        assert np.max(np.abs(S - ex)) < 1e-6 * np.max(np.abs(ex)), lam


def test_very_stiff_spring_tends_to_pinned():
    pinned = ContinuousBeam([L, 1.3 * L], M, EI, modes=5)
    errs = [np.max(np.abs(ContinuousBeam([L, 1.3 * L], M, EI, supports=["pinned", k, "pinned"],
                                         modes=5).frequencies / pinned.frequencies - 1.0))
            for k in (1e13, 1e14, 1e15)]
    assert errs[2] < 1e-6
    assert errs[0] / errs[1] == pytest.approx(10.0, rel=0.05)  # the error falls as 1 / k
    x = np.linspace(0.0, 2.3 * L, 301)
    stiff = ContinuousBeam([L, 1.3 * L], M, EI, supports=["pinned", 1e16, "pinned"], modes=5)
    assert np.max(np.abs(stiff.shapes(x) - pinned.shapes(x))) < 1e-6


def test_very_soft_spring_tends_to_a_free_end():
    roots = [brentq(lambda z: math.tan(z) - math.tanh(z), a, a + 0.9) for a in (3.5, 6.7, 9.8)]
    free = np.array([(z / L) ** 2 * math.sqrt(EI / M) / (2 * math.pi) for z in roots])
    for k in (1e3, 1e1):  # N/m, against EI / L^3 = 4e6 N/m
        b = ContinuousBeam([L], M, EI, supports=["pinned", k], modes=4)
        assert b.frequencies[0] == pytest.approx(math.sqrt(3 * k / (M * L)) / (2 * math.pi), rel=1e-5)
        assert b.frequencies[1:] == pytest.approx(free, rel=1e-5)
        x = np.linspace(0.0, L, 11)
        assert b.shapes(x)[:, 0] == pytest.approx(x / L, abs=1e-5)  # the rigid rotation, peak at the end


@pytest.mark.parametrize("k", [1e8, 1.2e9, 1e10])
def test_static_deflection_on_a_middle_spring(k):
    b = ContinuousBeam([L, L], M, EI, supports=["pinned", k, "pinned"], modes=2)
    f = (2 * L) ** 3 / (48 * EI)
    assert b.influence_deflection(L, L) == pytest.approx(f / (1 + k * f), rel=1e-12)
    assert b.influence_deflection(L, L / 2) == pytest.approx(11 * L**3 / (96 * EI) / (1 + k * f), rel=1e-12)
    # reciprocity and the FE statics at the nodes (exact for Hermite elements under nodal loads)
    fe = FEBeam([L, L], M, EI, ["pinned", k, "pinned"], 8)
    F = np.zeros(fe.ndof)
    F[2 * 3] = 1.0  # a unit load at x = 7.5 m
    u = np.zeros(fe.ndof)
    u[fe.free] = np.linalg.solve(fe.K, F[fe.free])
    xs = fe.nodes
    assert b.influence_deflection(xs, 7.5) == pytest.approx(u[0::2], rel=1e-10, abs=1e-12 * u.max())
    assert b.influence_deflection(7.5, xs) == pytest.approx(u[0::2], rel=1e-10, abs=1e-12 * u.max())


def test_springs_in_a_bridge_table():
    b = bridge_from_table({"type": "continuous", "spans": [20.0, 24.0, 20.0], "mass_per_length": 12000.0,
                           "bending_stiffness": 2e10, "supports": ["pinned", 1.2e9, 1200000000, "Pinned"],
                           "damping": 0.02,
                           "modes": 3})
    assert b.supports == ("pinned", 1.2e9, 1.2e9, "pinned")
    with pytest.raises(InputError) as e:
        bridge_from_table({"type": "continuous", "spans": [20.0], "mass_per_length": 12000.0,
                           "bending_stiffness": 2e10, "supports": ["pinned", -5.0], "damping": 0.02})
    assert e.value.field == "bridge.supports[1]" and "N/m" in e.value.reason
