"""Assembly of train models from rigid bodies, point masses, suspensions and articulations.

A train of the interaction models (paper Figs. 3-4) is a linear
multibody system moving along the track. This module builds its mass,
damping and stiffness matrices by assembly, never by hand, and finds the
static axle loads from the statics of the assembled model.

Conventions
-----------
* Longitudinal positions ``s`` [m] are measured along the train **behind
  axle 1** (``s`` grows towards the rear), like the axle distances ``d_k``.
* Vertical displacements are positive **downward**, measured from the
  static equilibrium on a rigid track.
* A rigid body with centre of gravity at ``c`` has two DOFs, bounce ``z``
  and pitch ``theta``, pitch positive **nose-down**; a point of the body at
  ``s`` moves ``z + theta (c - s)`` (front end, ``s < c``, down for
  ``theta > 0``). A point mass or a wheelset has a bounce DOF only.
* A suspension joins two points (of two bodies, or of a body and a fixed
  point) with a spring ``k`` [N/m] and a viscous dashpot ``c`` [N s/m] acting
  on their relative vertical displacement.
* An articulation pins two bodies at a common point: the vertical
  displacement of that point is the same for both bodies (the paper: "the
  secondary suspension links the joints between two adjacent cars with a
  single shared bogie"). It is imposed by master-slave elimination: one DOF
  of the second body (its bounce, or its pitch if the bounce is already
  eliminated) becomes a linear combination of the others.
* Wheelsets become the wheel DOFs ``z_w`` of :class:`~trainbridge.trains.vehicle.Vehicle`,
  ordered by position (axle 1 first); every other DOF left after the
  elimination is an internal DOF ``z_t``. DOF order ``[z_t ; z_w]``.

Statics: with gravity ``g`` (:data:`trainbridge.units.GRAVITY`) acting on
every translational mass and the extra static loads given with
:meth:`Assembly.static_load`, the equilibrium with the wheels held fixed is
``K_tt z_t = f_t``; the force each wheel presses on the rail is
``P = f_w - K_wt z_t`` (its weight plus the suspension forces from above).
These are the static axle loads ``P_k``; the dynamic DOFs are then measured
from that equilibrium, so gravity does not appear in the equations of motion
(paper Eq. 1-2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_finite, check_nonnegative, check_positive
from ..units import GRAVITY


@dataclass(eq=False)
class Body:
    """A member of an :class:`Assembly`: rigid body, point mass or wheelset.

    Attributes
    ----------
    name : str
        Unique name, used for DOF names (``"<name>.z"``, ``"<name>.pitch"``).
    kind : str
        ``"rigid"`` (bounce + pitch), ``"mass"`` (bounce) or ``"wheelset"``.
    mass : float
        Mass [kg].
    inertia : float
        Pitch moment of inertia about the centre of gravity [kg m^2] (rigid bodies).
    centre : float
        Position of the centre of gravity [m] behind axle 1.
    role : str
        Free label (``"car-body"``, ``"bogie"``, ...) for diagnostics and
        for :func:`trainbridge.trains.sim.sim_from_dim`.
    """

    name: str
    kind: str
    mass: float
    inertia: float
    centre: float
    role: str = ""
    index: int = -1  # first full DOF, set by the assembly

    def at(self, position: float) -> Point:
        """The point of this body at ``position`` [m] behind axle 1."""
        return Point(self, float(position))

    @property
    def point(self) -> Point:
        """The point at the centre of gravity."""
        return Point(self, self.centre)


@dataclass(frozen=True, eq=False)
class Point:
    """A material point: ``body`` at longitudinal position ``position`` [m] (``body=None``: fixed ground)."""

    body: Body | None
    position: float


@dataclass(eq=False)
class Suspension:
    """Spring ``stiffness`` [N/m] and dashpot ``damping`` [N s/m] between points ``a`` and ``b``."""

    a: Point
    b: Point
    stiffness: float
    damping: float
    name: str = ""


@dataclass(eq=False)
class Assembly:
    """Builder of a train model; :meth:`build` returns a :class:`~trainbridge.trains.vehicle.Vehicle`.

    Examples
    --------
    A quarter-car (SIM axle): a semi-sprung mass on a wheelset.

    >>> asm = Assembly("axle")
    >>> w = asm.wheelset(1900.0, 0.0)
    >>> t = asm.point_mass("half-bogie", 1450.0, 0.0)
    >>> _ = asm.suspension(t.point, w.point, 2.0e6, 1.2e4)
    >>> v = asm.build(model="sim")
    >>> round(float(v.loads[0]), 3) == round((1900.0 + 1450.0) * 9.81, 3)
    True
    """

    name: str
    bodies: list = field(default_factory=list)
    suspensions: list = field(default_factory=list)
    articulations: list = field(default_factory=list)
    loads: list = field(default_factory=list)

    # -- members ------------------------------------------------------------
    def _add(self, body: Body) -> Body:
        if any(b.name == body.name for b in self.bodies):
            raise InputError("train.cars", f"two members of {self.name!r} are named {body.name!r}")
        self.bodies.append(body)
        return body

    def rigid_body(self, name: str, mass: float, inertia: float, centre: float, role: str = "") -> Body:
        """Add a rigid body with bounce and pitch: ``mass`` [kg], pitch ``inertia`` [kg m^2] about
        its centre of gravity at ``centre`` [m] behind axle 1."""
        m = check_positive(f"{name}.mass", mass)
        j = check_positive(f"{name}.inertia", inertia)
        c = check_finite(f"{name}.centre", centre)
        return self._add(Body(name, "rigid", m, j, c, role))

    def point_mass(self, name: str, mass: float, position: float, role: str = "") -> Body:
        """Add a point mass ``mass`` [kg] with a vertical DOF at ``position`` [m]."""
        m = check_positive(f"{name}.mass", mass)
        return self._add(Body(name, "mass", m, 0.0, check_finite(f"{name}.position", position), role))

    def wheelset(self, mass: float, position: float, name: str | None = None) -> Body:
        """Add a wheelset of ``mass`` [kg] (zero allowed) at ``position`` [m]: a wheel DOF ``z_w``."""
        m = check_nonnegative("train.unsprung_mass", mass)
        n = sum(b.kind == "wheelset" for b in self.bodies)
        name = name or f"wheelset{n + 1}"
        return self._add(Body(name, "wheelset", m, 0.0, check_finite(f"{name}.position", position), "wheelset"))

    def suspension(self, a: Point, b: Point, stiffness: float, damping: float = 0.0, name: str = "") -> Suspension:
        """Join points ``a`` and ``b`` with a spring [N/m] and a dashpot [N s/m]; ``b.body`` may be None (ground)."""
        k = check_nonnegative(f"{name or 'suspension'}.stiffness", stiffness)
        c = check_nonnegative(f"{name or 'suspension'}.damping", damping)
        s = Suspension(a, b, k, c, name)
        self.suspensions.append(s)
        return s

    def articulation(self, a: Point, b: Point) -> None:
        """Pin point ``a`` of one body to point ``b`` of another (same vertical displacement)."""
        if a.body is None or b.body is None or a.body is b.body:
            raise InputError("train.cars", "an articulation joins two different bodies")
        if abs(a.position - b.position) > 1e-9:
            raise InputError(
                "train.cars",
                f"articulated points of {a.body.name!r} and {b.body.name!r} are at different positions "
                f"({a.position} m and {b.position} m)",
            )
        self.articulations.append((a, b))

    def static_load(self, point: Point, force: float) -> None:
        """Add a static vertical load ``force`` [N] (downward positive) at ``point``, e.g. the
        car-body weight share ``Q`` carried by a SIM half-bogie."""
        self.loads.append((point, check_finite("train.loads", force)))

    # -- matrices -----------------------------------------------------------
    def _layout(self):
        """Full DOF numbering: every non-wheel body (bounce[, pitch]) then wheels by position."""
        others = [b for b in self.bodies if b.kind != "wheelset"]
        wheels = sorted((b for b in self.bodies if b.kind == "wheelset"), key=lambda b: b.centre)
        names = []
        i = 0
        for b in others:
            b.index = i
            names.append(f"{b.name}.z")
            i += 1
            if b.kind == "rigid":
                names.append(f"{b.name}.pitch")
                i += 1
        for b in wheels:
            b.index = i
            names.append(f"{b.name}.z")
            i += 1
        return others, wheels, names

    @staticmethod
    def _row(point: Point, n: int) -> np.ndarray:
        """Row vector mapping the full DOFs to the vertical displacement of ``point``."""
        g = np.zeros(n)
        body = point.body
        if body is None:
            return g
        g[body.index] = 1.0
        if body.kind == "rigid":
            g[body.index + 1] = body.centre - point.position
        return g

    def full_matrices(self):
        """Mass, damping, stiffness matrices and gravity + static load vector over the full DOFs
        (before articulations are eliminated), and the DOF names."""
        others, wheels, names = self._layout()
        n = len(names)
        M = np.zeros((n, n))
        C = np.zeros((n, n))
        K = np.zeros((n, n))
        f = np.zeros(n)
        for b in others + wheels:
            M[b.index, b.index] = b.mass
            f[b.index] += b.mass * GRAVITY
            if b.kind == "rigid":
                M[b.index + 1, b.index + 1] = b.inertia
        for s in self.suspensions:
            g = self._row(s.a, n) - self._row(s.b, n)
            K += s.stiffness * np.outer(g, g)
            C += s.damping * np.outer(g, g)
        for point, force in self.loads:
            f += force * self._row(point, n)
        return M, C, K, f, names, others, wheels

    def transformation(self, n: int):
        """Master-slave elimination of the articulations: full DOFs ``y = T x``.

        Returns ``T`` (n, n_masters) and the list of master DOF indices.
        """
        if not self.articulations:
            return np.eye(n), list(range(n))
        G = np.array([self._row(a, n) - self._row(b, n) for a, b in self.articulations])
        slaves = []
        for a, b in self.articulations:
            body = b.body
            cand = [body.index] + ([body.index + 1] if body.kind == "rigid" else [])
            body_a = a.body
            cand += [body_a.index] + ([body_a.index + 1] if body_a.kind == "rigid" else [])
            pick = next((c for c in cand if c not in slaves), None)
            if pick is None:
                raise InputError("train.cars", f"over-constrained articulation at {b.position} m")
            slaves.append(pick)
        masters = [i for i in range(n) if i not in slaves]
        Gs = G[:, slaves]
        Gm = G[:, masters]
        if abs(np.linalg.det(Gs)) < 1e-12 * max(1.0, np.abs(Gs).max()) ** len(slaves):
            raise InputError("train.cars", "articulations are redundant or inconsistent")
        T = np.zeros((n, len(masters)))
        T[masters, np.arange(len(masters))] = 1.0
        T[slaves, :] = -np.linalg.solve(Gs, Gm)
        return T, masters

    def build(self, model: str = "dim", name: str | None = None):
        """Assemble the :class:`~trainbridge.trains.vehicle.Vehicle` (matrices, static loads, positions).

        Raises :class:`InputError` when the model has no wheelset, when an
        internal DOF is not elastically supported (a mechanism), or when a
        static axle load comes out non-positive.
        """
        from .vehicle import Vehicle

        M, C, K, f, names, _, wheels = self.full_matrices()
        if not wheels:
            raise InputError("train.cars", f"{self.name!r} has no wheelset")
        n = len(names)
        T, masters = self.transformation(n)
        wheel_idx = [b.index for b in wheels]
        # masters: internal ones first (in order), then the wheels (never slaves: wheels are point masses
        # that are not articulated)
        internal = [j for j, i in enumerate(masters) if i not in wheel_idx]
        wcols = [masters.index(i) for i in wheel_idx]
        order = internal + wcols
        T = T[:, order]
        Mr = T.T @ M @ T
        Cr = T.T @ C @ T
        Kr = T.T @ K @ T
        fr = T.T @ f
        nt = len(internal)
        red_names = tuple(names[masters[j]] for j in order)
        Ktt = Kr[:nt, :nt]
        if nt:
            try:
                cond = np.linalg.cond(Ktt)
            except np.linalg.LinAlgError:  # pragma: no cover
                cond = np.inf
            if not np.isfinite(cond) or cond > 1e14:
                raise InputError(
                    "train.cars",
                    f"{self.name!r} is a mechanism: some body is not held by suspensions (wheels fixed)",
                )
            zt = np.linalg.solve(Ktt, fr[:nt])
        else:
            zt = np.zeros(0)
        P = fr[nt:] - Kr[nt:, :nt] @ zt
        for k, p in enumerate(P):
            if not p > 0.0:
                raise InputError("train.loads",
                                 f"static load of axle {k + 1} of {self.name!r} is {p:.6g} N; must be positive")
        mwt = Mr[:nt, nt:]
        if np.any(np.abs(mwt) > 1e-9 * max(1.0, np.abs(Mr).max())):  # pragma: no cover - by construction
            raise InputError("train.cars", "wheelsets must not be coupled by inertia (M_wt = 0)")
        pos = np.array([b.centre for b in wheels])
        first = pos[0]
        # centre of gravity of each car body: its full bounce DOF in terms of the internal masters
        carbody_cg = np.array([T[b.index, :nt] for b in self.bodies if b.role == "car-body"], dtype=float)
        carbody_cg = carbody_cg.reshape(len(carbody_cg), nt)
        veh = Vehicle(
            name=name or self.name,
            mass=Mr,
            damping_matrix=Cr,
            stiffness=Kr,
            n_internal=nt,
            positions=pos - first,
            loads=P,
            model=model,
            dof_names=red_names,
            carbody_cg=carbody_cg,
        )
        object.__setattr__(veh, "assembly", self)
        return veh

    # -- queries used by sim_from_dim -----------------------------------------
    def wheelsets(self) -> list[Body]:
        """Wheelsets sorted by position (axle order)."""
        return sorted((b for b in self.bodies if b.kind == "wheelset"), key=lambda b: b.centre)


# -- standard sub-assemblies ------------------------------------------------------

def bogie(asm: Assembly, name: str, centre: float, mass: float, inertia: float, wheelbase: float,
          wheelset_mass: float, primary_stiffness: float, primary_damping: float) -> Body:
    """A conventional bogie (rigid body, bounce + pitch) centred at ``centre`` [m] on two wheelsets at
    ``centre -/+ wheelbase/2``, each joined by a primary suspension (paper Fig. 3). Returns the bogie."""
    bg = asm.rigid_body(name, mass, inertia, centre, role="bogie")
    half = 0.5 * check_positive(f"{name}.wheelbase", wheelbase)
    for j, s in enumerate((centre - half, centre + half)):
        w = asm.wheelset(wheelset_mass, s, name=f"{name}.wheelset{j + 1}")
        asm.suspension(bg.at(s), w.point, primary_stiffness, primary_damping, name=f"{name}.primary{j + 1}")
    return bg


def conventional_car(asm: Assembly, name: str, front_centre: float, car) -> tuple[Body, Body, Body]:
    """A conventional car (paper Fig. 3, power car): a car-body on two bogies.

    ``car`` holds the data (attributes as :class:`~trainbridge.trains.eurostar_data.CarData`):
    ``front_arm``/``rear_arm`` = distances from the car-body centre of gravity to the front and
    rear bogie centres [m], ``wheelbase``, masses, inertias, primary suspension per axle and
    secondary suspension per bogie (between the bogie centre and the car-body point above it).
    ``front_centre`` is the front bogie centre [m] behind axle 1. Returns (body, front bogie, rear bogie).
    """
    c_body = front_centre + car.front_arm
    rear_centre = c_body + car.rear_arm
    body = asm.rigid_body(f"{name}.body", car.body_mass, car.body_inertia, c_body, role="car-body")
    bogies = []
    for j, c in enumerate((front_centre, rear_centre)):
        bg = bogie(asm, f"{name}.bogie{j + 1}", c, car.bogie_mass, car.bogie_inertia, car.wheelbase,
                   car.wheelset_mass, car.primary_stiffness, car.primary_damping)
        asm.suspension(body.at(c), bg.point, car.secondary_stiffness, car.secondary_damping,
                       name=f"{name}.secondary{j + 1}")
        bogies.append(bg)
    return body, bogies[0], bogies[1]


def articulated_ensemble(asm: Assembly, name: str, front_centre: float, cars, bogies) -> list[Body]:
    """An articulated (Jacobs-bogie) ensemble of ``len(cars)`` car-bodies on ``len(cars) + 1`` bogies.

    Car ``j`` rests on bogies ``j`` and ``j + 1``; adjacent car-bodies are pinned at a joint
    above their shared bogie, and the joint rests on that bogie's secondary suspension (the paper
    interpretation of paper Fig. 3). ``cars[j]`` gives the car-body data (``front_arm``,
    ``rear_arm``, ``body_mass``, ``body_inertia``); ``bogies[i]`` the data of bogie ``i``
    (bogie mass and inertia, wheelbase, wheelset mass, primary and secondary suspensions).
    ``front_centre`` [m] is the centre of the first bogie. Returns the car-bodies.
    """
    if len(bogies) != len(cars) + 1:
        raise InputError("train.cars", f"{len(cars)} articulated cars need {len(cars) + 1} bogies, got {len(bogies)}")
    centres = [front_centre]
    for car in cars:
        centres.append(centres[-1] + car.front_arm + car.rear_arm)
    bogie_bodies = []
    for i, (c, bd) in enumerate(zip(centres, bogies)):
        bogie_bodies.append(
            bogie(asm, f"{name}.bogie{i + 1}", c, bd.bogie_mass, bd.bogie_inertia, bd.wheelbase,
                  bd.wheelset_mass, bd.primary_stiffness, bd.primary_damping)
        )
    bodies = []
    for j, car in enumerate(cars):
        bodies.append(asm.rigid_body(f"{name}.car{j + 1}", car.body_mass, car.body_inertia,
                                     centres[j] + car.front_arm, role="car-body"))
    for i, (c, bd) in enumerate(zip(centres, bogies)):
        # the car-body point above bogie i: rear of car i-1 and/or front of car i (pinned together)
        above = bodies[i] if i < len(bodies) else bodies[i - 1]
        asm.suspension(above.at(c), bogie_bodies[i].point, bd.secondary_stiffness, bd.secondary_damping,
                       name=f"{name}.secondary{i + 1}")
        if 0 < i < len(bodies):
            asm.articulation(bodies[i - 1].at(c), bodies[i].at(c))
    return bodies
