"""One design, start to verdict: build the hybrid system, pick the initial guess, find the orbit, measure it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from datetime import UTC, datetime

import numpy as np

import prosim
from prosim.analysis.initial import human_strike_guess
from prosim.analysis.metrics import ClosedLoop, gait_metrics
from prosim.analysis.orbit import PeriodicOrbit, expand_state, find_periodic_orbit, reduce_state, settle
from prosim.analysis.robustness import robustness_margins
from prosim.config import ResolvedDesign, design_hash
from prosim.control.law import ALPHA, HU_LITERAL, PR, outputs
from prosim.errors import DesignError
from prosim.model._generated import hip_x, hip_x_jacobian, joint_points
from prosim.model.parameters import total_mass
from prosim.simulate import reference
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import HybridSystem, SolverSettings, build_system, solver_settings


def _compiled_step(domain, x0, settings, drop=0.0):
    from prosim.simulate import compiled  # imported on first use: numba loads or compiles the engine

    return compiled.integrate_domain(domain, x0, settings, drop=drop)


def closed_loop_for(engine: str) -> ClosedLoop:
    """The closed loop along a trajectory (torques for the metrics and figures) of ``engine``: each engine's
    own, so the reference path stays the oracle and never runs numba."""
    if engine == "compiled":
        from prosim.simulate import compiled

        return compiled.closed_loop_along
    return reference.closed_loop_along


def engine_is_compiled() -> bool:
    """Whether numba's cache already holds the compiled engine for these sources."""
    from prosim._jit import engine_cache_dir

    folder = engine_cache_dir()
    return folder.is_dir() and any(folder.rglob("*.nbi"))


ENGINES = {"compiled": _compiled_step, "reference": reference.integrate_domain}
"""Step functions by engine name: the compiled engine (default) and the scipy reference path (the oracle)."""
RESULT_SCHEMA = 1
GUESS_Q0_TOL = 0.01
"""How far a design's initial_guess q0 may be from the section's (rad): it is recomputed from h(q) = 0."""

GUESS_SOURCES = ("design", "healthy gait", "human strike")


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
    robustness: dict | None = None


def _healthy_counterpart(resolved: ResolvedDesign) -> ResolvedDesign:
    design = resolved.design.model_copy(
        update={
            "model": "healthy",
            "prosthesis": None,
            "initial_guess": None,
            "controller": resolved.design.controller.model_copy(
                update={"construction": "override", "hip_velocity_scale": 1.0}
            ),
        }
    )
    return replace(resolved, design=design)


def initial_guess(
    resolved: ResolvedDesign, system: HybridSystem, settings: SolverSettings, step, say: Callable[[str], None]
) -> tuple[np.ndarray, str]:
    """z0 (7,) and where it came from: the design's guess; for a prosthetic design the same subject's
    healthy gait (forward-iterated to ``SETTLE_TOL`` from the human strike); else the human-strike state of
    prosim.analysis.initial."""
    guess = resolved.design.initial_guess
    if guess is not None:
        x = np.concatenate((np.asarray(guess.q, float), np.asarray(guess.dq, float)))
        z = reduce_state(x)
        q0 = expand_state(z, system)[0]
        if not abs(q0 - x[0]) < GUESS_Q0_TOL:
            where = resolved.design_path or "the design"
            raise DesignError(
                f"{where}: initial_guess.q[0] = {x[0]:.6f} rad does not put the swing foot on the ground: the "
                f"section (docs/model.md section 9) needs q0 = {q0:.6f} rad for these q1..q3; give that value "
                "(q0 follows from h(q) = 0)",
                [("initial_guess.q", "q0 off the section")],
            )
        return z, "design"
    if system.kind == "prosthetic":
        healthy = build_system(_healthy_counterpart(resolved))
        say("initial guess: the healthy gait of the same subject")
        try:
            z_h = reduce_state(human_strike_guess(healthy.domains[0]))
        except (ValueError, np.linalg.LinAlgError):
            z_h = None
        if z_h is not None:
            z_settled = settle(healthy, z_h, settings, step)
            if z_settled is not None:
                return z_settled, "healthy gait"
    try:
        return reduce_state(human_strike_guess(system.domains[0])), "human strike"
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise DesignError(
            f"{resolved.subject_path}: no initial guess from the human functions ({exc}); give the design an "
            "initial_guess (a post-impact state on the section, docs/model.md section 9)",
            [("initial_guess", str(exc))],
        ) from exc


