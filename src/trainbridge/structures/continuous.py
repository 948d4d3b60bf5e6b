"""Continuous Euler-Bernoulli beam on point supports: exact modes and influence lines.

Conventions
-----------
* SI units: spans [m], mass per length [kg/m], bending stiffness [N m^2],
  frequencies [Hz], circular frequencies [rad/s].
* ``x`` runs along the track from the first support (entry, ``x = 0``) to the
  last (exit, ``x = length``); supports sit at the ends of every span.
* Deflections ``w`` positive **downward**, slopes ``dw/dx``. A ``"pinned"`` or
  ``"fixed"`` support holds ``w = 0``; a ``"fixed"`` one also holds
  ``dw/dx = 0``, a ``"pinned"`` one lets the beam rotate (zero moment at an
  end, continuous moment inside). An **elastic support** (a positive number
  ``k`` [N/m], rotation free) pushes back with ``-k w``: the shear force jumps
  by ``k w`` there (``EI w'''(x+) - EI w'''(x-) = -k w``), ``w``, slope and
  moment are continuous (at an end: zero moment, ``EI w''' = -k w`` at the
  entry, ``+k w`` at the exit).
* Modes ordered by ascending frequency; each shape normalised so that
  ``max |phi| = 1`` over the whole beam, positive at the first point (from the
  entry) where that maximum is reached. A single pinned span therefore gives
  exactly ``sin(i pi x / L)`` with modal mass ``m L / 2``.

Method
------
On span ``j`` (local ``0 <= s <= L_j``, ``beta_j^4 = m_j omega^2 / EI_j``) a
mode is ``phi = a cos(beta s) + b sin(beta s) + c exp(-beta s) + d
exp(-beta (L_j - s))``: the hyperbolic part written as exponentials decaying
from each end, which stays well scaled for long spans and high modes.

The frequencies are the roots of the support and continuity conditions, found
by the Wittrick-Williams algorithm: the number of natural frequencies below
``omega`` is ``J0(omega) + s{K(omega)}``, with ``K`` the exact dynamic
stiffness matrix of the free support rotations and of the vertical
displacements of the elastic supports (spring stiffness on the diagonal), and
``J0`` the clamped-clamped
frequencies of the spans below ``omega`` (Wittrick & Williams, "A general
algorithm for computing natural frequencies of elastic structures", Q. J. Mech.
Appl. Math. 24, 1971). Each frequency is bisected to rounding from that exact
count, so no root is missed or counted twice, including multiple roots (spans
decoupled by fixed interior supports). A shape is the null vector (SVD) of the
``4 N x 4 N`` condition matrix at its root; the shapes of a multiple root are
made mass-orthogonal. Modal masses ``int m phi^2 dx`` come from Gauss-Legendre
quadrature of the exact shapes with enough points per span to be exact to
rounding. The static influence line is exact: stiffness equations for the
support rotations and spring deflections plus the clamped-clamped point-load
solution inside the loaded span, not a modal sum.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_positive, check_stop
from ._checks import check_damping, check_modes, per_span
from .protocol import StructureBase

SUPPORT_KINDS = ("pinned", "fixed")
"""Rigid support kinds; a positive number is an elastic support of that vertical stiffness [N/m]."""
_CLUSTER = 1e-8  # relative gap under which roots are treated as one multiple root


@dataclass(frozen=True)
class _Modes:
    omegas: np.ndarray  # (M,) rad/s
    beta: np.ndarray  # (N, M) wavenumbers per span [1/m]
    coef: np.ndarray  # (N, M, 4) per span and mode
    modal_masses: np.ndarray  # (M,) kg


@dataclass(frozen=True)
class ContinuousBeam(StructureBase):
    """A continuous beam of one or more spans with exact Euler-Bernoulli modes.

    Parameters
    ----------
    spans : sequence of float
        Span lengths [m] in the direction of travel.
    mass_per_length : float or sequence of float
        Mass per unit length ``m`` [kg/m]: one value or one per span.
    bending_stiffness : float or sequence of float
        Bending stiffness ``EI`` [N m^2]: one value or one per span.
    supports : sequence of str or float, optional
        ``len(spans) + 1`` supports, entry to exit: ``"pinned"``, ``"fixed"`` or
        a positive number, the vertical stiffness [N/m] of an elastic support
        (rotation free) (default all pinned).
    damping : float or sequence of float
        Damping ratio: one value for every mode, or one per mode.
    modes : int
        Number of modes kept (the lowest).

    Examples
    --------
    >>> b = ContinuousBeam([20.0, 20.0], 15000.0, 3.0e10, damping=0.02, modes=2)
    >>> bool(abs(b.frequencies[1] / b.frequencies[0] - (3.9266 / math.pi) ** 2) < 1e-4)
    True
    """

    spans: tuple
    mass_per_length: float | tuple
    bending_stiffness: float | tuple
    supports: tuple | None = None
    damping: float | tuple = 0.01
    modes: int = 1
    _modal: _Modes = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        set_ = lambda name, v: object.__setattr__(self, name, v)  # noqa: E731
        spans = self.spans
        if isinstance(spans, (str, bytes)) or np.ndim(spans) != 1:
            raise InputError("bridge.spans", f"expected a list of span lengths [m], got {spans!r}")
        if len(spans) == 0:
            raise InputError("bridge.spans", "empty list of spans")
        set_("spans", tuple(check_positive("bridge.spans", s) for s in spans))
        n = len(self.spans)
        set_("mass_per_length", per_span(self.mass_per_length, n, "bridge.mass_per_length"))
        set_("bending_stiffness", per_span(self.bending_stiffness, n, "bridge.bending_stiffness"))
        sup = self.supports
        if sup is None:
            sup = ("pinned",) * (n + 1)
        if isinstance(sup, (str, bytes)) or np.ndim(sup) != 1:
            raise InputError("bridge.supports", f"expected a list of support kinds, got {sup!r}")
        if len(sup) != n + 1:
            raise InputError(
                "bridge.supports", f"{len(sup)} supports given for {n} spans (need {n + 1})"
            )
        kinds = [_support_kind(i, k) for i, k in enumerate(sup)]
        set_("supports", tuple(kinds))
        set_("modes", check_modes(self.modes))
        set_("damping", check_damping(self.damping, self.modes))
        set_("_modal", _solve_modes(self._L, self._m, self._EI, self.supports, self.modes))

    # -- per-span data -------------------------------------------------------
    @property
    def _L(self) -> np.ndarray:
        return np.asarray(self.spans, dtype=float)

    @property
    def _m(self) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.mass_per_length, float), (len(self.spans),)).copy()

    @property
    def _EI(self) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.bending_stiffness, float), (len(self.spans),)).copy()

    # -- structure protocol ----------------------------------------------------
    @property
    def length(self) -> float:
        """Extent along the track, first support (x = 0) to last [m]."""
        return float(self.support_positions[-1])

    @property
    def support_positions(self) -> np.ndarray:
        """Positions of the supports [m], ``len(spans) + 1`` values from 0 to ``length``."""
        return np.concatenate(([0.0], np.cumsum(self._L)))

    @property
    def sine_span(self) -> None:
        """Always ``None``: the shapes are not treated as sines (general solver paths)."""
        return None

    @property
    def support_kinds(self) -> tuple:
        """The validated ``supports``, entry to exit."""
        return tuple(self.supports)

    @property
    def omegas(self) -> np.ndarray:
        """Circular natural frequencies [rad/s], ascending, shape ``(M,)``."""
        return self._modal.omegas.copy()

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies [Hz], ascending, shape ``(M,)``."""
        return self._modal.omegas / (2.0 * math.pi)

    @property
    def dampings(self) -> np.ndarray:
        """Damping ratio of each mode, shape ``(M,)``."""
        return np.broadcast_to(np.asarray(self.damping, dtype=float), (self.modes,)).copy()

    @property
    def modal_masses(self) -> np.ndarray:
        """Generalized masses ``int m phi_i^2 dx`` [kg] of the normalised shapes, shape ``(M,)``."""
        return self._modal.modal_masses.copy()

    @property
    def first_frequency(self) -> float:
        """Lowest natural frequency [Hz]."""
        return float(self.frequencies[0])

    @property
    def period(self) -> float:
        """``1 / first_frequency`` [s]."""
        return 1.0 / self.first_frequency

    @property
    def total_mass(self) -> float:
        """Mass of the whole deck ``sum m_j L_j`` [kg]."""
        return float(np.sum(self._m * self._L))

    def mass_per_length_at(self, x) -> np.ndarray:
        """Mass per length [kg/m] at ``x`` [m], zero off the bridge."""
        x = np.asarray(x, dtype=float)
        j, _, inside = self._locate(x)
        return np.where(inside, self._m[j], 0.0)

    def shapes(self, x) -> np.ndarray:
        """Mode shapes at ``x`` [m]: array ``x.shape + (M,)``, zero off the bridge."""
        return self._evaluate(x, 0)

    def shape_slopes(self, x) -> np.ndarray:
        """``dphi_i/dx`` at ``x`` [1/m]: array ``x.shape + (M,)``, zero off the bridge."""
        return self._evaluate(x, 1)

    def shape_curvatures(self, x) -> np.ndarray:
        """``d2phi_i/dx2`` at ``x`` [1/m^2]: array ``x.shape + (M,)``, zero off the bridge.

        At an interior support the curvature of the span that starts there is
        returned (it jumps where ``EI`` changes or the support is fixed).
        """
        return self._evaluate(x, 2)

    def influence_deflection(self, x_read, x_load) -> np.ndarray:
        """Exact static deflection [m] at ``x_read`` under a unit downward load [N] at ``x_load``.

        ``x_read`` and ``x_load`` [m] broadcast; the result has their broadcast
        shape and is zero when either point is off the bridge. Slope-deflection
        equations for the support rotations, plus the clamped-clamped solution
        in the loaded span (exact Euler-Bernoulli statics). The beam is solved
        once per distinct load point; by Maxwell's reciprocal theorem
        (``w(a)`` under a load at ``b`` equals ``w(b)`` under the same load at
        ``a``) the loads are put at whichever argument has fewer values, so an
        influence line read at one point costs one solution however many load
        positions it is asked at.
        """
        xr0, xl0 = np.asarray(x_read, float), np.asarray(x_load, float)
        if xr0.size < xl0.size:
            xr0, xl0 = xl0, xr0
        shape = np.broadcast_shapes(xr0.shape, xl0.shape)
        ul, inv = np.unique(xl0.ravel(), return_inverse=True)
        il = np.broadcast_to(inv.reshape(xl0.shape), shape).ravel()
        xr = np.broadcast_to(xr0, shape).ravel()
        jr, sr, in_r = self._locate(xr)
        ju, su, in_u = self._locate(ul)
        L, EI = self._L, self._EI
        u = np.zeros((2 * (len(L) + 1), ul.size))  # nodal (w, dw/dx) of the beam under each distinct load
        free, K_free = self._free_stiffness
        if free.size:
            F = np.zeros((u.shape[0], ul.size))
            N = _hermite(su / L[ju], L[ju])  # consistent nodal forces of a unit load
            cols = np.arange(ul.size)
            for r in range(4):
                F[2 * ju + r, cols] = N[r]
            F[:, ~in_u] = 0.0
            u[free] = np.linalg.solve(K_free, F[free])
        Lr = L[jr]
        N = _hermite(sr / Lr, Lr)
        w = sum(N[r] * u[2 * jr + r, il] for r in range(4))
        jl, in_l = ju[il], in_u[il]
        same = in_l & (jr == jl)
        a = su[il]
        b, s = Lr - a, sr
        left = s <= a
        g_left = b**2 * s**2 * (3 * a * Lr - (3 * a + b) * s)
        e = Lr - s
        g_right = a**2 * e**2 * (3 * b * Lr - (3 * b + a) * e)
        g = np.where(left, g_left, g_right) / (6.0 * EI[jr] * Lr**3)
        w = w + np.where(same, g, 0.0)
        return np.where(in_r & in_l, w, 0.0).reshape(shape)

    def replace(self, **changes) -> "ContinuousBeam":
        """A copy with some fields changed (validated and solved again)."""
        return dataclasses.replace(self, **changes)

    # -- internals -------------------------------------------------------------
    @functools.cached_property
    def _free_stiffness(self):
        """The free nodal DOFs and the static stiffness on them (built once per beam)."""
        free = _free_dofs(self.supports)
        K = _static_stiffness(self._L, self._EI, self.supports)
        return free, K[np.ix_(free, free)]

    def _locate(self, x: np.ndarray):
        """Span index, local coordinate and on-bridge mask of positions ``x``."""
        nodes = self.support_positions
        j = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, len(self.spans) - 1)
        inside = (x >= 0.0) & (x <= nodes[-1])
        return j, x - nodes[j], inside

    def _evaluate(self, x, deriv: int) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        flat = x.ravel()
        j, s, inside = self._locate(flat)
        md = self._modal
        beta = md.beta[j]  # (n, M)
        a, b, c, d = np.moveaxis(md.coef[j], -1, 0)  # each (n, M)
        bs = beta * s[:, None]
        cs, sn = np.cos(bs), np.sin(bs)
        e0, e1 = np.exp(-bs), np.exp(bs - beta * self._L[j][:, None])
        if deriv == 0:
            out = a * cs + b * sn + c * e0 + d * e1
        elif deriv == 1:
            out = beta * (b * cs - a * sn - c * e0 + d * e1)
        else:
            out = beta**2 * (c * e0 + d * e1 - a * cs - b * sn)
        out[~inside] = 0.0
        return out.reshape(x.shape + (self.modes,))


