"""The check's cost estimate counts the job that runs: its trains (HSLM-A or HSLM-B, real
trains, loads on sleepers), its speeds, its modes and its reading points.

The passages are counted here at the solver while the check runs, apart from the estimate."""

import numpy as np
import pytest

import trainbridge.solvers.moving_loads as ml
from trainbridge import Bridge
from trainbridge.analysis.check import check, plan_check
from trainbridge.analysis.check_cost import check_cost
from trainbridge.errors import InputError
from trainbridge.structures import ContinuousBeam

KW = dict(line_speed=200 / 3.6, deck="prestressed-concrete", track="ballasted", speed_step_kmh=40.0,
          history=False)


def _counted(monkeypatch, **kw):
    """Passages the check's sweeps run, counted at the travelling-loads solver."""
    calls = []
    real = ml.sweep_outputs

    def counting(structure, train, speeds, *args, **kwargs):
        calls.append(np.size(speeds))
        return real(structure, train, speeds, *args, **kwargs)

    monkeypatch.setattr(ml, "sweep_outputs", counting)
    check(**kw)
    return sum(calls)


@pytest.mark.parametrize("bridge, extra", [
    (Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1), {}),
    (Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1),
     {"real_trains": ["ice2"], "positions": [0.25, 0.5]}),
    (Bridge(span=5.0, mass_per_length=8000.0, frequency=20.0, modes=1), {"hslm_b": (10, 3.0)}),
    (ContinuousBeam(spans=[12.0, 12.0], mass_per_length=12000.0, bending_stiffness=1.0e10,
                    damping=0.02, modes=2), {"real_trains": ["talgo350"]}),
], ids=["hslm-a", "real-trains-two-points", "hslm-b", "two-spans"])
def test_estimate_counts_the_passages_that_run(monkeypatch, bridge, extra):
    kw = dict(KW, bridge=bridge, **extra)
    job = plan_check(**kw)
    ran = _counted(monkeypatch, **kw)
    assert check_cost(job).passages == pytest.approx(ran, rel=1e-12)
    assert len(job.train_objs) == (1 if "hslm_b" in extra else 10) + len(extra.get("real_trains", []))


def test_sleepers_modes_and_points_raise_the_estimate():
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    base = check_cost(plan_check(bridge=b, **KW))
    sleepers = check_cost(plan_check(bridge=b, load_distribution="sleepers", **KW))
    assert sleepers.steps > base.steps  # three loads an axle: more events per passage
    beam = ContinuousBeam(spans=[12.0, 12.0], mass_per_length=12000.0, bending_stiffness=1.0e10,
                          damping=0.02, modes=2)
    one = check_cost(plan_check(bridge=beam, positions=[0.25], **KW))
    six = check_cost(plan_check(bridge=beam, **KW))
    assert six.work > one.work and six.dofs == one.dofs >= 3  # the check's modes, not the case's 2


def test_check_refused_beyond_the_limit_before_it_runs(monkeypatch):
    b = Bridge(span=15.0, mass_per_length=15000.0, frequency=5.0, modes=1)
    monkeypatch.setattr(ml, "sweep_outputs", lambda *a, **k: pytest.fail("ran before the refusal"))
    with pytest.raises(InputError) as err:
        check(bridge=b, max_work=1e3, **KW)
    assert "--max-work" in str(err.value)
