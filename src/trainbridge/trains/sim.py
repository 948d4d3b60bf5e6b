"""Simplified interaction model (SIM): one sprung SDOF per axle (paper Fig. 4).

Per axle ``k``: an unsprung wheelset mass ``m_w`` [kg] in contact with the
rail, a primary suspension ``k_p`` [N/m], ``c_p`` [N s/m], and a semi-sprung
mass ``m_t`` [kg] (half a bogie) carrying a static load ``Q`` [N] (its share
of the car-body weight), so that ``P = (m_w + m_t) g + Q``. Equations
(downward positive, from static equilibrium):
``m_t z_t'' + c_p (z_t' - z_w') + k_p (z_t - z_w) = 0`` and
``F = P - m_w z_w'' - m_t z_t''`` (paper Eq. 8-9).

A zero semi-sprung mass leaves the axle without an internal DOF (a massless
point on a spring transmits only its static load): the axle is then a
moving mass ``m_w`` with load ``P``, and with ``m_w = 0`` too a travelling
load. Zero suspension damping is valid.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_array
from ..units import GRAVITY
from .assembly import Assembly


def _broadcast(field: str, value, n: int, *, positive=False) -> np.ndarray:
    a = check_array(field, value, nonnegative=True)
    if a.size == 1:
        a = np.full(n, a[0])
    if a.size != n:
        raise InputError(field, f"{a.size} values given for {n} axles")
    if positive and np.any(a <= 0.0):
        raise InputError(field, "all values must be positive")
    return a


def sim_train(name: str, positions, loads, unsprung_mass, sprung_mass, suspension_stiffness,
              suspension_damping):
    """A SIM train (train files): scalars broadcast to every axle.

    Parameters
    ----------
    name : str
        Train name.
    positions : array_like
        Axle distances ``d_k`` behind axle 1 [m].
    loads : array_like or float
        Static axle loads ``P_k`` [N].
    unsprung_mass : array_like or float
        Wheelset masses ``m_w`` [kg] (zero allowed).
    sprung_mass : array_like or float
        Semi-sprung masses ``m_t`` [kg] (zero allowed: no internal DOF).
    suspension_stiffness : array_like or float
        Primary stiffness ``k_p`` [N/m], positive where ``m_t > 0``.
    suspension_damping : array_like or float
        Primary damping ``c_p`` [N s/m] (zero allowed).

    Returns
    -------
    Vehicle
        ``model = "sim"``, internal DOFs = the half-bogies with ``m_t > 0``.
    """
    pos = check_array("train.positions", positions, nonnegative=True)
    n = pos.size
    if n == 0:
        raise InputError("train.positions", "a train needs at least one axle")
    P = _broadcast("train.loads", loads, n, positive=True)
    mw = _broadcast("train.unsprung_mass", unsprung_mass, n)
    mt = _broadcast("train.sprung_mass", sprung_mass, n)
    kp = _broadcast("train.suspension_stiffness", suspension_stiffness, n)
    cp = _broadcast("train.suspension_damping", suspension_damping, n)
    asm = Assembly(str(name))
    for k in range(n):
        q = P[k] - (mw[k] + mt[k]) * GRAVITY
        if q < -1e-9 * P[k]:
            raise InputError(
                "train.loads",
                f"axle {k + 1}: load {P[k]:.6g} N is smaller than the weight of its masses "
                f"({(mw[k] + mt[k]) * GRAVITY:.6g} N)",
            )
        q = max(q, 0.0)
        w = asm.wheelset(mw[k], pos[k], name=f"axle{k + 1}.wheelset")
        if mt[k] > 0.0:
            if kp[k] <= 0.0:
                raise InputError("train.suspension_stiffness", f"axle {k + 1}: must be positive with a sprung mass")
            t = asm.point_mass(f"axle{k + 1}.half-bogie", mt[k], pos[k], role="half-bogie")
            asm.suspension(t.point, w.point, kp[k], cp[k], name=f"axle{k + 1}.primary")
            if q > 0.0:
                asm.static_load(t.point, q)
        elif q > 0.0:
            asm.static_load(w.point, q)
    return asm.build(model="sim")


def sim_from_dim(vehicle_or_builder, name: str | None = None):
    """The SIM of a DIM by the paper's rule (§1, last paragraph before §2).

    Each bogie (a body joined to wheelsets by suspensions) is split into equal
    translational masses, one on top of each of its wheelsets; the primary
    suspensions (wheelset to bogie) are kept; car-bodies and secondary
    suspensions are dropped and their static weight goes to the half-bogies,
    so every axle keeps the static load ``P_k`` of the DIM.

    Parameters
    ----------
    vehicle_or_builder : Vehicle or Assembly
        A vehicle built by :class:`~trainbridge.trains.assembly.Assembly`
        (it remembers its assembly) or the assembly itself.
    """
    asm = getattr(vehicle_or_builder, "assembly", vehicle_or_builder)
    if not isinstance(asm, Assembly):
        raise InputError("train.model", "sim_from_dim needs a vehicle built by trainbridge.trains.assembly")
    dim = asm.build(model="dim")
    wheels = asm.wheelsets()
    # bodies joined directly to each wheelset, and their wheelsets
    links = {id(w): [] for w in wheels}
    body_wheels = {}
    for s in asm.suspensions:
        for p, q in ((s.a, s.b), (s.b, s.a)):
            if p.body is not None and p.body.kind == "wheelset" and q.body is not None and q.body.kind != "wheelset":
                links[id(p.body)].append((q.body, s))
                body_wheels.setdefault(id(q.body), set()).add(id(p.body))
    mw, mt, kp, cp = [], [], [], []
    for w in wheels:
        mw.append(w.mass)
        m = k = c = 0.0
        seen = set()
        for body, s in links[id(w)]:
            k += s.stiffness
            c += s.damping
            if id(body) not in seen:
                seen.add(id(body))
                m += body.mass / len(body_wheels[id(body)])
        mt.append(m)
        kp.append(k)
        cp.append(c)
    return sim_train(name or asm.name, dim.positions, dim.loads, mw, mt, kp, cp)
