"""Least-squares fits of the human functions' forms to the averaged curves (the paper's eq. 8, Table I).

For each candidate form: a grid over the form's nonlinear coefficients (frequency, centre and width, damping)
with the linear ones solved exactly at each grid point (variable projection), then the best few grid points
polished by bounded :func:`scipy.optimize.least_squares` (several starts; the bounds, :func:`bounds`, scale
with the step duration T). The fit's quality is the paper's coefficient of correlation (COR, Pearson's r
between the fitted and the averaged curve), the rms residual and the NRMSE (the rms residual over the averaged
curve's range). The spread of the steps themselves is their coefficient of multiple correlation (CMC, Kadaba et
al. 1989; :func:`prosim.analysis.fit.kinematics.cmc`).

**Which form.** A candidate is *rejected* when

- a coefficient sits at its bound (:func:`bounds`; within :data:`AT_BOUND` of the bound's width): the least
  squares stopped at an arbitrary wall, not at a minimum, and the form is not an honest description of the data;
- it leaves the data's range by more than :data:`EXTRAPOLATION_MARGIN` over [T, :data:`EXTRAPOLATION` T]: the
  model's step can last longer than the person's (0.61 s against 0.542 s on the shipped trial), and there the
  walker follows the function where no data constrain it. The hip position (linear) is exempt: it is meant to
  go on rising.

Of the others, per function, the candidate with the highest ``COR - PARAMETER_PENALTY x (number of
coefficients)`` wins: each extra coefficient has to buy at least :data:`PARAMETER_PENALTY` of correlation.
If every candidate is rejected the fit is an error naming why. The hip position is always ``linear`` (the phase
variable divides by its slope, docs/model.md section 7.3).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import partial

import numpy as np
from scipy.optimize import least_squares

from prosim.control.forms import FORMS
from prosim.errors import DesignError
from prosim.simulate import compiled

__all__ = [
    "AT_BOUND",
    "CANDIDATES",
    "EXTRAPOLATION",
    "EXTRAPOLATION_MARGIN",
    "PARAMETER_PENALTY",
    "FormFit",
    "FunctionFit",
    "bounds",
    "fit_form",
    "fit_function",
    "form_values",
    "overshoot",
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

AT_BOUND = 1e-6
"""A coefficient within this fraction of its bounds' width from a bound is at the bound."""

EXTRAPOLATION = 1.3
"""The fitted function is checked over [T, EXTRAPOLATION x T], T the mean step (the model's step is longer)."""

EXTRAPOLATION_MARGIN: Mapping[str, tuple[float, str]] = {
    "swing_slope": (0.1, "range"),
    "stance_knee": (0.1, "absolute"),
    "swing_knee": (0.1, "absolute"),
}
"""How far beyond the data's range [min, max] a function may go over [T, EXTRAPOLATION T]: the knees 0.1 rad,
the slope 10 % of the data's range (peak to peak); the hip position is not checked."""


def form_values(form: str, coefficients: Sequence[float] | np.ndarray, t: np.ndarray) -> np.ndarray:
    """y(t) of a form, vectorised over ``t``, coefficients in the registry's order (prosim.control.forms).

    Each sample is the compiled engine's own evaluation of the form (``evaluate`` of prosim/simulate/c, the port
    of :func:`prosim.control.forms.evaluate`), so a fitted curve is the curve the walker follows.
    """
    return compiled.form_values(FORMS[form].code, np.asarray(coefficients, dtype=float), np.asarray(t, dtype=float))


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
    """One form fitted to one curve: its coefficients by name, COR, rms residual, NRMSE and selection score.

    ``at_bound`` names the coefficients at a bound; ``overshoot`` is how far (the function's units) it leaves
    the data's range by more than ``margin`` over [T, EXTRAPOLATION T] (0 when it stays inside, or unchecked).
    """

    form: str
    coefficients: Mapping[str, float]
    cor: float
    rms: float
    nrmse: float = float("nan")
    at_bound: tuple[str, ...] = ()
    overshoot: float = 0.0
    margin: float = float("inf")

    @property
    def rejected(self) -> str | None:
        """Why the form may not be chosen (module docstring), or None."""
        why = []
        if self.at_bound:
            why.append(f"{', '.join(self.at_bound)} at {'its bound' if len(self.at_bound) == 1 else 'their bounds'}")
        if self.overshoot > 0:
            why.append(
                f"leaves the data's range by {self.margin + self.overshoot:.3g} (more than {self.margin:.3g}) over "
                f"[T, {EXTRAPOLATION:g} T]"
            )
        return "; ".join(why) or None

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
    names = FORMS[form].coefficients
    wall = AT_BOUND * width
    at_bound = tuple(
        n for n, v, a, b, tol in zip(names, best_c, lo, hi, wall, strict=True) if v - a <= tol or b - v <= tol
    )
    c = _canonical(form, best_c)
    fitted = form_values(form, c, tau)
    rms = float(np.sqrt(np.mean((fitted - y) ** 2)))
    span = float(np.ptp(y))
    return FormFit(
        form,
        {k: float(v) for k, v in zip(names, c, strict=True)},
        _cor(fitted, y),
        rms,
        rms / span if span > 0 else float("inf"),
        at_bound,
    )


def overshoot(name: str, fit: FormFit, y: np.ndarray, duration: float) -> tuple[float, float]:
    """(overshoot, margin): how far ``fit`` leaves the range of the curve ``y`` beyond the allowed margin over
    [T, EXTRAPOLATION T] (0 inside it), and the margin (:data:`EXTRAPOLATION_MARGIN`; inf when unchecked)."""
    if name not in EXTRAPOLATION_MARGIN:
        return 0.0, float("inf")
    size, how = EXTRAPOLATION_MARGIN[name]
    margin = size * float(np.ptp(y)) if how == "range" else size
    beyond = fit.values(np.linspace(duration, EXTRAPOLATION * duration, 61))
    excess = max(float(np.max(beyond)) - float(np.max(y)), float(np.min(y)) - float(np.min(beyond))) - margin
    return max(0.0, excess), margin


def fit_function(name: str, tau: np.ndarray, y: np.ndarray, candidates: Sequence[str] | None = None) -> FunctionFit:
    """Fit every candidate form (default :data:`CANDIDATES`) and choose by the criterion of the module.

    Raises
    ------
    DesignError
        If every candidate is rejected (a coefficient at its bound, or out of range beyond the step).
    """
    forms = tuple(candidates) if candidates else CANDIDATES[name]
    duration = float(tau[-1] - tau[0])
    tried = []
    for form in forms:
        fitted = fit_form(form, tau, y)
        excess, margin = overshoot(name, fitted, y, duration)
        tried.append(replace(fitted, overshoot=excess, margin=margin))
    allowed = [f for f in tried if f.rejected is None]
    if not allowed:
        why = "; ".join(f"{f.form}: {f.rejected}" for f in tried)
        message = (
            f"{name}: no form fits honestly ({why}); the averaged curve is likely distorted: check the filter "
            f"(--cutoff, default 6 Hz) and the events (--events), or try other forms (--forms {name}=...)"
        )
        raise DesignError(message, [(f"forms.{name}", message)])
    best = max(allowed, key=lambda f: (f.score, -f.n_coefficients))
    return FunctionFit(name, best, tuple(tried))