# ---------------------------------------------------------------------------
def _is_spring(kind) -> bool:
    return not isinstance(kind, str)


def _support_kind(i: int, kind):
    """``"pinned"``, ``"fixed"`` or a spring stiffness [N/m] (float), or a one-line refusal."""
    field_ = f"bridge.supports[{i}]"
    if isinstance(kind, str):
        k = kind.strip().lower()
        if k not in SUPPORT_KINDS:
            raise InputError(field_, f"unknown support kind {kind!r} (\"pinned\", \"fixed\" or a "
                             "vertical stiffness in N/m)")
        return k
    if isinstance(kind, bool) or not isinstance(kind, numbers.Real):
        raise InputError(field_, f"expected \"pinned\", \"fixed\" or a vertical stiffness in N/m, "
                         f"got {kind!r}")
    k = float(kind)
    if not (math.isfinite(k) and k > 0.0):
        raise InputError(field_, f"a support stiffness must be a positive finite number in N/m, got {kind!r}")
    return k


def _free_dofs(kinds) -> np.ndarray:
    """Free nodal DOFs ``2 i`` (w, at a spring) and ``2 i + 1`` (dw/dx, unless fixed)."""
    out = []
    for i, k in enumerate(kinds):
        if _is_spring(k):
            out.append(2 * i)
        if k != "fixed":
            out.append(2 * i + 1)
    return np.array(out, dtype=int)


