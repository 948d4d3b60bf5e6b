"""Travelling loads on structures whose modes are not sines: the general exact-in-time path.

References
----------
* the sine closed form (Frýba 1972, ch. 1), reached through the general path by a structure
  that gives the same sines as plain numpy functions (``sine_span`` None);
* exact Euler-Bernoulli modes written here: a clamped-clamped span (``cos bL cosh bL = 1``,
  bL = 4.7300, 7.8532, ...) and two equal pinned spans (antisymmetric: the single span's
  sines; symmetric: ``tan bl = tanh bl``, bl = 3.9266, ...), Clough & Penzien, *Dynamics of
  structures*, ch. 18 / Blevins, *Formulas for natural frequency and mode shape*, table 8-1;
* the modal equations with these shapes integrated by DOP853 (tests/_modal_reference.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _modal_reference import modal_ivp
from scipy.optimize import brentq

from trainbridge import AxleTrain, Bridge
from trainbridge.solvers import moving_loads as ml
from trainbridge.structures.protocol import StructureBase
from trainbridge.trains.library import hslm_a


class SineShapes(StructureBase):
    """The simply supported span's modes as plain numpy functions, through the general path."""

    def __init__(self, bridge):
        self.b = bridge
        for key in ("length", "modes", "frequencies", "omegas", "dampings", "modal_masses",
                    "first_frequency", "period", "support_positions"):
            setattr(self, key, getattr(bridge, key))
        self.sine_span = None

    def _k(self):
        return np.arange(1, self.modes + 1) * math.pi / self.length

    def _mask(self, x, v):
        x = np.asarray(x, float)
        return np.where(((x >= 0) & (x <= self.length))[..., None], v, 0.0)

    def shapes(self, x):
        x = np.asarray(x, float)
        return self._mask(x, np.sin(x[..., None] * self._k()))

    def shape_slopes(self, x):
        x = np.asarray(x, float)
        return self._mask(x, self._k() * np.cos(x[..., None] * self._k()))

    def shape_curvatures(self, x):
        x = np.asarray(x, float)
        return self._mask(x, -self._k() ** 2 * np.sin(x[..., None] * self._k()))


class _BeamModes(StructureBase):
    """Common protocol part: frequencies from ``beta`` roots, modal masses by quadrature."""

    def __init__(self, length, mass, stiffness, betas, damping, supports):
        self.length = float(length)
        self.m = mass
        self.betas = np.asarray(betas, float)
        self.modes = self.betas.size
        self.omegas = self.betas**2 * math.sqrt(stiffness / mass)
        self.frequencies = self.omegas / (2 * math.pi)
        self.first_frequency = float(self.frequencies[0])
        self.period = 1.0 / self.first_frequency
        self.dampings = np.full(self.modes, damping)
        self.support_positions = np.asarray(supports, float)
        self.sine_span = None
        x = np.linspace(0.0, self.length, 20001)
        self.modal_masses = mass * np.trapezoid(self._phi(x, 0) ** 2, x, axis=0)

    def _out(self, x, v):
        return np.where(((x >= 0) & (x <= self.length))[..., None], v, 0.0)

    def shapes(self, x):
        x = np.asarray(x, float)
        return self._out(x, self._phi(x, 0))

    def shape_slopes(self, x):
        x = np.asarray(x, float)
        return self._out(x, self._phi(x, 1))

    def shape_curvatures(self, x):
        x = np.asarray(x, float)
        return self._out(x, self._phi(x, 2))


class ClampedBeam(_BeamModes):
    """A clamped-clamped span, exact Euler-Bernoulli modes."""

    def __init__(self, length, mass, stiffness, modes, damping):
        roots = [brentq(lambda b: math.cos(b) * math.cosh(b) - 1.0, j * math.pi, (j + 1) * math.pi)
                 for j in range(1, modes + 1)]
        super().__init__(length, mass, stiffness, np.array(roots) / length, damping, [0.0, length])

    def _phi(self, x, der):
        b = self.betas
        bx = np.clip(np.asarray(x, float), 0.0, self.length)[..., None] * b
        s = (np.cosh(b * self.length) - np.cos(b * self.length)) / (
            np.sinh(b * self.length) - np.sin(b * self.length))
        # derivatives of cosh - cos - s (sinh - sin)
        if der == 0:
            v = (np.cosh(bx) - np.cos(bx)) - s * (np.sinh(bx) - np.sin(bx))
        elif der == 1:
            v = (np.sinh(bx) + np.sin(bx)) - s * (np.cosh(bx) - np.cos(bx))
        else:
            v = (np.cosh(bx) + np.cos(bx)) - s * (np.sinh(bx) + np.sin(bx))
        return b**der * v


