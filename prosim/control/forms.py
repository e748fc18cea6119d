"""Human-function forms: named families y(t) with analytic first and second derivatives (spec 7.2).

A subject file names a form per human function and gives its coefficients by name. Each form has an integer
code, its coefficient names (the order of the packed array) and one evaluation branch in ``evaluate``; the
engine only sees ``(code, coefficients)`` arrays, so adding a form touches this module and nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from prosim._jit import jitable

N_COEFFS = 4


@dataclass(frozen=True)
class Form:
    """A named family of human functions."""

    name: str
    code: int
    coefficients: tuple[str, ...]
    formula: str


FORMS: dict[str, Form] = {
    f.name: f
    for f in (
        Form("linear", 0, ("c0", "c1"), "c0 + c1 t"),
        Form("sinusoid", 1, ("A", "w", "phi", "c"), "A sin(w t + phi) + c"),
        Form("gaussian", 2, ("A", "mu", "sigma", "c"), "A exp(-((t - mu)/sigma)^2) + c"),
    )
}


@jitable
def evaluate(code: int, c: np.ndarray, t: float) -> tuple[float, float, float]:
    """y(t), y'(t), y''(t) of the form ``code`` with packed coefficients ``c`` (N_COEFFS,)."""
    if code == 0:
        return c[0] + c[1] * t, c[1], 0.0
    if code == 1:
        A, w, phi, off = c[0], c[1], c[2], c[3]
        s, co = math.sin(w * t + phi), math.cos(w * t + phi)
        return A * s + off, A * w * co, -A * w * w * s
    # code == 2: gaussian
    A, mu, sigma, off = c[0], c[1], c[2], c[3]
    r = (t - mu) / sigma
    e = A * math.exp(-r * r)
    d1 = -2.0 * r / sigma * e
    d2 = (4.0 * r * r - 2.0) / (sigma * sigma) * e
    return e + off, d1, d2


def pack(form: str, coefficients: dict[str, float]) -> tuple[int, np.ndarray]:
    """(code, packed coefficients) for a named form; raises ``KeyError``/``ValueError`` with the fix."""
    if form not in FORMS:
        raise KeyError(f"unknown form {form!r}; known forms: {', '.join(FORMS)}")
    f = FORMS[form]
    given, wanted = set(coefficients), set(f.coefficients)
    if given != wanted:
        raise ValueError(
            f"form {form!r} ({f.formula}) takes coefficients {', '.join(f.coefficients)}; "
            f"got {', '.join(sorted(given)) or 'none'}"
        )
    if form == "gaussian" and coefficients["sigma"] == 0.0:
        raise ValueError("form 'gaussian' needs sigma != 0")
    out = np.zeros(N_COEFFS)
    out[: len(f.coefficients)] = [coefficients[k] for k in f.coefficients]
    return f.code, out
