"""What ``prosim tune`` optimizes: the free coefficients, their scaling, the distance to the data, and the walking
constraints measured on one design's run (docs/fit.md, "Tuning a subject that falls").

The free parameters are the coefficients of the stance-knee, swing-slope and swing-knee functions (and the hip
speed c1 with ``free_hip_speed``), each scaled so that one unit of the optimizer's variable moves its function by
about one between-step spread (RMS over the step): the search's trust region then means the same thing for every
coefficient, whatever its units (a Fourier amplitude in rad, a frequency in rad/s).

The distance of a function is the RMS over [0, T] of its difference from the data's mean curve, divided by the
between-step spread of the data (fit.json's ``curves.spread``), floored at ``SPREAD_FLOOR`` of the mean curve's
range: with two or three steps the spread itself is a poor estimate and may be near zero. The objective is the
sum of the squared distances.

Every constraint is a margin, feasible at >= 0, of comparable size (a fraction of body weight, of the spectral
radius's unit, of a torque limit), mapped into (-1, 1) by m / (1 + |m|) (``bounded``). A walker that falls or
whose orbit search fails has no forces to measure: all of its walking constraints are then the same penalty,
-1 - 1/(1 + walked), walked the number of periods it walked before falling (the orbit search's forward maps plus
the part of the last one), so that walking longer is better and any walking orbit beats any fall. That penalty is
the continuation from a falling start (the issue's second option; a homotopy from another subject's functions
needs the same forms, which fitted subjects rarely share).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from prosim.analysis.fit.fitting import EXTRAPOLATION, EXTRAPOLATION_MARGIN, bounds, form_values
from prosim.analysis.fit.kinematics import cmc
from prosim.analysis.joints import joint_name
from prosim.analysis.run import RunResult, body_mass, feet
from prosim.config import ResolvedDesign
from prosim.config.design import Design
from prosim.config.subject import HumanFunction, Subject
from prosim.control import law
from prosim.control.forms import FORMS
from prosim.errors import DesignError
from prosim.model.parameters import GRAVITY

__all__ = [
    "FIT_FILE",
    "SPREAD_FLOOR",
    "TUNED_FUNCTIONS",
    "FitData",
    "Parameter",
    "TuneProblem",
    "load_fit_data",
    "HEALTHY",
    "bounded",
    "healthy_design",
    "walking_margins",
]

FIT_FILE = "fit.json"
"""The fit's record beside a fitted subject's ``subject.yaml`` (``prosim fit``): the data ``tune`` is measured
against."""

TUNED_FUNCTIONS = ("stance_knee", "swing_slope", "swing_knee")
"""The functions whose every coefficient is free; the hip position's speed c1 only with ``free_hip_speed``."""

SPREAD_FLOOR = 0.02
"""The distance's weight is at least this fraction of the mean curve's range (peak to peak)."""

FD_STEP = 1e-6
"""Relative step of the finite differences that measure each coefficient's effect on its curve (scaling only)."""

MARGINS = {"radius": 0.005, "ground_pull": 0.005, "slips": 0.005}
"""How far inside a limit the search aims (spectral radius units; fractions of body weight): a point on the edge
may fall on either side of the verdict's own test."""

PHZD_TOLERANCE = (0.01, 0.1)
"""With ``phzd``: the largest post-impact error of a feedback-linearized output (rad, or the slope's unit) and
of its rate (per s) (Ames 2014's partial hybrid zero dynamics, as an inequality with this tolerance)."""


@dataclass(frozen=True)
class FitData:
    """The data a fitted subject came from (fit.json): the common grid ``tau`` (n,) s over [0, T], per function the
    mean curve (n,), the steps (G, n), the between-step spread and CMC; the file's sha256."""

    subject_id: str
    tau: np.ndarray
    mean: Mapping[str, np.ndarray]
    steps: Mapping[str, np.ndarray]
    spread: Mapping[str, float]
    path: Path
    sha256: str

    @property
    def duration(self) -> float:
        """T, the mean step (s)."""
        return float(self.tau[-1])

    def weight(self, name: str) -> float:
        """The spread that divides a function's distance: the data's, floored (module docstring)."""
        mean = self.mean[name]
        return max(float(self.spread[name]), SPREAD_FLOOR * float(np.ptp(mean)))

    def steps_cmc(self, name: str) -> float:
        """The CMC (Kadaba 1989) between the data's steps."""
        return cmc(self.steps[name])

    def cmc_with(self, name: str, curve: np.ndarray) -> float:
        """The CMC of the data's steps together with ``curve`` (n,) as one more step."""
        return cmc(np.vstack((self.steps[name], curve[None, :])))