class TwoSpans(_BeamModes):
    """Two equal pinned spans ``l``, exact modes: antisymmetric (sines) and symmetric (tan = tanh)."""

    def __init__(self, span, mass, stiffness, modes, damping):
        anti = [(j + 1) * math.pi for j in range(modes)]
        sym = [brentq(lambda b: math.tan(b) - math.tanh(b), j * math.pi + 0.1,
                      j * math.pi + math.pi / 2 - 1e-9) for j in range(1, modes + 1)]
        kinds = sorted([(b, "a") for b in anti] + [(b, "s") for b in sym])[:modes]
        self.l = float(span)
        self.kinds = [k for _, k in kinds]
        super().__init__(2 * span, mass, stiffness, np.array([b for b, _ in kinds]) / span,
                         damping, [0.0, span, 2 * span])

    def _phi(self, x, der):
        x = np.clip(np.asarray(x, float), 0.0, self.length)[..., None]
        b = self.betas
        anti = np.array([k == "a" for k in self.kinds])
        left = x <= self.l
        u = b * np.where(left, x, 2 * self.l - x)  # the second span mirrors the first
        r = np.sin(b * self.l) / np.sinh(b * self.l)
        if der == 0:
            sym, asym = np.sin(u) - r * np.sinh(u), np.sin(b * x)
        elif der == 1:
            sym, asym = np.cos(u) - r * np.cosh(u), np.cos(b * x)
        else:
            sym, asym = -np.sin(u) - r * np.sinh(u), -np.sin(b * x)
        sym = sym * np.where(left, 1.0, (-1.0) ** der)
        return b**der * np.where(anti, asym, sym)


def test_beam_modes_written_here_have_their_textbook_frequencies():
    """Clamped-clamped n1 = (4.7300/pi)^2 n_pinned; two pinned spans n2/n1 = (3.9266/pi)^2."""
    EI, m, L = 2e10, 15000.0, 20.0
    pinned = math.pi / (2 * L**2) * math.sqrt(EI / m)
    assert ClampedBeam(L, m, EI, 3, 0.01).first_frequency == pytest.approx(
        (4.7300 / math.pi) ** 2 * pinned, rel=1e-4)
    two = TwoSpans(L, m, EI, 3, 0.01)
    assert two.first_frequency == pytest.approx(pinned, rel=1e-12)
    assert two.frequencies[1] / two.frequencies[0] == pytest.approx((3.9266 / math.pi) ** 2, rel=1e-4)
    # mass orthogonality of the shapes (exact modes)
    x = np.linspace(0, two.length, 40001)
    phi = two.shapes(x)
    gram = m * np.trapezoid(phi[:, :, None] * phi[:, None, :], x, axis=0)
    assert np.abs(gram - np.diag(np.diag(gram))).max() < 1e-6 * gram.max()


@pytest.mark.parametrize("modes", [1, 3])
def test_sines_through_the_general_path_reproduce_the_closed_form_over_an_envelope(modes):
    """HSLM-A4 and A9, 100-420 km/h every 8 km/h: the general path on numpy sines equals the
    closed-form recurrence (itself checked against DOP853 in test_moving_loads.py) to 5e-6
    (forcing bound 1e-7 of the forcing, amplified near resonance)."""
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=modes)
    g = SineShapes(b)
    v = np.arange(100.0, 420.1, 8.0) / 3.6
    for n in (4, 9):
        d, a = ml.sweep_maxima(b, hslm_a(n), v)
        dg, ag = ml.sweep_maxima(g, hslm_a(n), v)
        assert np.abs(dg / d - 1).max() < 5e-6
        assert np.abs(ag / a - 1).max() < 5e-6