def _hermite(xi, L):
    """Cubic Hermite shape functions ``(N_w0, N_t0, N_w1, N_t1)`` at ``xi = s / L``."""
    return (1 - 3 * xi**2 + 2 * xi**3, L * xi * (1 - xi) ** 2, 3 * xi**2 - 2 * xi**3,
            -L * xi**2 * (1 - xi))


def _element(f, EI, L):
    """The 4x4 stiffness of a span on DOFs ``(w0, t0, w1, t1)`` from its six coefficients.

    ``f = (f1 .. f6)``: translational near / far, coupling near / far, rotational near / far
    (static values 12, 12, 6, 6, 4, 2), each broadcast over a leading axis.
    """
    f1, f2, f3, f4, f5, f6 = f
    a, b, c = EI / L**3, EI / L**2, EI / L
    rows = [[a * f1, b * f3, -a * f2, b * f4],
            [b * f3, c * f5, -b * f4, c * f6],
            [-a * f2, -b * f4, a * f1, -b * f3],
            [b * f4, c * f6, -b * f3, c * f5]]
    return np.stack([np.stack(np.broadcast_arrays(*r), -1) for r in rows], -2)


def _static_stiffness(L, EI, kinds) -> np.ndarray:
    """Static stiffness on all nodal DOFs ``(w_i, dw/dx_i)``, springs on the diagonal."""
    n = len(L) + 1
    K = np.zeros((2 * n, 2 * n))
    for j in range(len(L)):
        K[2 * j:2 * j + 4, 2 * j:2 * j + 4] += _element((12.0, 12.0, 6.0, 6.0, 4.0, 2.0), EI[j], L[j])
    for i, k in enumerate(kinds):
        if _is_spring(k):
            K[2 * i, 2 * i] += k
    return K


