"""Newmark average acceleration (trapezoidal rule) for every time-stepping kernel (numba).

Scheme (Newmark 1959, beta = 1/4, gamma = 1/2; Hughes, *The Finite Element Method*, 2000, ch. 9):
predictors ``u* = u + h v + h^2/4 a``, ``v* = v + h/2 a``; with the new acceleration ``a'``,
``u' = u* + h^2/4 a'``, ``v' = v* + h/2 a'``. Unconditionally stable for linear systems, second
order, no numerical damping.

Bridge modes use **pre-warped frequencies** ``omega' = (2/h) tan(omega h / 2)`` (Tustin's method
with pre-warping; Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
1998, ch. 6): the discrete free vibration of each bare mode then has exactly the frequency
``omega`` (no period elongation), while ``omega' = omega (1 + (omega h)^2/12 + ...)`` keeps the
scheme second order. Modal equation per mode ``i`` (modal mass ``m_i``, ratio ``zeta_i``):
``m_i (q'' + 2 zeta_i omega'_i q' + omega'_i^2 q) = f_i`` gives
``m_i (1 + h zeta_i omega'_i + h^2/4 omega'_i^2) a' = f_i - m_i (2 zeta_i omega'_i v* + omega'_i^2 u*)``.
"""

from __future__ import annotations

import math

from ._compile import njit

PREWARP_LIMIT = 1.2
"""Pre-warping is applied while ``omega h / 2`` is below this (tan stays moderate); above it the
mode is far under-resolved and keeps its own frequency."""


@njit(cache=True)
def prewarp(omega, h, out):
    """Pre-warped circular frequencies ``(2/h) tan(omega h / 2)`` [rad/s] into ``out``."""
    for i in range(omega.size):
        x = 0.5 * omega[i] * h
        out[i] = 2.0 / h * math.tan(x) if x < PREWARP_LIMIT else omega[i]


@njit(cache=True)
def predict(u, v, a, h, up, vp):
    """Predictors ``up = u + h v + h^2/4 a``, ``vp = v + h/2 a``."""
    b = 0.25 * h * h
    g = 0.5 * h
    for i in range(u.size):
        up[i] = u[i] + h * v[i] + b * a[i]
        vp[i] = v[i] + g * a[i]


@njit(cache=True)
def correct(up, vp, a_new, h, u, v, a):
    """Correctors: ``u = up + h^2/4 a_new``, ``v = vp + h/2 a_new``, ``a = a_new``."""
    b = 0.25 * h * h
    g = 0.5 * h
    for i in range(up.size):
        u[i] = up[i] + b * a_new[i]
        v[i] = vp[i] + g * a_new[i]
        a[i] = a_new[i]


@njit(cache=True, inline="always")
def predict_row(u, v, a, c, n, h, up, vp):
    """:func:`predict` on row ``c`` (first ``n`` entries) of 2-D arrays (no array views in a step loop)."""
    b = 0.25 * h * h
    g = 0.5 * h
    for i in range(n):
        up[c, i] = u[c, i] + h * v[c, i] + b * a[c, i]
        vp[c, i] = v[c, i] + g * a[c, i]


@njit(cache=True, inline="always")
def correct_row(up, vp, a_new, c, n, h, u, v, a):
    """:func:`correct` on row ``c`` (first ``n`` entries) of 2-D arrays; ``a_new`` 1-D."""
    b = 0.25 * h * h
    g = 0.5 * h
    for i in range(n):
        u[c, i] = up[c, i] + b * a_new[i]
        v[c, i] = vp[c, i] + g * a_new[i]
        a[c, i] = a_new[i]


@njit(cache=True)
def correct_from_displacement(y, u, v, a, h):
    """The same step solved for the new displacement ``y``: ``a' = 4/h^2 (y - u) - 4/h v - a``,
    ``v' = v + h/2 (a + a')``, ``u' = y`` (in place)."""
    a0 = 4.0 / (h * h)
    a2 = 4.0 / h
    for j in range(u.size):
        a_new = a0 * (y[j] - u[j]) - a2 * v[j] - a[j]
        v[j] = v[j] + 0.5 * h * (a[j] + a_new)
        a[j] = a_new
        u[j] = y[j]


@njit(cache=True)
def modal_step(modal_masses, zeta, omw, h, up, vp, diag, rhs):
    """Bridge modes in one step: ``diag[i] a'_i = rhs[i] + f_i`` (``f`` the modal forces).

    ``diag = m_i (1 + h zeta_i omw_i + h^2/4 omw_i^2)``, ``rhs = -m_i (2 zeta_i omw_i vp_i +
    omw_i^2 up_i)``, ``omw`` the pre-warped frequencies of :func:`prewarp`.
    """
    b = 0.25 * h * h
    g = 0.5 * h
    for i in range(omw.size):
        om = omw[i]
        mi = modal_masses[i]
        diag[i] = mi * (1.0 + g * 2.0 * zeta[i] * om + b * om * om)
        rhs[i] = -mi * (2.0 * zeta[i] * om * vp[i] + om * om * up[i])