@pytest.mark.slow
@pytest.mark.parametrize("make", [
    lambda: ClampedBeam(20.0, 15000.0, 2e10, 3, 0.015),
    lambda: TwoSpans(15.0, 12000.0, 1.2e10, 4, 0.02),
])
def test_non_sine_structures_against_dop853(make):
    """Clamped span and two-span deck, off-centre output points, two speeds: history and
    maxima of the general path against the modal equations integrated by DOP853."""
    s = make()
    tr = AxleTrain("t", [0.0, 2.5, 15.0, 17.5, 26.0], [170e3, 170e3, 150e3, 150e3, 190e3])
    for kmh, frac in ((160.0, 0.3), (390.0, 0.8)):
        V, x = kmh / 3.6, frac * s.length
        t_end = ml.analysis_duration(s, tr, V)
        n = 400
        tg = np.linspace(0.0, t_end, n + 1)
        dense = np.arange(0.0, t_end, 5e-5)
        q, _, qdd = modal_ivp(s, tr, V, np.concatenate([tg, dense]))
        phi = s.shapes(np.array([x]))[0]
        w_ref, a_ref = q @ phi, qdd @ phi
        d, a = ml.sweep_maxima(s, tr, [V], position_m=x)
        # the reference is sampled every 50 us: it may only be below the exact maxima
        d_ref, acc_ref = np.abs(w_ref).max(), np.abs(a_ref).max()
        assert d_ref * (1 - 1e-6) <= d[0] <= d_ref * (1 + 1e-4)
        assert acc_ref * (1 - 1e-6) <= a[0] <= acc_ref * (1 + 2e-3)
        w, acc = ml.response(s, tr, V, tg, x)
        assert np.abs(w - w_ref[: n + 1]).max() < 1e-6 * np.abs(w).max()
        assert np.abs(acc[1:] - a_ref[1 : n + 1]).max() < 1e-5 * np.abs(acc).max()


@pytest.mark.slow
def test_general_path_converges_at_sixth_order_as_the_step_halves():
    """Quintic Hermite forcing: the history error against DOP853 falls ~64x per halving of h (down
    to the reference's own error, about 2e-11 here)."""
    s = TwoSpans(15.0, 12000.0, 1.2e10, 3, 0.02)
    tr = AxleTrain("t", [0.0, 2.5, 15.0, 17.5], [170e3, 170e3, 150e3, 150e3])
    V, x = 300 / 3.6, 0.4 * s.length
    k = ml._get_general_kernels()
    table = ml.shape_table(s)
    t_end = ml.analysis_duration(s, tr, V)
    phi = s.shapes(np.array([x]))[0]
    n_out = 25
    tg = np.linspace(0.0, t_end, n_out + 1)
    q, _, _ = modal_ivp(s, tr, V, tg)
    ref = q @ phi
    errors = []
    for sub in (1, 2, 4, 8):
        rec = np.zeros((n_out + 1, 2))
        k.general_passage(V, tr.positions.astype(float), tr.loads.astype(float), s.omegas,
                          s.dampings, np.ascontiguousarray(phi[None, :]), 1, *table.arrays(), t_end,
                          n_out * sub, sub, rec, np.zeros(5))
        errors.append(np.abs(rec[:, 0] - ref).max() / np.abs(ref).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert errors[0] > 1e-6  # the coarsest step is really coarse
    # 2^6 = 64 once asymptotic (measured 32, 79, 34 down to the reference's floor); cubic: 16
    assert np.all(ratios > 25.0) and ratios.max() > 50.0, (errors, ratios)
    assert errors[-1] < 1e-10, errors


def _windowed_exact_maxima(b, train, V, dt=20e-6):
    """Closed form sampled every ``dt`` around each candidate peak of a 16-per-period scan.

    The scan's own sampling error is below 1 - cos(pi/16) = 1.9 %, so every sample within 3 %
    of the scanned maximum is a candidate; the maximum is then that of the fine samples
    (an estimate that can only be below the exact maximum, by (2 pi f dt)^2/8 < 1e-5 here).
    """
    t_end = ml.analysis_duration(b, train, V)
    step = 1.0 / (16 * ml.highest_frequency(b, V))
    tc = np.linspace(0.0, t_end, int(math.ceil(t_end / step)) + 1)
    coarse = [np.abs(y) for y in ml.response(b, train, V, tc)]
    fine = []
    for kind, y in enumerate(coarse):
        near = np.flatnonzero(y >= 0.97 * y.max())
        times = np.unique(np.concatenate(
            [np.arange(tc[max(p - 1, 0)], tc[min(p + 1, tc.size - 1)], dt) for p in near]))
        fine.append(max(np.abs(ml.response(b, train, V, times)[kind]).max(), y.max()))
    return fine


@pytest.mark.slow
@pytest.mark.parametrize("modes", [1, 3])
def test_maxima_within_0_05_percent_of_exact_over_an_envelope_never_low(modes):
    """Sine path and general path: within 0.05 % of the closed form sampled every 20 us around
    each peak, never below it by more than 1e-7 (sine) or 5e-6 (general: the forcing
    interpolation, bounded at 1e-7 of the forcing and amplified near resonance) (HSLM-A1 and A10,
    eight speeds 100-420 km/h; the whole envelope, every 1 km/h and 10 modes too, is in
    benchmarks/bench_moving_loads.py)."""
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=modes)
    g = SineShapes(b)
    v = np.linspace(100.0, 420.0, 8) / 3.6
    for n in (1, 10):
        tr = hslm_a(n)
        d, a = ml.sweep_maxima(b, tr, v)
        dg, ag = ml.sweep_maxima(g, tr, v)
        for k, V in enumerate(v):
            d_ref, a_ref = _windowed_exact_maxima(b, tr, V)
            for got, ref in ((d[k], d_ref), (a[k], a_ref)):
                assert -1e-7 <= got / ref - 1 <= 5e-4  # sine path: exact, sampled reference low
            for got, ref in ((dg[k], d_ref), (ag[k], a_ref)):
                assert -5e-6 <= got / ref - 1 <= 5e-4  # general path: forcing bound 1e-7