def explain(system: HybridSystem, orbit: PeriodicOrbit) -> str:
    """The verdict in words a designer understands, with the physical reason where prosim knows it."""
    fall = orbit.fall
    if orbit.verdict != "falls" or fall is None:
        return orbit.explanation
    text = f"The walker falls in {fall.domain} at t = {fall.time:.3f} s: {fall.explanation}."
    domain = next(d for d in system.domains if d.name == fall.domain)
    if fall.reason == "fell_back" and domain.mode == PR and domain.ctrl[ALPHA] == 0.0:
        assert orbit.trajectory is not None  # a fall keeps the run up to it
        seg = orbit.trajectory.segments[-1]
        x0 = seg.x[0]
        speed = float(hip_x_jacobian(x0[:4], domain.p) @ x0[4:])
        behind = -float(hip_x(fall.state[:4], domain.p))
        text += (
            " Standing on the prosthesis with a passive ankle, no joint torque can change the body's angular"
            " momentum about the prosthetic foot: only gravity acts on it, so the hip must vault over the foot"
            f" on the momentum the human step left. This one left the hip moving forward at {speed:.2f} m/s"
            f" after the impact, and it stopped {behind * 100:.1f} cm short of passing over the foot. The paper"
            " as printed (hip_velocity_scale 1.0) falls back like this for all four subjects. What walks: a"
            " stronger push-off from the sound side (controller.hip_velocity_scale about 2 to 2.5; prosim's"
            " paper designs use 2.5) or a powered ankle (prosthesis.ankle: {mode: powered, alpha: 0.1} or more)."
        )
    elif fall.reason == "diverged" and domain.mode == HU_LITERAL:
        text += (
            " This is the paper's wording of the HU controller (construction literal): holding the swing slope"
            " with the hip gives the prosthetic knee a negative effective inertia, so any positive PD gain runs"
            " away within milliseconds. Use construction: override (the default)."
        )
    return text


def simulate_design(
    resolved: ResolvedDesign,
    engine: str = "compiled",
    progress: Callable[[str], None] | None = None,
    robustness: bool = False,
) -> RunResult:
    """Find and judge the periodic orbit of one resolved design (with its robustness margins if asked)."""
    say = progress or (lambda _m: None)
    step = ENGINES[engine]
    system = build_system(resolved)
    settings = solver_settings(resolved)
    z0, source = initial_guess(resolved, system, settings, step, say)
    orbit = find_periodic_orbit(system, z0, settings, step, say)
    margins = None
    if robustness and orbit.jacobian is not None:
        say("robustness margins (bisecting perturbations and a step down)")
        margins = robustness_margins(system, orbit, settings, step)
    created = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    return RunResult(resolved, system, orbit, engine, settings, source, created, margins)


def trajectory_arrays(system: HybridSystem, traj: HybridTrajectory, engine: str) -> dict[str, np.ndarray]:
    """One period (or the run up to the fall) as arrays, N samples at the integrator's steps.

    ``time`` (N,) s from the period's start (an impact repeats its instant: the last sample of a segment is
    pre-impact, the next segment's first is post-impact); ``segment`` (N,) and ``domain`` (N,) indices
    (``domain_names`` (D,)); ``state`` (N, 8) rad, rad/s; ``torque`` (N, 4) N m (ankle, stance knee, hip,
    swing knee); ``prosthetic_knee_torque`` (N,) N m (NaN for a healthy walker); ``y_actual``, ``y_desired``
    (N, 4) (hip speed m/s, stance knee rad, swing slope, swing knee rad) and ``tau`` (N,) s; ``points``
    (N, 5, 2) the stance foot, stance knee, hip, swing knee and swing foot in the world (m), each step's stance
    foot where the previous step put it; ``stance_is_prosthesis`` (N,) bool. The torques come from
    ``engine``'s closed loop (``closed_loop_for``).
    """
    closed_loop_along = closed_loop_for(engine)
    names = [d.name for d in system.domains]
    cols: dict[str, list] = {
        k: [] for k in ("time", "segment", "domain", "state", "torque", "pk", "ya", "yd", "tau", "points", "pros")
    }
    t_offset, foot_x = 0.0, 0.0
    for k, seg in enumerate(traj.segments):
        d = names.index(seg.domain)
        dom = system.domains[d]
        pros_knee = {"human": 3, "prosthesis": 1}.get(dom.stance_leg) if system.kind == "prosthetic" else None
        torques, _ = closed_loop_along(dom, seg.x, seg.p0)
        for t, x, u in zip(seg.t, seg.x, torques, strict=True):
            q, dq = x[:4], x[4:]
            ya, yd, tau = outputs(q, dq, dom.p, dom.codes, dom.coeffs, dom.ctrl, seg.p0)
            pts = np.vstack(([0.0, 0.0], joint_points(q, dom.p)))
            pts[:, 0] += foot_x
            for key, value in (
                ("time", t_offset + t),
                ("segment", k),
                ("domain", d),
                ("state", x),
                ("torque", u),
                ("pk", u[pros_knee] if pros_knee is not None else np.nan),
                ("ya", ya),
                ("yd", yd),
                ("tau", tau),
                ("points", pts),
                ("pros", dom.stance_leg == "prosthesis"),
            ):
                cols[key].append(value)
        t_offset += seg.duration
        if seg.struck:
            foot_x += seg.length
    return {
        "time": np.array(cols["time"]),
        "segment": np.array(cols["segment"], dtype=np.int64),
        "domain": np.array(cols["domain"], dtype=np.int64),
        "domain_names": np.array(names),
        "state": np.array(cols["state"]),
        "torque": np.array(cols["torque"]),
        "prosthetic_knee_torque": np.array(cols["pk"], dtype=float),
        "y_actual": np.array(cols["ya"]),
        "y_desired": np.array(cols["yd"]),
        "tau": np.array(cols["tau"]),
        "points": np.array(cols["points"]),
        "stance_is_prosthesis": np.array(cols["pros"], dtype=bool),
        "kind": np.array(system.kind),
    }


