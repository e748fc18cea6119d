"""Small dense linear algebra shared by the reference path and the compiled engine.

Each function is plain numpy when called from Python (the reference path: what a careful user writes) and has
a numba implementation for compiled callers: explicit loops for the 2x2 to 6x6 systems of this model, where
LAPACK's call overhead would dominate. A singular matrix gives a NaN (or inf) inverse, so its condition number
is NaN or inf and the caller reports ``singular_control``, instead of raising.
"""

from __future__ import annotations

import numpy as np
from numba.extending import overload, register_jitable

from prosim._jit import JIT_OPTIONS, OVERLOAD_OPTIONS


def dot(a, b):
    """a . b for 1-D arrays."""
    return float(a @ b)


def inv_into(A, out, work):
    """A^-1 into ``out`` (NaN where A is singular); ``work`` (n, 2n) is scratch for the compiled version."""
    out[:, :] = inv(A)


def solve_into(A, b, out, work):
    """x with A[:n, :n] x = b into ``out`` (n = b's size; NaN where that block is singular); ``work`` (n, n + 1)
    or larger is scratch for the compiled version."""
    n = b.shape[0]
    try:
        out[:] = np.linalg.solve(A[:n, :n], b)
    except np.linalg.LinAlgError:
        out[:] = np.nan


def spd_solve_into(M, B, X, k, work):
    """X[:k] = (M^-1 B[:k]^T)^T for a symmetric positive definite M (n, n): k right-hand sides as rows.

    Compiled: one LDL^T factorization (no pivoting, no square roots) serves all k; NaN where M is not
    numerically positive definite (NaN where it is singular in Python). ``work`` (n, n + 2) or larger is scratch
    for the compiled version."""
    try:
        X[:k] = np.linalg.solve(M, B[:k].T).T
    except np.linalg.LinAlgError:
        X[:k] = np.nan


def matvec_into(A, x, out):
    """A x into ``out``."""
    out[:] = A @ x


def inv(A):
    """A^-1, NaN where A is singular."""
    try:
        return np.linalg.inv(A)
    except np.linalg.LinAlgError:
        return np.full(A.shape, np.nan)


def norm1(A):
    """The matrix 1-norm (largest absolute column sum)."""
    return float(np.abs(A).sum(axis=0).max())


@overload(dot, jit_options=OVERLOAD_OPTIONS)
def _dot(a, b):
    def impl(a, b):
        acc = 0.0
        for i in range(a.shape[0]):
            acc += a[i] * b[i]
        return acc

    return impl


@overload(matvec_into, jit_options=OVERLOAD_OPTIONS)
def _matvec_into(A, x, out):
    def impl(A, x, out):
        n, m = A.shape
        for i in range(n):
            acc = 0.0
            for j in range(m):
                acc += A[i, j] * x[j]
            out[i] = acc

    return impl


@register_jitable(**JIT_OPTIONS)
def _pivot(w, c, n, width):
    """Partial pivoting at column c of the n-row tableau ``w``: swap the row with the largest |w[r, c]|, r >= c,
    into row c (columns c..width-1; the earlier ones are zero in both rows). False if the column is all zero."""
    piv = c
    big = abs(w[c, c])
    for r in range(c + 1, n):
        if abs(w[r, c]) > big:
            big, piv = abs(w[r, c]), r
    if big == 0.0:
        return False
    if piv != c:
        for j in range(c, width):
            w[c, j], w[piv, j] = w[piv, j], w[c, j]
    return True


@register_jitable(**JIT_OPTIONS)
def _gauss(A, b, out, w, n):
    """Gaussian elimination with partial pivoting on [A[:n, :n] | b] in ``w``, then back substitution."""
    for i in range(n):
        for j in range(n):
            w[i, j] = A[i, j]
        w[i, n] = b[i]
    for c in range(n):
        if not _pivot(w, c, n, n + 1):
            for i in range(n):
                out[i] = np.nan
            return
        d = 1.0 / w[c, c]
        w[c, c] = d  # kept for the back substitution: one division per pivot
        for r in range(c + 1, n):
            m = w[r, c] * d
            for j in range(c + 1, n + 1):
                w[r, j] -= m * w[c, j]
    for i in range(n - 1, -1, -1):
        acc = w[i, n]
        for j in range(i + 1, n):
            acc -= w[i, j] * out[j]
        out[i] = acc * w[i, i]


@overload(solve_into, jit_options=OVERLOAD_OPTIONS)
def _solve_into(A, b, out, work):
    def impl(A, b, out, work):
        n = b.shape[0]
        if n == 4:  # the sizes of this model's systems as constants, so the compiler unrolls the loops
            _gauss(A, b, out, work, 4)
        elif n == 2:
            _gauss(A, b, out, work, 2)
        else:
            _gauss(A, b, out, work, n)

    return impl