@pytest.mark.slow
def test_continuous_beam_of_the_library_against_dop853():
    """trainbridge.structures.ContinuousBeam, three spans 12-16-12 m with a fixed exit, 5 modes:
    maxima at two points against the modal equations (its own shapes) integrated by DOP853."""
    from trainbridge.structures import ContinuousBeam

    s = ContinuousBeam([12.0, 16.0, 12.0], 14000.0, 1.5e10, supports=["pinned"] * 3 + ["fixed"],
                       damping=0.02, modes=5)
    tr = AxleTrain("t", [0.0, 2.5, 15.0, 17.5], [170e3, 170e3, 150e3, 150e3])
    V = 280 / 3.6
    t = np.arange(0.0, ml.analysis_duration(s, tr, V), 2.5e-5)
    q, _, qdd = modal_ivp(s, tr, V, t)
    for x in (6.0, 21.0):
        phi = s.shapes(np.array([x]))[0]
        d, a = ml.sweep_maxima(s, tr, [V], position_m=x)
        # the reference, sampled every 25 us, can only be below the exact maxima
        assert 1 - 5e-6 <= d[0] / np.abs(q @ phi).max() <= 1 + 1e-4
        assert 1 - 5e-6 <= a[0] / np.abs(qdd @ phi).max() <= 1 + 2e-3


@pytest.mark.parametrize("offset", [0.0, 4e-15, 1e-10])
@pytest.mark.parametrize("split", [(1.0, 0.0), (0.6, 0.4)])
def test_coincident_axles_equal_one_axle_of_their_summed_load(offset, split):
    """Two axles at the same place (one of them unloaded, or both loaded; also a rounding apart)
    act as one axle of the summed load. Axles 4e-15 m apart once made an interval of 1e-16 s whose
    polynomial particular solution cancelled to q ~ 1e9 (20 + 20 m beam, 133 output steps)."""
    from types import SimpleNamespace

    from trainbridge.structures import ContinuousBeam

    s = ContinuousBeam([20.0, 20.0], 14000.0, 1.5e10, damping=0.02, modes=4)
    V = 50.0
    P = 1.0e5
    one = SimpleNamespace(name="one", positions=np.array([0.0, 3.0, 17.0]), loads=np.full(3, P))
    two = SimpleNamespace(name="two", positions=np.array([0.0, 3.0, 17.0, 17.0 + offset]),
                          loads=np.array([P, P, split[0] * P, split[1] * P]))
    t = np.linspace(0.0, ml.analysis_duration(s, one, V), 134)
    for x in (10.0, 31.0):
        w1, a1 = ml.response(s, one, V, t, x)
        w2, a2 = ml.response(s, two, V, t, x)
        assert np.abs(w2 - w1).max() <= 1e-10 * np.abs(w1).max()
        assert np.abs(a2 - a1).max() <= 1e-10 * np.abs(a1).max()
        d1, c1 = ml.sweep_maxima(s, one, [V, 80.0], x)
        d2, c2 = ml.sweep_maxima(s, two, [V, 80.0], x)
        np.testing.assert_allclose(d2, d1, rtol=1e-10)
        np.testing.assert_allclose(c2, c1, rtol=1e-10)


