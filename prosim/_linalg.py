"""Small dense linear algebra of the reference path, with numpy (LAPACK).

The compiled engine has its own explicit loops for the 2x2 to 6x6 systems of this model, where LAPACK's call
overhead would dominate (``prosim/simulate/c/closed_loop.c``: Gaussian elimination with partial pivoting, an
LDL^T solve, Gauss-Jordan inversion; the ``work`` arguments below are the scratch those loops need and keep the
two paths' calls alike). A singular matrix gives a NaN (or inf) inverse, so its condition number is NaN or inf
and the caller reports ``singular_control``, instead of raising.
"""

from __future__ import annotations

import numpy as np


def dot(a, b):
    """a . b for 1-D arrays."""
    return float(a @ b)


def inv_into(A, out, work):
    """A^-1 into ``out`` (NaN where A is singular); ``work`` unused (the C engine's scratch)."""
    out[:, :] = inv(A)


def solve_into(A, b, out, work):
    """x with A[:n, :n] x = b into ``out`` (n = b's size; NaN where that block is singular); ``work`` unused
    (the C engine's scratch)."""
    n = b.shape[0]
    try:
        out[:] = np.linalg.solve(A[:n, :n], b)
    except np.linalg.LinAlgError:
        out[:] = np.nan


def spd_solve_into(M, B, X, k, work):
    """X[:k] = (M^-1 B[:k]^T)^T for a symmetric positive definite M (n, n): k right-hand sides as rows.

    The C engine: one LDL^T factorization (no pivoting, no square roots) serves all k; NaN where M is not
    numerically positive definite (here NaN where it is singular). ``work`` unused (the C engine's scratch)."""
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
