"""Human-function forms: named families y(t) with analytic first and second derivatives (docs/model.md section 7.2).

A subject file names a form per human function and gives its coefficients by name. Each form has an integer
code, its coefficient names (the order of the packed array) and one evaluation branch in ``evaluate``; the
engine only sees ``(code, coefficients)`` arrays, so adding a form touches this module and nothing else.

Codes 0-2 are the named forms of docs/model.md section 7.2. Codes 3-5 were added for ``prosim fit``, because
real knees are not one sinusoid or one Gaussian: Ames' canonical walking function ``cwf``, a damped oscillation
plus a constant (A. D. Ames, "First steps toward automatically generating bipedal robotic walking from human
data", Robot Motion and Control 2011, LNCIS 422, Springer 2012), and short Fourier series whose fundamental
frequency ``w`` is a coefficient too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

N_COEFFS = 8
"""Coefficient slots of a packed form: the longest form (``fourier3``) has 8."""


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
        Form("cwf", 3, ("A", "B", "w", "z", "c"), "exp(-z t) (A cos(w t) + B sin(w t)) + c"),
        Form(
            "fourier2",
            4,
            ("a0", "a1", "b1", "a2", "b2", "w"),
            "a0 + a1 cos(w t) + b1 sin(w t) + a2 cos(2 w t) + b2 sin(2 w t)",
        ),
        Form(
            "fourier3",
            5,
            ("a0", "a1", "b1", "a2", "b2", "a3", "b3", "w"),
            "a0 + sum over k = 1..3 of (a_k cos(k w t) + b_k sin(k w t))",
        ),
    )
}


def _fourier(c: np.ndarray, t: float, harmonics: int) -> tuple[float, float, float]:
    """A Fourier series a0 + sum_k (a_k cos(k w t) + b_k sin(k w t)), packed (a0, a1, b1, ..., w)."""
    w = c[2 * harmonics + 1]
    y, d1, d2 = c[0], 0.0, 0.0
    for k in range(1, harmonics + 1):
        a, b, kw = c[2 * k - 1], c[2 * k], k * w
        co, s = math.cos(kw * t), math.sin(kw * t)
        y += a * co + b * s
        d1 += kw * (b * co - a * s)
        d2 -= kw * kw * (a * co + b * s)
    return y, d1, d2


def evaluate(code: int, c: np.ndarray, t: float) -> tuple[float, float, float]:
    """y(t), y'(t), y''(t) of the form ``code`` with packed coefficients ``c`` (N_COEFFS,)."""
    if code == 0:
        return c[0] + c[1] * t, c[1], 0.0
    if code == 1:
        A, w, phi, off = c[0], c[1], c[2], c[3]
        s, co = math.sin(w * t + phi), math.cos(w * t + phi)
        return A * s + off, A * w * co, -A * w * w * s
    if code == 2:
        A, mu, sigma, off = c[0], c[1], c[2], c[3]
        per_sigma = 1.0 / sigma
        r = (t - mu) * per_sigma
        e = A * math.exp(-r * r)
        d1 = -2.0 * r * per_sigma * e
        d2 = (4.0 * r * r - 2.0) * per_sigma * per_sigma * e
        return e + off, d1, d2
    if code == 3:
        # canonical walking function: e^(-z t) g(t) + c, g = A cos(w t) + B sin(w t)
        A, B, w, z, off = c[0], c[1], c[2], c[3], c[4]
        co, s = math.cos(w * t), math.sin(w * t)
        g, g1 = A * co + B * s, w * (B * co - A * s)
        g2 = -w * w * g
        e = math.exp(-z * t)
        return e * g + off, e * (g1 - z * g), e * (g2 - 2.0 * z * g1 + z * z * g)
    if code == 4:
        return _fourier(c, t, 2)
    # code == 5: fourier3
    return _fourier(c, t, 3)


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