def test_interval_bound_holds_over_the_exact_solution_inside_the_interval():
    """The split grid's bound of a row over an interval (low modes: Hermite bound plus
    interpolation error; high modes: free-vibration amplitude plus the particular quintic's bound)
    is at least every value of the exact in-interval solution sampled 4001 times, for values and
    accelerations, and not vacuous (within 50x of the largest sample, random states and a forcing
    ``A cos(W t + c)`` that the forcing step resolves, ``W h <= 0.41``)."""
    k = ml._get_general_kernels()
    s = TwoSpans(15.0, 12000.0, 1.2e10, 5, 0.02)
    w, z = s.omegas.astype(float), s.dampings.astype(float)
    wd = w * np.sqrt(1 - z**2)
    M = w.size
    low = w <= 2.0 * w.min()
    assert low.sum() >= 1 and (~low).sum() >= 2
    R = np.ascontiguousarray(s.shapes(np.array([4.0, 11.0, 22.0])))
    rng = np.random.default_rng(3)
    for h in (0.5 / s.frequencies[-1], 2.0 / s.frequencies[-1], 0.1 / s.frequencies[0]):
        for _ in range(20):
            scale = 1e-3 * w**2
            q0, qd0 = rng.normal(size=M) * 1e-3, rng.normal(size=M) * 1e-3 * w
            # a forcing the step resolves: A cos(W t + c) with W h <= 0.41 (k V h of the quintic bound)
            amp_f, W, c = rng.normal(size=M) * scale, rng.uniform(0.0, 0.41 / h, M), rng.uniform(0, 6.3, M)
            F0, F1 = (np.array([amp_f * np.cos(W * t + c), -amp_f * W * np.sin(W * t + c),
                                -amp_f * W**2 * np.cos(W * t + c)]) for t in (0.0, h))
            cf, pp = np.zeros((M, 6)), np.zeros((M, 6))
            k._poly_coefficients(h, F0, F1, w, z, cf, pp, 0)
            A0, A1 = np.zeros((M, 5)), np.zeros((M, 5))
            for i in range(M):
                k._derivatives(q0[i], qd0[i], F0[0, i], F0[1, i], F0[2, i], w, z, A0, i)
            taus = np.linspace(0.0, h, 4001)
            Q = np.zeros((taus.size, M))
            QA = np.zeros((taus.size, M))
            for j, tau in enumerate(taus):
                for i in range(M):
                    q, qd, f, _, _ = k._poly_state(q0[i], qd0[i], w, z, wd, cf, pp, tau, np.zeros((M, 4)), 2, i)
                    Q[j, i], QA[j, i] = q, f - 2 * z[i] * w[i] * qd - w[i] ** 2 * q
            # the end derivatives the kernel forms (q''' and q'''' from the ODE)
            A1[:, 0], A1[:, 2] = Q[-1], QA[-1]
            for i in range(M):
                _, qd, _, fd, _ = k._poly_state(q0[i], qd0[i], w, z, wd, cf, pp, h, np.zeros((M, 4)), 2, i)
                A1[i, 1] = qd
                A1[i, 3] = fd - 2 * z[i] * w[i] * QA[-1, i] - w[i] ** 2 * qd
            bnd = np.zeros(3)
            k._interval_bound(h, q0, qd0, pp, A0, A1, R, R.shape[0], low, w, z, wd, np.zeros((M, 2)),
                              bnd, M)
            top = np.abs(Q @ R.T).max(), np.abs(QA @ R.T).max()
            for kind in (0, 1):
                assert top[kind] <= bnd[kind], (h, kind, top[kind], bnd[kind])
                assert bnd[kind] <= 50.0 * top[kind], (h, kind, top[kind], bnd[kind])


