"""Dimensionless SIM (paper §3.1, SPEC §6): accuracy, similarity, the paper's findings, CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _cli import run_trainbridge
from _dimensionless_reference import simulate_reference
from hypothesis import given, settings
from hypothesis import strategies as st

from trainbridge.analysis import dimensionless as D
from trainbridge.errors import InputError


# -- integrator --------------------------------------------------------------
def test_newmark_matches_tight_solve_ivp():
    """Kernel vs an independent tight-tolerance DOP853 integration of the same equations."""
    p = D.DimensionlessParameters(eta=1.5, mu=0.02, ld=0.75, n_axles=6)
    r = D.simulate(p)
    tau, xi, ratios = simulate_reference(p, r.tau)
    on = r.on_bridge
    assert np.max(np.abs(xi - r.xi)) < 2e-3 * np.max(np.abs(xi))
    assert np.max(np.abs(ratios[on] - r.ratios[on])) < 3e-3
    assert abs(r.axle_min_contact_force_ratio(6) - ratios[on[:, 5], 5].min()) < 2e-3


def test_second_order_convergence():
    """Log-log slope of the error against the step is 2 (Newmark average acceleration)."""
    p = D.DimensionlessParameters(eta=2.0, mu=0.03, ld=1.0, n_axles=4)
    steps = [20, 40, 80, 160]
    errs, hs = [], []
    for s in steps:
        r = D.simulate(p, steps_per_period=s)
        _, xi, ratios = simulate_reference(p, r.tau, rtol=1e-11, atol=1e-13)
        errs.append(np.max(np.abs(ratios[r.on_bridge] - r.ratios[r.on_bridge])))
        hs.append(r.tau[1])
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert 1.8 < slope < 2.3, (slope, errs)


def test_massless_train_is_travelling_loads():
    """mu = 0: F/P = 1 and xi * delta is the closed-form moving-load deflection (H1's TLM)."""
    from trainbridge.options import AnalysisOptions
    from trainbridge.solvers.moving_loads import simulate as tlm
    from trainbridge.trains.axles import AxleTrain

    p = D.DimensionlessParameters(eta=1.0, mu=0.0, ld=1.3, n_axles=5, alpha=0.6)
    r = D.simulate(p)
    assert np.all(r.ratios == 1.0)
    L, n0, m, P = 20.0, 4.0, 12000.0, 1.5e5
    from trainbridge import Bridge

    bridge = Bridge(span=L, mass_per_length=m, frequency=n0, damping=p.zeta, modes=1)
    d = L / p.ld
    train = AxleTrain("t", np.arange(5) * d, np.full(5, P))
    res = tlm(bridge, train, p.alpha * n0 * L, AnalysisOptions())
    delta = P / (m * L * n0**2)
    t_last = r.tau[-1] / n0
    sel = res.time <= t_last
    xi_interp = np.interp(res.time[sel] * n0, r.tau, r.xi)
    scale = np.max(np.abs(res.displacement[sel]))
    assert np.max(np.abs(xi_interp * delta - res.displacement[sel])) < 3e-3 * scale


# -- similarity ----------------------------------------------------------------
def _dimensional_ratio_history(system):
    """F/P history of H2's dimensional coupled solver, time in units of 1/n0 (step 1/(1000 n0))."""
    from trainbridge.options import AnalysisOptions
    from trainbridge.solvers.coupled import simulate

    n0 = system.bridge.first_frequency
    res = simulate(
        system.bridge, system.vehicle(), system.speed, AnalysisOptions(time_step=1e-3 / n0)
    )
    return res.time * n0, res.contact_force_ratios


def test_generalized_similarity_dimensional_and_dimensionless_agree():
    """Two dimensional systems (different L, n0, m, P; same eta, mu, mu1, L/d, alpha, zeta,
    zeta_t, N) give the same F/P history (H2's coupled solver), equal to the dimensionless
    history integrated by solve_ivp and, within its step error, by the Newmark kernel."""
    p = D.DimensionlessParameters(eta=1.25, mu=0.02, ld=0.75, n_axles=8)
    a = D.dimensional_system(p, span=15.0, frequency=6.0, mass_per_length=10000.0)
    b = D.dimensional_system(p, span=40.0, frequency=2.5, mass_per_length=26000.0, load=9.0e5)
    assert a.speed != b.speed and a.load != b.load
    # the mapping realises the parameters it was asked for
    for s in (a, b):
        q = D.fundamental_parameters(
            s.bridge.span,
            s.bridge.mass_per_length,
            s.bridge.first_frequency,
            s.bridge.damping,
            s.spacing,
            s.speed,
            s.unsprung_mass,
            s.sprung_mass,
            s.suspension_stiffness,
            s.suspension_damping,
            p.n_axles,
        )
        for k, v in p.as_dict().items():
            assert getattr(q, k if k != "alpha" else "speed") == pytest.approx(v, rel=1e-12)
    ref = D.simulate(p)
    _, _, exact = simulate_reference(p, ref.tau)
    hist = []
    for s in (a, b):
        tau, ratios = _dimensional_ratio_history(s)
        hist.append(
            np.column_stack([np.interp(ref.tau, tau, ratios[:, k]) for k in range(p.n_axles)])
        )
    on = ref.on_bridge
    assert np.ptp(exact[on]) > 0.5  # a strongly coupled case, not a trivial one
    assert np.max(np.abs(hist[0][on] - hist[1][on])) < 2e-4
    assert np.max(np.abs(hist[0][on] - exact[on])) < 2e-4
    assert np.max(np.abs(ref.ratios[on] - exact[on])) < 2e-3
    m_dim = hist[1][on[:, -1], -1].min()
    assert m_dim == pytest.approx(ref.axle_min_contact_force_ratio(p.n_axles), abs=2e-3)


def test_load_does_not_change_ratios():
    """F/P is independent of P: the dimensionless system scales the response by delta only."""
    p = D.DimensionlessParameters(eta=0.8, mu=0.01, ld=1.0)
    a = D.dimensional_system(p, load=None)
    b = D.dimensional_system(p, load=3 * a.load)
    assert b.delta == pytest.approx(3 * a.delta)
    with pytest.raises(InputError) as e:
        D.dimensional_system(p, load=0.5 * (a.unsprung_mass + a.sprung_mass) * 9.81)
    assert e.value.field == "load"


# -- the paper's findings --------------------------------------------------------
def test_ld_one_and_a_half_cancels_first_resonance():
    """L/d = 1.5 (i + 1/2): at alpha = d/L each load leaves no free vibration, so the
    response does not build up with the number of axles (paper §3.1, ref. [14])."""
    kw = dict(eta=1.0, mu=0.0, zeta=0.0)
    grow = {}
    for ld in (1.0, 1.5, 2.0):
        r5 = D.simulate(D.DimensionlessParameters(ld=ld, n_axles=5, **kw)).max_response
        r15 = D.simulate(D.DimensionlessParameters(ld=ld, n_axles=15, **kw)).max_response
        grow[ld] = r15 / r5
    assert grow[1.0] > 2.5 and grow[2.0] > 2.5
    assert grow[1.5] == pytest.approx(1.0, abs=0.02)
    # and with a massive train the contact force barely moves
    assert D.min_contact_force_ratio(1.5, 0.04, ld=1.5) > 0.85
    assert D.min_contact_force_ratio(1.5, 0.04, ld=1.0) < 0.6


def test_paper_findings_on_a_small_grid():
    """Paper §3.2, conclusions 3-5: negative minima at L/d = 0.75 for large mu and large eta;
    none at L/d = 2; the least oscillation for eta between 0.5 and 1; more mass, more oscillation."""
    assert D.min_contact_force_ratio(3.0, 0.04, ld=0.75) < 0.0
    assert D.min_contact_force_ratio(2.0, 0.04, ld=0.75) < 0.0
    assert D.min_contact_force_ratio(3.0, 0.002, ld=0.75) > 0.7
    for eta in (0.3, 0.75, 1.5, 3.0, 6.0):
        for mu in (0.005, 0.02, 0.04):
            assert D.min_contact_force_ratio(eta, mu, ld=2.0) > 0.5
    etas = (0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0)
    for ld in (0.75, 1.0):
        mins = [D.min_contact_force_ratio(e, 0.02, ld=ld) for e in etas]
        assert 0.5 <= etas[int(np.argmax(mins))] <= 1.0
    mus = (0.002, 0.008, 0.02, 0.04)
    seq = [D.min_contact_force_ratio(1.5, m, ld=1.0) for m in mus]
    assert all(x > y for x, y in zip(seq, seq[1:]))
    # the rear axles oscillate more than the front ones (conclusion 2)
    r = D.simulate(eta=1.5, mu=0.02, ld=1.0)
    assert r.axle_min_contact_force_ratio(15) < r.axle_min_contact_force_ratio(3) - 0.2


def test_search_reports_the_alpha_used():
    base = D.contact_minimum(1.5, 0.02, ld=0.75)
    assert base.alpha == pytest.approx(4.0 / 3.0) and base.search is None
    s = D.contact_minimum(1.5, 0.02, ld=0.75, search=0.1)
    assert abs(s.alpha / (4.0 / 3.0) - 1.0) <= 0.1 + 1e-12
    assert s.max_response >= base.max_response - 1e-12
    assert (
        s.window_min_contact_force_ratio
        <= min(s.min_contact_force_ratio, base.min_contact_force_ratio) + 1e-12
    )
    # interaction lowers the coupled frequency: the peak lies below d/L
    assert s.alpha < 4.0 / 3.0
    c = D.contact_minimum(1.5, 0.02, ld=0.75, search=0.1, search_target="contact")
    assert c.min_contact_force_ratio == pytest.approx(c.window_min_contact_force_ratio)
    assert c.min_contact_force_ratio <= s.min_contact_force_ratio


@pytest.mark.parametrize(
    "kw,field",
    [
        (dict(eta=0.0, mu=0.01, ld=1.0), "eta"),
        (dict(eta=1.0, mu=-0.01, ld=1.0), "mu"),
        (dict(eta=1.0, mu=0.01, ld=float("nan")), "ld"),
        (dict(eta=1.0, mu=0.01, ld=1.0, zeta=1.0), "zeta"),
        (dict(eta=1.0, mu=0.01, ld=1.0, n_axles=0), "axles"),
        (dict(eta=1.0, mu=0.01, ld=1.0, axle=16), "axle"),
        (dict(eta=1.0, mu=0.01, ld=1.0, search=1.5), "search"),
        (dict(eta=1.0, mu=0.01, ld=1.0, axle="x"), "axle"),
        (dict(eta=1.0, mu=0.01, ld=1.0, n_axles=2.5), "axles"),
        (dict(eta="fast", mu=0.01, ld=1.0), "eta"),
        (dict(eta=1.0, mu=0.01, ld=1.0, steps_per_period=float("inf")), "steps_per_period"),
    ],
)
def test_bad_input_names_the_field(kw, field):
    with pytest.raises(InputError) as e:
        D.contact_minimum(**kw)
    assert e.value.field == field


# -- CLI ---------------------------------------------------------------------------
def _cli(*args):
    return run_trainbridge("dimensionless", *args)


@pytest.mark.slow
def test_cli_json_contract():
    p = _cli("--ld", "0.75", "--eta", "1.5", "--mu", "0.02", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert list(out) == ["min_contact_force_ratio", "axle", "alpha"]
    assert out["axle"] == 15 and out["alpha"] == pytest.approx(1.0 / 0.75)
    assert out["min_contact_force_ratio"] == pytest.approx(
        D.min_contact_force_ratio(1.5, 0.02, ld=0.75)
    )
    p = _cli(
        "--ld",
        "1",
        "--eta",
        "1",
        "--mu",
        "0.01",
        "--axles",
        "5",
        "--alpha",
        "0.9",
        "--search",
        "0.05",
        "--json",
    )
    out = json.loads(p.stdout)
    assert out["axle"] == 5 and out["resonance_alpha"] == 1.0 and out["search"] == 0.05
    assert abs(out["alpha"] / 0.9 - 1) <= 0.05 + 1e-12


def test_cli_bad_input_one_line_status_2():
    p = _cli("--ld", "0.75", "--eta", "-1", "--mu", "0.02", "--json")
    assert p.returncode == 2
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "eta" in lines[0] and "Traceback" not in p.stderr


# -- property: the kernel solves the stated equations for any parameters -------------


@settings(max_examples=8, deadline=None)
@given(
    eta=st.floats(0.3, 6.0),
    mu=st.floats(0.0, 0.04),
    ld=st.floats(0.5, 4.0),
    speed=st.floats(0.5, 1.5),
    mu1=st.floats(0.0, 2.0),
    zeta=st.floats(0.0, 0.05),
    zeta_t=st.floats(0.0, 0.3),
)
@pytest.mark.slow
def test_kernel_matches_reference_for_any_parameters(eta, mu, ld, speed, mu1, zeta, zeta_t):
    p = D.DimensionlessParameters(
        eta=eta, mu=mu, ld=ld, mu1=mu1, alpha=speed / ld, zeta=zeta, zeta_t=zeta_t, n_axles=3
    )
    r = D.simulate(p)
    _, xi, ratios = simulate_reference(p, r.tau)
    on = r.on_bridge
    scale = max(1.0, np.max(np.abs(xi)))
    assert np.max(np.abs(xi - r.xi)) < 3e-3 * scale
    assert np.max(np.abs(ratios[on] - r.ratios[on])) < 5e-3 * max(1.0, np.ptp(ratios[on]))


def test_history_dataframe():
    df = D.simulate(eta=1.0, mu=0.01, ld=1.0, n_axles=3).to_dataframe()
    assert list(df.columns) == ["tau", "xi", "ratio_axle_1", "ratio_axle_2", "ratio_axle_3"]
    assert df["ratio_axle_3"].isna().iloc[1] and df["ratio_axle_1"].notna().iloc[1]


# -- range of the model and bounded cost (issue: unbounded work, meaningless results) --------
def test_cost_estimate_is_the_passage_that_runs():
    """The estimate of the work is the number of steps simulate() takes, times N + 1 DOFs;
    a search integrates no more passages than estimated."""
    for kw in (dict(eta=6.0, mu=0.02, ld=0.75), dict(eta=0.3, mu=0.0, ld=4.0, n_axles=3),
               dict(eta=1.0, mu=0.01, ld=1.0, alpha=0.37, n_axles=7)):
        p = D.DimensionlessParameters(**kw)
        for steps, axle in ((100, None), (37, 2)):
            r = D.simulate(p, steps_per_period=steps, until_axle=axle)
            c = D.estimate(p, steps, axle)
            assert (c.steps, c.dofs, c.passages) == (r.tau.size - 1, p.n_axles + 1, 1)
    s = D.contact_minimum(1.5, 0.02, ld=0.75, search=0.15, search_points=11)
    c = D.estimate(D.DimensionlessParameters(eta=1.5, mu=0.02, ld=0.75), 100, 15, 0.15, 11)
    assert s.evaluations <= c.passages
    slowest = D.simulate(eta=1.5, mu=0.02, ld=0.75, alpha=(1 - 0.15) / 0.75)
    assert c.steps == slowest.tau.size - 1  # no passage of the window is longer


def test_paper_cases_are_within_the_model_and_the_limits():
    """Every case of the paper's study (§3.1, searched as reproduce does) is accepted."""
    from trainbridge.paper._common import RESONANCE_POINTS, RESONANCE_SEARCH

    worst = 0.0
    for ld in D.PAPER_LD:
        for e in D.PAPER_ETA:
            for m in D.PAPER_MU:
                p = D.DimensionlessParameters(eta=e, mu=m, ld=ld)
                c = D.check_cost(p, 100, 15, RESONANCE_SEARCH, RESONANCE_POINTS)
                worst = max(worst, c.work)
    assert worst < 0.5 * D.DEFAULT_MAX_WORK  # 9.1e6 (L/d = 4, eta = 6)


def test_work_limit_names_the_driver_and_can_be_raised():
    with pytest.raises(InputError) as e:
        D.simulate(eta=1.0, mu=0.01, ld=1.0, alpha=1e-3)
    assert e.value.field == "alpha" and "time steps x DOFs" in e.value.reason
    with pytest.raises(InputError) as e:
        D.contact_minimum(1.0, 0.01, ld=1.0, search=0.1, search_points=10**6)
    assert e.value.field == "search_points"
    with pytest.raises(InputError) as e:
        D.contact_minimum(1.0, 0.01, ld=1.0, n_axles=200, steps_per_period=1000)
    assert e.value.field in ("axles", "steps_per_period")
    with pytest.raises(InputError) as e:
        D.simulate(eta=1.0, mu=0.01, ld=1.0, max_memory=1e5)  # needs 4.6e5 B
    assert "GB of memory" in e.value.reason
    kw = dict(eta=1.0, mu=0.01, ld=1.0, n_axles=3, alpha=0.05)  # 6000 steps x 4 DOFs
    with pytest.raises(InputError) as e:
        D.simulate(**kw, max_work=2.3e4)
    assert e.value.field == "alpha"
    assert D.simulate(**kw, max_work=2.5e4).tau.size == 6001


@pytest.mark.parametrize(
    "kw,field",
    [
        (dict(eta=21.0, mu=0.01, ld=1.0), "eta"),
        (dict(eta=1.0, mu=1.5, ld=1.0), "mu"),
        (dict(eta=1.0, mu=0.01, ld=60.0), "ld"),
        (dict(eta=1.0, mu=0.01, ld=0.15), "ld"),  # first resonance 1/ld beyond alpha = 5
        (dict(eta=1.0, mu=0.01, ld=1.0, alpha=5.5), "alpha"),
        (dict(eta=1.0, mu=0.01, ld=1.0, mu1=11.0), "mu1"),
        (dict(eta=1.0, mu=0.01, ld=1.0, zeta_t=1.5), "zeta_t"),
        (dict(eta=1.0, mu=0.01, ld=1.0, n_axles=201), "axles"),
        (dict(eta=1.0, mu=0.01, ld=1.0, alpha=4.8, search=0.1), "search"),
    ],
)
def test_outside_the_model_range_is_refused(kw, field):
    with pytest.raises(InputError) as e:
        D.contact_minimum(**kw)
    assert e.value.field == field


@pytest.mark.parametrize(
    "args,field",
    [
        (("--ld", "1e6"), "ld"),
        (("--eta", "1e6"), "eta"),
        (("--axles", "100000"), "axles"),
        (("--alpha", "1e-6"), "alpha"),
        (("--steps-per-period", "1e9"), "steps_per_period"),
        (("--mu", "1e6"), "mu"),
        (("--search", "0.1", "--steps-per-period", "5000"), "steps_per_period"),
    ],
)
def test_cli_refuses_unbounded_or_meaningless_input_quickly(args, field):
    """The examples of the bad-input report: each once exhausted the memory or printed a
    contact force of -2.5e8 P; now exit 2 with one line naming the field, within seconds."""
    import time

    base = {"--ld": "1", "--eta": "1", "--mu": "0.01"}
    for k in args[::2]:
        base.pop(k, None)
    t0 = time.perf_counter()
    p = run_trainbridge(
        "dimensionless", *[x for kv in base.items() for x in kv], *args, timeout=30
    )
    elapsed = time.perf_counter() - t0
    assert p.returncode == 2 and p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    assert lines[0].startswith(f"trainbridge: error: {field}: "), lines[0]
    assert elapsed < 10.0


def test_cli_max_work_raises_the_limit_on_purpose():
    args = ("--ld", "1", "--eta", "1", "--mu", "0.01", "--axles", "3", "--alpha", "0.05")
    p = run_trainbridge("dimensionless", *args, "--max-work", "2.3e4")  # needs 2.4e4
    assert p.returncode == 2 and "above the limit 2.3e+04" in p.stderr
    p = run_trainbridge("dimensionless", *args, "--max-work", "2.5e4", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["axle"] == 3


def test_axles_stepped_from_their_entry_give_the_all_axle_integration():
    """The kernel steps only the axles that have entered when the entry instants ascend; in any
    other order it steps every axle. The same train given back to front must give the same
    histories (columns permuted), to rounding: the axles at rest ahead of the bridge add nothing."""
    from trainbridge.analysis.dimensionless._kernel import newmark_sim

    p = D.DimensionlessParameters(eta=1.3, mu=0.05, ld=0.8, n_axles=9)
    tau = p.entry_times()
    h = p.time_step()
    n_steps = int((tau[-1] + 1.0 / p.speed) / h) + 1
    args = (p.eta, p.mu, p.mu1, p.speed, p.zeta, p.zeta_t)
    xi, ratio = newmark_sim(*args, tau.copy(), h, n_steps)
    xi_r, ratio_r = newmark_sim(*args, tau[::-1].copy(), h, n_steps)
    np.testing.assert_allclose(xi, xi_r, rtol=1e-12, atol=1e-15 * np.max(np.abs(xi)))
    np.testing.assert_allclose(ratio, ratio_r[:, ::-1], rtol=1e-12, atol=1e-13)
    first_in = int(np.ceil(tau[4] / h))  # axle 5 at rest, F/P = 1 exactly, until it enters
    assert np.all(ratio[: first_in - 1, 4] == 1.0) and np.any(ratio[first_in + 1 :, 4] != 1.0)