def load_fit_data(subject_path: Path, subject: Subject) -> FitData:
    """The fit.json beside ``subject_path``; a missing, unreadable or another subject's file is a ``DesignError``."""
    path = subject_path.parent / FIT_FILE
    fix = "tune needs the subject folder written by `prosim fit` (subject.yaml with fit.json beside it)"
    if not path.is_file():
        message = f"{path}: no such file: {subject_path} is not a fitted subject; {fix}"
        raise DesignError(message, [("subject", message)])
    raw = path.read_bytes()
    try:
        doc = json.loads(raw)
        curves = doc["curves"]
        tau = np.asarray(curves["tau"], dtype=float)
        names = ("hip_position", *TUNED_FUNCTIONS)
        mean = {n: np.asarray(curves["mean"][n], dtype=float) for n in names}
        steps = {n: np.array([s[n] for s in curves["steps"]], dtype=float) for n in names}
        spread = {n: float(curves["spread"][n]) for n in names}
        subject_id = str(doc["subject_id"])
    except (ValueError, KeyError, TypeError) as exc:
        message = f"{path}: not a fit.json of `prosim fit` ({type(exc).__name__}: {exc}); refit the subject"
        raise DesignError(message, [("subject", message)]) from exc
    if subject_id != subject.id:
        message = f"{path} is the fit of subject {subject_id!r}, not of {subject.id!r}; refit the subject"
        raise DesignError(message, [("subject", message)])
    return FitData(subject_id, tau, mean, steps, spread, path, hashlib.sha256(raw).hexdigest())


@dataclass(frozen=True)
class Parameter:
    """One free coefficient: ``value = start + scale x`` for the optimizer's variable x, within the fit's bounds."""

    function: str
    name: str
    start: float
    scale: float
    lower: float
    upper: float

    @property
    def label(self) -> str:
        return f"{self.function}.{self.name}"


def _parameters(subject: Subject, data: FitData, free_hip_speed: bool) -> tuple[Parameter, ...]:
    out: list[Parameter] = []
    names = (("hip_position",) if free_hip_speed else ()) + TUNED_FUNCTIONS
    for fname in names:
        fn: HumanFunction = getattr(subject.human_functions, fname)
        form = FORMS.get(fn.form)
        if form is None:  # pragma: no cover - a subject that validated has known forms
            raise DesignError(f"{fname}: unknown form {fn.form!r}")
        start = np.array([float(fn.coefficients[k]) for k in form.coefficients])
        lo, hi = bounds(fn.form, data.duration)
        base = form_values(fn.form, start, data.tau)
        for i, coef in enumerate(form.coefficients):
            if fname == "hip_position" and coef != "c1":
                continue
            h = FD_STEP * max(1.0, abs(start[i]))
            moved = start.copy()
            moved[i] += h
            effect = float(np.sqrt(np.mean(((form_values(fn.form, moved, data.tau) - base) / h) ** 2)))
            scale = data.weight(fname) / effect if effect > 0 else 1.0
            out.append(Parameter(fname, coef, float(start[i]), scale, float(lo[i]), float(hi[i])))
    return tuple(out)


def _extrapolation_overshoot(form: str, c: np.ndarray, data: FitData, name: str) -> float:
    """How far (the function's units) beyond its allowed band the function goes over [T, 1.3 T] (prosim fit's
    rule, prosim.analysis.fit.fitting), minus the band: > 0 outside."""
    margin, kind = EXTRAPOLATION_MARGIN[name]
    mean = data.mean[name]
    allowed = margin * float(np.ptp(mean)) if kind == "range" else margin
    t = np.linspace(data.duration, EXTRAPOLATION * data.duration, 64)
    y = form_values(form, c, t)
    beyond = max(float(np.max(y - mean.max())), float(np.max(mean.min() - y)), 0.0)
    return beyond - allowed