@pytest.mark.slow
def test_split_grid_at_ten_modes_keeps_the_maxima_of_the_exact_solution():
    """10 sine modes through the general path at speeds where the coarse grid applies (the
    low modes' forcing step and mode 1's at least twice the fine step) and the high modes are
    advanced in sub-intervals of their own forcing step: maxima within 5e-6 below and 5e-4 above
    the closed form sampled every 20 us around each peak (HSLM-A1 and A10)."""
    k = ml._get_general_kernels()
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=10)
    g = SineShapes(b)
    v = np.array([100.0, 140.0, 180.0]) / 3.6
    keep = ml._active(g.shapes(np.array([12.5])))
    table = ml.shape_table(g, keep)
    f = g.frequencies[keep]
    low = f <= 2 * f[0]
    for V in v:  # the split applies at these speeds, the high modes in sub-intervals
        h_c = min(k._COARSE_FORCING * table.mode_steps[low].min() / V, 1 / (6 * f[low].max()))
        assert h_c >= k._SPLIT * min(table.mode_steps.min() / V, 1 / (6 * f.max()))
        assert h_c > table.mode_steps[~low].min() / V
    for n in (1, 10):
        tr = hslm_a(n)
        dg, ag = ml.sweep_maxima(g, tr, v)
        for j, V in enumerate(v):
            d_ref, a_ref = _windowed_exact_maxima(b, tr, V)
            assert -5e-6 <= dg[j] / d_ref - 1 <= 5e-4
            assert -5e-6 <= ag[j] / a_ref - 1 <= 5e-4


def test_quintic_forcing_table_reads_the_shapes_and_their_curvature():
    """The table (values, slopes, curvatures per node, quintic Hermite) against the exact shapes of
    a two-span deck at off-node points: phi within 1e-12, phi' within 1e-10 and phi'' within 1e-8
    of each mode's largest value (read through the forcing of one unit axle: f = phi / M,
    f' = V phi' / M, f'' = V^2 phi'' / M)."""
    k = ml._get_general_kernels()
    s = TwoSpans(15.0, 12000.0, 1.2e10, 5, 0.02)
    table = ml.shape_table(s)
    V = 40.0
    x = np.linspace(0.013, s.length - 0.013, 997)
    exact = [s.shapes(x), V * s.shape_slopes(x), V**2 * s.shape_curvatures(x)]
    got = np.zeros((3, x.size, s.modes))
    F = np.zeros((3, s.modes))
    pos, load = np.zeros(1), np.ones(1)
    for j, xj in enumerate(x):
        k._forcing(xj / V, xj / V, V, pos, load, 0, *table.arrays(), 0, F)
        got[:, j] = F * s.modal_masses
    for d, tol in enumerate((1e-12, 1e-10, 1e-8)):  # measured 3e-13, 2e-11, 3e-9
        err = np.abs(got[d] - exact[d]).max(axis=0) / np.abs(exact[d]).max(axis=0)
        assert err.max() < tol, (d, err)


@pytest.mark.slow
def test_per_mode_forcing_step_converges_to_the_closed_form_as_the_step_falls():
    """Three sine modes through the general path at 300-420 km/h, where mode 3 runs in sub-intervals
    of its own forcing step inside mode 1's grid: scaling every mode's forcing step by 2.5, 1.6
    and 1 (forcing bound (k V h)^6 / 46080: 244, 17 and 1 times 1e-7), the maxima approach the
    closed-form recurrence of the sine path, to within 5e-6 at the default step."""
    b = Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01, modes=3)
    g = SineShapes(b)
    v = np.array([300.0, 360.0, 420.0]) / 3.6
    rows = g.shapes(np.array([12.5]))
    keep = ml._active(rows)
    table = ml.shape_table(g, keep)
    f = g.frequencies[keep]
    assert table.mode_steps[1] / v.min() < 1 / (6 * f[0])  # mode 3 is sub-stepped
    errors = []
    for scale in (2.5, 1.6, 1.0):
        worst = 0.0
        for n in (1, 10):
            tr = hslm_a(n)
            d, a = ml.sweep_maxima(b, tr, v)
            out = np.zeros((v.size, 5))
            ml._general_sweep(v, tr.positions.astype(float), tr.loads.astype(float),
                              g.omegas[keep].copy(), g.dampings[keep].copy(),
                              np.ascontiguousarray(rows[:, keep]), 1, table, 2.0 / g.first_frequency,
                              scale * table.mode_steps, 6, out, 1)
            worst = max(worst, np.abs(out[:, 0] / d - 1).max(), np.abs(out[:, 1] / a - 1).max())
        errors.append(worst)
    assert errors[-1] < 5e-6, errors
    assert errors[0] > errors[-1], errors
