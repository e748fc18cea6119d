"""Krylov methods on a black-box map: Arnoldi's dominant eigenvalues from Jacobian-vector products, and Anderson's
extrapolation of a fixed-point iteration (used by prosim.analysis.orbit; docs/model.md section 9).

Pure numpy: the map enters only through the products or the iterates it is given, so these are tested on
linear maps with known spectra (tests/test_walking.py).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

ARNOLDI_MAX = 7
"""At most this many products: for the 7 reduced coordinates, the full matrix in another basis."""
ARNOLDI_TOL = 1e-9
"""Arnoldi stops when every Ritz value of modulus >= ``ARNOLDI_RELEVANT`` x the largest has a residual
|J y - theta y| below this (y unit): then the dominant eigenvalue is converged well below the central
differences' own noise (~1e-7, measured by varying their step)."""
ARNOLDI_RELEVANT = 0.5


def modulus_order(ev: np.ndarray) -> np.ndarray:
    """The indices that sort ``ev`` by modulus descending (ties: real part, then imaginary part, descending)."""
    return np.lexsort((-ev.imag, -ev.real, -np.abs(ev)))


def by_modulus(ev: np.ndarray) -> np.ndarray:
    """``ev`` sorted by ``modulus_order``."""
    return ev[modulus_order(ev)]


def arnoldi(
    product: Callable[[int, np.ndarray], np.ndarray], start: np.ndarray, most: int = ARNOLDI_MAX
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The dominant eigenvalues of a matrix J known only through ``product(k, v)`` = J v (k counts the products
    from 0, so that a caller may take the first ones more accurately), by Arnoldi's method (Saad, Numerical
    methods for large eigenvalue problems, 2011, ch. 6) from ``start`` with full reorthogonalization.

    Stops when the Ritz values within ``ARNOLDI_RELEVANT`` of the largest have residuals below ``ARNOLDI_TOL``,
    when the Krylov space is invariant, or after ``most`` products. Returns the Ritz values by modulus
    descending, their residuals in the same order, and the Krylov projection V H V^T of J (n, n).
    """
    n = start.size
    V = np.zeros((n, most + 1))
    H = np.zeros((most + 1, most))
    V[:, 0] = start / np.linalg.norm(start)
    k = 0
    theta = resid = np.zeros(0)
    while k < most:
        w = product(k, V[:, k])
        for _ in range(2):  # classical Gram-Schmidt twice: orthogonal to rounding
            c = V[:, : k + 1].T @ w
            H[: k + 1, k] += c
            w = w - V[:, : k + 1] @ c
        beta = float(np.linalg.norm(w))
        H[k + 1, k] = beta
        k += 1
        theta, S = np.linalg.eig(H[:k, :k])
        S = S / np.linalg.norm(S, axis=0)
        resid = beta * np.abs(S[-1, :])
        big = np.abs(theta) >= ARNOLDI_RELEVANT * np.max(np.abs(theta))
        if beta <= ARNOLDI_TOL * max(1.0, float(np.max(np.abs(theta)))) or np.all(resid[big] < ARNOLDI_TOL):
            break
        if k < most:
            V[:, k] = w / beta
    order = modulus_order(theta)
    Vk = V[:, :k]
    return theta[order], resid[order], Vk @ H[:k, :k] @ Vk.T


def anderson(history: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """Anderson's extrapolation (type II; Walker and Ni, SIAM J. Numer. Anal. 49, 2011) from the last accepted
    points' residuals F_i = P(z_i) - z_i and images G_i = P(z_i), oldest first: G_m - dG gamma with gamma the
    least-squares solution of dF gamma = F_m (dF, dG the successive differences)."""
    Fs = np.array([f for f, _ in history]).T
    Gs = np.array([g for _, g in history]).T
    dF, dG = np.diff(Fs, axis=1), np.diff(Gs, axis=1)
    gamma = np.linalg.lstsq(dF, Fs[:, -1], rcond=None)[0]
    return Gs[:, -1] - dG @ gamma


__all__ = ["ARNOLDI_MAX", "ARNOLDI_RELEVANT", "ARNOLDI_TOL", "anderson", "arnoldi", "by_modulus", "modulus_order"]
