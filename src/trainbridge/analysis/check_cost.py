"""The cost of a Eurocode check before it runs: the job :func:`~trainbridge.analysis.check.plan_check`
planned, as it will run.

:func:`check_cost` counts what :func:`~trainbridge.analysis.check.check` computes: the envelope of
the universal trains (HSLM-A, or HSLM-B below 7 m) and of the real trains, their loads spread over
sleepers when the case asks, at the check's speeds (40 m/s to 1.2 x the line speed), with the
check's modes (at least the case's, every mode up to max(30 Hz, 1.5 n0, n3)), read at every
reading point (all in one passage, or one sweep per point, as
:func:`~trainbridge.analysis.check.envelope_rows` does); the governing passage's time history
when the report needs it, and the DIM passages of the comfort check. The CLI
(``trainbridge check``), the web app and :func:`check` itself call it; the limits are those of
:mod:`trainbridge.analysis.cost` (docs/limits.md).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .cost import Cost, estimate, require

__all__ = ["check_cost", "check_within_limits"]


def check_cost(job, *, speeds_field: str = "--speed-step") -> Cost:
    """Estimated cost of the check ``job`` (a :class:`~trainbridge.analysis.check.CheckJob`).

    The speeds are those the check sweeps (``speeds_field`` is named when their number drives
    the cost: ``--speed-step`` on the command line)."""
    from .check import _at, _one_pass, envelope_sweeps

    s, xs, L = job.b, job.xs, float(job.length)
    if _one_pass(s, job.model, xs):
        # one passage reads every point twice: deflection and acceleration, and the ratio rows
        fractions = tuple(float(x) / L for x in xs)
        opts = dataclasses.replace(job.options, positions=fractions + fractions)
        sweeps = 1
    else:
        opts = _at(job.options, xs[0], L)
        sweeps = envelope_sweeps(s, job.model, xs)
    cost = estimate(s, job.train_objs, job.speeds, job.model, opts, n_speeds=job.n_speeds,
                    speeds_field=speeds_field).scaled(sweeps)
    if job.histories:  # the governing passage of the report, the longest train at the top speed
        longest = max(job.train_objs, key=lambda t: float(np.asarray(t.positions)[-1]))
        cost = cost + estimate(s, [longest], [float(np.max(job.speeds))], job.model, _at(job.options, xs[0], L),
                               history=True, speeds_field=speeds_field)
    if job.comfort:
        cost = cost + _comfort_cost(job)
    return cost


def _comfort_cost(job) -> Cost:
    """The DIM passages of the comfort check (:func:`~trainbridge.analysis.check.comfort_carbody`):
    every speed with every mode, the most it runs."""
    from ..codes import en1991_2
    from ..trains.resolve import resolve_train
    from ..units import kmh_to_ms, ms_to_kmh

    vmax_kmh = ms_to_kmh(job.line_speed)
    start = min(ms_to_kmh(en1991_2.MIN_CHECK_SPEED), 0.5 * vmax_kmh)
    kmh = np.append(np.arange(start, vmax_kmh, job.comfort_speed_step_kmh), vmax_kmh)
    return estimate(job.b, [resolve_train("eurostar", "dim")], kmh_to_ms(kmh), "dim", job.options,
                    speeds_field="check.comfort")


def check_within_limits(job, *, max_work=None, max_memory=None) -> Cost:
    """:func:`check_cost` then :func:`~trainbridge.analysis.cost.require`: the estimate, or
    InputError (one line naming the field that drives it) beyond the limits."""
    return require(check_cost(job), max_work=max_work, max_memory=max_memory)