HEALTHY = "healthy_"
"""Prefix of the constraints of a prosthetic design's companion healthy design."""


def _walking_names(resolved: ResolvedDesign, phzd: bool) -> list[str]:
    """The walking constraints of one design (its judged limits decide which)."""
    names = ["walks", "radius", "ground_pull", "slips", "strike_slips", "foot_through_ground"]
    limits = resolved.design.limits
    if limits.cop == "on":
        names.append("cop_outside_foot")
    if limits.torque:
        names.append("torque_limit")
    if phzd:
        names += ["phzd_position", "phzd_rate"]
    return names


def healthy_design(resolved: ResolvedDesign) -> ResolvedDesign:
    """The healthy design of a prosthetic design's subject: its solver and limits, no prosthesis, the default
    controller (the prosthetic design's hip-speed scale and construction are the prosthesis' matter)."""
    design = resolved.design
    healthy = Design.model_validate(
        {"subject": design.subject, "model": "healthy", "solver": design.solver, "limits": design.limits}
    )
    return ResolvedDesign(healthy, resolved.subject, resolved.design_path, resolved.subject_path)


@dataclass(frozen=True)
class TuneProblem:
    """One tuning: the design (its subject the fitted one), the data, the free parameters and the options."""

    resolved: ResolvedDesign
    data: FitData
    parameters: tuple[Parameter, ...]
    max_radius: float
    phzd: bool
    constraint_names: tuple[str, ...] = field(default=())
    healthy: ResolvedDesign | None = None
    """For a prosthetic design, its subject's healthy design (the same solver and limits, no prosthesis), which
    the tuned subject must walk in too (the issue's rule: a tuned person walks without the prosthesis)."""

    @classmethod
    def build(
        cls, resolved: ResolvedDesign, data: FitData, max_radius: float, free_hip_speed: bool, phzd: bool
    ) -> TuneProblem:
        parameters = _parameters(resolved.subject, data, free_hip_speed)
        healthy = healthy_design(resolved) if resolved.design.model == "prosthetic" else None
        names = _walking_names(resolved, phzd)
        if healthy is not None:
            names += [HEALTHY + n for n in _walking_names(healthy, phzd)]
        names += [f"extrapolation_{n}" for n in TUNED_FUNCTIONS]
        return cls(resolved, data, parameters, max_radius, phzd, tuple(names), healthy)

    def walking_names(self, prefix: str = "") -> list[str]:
        """The walking constraints of the design (``prefix`` "") or of its companion healthy design (``HEALTHY``),
        without the prefix."""
        others = ("extrapolation_",) if prefix else ("extrapolation_", HEALTHY)
        return [n[len(prefix) :] for n in self.constraint_names if n.startswith(prefix) and not n.startswith(others)]

    @property
    def size(self) -> int:
        return len(self.parameters)

    @property
    def functions(self) -> tuple[str, ...]:
        """The functions with a free coefficient, in the parameters' order."""
        return tuple(dict.fromkeys(p.function for p in self.parameters))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of the optimizer's variables: the fit's coefficient bounds, scaled."""
        lo = np.array([(p.lower - p.start) / p.scale for p in self.parameters])
        hi = np.array([(p.upper - p.start) / p.scale for p in self.parameters])
        return lo, hi

    def coefficients(self, x: np.ndarray) -> dict[str, dict[str, float]]:
        """Every human function's coefficients by name at the optimizer's variables ``x``."""
        hf = self.resolved.subject.human_functions
        out = {name: dict(getattr(hf, name).coefficients) for name in ("hip_position", *TUNED_FUNCTIONS)}
        for p, xi in zip(self.parameters, x, strict=True):
            out[p.function][p.name] = float(np.clip(p.start + p.scale * float(xi), p.lower, p.upper))
        return out

    def form(self, name: str) -> str:
        return str(getattr(self.resolved.subject.human_functions, name).form)

    def curve(self, name: str, coefficients: Mapping[str, float], tau: np.ndarray | None = None) -> np.ndarray:
        form = self.form(name)
        c = [coefficients[k] for k in FORMS[form].coefficients]
        return form_values(form, c, self.data.tau if tau is None else tau)

    def distances(self, x: np.ndarray) -> dict[str, float]:
        """Per function with a free coefficient, the RMS over [0, T] of (function - mean curve) / weight."""
        coefficients = self.coefficients(x)
        return {
            name: float(np.sqrt(np.mean((self.curve(name, coefficients[name]) - self.data.mean[name]) ** 2)))
            / self.data.weight(name)
            for name in self.functions
        }

    def objective(self, x: np.ndarray) -> float:
        """The sum of the squared distances."""
        return float(sum(d * d for d in self.distances(x).values()))

    def extrapolation(self, x: np.ndarray) -> dict[str, float]:
        """Per tuned function, its margin inside prosim fit's extrapolation band over [T, 1.3 T] (>= 0 inside),
        in units of the band's width."""
        coefficients = self.coefficients(x)
        out = {}
        for name in TUNED_FUNCTIONS:
            form = self.form(name)
            c = np.array([coefficients[name][k] for k in FORMS[form].coefficients])
            margin, kind = EXTRAPOLATION_MARGIN[name]
            allowed = margin * float(np.ptp(self.data.mean[name])) if kind == "range" else margin
            out[name] = -_extrapolation_overshoot(form, c, self.data, name) / allowed
        return out

    def subject(self, x: np.ndarray, subject_id: str | None = None) -> Subject:
        """The subject with the human functions at ``x`` (the fit's COR and table row cleared)."""
        subject = self.resolved.subject
        coefficients = self.coefficients(x)
        functions = {}
        for name in ("hip_position", *TUNED_FUNCTIONS):
            fn: HumanFunction = getattr(subject.human_functions, name)
            if coefficients[name] == dict(fn.coefficients):
                functions[name] = fn
            else:
                functions[name] = fn.model_copy(
                    update={"coefficients": coefficients[name], "cor": None, "table_row": None, "note": None}
                )
        hf = subject.human_functions.model_copy(update=functions)
        return subject.model_copy(update={"human_functions": hf, "id": subject_id or subject.id})

    def resolved_at(self, x: np.ndarray, healthy: bool = False) -> ResolvedDesign:
        """The design (or with ``healthy`` its companion healthy design) with the subject at ``x``."""
        base = self.healthy if healthy and self.healthy is not None else self.resolved
        return ResolvedDesign(base.design, self.subject(x), base.design_path, base.subject_path)


