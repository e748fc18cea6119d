"""Least-squares fits of the human functions' forms to the averaged curves (the paper's eq. 8, Table I).

For each candidate form: a grid over the form's nonlinear coefficients (frequency, centre and width, damping)
with the linear ones solved exactly at each grid point (variable projection), then the best few grid points
polished by bounded :func:`scipy.optimize.least_squares` (several starts; the bounds, :func:`bounds`, scale
with the step duration T). The fit's quality is the paper's coefficient of correlation (COR, Pearson's r
between the fitted and the averaged curve) and the rms residual.

**Which form.** Per function, the candidate with the highest ``COR - PARAMETER_PENALTY x (number of
coefficients)`` wins: each extra coefficient has to buy at least :data:`PARAMETER_PENALTY` of correlation.
The hip position is always ``linear`` (the phase variable divides by its slope, docs/model.md section 7.3).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np
from numba import njit
from scipy.optimize import least_squares

from prosim._jit import JIT_OPTIONS, use_engine_cache
from prosim.control.forms import FORMS, evaluate
from prosim.errors import DesignError

__all__ = [
    "CANDIDATES",
    "PARAMETER_PENALTY",
    "FormFit",
    "FunctionFit",
    "bounds",
    "fit_form",
    "fit_function",
    "form_values",
]

PARAMETER_PENALTY = 0.001
"""COR each coefficient must buy (the selection criterion above)."""

CANDIDATES: Mapping[str, tuple[str, ...]] = {
    "hip_position": ("linear",),
    "swing_slope": ("sinusoid", "gaussian", "cwf", "fourier2", "fourier3"),
    "stance_knee": ("sinusoid", "gaussian", "cwf", "fourier2", "fourier3"),
    "swing_knee": ("sinusoid", "gaussian", "cwf", "fourier2", "fourier3"),
}
"""Forms tried for each function, by default."""

STARTS = 4
"""Grid points polished by least squares, per form."""

LINEAR_BOUND = 10.0
"""Bound on amplitudes and offsets (rad, m or dimensionless; real curves are below 2)."""

use_engine_cache()  # before the @njit(cache=True) below: its cache is keyed on the engine's sources (forms.py)


@njit(cache=True, **JIT_OPTIONS)
def _values(code: int, c: np.ndarray, t: np.ndarray) -> np.ndarray:
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = evaluate(code, c, t[k])[0]
    return out


def form_values(form: str, coefficients: Sequence[float] | np.ndarray, t: np.ndarray) -> np.ndarray:
    """y(t) of a form, vectorised over ``t``, coefficients in the registry's order (prosim.control.forms).

    Each sample is the engine's own :func:`prosim.control.forms.evaluate` (one definition of every form),
    compiled as in the engine, so a fitted curve is the curve the walker follows.
    """
    c, t = np.asarray(coefficients, dtype=float), np.asarray(t, dtype=float)
    return _values(FORMS[form].code, np.ascontiguousarray(c), np.ascontiguousarray(t).ravel()).reshape(t.shape)


def bounds(form: str, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) bounds of a form's coefficients for a step of ``duration`` T (s).

    Frequencies are bounded in units of pi/T (one half-wave a step): a sinusoid or a canonical walking
    function between a quarter and 8 half-waves, a Fourier series' fundamental between a period of four steps
    and one step. Gaussian centres lie in [-T, 2T], widths in [0.02 T, 3 T]; damping rates in [-5/T, 20/T].
    """
    w0, L = np.pi / duration, LINEAR_BOUND
    table = {
        "linear": ([-L, -L], [L, L]),
        "sinusoid": ([0.0, 0.25 * w0, -2 * np.pi, -L], [L, 8 * w0, 2 * np.pi, L]),
        "gaussian": ([-L, -duration, 0.02 * duration, -L], [L, 2 * duration, 3 * duration, L]),
        "cwf": ([-L, -L, 0.25 * w0, -5 / duration, -L], [L, L, 8 * w0, 20 / duration, L]),
        "fourier2": ([-L] * 5 + [0.5 * w0], [L] * 5 + [2 * w0]),
        "fourier3": ([-L] * 7 + [0.5 * w0], [L] * 7 + [2 * w0]),
    }
    lo, hi = table[form]
    return np.array(lo, dtype=float), np.array(hi, dtype=float)


def _grid(form: str, duration: float) -> list[tuple[tuple[float, ...], Callable[[np.ndarray], np.ndarray]]]:
    """Grid points of a form's nonlinear coefficients, each with its linear basis (columns over t)."""
    lo, hi = bounds(form, duration)
    out: list[tuple[tuple[float, ...], Callable[[np.ndarray], np.ndarray]]] = []
    if form == "linear":
        out.append(((), lambda t: np.column_stack((np.ones_like(t), t))))
    elif form == "sinusoid":
        for w in np.geomspace(lo[1], hi[1], 48):
            out.append(((w,), partial(_sinusoid_basis, w=w)))
    elif form == "gaussian":
        for mu in np.linspace(lo[1] / 2, hi[1] * 0.75, 19):
            for sigma in np.geomspace(0.04 * duration, 1.5 * duration, 14):
                out.append(((mu, sigma), partial(_gaussian_basis, mu=mu, s=sigma)))
    elif form == "cwf":
        for w in np.geomspace(lo[2], hi[2], 32):
            for z in np.linspace(-3 / duration, 12 / duration, 16):
                out.append(((w, z), partial(_cwf_basis, w=w, z=z)))
    else:
        harmonics = int(form[-1])
        for w in np.geomspace(lo[-1], hi[-1], 32):
            out.append(((w,), partial(_fourier_basis, w=w, n=harmonics)))
    return out


