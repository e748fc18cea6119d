"""One design, start to verdict: build the hybrid system, pick the initial guess, find the orbit, measure it."""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass, replace
from datetime import UTC, datetime

import numpy as np

import prosim
from prosim.analysis.initial import human_strike_guess
from prosim.analysis.orbit import PeriodicOrbit, expand_state, find_periodic_orbit, reduce_state
from prosim.config import ResolvedDesign, design_hash
from prosim.control.law import control_law, outputs
from prosim.simulate.reference import integrate_domain
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import HybridSystem, SolverSettings, build_system, solver_settings

ENGINES = {"reference": integrate_domain}
RESULT_SCHEMA = 1

GUESS_SOURCES = ("design", "healthy fixed point", "human strike")


@dataclass(frozen=True)
class RunResult:
    """Everything ``prosim simulate`` reports for one design."""

    resolved: ResolvedDesign
    system: HybridSystem
    orbit: PeriodicOrbit
    engine: str
    settings: SolverSettings
    guess_source: str
    created: str


def _healthy_counterpart(resolved: ResolvedDesign) -> ResolvedDesign:
    design = resolved.design.model_copy(
        update={"model": "healthy", "prosthesis": None, "initial_guess": None,
                "controller": resolved.design.controller.model_copy(
                    update={"construction": "override", "hip_velocity_scale": 1.0})})
    return replace(resolved, design=design)


def initial_guess(resolved: ResolvedDesign, system: HybridSystem, settings: SolverSettings, step,
                  say: Callable[[str], None]) -> tuple[np.ndarray, str]:
    """z0 (7,) and where it came from: the design's guess; for a prosthetic design the same subject's
    healthy fixed point; else the human-strike state of prosim.analysis.initial."""
    guess = resolved.design.initial_guess
    if guess is not None:
        x = np.concatenate((np.asarray(guess.q, float), np.asarray(guess.dq, float)))
        return reduce_state(x), "design"
    if system.kind == "prosthetic":
        healthy = build_system(_healthy_counterpart(resolved))
        say("initial guess: the healthy fixed point of the same subject")
        z_h = reduce_state(human_strike_guess(healthy.domains[0]))
        orbit = find_periodic_orbit(healthy, z_h, settings, step)
        if orbit.x_star is not None:
            return reduce_state(orbit.x_star), "healthy fixed point"
    return reduce_state(human_strike_guess(system.domains[0])), "human strike"


def simulate_design(resolved: ResolvedDesign, engine: str = "reference",
                    progress: Callable[[str], None] | None = None) -> RunResult:
    """Find and judge the periodic orbit of one resolved design."""
    say = progress or (lambda _m: None)
    step = ENGINES[engine]
    system = build_system(resolved)
    settings = solver_settings(resolved)
    z0, source = initial_guess(resolved, system, settings, step, say)
    orbit = find_periodic_orbit(system, z0, settings, step, say)
    created = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    return RunResult(resolved, system, orbit, engine, settings, source, created)


def trajectory_arrays(system: HybridSystem, traj: HybridTrajectory) -> dict[str, np.ndarray]:
    """One period (or the run to the fall) as arrays: time from the period's start (s), domain index, state,
    torques (N m), actual and desired outputs, tau (s)."""
    names = [d.name for d in system.domains]
    t_all, d_all, x_all, u_all, ya_all, yd_all, tau_all = [], [], [], [], [], [], []
    t_offset = 0.0
    for seg in traj.segments:
        dom = system.domains[names.index(seg.domain)]
        for t, x in zip(seg.t, seg.x, strict=True):
            q, dq = x[:4], x[4:]
            u, _, _ = control_law(q, dq, dom.p, dom.mode, dom.codes, dom.coeffs, dom.ctrl, seg.p0)
            ya, yd, tau = outputs(q, dq, dom.p, dom.codes, dom.coeffs, dom.ctrl, seg.p0)
            t_all.append(t_offset + t)
            d_all.append(names.index(seg.domain))
            x_all.append(x)
            u_all.append(u)
            ya_all.append(ya)
            yd_all.append(yd)
            tau_all.append(tau)
        t_offset += seg.duration
    return {
        "time": np.array(t_all), "domain": np.array(d_all, dtype=np.int64), "state": np.array(x_all),
        "torque": np.array(u_all), "y_actual": np.array(ya_all), "y_desired": np.array(yd_all),
        "tau": np.array(tau_all), "domain_names": np.array(names),
    }


def result_document(run: RunResult) -> dict:
    """The ``result.json`` document (schema 1 of the architecture)."""
    orbit = run.orbit
    fall = orbit.fall

    def state(x):
        return {"q": [float(v) for v in x[:4]], "dq": [float(v) for v in x[4:]]}

    steps = []
    if orbit.trajectory is not None and orbit.verdict in ("stable", "unstable"):
        steps = [{"domain": s.domain, "duration": s.duration, "length": s.length, "stance_leg":
                  run.system.domains[[d.name for d in run.system.domains].index(s.domain)].stance_leg}
                 for s in orbit.trajectory.segments]
    s = run.settings
    return {
        "schema": RESULT_SCHEMA,
        "verdict": orbit.verdict,
        "reason": orbit.reason,
        "explanation": orbit.explanation,
        "fall": None if fall is None else {"domain": fall.domain, "time": fall.time, "state": state(fall.state),
                                           "explanation": fall.explanation},
        "spectral_radius": orbit.spectral_radius,
        "eigenvalues": [[float(e.real), float(e.imag)] for e in orbit.eigenvalues],
        "fixed_point": None if orbit.x_star is None else state(orbit.x_star),
        "newton": {"forward_maps": orbit.newton.forward_maps, "iterations": orbit.newton.iterations,
                   "residual": orbit.newton.residual, "message": orbit.newton.message},
        "initial_guess": run.guess_source,
        "steps": steps,
        "metrics": None,
        "design_hash": design_hash(run.resolved),
        "prosim_version": prosim.__version__,
        "engine": run.engine,
        "solver": {"method": s.method, "rtol": s.rtol, "atol": s.atol, "max_step_time": s.max_step_time,
                   "max_step": s.max_step},
        "created": run.created,
    }


def content_hash(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


__all__ = ["RunResult", "expand_state", "result_document", "simulate_design", "trajectory_arrays"]
