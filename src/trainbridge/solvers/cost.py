"""What a passage costs before it runs: time steps, DOFs, work and memory of each model.

One estimator per model of the registry (``Model.cost``), with the signature::

    estimator(bridge, train, speeds, options, history) -> Cost

``speeds`` [m/s] are the speeds of the passages (or a sample standing for
them, see :meth:`Cost.scaled`), ``history`` asks for a stored time history
(``passage()``, ``--history``) instead of sweep maxima. The estimators mirror
the step rules of the solvers (they call the solvers' own
``default_time_step`` where there is one), so the count of time steps is the
one the solver will take, to within a few events per axle.

Units of the estimate:

* ``steps``: time steps over all passages;
* ``work``: time steps x DOFs over all passages (modes of the bridge plus
  vehicle DOFs; for the closed-form TLM history, modes x axles, the size of
  its innermost loop);
* ``memory`` [bytes]: arrays held at once at the peak (stored histories, the
  result rows); a model holding no history costs about one kilobyte per row.

The estimate is an order of magnitude (within a factor of about two of the
measured time and memory), enough to refuse a job that would run for days or
exhaust the memory before it starts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ROW_BYTES = 1000.0
"""Memory of one result row (a dict of about ten numbers) [bytes]."""

_REFERENCE = {"rate": 1e4, "duration": 20.0, "dofs": 500.0, "passages": 1e4}
"""Typical size of each factor of the work (steps/s, s, DOFs, passages): the factor furthest
above its typical size names the field that drives an estimate."""


@dataclass(frozen=True)
class Cost:
    """Estimated cost of one or several passages.

    Attributes
    ----------
    steps : float
        Time steps over all passages.
    work : float
        Time steps x DOFs over all passages.
    kept : float
        Memory kept until the end [bytes] (result rows), summed over passages.
    transient : float
        Largest memory of one passage while it runs [bytes] (its history).
    passages : float
        Number of passages.
    dofs : int
        DOFs of the largest passage.
    driver : tuple
        ``(score, field, phrase)``: the factor furthest above its typical size,
        the case-file field that sets it and a few words with its value.
    """

    steps: float = 0.0
    work: float = 0.0
    kept: float = 0.0
    transient: float = 0.0
    passages: float = 0.0
    dofs: int = 0
    driver: tuple = (0.0, "", "")

    @property
    def memory(self) -> float:
        """Peak memory [bytes]: what is kept plus the largest passage."""
        return self.kept + self.transient

    def __add__(self, other: "Cost") -> "Cost":
        return Cost(
            self.steps + other.steps,
            self.work + other.work,
            self.kept + other.kept,
            max(self.transient, other.transient),
            self.passages + other.passages,
            max(self.dofs, other.dofs),
            max(self.driver, other.driver, key=lambda d: d[0]),
        )

    def scaled(self, factor: float) -> "Cost":
        """The cost of ``factor`` times as many passages (a sample of speeds standing for more)."""
        return Cost(
            self.steps * factor,
            self.work * factor,
            self.kept * factor,
            self.transient,
            self.passages * factor,
            self.dofs,
            self.driver,
        )

    def with_driver(self, score: float, field: str, phrase: str) -> "Cost":
        """The same cost with another driver if ``score`` is higher."""
        if score <= self.driver[0]:
            return self
        return Cost(self.steps, self.work, self.kept, self.transient, self.passages, self.dofs,
                    (score, field, phrase))


# ---------------------------------------------------------------------------
# shared pieces
# ---------------------------------------------------------------------------
def _length(bridge) -> float:
    return float(bridge.length)


def _durations(bridge, train, speeds) -> np.ndarray:
    """Analysis windows ``t_end = (d_N + L)/V + 2/n0`` [s] (docs/architecture.md)."""
    d_n = float(np.asarray(train.positions, dtype=float)[-1])
    return (d_n + _length(bridge)) / speeds + 2.0 / float(bridge.first_frequency)


def _frequency_field(bridge) -> tuple[str, str]:
    """Field and phrase of the highest bridge frequency."""
    f = np.asarray(bridge.frequencies, dtype=float)
    if bridge.modes > 1 and f[-1] > 2.0 * f[0]:
        return "bridge.modes", f"{bridge.modes} modes (up to {f[-1]:.3g} Hz)"
    if getattr(bridge, "frequency", 0.0) is None:
        return "bridge.bending_stiffness", f"a first frequency of {f[0]:.3g} Hz"
    return "bridge.frequency", f"{f[0]:.3g} Hz"


def _drivers(cost: Cost, *, rate, rate_field, duration, train, speeds, dofs, dofs_field) -> Cost:
    """Name the factor of ``cost`` furthest above its typical size."""
    d_n = float(np.asarray(train.positions, dtype=float)[-1])
    v_min = float(np.min(speeds))
    cost = cost.with_driver(rate / _REFERENCE["rate"], *rate_field)
    long_train = d_n / 400.0 > 50.0 / v_min
    dur_field = (
        ("train.name", f"a {d_n:.4g} m long train")
        if long_train
        else ("speeds", f"{3.6 * v_min:.4g} km/h (a passage of {duration:.3g} s)")
    )
    cost = cost.with_driver(duration / _REFERENCE["duration"], *dur_field)
    return cost.with_driver(dofs / _REFERENCE["dofs"], dofs_field, f"{dofs} DOFs")


frequency_field = _frequency_field
"""Public name of :func:`_frequency_field` (for the estimators outside this module)."""

name_drivers = _drivers
"""Public name of :func:`_drivers` (for the estimators outside this module)."""


# ---------------------------------------------------------------------------
# the estimators of the registry
# ---------------------------------------------------------------------------
def _output_rows(bridge, options) -> int:
    """Rows a travelling-loads sweep reads at every sample: output points plus the twist rows
    that can govern (:func:`~trainbridge.solvers.shapes.twist_rows`)."""
    pos = getattr(options, "positions", None)
    rows = len(pos) if pos else 1
    if bridge.reads_twist:
        from .shapes import twist_rows

        rows += int(twist_rows(bridge).shape[0])
    return rows


def moving_loads(bridge, train, speeds, options, history: bool) -> Cost:
    """Travelling loads: the exact modal recurrence of the sweep, or the closed form on a grid.

    Sweep: ``max(8, ceil(t_end s f_max)) + 2 N`` samples per passage with
    ``s = SAMPLES_PER_PERIOD`` and ``f_max = max(n_M, M V / 2L)``, M modes each, every sample
    read by ``r`` output rows (output points plus the twist rows of a deck with torsion): work
    ``M (1 + r / 2) / 1.5`` per sample, the solver's own count scaled to 1 for one row.
    History: ``t_end / dt`` samples (``dt`` the given step or 1 / (40 f_max)),
    each summing N axles x M modes, with about 16 arrays of that many samples x M.
    """
    from .moving_loads import HISTORY_SAMPLES_PER_PERIOD, SAMPLES_PER_PERIOD

    v = np.asarray(speeds, dtype=float)
    m = int(bridge.modes)
    n_ax = int(np.asarray(train.positions).size)
    t_end = _durations(bridge, train, v)
    f_max = np.maximum(float(np.max(bridge.frequencies)), m * v / (2.0 * _length(bridge)))
    rate_field = _frequency_field(bridge)
    if history:
        dt_given = getattr(options, "time_step", None)
        if dt_given:
            rate = np.full(v.shape, 1.0 / dt_given)
            rate_field = ("analysis.time_step", f"a step of {dt_given:g} s")
        else:
            rate = HISTORY_SAMPLES_PER_PERIOD * f_max
        steps = np.maximum(np.ceil(t_end * rate), 2.0) + 1.0
        work = steps * m * n_ax
        transient = float(np.max(steps)) * (16.0 * m + 4.0) * 8.0
    else:
        rate = SAMPLES_PER_PERIOD * f_max
        steps = np.maximum(np.ceil(t_end * rate), 8.0) + 2.0 * n_ax
        work = steps * m * (1.0 + 0.5 * _output_rows(bridge, options)) / 1.5
        transient = 0.0
    i = int(np.argmax(steps))
    forced = m * float(v[i]) / (2.0 * _length(bridge))  # Hz, the driving frequency of mode M
    if rate_field[0] != "analysis.time_step" and forced > float(np.max(bridge.frequencies)):
        rate_field = ("speeds", f"{3.6 * float(v[i]):.4g} km/h over {m} modes")
    cost = Cost(float(steps.sum()), float(work.sum()), ROW_BYTES * v.size, transient, float(v.size), m)
    return _drivers(cost, rate=float(rate[i]), rate_field=rate_field, duration=float(t_end[i]),
                    train=train, speeds=v, dofs=m, dofs_field="bridge.modes")


def coupled(bridge, vehicle, speeds, options, history: bool) -> Cost:
    """SIM / DIM time integration (permanent or unilateral contact).

    Permanent contact: ``t_end / h + 2 N`` steps with ``h`` the solver's
    :func:`~trainbridge.solvers.coupled.default_time_step` (or the given step);
    unilateral contact: ``t_end / dt + 1`` steps with the step of
    :func:`~trainbridge.solvers.unilateral.default_time_step`. DOFs: the bridge
    modes plus the vehicle's. Memory: the per-axle histories a passage stores
    (contact forces; the rail under each axle with a profile; compressions and
    filtered forces with unilateral contact).
    """
    from . import coupled as solver

    v = np.asarray(speeds, dtype=float)
    n_ax = int(vehicle.n_axles)
    dofs = int(bridge.modes) + int(vehicle.n_dofs)
    t_end = _durations(bridge, vehicle, v)
    dt_given = getattr(options, "time_step", None)
    unilateral = getattr(options, "contact", "permanent") == "unilateral"
    track = getattr(options, "track", None) is not None
    f_bridge = float(np.max(bridge.frequencies))
    f_vehicle = float(solver.vehicle_max_frequency(vehicle))
    if dt_given:
        h = np.full(v.shape, float(dt_given))
        rate_field = ("analysis.time_step", f"a step of {dt_given:g} s")
    elif unilateral:
        from . import unilateral as uni

        c_h = getattr(options, "hertz_constant", None) or uni.DEFAULT_HERTZ_CONSTANT
        # dt(V) = min(A, L / (200 V)); one call at the lowest speed gives A (see below)
        v_min = float(v.min())
        a = uni.default_time_step(bridge, vehicle, v_min, c_h)
        h = np.minimum(a, _length(bridge) / (200.0 * v))
        fw = uni.wheel_frequencies(vehicle, c_h)
        fw = float(np.max(fw[np.isfinite(fw)])) if np.any(np.isfinite(fw)) else 0.0
        if fw >= max(f_bridge, f_vehicle):
            field = "analysis.hertz_constant" if getattr(options, "hertz_constant", None) else "train.name"
            rate_field = (field, f"wheels ringing at {fw:.3g} Hz on their Hertz springs")
        else:
            rate_field = _frequency_field(bridge) if f_bridge >= f_vehicle else (
                "train.name", f"a vehicle frequency of {f_vehicle:.3g} Hz")
    else:
        h = np.array([solver.default_time_step(bridge, vehicle, s) for s in v])
        rate_field = _frequency_field(bridge) if f_bridge >= f_vehicle else (
            "train.name", f"a vehicle frequency of {f_vehicle:.3g} Hz")
    steps = np.ceil(t_end / h) + (1.0 if unilateral else 2.0 * n_ax)
    i = int(np.argmax(steps))
    per_step = 8.0 * ((4.0 if history else 0.0) + (n_ax if history else 0.0)
                      + (3.0 * n_ax + 4.0 if track else 0.0)
                      + (5.0 * n_ax + 4.0 if unilateral else 0.0))
    transient = float(np.max(steps)) * per_step
    cost = Cost(float(steps.sum()), float((steps * dofs).sum()), ROW_BYTES * v.size, transient,
                float(v.size), dofs)
    return _drivers(cost, rate=1.0 / float(h[i]), rate_field=rate_field, duration=float(t_end[i]),
                    train=vehicle, speeds=v, dofs=dofs, dofs_field="train.name")


def erri(bridge, train, speeds, options, history: bool) -> Cost:
    """DER / LIR envelope estimates: a sum over axles per mode and speed, no time steps.

    Counted as one step per axle, mode and speed (work = steps).
    """
    v = np.asarray(speeds, dtype=float)
    n_ax = int(np.asarray(train.positions).size)
    steps = float(v.size) * n_ax * int(bridge.modes)
    return Cost(steps, steps, ROW_BYTES * v.size, 16.0 * 8.0 * v.size, float(v.size), int(bridge.modes))