@register_jitable(**JIT_OPTIONS)
def _ldl_solve(M, B, X, k, L, n):
    """LDL^T of M in L (L strictly below the diagonal, D in column n, 1/D in column n + 1), then k solves."""
    for j in range(n):
        d = M[j, j]
        for m in range(j):
            d -= L[j, m] * L[j, m] * L[m, n]
        if not d > 0.0:
            for r in range(k):
                for i in range(n):
                    X[r, i] = np.nan
            return
        L[j, n] = d
        L[j, n + 1] = 1.0 / d
        for i in range(j + 1, n):
            acc = M[i, j]
            for m in range(j):
                acc -= L[i, m] * L[j, m] * L[m, n]
            L[i, j] = acc * L[j, n + 1]
    for r in range(k):
        for i in range(n):  # L y = b
            acc = B[r, i]
            for m in range(i):
                acc -= L[i, m] * X[r, m]
            X[r, i] = acc
        for i in range(n):  # D z = y
            X[r, i] *= L[i, n + 1]
        for i in range(n - 1, -1, -1):  # L^T x = z
            acc = X[r, i]
            for m in range(i + 1, n):
                acc -= L[m, i] * X[r, m]
            X[r, i] = acc


@register_jitable(**JIT_OPTIONS)
def _ldl4_solve(M, B, X, k):
    """``_ldl_solve`` for this model's n = 4, in local scalars: the factor never goes through memory, so the
    compiler keeps it in registers (an array's stores would force reloads, as it cannot rule out aliasing)."""
    m00, m10, m20, m30 = M[0, 0], M[1, 0], M[2, 0], M[3, 0]
    m11, m21, m31, m22, m32, m33 = M[1, 1], M[2, 1], M[3, 1], M[2, 2], M[3, 2], M[3, 3]
    # M = L D L^T; v_ij = l_ij d_j
    d0 = m00
    e0 = 1.0 / d0
    l10, l20, l30 = m10 * e0, m20 * e0, m30 * e0
    d1 = m11 - l10 * m10
    e1 = 1.0 / d1
    v21, v31 = m21 - l20 * m10, m31 - l30 * m10
    l21, l31 = v21 * e1, v31 * e1
    d2 = m22 - l20 * m20 - l21 * v21
    e2 = 1.0 / d2
    v32 = m32 - l30 * m20 - l31 * v21
    l32 = v32 * e2
    d3 = m33 - l30 * m30 - l31 * v31 - l32 * v32
    e3 = 1.0 / d3
    if not (d0 > 0.0 and d1 > 0.0 and d2 > 0.0 and d3 > 0.0):
        for r in range(k):
            for i in range(4):
                X[r, i] = np.nan
        return
    for r in range(k):
        y0 = B[r, 0]
        y1 = B[r, 1] - l10 * y0
        y2 = B[r, 2] - l20 * y0 - l21 * y1
        y3 = B[r, 3] - l30 * y0 - l31 * y1 - l32 * y2
        x3 = y3 * e3
        x2 = y2 * e2 - l32 * x3
        x1 = y1 * e1 - l21 * x2 - l31 * x3
        x0 = y0 * e0 - l10 * x1 - l20 * x2 - l30 * x3
        X[r, 0], X[r, 1], X[r, 2], X[r, 3] = x0, x1, x2, x3


@overload(spd_solve_into, jit_options=OVERLOAD_OPTIONS)
def _spd_solve_into(M, B, X, k, work):
    def impl(M, B, X, k, work):
        n = M.shape[0]
        if n == 4:
            _ldl4_solve(M, B, X, k)
        else:
            _ldl_solve(M, B, X, k, work, n)

    return impl


@overload(inv_into, jit_options=OVERLOAD_OPTIONS)
def _inv_into(A, out, work):
    def impl(A, out, work):
        n = A.shape[0]
        w = work
        for i in range(n):  # [A | I] reduced to [I | A^-1] by Gauss-Jordan with partial pivoting
            for j in range(n):
                w[i, j] = A[i, j]
                w[i, n + j] = 1.0 if i == j else 0.0
        for c in range(n):
            if not _pivot(w, c, n, 2 * n):
                for i in range(n):
                    for j in range(n):
                        out[i, j] = np.nan
                return
            d = 1.0 / w[c, c]
            for j in range(c, 2 * n):
                w[c, j] *= d
            for r in range(n):
                if r != c:
                    m = w[r, c]
                    for j in range(c, 2 * n):
                        w[r, j] -= m * w[c, j]
        for i in range(n):
            for j in range(n):
                out[i, j] = w[i, n + j]

    return impl


@overload(norm1, jit_options=OVERLOAD_OPTIONS)
def _norm1(A):
    def impl(A):
        n, m = A.shape
        best = 0.0
        for j in range(m):
            s = 0.0
            for i in range(n):
                s += abs(A[i, j])
            if s != s:  # a NaN column makes the norm NaN, as numpy's
                return s
            if s > best:
                best = s
        return best

    return impl
