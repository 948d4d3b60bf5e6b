"""Exact step of damped modal oscillators under forcing linear over the step (numba).

Mode ``i`` (modal mass ``m``, circular frequency ``omega``, damping ratio ``zeta < 1``):
``m (q'' + 2 zeta omega q' + omega^2 q) = f(s)``, ``f(s) = f0 + (f1 - f0) s / h`` on ``0 <= s <= h``.
With ``k = m omega^2``, ``c = 2 m zeta omega`` and ``beta = (f1 - f0) / h`` the particular
solution is ``q_p(s) = f(s) / k - beta c / k^2`` (``q_p' = beta / k``), and the rest is the damped
free vibration of ``(q0 - q_p(0), v0 - beta / k)``, propagated by

``E = e^{-zeta omega s} [[cos + r sin, sin / omega_d], [-omega^2 sin / omega_d, cos - r sin]]``,
``omega_d = omega sqrt(1 - zeta^2)``, ``r = zeta omega / omega_d`` (arguments ``omega_d s``).

So the end state is affine in the end force:
``q1 = U0 + a1 f1``, ``v1 = V0 + b1 f1``, ``q1'' = A0 + c2 f1`` with
``U0 = E11 q0 + E12 v0 + a0 f0``, ``V0 = E21 q0 + E22 v0 + b0 f0``, ``A0 = -2 zeta omega V0 - omega^2 U0``,
``c2 = 1/m - 2 zeta omega b1 - omega^2 a1``. For ``omega h`` below :data:`SERIES_BELOW` the ramp
coefficients (whose closed form cancels as ``(omega h)^-3``) come from the power series of the
unit impulse response ``g(t) = sum_n c_n t^n`` (``c_1 = 1``, ``c_{n+2} = -(2 zeta omega (n+1)
c_{n+1} + omega^2 c_n) / ((n+2)(n+1))``): ``m a0 = sum c_n h^{n+1}/(n+2)``, ``m a1 = sum c_n
h^{n+1}/((n+1)(n+2))``, ``m b0 = sum c_n h^n n/(n+1)``, ``m b1 = sum c_n h^n/(n+1)``. Exact for
any ``omega h`` (no period elongation, no numerical damping); the only approximation is the
forcing over the step. On top of the ramp, a mode also takes an in-step correction
``p(sigma) = sum_{n <= 4} p_n sigma^n`` (``sigma = s / h``)
that vanishes at both ends (:func:`poly_response`: the part of the modal force ``sum_k F_k
phi_i(x_k)`` that is not linear over the step, see :mod:`trainbridge.solvers._coupled_kernels`),
so the end state stays affine in the end force. Checked in ``tests/test_coupled_exact.py``
against DOP853 (a ramp, a quartic force), the static limit and the travelling-load solver.
"""

from __future__ import annotations

import math

from ._compile import njit

SERIES_BELOW = 0.5
"""``omega h`` below which the ramp coefficients are summed as power series."""


@njit(cache=True, _nrt=False)
def step_coefficients(omega, zeta, mass, h, coef):
    """Per-mode coefficients of one step of length ``h`` [s] into ``coef`` (nm, 8):
    ``E11, E12, E21, E22, a0, a1, b0, b1`` (see the module docstring)."""
    for i in range(omega.size):
        w = omega[i]
        z = zeta[i]
        k = mass[i] * w * w
        c = 2.0 * mass[i] * z * w
        wd = w * math.sqrt(1.0 - z * z)
        e = math.exp(-z * w * h)
        cs = math.cos(wd * h)
        sn = math.sin(wd * h)
        r = z * w / wd
        e11 = e * (cs + r * sn)
        e12 = e * sn / wd
        e21 = -e * w * w * sn / wd
        e22 = e * (cs - r * sn)
        ckh = c / (k * k * h)
        kh = 1.0 / (k * h)
        coef[i, 0] = e11
        coef[i, 1] = e12
        coef[i, 2] = e21
        coef[i, 3] = e22
        if w * h >= SERIES_BELOW:
            coef[i, 4] = ckh - e11 * (1.0 / k + ckh) + e12 * kh
            coef[i, 5] = 1.0 / k - ckh + e11 * ckh - e12 * kh
            coef[i, 6] = -kh - e21 * (1.0 / k + ckh) + e22 * kh
            coef[i, 7] = kh + e21 * ckh - e22 * kh
            continue
        # power series of g(t) = e^{-zeta w t} sin(wd t) / wd: terms c_n h^n
        sa0 = 0.0
        sa1 = 0.0
        sb0 = 0.0
        sb1 = 0.0
        tm2 = 0.0  # c_{n-2} h^{n-2}
        tm1 = h  # c_1 h
        sa0 += tm1 * h / 3.0
        sa1 += tm1 * h / 6.0
        sb0 += tm1 * 0.5
        sb1 += tm1 * 0.5
        tm2 = 0.0
        for n in range(2, 60):
            # c_n = -(2 zeta w (n-1) c_{n-1} + w^2 c_{n-2}) / (n (n-1))
            t = -(2.0 * z * w * (n - 1) * tm1 * h + w * w * tm2 * h * h) / (n * (n - 1.0))
            sa0 += t * h / (n + 2.0)
            sa1 += t * h / ((n + 1.0) * (n + 2.0))
            sb0 += t * n / (n + 1.0)
            sb1 += t / (n + 1.0)
            tm2 = tm1
            tm1 = t
            if abs(t) <= 1e-18 * h and abs(tm2) <= 1e-18 * h:
                break
        mi = mass[i]
        coef[i, 4] = sa0 / mi
        coef[i, 5] = sa1 / mi
        coef[i, 6] = sb0 / mi
        coef[i, 7] = sb1 / mi


