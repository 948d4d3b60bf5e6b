"""Small dense linear systems inside the numba kernels (a few dozen unknowns at most).

Written out rather than ``np.linalg``: numba's ``np.linalg`` calls SciPy's LAPACK, which must be
present where the kernels are compiled, and the wheel's kernels are compiled with numba and numpy
only (docs/architecture.md, "Compilation").
"""

from __future__ import annotations

from ._compile import njit


@njit(cache=True, _nrt=False)
def solve_small(a, b, n):
    """Solve the n x n system ``a x = b`` in place: ``b`` becomes ``x``, ``a`` is overwritten (Gaussian
    elimination, partial pivoting). Returns nothing: compiled without numba's reference counting, it
    must not hand an array back to a caller that counts references."""
    for col in range(n):
        p = col
        best = abs(a[col, col])
        for r in range(col + 1, n):
            if abs(a[r, col]) > best:
                best = abs(a[r, col])
                p = r
        if p != col:
            for j in range(n):
                tmp = a[col, j]
                a[col, j] = a[p, j]
                a[p, j] = tmp
            tmp = b[col]
            b[col] = b[p]
            b[p] = tmp
        piv = a[col, col]
        for r in range(col + 1, n):
            f = a[r, col] / piv
            if f != 0.0:
                for j in range(col, n):
                    a[r, j] -= f * a[col, j]
                b[r] -= f * b[col]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for j in range(r + 1, n):
            s -= a[r, j] * b[j]
        b[r] = s / a[r, r]
