"""One design, start to verdict: build the hybrid system, pick the initial guess, find the orbit, measure it, and
record it (prosim.analysis.record)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from datetime import UTC, datetime

import prosim
from prosim.analysis.explain import explain
from prosim.analysis.initial import initial_guess
from prosim.analysis.metrics import gait_metrics
from prosim.analysis.orbit import PeriodicOrbit, find_periodic_orbit
from prosim.analysis.record import (
    FallRecord,
    GaitMetrics,
    GuessSource,
    NewtonRecord,
    Robustness,
    RunRecord,
    SolverRecord,
    State,
    StepRecord,
)
from prosim.analysis.robustness import robustness_margins
from prosim.config import ResolvedDesign, design_hash
from prosim.model.parameters import total_mass
from prosim.simulate.engines import Engine, EngineName, get_engine
from prosim.simulate.system import HybridSystem, SolverSettings, build_system, solver_settings


@dataclass(frozen=True)
class RunResult:
    """One design's run: its record (what ``result.json`` holds) and what produced it (the resolved design, the
    hybrid system, the orbit with its trajectory, the engine and its settings), for the run folder's other files."""

    resolved: ResolvedDesign
    system: HybridSystem
    orbit: PeriodicOrbit
    engine: EngineName
    settings: SolverSettings
    record: RunRecord

    @property
    def guess_source(self) -> GuessSource:
        return self.record.initial_guess


def body_mass(system: HybridSystem) -> float:
    """The walker's mass (kg): the hip, both legs as built (a prosthesis with its own masses included)."""
    return total_mass(system.domains[0].p)


def orbit_steps(system: HybridSystem, orbit: PeriodicOrbit) -> tuple[StepRecord, ...]:
    """The steps of one period of a periodic orbit (none without one)."""
    if orbit.trajectory is None or orbit.verdict not in ("stable", "unstable"):
        return ()
    stance = {d.name: d.stance_leg for d in system.domains}
    return tuple(
        StepRecord(domain=s.domain, duration=s.duration, length=s.length, stance_leg=stance[s.domain])
        for s in orbit.trajectory.segments
    )


def run_metrics(
    system: HybridSystem, orbit: PeriodicOrbit, engine: Engine, robustness: Robustness | None = None
) -> GaitMetrics | None:
    """The metrics of a periodic orbit's period (None without one), with its robustness margins if given."""
    if not orbit_steps(system, orbit) or orbit.trajectory is None:
        return None
    metrics = gait_metrics(system, orbit.trajectory, body_mass(system), engine.closed_loop_along)
    if robustness is None:
        return metrics
    return replace(metrics, robustness=robustness)


def run_record(
    resolved: ResolvedDesign,
    system: HybridSystem,
    orbit: PeriodicOrbit,
    engine: EngineName,
    settings: SolverSettings,
    guess_source: GuessSource,
    metrics: GaitMetrics | None,
) -> RunRecord:
    """The record of one run (``result.json``)."""
    fall = orbit.fall
    newton = orbit.newton
    return RunRecord(
        verdict=orbit.verdict,
        reason=orbit.reason,
        explanation=explain(system, orbit),
        fall=None
        if fall is None
        else FallRecord(domain=fall.domain, time=fall.time, state=State.of(fall.state), explanation=fall.explanation),
        spectral_radius=orbit.spectral_radius,
        eigenvalues=tuple(complex(e) for e in orbit.eigenvalues),
        fixed_point=None if orbit.x_star is None else State.of(orbit.x_star),
        newton=NewtonRecord(
            forward_maps=newton.forward_maps,
            iterations=newton.iterations,
            residual=newton.residual,
            message=newton.message,
        ),
        initial_guess=guess_source,
        steps=orbit_steps(system, orbit),
        metrics=metrics,
        design_hash=design_hash(resolved),
        prosim_version=prosim.__version__,
        engine=engine,
        solver=SolverRecord(
            method=settings.method,
            rtol=settings.rtol,
            atol=settings.atol,
            max_step_time=settings.max_step_time,
            max_step=settings.max_step,
        ),
        created=datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    )


def simulate_design(
    resolved: ResolvedDesign,
    engine: str = "compiled",
    progress: Callable[[str], None] | None = None,
    robustness: bool = False,
    metrics: bool = True,
) -> RunResult:
    """Find and judge the periodic orbit of one resolved design, with its metrics (unless ``metrics`` is off, as
    sweeps may ask) and its robustness margins (if asked)."""
    say = progress or (lambda _m: None)
    chosen = get_engine(engine)
    system = build_system(resolved)
    settings = solver_settings(resolved)
    z0, source = initial_guess(resolved, system, settings, chosen.step, say)
    orbit = find_periodic_orbit(system, z0, settings, chosen.step, say)
    margins = None
    if robustness and orbit.jacobian is not None:
        say("robustness margins (bisecting perturbations and a step down)")
        margins = robustness_margins(system, orbit, settings, chosen.step)
    measured = run_metrics(system, orbit, chosen, margins) if metrics else None
    record = run_record(resolved, system, orbit, chosen.name, settings, source, measured)
    return RunResult(resolved, system, orbit, chosen.name, settings, record)


__all__ = ["RunResult", "body_mass", "orbit_steps", "run_metrics", "run_record", "simulate_design"]