def _fall_penalty(problem: TuneProblem, run: RunResult) -> float:
    """-1 - 1/(1 + walked): walked the periods walked before the fall or the failed search (module docstring),
    the last one's part measured against the data's period (one step of T per domain)."""
    orbit = run.orbit
    walked = float(orbit.newton.forward_maps)
    if orbit.trajectory is not None and orbit.trajectory.segments:
        travelled = sum(seg.duration for seg in orbit.trajectory.segments)
        walked += min(1.0, travelled / (len(run.system.domains) * problem.data.duration))
    return -1.0 - 1.0 / (1.0 + walked)


def _phzd_errors(run: RunResult) -> tuple[float, float]:
    """The largest post-impact error of the feedback-linearized relative-degree-two outputs, and of their rates,
    over the steps of the orbit, against the unblended references."""
    assert run.orbit.trajectory is not None
    names = [d.name for d in run.system.domains]
    worst_y = worst_dy = 0.0
    for seg in run.orbit.trajectory.segments:
        domain = run.system.domains[names.index(seg.domain)]
        step = np.zeros(law.N_STEP)
        step[law.S_HIP_X0] = seg.step[law.S_HIP_X0]
        q, dq = seg.x[0, :4], seg.x[0, 4:]
        _, _, _, y, dy = law.output_rows(q, dq, domain.p, domain.codes, domain.coeffs, domain.ctrl, step)
        outputs = [1, 2, 3]
        if run.system.kind == "prosthetic":
            outputs.remove(int(domain.ctrl[law.KNEE_OUTPUT]))
        worst_y = max(worst_y, *(abs(float(y[i])) for i in outputs))
        worst_dy = max(worst_dy, *(abs(float(dy[i])) for i in outputs))
    return worst_y, worst_dy