def _sinusoid_basis(t: np.ndarray, w: float) -> np.ndarray:
    return np.column_stack((np.sin(w * t), np.cos(w * t), np.ones_like(t)))


def _gaussian_basis(t: np.ndarray, mu: float, s: float) -> np.ndarray:
    return np.column_stack((np.exp(-(((t - mu) / s) ** 2)), np.ones_like(t)))


def _cwf_basis(t: np.ndarray, w: float, z: float) -> np.ndarray:
    return np.column_stack((np.exp(-z * t) * np.cos(w * t), np.exp(-z * t) * np.sin(w * t), np.ones_like(t)))


def _fourier_basis(t: np.ndarray, w: float, n: int) -> np.ndarray:
    cols = [np.ones_like(t)]
    for k in range(1, n + 1):
        cols += [np.cos(k * w * t), np.sin(k * w * t)]
    return np.column_stack(cols)


def _assemble(form: str, nonlinear: tuple[float, ...], linear: np.ndarray) -> np.ndarray:
    """Full coefficients (registry order) from a grid point and its linear solution."""
    if form == "linear":
        return linear
    if form == "sinusoid":
        a, b, c = linear  # a sin + b cos = A sin(w t + phi)
        return np.array([np.hypot(a, b), nonlinear[0], np.arctan2(b, a), c])
    if form == "gaussian":
        return np.array([linear[0], nonlinear[0], nonlinear[1], linear[1]])
    if form == "cwf":
        return np.array([linear[0], linear[1], nonlinear[0], nonlinear[1], linear[2]])
    return np.concatenate((linear, nonlinear))


def _canonical(form: str, c: np.ndarray) -> np.ndarray:
    """One representative of equivalent coefficients: a sinusoid's A >= 0 and phi in (-pi, pi]."""
    c = c.copy()
    if form == "sinusoid":
        if c[0] < 0:
            c[0], c[2] = -c[0], c[2] + np.pi
        c[2] = np.pi - np.mod(np.pi - c[2], 2 * np.pi)
    if form == "gaussian":
        c[2] = abs(c[2])
    return c


@dataclass(frozen=True)
class FormFit:
    """One form fitted to one curve: its coefficients by name, COR, rms residual and selection score."""

    form: str
    coefficients: Mapping[str, float]
    cor: float
    rms: float

    @property
    def n_coefficients(self) -> int:
        return len(self.coefficients)

    @property
    def score(self) -> float:
        """The selection criterion: COR - PARAMETER_PENALTY x number of coefficients."""
        return self.cor - PARAMETER_PENALTY * self.n_coefficients

    def values(self, t: np.ndarray) -> np.ndarray:
        """The fitted function at ``t`` (s)."""
        return form_values(self.form, list(self.coefficients.values()), t)


@dataclass(frozen=True)
class FunctionFit:
    """The fits of every candidate form to one function's averaged curve; ``best`` is the chosen one."""

    name: str
    best: FormFit
    tried: tuple[FormFit, ...]


def _cor(a: np.ndarray, b: np.ndarray) -> float:
    if np.std(a) == 0 or np.std(b) == 0:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


def fit_form(form: str, tau: np.ndarray, y: np.ndarray, duration: float | None = None) -> FormFit:
    """Least-squares fit of ``form`` to the curve ``y(tau)`` (grid, then bounded least squares from the best
    :data:`STARTS` grid points; see the module docstring)."""
    if form not in FORMS:
        message = f"form {form!r} cannot be fitted; fittable forms: {', '.join(FORMS)}"
        raise DesignError(message, [("forms", message)])
    tau, y = np.asarray(tau, dtype=float), np.asarray(y, dtype=float)
    duration = float(duration if duration is not None else tau[-1] - tau[0])
    lo, hi = bounds(form, duration)
    ranked = []
    for nonlinear, basis in _grid(form, duration):
        X = basis(tau)
        linear, *_ = np.linalg.lstsq(X, y, rcond=None)
        ranked.append((float(np.sum((X @ linear - y) ** 2)), nonlinear, linear))
    ranked.sort(key=lambda r: r[0])
    best_c: np.ndarray | None = None
    best_cost = np.inf
    width = hi - lo
    for _, nonlinear, linear in ranked[:STARTS]:
        start = np.clip(_assemble(form, nonlinear, linear), lo + 1e-9 * width, hi - 1e-9 * width)
        result = least_squares(
            lambda c: form_values(form, c, tau) - y,
            start,
            bounds=(lo, hi),
            x_scale="jac",
            ftol=1e-12,
            xtol=1e-12,
            gtol=1e-12,
            max_nfev=2000,
        )
        if result.cost < best_cost:
            best_c, best_cost = result.x, result.cost
    assert best_c is not None, f"no finite least-squares cost fitting {form!r}"
    c = _canonical(form, best_c)
    fitted = form_values(form, c, tau)
    names = FORMS[form].coefficients
    return FormFit(
        form,
        {k: float(v) for k, v in zip(names, c, strict=True)},
        _cor(fitted, y),
        float(np.sqrt(np.mean((fitted - y) ** 2))),
    )


def fit_function(name: str, tau: np.ndarray, y: np.ndarray, candidates: Sequence[str] | None = None) -> FunctionFit:
    """Fit every candidate form (default :data:`CANDIDATES`) and choose by the criterion of the module."""
    forms = tuple(candidates) if candidates else CANDIDATES[name]
    tried = tuple(fit_form(form, tau, y) for form in forms)
    best = max(tried, key=lambda f: (f.score, -f.n_coefficients))
    return FunctionFit(name, best, tried)