@njit(cache=True, _nrt=False, inline="always")
def affine_step(omega, zeta, mass, coef, u, v, a, f0, U0, V0, A0, s0, s1, s2):
    """End state of every mode as an affine function of its end force ``f1``:
    ``q1 = U0 + s0 f1``, ``q1' = V0 + s1 f1``, ``q1'' = A0 + s2 f1``.

    ``f0`` receives the start force ``m (a + 2 zeta omega v + omega^2 u)`` (the modal equation
    at the start of the step, state ``u, v, a``)."""
    for i in range(omega.size):
        w = omega[i]
        zw = 2.0 * zeta[i] * w
        w2 = w * w
        fi = mass[i] * (a[i] + zw * v[i] + w2 * u[i])
        f0[i] = fi
        U0[i] = coef[i, 0] * u[i] + coef[i, 1] * v[i] + coef[i, 4] * fi
        V0[i] = coef[i, 2] * u[i] + coef[i, 3] * v[i] + coef[i, 6] * fi
        A0[i] = -zw * V0[i] - w2 * U0[i]
        s0[i] = coef[i, 5]
        s1[i] = coef[i, 7]
        s2[i] = 1.0 / mass[i] - zw * coef[i, 7] - w2 * coef[i, 5]


@njit(cache=True, _nrt=False)
def propagator(i, omega, zeta, tau):
    """``(omega_d, e^{-zeta omega tau}, cos(omega_d tau), sin(omega_d tau))`` of mode ``i``."""
    w = omega[i]
    z = zeta[i]
    wd = w * math.sqrt(1.0 - z * z)
    return wd, math.exp(-z * w * tau), math.cos(wd * tau), math.sin(wd * tau)


@njit(cache=True, _nrt=False)
def state_at(i, omega, zeta, mass, u, v, f0, f1, h, tau):
    """Exact ``(q, q', q'')`` of mode ``i`` at ``tau`` in ``[0, h]`` into the step that starts
    from ``(u, v)`` under the force ramp ``f0 -> f1``."""
    wd, e, cs, sn = propagator(i, omega, zeta, tau)
    return ramp_state(i, omega, zeta, mass, u, v, f0, f1, h, tau, wd, e, cs, sn)


@njit(cache=True, _nrt=False)
def ramp_state(i, omega, zeta, mass, u, v, f0, f1, h, tau, wd, e, cs, sn):
    """:func:`state_at` with the :func:`propagator` values at ``tau`` given (tabulated per step size)."""
    w = omega[i]
    z = zeta[i]
    k = mass[i] * w * w
    c = 2.0 * mass[i] * z * w
    beta = (f1 - f0) / h
    qp0 = f0 / k - beta * c / (k * k)
    hq = u[i] - qp0
    hv = v[i] - beta / k
    r = z * w / wd
    q = qp0 + beta * tau / k + e * ((cs + r * sn) * hq + sn / wd * hv)
    qd = beta / k + e * (-w * w * sn / wd * hq + (cs - r * sn) * hv)
    ft = f0 + beta * tau
    return q, qd, ft / mass[i] - 2.0 * z * w * qd - w * w * q