def _basis(beta, L, s, deriv: int) -> np.ndarray:
    """``[cos bs, sin bs, exp(-bs), exp(-b(L-s))]`` or its ``deriv``-th derivative, last axis."""
    bs = beta * s
    c, sn = np.cos(bs), np.sin(bs)
    e0, e1 = np.exp(-bs), np.exp(-beta * (L - s))
    if deriv == 0:
        return np.stack([c, sn, e0, e1], axis=-1)
    if deriv == 1:
        return beta[..., None] * np.stack([-sn, c, -e0, e1], axis=-1)
    return (beta**2)[..., None] * np.stack([-c, -sn, e0, e1], axis=-1)


def _sech(lam):
    e = np.exp(-lam)
    return 2.0 * e / (1.0 + e * e)


def _dynamic_coefficients(lam):
    """The six exact dynamic stiffness coefficients of a span at ``lam = beta L`` (dimensionless).

    ``(f1 .. f6)`` of :func:`_element`: with ``c, s = cos, sin(lam)``, ``C, S = cosh, sinh(lam)``
    and ``D = 1 - c C``: ``f1 = lam^3 (c S + s C) / D``, ``f2 = lam^3 (s + S) / D``,
    ``f3 = lam^2 s S / D``, ``f4 = lam^2 (C - c) / D``, ``f5 = lam (s C - c S) / D``,
    ``f6 = lam (S - s) / D`` (written with ``tanh`` and ``sech`` so that nothing overflows).
    Below ``lam = 0.05`` the two-term series ``K - lam^4 M`` of the consistent mass matrix is
    used (error below ``lam^8``).
    """
    sech, t, c, s = _sech(lam), np.tanh(lam), np.cos(lam), np.sin(lam)
    den = sech - c
    with np.errstate(divide="ignore", invalid="ignore"):
        f = [lam**3 * (c * t + s) / den, lam**3 * (s * sech + t) / den, lam**2 * s * t / den,
             lam**2 * (1.0 - c * sech) / den, lam * (s - c * t) / den, lam * (t - s * sech) / den]
    l4 = lam**4
    series = [12.0 - 13.0 * l4 / 35.0, 12.0 + 9.0 * l4 / 70.0, 6.0 - 11.0 * l4 / 210.0,
              6.0 + 13.0 * l4 / 420.0, 4.0 - l4 / 105.0, 2.0 + l4 / 140.0]
    small = lam < 0.05
    return tuple(np.where(small, sr, fv) for sr, fv in zip(series, f))