def walking_margins(problem: TuneProblem, run: RunResult, prefix: str = "") -> dict[str, float]:
    """The walking constraints of one run, by name (>= 0 feasible; module docstring), without the extrapolation
    ones (they need no run); ``prefix`` ``HEALTHY`` for the companion healthy design's run (names prefixed)."""
    names = problem.walking_names(prefix)
    rho = run.orbit.spectral_radius
    if run.record.verdict in ("falls", "no_orbit") or rho is None or run.contact is None or run.dense is None:
        penalty = _fall_penalty(problem, run)
        return dict.fromkeys((prefix + n for n in names), penalty)
    limits = run.resolved.design.limits
    mass = body_mass(run.system)
    weight = mass * GRAVITY
    window = limits.post_impact_window
    mu = limits.friction
    out = dict.fromkeys(names, np.inf)
    out["walks"] = 0.0
    out["radius"] = problem.max_radius - MARGINS["radius"] - rho
    names_of = [d.name for d in run.system.domains]
    for c, strike, dense in zip(run.contact.stance, run.contact.strikes, run.dense, strict=True):
        outside = c.t >= window
        if outside.any():
            fz, fx = c.fz[outside], c.fx[outside]
            out["ground_pull"] = min(out["ground_pull"], float(fz.min()) / weight - MARGINS["ground_pull"])
            out["slips"] = min(out["slips"], float(np.min(mu * fz - np.abs(fx))) / weight - MARGINS["slips"])
            depth = float(np.max(-c.swing_height[outside]))
            out["foot_through_ground"] = min(out["foot_through_ground"], (limits.swing_penetration - depth) / 0.01)
            if "cop_outside_foot" in out:
                domain = run.system.domains[names_of.index(c.domain)]
                foot = feet(run.resolved).get(domain.stance_leg)
                if foot is not None:
                    pushed = outside & (c.fz > 0.0)
                    moment = np.where(pushed, c.cop * c.fz, 0.0)  # CoP x Fz, N m
                    length = foot.heel + foot.toe
                    ahead = np.min(np.where(pushed, foot.toe * c.fz - moment, np.inf))
                    behind = np.min(np.where(pushed, moment + foot.heel * c.fz, np.inf))
                    out["cop_outside_foot"] = min(
                        out["cop_outside_foot"], float(min(ahead, behind)) / (weight * length)
                    )
            if "torque_limit" in out:
                domain = run.system.domains[names_of.index(c.domain)]
                late = dense.t >= window
                for coordinate in range(4):
                    limit = limits.torque.get(joint_name(run.system, domain, coordinate))
                    if limit is not None and late.any():
                        cap = limit.newton_metres(mass)
                        worst = float(np.max(np.abs(dense.u[late, coordinate])))
                        out["torque_limit"] = min(out["torque_limit"], (cap - worst) / cap)
        if strike is not None:
            ix, iz = float(strike.impulse[0]), float(strike.impulse[1])
            out["strike_slips"] = min(out["strike_slips"], (mu * iz - abs(ix)) / mass)
    if problem.phzd:
        y, dy = _phzd_errors(run)
        out["phzd_position"] = 1.0 - y / PHZD_TOLERANCE[0]
        out["phzd_rate"] = 1.0 - dy / PHZD_TOLERANCE[1]
    return {prefix + k: bounded(v) if np.isfinite(v) else 1.0 for k, v in out.items()}


def bounded(margin: float) -> float:
    """A walking orbit's margin mapped into (-1, 1), sign and order kept (m / (1 + |m|)), so that any orbit,
    however far outside a limit, scores above any fall's penalty (below -1)."""
    return margin / (1.0 + abs(margin))