CORRECTION_DEGREE = 4
"""Highest power of ``sigma = s / h`` in the in-step force correction (:func:`poly_response`)."""


@njit(cache=True, _nrt=False)
def poly_response(i, omega, zeta, mass, p, h, tau):
    """Exact ``(q, q', q'')`` at ``tau`` in ``[0, h]`` of mode ``i`` from rest under the force
    ``p(sigma) = sum_n p[i, n] sigma^n``, ``sigma = s / h``, ``n <= 4`` [N] (``p`` one row per mode).

    For ``omega h`` at or above :data:`SERIES_BELOW`: the polynomial particular solution
    ``q_p = sum a_n s^n`` (``k a_n = P_n - c (n+1) a_{n+1} - m (n+2)(n+1) a_{n+2}``,
    ``P_n = p[n] / h^n``) plus the damped free vibration of ``(-a_0, -a_1)``. Below it, the
    Duhamel integral term by term with the power series of the impulse response
    (``int_0^tau (tau - s)^j s^n ds = tau^{j+n+1} j! n! / (j+n+1)!``), so that nothing cancels."""
    w = omega[i]
    z = zeta[i]
    m = mass[i]
    rho = tau / h
    pt = 0.0  # p(rho)
    for n in range(CORRECTION_DEGREE, -1, -1):
        pt = pt * rho + p[i, n]
    if tau <= 0.0:
        return 0.0, 0.0, pt / m
    if w * h >= SERIES_BELOW:
        k = m * w * w
        c = 2.0 * m * z * w
        a4 = p[i, 4] / (h ** 4 * k)
        a3 = (p[i, 3] / h ** 3 - 4.0 * c * a4) / k
        a2 = (p[i, 2] / (h * h) - 3.0 * c * a3 - 12.0 * m * a4) / k
        a1 = (p[i, 1] / h - 2.0 * c * a2 - 6.0 * m * a3) / k
        a0 = (p[i, 0] - c * a1 - 2.0 * m * a2) / k
        qp = a0 + tau * (a1 + tau * (a2 + tau * (a3 + tau * a4)))
        vp = a1 + tau * (2.0 * a2 + tau * (3.0 * a3 + tau * 4.0 * a4))
        wd = w * math.sqrt(1.0 - z * z)
        e = math.exp(-z * w * tau)
        cs = math.cos(wd * tau)
        sn = math.sin(wd * tau)
        r = z * w / wd
        q = qp - e * ((cs + r * sn) * a0 + sn / wd * a1)
        qd = vp - e * (-w * w * sn / wd * a0 + (cs - r * sn) * a1)
    else:
        # T_j = c_j tau^j of g(t) = sum c_j t^j: T_1 = tau, T_j from the recurrence of the module docstring
        q = 0.0
        qd = 0.0
        tm2 = 0.0
        tm1 = tau
        j = 1
        while True:
            # weights j! n! / (j+n+1)! (q) and j! n! / (j+n)! (q'), summed over n with p[i, n] rho^n
            sq = 0.0
            sv = 0.0
            wq = 1.0 / (j + 1.0)
            wv = 1.0
            rn = 1.0
            for n in range(CORRECTION_DEGREE + 1):
                if n > 0:
                    wq *= n / (j + n + 1.0)
                    wv *= n / (j + n + 0.0)
                    rn *= rho
                sq += p[i, n] * rn * wq
                sv += p[i, n] * rn * wv
            q += tm1 * sq
            qd += tm1 * sv
            j += 1
            if j >= 60:
                break
            t = -(2.0 * z * w * (j - 1) * tm1 * tau + w * w * tm2 * tau * tau) / (j * (j - 1.0))
            tm2 = tm1
            tm1 = t
            if abs(t) <= 1e-18 * tau and abs(tm2) <= 1e-18 * tau:
                break
        q *= tau / m
        qd /= m
    return q, qd, pt / m - 2.0 * z * w * qd - w * w * q


SUB_STEP_PHASE = 0.7
"""Largest ``omega_M h_sub`` [rad] of the highest mode over one read-out sub-interval (9 per
period): the cubic Hermite estimate of an extremum is then within about ``0.7^4 / 384 = 6e-4``
of the mode's amplitude, well inside :data:`MARGIN`, so no extremum that may matter is missed."""

