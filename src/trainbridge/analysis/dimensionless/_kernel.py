"""Numba kernel of the dimensionless SIM (see :mod:`trainbridge.analysis.dimensionless.solver`).

Imported lazily (only when a dimensionless passage is computed) so that
``import trainbridge`` does not import numba.
"""

import math

import numpy as np

from trainbridge.solvers._compile import njit


@njit(cache=True)
def newmark_sim(eta, mu, mu1, alpha, zeta, zeta_t, tau_k, h, n_steps):
    """Newmark average-acceleration integration of the dimensionless SIM.

    Unknowns ``u = [xi, zbar_1..zbar_N]``. Rows (dimensionless time ``tau``)::

        (1 + 2 mu mu1 sum phi^2) xi'' + 2 mu sum phi_k zbar_k'' + c_b xi' + k_b xi = 2 sum phi_k
        zbar_k'' + c_t (zbar_k' - phi_k xi') + k_t (zbar_k - phi_k xi) = 0

    with ``c_b = 4 pi zeta``, ``k_b = 4 pi^2``, ``c_t = 4 pi zeta_t eta``,
    ``k_t = 4 pi^2 eta^2``. Each step solves ``S a = r`` with
    ``S = M + h/2 C + h^2/4 K`` by condensing the axle rows onto the bridge row.

    Parameters: fundamental parameters, entry instants ``tau_k`` (N,), step
    ``h`` and number of steps. Returns ``xi`` (n_steps+1,) and ``F/P``
    (n_steps+1, N); start at rest, unloaded bridge, ``tau = 0``.

    An axle that has not reached the bridge is at rest on level rails (``phi_k = 0``, its state
    zero, ``F/P = 1``) and adds exactly nothing to the bridge's row, so with the entry instants in
    ascending order (front axle first) only the axles that have entered are stepped: the same
    numbers, fewer operations.
    """
    n = tau_k.size
    pi = math.pi
    c_b = 4.0 * pi * zeta
    k_b = 4.0 * pi * pi
    c_t = 4.0 * pi * zeta_t * eta
    k_t = 4.0 * pi * pi * eta * eta
    span_time = 1.0 / alpha
    h2 = 0.5 * h
    h4 = 0.25 * h * h
    s_kk = 1.0 + h2 * c_t + h4 * k_t
    g_t = h2 * c_t + h4 * k_t

    u0 = 0.0
    v0 = 0.0
    a0 = 0.0
    u = np.zeros(n)
    v = np.zeros(n)
    a = np.zeros(n)
    phi = np.zeros(n)
    r = np.zeros(n)
    xi_out = np.zeros(n_steps + 1)
    ratio_out = np.ones((n_steps + 1, n))
    ordered = True
    for k in range(1, n):
        if tau_k[k] < tau_k[k - 1]:
            ordered = False
    n_in = 0 if ordered else n  # the axles stepped: those that have entered (all if unordered)

    for step in range(1, n_steps + 1):
        t = step * h
        while n_in < n and t - tau_k[n_in] >= 0.0:
            n_in += 1
        sum_phi = 0.0
        sum_phi2 = 0.0
        for k in range(n_in):
            s = t - tau_k[k]
            if s >= 0.0 and s <= span_time:
                f = math.sin(pi * alpha * s)
            else:
                f = 0.0
            phi[k] = f
            sum_phi += f
            sum_phi2 += f * f
        # predictors
        u0p = u0 + h * v0 + h4 * a0
        v0p = v0 + h2 * a0
        r0 = 2.0 * sum_phi - c_b * v0p - k_b * u0p
        s00 = 1.0 + 2.0 * mu * mu1 * sum_phi2 + h2 * c_b + h4 * k_b
        num = r0
        den = s00
        for k in range(n_in):
            ukp = u[k] + h * v[k] + h4 * a[k]
            vkp = v[k] + h2 * a[k]
            rk = -(c_t * (vkp - phi[k] * v0p) + k_t * (ukp - phi[k] * u0p))
            r[k] = rk
            s0k = 2.0 * mu * phi[k]
            sk0 = -phi[k] * g_t
            num -= s0k * rk / s_kk
            den -= s0k * sk0 / s_kk
        a0_new = num / den
        for k in range(n_in):
            ak = (r[k] + phi[k] * g_t * a0_new) / s_kk
            u[k] = u[k] + h * v[k] + h4 * (a[k] + ak)
            v[k] = v[k] + h2 * (a[k] + ak)
            a[k] = ak
            ratio_out[step, k] = 1.0 - mu * (mu1 * phi[k] * a0_new + ak)
        u0 = u0 + h * v0 + h4 * (a0 + a0_new)
        v0 = v0 + h2 * (a0 + a0_new)
        a0 = a0_new
        xi_out[step] = u0
    return xi_out, ratio_out
