"""The cost estimate of a run with two trains (``[train.second]``) counts both trains.

Checks: the estimated time steps are the samples the solver takes (``two_tracks.history``, its
own grid over the window of both trains); the memory covers the histories it holds; the second
train adds its own propagation to the work; a run whose second train makes the job too large
is refused before it starts, by the command (exit 2, one line) and by ``run_case``.
"""

from __future__ import annotations

import numpy as np
import pytest
from _cli import run_trainbridge

from trainbridge import Bridge
from trainbridge.analysis import cost as job_cost
from trainbridge.analysis import two_tracks as tt
from trainbridge.analysis.sweep import run_case
from trainbridge.errors import InputError
from trainbridge.structures.torsion import TorsionalDeck
from trainbridge.trains.library import axle_train

L, MASS, N0, E = 25.0, 22000.0, 6.0, 2.2
GJ, IP = 1.46e10, 112500.0


def line():
    b = Bridge(span=L, mass_per_length=MASS, frequency=N0, damping=0.01, modes=2)
    return TorsionalDeck(b, GJ, IP, 2, torsion_damping=0.01).on_line(E)


@pytest.mark.parametrize("direction, offset", [("opposite", 0.0), ("same", 300.0)])
def test_estimate_follows_the_solver_grid_of_both_trains(direction, offset):
    deck, first = line(), axle_train("hslm-a1")
    second = tt.SecondTrain(axle_train("hslm-a4"), -E, direction, offset)
    v = np.array([250.0]) / 3.6
    both = tt.cost(deck, first, second, v)
    alone = tt.cost(deck, first, None, v)
    h = tt.history(deck, first, second, float(v[0]))
    assert both.steps == h.time.size - 1  # the solver's own samples over the common window
    # the first train alone runs the one-train solver: its own estimate
    from trainbridge.solvers.cost import moving_loads

    assert alone.steps == moving_loads(deck, first, v, None, False).steps
    held = h.q.nbytes + h.qddot.nbytes + sum(p[0].nbytes + p[1].nbytes for p in h.parts)
    assert both.transient >= held
    assert both.work > alone.work  # the second train's axles are propagated too


def _case_lines(offset):
    return "\n".join([
        "[bridge]", f"span = {L}", f"mass_per_length = {MASS}", f"frequency = {N0}", "damping = 0.01",
        "modes = 2", f"torsional_stiffness = {GJ}", f"polar_mass_moment = {IP}", "torsion_modes = 2",
        "[train]", 'name = "hslm-a1"', f"eccentricity = {E}",
        "[train.second]", 'name = "hslm-a4"', f"eccentricity = {-E}", f"offset = {offset}",
        "[speeds]", "values = [200.0, 250.0, 300.0]",
    ]) + "\n"


def test_a_run_too_large_because_of_the_second_train_is_refused(tmp_path):
    p = tmp_path / "two.toml"
    p.write_text(_case_lines(3000.0))  # the second train enters 3 km behind: a long window
    from trainbridge.io.case import load_case

    case = load_case(p, command="run")
    first_only = job_cost.estimate(case.bridge, case.trains, case.speeds, case.model, case.options)
    both = job_cost.estimate(case.bridge, case.trains, case.speeds, case.model, case.options,
                             second=case.second)
    assert both.work > 5.0 * first_only.work
    limit = float(np.sqrt(first_only.work * both.work))  # the first train alone would pass
    r = run_trainbridge("run", p, "--max-work", f"{limit:.6g}")
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "DOF-steps" in r.stderr and "Traceback" not in r.stderr
    with pytest.raises(InputError):
        run_case(case, max_work=limit)