MARGIN = 0.01
"""A Hermite candidate within this fraction of the largest value so far is located exactly."""

NEWTON = 3
"""Newton iterations that locate a candidate extremum on the exact solution."""


@njit(cache=True, _nrt=False, inline="always")
def cubic_extrema(h, y0, m0, y1, m1, out):
    """Interior extrema of the cubic Hermite interpolant of ``(y0, m0)``, ``(y1, m1)`` on ``[0, h]``:
    ``out[2 k]`` the time, ``out[2 k + 1]`` the interpolant's ``|value|`` there; returns their
    number (0 to 2). Used only to place the exact read-out."""
    a1 = h * m0
    a2 = 3.0 * (y1 - y0) - h * (2.0 * m0 + m1)
    a3 = 2.0 * (y0 - y1) + h * (m0 + m1)
    n = 0
    if abs(a3) <= 1e-12 * (abs(a1) + abs(a2)):
        if a2 != 0.0:
            r = -a1 / (2.0 * a2)
            if 0.0 < r < 1.0:
                out[0] = r * h
                out[1] = abs(y0 + r * (a1 + r * a2))
                n = 1
        return n
    disc = a2 * a2 - 3.0 * a1 * a3
    if disc < 0.0:
        return 0
    sq = math.sqrt(disc)
    for sgn in (1.0, -1.0):
        r = (-a2 + sgn * sq) / (3.0 * a3)
        if 0.0 < r < 1.0:
            out[2 * n] = r * h
            out[2 * n + 1] = abs(y0 + r * (a1 + r * (a2 + r * a3)))
            n += 1
    return n


@njit(cache=True, _nrt=False, inline="always")
def poly_derivs(p, i, rho):
    """``dp/dsigma`` and ``d2p/dsigma2`` of ``p(sigma) = sum_n p[i, n] sigma^n`` at ``rho``."""
    d1 = 0.0
    d2 = 0.0
    for n in range(CORRECTION_DEGREE, 0, -1):
        d1 = d1 * rho + n * p[i, n]
    for n in range(CORRECTION_DEGREE, 1, -1):
        d2 = d2 * rho + n * (n - 1) * p[i, n]
    return d1, d2


@njit(cache=True, _nrt=False)
def output_at(rows, j, omega, zeta, mass, u, v, f0, f1, cpoly, h, tau, kind):
    """Output ``rows[j] . q`` (``kind`` 0) or ``rows[j] . q''`` (``kind`` 1) at ``tau`` into the step, exactly,
    with its first two time derivatives, under the force ramp ``f0 -> f1`` plus the in-step
    correction ``cpoly`` (:func:`poly_response`)."""
    y = 0.0
    d1 = 0.0
    d2 = 0.0
    rho = tau / h
    for i in range(omega.size):
        q, qd, qa = state_at(i, omega, zeta, mass, u, v, f0[i], f1[i], h, tau)
        cq, cv, ca = poly_response(i, omega, zeta, mass, cpoly, h, tau)
        q += cq
        qd += cv
        qa += ca
        zw = 2.0 * zeta[i] * omega[i]
        w2 = omega[i] * omega[i]
        r = rows[j, i]
        if kind == 0:
            y += r * q
            d1 += r * qd
            d2 += r * qa
        else:
            p1, p2 = poly_derivs(cpoly, i, rho)
            jk = ((f1[i] - f0[i]) + p1) / (h * mass[i]) - zw * qa - w2 * qd
            y += r * qa
            d1 += r * jk
            d2 += r * (p2 / (h * h * mass[i]) - zw * jk - w2 * qa)
    return y, d1, d2


@njit(cache=True, _nrt=False)
def locate(rows, j, omega, zeta, mass, u, v, f0, f1, cpoly, h, tau, lo, hi, kind):
    """Largest ``|output rows[j]|`` met by Newton iterations on its exact derivative from ``tau`` in ``[lo, hi]``."""
    best = 0.0
    for _ in range(NEWTON + 1):
        y, d1, d2 = output_at(rows, j, omega, zeta, mass, u, v, f0, f1, cpoly, h, tau, kind)
        best = max(best, abs(y))
        if d2 == 0.0:
            break
        step = -d1 / d2
        tau = min(max(tau + step, lo), hi)
        if abs(step) <= 1e-12 * h:
            break
    return best