def _clamped_count(lam) -> np.ndarray:
    """Clamped-clamped natural frequencies below ``lam = beta L``, summed over spans (last axis).

    Wittrick & Williams (1971): ``J = i - (1 - (-1)^i sgn(1 - cosh(lam) cos(lam))) / 2``
    with ``i`` the integer part of ``lam / pi``.
    """
    i = np.floor(lam / math.pi)
    sgn = np.sign(_sech(lam) - np.cos(lam))  # sign of 1 - cosh(lam) cos(lam)
    return np.sum(i - (1.0 - (-1.0) ** i * sgn) / 2.0, axis=-1).astype(int)


def _count_below(omega, L, m, EI, kinds) -> np.ndarray:
    """Wittrick-Williams count of natural frequencies below each ``omega`` [rad/s] (a 1-D array)."""
    omega = np.asarray(omega, dtype=float)
    lam = L * (m * omega[:, None] ** 2 / EI) ** 0.25  # (P, N)
    n = _clamped_count(lam)
    free = _free_dofs(kinds)
    if free.size:
        f = _dynamic_coefficients(lam)
        N = len(L)
        K = np.zeros((len(omega), 2 * N + 2, 2 * N + 2))
        for j in range(N):
            K[:, 2 * j:2 * j + 4, 2 * j:2 * j + 4] += _element([fi[:, j] for fi in f], EI[j], L[j])
        for i, k in enumerate(kinds):
            if _is_spring(k):
                K[:, 2 * i, 2 * i] += k
        Kf = K[:, free][:, :, free]
        ok = np.all(np.isfinite(Kf), axis=(1, 2))
        if not ok.all():  # exactly on a clamped-span pole: step off it
            n[~ok] = _count_below(omega[~ok] * (1 + 4e-16), L, m, EI, kinds)
            Kf = Kf[ok]
        n[ok] += np.sum(np.linalg.eigvalsh(Kf) < 0.0, axis=-1)
    return n


