"""Two trains on the two tracks of a deck at once, under travelling loads (superposition): the
solver of ``[train.second]``, registered with the travelling-loads model (``trainbridge.models``).

Model
-----
The structure is linear and the axle loads are constant (travelling loads, F = P), so the
response to two trains is the sum of the responses to each. Each train runs on its own
track line at eccentricity ``e_k`` [m] from the deck axis (:mod:`trainbridge.structures.torsion`:
its loads enter the bending modes with ``phi_i`` and the torsion modes with ``e_k theta_j``)
at its own speed ``V_k`` [m/s]. The modal coordinates ``q = [q_1..q_M, q_theta_1..q_theta_T]``
are the same for both trains (bending deflection, deck rotation), so

    q(t) = q_first(t) + q_second(t),

and the displacement and acceleration on the output line ``y`` and the deck twist are linear
functionals of the sum (``w + y theta``; ``s (theta(x + 1.5) - theta(x - 1.5))``).

Clock and directions
--------------------
``t = 0`` when the first train's front axle enters the deck at ``x = 0``. The second train's
front axle is ``offset`` [m] of travel before its entry abutment at ``t = 0`` (entry at
``t_2 = offset / V_2``; a negative offset means it entered earlier). Direction ``"same"``:
it enters at ``x = 0`` like the first; ``"opposite"``: it enters at the exit abutment
``x = L`` and runs toward ``x = 0`` (axle ``k`` at ``x = L - (V_2 (t - t_2) - d_k)``). Two
trains of equal speed with ``offset = 0`` and opposite directions meet at midspan.
The window runs from the first entry to ``2 / n0`` after the last axle of both trains has
left (the window of one train, docs/results.md, extended to both).

Each train's modal history is exact (:mod:`trainbridge.solvers.moving_loads`): the exact
propagation under the quintic Hermite forcing of
:func:`~trainbridge.solvers.moving_loads.response` (forcing error ``<= 1e-7``), one mode at
a time (a one-mode view of the structure, read where the shape is largest), on a mirrored
view ``phi(L - x)`` of the structure for the opposite direction. Each train is padded with
one axle of zero load so that both trains share the same window and time grid. On sine
modes the tests check it against the closed form
:func:`~trainbridge.solvers.moving_loads.modal_history` (to ``1e-7``).

Maxima
------
Two trains at the same speed in the same direction on lines that see the same shapes (no
torsion modes, or both tracks at one eccentricity) load every mode through the same shapes:
:func:`sweep_rows` then runs the travelling-loads solver of one train on the axles of both
(:func:`one_load_path`).

Otherwise (opposite directions, other speeds, tracks at other eccentricities of a deck with
torsion) the sum is sampled on one grid with ``samples_per_period`` (default
:data:`SAMPLES_PER_PERIOD`) points per period of the fastest component (the highest natural
frequency or the fastest forcing ``k V / 2 pi``), and :func:`maxima` locates every candidate
peak between the samples on the exact summed solution
(:mod:`trainbridge.solvers.two_trains_peaks`: the grid's exact values at both ends of a bracket,
the exact forcing of both trains between them, the extremum by Newton's iterations on the
derivative to 1e-10 of a piece). The twist rows are those of the one-train solver
(:func:`~trainbridge.solvers.shapes.twist_rows`, the grid of
:func:`~trainbridge.structures.torsion.deck_twist_grid`, at most 1e-4 low in space), located in
time like a deflection.

Both ways every reported value is a value of the exact solution (to the forcing error of the
travelling-loads recurrence, :data:`~trainbridge.solvers.moving_loads.FORCING_TOLERANCE` of the
forcing), so the maxima are below the exact ones only by that error or a missed peak, as for
one train (general path: measured at most 9e-7 below over whole envelopes,
docs/benchmarks.md). Tested against the closed form of the sine modes written in the tests
(within 2e-7; measured 1e-11 to 1e-9; 40 random crossings within 8.2e-9,
``benchmarks/bench_two_trains.py --random``), against a DOP853 integration of a crossing on a
continuous deck (within 2e-7; measured 5e-11), against the one-train solver where both apply
(within 2e-7; measured 5e-8) and against the grid, which the local solution reproduces between the ends
of a bracket to 1e-9; the maxima do not change with the grid's density (10, 20 and 100 samples
per period agree within 1e-10). The sampled rows of before (100 samples per period) were up to
4.9e-4 low.

Conventions: SI units; deflections and loads positive downward; ``y`` and ``theta`` as in
:mod:`trainbridge.structures.torsion`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_positive
from ..trains.second_train import SecondTrain  # re-exported: tests and the case reader build it

SAMPLES_PER_PERIOD = 20
"""Samples per period of the fastest response component on the common time grid (the maxima
between the samples are located on the exact solution; the grid must resolve the component)."""

MIN_SAMPLES_PER_PERIOD = 8
"""Fewest samples per period: below, three samples may span more than a peak of |w|."""


# -- views of the structure --------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class _Mirrored:
    """The structure seen from its exit abutment: ``x' = L - x`` (shapes ``phi(L - x')``)."""

    base: object

    @property
    def length(self):
        return float(self.base.length)

    def __getattr__(self, name):  # modal data unchanged
        return getattr(self.base, name)

    @property
    def support_positions(self):
        return np.sort(self.length - np.asarray(self.base.support_positions, float))

    @property
    def sine_span(self):
        return None

    def shapes(self, x):
        return self.base.shapes(self.length - np.asarray(x, float))

    def shape_slopes(self, x):
        return -np.asarray(self.base.shape_slopes(self.length - np.asarray(x, float)))

    def shape_curvatures(self, x):
        return self.base.shape_curvatures(self.length - np.asarray(x, float))


@dataclass(frozen=True, eq=False)
class _OneMode:
    """Mode ``i`` of ``base`` alone (a one-mode structure of the protocol; window of ``base``).
    Its shapes are kept once read (the travelling-loads solver tabulates them at every speed)."""

    base: object
    i: int
    _read: dict = field(default_factory=dict, init=False, repr=False)

    def _kept(self, name, x):
        x = np.asarray(x, float)
        key = (name, x.shape, x.tobytes())
        if key not in self._read:
            self._read[key] = self._pick(getattr(self.base, name)(x))
        return self._read[key]

    @property
    def length(self):
        return float(self.base.length)

    @property
    def modes(self):
        return 1

    def _pick(self, a):
        return np.asarray(a, float)[..., self.i:self.i + 1]

    @property
    def omegas(self):
        return self._pick(self.base.omegas)

    @property
    def frequencies(self):
        return self.omegas / (2.0 * math.pi)

    @property
    def dampings(self):
        return self._pick(self.base.dampings)

    @property
    def modal_masses(self):
        return self._pick(self.base.modal_masses)

    @property
    def first_frequency(self):
        return float(self.base.first_frequency)

    @property
    def support_positions(self):
        return np.asarray(self.base.support_positions, float)

    sine_span = None

    def shapes(self, x):
        return self._kept("shapes", x)

    def shape_slopes(self, x):
        return self._kept("shape_slopes", x)

    def shape_curvatures(self, x):
        return self._kept("shape_curvatures", x)


@dataclass(frozen=True, eq=False)
class _Padded:
    """A train with its axles shifted ``shift`` [m] back and one zero-load axle at ``tail`` [m]."""

    name: str
    positions: np.ndarray
    loads: np.ndarray


def _padded(train, shift: float, tail: float) -> _Padded:
    """(An axle on top of another one is not added: the kernel's events must not coincide.)"""
    d = np.asarray(train.positions, float) + shift
    p = np.asarray(train.loads, float)
    if tail <= d.max() + 1e-9 * max(abs(tail), 1.0):
        return _Padded(train.name, d, p)
    return _Padded(train.name, np.append(d, tail), np.append(p, 0.0))


def _sine_groups(structure):
    """``[(indices, L, numbers, amplitudes)]`` of the sine groups, or None for other shapes."""
    L = structure.sine_span
    if L is not None:
        m = int(structure.modes)
        return [(np.arange(m), float(L), np.arange(1, m + 1), np.ones(m))]
    sm = structure.sine_modes
    if sm is None:
        return None
    L, n, a = sm
    mb = int(structure.bending_modes)
    groups = []
    for idx in (np.arange(mb), np.arange(mb, int(structure.modes))):
        if idx.size == 0:
            continue
        if not np.array_equal(n[idx], np.arange(1, idx.size + 1)):
            return None
        groups.append((idx, float(L), n[idx], a[idx]))
    return groups


# -- one train's modal history -------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class _Track:
    """One train's line prepared for the per-mode propagation (the same at every speed).

    ``view``: the line seen from the train's entry (mirrored for the opposite direction);
    ``modes``: per excited mode ``(i, one-mode view, read point [m], shape there)``;
    ``natural``: highest natural frequency [Hz]; ``forced``: fastest forcing frequency per unit
    speed [1/m]; ``step_length``: the recurrence's forcing step [m] (:func:`.moving_loads.shape_table`).
    """

    line: object
    opposite: bool
    view: object
    modes: tuple
    natural: float
    forced: float
    step_length: float

    def frequency(self, speed: float) -> float:
        """Fastest component [Hz] at ``speed`` [m/s]: the highest natural frequency or forcing."""
        return max(self.natural, self.forced * speed)


def _track(line, opposite: bool) -> _Track:
    from .moving_loads import shape_table

    view = _Mirrored(line) if opposite else line
    L = float(line.length)
    sup = np.asarray(view.support_positions, float)
    x = np.unique(np.concatenate([np.linspace(0.0, L, 2001), sup]))
    x = x[(x > 0.0) & (x < L)]
    phi = np.asarray(view.shapes(x), float)
    modes = []
    for i in range(int(line.modes)):
        k = int(np.argmax(np.abs(phi[:, i])))
        if abs(phi[k, i]) > 0.0:
            modes.append((i, _OneMode(view, i), float(x[k]), float(phi[k, i])))
    table = shape_table(line)
    groups = _sine_groups(line)
    forced = (max(float(g[2].max()) for g in groups) / (2.0 * groups[0][1]) if groups is not None
              else table.wavenumber / (2.0 * math.pi))
    return _Track(line, opposite, view, tuple(modes), float(np.max(line.frequencies)), forced,
                  table.step_length)


@dataclass(frozen=True)
class _Run:
    """One train on its line: ``line`` the structure seen from its track, entry time [s]."""

    line: object
    train: object
    speed: float
    entry: float
    opposite: bool
    track: _Track


def _general_history(run: _Run, padded, times):
    from .moving_loads import analysis_duration, response

    M = int(run.line.modes)
    q = np.zeros((times.size, M))
    qdd = np.zeros_like(q)
    # the train's own window: the common one, or within 1e-9 of it when no axle was padded
    grid = np.linspace(0.0, analysis_duration(run.track.view, padded, run.speed), times.size)
    for i, one, x, phi in run.track.modes:
        w, a = response(one, padded, run.speed, grid, x)
        q[:, i] = w / phi
        qdd[:, i] = a / phi
    return q, qdd


# -- the two trains together ----------------------------------------------------------------------

@dataclass(frozen=True)
class TwoTrackHistory:
    """Modal history of both trains on one time grid.

    Attributes
    ----------
    time : ndarray (nt,)
        [s], ``t = 0`` at the earliest entry (the first train's when ``offset >= 0``).
    q, qddot : ndarray (nt, M + T)
        Summed modal coordinates [m or rad] and their second derivatives.
    parts : tuple of (q, qddot)
        Each train's own modal history on the same grid (first, second).
    structure : object
        The deck seen from the first train's line.
    runs : tuple of _Run
        Each train on its line (its entry time, speed and direction): the forcing at any instant.
    rate : float
        Fastest component [Hz] (the grid has ``samples_per_period`` samples per period of it).
    """

    time: np.ndarray
    q: np.ndarray
    qddot: np.ndarray
    parts: tuple
    structure: object
    runs: tuple
    rate: float

    def forcing(self, t) -> np.ndarray:
        """Modal force per unit modal mass of both trains at times ``t`` [s], ``(t.size, M)``."""
        t = np.asarray(t, float).ravel()
        f = np.zeros((t.size, int(self.structure.modes)))
        for r in self.runs:
            view = r.track.view
            u = r.speed * (t[:, None] - r.entry) - np.asarray(r.train.positions, float)[None, :]
            ti, k = np.nonzero((u >= 0.0) & (u <= float(r.line.length)))
            if ti.size:
                p = np.asarray(r.train.loads, float)[k, None] * np.asarray(view.shapes(u[ti, k]), float)
                np.add.at(f, ti, p / np.asarray(r.line.modal_masses, float))
        return f

    def events(self) -> np.ndarray:
        """Instants [s] inside the window when an axle of either train crosses a support."""
        ev = []
        for r in self.runs:
            view = r.track.view
            L = float(r.line.length)
            sup = np.asarray(view.support_positions, float)
            s = np.unique(np.concatenate([[0.0, L], sup[(sup > 0.0) & (sup < L)]]))
            d = np.asarray(r.train.positions, float)
            ev.append(r.entry + ((d[:, None] + s[None, :]) / r.speed).ravel())
        ev = np.unique(np.concatenate(ev))
        return ev[(ev > 0.0) & (ev < self.time[-1])]

    def exact(self, t, derivative: int = 0) -> np.ndarray:
        """The exact summed ``q`` (``derivative`` 0) or ``q''`` (2) at any times ``t`` [s] of the
        window, ``(t.size, M)``: the local solution between the two samples around each
        (:mod:`trainbridge.solvers.two_trains_peaks`)."""
        from .two_trains_peaks import local_solution

        t = np.asarray(t, float).ravel()
        n = self.time.size - 1
        j = np.unique(np.clip(np.searchsorted(self.time, t, side="right") - 1, 0, n - 1))
        sol = local_solution(self.time, self.q, np.stack([j, j + 1], axis=1), self.forcing,
                             self.events(), *self._oscillators(), 2.0 * math.pi * self.rate)
        return sol.at(t, derivative)

    def _oscillators(self):
        return (np.asarray(self.structure.omegas, float), np.asarray(self.structure.dampings, float))


def _tracks(structure, second: SecondTrain | None) -> tuple:
    """The first train's track and the second's (on its line, in its direction)."""
    from ..structures.torsion import on_line

    if second is None:
        return (_track(structure, False),)
    line2 = on_line(getattr(structure, "deck", structure), second.eccentricity, "train.second.eccentricity")
    return _track(structure, False), _track(line2, second.direction == "opposite")


def _runs(structure, first, second: SecondTrain | None, speed: float, tracks=None):
    V1 = check_positive("speeds", speed)
    tracks = tracks or _tracks(structure, second)
    runs = [_Run(structure, first, V1, 0.0, False, tracks[0])]
    if second is not None:
        V2 = second.speed if second.speed is not None else V1
        runs.append(_Run(tracks[1].line, second.train, V2, second.offset / V2, tracks[1].opposite, tracks[1]))
    t0 = min(r.entry for r in runs)
    return [_Run(r.line, r.train, r.speed, r.entry - t0, r.opposite, r.track) for r in runs]


def history(structure, first, second: SecondTrain | None, speed: float,
            samples_per_period: int = SAMPLES_PER_PERIOD, tracks=None) -> TwoTrackHistory:
    """Exact modal histories of the first train (on ``structure``'s line) and ``second`` at ``speed``.

    Parameters
    ----------
    structure : structure protocol
        The deck seen from the first train's track (a DeckLine, or a structure without torsion).
    first : AxleTrain
    second : SecondTrain or None
        ``None``: the first train alone (same grid and sampling).
    speed : float
        The first train's speed [m/s].
    samples_per_period : int
        Time samples per period of the fastest component (module docstring).
    tracks : optional
        The trains' tracks prepared once for several speeds (:func:`sweep_rows`).
    """
    if int(samples_per_period) < MIN_SAMPLES_PER_PERIOD:
        raise InputError("samples_per_period", f"must be at least {MIN_SAMPLES_PER_PERIOD}")
    runs = _runs(structure, first, second, speed, tracks)
    L = float(structure.length)
    tail = 2.0 / float(structure.first_frequency)
    ends = [r.entry + (float(np.max(r.train.positions)) + L) / r.speed for r in runs]
    t_end = max(ends) + tail
    f_hi = max(r.track.frequency(r.speed) for r in runs)
    n = max(2, int(math.ceil(t_end * f_hi * int(samples_per_period))))
    times = np.linspace(0.0, t_end, n + 1)
    parts = []
    for r in runs:
        # shift the axles by the entry time, pad so that the window ends at t_end
        padded = _padded(r.train, r.speed * r.entry, r.speed * (t_end - tail) - L)
        parts.append(_general_history(r, padded, times))
    q = sum(p[0] for p in parts)
    qdd = sum(p[1] for p in parts)
    return TwoTrackHistory(times, q, qdd, tuple(parts), structure, tuple(runs), f_hi)


def maxima(h: TwoTrackHistory, options) -> dict:
    """Row fields of a history: ``max_displacement`` [m], ``max_acceleration`` [m/s^2] over the
    output points on the output line, ``max_twist`` [m over 3 m] on a deck with torsion, and the
    positions of the maxima when there are several output points. Exact maxima: the samples and,
    around every candidate peak, the exact solution between them
    (:func:`~trainbridge.solvers.two_trains_peaks.exact_maxima`)."""
    from .shapes import output_matrix, output_positions, twist_rows
    from .two_trains_peaks import Output, exact_maxima

    phi, fr = output_matrix(h.structure, options), [float(p) for p in output_positions(options)]
    tw = twist_rows(h.structure)
    outputs = [Output(phi, 0), Output(phi, 2)] + ([Output(tw, 0)] if tw.shape[0] else [])
    found = exact_maxima(h.time, h.q, h.qddot, outputs, h.forcing, h.events(), *h._oscillators(),
                         2.0 * math.pi * h.rate)
    out = {"max_displacement": found[0][0], "max_acceleration": found[1][0]}
    if tw.shape[0]:
        out["max_twist"] = found[2][0]
    if len(fr) > 1:
        out["max_displacement_position"] = fr[found[0][1]]
        out["max_acceleration_position"] = fr[found[1][1]]
    return out


def row_name(first, second: SecondTrain | None) -> str:
    """``"A + B (opposite)"``: the train names of a two-track row."""
    if second is None:
        return first.name
    return f"{first.name} + {second.train.name}" + (" (opposite)" if second.direction == "opposite" else "")


@dataclass(frozen=True, eq=False)
class _Axles:
    """Constant axle loads (the part of an AxleTrain the travelling-loads solver reads)."""

    name: str
    positions: np.ndarray
    loads: np.ndarray


def one_load_path(structure, first, second: SecondTrain | None, name: str | None = None):
    """Both trains as one set of axle loads, or None when they do not load the deck alike.

    Two trains at the same speed in the same direction on lines that see the same shapes (a deck
    without torsion modes, or both tracks at the same eccentricity) load every mode through the
    same shapes: their response is that of one train with the axles of both, the second's at
    ``d_k + offset`` behind the first's front axle (its entry ``offset / V`` later). Coincident
    axles are merged (their loads added: the same forcing). ``second.speed`` given: only when it
    is the first's (the caller checks the speed)."""
    if second is None:
        return first
    if second.direction != "same":
        return None
    e1 = getattr(structure, "eccentricity", None)
    if e1 is not None and float(second.eccentricity) != float(e1):
        return None
    d = np.concatenate([np.asarray(first.positions, float),
                        np.asarray(second.train.positions, float) + float(second.offset)])
    p = np.concatenate([np.asarray(first.loads, float), np.asarray(second.train.loads, float)])
    d = d - d.min()
    key = np.round(d, 9)
    pos, inv = np.unique(key, return_inverse=True)
    loads = np.zeros(pos.size)
    np.add.at(loads, inv, p)
    return _Axles(name or row_name(first, second), np.ascontiguousarray(pos), np.ascontiguousarray(loads))


def _exact_path(structure, first, second, speeds):
    """The merged axles when every speed of ``speeds`` [m/s] lets both trains share one load path."""
    if second is not None and second.speed is not None:
        v = np.atleast_1d(np.asarray(speeds, float))
        if not np.all(np.abs(v - float(second.speed)) <= 1e-12 * v):
            return None
    return one_load_path(structure, first, second)


def sweep_rows(structure, first, second: SecondTrain, speeds, options=None, progress=None,
               samples_per_period: int = SAMPLES_PER_PERIOD) -> list[dict]:
    """One row (:func:`trainbridge.rows.make_row`) per speed of the first train [m/s], both trains
    on the deck; ``progress(done, total)`` after each speed.

    Same speed and direction on lines of the same shapes (:func:`one_load_path`): the exact maxima
    of the travelling-loads solver for the axles of both trains, as for one train. Otherwise both
    modal histories summed on a common grid and their exact maxima between the samples
    (:func:`maxima`). Every value a value of the exact solution (module docstring)."""
    from ..options import AnalysisOptions
    from ..rows import make_row
    from .moving_loads import sweep_rows as one_train_rows

    opts = options or AnalysisOptions()
    v = np.atleast_1d(np.asarray(speeds, float))
    merged = _exact_path(structure, first, second, v)
    if merged is not None:
        return one_train_rows(structure, merged, v, opts, progress)
    rows = []
    tracks = _tracks(structure, second)
    for j, s in enumerate(v):
        m = maxima(history(structure, first, second, float(s), samples_per_period, tracks), opts)
        rows.append(make_row(row_name(first, second), float(s), **m))
        if progress is not None:
            progress(j + 1, v.size)
    return rows


# -- cost before the run ------------------------------------------------------------------------

def cost(structure, first, second: SecondTrain | None, speeds, options=None,
         samples_per_period: int = SAMPLES_PER_PERIOD):
    """Estimated cost (:class:`~trainbridge.solvers.cost.Cost`) of :func:`sweep_rows`: ``first``
    with ``second`` on the other track at every speed [m/s] of the first train.

    Mirrors :func:`history` and :func:`maxima`: per passage the common grid of ``n`` samples over
    the window of both trains (``samples_per_period`` per period of the fastest component of
    either: ``steps`` is the solver's own count); each train's modes propagated one at a time
    over ``n`` steps, each cut into the sub-steps of the travelling-loads recurrence (forcing
    bound and 6 samples per period of the highest mode: an upper bound for every mode), every
    axle of the train at every sub-step: work ``M x sub-steps x axles`` per train, as the history
    of travelling loads counts it; the output and twist rows read at every sample count 1/50 per
    row and mode (measured about 10 ns against 0.5 us per mode, axle and step); the exact peaks
    between the samples (a few brackets per passage, :mod:`.two_trains_peaks`) are not counted
    (measured 7 to 14 % of a passage, docs/benchmarks.md). Measured on a 25 m deck, 4 and 7 modes,
    HSLM-A1 crossing HSLM-A4: 2.5e7 to 3.9e7 of this work per second on a loaded core, far above
    the rate the work limit assumes, so the estimate errs on the side of refusing. Memory: the
    modal histories of both trains and their sum (``6 n M`` floats), the outputs and the blocks
    of rows read for the candidate peaks. ``second`` None: the first train alone on the same
    grid rules.
    """
    from ..options import AnalysisOptions
    from .cost import ROW_BYTES, Cost, frequency_field, name_drivers
    from .moving_loads import SAMPLES_PER_PERIOD as SWEEP_SPP
    from .shapes import twist_rows
    from .two_trains_peaks import ROW_BLOCK

    opts = options or AnalysisOptions()
    v = np.atleast_1d(np.asarray(speeds, float))
    merged = _exact_path(structure, first, second, v)
    if merged is not None:  # one train's sweep with the axles of both
        from .cost import moving_loads

        return moving_loads(structure, merged, v, opts, False)
    M = int(structure.modes)
    L = float(structure.length)
    tail = 2.0 / float(structure.first_frequency)
    n_out = len(opts.positions) if opts.positions is not None else 1
    n_tw = int(twist_rows(structure).shape[0])
    block = min(ROW_BLOCK, max(n_out, n_tw))

    steps = work = transient = 0.0
    top = (0.0, 0.0, 0.0)  # (samples, rate, window) of the largest passage
    tracks = _tracks(structure, second)
    for s in v:
        runs = _runs(structure, first, second, float(s), tracks)
        ends = [r.entry + (float(np.max(r.train.positions)) + L) / r.speed for r in runs]
        t_end = max(ends) + tail
        f_hi = max(r.track.frequency(r.speed) for r in runs)
        n = max(2, int(math.ceil(t_end * f_hi * int(samples_per_period))))
        for r in runs:
            h_vl, f = r.track.step_length, r.track.natural
            fine = max(8, int(math.ceil(t_end / min(h_vl / r.speed, 1.0 / (SWEEP_SPP * f)))))
            axles = int(np.asarray(r.train.positions).size) + 1  # + the window's zero-load axle
            work += M * n * max(1, -(-fine // n)) * axles
        work += n * M * (2 * n_out + n_tw) / 50.0
        steps += n
        transient = max(transient, 8.0 * n * (6 * M + 2 * n_out + 1 + 4 * block))
        if n > top[0]:
            top = (n, f_hi * int(samples_per_period), t_end, len(ends) > 1 and ends[1] > ends[0])
    c = Cost(steps, work, ROW_BYTES * v.size, transient, float(v.size), M)
    c = name_drivers(c, rate=top[1], rate_field=frequency_field(structure), duration=top[2],
                     train=first, speeds=v, dofs=M, dofs_field="bridge.modes")
    if len(top) > 3 and top[3] and c.driver[1] in ("speeds", "train.name"):
        # the second train ends the window: its speed or its offset made the passage long
        field = "train.second.speed_kmh" if second.speed is not None else "train.second.offset"
        c = Cost(c.steps, c.work, c.kept, c.transient, c.passages, c.dofs,
                 (c.driver[0], field, f"the second train's window of {top[2]:.3g} s"))
    return c