def body_mass(system: HybridSystem) -> float:
    """The walker's mass (kg): the hip, both legs as built (a prosthesis with its own masses included)."""
    return total_mass(system.domains[0].p)


def _state(x) -> dict[str, list[float]]:
    return {"q": [float(v) for v in x[:4]], "dq": [float(v) for v in x[4:]]}


def orbit_fields(run: RunResult) -> dict:
    """The orbit's part of the result document: verdict, reason, explanation, spectral radius, eigenvalues,
    fixed point and steps (shared by ``result.json`` and the sweep store)."""
    orbit = run.orbit
    names = [d.name for d in run.system.domains]
    steps = []
    if orbit.trajectory is not None and orbit.verdict in ("stable", "unstable"):
        steps = [
            {
                "domain": s.domain,
                "duration": s.duration,
                "length": s.length,
                "stance_leg": run.system.domains[names.index(s.domain)].stance_leg,
            }
            for s in orbit.trajectory.segments
        ]
    return {
        "verdict": orbit.verdict,
        "reason": orbit.reason,
        "explanation": explain(run.system, orbit),
        "spectral_radius": orbit.spectral_radius,
        "eigenvalues": [[float(e.real), float(e.imag)] for e in orbit.eigenvalues],
        "fixed_point": None if orbit.x_star is None else _state(orbit.x_star),
        "steps": steps,
    }


def result_document(run: RunResult) -> dict:
    """The ``result.json`` document (schema 1 of the architecture)."""
    orbit = run.orbit
    fall = orbit.fall
    fields = orbit_fields(run)
    steps = fields["steps"]
    s = run.settings
    metrics = None
    if steps and orbit.trajectory is not None:
        metrics = gait_metrics(run.system, orbit.trajectory, body_mass(run.system), closed_loop_for(run.engine))
        if run.robustness is not None:
            metrics["robustness"] = run.robustness
    return {
        "schema": RESULT_SCHEMA,
        "verdict": fields["verdict"],
        "reason": fields["reason"],
        "explanation": fields["explanation"],
        "fall": None
        if fall is None
        else {"domain": fall.domain, "time": fall.time, "state": _state(fall.state), "explanation": fall.explanation},
        "spectral_radius": fields["spectral_radius"],
        "eigenvalues": fields["eigenvalues"],
        "fixed_point": fields["fixed_point"],
        "newton": {
            "forward_maps": orbit.newton.forward_maps,
            "iterations": orbit.newton.iterations,
            "residual": orbit.newton.residual,
            "message": orbit.newton.message,
        },
        "initial_guess": run.guess_source,
        "steps": steps,
        "metrics": metrics,
        "design_hash": design_hash(run.resolved),
        "prosim_version": prosim.__version__,
        "engine": run.engine,
        "solver": {
            "method": s.method,
            "rtol": s.rtol,
            "atol": s.atol,
            "max_step_time": s.max_step_time,
            "max_step": s.max_step,
        },
        "created": run.created,
    }


__all__ = ["RunResult", "orbit_fields", "result_document", "simulate_design", "trajectory_arrays"]