def _bisect_roots(L, m, EI, kinds, M) -> np.ndarray:
    """The lowest ``M`` circular frequencies, each bisected to rounding on the exact count.

    Root ``k`` is ``inf {omega : count(omega) >= k}``; all ``M`` brackets are
    halved together until they are a few ulps wide.
    """
    hi = 0.5 * float(np.min((math.pi / L) ** 2 * np.sqrt(EI / m)))
    while _count_below([hi], L, m, EI, kinds)[0] < M:
        hi *= 2.0
    k = np.arange(1, M + 1)
    a, b = np.zeros(M), np.full(M, hi)
    for _ in range(1100):
        check_stop()  # a web request whose client left
        if np.all(b - a <= 4.0 * np.finfo(float).eps * b):
            break
        mid = 0.5 * (a + b)
        above = _count_below(mid, L, m, EI, kinds) >= k
        b = np.where(above, mid, b)
        a = np.where(above, a, mid)
    return 0.5 * (a + b)


def _condition_matrix(omega, L, m, EI, kinds) -> np.ndarray:
    """The ``4N x 4N`` support and continuity conditions on the span coefficients, rows scaled."""
    N = len(L)
    beta = (m * omega**2 / EI) ** 0.25
    A = np.zeros((4 * N, 4 * N))
    E = np.exp(-beta * L)
    C, S = np.cos(beta * L), np.sin(beta * L)
    val0 = np.stack([np.ones(N), np.zeros(N), np.ones(N), E], -1)
    valL = np.stack([C, S, E, np.ones(N)], -1)
    slo0 = np.stack([np.zeros(N), np.ones(N), -np.ones(N), E], -1)  # slope / beta
    sloL = np.stack([-S, C, -E, np.ones(N)], -1)
    cur0 = np.stack([-np.ones(N), np.zeros(N), np.ones(N), E], -1)  # curvature / beta^2
    curL = np.stack([-C, -S, E, np.ones(N)], -1)
    thr0 = np.stack([np.zeros(N), -np.ones(N), -np.ones(N), E], -1)  # third derivative / beta^3
    thrL = np.stack([S, -C, -E, np.ones(N)], -1)
    shear = EI * beta**3  # EI w''' per unit of w''' / beta^3
    r = 0

    def put(span, vec, scale=1.0):
        A[r, 4 * span : 4 * span + 4] += scale * vec

    for j in range(N):  # w = 0 at the rigid supports
        for node, vec in ((j, val0[j]), (j + 1, valL[j])):
            if not _is_spring(kinds[node]):
                put(j, vec)
                r += 1
    for node, end, sign in ((0, 0, 1.0), (N, N - 1, -1.0)):
        val, slo, cur, thr = (val0, slo0, cur0, thr0) if node == 0 else (valL, sloL, curL, thrL)
        k = kinds[node]
        if k == "fixed":  # zero slope
            put(end, slo[end])
        else:  # zero moment
            put(end, cur[end])
        r += 1
        if _is_spring(k):  # EI w''' = -k w at the entry, +k w at the exit
            sc = max(shear[end], k)
            put(end, thr[end], shear[end] / sc)
            put(end, val[end], sign * k / sc)
            r += 1
    for node in range(1, N):
        a, b = node - 1, node
        k = kinds[node]
        if k == "fixed":
            put(a, sloL[a])
            r += 1
            put(b, slo0[b])
            r += 1
            continue
        sb = max(beta[a], beta[b])
        put(a, sloL[a], beta[a] / sb)
        put(b, slo0[b], -beta[b] / sb)
        r += 1
        ma, mb = EI[a] * beta[a] ** 2, EI[b] * beta[b] ** 2
        sm = max(ma, mb)
        put(a, curL[a], ma / sm)
        put(b, cur0[b], -mb / sm)
        r += 1
        if _is_spring(k):  # w continuous; EI w'''(right) - EI w'''(left) = -k w
            put(a, valL[a])
            put(b, val0[b], -1.0)
            r += 1
            sc = max(shear[a], shear[b], k)
            put(b, thr0[b], shear[b] / sc)
            put(a, thrL[a], -shear[a] / sc)
            put(b, val0[b], k / sc)
            r += 1
    return A


def _gauss(lam_max: float):
    n = int(2.0 * lam_max) + 40
    return np.polynomial.legendre.leggauss(n)


def _solve_modes(L, m, EI, kinds, M) -> _Modes:
    N = len(L)
    omegas = _bisect_roots(L, m, EI, kinds, M)
    beta = (m[:, None] * omegas[None, :] ** 2 / EI[:, None]) ** 0.25  # (N, M)
    coef = np.zeros((N, M, 4))
    # Gauss-Legendre nodes on every span, enough for the highest mode
    xg, wg = _gauss(float(np.max(beta * L[:, None])))
    s_g = 0.5 * (xg[None, :] + 1.0) * L[:, None]  # (N, G)
    w_g = 0.5 * wg[None, :] * L[:, None] * m[:, None]  # mass-weighted

    def values(k, c):  # shape of mode k with coefficients c (N, 4) at the Gauss nodes: (N, G)
        B = _basis(beta[:, k][:, None], L[:, None], s_g, 0)
        return np.einsum("ngk,nk->ng", B, c)

    k = 0
    while k < M:
        check_stop()
        group = [k]
        while group[-1] + 1 < M and omegas[group[-1] + 1] <= omegas[group[-1]] * (1 + _CLUSTER):
            group.append(group[-1] + 1)
        w_bar = float(np.mean(omegas[group]))
        A = _condition_matrix(w_bar, L, m, EI, kinds)
        _, sv, vh = np.linalg.svd(A)
        c = len(group)
        if sv[-c] > 1e-6 * sv[0] or (c < len(sv) and sv[-c - 1] < 1e-10 * sv[0]):
            raise RuntimeError(  # pragma: no cover - a defect, not bad input
                f"continuous beam: mode {k + 1} null space not resolved "
                f"(singular values {sv[-c - 1:] / sv[0]})"
            )
        vecs = vh[-c:].reshape(c, N, 4)
        if c > 1:  # a multiple root: mass-orthonormalise its shapes
            phis = np.stack([values(k, v) for v in vecs])  # (c, N, G)
            G = np.einsum("ang,bng,ng->ab", phis, phis, w_g)
            T = np.linalg.inv(np.linalg.cholesky(G))
            vecs = np.einsum("ab,bnk->ank", T, vecs)
        for i, kk in enumerate(group):
            coef[:, kk, :] = vecs[i] / _signed_peak(vecs[i], beta[:, kk], L)
        k = group[-1] + 1
    masses = np.array(
        [np.sum(values(k, coef[:, k, :]) ** 2 * w_g) for k in range(M)]
    )
    return _Modes(omegas=omegas, beta=beta, coef=coef, modal_masses=masses)


def _signed_peak(c, beta, L) -> float:
    """``max |phi|`` over the beam, signed as ``phi`` where it is first reached (from the entry).

    Every local maximum of ``|phi|`` on a fine sampling (at least 8 points per
    half wave) is refined by a safeguarded Newton iteration on ``phi' = 0``; the ends of every
    span are candidates too (the largest value of a beam on soft springs can sit at a free end).
    """
    xs, js = [], []
    for j in range(len(L)):
        n = int(8.0 * beta[j] * L[j] / math.pi) + 33
        s = np.linspace(0.0, L[j], n)
        a = np.abs(_basis(beta[j], L[j], s, 0) @ c[j])
        i = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:])) + 1
        xs.append(np.stack([s[i - 1], s[i], s[i + 1]], -1))
        xs.append(np.array([[0.0, 0.0, 0.0], [L[j], L[j], L[j]]]))  # fixed points of the iteration
        js.append(np.full(len(i) + 2, j))
    br, j = np.concatenate(xs), np.concatenate(js)
    lo, t, hi = br[:, 0], br[:, 1].copy(), br[:, 2]
    b, Lj, cj = beta[j], L[j], c[j]

    def deriv(t, d):
        return np.einsum("nk,nk->n", _basis(b, Lj, t, d), cj)

    for _ in range(60):
        d1, d2 = deriv(t, 1), deriv(t, 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(d2 != 0.0, d1 / d2, 0.0)
        new = t - step
        bad = ~((new > lo) & (new < hi))
        new = np.where(bad, t, new)
        if np.all(np.abs(new - t) <= 1e-15 * Lj):
            t = new
            break
        t = new
    v = deriv(t, 0)
    order = np.argsort(np.concatenate(([0.0], np.cumsum(L)))[j] + t, kind="stable")
    v = v[order]
    top = float(np.max(np.abs(v)))
    first = v[np.flatnonzero(np.abs(v) >= top * (1.0 - 1e-9))[0]]
    return math.copysign(top, first)
